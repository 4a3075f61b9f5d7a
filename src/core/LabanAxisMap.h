/**
 * @file LabanAxisMap.h
 * @brief Signed axis permutations: how a sensor's own axes sit in the body frame.
 *
 * The magnetometer on a GY-271, GY-87 or a home-made board rarely has its axes
 * printed the same way as the MPU6050's. A map says, for each body axis, which
 * sensor axis it is and with what sign:
 *     body[i] = sign(axis[i]) · sensor[|axis[i]| - 1]
 * so {+1, +2, +3} is the identity and {+2, -1, +3} means body X = sensor Y,
 * body Y = -sensor X, body Z = sensor Z. Units pass through unchanged.
 */
#ifndef LABAN_AXIS_MAP_H
#define LABAN_AXIS_MAP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "LabanMath.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A signed permutation; see the file comment. */
typedef struct {
    int8_t axis[3]; /**< ±1, ±2 or ±3 for body X, Y, Z; each sensor axis used once */
} LabanAxisMap;

/** The identity map {+1, +2, +3}. */
extern const LabanAxisMap LabanAxisMapIdentity;
/** The identity map as an initializer (for a table in flash). */
#define LABAN_AXIS_MAP_IDENTITY {{1, 2, 3}}

/** True when the map is a signed permutation (each of 1, 2, 3 used once). */
bool LabanAxisMapIsValid(const LabanAxisMap *map);

/** A sensor-frame vector in the body frame. */
LabanVector3 LabanAxisMapToBody(const LabanAxisMap *map, LabanVector3 sensor);

/** A body-frame vector in the sensor frame (the inverse map). */
LabanVector3 LabanAxisMapToSensor(const LabanAxisMap *map, LabanVector3 body);

/** Batch LabanAxisMapToBody over count×3 rows; `body` may alias `sensor`. */
void LabanAxisMapToBodyMany(const LabanAxisMap *map, const float *sensor, size_t count, float *body);

/** Batch LabanAxisMapToSensor over count×3 rows; `sensor` may alias `body`. */
void LabanAxisMapToSensorMany(const LabanAxisMap *map, const float *body, size_t count, float *sensor);

/**
 * A chip's three counts times `scale` (the sensor's unit per count), in the body frame:
 * body[i] = sign(axis[i]) · counts[|axis[i]| - 1] · scale: LabanAxisMapToBody of the
 * scaled counts. `map` NULL: the counts in their own order (no map). The firmware's path
 * from a reading's counts to its physical value.
 */
void LabanAxisMapScaleCounts(const LabanAxisMap *map, const int16_t *counts, float scale, float *body);

#ifdef __cplusplus
}
#endif

#endif
