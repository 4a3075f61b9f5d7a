/**
 * @file LabanQuaternion.h
 * @brief Unit quaternions (body -> Earth, North-West-Up, scalar first) and their
 *        ZYX Euler angles: roll, pitch and compass heading in degrees.
 *
 * Conventions (LabanConvention.h): q rotates a body-frame vector into the Earth
 * frame, v_E = q ⊗ v_B ⊗ q*. The ZYX angles satisfy R = Rz(yaw)·Ry(pitch)·Rx(roll)
 * and heading = -yaw wrapped into [0, 360):
 *     roll    = atan2(2(w·x + y·z), 1 - 2(x² + y²))
 *     pitch   = asin(2(w·y - x·z))           (argument clamped to [-1, 1])
 *     yaw     = atan2(2(w·z + x·y), 1 - 2(y² + z²))
 */
#ifndef LABAN_QUATERNION_H
#define LABAN_QUATERNION_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "LabanMath.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Roll, pitch and heading in degrees (ZYX; heading clockwise from north). */
typedef struct {
    float roll;    /**< degrees, [-180, 180) */
    float pitch;   /**< degrees, [-90, 90] */
    float heading; /**< degrees, [0, 360) */
} LabanEuler;

/** The identity rotation (1, 0, 0, 0). */
static inline LabanQuaternion LabanQuaternionIdentity(void) {
    LabanQuaternion q = {1.0f, 0.0f, 0.0f, 0.0f};
    return q;
}

/** Hamilton product a ⊗ b (apply b first, then a): 16 products, 12 sums. */
LabanQuaternion LabanQuaternionMultiply(LabanQuaternion a, LabanQuaternion b);

/** Conjugate (the inverse of a unit quaternion). */
static inline LabanQuaternion LabanQuaternionConjugate(const LabanQuaternion q) {
    LabanQuaternion c = {q.w, -q.x, -q.y, -q.z};
    return c;
}

/** v rotated by the unit quaternion q (body -> Earth for Laban's quaternions): 18 products, 12 sums. */
LabanVector3 LabanQuaternionRotate(LabanQuaternion q, LabanVector3 v);

/** v rotated by the inverse of q (Earth -> body for Laban's quaternions). */
LabanVector3 LabanQuaternionRotateInverse(LabanQuaternion q, LabanVector3 v);

/**
 * Unit quaternion along q. Returns false and leaves *unit untouched when q is
 * not finite or has zero norm.
 */
bool LabanQuaternionNormalise(LabanQuaternion q, LabanQuaternion *unit);


/**
 * q ⊗ exp(rate·dt/2): a body-frame rate (rad/s) integrated over dt (s). The
 * exponential is expanded to second order and the product renormalised by one Newton
 * step for 1/|q| (no square root, no division while |q| stays near 1); exact to
 * float precision for rotations below 0.1 rad per step.
 */
static inline LabanQuaternion LabanQuaternionIntegrate(const LabanQuaternion q, const LabanVector3 rate, const float dt) {
    const LabanVector3 half = LabanVector3Scale(rate, 0.5f * dt);
    const float angle2 = 4.0f * LabanVector3Dot(half, half);
    const float s = 1.0f - angle2 / 24.0f;
    const LabanQuaternion delta = {1.0f - angle2 / 8.0f, half.x * s, half.y * s, half.z * s};
    LabanQuaternion r = LabanQuaternionMultiply(q, delta);
    const float norm2 = r.w * r.w + r.x * r.x + r.y * r.y + r.z * r.z;
    if (!(LabanAbsolute(norm2 - 1.0f) < 0.01f)) {
        LabanQuaternion unit;
        return LabanQuaternionNormalise(r, &unit) ? unit : q;
    }
    const float scale = 1.5f - 0.5f * norm2;
    r.w *= scale;
    r.x *= scale;
    r.y *= scale;
    r.z *= scale;
    return r;
}

/**
 * Batch: `start` turned by the body-frame rates count×3 (rad/s), each over
 * dt[k·dtStride] (s); returns the final orientation. Non-finite rates or dt are skipped.
 */
LabanQuaternion LabanQuaternionIntegrateMany(LabanQuaternion start, const float *rates, const float *dt,
                                             size_t dtStride, size_t count);

/** ZYX Euler angles (degrees) of a unit quaternion. */
LabanEuler LabanQuaternionToEuler(LabanQuaternion q);

/** Unit quaternion of ZYX Euler angles in degrees (heading clockwise from north). */
LabanQuaternion LabanQuaternionFromEuler(LabanEuler euler);

/**
 * Batch Euler angles: quaternions count×4 (w, x, y, z) in, euler count×3 (roll,
 * pitch, heading in degrees) out, valid count (1, or 0 for a zero or non-finite
 * quaternion, whose row is written as 0; nullable). Quaternions are normalised
 * first.
 */
void LabanQuaternionToEulerMany(const float *quaternions, size_t count, float *euler, uint8_t *valid);

/** Orientation error of an estimate against a reference, degrees. */
typedef struct {
    float total;       /**< the whole error rotation's angle */
    float heading;     /**< its part about the Earth's Up */
    float inclination; /**< its part about a horizontal axis (tilt) */
} LabanOrientationError;

/**
 * The error of `estimate` against `reference` (both body -> the same Earth frame with Up
 * third; BROAD's definition): e = estimate ⊗ reference⁻¹, total = 2·atan2(|e_xyz|, |e_w|),
 * heading = 2·atan2(|e_z|, |e_w|), inclination = 2·atan2(|e_xy|, |(e_w, e_z)|). These
 * equal the benchmark's 2·acos(|e_w|), 2·atan(|e_z/e_w|), 2·acos(sqrt(e_w² + e_z²)) for
 * unit quaternions, need no normalisation and keep float32's precision near zero error
 * (acos would lose it there). Returns false, leaving *error untouched, when either
 * quaternion is zero or not finite.
 */
bool LabanQuaternionError(LabanQuaternion estimate, LabanQuaternion reference, LabanOrientationError *error);

/**
 * Batch errors: estimates and references count×4 in, errors count×3 (total, heading,
 * inclination, degrees) out, valid count (1, or 0 where a quaternion was zero or not
 * finite and the row is written as NaN).
 */
void LabanQuaternionErrorMany(const float *estimates, const float *references, size_t count, float *errors,
                              uint8_t *valid);

/**
 * Batch products out[k] = a[k·aStride] ⊗ b[k·bStride] (rows of 4; a stride of 0
 * repeats one quaternion). `out` may not alias the inputs.
 */
void LabanQuaternionMultiplyMany(const float *a, size_t aStride, const float *b, size_t bStride, size_t count,
                                 float *out);

#ifdef __cplusplus
}
#endif

#endif
