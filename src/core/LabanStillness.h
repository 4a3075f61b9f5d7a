/**
 * @file LabanStillness.h
 * @brief Detects when the sensor is held still, and averages the gyroscope meanwhile
 *        (its bias).
 *
 * Both sensors are followed by a moving mean (first-order low-pass, time constant
 * τ). The readings arrive in blocks (LabanStillnessBlock: sums over one or more
 * samples; one sample is a block of one): a block is quiet when the mean squared
 * deviation of its samples from the moving means is below the thresholds for both
 * sensors and the accelerometer's mean has not tilted by more than `maximumTilt`
 * since the quiet period began; once still, the gyroscope's mean must also stay
 * within `maximumRateChange` of its value when the rest began. The sensor is still
 * once it has been quiet for `minimumDuration`. A gyro bias changes nothing (the
 * deviations of a biased gyro are those of a calibrated one), and after motion the
 * detector answers within about τ·ln(rate/threshold) + minimumDuration (about 2 s).
 * The means start as plain averages (gains 1/n). A turn at a perfectly constant
 * rate about the vertical is the one motion the gyroscope and the accelerometer
 * cannot tell from a bias; when a magnetometer is present, LabanStillnessUpdateField
 * watches the field's horizontal direction too: it ends the quiet period once the
 * field has turned by more than `maximumTilt`, and the sensor is still only once the
 * field too has been steady for `minimumDuration`.
 *
 * Units: readings as given (gyroscope rad/s, accelerometer m/s², magnetometer µT,
 * body frame); settings in degrees, °/s, m/s² and s; time in s.
 */
#ifndef LABAN_STILLNESS_H
#define LABAN_STILLNESS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "LabanMath.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Detector settings, in user units; LabanStillnessDefaultSettings holds the defaults. */
typedef struct {
    /**
     * Largest root-mean-square deviation of the gyroscope from its moving mean (norm
     * over the axes), °/s. The MPU6050's noise is about 0.14 °/s (norm) at 200 Hz, so
     * noise alone stays below; a hand holding the sensor moves it by 0.5-2 °/s.
     * Default: 1 °/s.
     */
    float gyroThreshold;
    /**
     * Largest root-mean-square deviation of the accelerometer from its moving mean
     * (norm), m/s². The MPU6050's noise is about 0.11 m/s² (norm) at 200 Hz with the
     * seed's DLPF; peaks of four standard deviations stay below. Default: 0.4 m/s².
     */
    float accelThreshold;
    /**
     * Largest tilt of the mean gravity direction, and largest turn of the mean
     * field's horizontal direction, during a still period, degrees. Default: 1°.
     */
    float maximumTilt;
    /** Time constant τ of the moving means, s. Default: 0.2 s. */
    float timeConstant;
    /** How long the sensor must be quiet to count as still, s. Default: 1 s. */
    float minimumDuration;
    /**
     * Largest change of the gyroscope's mean during a still period (norm), °/s. A
     * bias is constant over seconds and the mean's noise is about 0.01 °/s, so a
     * change beyond this is a motion that starts too gently for gyroThreshold (a
     * rate ramping up slowly, which the mean follows). Default: 0.1 °/s.
     */
    float maximumRateChange;
} LabanStillnessSettings;

/** The documented defaults as an initialiser, for settings that contain these. */
#define LABAN_STILLNESS_DEFAULTS                                                                              \
    {                                                                                                        \
        .gyroThreshold = 1.0f, .accelThreshold = 0.4f, .maximumTilt = 1.0f, .timeConstant = 0.2f,            \
        .minimumDuration = 1.0f, .maximumRateChange = 0.1f,                                                  \
    }

/** Documented defaults (see each field). */
extern const LabanStillnessSettings LabanStillnessDefaultSettings;

/** The two sensors a block and the detector keep apart, as indices into their arrays. */
#define LABAN_STILLNESS_GYROSCOPE 0
#define LABAN_STILLNESS_ACCELEROMETER 1

/**
 * Sums over a block of samples (LabanStillnessAccumulate adds one): what the
 * detector needs of them. Start a block with LabanStillnessBlockClear.
 */
typedef struct {
    float sum[2][3];  /**< Σ reading per sensor (LABAN_STILLNESS_GYROSCOPE: rad/s, ..._ACCELEROMETER: m/s²) */
    float squares[2]; /**< Σ |reading|² per sensor, (rad/s)² and (m/s²)² */
    float duration;   /**< Σ dt, s */
    float count;      /**< samples in the block */
} LabanStillnessBlock;

/** Coefficients derived from the settings (internal units: rad, rad/s, squares). */
typedef struct {
    float threshold2[2];   /**< per sensor: gyroThreshold², (rad/s)²; accelThreshold², (m/s²)² */
    float tilt2;           /**< maximumTilt², rad² */
    float meanRate;        /**< 1 / timeConstant, 1/s */
    float minimumDuration; /**< s */
    float rateChange2;     /**< (rad/s)² */
    float fieldTau;        /**< the field mean's time constant, minimumDuration / 2, s */
    float fieldRate;       /**< its rate, 1 / fieldTau, 1/s */
} LabanStillnessCoefficients;

/** Detector state: plain data, copied to save and restore. Read it through the functions below. */
typedef struct {
    /* Scalars first: within the AVR's 63-byte displacement of the state's start. */
    bool fieldInitialised;
    bool fieldAnchored; /**< fieldAnchor belongs to the current quiet period */
    float quietTime;      /**< s the sensor has been quiet */
    float blocks;         /**< blocks seen (the means average 1/n at first) */
    float sinceField;     /**< s since the last field sample */
    float fieldAnchorTime; /**< quietTime when fieldAnchor was taken, s */
    float fieldAge;       /**< s since the first field sample (counted up to minimumDuration) */
    LabanStillnessCoefficients coefficients;
    float mean[2][3];     /**< moving mean per sensor: gyroscope rad/s (the gyro bias estimate while still), accelerometer m/s² */
    float accelAnchor[3]; /**< accelerometer mean when the quiet period began, m/s² */
    float gyroAnchor[3];  /**< gyroscope mean when the sensor became still, rad/s */
    float fieldMean[3];   /**< magnetometer mean, µT */
    float fieldAnchor[3]; /**< its horizontal part once the quiet period is τ old */
} LabanStillness;

/** Initialises (or resets) the detector. */
void LabanStillnessInitialise(LabanStillness *detector, const LabanStillnessSettings *settings);

/** Replaces the settings, keeping the state. */
void LabanStillnessSetSettings(LabanStillness *detector, const LabanStillnessSettings *settings);

/** Empties a block. */
void LabanStillnessBlockClear(LabanStillnessBlock *block);

/**
 * Adds one finite sample to a block: gyroscope (rad/s) and accelerometer (m/s²) as
 * float[3], body frame, dt in s. 18 float operations.
 */
void LabanStillnessAccumulate(LabanStillnessBlock *block, const float *gyroscope, const float *accelerometer, float dt);

/**
 * One block of samples. Returns true while the sensor is still. An empty block, or
 * one with a non-finite sum, ends the quiet period and is otherwise ignored.
 */
bool LabanStillnessUpdateBlock(LabanStillness *detector, const LabanStillnessBlock *block);

/**
 * One sample: gyroscope (rad/s) and accelerometer (m/s²) in the body frame, dt in s
 * since the previous sample (a block of one). Returns true while the sensor is still.
 * Non-finite input ends the quiet period and is otherwise ignored.
 */
bool LabanStillnessUpdate(LabanStillness *detector, LabanVector3 gyroscope, LabanVector3 accelerometer, float dt);

/**
 * A magnetometer reading (float[3], body frame, µT; one sample or a block's mean),
 * after the update of the same instant: ends the quiet period if the field's
 * horizontal part (perpendicular to the mean gravity) has turned by more than
 * maximumTilt since the period began (since its first τ, once the mean has settled).
 * Call it only with new readings; a non-finite or zero field is ignored.
 */
void LabanStillnessUpdateField(LabanStillness *detector, const float *magnetometer);

/** True while the sensor is still (the last update's answer). */
bool LabanStillnessIsStill(const LabanStillness *detector);

/** The gyroscope's moving mean, rad/s, body frame: the bias while still. */
LabanVector3 LabanStillnessGetGyroMean(const LabanStillness *detector);

/**
 * Batch: rows of count×3 gyroscope and accelerometer, dt[k·dtStride] (a stride of
 * 0 repeats one dt); writes still[k] = 1 or 0 (nullable) and returns the number of
 * still samples.
 */
size_t LabanStillnessRun(LabanStillness *detector, const float *gyroscope, const float *accelerometer,
                         const float *dt, size_t dtStride, size_t count, uint8_t *still);

#ifdef __cplusplus
}
#endif

#endif
