/**
 * @file LabanKalman2.h
 * @brief The seed's two-state Kalman filter ("kalman2"), written with the seed's
 *        closed-form element expressions (no matrix library).
 *
 * State x = [position, velocity]; control u = acceleration; measurement z =
 * position. Units are the caller's, consistently: if position is in degrees,
 * velocity is in °/s, u in °/s², q1 and r in deg², q2 in (deg/s)², dt in s.
 *
 *   A = [[1, dt], [0, 1]],  B = [dt²/2, dt],  H = [1, 0],  Q = diag(q1, q2),  R = r
 *
 * Prediction (seed 2.3.1):
 *   x1 <- x1 + dt·x2 + dt²/2·u,   x2 <- x2 + dt·u
 *   P  <- A P Aᵀ + Q:
 *     P11 <- P11 + dt·(P12 + P21) + dt²·P22 + q1   (the seed's 2·dt·P21: P is symmetric)
 *     P12 <- P12 + dt·P22
 *     P21 <- P21 + dt·P22
 *     P22 <- P22 + q2
 * Gain (seed 2.3.2):  K1 = P11 / (P11 + R),  K2 = P21 / (P11 + R)
 * Update (seed 2.3.3): y = z - x1;  x1 += K1·y;  x2 += K2·y;  P <- (I - K H) P:
 *     P11 <- (1 - K1)·P11,   P12 <- (1 - K1)·P12,
 *     P21 <- P21 - K2·P11,   P22 <- P22 - K2·P12
 * with 1 - K1 evaluated as R / (P11 + R) and P21 - K2·P11 as (1 - K1)·P21, the same
 * values without float32 cancellation when R << P11; the three quotients share one
 * division, 1 / (P11 + R).
 *
 * The seed's notes: R -> 0 gives K1 -> 1 (trust the measurement); R -> infinity
 * gives K1 -> 0 (trust the prediction); Q keeps P from collapsing to 0, for with
 * P = 0 the gain is 0 and measurements are ignored.
 *
 * The state struct is plain data: copying it saves the filter, copying it back
 * restores it.
 */
#ifndef LABAN_KALMAN2_H
#define LABAN_KALMAN2_H

#include <stdbool.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Noise settings; LabanKalman2DefaultSettings holds the documented defaults. */
typedef struct {
    /**
     * q1: process noise added to the position variance at each prediction, in
     * position² (e.g. deg²). Larger: the filter follows measurements more closely.
     * Default: 0.001 (deg², the common Arduino angle-filter value).
     */
    float q1;
    /**
     * q2: process noise added to the velocity variance at each prediction, in
     * velocity² (e.g. (deg/s)²). Larger: velocity adapts faster to measured motion.
     * Default: 0.003.
     */
    float q2;
    /**
     * r: measurement noise variance, in position² (e.g. deg²). Larger: the filter
     * trusts its prediction more and smooths more. Default: 0.03.
     */
    float r;
} LabanKalman2Settings;

/** Documented defaults (see each field). */
extern const LabanKalman2Settings LabanKalman2DefaultSettings;

/** Filter state: plain data, stack-allocatable, copied to save and restore. */
typedef struct {
    LabanKalman2Settings settings;
    float x[2];    /**< [position, velocity] */
    float p[2][2]; /**< covariance, rows: p[0][1] is P12 */
} LabanKalman2;

/** What one update did, returned by value. */
typedef struct {
    bool updated;     /**< false when z was not finite (no measurement: prediction only) */
    float gain[2];    /**< K1, K2 */
    float innovation; /**< z - x1 before the update, position units */
    float innovationVariance; /**< P11 + R, position² */
} LabanKalman2Diagnostics;

/**
 * What a prediction computes from dt alone: dt (s), dt² (s²) and dt²/2 (s²). A caller
 * whose dt repeats makes it once (LabanKalman2StepMake) and predicts with it
 * (LabanKalman2PredictStep): the same numbers as LabanKalman2Predict, two products fewer.
 */
typedef struct {
    float dt;      /**< s */
    float dt2;     /**< dt², s² */
    float halfDt2; /**< dt²/2, s² */
} LabanKalman2Step;

/** Initialises the filter with settings, initial state [x0, v0] and covariance p0 (rows). */
void LabanKalman2Initialise(LabanKalman2 *filter, const LabanKalman2Settings *settings, float position,
                            float velocity, const float covariance[2][2]);

/** Replaces the noise settings without touching state or covariance. */
void LabanKalman2SetSettings(LabanKalman2 *filter, const LabanKalman2Settings *settings);

/**
 * Prediction with control u (acceleration) over dt (s). Returns false and changes
 * nothing when u or dt is not finite or dt is negative.
 */
bool LabanKalman2Predict(LabanKalman2 *filter, float u, float dt);

/**
 * Makes the step for dt (s). Returns false and leaves *step unchanged when dt is not
 * finite or is negative.
 */
bool LabanKalman2StepMake(LabanKalman2Step *step, float dt);

/**
 * LabanKalman2Predict with control u (acceleration) over a step made by
 * LabanKalman2StepMake. Returns false and changes nothing when u is not finite.
 */
bool LabanKalman2PredictStep(LabanKalman2 *filter, float u, const LabanKalman2Step *step);

/** Update with a position measurement z; a non-finite z means "no measurement". */
LabanKalman2Diagnostics LabanKalman2Update(LabanKalman2 *filter, float z);

/*
 * States that share a covariance. P and K do not depend on the states or the
 * measurements' values: filters with the same settings and initial covariance, predicted
 * over the same steps and updated at the same times, have the same P and K at every
 * step. One full filter then carries the covariance, and the others need only their
 * states moved, with its step and its gain: the same numbers as full filters, without
 * the covariance's arithmetic repeated.
 */

/**
 * The prediction of a state [position, velocity] alone, as LabanKalman2PredictStep moves
 * it: x1 <- x1 + dt·x2 + dt²/2·u, x2 <- x2 + dt·u. Returns false and changes nothing
 * when u is not finite.
 */
bool LabanKalman2PredictState(float state[2], float u, const LabanKalman2Step *step);

/**
 * The update of a state [position, velocity] alone with a position measurement z and
 * the gain (K1, K2) of the covariance's filter's update at the same step
 * (LabanKalman2Diagnostics.gain): x += K·(z - x1), as LabanKalman2Update moves it.
 * Returns the innovation z - x1; a non-finite z changes nothing.
 */
float LabanKalman2UpdateState(float state[2], float z, const float gain[2]);

/** Position and velocity. */
void LabanKalman2GetState(const LabanKalman2 *filter, float state[2]);

/** Covariance, rows. */
void LabanKalman2GetCovariance(const LabanKalman2 *filter, float covariance[2][2]);

/**
 * Batch: for each of `count` samples, Predict(u[k], dt[k·dtStride]) then Update(z[k]).
 * dtStride 0 uses dt[0] for every sample. z[k] not finite: prediction only.
 * Outputs (nullable, row-major): state count×2, covariance count×4 (P11, P12, P21, P22),
 * each written after the update of sample k. Returns the number of samples whose
 * prediction was refused (non-finite u or dt, negative dt).
 */
size_t LabanKalman2Run(LabanKalman2 *filter, const float *z, const float *u, const float *dt, size_t dtStride,
                       size_t count, float *state, float *covariance);

#ifdef __cplusplus
}
#endif

#endif
