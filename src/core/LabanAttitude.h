/**
 * @file LabanAttitude.h
 * @brief Roll and pitch from the accelerometer, and compass heading from the
 *        magnetometer, for a sensor at rest (no fusion: see the estimators).
 *
 * Inputs are in the body frame B (LabanConvention.h): accelerometer in m/s² (any
 * unit works: only its direction is used), magnetometer in µT (calibrated and
 * mapped into B; only its direction is used). Results are in degrees.
 *
 * Roll and pitch are the ZYX Euler angles of a static sensor:
 *     roll  = atan2(Ay, Az)                     in [-180, 180)
 *     pitch = atan2(-Ax, sqrt(Ay² + Az²))       in [-90, 90]
 * The pitch formula is the seed's atan(-Ax / sqrt(Ay² + Az²)) exactly. The seed's
 * roll atan(Ay / sqrt(Ax² + Az²)) equals this roll when the sensor is turned about
 * X alone (pitch = 0) within ±90°; atan2 extends it to the whole circle and keeps
 * it consistent with the ZYX angles of the estimators' quaternions.
 *
 * Tilt-compensated heading: with u = A/|A| the up direction, the field's horizontal
 * part n = M - (M·u)u points to magnetic north and w = u × M to west, both in B;
 *     heading = atan2(-w_x, n_x) + declination, wrapped into [0, 360).
 * Level, this is the seed's atan2(My, Mx) (LabanAttitudeLevelHeading).
 *
 * Degenerate input (a zero or non-finite vector, a field parallel to gravity, a
 * non-finite declination) returns a status other than LABAN_ATTITUDE_OK and
 * leaves the outputs untouched: never a NaN.
 */
#ifndef LABAN_ATTITUDE_H
#define LABAN_ATTITUDE_H

#include <stddef.h>
#include <stdint.h>

#include "LabanConfig.h"
#include "LabanMath.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Result of an attitude function. */
typedef enum LABAN_ENUM {
    LABAN_ATTITUDE_OK = 0,
    LABAN_ATTITUDE_INVALID_ACCELEROMETER = 1, /**< zero, NaN or infinite accelerometer vector */
    LABAN_ATTITUDE_INVALID_MAGNETOMETER = 2,  /**< zero, NaN or infinite magnetometer vector */
    LABAN_ATTITUDE_FIELD_ALONG_GRAVITY = 3,   /**< field (nearly) parallel to gravity: no horizontal part */
    LABAN_ATTITUDE_INVALID_DECLINATION = 4,   /**< NaN or infinite declination */
} LabanAttitudeStatus;

/**
 * Smallest horizontal part of the field, as a fraction of its magnitude, for which
 * a heading is computed: 1e-3, i.e. the field within 0.057° of the vertical is
 * refused. Near the magnetic poles (dip above 89.9°) no compass works.
 */
#define LABAN_ATTITUDE_MIN_HORIZONTAL_FRACTION 1e-3f

/** Roll and pitch in degrees (ZYX Euler angles, LabanConvention.h). */
typedef struct {
    float roll;  /**< degrees, [-180, 180) */
    float pitch; /**< degrees, [-90, 90] */
} LabanRollPitch;

/** Roll and pitch from an accelerometer reading at rest (body frame, m/s²). */
LabanAttitudeStatus LabanAttitudeRollPitch(LabanVector3 accelerometer, LabanRollPitch *rollPitch);

/**
 * Tilt-compensated compass heading in degrees [0, 360) from accelerometer (m/s²)
 * and magnetometer (µT), both in the body frame, plus a declination in degrees
 * (east positive; 0 gives magnetic heading).
 */
LabanAttitudeStatus LabanAttitudeHeading(LabanVector3 accelerometer, LabanVector3 magnetometer, float declination,
                                         float *heading);

/**
 * The seed's heading for a level sensor: atan2(My, Mx) + declination in degrees,
 * wrapped into [0, 360). Wrong as soon as the sensor tilts; kept for comparison.
 */
LabanAttitudeStatus LabanAttitudeLevelHeading(LabanVector3 magnetometer, float declination, float *heading);

/**
 * Batch roll and pitch: accelerometer count×3 (m/s²) in, rollPitch count×2
 * (degrees) out, status count (LabanAttitudeStatus, nullable). Rows with a status
 * other than OK are written as 0.
 */
void LabanAttitudeRollPitchMany(const float *accelerometer, size_t count, float *rollPitch, uint8_t *status);

/**
 * Batch tilt-compensated heading: accelerometer and magnetometer count×3 in,
 * heading count (degrees) out, status count (nullable). Rows with a status other
 * than OK are written as 0.
 */
void LabanAttitudeHeadingMany(const float *accelerometer, const float *magnetometer, size_t count,
                              float declination, float *heading, uint8_t *status);

/** Batch level heading (the seed's formula); layout as LabanAttitudeHeadingMany. */
void LabanAttitudeLevelHeadingMany(const float *magnetometer, size_t count, float declination, float *heading,
                                   uint8_t *status);

#ifdef __cplusplus
}
#endif

#endif
