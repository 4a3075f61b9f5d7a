/**
 * @file LabanLevel.c
 * @brief Levelling and turning about the vertical.
 *
 * The gains and the turn the estimator calls from several places are LABAN_NOINLINE:
 * with the firmware's link-time optimisation each inlined copy would repeat its float
 * calls on the ATmega328P (the same operations run either way; each choice measured
 * on the firmware's link, flash and peak stack, docs/firmware.md).
 */
#include "LabanLevel.h"

#include "LabanAngle.h"
#include "LabanConfig.h"
#include "LabanVector.h"

bool LabanLevelUprightTo(float *const q, const float *const v, float *const correction) {
    const float norm = sqrtf(LabanVectorSquares(v, 3));
    const float sum = norm + v[2];
    q[3] = 0.0f;
    /* Also false for a zero v (0 > 0), an infinite one (inf > inf) and NaN. */
    if (!(sum > 1e-3f * norm)) {
        q[0] = 1.0f;
        q[1] = 0.0f;
        q[2] = 0.0f;
        return false;
    }
    q[0] = sum;
    q[1] = v[1];
    q[2] = -v[0];
    LabanVectorMultiplyBy(q, 1.0f / sqrtf(2.0f * norm * sum), 3);
    if (correction != NULL) {
        /* (v_y, -v_x) / |v| = 2 w (x, y): the rotation's sine times its axis. */
        const float twice = q[0] + q[0];
        correction[0] = q[1] * twice;
        correction[1] = q[2] * twice;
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

void LabanLevelTurnProduct(float *const out, const float *const turn, const float *const q, const size_t n) {
    /* -(z·q) added is z·q taken away: the same rounding. */
    for (size_t i = 0; i < n; i++) {
        out[i] = turn[0] * q[i] + (2 * i < n ? -turn[1] : turn[1]) * q[n - 1 - i];
    }
}

LabanQuaternion LabanLevelTurnAboutUp(const LabanQuaternion turn, const LabanQuaternion q) {
    const float t[2] = {turn.w, turn.z};
    const float v[4] = {q.w, q.x, q.y, q.z};
    float r[4];
    LabanLevelTurnProduct(r, t, v, 4);
    const LabanQuaternion result = {r[0], r[1], r[2], r[3]};
    return result;
}

void LabanLevelTurnBy(float *const turn, const float change) {
    /* (cos, sin) of the half angle 2·atan(u) from its half's tangent u = change/4. */
    const float u = 0.25f * change;
    const float u2 = u * u;
    turn[0] = 1.0f - u2;
    turn[1] = u + u;
    LabanVectorMultiplyBy(turn, 1.0f / (1.0f + u2), 2);
}

LABAN_NOINLINE void LabanLevelTurnTo(float *const turn, const float angle) {
    /* The turn by x = angle/2^k, |x| <= 1/16, doubled k times ((w + iz)² turns twice as
     * far): LabanLevelTurnBy of 4·tan(x/4) = x (1 + x²/48), within x⁴/3840 (4e-9) of it.
     * An infinity stops halving and gives NaN. */
    float x = angle;
    uint8_t doublings = 0;
    while ((x > 0.0625f || x < -0.0625f) && doublings < 128u) {
        x *= 0.5f;
        doublings++;
    }
    LabanLevelTurnBy(turn, x * (1.0f + x * x * (1.0f / 48.0f)));
    for (; doublings > 0u; doublings--) {
        float twice[2];
        LabanLevelTurnProduct(twice, turn, turn, 2);
        turn[0] = twice[0];
        turn[1] = twice[1];
    }
}

LabanQuaternion LabanLevelTurn(const float angle) {
    float turn[2];
    LabanLevelTurnTo(turn, angle);
    const LabanQuaternion q = {turn[0], 0.0f, 0.0f, turn[1]};
    return q;
}

float LabanLevelAtan2(const float y, const float x) {
    return LabanAngleAtan2(y, x) * LABAN_RADIANS_PER_DEGREE;
}

LABAN_NOINLINE float LabanLevelClamp(const float x, const float limit) {
    return x > limit ? limit : (x < -limit ? -limit : x);
}

void LabanLevelDerive(float *const out, const float *const settings, const uint8_t *const table, const uint8_t n) {
    /* by 1 (exact), 1/2, LabanRadiansFromDegrees' factor or 1/100 */
    static const float scale[4] LABAN_FLASH = {1.0f, 0.5f, LABAN_RADIANS_PER_DEGREE, 0.01f};
    for (uint8_t i = 0; i < n; i++) {
        const unsigned entry = LABAN_FLASH_BYTE(&table[i]);
        const unsigned kind = entry & 15u;
        float x = settings[entry >> 4] * LABAN_FLASH_FLOAT(&scale[kind & LABAN_LEVEL_PERCENT]);
        if (kind & LABAN_LEVEL_SQUARE) {
            x *= x;
        }
        out[i] = kind & LABAN_LEVEL_RATE ? LabanLevelRate(x) : x;
    }
}

float LabanLevelRate(const float timeConstant) { return timeConstant > 0.0f ? 1.0f / timeConstant : (float)INFINITY; }

LABAN_NOINLINE float LabanLevelSteadyGain(const float dt, const float rate) {
    return dt * rate < 1.0f ? dt * rate : 1.0f;
}

LABAN_NOINLINE float LabanLevelGain(const float dt, const float rate, const float count, bool *const startUp) {
    const float steady = LabanLevelSteadyGain(dt, rate);
    const bool averaging = (count + 1.0f) * steady < 1.0f;
    if (startUp != NULL) {
        *startUp = averaging;
    }
    return averaging ? 1.0f / (count + 1.0f) : steady;
}
