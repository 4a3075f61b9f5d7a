/**
 * @file LabanFilter.h
 * @brief The "laban" orientation estimator, Laban's default: a quaternion attitude
 *        and heading filter, causal, cheap enough for an ATmega328P at 400 Hz.
 *
 * Frames and units (LabanConvention.h): readings in the body frame, calibrated:
 * gyroscope rad/s, accelerometer m/s², magnetometer µT; the quaternion rotates
 * body -> North-West-Up; settings in degrees, °/s, % and s (each field says which).
 *
 * Two rates. Every sample (the fast path, about 80 float operations): the
 * gyroscope, less the bias estimate, is integrated into a strapdown orientation
 * (body -> an inertial frame I that drifts only with the bias error); the
 * accelerometer and gyroscope are summed into a block with the body's turn since the
 * block began, and a magnetometer reading is summed. Every correctionInterval, in two
 * halves on two samples (the slow path):
 *  1. inclination: the block's mean accelerometer, each sample turned back by its own
 *     rotation to the block's end and turned into I, is low-pass filtered there by two
 *     first-order stages (a critically damped second-order filter, time constant
 *     accelTimeConstant). In I gravity is constant and a linear acceleration is the
 *     derivative of a bounded velocity, so it averages out. The inclination is the
 *     smallest rotation that turns the filtered vector upright: a rotation about a
 *     horizontal axis;
 *  2. rest: LabanStillness judges the block;
 *  3. heading: the block's field, turned into I and levelled, corrects the heading
 *     only (a turn about the vertical, never roll or pitch), with time constant
 *     magTimeConstant (restMagTimeConstant at rest), a heading error counted at most
 *     headingErrorLimit. A field whose levelled horizontal and vertical parts depart
 *     from the reference by more than magTolerance is a disturbance and is ignored; a
 *     field that stays steady while the body turns by fieldProofTurn (a field fixed to
 *     the body would change as it turns) for firstFieldTime (before a reference is
 *     proven) or newFieldTime becomes the reference, and the heading starts again from
 *     it;
 *  4. bias: at rest it follows the gyroscope; in motion what the corrections had to
 *     turn, seen in the body, is the bias error: a scalar Kalman gain against its noise
 *     (biasMeasurementNoise, larger while the body accelerates) learns it, each block's
 *     word limited to biasInnovationLimit.
 * The orientation is Rz(declination) ⊗ Rz(heading correction) ⊗ inclination ⊗
 * strapdown, composed when it is asked for (LabanFilterGetQuaternion).
 *
 * Start-up: the first reading's roll, pitch and (with a field) heading, then averages
 * with gains that fall as 1/n (a block of n samples weighs n) until they reach the time
 * constants.
 * Missing magnetometer samples (the HMC5883L runs at 75 Hz) are passed as NaN;
 * non-finite gyroscope or accelerometer readings, or a bad dt, are skipped.
 * The state is plain data (copy it to save and restore); read it through the
 * functions below, not its fields. docs/estimators.md gives the measured figures,
 * the cost per stage and the history of every default.
 */
#ifndef LABAN_FILTER_H
#define LABAN_FILTER_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "LabanMath.h"
#include "LabanStillness.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Estimator settings, in user units; LabanFilterDefaultSettings holds the defaults. */
typedef struct {
    /**
     * Time constant of the accelerometer's low-pass filter in the inertial frame, s
     * (each of its two stages has half). Short: the gyroscope's drift is corrected
     * quickly, but linear accelerations leak into the tilt (a push of Δv tilts it by
     * about Δv/(g·τ)); long: the tilt rides on the gyroscope. At rest the tilt
     * follows with 1 s instead when that is shorter (the accelerometer then reads gravity
     * alone). Default: 4 s.
     */
    float accelTimeConstant;
    /**
     * Time constant of the heading correction in motion, s. Short: the heading
     * follows the field, its noise and the room's variations; long: it rides on the
     * gyroscope and its residual bias. Default: 10 s.
     */
    float magTimeConstant;
    /** Time constant of the heading correction at rest, s (the field is read at its best then). Default: 2 s. */
    float restMagTimeConstant;
    /**
     * Largest heading error a field may pull the heading with, degrees: a field that
     * disagrees by more corrects as if by this much. INFINITY turns the limit off.
     * Default: 10°.
     */
    float headingErrorLimit;
    /**
     * Largest change of the field from the reference that is not a disturbance, % of
     * the reference's magnitude: the field's horizontal and vertical parts in the level
     * frame, as a vector (15 % is a 15 % change of magnitude, or 8.6° of dip). Default: 15 %.
     */
    float magTolerance;
    /** How long a steady field must last to become the first proven reference, s. Default: 2 s. */
    float firstFieldTime;
    /** How long a steady disturbed field must last to replace a proven reference, s. Default: 20 s. */
    float newFieldTime;
    /** How far the body must turn while a field is steady for the field to count as the Earth's, degrees. Default: 90°. */
    float fieldProofTurn;
    /** Uncertainty of the gyro bias before any rest, °/s. Default: 1 °/s. */
    float biasUncertainty;
    /** How fast the bias may wander (a random walk), °/s per √s. Default: 0.01 °/s/√s. */
    float biasInstability;
    /**
     * Noise of the drift rate the corrections show, °/s over one second (°/s·√s): the
     * larger, the slower the bias is learned in motion. Default: 3 °/s·√s.
     */
    float biasMeasurementNoise;
    /** Largest bias error one block's corrections may report, °/s. Default: 2 °/s. */
    float biasInnovationLimit;
    /**
     * Linear acceleration at which the accelerometer's word on the bias counts half, m/s²
     * (its drift is then mostly the push's). Default: 1 m/s².
     */
    float biasPushScale;
    /**
     * Time constant with which the bias follows the gyroscope at rest, s; while the bias
     * is less certain than a block's mean, the Kalman gain P/(P + σ²/n) is used instead
     * (a rest's first blocks are averaged as they come). Default: 2 s.
     */
    float restBiasTimeConstant;
    /**
     * Time between corrections, s: the slow path runs once this much time has been
     * summed (every sample when it is shorter than a sample). Default: 0.04 s.
     */
    float correctionInterval;
    /** Magnetic declination, degrees east: the heading output is then true. Default: 0°. */
    float declination;
    /** Rest detection. Default: LABAN_STILLNESS_DEFAULTS. */
    LabanStillnessSettings rest;
} LabanFilterSettings;

/** The documented defaults as an initialiser, for settings that contain these. */
#define LABAN_FILTER_DEFAULTS                                                                              \
    {                                                                                                     \
        .accelTimeConstant = 4.0f, .magTimeConstant = 10.0f, .restMagTimeConstant = 2.0f,                 \
        .headingErrorLimit = 10.0f, .magTolerance = 15.0f,                                                \
        .firstFieldTime = 2.0f, .newFieldTime = 20.0f, .fieldProofTurn = 90.0f, .biasUncertainty = 1.0f,  \
        .biasInstability = 0.01f, .biasMeasurementNoise = 3.0f, .biasInnovationLimit = 2.0f,               \
        .biasPushScale = 1.0f, .restBiasTimeConstant = 2.0f, .correctionInterval = 0.04f,                 \
        .declination = 0.0f, .rest = LABAN_STILLNESS_DEFAULTS,                                            \
    }

/** Documented defaults (see each field). */
extern const LabanFilterSettings LabanFilterDefaultSettings;

/** Diagnostics of the state, returned by value. */
typedef struct {
    bool initialised;       /**< the first accelerometer reading has been seen */
    bool still;             /**< at rest (the bias follows the gyroscope) */
    bool magDisturbed;      /**< the last field was rejected as disturbed */
    bool fieldProven;       /**< a reference field has been proven by turning */
    float magNormReference; /**< µT, the field magnitude taken as undisturbed */
    float magDipReference;  /**< degrees, its dip */
    LabanVector3 bias;      /**< rad/s, body frame (the gyroscope's unit) */
    float biasUncertainty;  /**< °/s, one standard deviation */
} LabanFilterDiagnostics;

/** Constants derived from the settings (LabanFilterSetSettings): rates, squares, radians. */
typedef struct {
    float accelStageRate;     /**< 1/s, each accelerometer stage: 2 / accelTimeConstant */
    float magRate;            /**< 1/s */
    float restMagRate;        /**< 1/s */
    float headingLimit;       /**< rad */
    float tolerance2;         /**< (magTolerance / 100)² */
    float biasVariance0;      /**< (rad/s)² */
    float biasWalk2;          /**< (rad/s)² per s */
    float biasNoise2;         /**< (rad/s)²·s */
    float biasLimit;          /**< rad/s */
    float inversePush2;       /**< 1/(m/s²)² */
    float restBiasRate;       /**< 1/s */
    float correctionInterval; /**< s */
    float fieldTimes[2];      /**< s, firstFieldTime and newFieldTime: before and after a field is proven */
    float proofTurn;          /**< rad, fieldProofTurn */
    float declinationTurn[2]; /**< the turn by -declination about Up, (w, z) */
} LabanFilterCoefficients;

/** What a block's first half of the corrections leaves for the second (the next sample). */
typedef struct {
    float accelDrift[3]; /**< the inclination correction's change, a rotation vector in I (x, y, 0), rad */
    float push2;         /**< |accelerometer in I - gravity|², (m/s²)² */
    bool accelWord;      /**< accelDrift is a word on the bias (the inclination's start-up is over) */
    bool still;
    bool pending;        /**< the second half is still to run (the block's sums are kept for it) */
} LabanFilterHalf;

/** The samples since the last correction, summed (kept until the correction's second half). */
typedef struct {
    LabanStillnessBlock samples; /**< the gyroscope's and the accelerometer's sums, the block's time */
    union {
        struct {
            float angle[3];       /**< Φ/2, half the body's turn since the block began (body frame), rad */
            float accelMoment[3]; /**< Σ Φ_k/2 × a_k over the block, rad·m/s² */
        } open;                   /**< while the block is summed */
        struct {
            float rate[3];  /**< the block's mean gyroscope less the bias, rad/s */
        } closed;           /**< between the block's two halves (no sample is summed then) */
    } sums;
    float fieldSum[3]; /**< Σ field over the block, body frame, µT; its mean once the block closes */
    float fieldTimes;  /**< Σ of each field's time within the block, s; their mean once it closes */
    float fieldCount;  /**< fields in fieldSum */
} LabanFilterBlock;

/** Filter state: plain data, stack-allocatable, copied to save and restore. Private: use the functions. */
typedef struct {
    /* The slow path's scalars first: on the ATmega328P a field within 63 bytes of the
     * state's start is read at a displacement, one further away after an address sum. */
    bool initialised;
    bool fieldSeen;
    bool fieldProven;
    bool magDisturbed;
    LabanFilterHalf half;
    float fieldTime;        /**< s since the last field was used */
    float biasVariance;     /**< (rad/s)² */
    float accelCount;       /**< blocks so far (start-up gains fall as 1/n) */
    float magCount;         /**< fields used since the heading (re)started */
    float headingTime;      /**< s of fields used since then */
    float smoothCount;      /**< fields smoothed so far */
    float candidateCount;   /**< fields in the candidate's mean */
    float steadyTime;       /**< s the field has stayed with the candidate */
    float steadyTurn;       /**< rad the body has turned meanwhile */
    float heading[2];       /**< level -> magnetic NWU: the turn about Up (w, z) */
    float fieldSmooth[2];   /**< µT, the field's horizontal and vertical parts (level frame), smoothed for judging it */
    float reference[2];     /**< µT, the field taken as undisturbed, the same parts */
    float candidate[2];     /**< µT, mean of the field since it became steady */
    float correction[2];    /**< the inclination as a small rotation vector in I (x, y), rad */
    float inclination[4];   /**< I -> level (w, x, y, 0) */
    float accelStage[2][3]; /**< accelerometer in I, the two low-pass stages, m/s² (the second: gravity) */
    LabanFilterCoefficients coefficients;
    float strapdown[4];     /**< body -> I (w, x, y, z) */
    float bias[3];          /**< rad/s, body frame */
    LabanFilterBlock block; /**< the samples since the last correction */
    LabanStillness rest;
} LabanFilter;

/** Initialises (or resets) the estimator with settings (not NULL; &LabanFilterDefaultSettings for
 *  the defaults: on the AVR a firmware that does not name it keeps its 88 bytes out of SRAM). */
void LabanFilterInitialise(LabanFilter *filter, const LabanFilterSettings *settings);

/** Replaces the settings, keeping the state. */
void LabanFilterSetSettings(LabanFilter *filter, const LabanFilterSettings *settings);

/**
 * One sample: gyroscope (rad/s), accelerometer (m/s²) and magnetometer (µT; NaN when
 * there is no new reading), body frame, calibrated, passed by pointer; dt in s since
 * the last sample. Non-finite gyroscope or accelerometer readings, or a bad dt,
 * leave the state unchanged.
 */
void LabanFilterUpdate(LabanFilter *filter, const LabanVector3 *gyroscope, const LabanVector3 *accelerometer,
                       const LabanVector3 *magnetometer, float dt);

/** The orientation, body -> NWU (heading turned by the declination): about 40 float operations. */
LabanQuaternion LabanFilterGetQuaternion(const LabanFilter *filter);

/** The strapdown orientation, body -> the inertial frame I (what the gyroscope alone says), unit length. */
LabanQuaternion LabanFilterGetStrapdown(const LabanFilter *filter);

/** True when the last correction used a field (proven or forming, not disturbed). */
bool LabanFilterFieldUsed(const LabanFilter *filter);

/** LabanFilterGetStatus's bits. */
#define LABAN_FILTER_STATUS_FIELD_USED 0x01u     /**< LabanFilterFieldUsed */
#define LABAN_FILTER_STATUS_STILL 0x02u          /**< at rest (the diagnostics' `still`) */
#define LABAN_FILTER_STATUS_BIAS_UNSETTLED 0x04u /**< the bias's uncertainty above `settledDps` */

/** The state in a few bits, cheaply (no square root: the firmware's ATT flags); `settledDps`, °/s. */
uint8_t LabanFilterGetStatus(const LabanFilter *filter, float settledDps);

/** Diagnostics of the state. */
LabanFilterDiagnostics LabanFilterGetDiagnostics(const LabanFilter *filter);

/**
 * Batch: rows of count×3 gyroscope, accelerometer and magnetometer (a NULL
 * magnetometer means none), dt[k·dtStride] (a stride of 0 repeats one dt); writes
 * quaternions count×4 (w, x, y, z), body -> NWU.
 */
void LabanFilterRun(LabanFilter *filter, const float *gyroscope, const float *accelerometer, const float *magnetometer,
                    const float *dt, size_t dtStride, size_t count, float *quaternions);

#ifdef __cplusplus
}
#endif

#endif
