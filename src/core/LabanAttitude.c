/**
 * @file LabanAttitude.c
 * @brief Roll, pitch and heading of a static sensor.
 */
#include "LabanAttitude.h"

#include <float.h>

#include "LabanAngle.h"
#include "LabanVector.h"

/* True for a square norm that a vector with an angle has: positive and finite (false
 * for zero, NaN and infinite vectors, and for those whose square overflows). */
static bool Usable(const float norm2) { return norm2 > 0.0f && norm2 <= FLT_MAX; }

LabanAttitudeStatus LabanAttitudeRollPitch(const LabanVector3 accelerometer, LabanRollPitch *const rollPitch) {
    /* atan2 takes the vector as it is: no unit vector needed. */
    const float across2 = accelerometer.y * accelerometer.y + accelerometer.z * accelerometer.z;
    if (!Usable(accelerometer.x * accelerometer.x + across2)) {
        return LABAN_ATTITUDE_INVALID_ACCELEROMETER;
    }
    const float roll = LabanAngleAtan2(accelerometer.y, accelerometer.z);
    rollPitch->roll = roll >= 180.0f ? roll - 360.0f : roll; /* atan2 gives [-180, 180]: keep [-180, 180) */
    rollPitch->pitch = LabanAngleAtan2(-accelerometer.x, sqrtf(across2));
    return LABAN_ATTITUDE_OK;
}

/* Heading from the x components of the north (n) and west (w) directions in the body
 * frame, any common positive scale. */
static float HeadingFromNorthWest(const float northX, const float westX, const float declination) {
    return LabanWrap360(LabanAngleAtan2(-westX, northX) + declination);
}

LabanAttitudeStatus LabanAttitudeHeading(const LabanVector3 accelerometer, const LabanVector3 magnetometer,
                                         const float declination, float *const heading) {
    float a[3] = {accelerometer.x, accelerometer.y, accelerometer.z};
    float m[3] = {magnetometer.x, magnetometer.y, magnetometer.z};
    float a2 = LabanVectorDot(a, a, 3);
    float m2 = LabanVectorDot(m, m, 3);
    if (!Usable(a2)) {
        return LABAN_ATTITUDE_INVALID_ACCELEROMETER;
    }
    if (!Usable(m2)) {
        return LABAN_ATTITUDE_INVALID_MAGNETOMETER;
    }
    if (!isfinite(declination)) {
        return LABAN_ATTITUDE_INVALID_DECLINATION;
    }
    /* The products below reach |a|²|m|² (1e30 here): beyond, or far below, the unit
     * vectors take the vectors' place. */
    if (!(a2 * m2 >= 1e-30f && a2 * m2 <= 1e30f)) {
        const float toUnit[2] = {1.0f / sqrtf(a2), 1.0f / sqrtf(m2)};
        for (size_t i = 0; i < 3; i++) {
            a[i] *= toUnit[0];
            m[i] *= toUnit[1];
        }
        a2 = LabanVectorDot(a, a, 3);
        m2 = LabanVectorDot(m, m, 3);
    }
    /* With u = a/|a| and f = m/|m|: west = u × f and north = f - (f·u)u = west × u, so
     * |north| = |west| = |a × m| / (|a||m|); times |a|²|m| (a positive scale, which atan2
     * ignores) the x components of north and west are ((a × m) × a)_x and |a| (a × m)_x. */
    float west[3];
    LabanVectorCross(west, a, m);
    const float fraction = LABAN_ATTITUDE_MIN_HORIZONTAL_FRACTION;
    if (LabanVectorDot(west, west, 3) < fraction * fraction * a2 * m2) {
        return LABAN_ATTITUDE_FIELD_ALONG_GRAVITY;
    }
    const float northX = west[1] * a[2] - west[2] * a[1];
    *heading = HeadingFromNorthWest(northX, sqrtf(a2) * west[0], declination);
    return LABAN_ATTITUDE_OK;
}

LabanAttitudeStatus LabanAttitudeLevelHeading(const LabanVector3 magnetometer, const float declination,
                                              float *const heading) {
    const float horizontal2 = magnetometer.x * magnetometer.x + magnetometer.y * magnetometer.y;
    const float norm2 = horizontal2 + magnetometer.z * magnetometer.z;
    if (!Usable(norm2)) {
        return LABAN_ATTITUDE_INVALID_MAGNETOMETER;
    }
    if (!isfinite(declination)) {
        return LABAN_ATTITUDE_INVALID_DECLINATION;
    }
    const float fraction = LABAN_ATTITUDE_MIN_HORIZONTAL_FRACTION;
    if (horizontal2 < fraction * fraction * norm2) {
        return LABAN_ATTITUDE_FIELD_ALONG_GRAVITY;
    }
    /* Level: up = +Z, so north = (Mx, My, 0) and west = (-My, Mx, 0). */
    *heading = HeadingFromNorthWest(magnetometer.x, -magnetometer.y, declination);
    return LABAN_ATTITUDE_OK;
}

static void StoreStatus(uint8_t *const status, const size_t index, const LabanAttitudeStatus value) {
    if (status != NULL) {
        status[index] = (uint8_t)value;
    }
}

void LabanAttitudeRollPitchMany(const float *const accelerometer, const size_t count, float *const rollPitch,
                                uint8_t *const status) {
    for (size_t index = 0; index < count; index++) {
        LabanRollPitch angles = {0.0f, 0.0f};
        const LabanAttitudeStatus result =
            LabanAttitudeRollPitch(LabanVector3FromRow(accelerometer, index), &angles);
        rollPitch[2 * index + 0] = angles.roll;
        rollPitch[2 * index + 1] = angles.pitch;
        StoreStatus(status, index, result);
    }
}

void LabanAttitudeHeadingMany(const float *const accelerometer, const float *const magnetometer, const size_t count,
                              const float declination, float *const heading, uint8_t *const status) {
    for (size_t index = 0; index < count; index++) {
        float value = 0.0f;
        const LabanAttitudeStatus result =
            LabanAttitudeHeading(LabanVector3FromRow(accelerometer, index),
                                 LabanVector3FromRow(magnetometer, index), declination, &value);
        heading[index] = value;
        StoreStatus(status, index, result);
    }
}

void LabanAttitudeLevelHeadingMany(const float *const magnetometer, const size_t count, const float declination,
                                   float *const heading, uint8_t *const status) {
    for (size_t index = 0; index < count; index++) {
        float value = 0.0f;
        const LabanAttitudeStatus result =
            LabanAttitudeLevelHeading(LabanVector3FromRow(magnetometer, index), declination, &value);
        heading[index] = value;
        StoreStatus(status, index, result);
    }
}
