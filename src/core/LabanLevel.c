/**
 * @file LabanLevel.c
 * @brief Levelling and turning about the vertical.
 */
#include "LabanLevel.h"

bool LabanLevelUprightTo(float *const q, const float *const v, float *const correction) {
    const float norm = sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const float sum = norm + v[2];
    q[1] = 0.0f;
    q[2] = 0.0f;
    q[3] = 0.0f;
    if (!(norm > 0.0f) || !(sum > 1e-3f * norm) || !isfinite(norm)) {
        q[0] = 1.0f;
        return false;
    }
    const float inverse = 1.0f / sqrtf(2.0f * norm * sum);
    q[0] = sum * inverse;
    q[1] = v[1] * inverse;
    q[2] = -v[0] * inverse;
    if (correction != NULL) {
        /* 1/|v| = 2 (|v| + v_z) inverse²: no second division. */
        const float toUnit = 2.0f * sum * inverse * inverse;
        correction[0] = v[1] * toUnit;
        correction[1] = -v[0] * toUnit;
    }
    return true;
}

LabanQuaternion LabanLevelUpright(const LabanVector3 v, LabanVector3 *const correction) {
    const float vector[3] = {v.x, v.y, v.z};
    float q[4];
    float small[2];
    if (LabanLevelUprightTo(q, vector, small) && correction != NULL) {
        *correction = LabanVector3Make(small[0], small[1], 0.0f);
    }
    const LabanQuaternion result = {q[0], q[1], q[2], q[3]};
    return result;
}

LabanQuaternion LabanLevelTurnAboutUp(const LabanQuaternion turn, const LabanQuaternion q) {
    LabanQuaternion r;
    r.w = turn.w * q.w - turn.z * q.z;
    r.x = turn.w * q.x - turn.z * q.y;
    r.y = turn.w * q.y + turn.z * q.x;
    r.z = turn.w * q.z + turn.z * q.w;
    return r;
}

void LabanLevelTurnTo(float *const turn, const float angle) {
    /* cos and sin of the half angle h by their series to h⁸ and h⁹ (|h| <= π/2 for
     * |angle| <= π: errors below 1e-6 near 0 and 4e-6 at π/2), then one Newton step
     * to unit length: no libm call. */
    const float h = 0.5f * angle;
    const float h2 = h * h;
    const float c = 1.0f - h2 * (0.5f - h2 * (1.0f / 24.0f - h2 * (1.0f / 720.0f - h2 * (1.0f / 40320.0f))));
    const float s = h * (1.0f - h2 * (1.0f / 6.0f - h2 * (1.0f / 120.0f - h2 * (1.0f / 5040.0f - h2 * (1.0f / 362880.0f)))));
    const float scale = 1.5f - 0.5f * (c * c + s * s);
    turn[0] = c * scale;
    turn[1] = s * scale;
}

LabanQuaternion LabanLevelTurn(const float angle) {
    float turn[2];
    LabanLevelTurnTo(turn, angle);
    const LabanQuaternion q = {turn[0], 0.0f, 0.0f, turn[1]};
    return q;
}

void LabanLevelCompose(float *const out, const float *const a, const float *const b) {
    const float w = a[0] * b[0] - a[1] * b[1];
    const float z = a[0] * b[1] + a[1] * b[0];
    const float scale = 1.5f - 0.5f * (w * w + z * z);
    out[0] = w * scale;
    out[1] = z * scale;
}

float LabanLevelAtan2(const float y, const float x) {
    /* The odd minimax polynomial of atan on [-1, 1] (error below 1e-5 rad) at t = the
     * smaller of |y|, |x| over the larger; the octant then by symmetry. */
    const float ay = LabanAbsolute(y);
    const float ax = LabanAbsolute(x);
    if (!(ax > 0.0f) && !(ay > 0.0f)) {
        return 0.0f;
    }
    const bool swap = ay > ax;
    const float t = swap ? ax / ay : ay / ax;
    const float t2 = t * t;
    float a = t * (0.99997726f + t2 * (-0.33262347f + t2 * (0.19354346f + t2 * (-0.11643287f +
                   t2 * (0.05265332f - t2 * 0.01172120f)))));
    if (swap) {
        a = 0.5f * LABAN_PI - a;
    }
    if (x < 0.0f) {
        a = LABAN_PI - a;
    }
    return y < 0.0f ? -a : a;
}

float LabanLevelHeadingError(const float x, const float y, const float limit) {
    /* tan(limit) (to 3e-4 below 14°): beyond it the error is the limit, no atan2 needed. */
    const float tangent = limit * (1.0f + limit * limit * (1.0f / 3.0f));
    if (isfinite(limit) && (!(x > 0.0f) || LabanAbsolute(y) >= tangent * x)) {
        return y < 0.0f ? -limit : limit;
    }
    const float error = LabanLevelAtan2(y, x);
    return error > limit ? limit : (error < -limit ? -limit : error);
}

float LabanLevelGain(const float dt, const float rate, const float count, bool *const startUp) {
    const float steady = dt * rate < 1.0f ? dt * rate : 1.0f;
    const bool averaging = (count + 1.0f) * steady < 1.0f;
    if (startUp != NULL) {
        *startUp = averaging;
    }
    return averaging ? 1.0f / (count + 1.0f) : steady;
}
