/**
 * @file LabanQuaternion.c
 * @brief Quaternion products, rotations and ZYX Euler angles.
 */
#include "LabanQuaternion.h"

#include "LabanAngle.h"
#include "LabanVector.h"

/* Out of line, not inline: the estimators call these from many places, and on the
 * ATmega328P every float operation is a call with its register moves (the host's
 * build inlines them across files, IPO). */
LabanQuaternion LabanQuaternionMultiply(const LabanQuaternion a, const LabanQuaternion b) {
    LabanQuaternion q; /* four floats in a row (w, x, y, z): the product's one formula */
    LabanVectorMultiply(&q.w, &a.w, &b.w);
    return q;
}

LabanVector3 LabanQuaternionRotate(const LabanQuaternion q, const LabanVector3 v) {
    /* v' = v + 2w (u × v) + 2 u × (u × v), with u the vector part. */
    const LabanVector3 u = LabanVector3Make(q.x, q.y, q.z);
    const LabanVector3 t = LabanVector3Scale(LabanVector3Cross(u, v), 2.0f);
    return LabanVector3Add(LabanVector3Add(v, LabanVector3Scale(t, q.w)), LabanVector3Cross(u, t));
}

LabanVector3 LabanQuaternionRotateInverse(const LabanQuaternion q, const LabanVector3 v) {
    return LabanQuaternionRotate(LabanQuaternionConjugate(q), v);
}

bool LabanQuaternionNormalise(const LabanQuaternion q, LabanQuaternion *const unit) {
    if (!isfinite(q.w) || !isfinite(q.x) || !isfinite(q.y) || !isfinite(q.z)) {
        return false;
    }
    const float norm = sqrtf(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    if (!(norm > 1e-30f) || !isfinite(norm)) {
        return false;
    }
    const float inverse = 1.0f / norm;
    unit->w = q.w * inverse;
    unit->x = q.x * inverse;
    unit->y = q.y * inverse;
    unit->z = q.z * inverse;
    return true;
}

LabanEuler LabanQuaternionToEuler(const LabanQuaternion q) {
    /* LabanAngle's atan2 (degrees, no libm: the same bits on the host and the AVR, and
     * on the AVR no atan2, asin and their tables linked in); pitch = asin(s) written as
     * atan2(s, sqrt((1 - s)(1 + s))), which keeps its precision near ±90°. Roll and yaw
     * take atan2(a, 1/2 - b) for atan2(2a, 1 - 2b): halving both is exact (a power of
     * two; LabanAngleAtan2 only compares, adds and divides them), so the same bits for
     * four multiplications fewer; y² is shared. */
    LabanEuler euler;
    const float yy = q.y * q.y;
    const float roll = LabanAngleAtan2(q.w * q.x + q.y * q.z, 0.5f - (q.x * q.x + yy));
    euler.roll = roll >= 180.0f ? roll - 360.0f : roll;
    float sinPitch = 2.0f * (q.w * q.y - q.x * q.z);
    sinPitch = sinPitch > 1.0f ? 1.0f : (sinPitch < -1.0f ? -1.0f : sinPitch);
    euler.pitch = LabanAngleAtan2(sinPitch, sqrtf((1.0f - sinPitch) * (1.0f + sinPitch)));
    const float yaw = LabanAngleAtan2(q.w * q.z + q.x * q.y, 0.5f - (yy + q.z * q.z));
    /* -yaw is within [-180, 180]: into [0, 360) as LabanWrap360 does, without its fmodf. */
    const float heading = yaw <= 0.0f ? -yaw : 360.0f - yaw;
    euler.heading = heading >= 360.0f ? 0.0f : heading;
    return euler;
}

LabanQuaternion LabanQuaternionFromEuler(const LabanEuler euler) {
    /* Half angles' sines and cosines by LabanAngle (degrees, no libm: the same bits on
     * the host and the ATmega328P). */
    float cr, sr, cp, sp, cy, sy;
    LabanAngleSinCos(0.5f * euler.roll, &sr, &cr);
    LabanAngleSinCos(0.5f * euler.pitch, &sp, &cp);
    LabanAngleSinCos(-0.5f * euler.heading, &sy, &cy);
    LabanQuaternion q;
    q.w = cr * cp * cy + sr * sp * sy;
    q.x = sr * cp * cy - cr * sp * sy;
    q.y = cr * sp * cy + sr * cp * sy;
    q.z = cr * cp * sy - sr * sp * cy;
    return q;
}

static LabanQuaternion QuaternionFromRow(const float *const rows, const size_t index) {
    LabanQuaternion q = {rows[4 * index], rows[4 * index + 1], rows[4 * index + 2], rows[4 * index + 3]};
    return q;
}

void LabanQuaternionToEulerMany(const float *const quaternions, const size_t count, float *const euler,
                                uint8_t *const valid) {
    for (size_t index = 0; index < count; index++) {
        LabanQuaternion unit;
        const bool ok = LabanQuaternionNormalise(QuaternionFromRow(quaternions, index), &unit);
        const LabanEuler angles = ok ? LabanQuaternionToEuler(unit) : (LabanEuler){0.0f, 0.0f, 0.0f};
        euler[3 * index + 0] = angles.roll;
        euler[3 * index + 1] = angles.pitch;
        euler[3 * index + 2] = angles.heading;
        if (valid != NULL) {
            valid[index] = ok ? 1u : 0u;
        }
    }
}

void LabanQuaternionMultiplyMany(const float *const a, const size_t aStride, const float *const b,
                                 const size_t bStride, const size_t count, float *const out) {
    for (size_t index = 0; index < count; index++) {
        const LabanQuaternion q =
            LabanQuaternionMultiply(QuaternionFromRow(a, index * aStride), QuaternionFromRow(b, index * bStride));
        out[4 * index + 0] = q.w;
        out[4 * index + 1] = q.x;
        out[4 * index + 2] = q.y;
        out[4 * index + 3] = q.z;
    }
}

LabanQuaternion LabanQuaternionIntegrateMany(LabanQuaternion q, const float *const rates, const float *const dt,
                                             const size_t dtStride, const size_t count) {
    for (size_t index = 0; index < count; index++) {
        const LabanVector3 rate = LabanVector3FromRow(rates, index);
        const float step = dt[index * dtStride];
        if (LabanVector3IsFinite(rate) && isfinite(step)) {
            q = LabanQuaternionIntegrate(q, rate, step);
        }
    }
    return q;
}

static bool IsRotation(const LabanQuaternion q) {
    const float norm2 = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
    return isfinite(norm2) && norm2 > 0.0f;
}

bool LabanQuaternionError(const LabanQuaternion estimate, const LabanQuaternion reference,
                          LabanOrientationError *const error) {
    if (!IsRotation(estimate) || !IsRotation(reference)) {
        return false;
    }
    const LabanQuaternion e = LabanQuaternionMultiply(estimate, LabanQuaternionConjugate(reference));
    const float w = LabanAbsolute(e.w);
    const float z = LabanAbsolute(e.z);
    const float horizontal = sqrtf(e.x * e.x + e.y * e.y);
    const float level = sqrtf(w * w + z * z);
    const float vector = sqrtf(horizontal * horizontal + z * z);
    /* Each atan2f result in a float variable first (on the AVR libm returns double). */
    const float total = atan2f(vector, w);
    const float heading = atan2f(z, w);
    const float inclination = atan2f(horizontal, level);
    error->total = 2.0f * LabanDegreesFromRadians(total);
    error->heading = 2.0f * LabanDegreesFromRadians(heading);
    error->inclination = 2.0f * LabanDegreesFromRadians(inclination);
    return true;
}

void LabanQuaternionErrorMany(const float *const estimates, const float *const references, const size_t count,
                              float *const errors, uint8_t *const valid) {
    for (size_t index = 0; index < count; index++) {
        LabanOrientationError error = {NAN, NAN, NAN};
        const bool ok = LabanQuaternionError(QuaternionFromRow(estimates, index), QuaternionFromRow(references, index),
                                             &error);
        errors[3 * index + 0] = error.total;
        errors[3 * index + 1] = error.heading;
        errors[3 * index + 2] = error.inclination;
        if (valid != NULL) {
            valid[index] = ok ? 1u : 0u;
        }
    }
}
