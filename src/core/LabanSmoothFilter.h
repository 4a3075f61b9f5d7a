/**
 * @file LabanSmoothFilter.h
 * @brief The offline estimator ("smooth"): the laban filter with its corrections
 *        made zero-phase over a whole recording, and the sensors' residual errors
 *        that the recording itself reveals calibrated out.
 *
 * The causal estimator (LabanFilter) lags: its inclination and heading corrections
 * are low-pass filters of what the accelerometer and the magnetometer say about
 * the gyroscope's drift, and a causal low-pass filter follows a drift late by its
 * time constant. Offline, the same filters can run forward and backward in time
 * (a symmetric, zero-phase kernel), and the whole recording can be used to measure
 * what makes the strapdown frame drift in the first place:
 *
 *  1. forward: LabanFilter runs over the recording; its strapdown orientation (the
 *     gyroscope integrated with its bias estimate, body -> an inertial frame I) is
 *     kept, and so is its verdict on each magnetometer sample (disturbed or not);
 *  2. level: the accelerometer turned into I is low-pass filtered by one
 *     first-order stage forward and one backward in time (each
 *     levelTimeConstant/2); the smallest rotation turning the result upright levels
 *     each sample;
 *  3. heading: the heading error of each accepted magnetometer sample in that level
 *     frame is averaged as a unit vector (a circular mean) in a two-sided
 *     exponential window (headingTimeConstant each side), each sample weighted by
 *     the inverse of its expected error: the local scatter of the headings
 *     (scatterTimeConstant), a floor for the errors that do not average out
 *     (headingFloor) and an error growing with the rotation rate (rateErrorTime);
 *  4. self-calibration: the heading residuals of step 3 (magnetometer heading in
 *     the level frame, relative to the correction, unwrapped) are regressed by
 *     weighted least squares, with Gaussian priors, on what a residual sensor
 *     error would make them do:
 *       - a gyroscope scale error s (the same on all axes): the level frame turns
 *         by s times the rotation about the vertical, ∫ u·ω dt;
 *       - a residual gyroscope bias b (3 axes, body frame): it turns by ∫ u·b dt;
 *       - a magnetometer latency L relative to the gyroscope: a field read L late
 *         is the present field turned by L·ω, m_read ≈ m + L (ω × m);
 *     (u: the body frame's up, ω: the gyroscope). The residuals are weighted as in
 *     step 3 and counted as independent once per residualCorrelationTime;
 *  5. steps 1-3 run again on the corrected readings, ω' = ω - s ω - b and
 *     m' = m - L (ω × m), and the heading is turned by the new correction and by
 *     the declination.
 *
 * The magnetometer still corrects heading only. Units and frames as LabanFilter.h;
 * output body -> NWU. Cost: O(count), 9 passes over the recording. No allocation:
 * the caller passes a workspace of LabanSmoothFilterWorkspaceSize(count) floats.
 */
#ifndef LABAN_SMOOTH_FILTER_H
#define LABAN_SMOOTH_FILTER_H

#include <stddef.h>

#include "LabanFilter.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Smoother settings; LabanSmoothFilterDefaultSettings holds the documented defaults. */
typedef struct {
    /** The causal pass's settings. Default: LABAN_FILTER_DEFAULTS. */
    LabanFilterSettings estimator;
    /**
     * Time constant of each side of the heading window, s. A two-sided window follows a
     * drift without lag, and once the gyroscope is self-calibrated (step 4) what is left
     * to follow is slow, so it can average over longer than the causal filter's
     * magTimeConstant. Default: 40 s.
     */
    float headingTimeConstant;
    /**
     * Time over which the scatter of the heading errors is measured to weight each
     * magnetometer sample (inverse variance): samples whose headings scatter, as when
     * linear accelerations tilt the level frame or the field varies, count less.
     * Default: 3 s (several hundred samples at 75 Hz and above; long against the
     * magnetometer's noise, short against a motion).
     */
    float scatterTimeConstant;
    /**
     * Heading error, degrees, that no averaging removes: the residual of the
     * magnetometer's calibration (soft and hard iron), whose heading error depends on
     * the orientation and is the same each time the orientation comes back, and of the
     * room's field. It is added to the scatter (variance) of each sample, so that
     * quiet samples do not outweigh the others without bound. Default: 3°: on BROAD
     * the magnetometer's mean heading differs between rest and motion by 1-4°
     * (tan(71° dip) ≈ 2.9 turns a 1% soft-iron residual into 1.6°).
     */
    float headingFloor;
    /**
     * Time constant of the zero-phase accelerometer filter in I (each of its two
     * stages, one forward and one backward, has half of it), s. Its magnitude response
     * is that of the causal filter with the same constant, without the lag. A push of
     * Δv tilts the level frame by about Δv/(g·τ), a gyro error ε by about ε·τ; after
     * step 4 ε is smaller than the causal pass's, so τ is longer than its
     * accelTimeConstant. Default: 6 s.
     */
    float levelTimeConstant;
    /**
     * Prior standard deviation of the gyroscope's scale error (a fraction); 0 leaves the
     * scale alone. The MPU6050's datasheet sensitivity tolerance is ±3%: 2% covers it
     * as about 1.5 σ, and without rotation about the vertical the prior keeps the
     * estimate at 0. Default: 0.02.
     */
    float gyroScaleUncertainty;
    /**
     * Prior standard deviation of the gyro bias left after the causal pass, °/s; 0
     * leaves it alone. The causal pass learns the bias at rest to about 0.01 °/s and in
     * motion within minutes; what is left is of the order of the bias instability over a
     * recording. Default: 0.06 °/s.
     */
    float gyroBiasUncertainty;
    /**
     * Prior standard deviation of the magnetometer's latency relative to the gyroscope,
     * s; 0 leaves it alone. The HMC5883L holds a sample taken up to one output period
     * (13 ms at 75 Hz) plus its 6 ms conversion before it is read, the MPU6050's DLPF
     * delays the gyroscope by 2 ms. Default: 0.02 s.
     */
    float magLatencyUncertainty;
    /**
     * Time over which the heading residuals are correlated, s: the regression counts the
     * residuals of each such interval as one measurement. In motion they are dominated
     * by orientation-dependent errors (calibration residuals, tilt errors) that change
     * as fast as the orientation does, over a second or more. Default: 3 s.
     */
    float residualCorrelationTime;
    /**
     * Heading error per rad/s of rotation rate, s (a latency-like error that remains
     * after step 4, and tilt errors growing with the motion): adds (rateErrorTime·|ω|)²
     * to each magnetometer sample's variance. 0.01 s is half of the latency prior,
     * 0.6° at 1 rad/s. Default: 0.01 s.
     */
    float rateErrorTime;
} LabanSmoothFilterSettings;

/** Documented defaults (see each field). */
extern const LabanSmoothFilterSettings LabanSmoothFilterDefaultSettings;

/** Floats of workspace LabanSmoothFilterRun needs for `count` samples (7 per sample). */
size_t LabanSmoothFilterWorkspaceSize(size_t count);

/**
 * Smooths a whole recording: rows of count×3 gyroscope (rad/s), accelerometer
 * (m/s²) and magnetometer (µT, NaN rows without a sample; NULL for none), body
 * frame; dt[k·dtStride] the time in s from sample k-1 to sample k (a stride of 0
 * repeats one dt). Writes quaternions count×4 (body -> NWU, w x y z). `workspace`
 * holds LabanSmoothFilterWorkspaceSize(count) floats; its content on return is unspecified.
 * Without a magnetometer there is no heading correction and no self-calibration.
 */
void LabanSmoothFilterRun(const LabanSmoothFilterSettings *settings, const float *gyroscope, const float *accelerometer,
                    const float *magnetometer, const float *dt, size_t dtStride, size_t count, float *quaternions,
                    float *workspace);

#ifdef __cplusplus
}
#endif

#endif
