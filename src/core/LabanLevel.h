/**
 * @file LabanLevel.h
 * @brief Rotations that level a frame and turn it about the vertical: the pieces
 *        that Laban's estimators (LabanFilter, LabanSmoothFilter) share.
 *
 * Frames: a vector v given in some frame F with Z meant to be Up; the quaternions
 * rotate F onto a level frame (Z = Up) and turn frames about Up. Angles in radians.
 * A turn about Up (cos(a/2), 0, 0, sin(a/2)) is kept as its two numbers (w, z).
 */
#ifndef LABAN_LEVEL_H
#define LABAN_LEVEL_H

#include <stddef.h>
#include <stdint.h>

#include "LabanMath.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * The smallest rotation turning the direction of v (float[3]) onto +Z, about a
 * horizontal axis: q = (|v| + v_z, v_y, -v_x, 0) / sqrt(2 |v| (|v| + v_z)) (float[4]),
 * and through `correction` (float[2], nullable) the small-angle rotation vector
 * (v_y, -v_x) / |v| (rad, its z is 0). A zero v, or one pointing (nearly) straight
 * down, gives the identity, leaves `correction` unchanged and returns false.
 */
bool LabanLevelUprightTo(float *q, const float *v, float *correction);

/** LabanLevelUprightTo for structs (`correction` nullable, its z set to 0). */
LabanQuaternion LabanLevelUpright(LabanVector3 v, LabanVector3 *correction);

/**
 * turn ⊗ q for a turn about Up, turn = (w, z) = (cos(a/2), sin(a/2)), into out (may not
 * alias q): q a quaternion (n = 4: w, x, y, z) or another turn about Up (n = 2: w, z).
 * out[i] = w·q[i] ∓ z·q[n-1-i], - in the first half; for n = 2 also the complex product
 * (w + i z)(q[0] + i q[1]), a 2-vector turned by an angle with that cosine and sine.
 */
void LabanLevelTurnProduct(float *out, const float *turn, const float *q, size_t n);

/** turn ⊗ q for a turn about Up, turn = (cos(a/2), 0, 0, sin(a/2)): 8 products. */
LabanQuaternion LabanLevelTurnAboutUp(LabanQuaternion turn, LabanQuaternion q);

/**
 * The turn by `angle` (rad, counter-clockwise seen from above) about Up, as (w, z) in
 * turn[0..1]: the half angle's cosine and sine, without a trigonometric function (the
 * turn by angle/2^k from LabanLevelTurnBy, doubled k times: within about 2^k·6e-8 rad,
 * 4e-6 rad at π).
 */
void LabanLevelTurnTo(float *turn, float angle);

/**
 * The turn about Up, (w, z) in turn[0..1], by 4·atan(change/4) (change in rad): within
 * change³/48 of a turn by `change` (3e-5 rad at 10°), unit length without a square
 * root: (1 - u², 2u) / (1 + u²), u = change/4. A correction by the error measure
 * 4·tan(e/4) of an angle e turns by e itself.
 */
void LabanLevelTurnBy(float *turn, float change);

/** The turn by `angle` (rad) about Up as a quaternion (w, 0, 0, z). */
LabanQuaternion LabanLevelTurn(float angle);

/** atan2(y, x) in rad, every quadrant (LabanAngleAtan2 in degrees, scaled; no libm call). */
float LabanLevelAtan2(float y, float x);

/** x clamped to [-limit, limit] (limit >= 0; INFINITY for none): the estimators' limits share it. */
float LabanLevelClamp(float x, float limit);

/** What LabanLevelDerive does to a setting, in this order (bits of a table entry's low nibble). */
#define LABAN_LEVEL_HALF 1u    /**< x / 2 */
#define LABAN_LEVEL_RADIANS 2u /**< degrees -> radians */
#define LABAN_LEVEL_PERCENT 3u /**< % -> fraction (the two bits together) */
#define LABAN_LEVEL_SQUARE 4u  /**< x² */
#define LABAN_LEVEL_RATE 8u    /**< LabanLevelRate(x) */
/** A table entry: the setting's index among the settings' floats, and what to do to it. */
#define LABAN_LEVEL_ENTRY(index, kind) ((uint8_t)(((index) << 4) | (kind)))

/**
 * Constants derived from settings by a table (LabanFilterSetSettings,
 * LabanStillnessSetSettings): out[i] from the float settings[table[i] >> 4], scaled as
 * table[i]'s low nibble says (LABAN_LEVEL_HALF, _RADIANS or _PERCENT, then _SQUARE, then
 * _RATE), for i < n; table is in flash (LABAN_FLASH). settings is a struct of floats only,
 * read as float[].
 */
void LabanLevelDerive(float *out, const float *settings, const uint8_t *table, uint8_t n);

/** The rate of a first-order low-pass filter, 1/τ (1/s) for a time constant τ > 0 (s), else INFINITY. */
float LabanLevelRate(float timeConstant);

/** Gain of a first-order low-pass filter past its start-up: dt·rate (rate = 1/τ, 1/s), at most 1. */
float LabanLevelSteadyGain(float dt, float rate);

/**
 * Gain of a first-order low-pass filter: dt·rate (rate = 1/τ, 1/s), at most 1, but
 * never below 1/(n+1), so that the first n samples are averaged (start-up). No
 * division once the start-up is over. *startUp (nullable) says whether 1/(n+1) won.
 */
float LabanLevelGain(float dt, float rate, float count, bool *startUp);

#ifdef __cplusplus
}
#endif

#endif
