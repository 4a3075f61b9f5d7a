/**
 * @file LabanSeedFilter.h
 * @brief The seed's estimator ("seed"): one two-state Kalman filter (LabanKalman2)
 *        per Euler angle, roll, pitch and heading, as the seed document intends.
 *
 * Each angle has the state [angle, angular rate] in degrees and °/s:
 *  - control u = the angle's acceleration, from successive gyroscope samples: the
 *    body rate ω (rad/s) is mapped to ZYX Euler-angle rates at the current estimate,
 *        roll'    = ωx + (sin φ ωy + cos φ ωz) tan θ
 *        pitch'   = cos φ ωy - sin φ ωz
 *        heading' = -(sin φ ωy + cos φ ωz) / cos θ        (heading = -yaw)
 *    and u = (rate_k - rate_{k-1}) / Δt;
 *  - measurement z = the accelerometer's roll and pitch (LabanAttitudeRollPitch) and
 *    the tilt-compensated heading (LabanAttitudeHeading, when the magnetometer has a
 *    new sample); z is first moved by whole turns to within ±180° of the estimate,
 *    so that the innovation z - angle is wrapped into ±180°, and the angle is kept in
 *    [-180, 180) (roll) or [0, 360) (heading) afterwards.
 *
 * Roll and pitch have the same noise, steps and measurement times, so their filters
 * have the same covariance and gain at every step (LabanKalman2.h): it is computed
 * once, for roll, and pitch moves its state with roll's gain.
 *
 * Process noise is given as densities so that the filter behaves the same at any
 * rate: q1 = angleNoise²·Δt, q2 = rateNoise²·Δt (derived once for each new Δt). Defaults (derived from the
 * MPU6050 and HMC5883L datasheets, at the seed's settings):
 *  - angleNoise 0.005 °/√s: the gyroscope's rate noise density (0.005 °/s/√Hz), the
 *    angle random walk of integrating it;
 *  - rateNoise 0.1 °/s/√s: the rate may wander by the gyroscope's total noise at the
 *    seed's 188 Hz bandwidth (0.005·√(188·π/2) ≈ 0.1 °/s) within a second, which
 *    also lets the rate state take up a gyro bias within about a second;
 *  - tilt r = 0.12 deg²: the accelerometer's noise (400 µg/√Hz over 184·π/2 Hz,
 *    0.064 m/s²) seen as an angle, (0.064/9.81 rad)² = (0.35°)²;
 *  - heading r = 0.6 deg²: the HMC5883L's noise (0.2 µT) over a 25 µT horizontal
 *    field (0.46°) plus the tilt noise through the tilt compensation at 60° of dip
 *    (0.35°·tan 60° = 0.6°), added in quadrature: (0.77°)².
 * With these, the filter's bandwidth is about 0.3 Hz: it smooths sensor noise but,
 * like the seed, has no defence against linear acceleration or magnetic disturbance
 * and has gimbal lock at pitch ±90° (cos θ is kept above 0.01 there). It is the
 * baseline that the "laban" estimator (LabanFilter.h) is measured against.
 *
 * Units: gyroscope rad/s, accelerometer m/s², magnetometer µT (NaN: no new sample),
 * body frame; angles in degrees; time in s.
 */
#ifndef LABAN_SEED_FILTER_H
#define LABAN_SEED_FILTER_H

#include <stdbool.h>
#include <stddef.h>

#include "LabanKalman2.h"
#include "LabanMath.h"
#include "LabanQuaternion.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Noise of one angle's filter (see the file comment for the defaults' derivation). */
typedef struct {
    float angleNoise; /**< °/√s: q1 = angleNoise²·Δt */
    float rateNoise;  /**< °/s/√s: q2 = rateNoise²·Δt */
    float r;          /**< deg²: the measurement's variance */
} LabanSeedFilterNoise;

/** Estimator settings; LabanSeedFilterDefaultSettings holds the documented defaults. */
typedef struct {
    /** Roll and pitch. Default: 0.005 °/√s, 0.1 °/s/√s, 0.12 deg². */
    LabanSeedFilterNoise tilt;
    /** Heading. Default: 0.005 °/√s, 0.1 °/s/√s, 0.6 deg². */
    LabanSeedFilterNoise heading;
    /** Magnetic declination, degrees east: the heading is then true. Default: 0. */
    float declination;
} LabanSeedFilterSettings;

/** Documented defaults (see each field). */
extern const LabanSeedFilterSettings LabanSeedFilterDefaultSettings;

/** What the update derives from dt, once for each new dt (the filters' q1 and q2 too). */
typedef struct {
    LabanKalman2Step step; /**< dt (s; NAN before the first sample), dt² and dt²/2 (s²) */
    float perDt;           /**< 1/dt, 1/s (0 for dt = 0) */
} LabanSeedFilterCoefficients;

/** Filter state: plain data, stack-allocatable, copied to save and restore. */
typedef struct {
    LabanSeedFilterSettings settings;
    LabanSeedFilterCoefficients coefficients;
    LabanKalman2 roll;    /**< degrees, °/s */
    LabanKalman2 pitch;   /**< degrees, °/s */
    LabanKalman2 heading; /**< degrees, °/s */
    float rates[3];       /**< roll', pitch', heading' of the previous sample, °/s */
    bool initialised;     /**< roll and pitch have started */
    bool headingStarted;  /**< heading has started (first magnetometer sample) */
    bool tiltShared;      /**< pitch's covariance is roll's (computed once, copied) */
} LabanSeedFilter;

/** Initialises (or resets) the estimator. */
void LabanSeedFilterInitialise(LabanSeedFilter *filter, const LabanSeedFilterSettings *settings);

/**
 * One sample: gyroscope (rad/s), accelerometer (m/s²), magnetometer (µT; NaN, or a
 * NULL pointer, when there is no new reading), body frame, calibrated, passed by
 * pointer; dt in s since the previous sample. A non-finite gyroscope or accelerometer
 * reading, or a bad dt, leaves the state unchanged; an accelerometer or field that
 * gives no angle (zero, along gravity) makes that step a prediction only.
 */
void LabanSeedFilterUpdate(LabanSeedFilter *filter, const LabanVector3 *gyroscope, const LabanVector3 *accelerometer,
                           const LabanVector3 *magnetometer, float dt);

/** Roll, pitch and heading, degrees (heading 0 until the first magnetometer sample). */
LabanEuler LabanSeedFilterGetEuler(const LabanSeedFilter *filter);

/** The same orientation as a quaternion, body -> NWU. */
LabanQuaternion LabanSeedFilterGetQuaternion(const LabanSeedFilter *filter);

/**
 * Batch: rows of count×3 gyroscope, accelerometer and magnetometer (NULL: none),
 * dt[k·dtStride]; writes quaternions count×4 (w, x, y, z), body -> NWU.
 */
void LabanSeedFilterRun(LabanSeedFilter *filter, const float *gyroscope, const float *accelerometer,
                        const float *magnetometer, const float *dt, size_t dtStride, size_t count,
                        float *quaternions);

#ifdef __cplusplus
}
#endif

#endif
