/**
 * @file LabanStillness.c
 * @brief Stillness detection from deviations about moving means, block by block.
 *
 * The arithmetic goes through LabanVector's loops: this detector runs inside the
 * ATmega328P's estimator, where flash is counted.
 */
#include "LabanStillness.h"

#include <string.h>

#include "LabanConfig.h"
#include "LabanLevel.h"
#include "LabanVector.h"

const LabanStillnessSettings LabanStillnessDefaultSettings = LABAN_STILLNESS_DEFAULTS;

/* LabanStillnessCoefficients in their order, from LabanStillnessSettings' floats in theirs
 * (LabanLevelDerive). */
static const uint8_t kDerived[] LABAN_FLASH = {
    LABAN_LEVEL_ENTRY(0, LABAN_LEVEL_RADIANS | LABAN_LEVEL_SQUARE), /* threshold2[gyroscope] */
    LABAN_LEVEL_ENTRY(1, LABAN_LEVEL_SQUARE),                       /* threshold2[accelerometer] */
    LABAN_LEVEL_ENTRY(2, LABAN_LEVEL_RADIANS | LABAN_LEVEL_SQUARE), /* tilt2 */
    LABAN_LEVEL_ENTRY(3, LABAN_LEVEL_RATE),                         /* meanRate */
    LABAN_LEVEL_ENTRY(4, 0u),                                       /* minimumDuration */
    LABAN_LEVEL_ENTRY(5, LABAN_LEVEL_RADIANS | LABAN_LEVEL_SQUARE), /* rateChange2 */
    LABAN_LEVEL_ENTRY(4, LABAN_LEVEL_HALF),                         /* fieldTau */
    LABAN_LEVEL_ENTRY(4, LABAN_LEVEL_HALF | LABAN_LEVEL_RATE),      /* fieldRate */
};

LABAN_NOINLINE
void LabanStillnessSetSettings(LabanStillness *const detector, const LabanStillnessSettings *const settings) {
    LabanLevelDerive(detector->coefficients.threshold2, &settings->gyroThreshold, kDerived, sizeof kDerived);
}

void LabanStillnessInitialise(LabanStillness *const detector, const LabanStillnessSettings *const settings) {
    memset(detector, 0, sizeof *detector);
    detector->accelAnchor[2] = 1.0f;
    LabanStillnessSetSettings(detector, settings);
}

void LabanStillnessBlockClear(LabanStillnessBlock *const block) { memset(block, 0, sizeof *block); }

void LabanStillnessAccumulate(LabanStillnessBlock *const block, const float *const gyroscope,
                              const float *const accelerometer, const float dt) {
    LabanVectorAddScalar(&block->duration, dt);
    LabanVectorAdd(block->sum[LABAN_STILLNESS_GYROSCOPE], gyroscope, 3);
    LabanVectorAddScalar(&block->squares[LABAN_STILLNESS_GYROSCOPE], LabanVectorSquares(gyroscope, 3));
    LabanVectorAdd(block->sum[LABAN_STILLNESS_ACCELEROMETER], accelerometer, 3);
    LabanVectorAddScalar(&block->squares[LABAN_STILLNESS_ACCELEROMETER], LabanVectorSquares(accelerometer, 3));
    LabanVectorAddScalar(&block->count, 1.0f);
}

/* sin²(angle between a and b) < limit2 (rad², small), as |a × b|² < limit2 |a|² |b|²: no
 * square root, no division. */
static bool WithinAngle(const float *const a, const float *const b, const float limit2) {
    if (!(LabanVectorDot(a, b, 3) > 0.0f)) {
        return false;
    }
    float cross[3];
    LabanVectorCross(cross, a, b);
    const float limit = limit2 * (LabanVectorSquares(a, 3) * LabanVectorSquares(b, 3));
    return LabanVectorSquares(cross, 3) < limit;
}

/* Mean squared deviation of a block's samples from `mean`: Σ|x|²/n + mean·(mean - 2 x̄);
 * then the mean moves towards the block's by alpha. */
static float DeviationThenFollow(float *const mean, const float *const sum, const float squares,
                                 const float inverseCount, const float alpha) {
    float step[3]; /* mean - 2 x̄, then x̄ */
    memcpy(step, mean, sizeof step);
    LabanVectorAxpy(step, -2.0f * inverseCount, sum, 3);
    const float deviation = squares * inverseCount + LabanVectorDot(mean, step, 3);
    LabanVectorScale(step, inverseCount, sum, 3);
    LabanVectorBlend(mean, step, alpha, 3);
    return deviation;
}

bool LabanStillnessUpdateBlock(LabanStillness *const detector, const LabanStillnessBlock *const block) {
    /* The block is floats only: its sums, squares and duration in a row. */
    if (!LabanVectorIsFinite(&block->sum[0][0], 9) || !(block->count > 0.0f) || block->duration < 0.0f) {
        detector->quietTime = 0.0f;
        return false;
    }
    const LabanStillnessCoefficients *const c = &detector->coefficients;
    const float inverseCount = 1.0f / block->count;
    const float dt = block->duration;
    /* dt/τ, but 1/n over the first blocks (1 for the first: the means start as its own):
     * the means start as plain averages, so that the first block's noise does not linger
     * in them. */
    bool averaging;
    const float alpha = LabanLevelGain(dt, c->meanRate, detector->blocks, &averaging);
    LabanVectorAddScalar(&detector->blocks, 1.0f);
    /* before the first block it counts nothing: no field has been seen */
    LabanVectorAddScalar(&detector->sinceField, dt);
    /* The first block's deviations are from the zero means (gravity among them): not quiet. */
    bool quiet = true;
    for (size_t sensor = 0; sensor < 2; sensor++) {
        const float deviation = DeviationThenFollow(detector->mean[sensor], block->sum[sensor],
                                                    block->squares[sensor], inverseCount, alpha);
        if (!(deviation < c->threshold2[sensor])) {
            quiet = false;
        }
    }
    const float *const accelMean = detector->mean[LABAN_STILLNESS_ACCELEROMETER];
    const float *const gyroMean = detector->mean[LABAN_STILLNESS_GYROSCOPE];
    if (quiet) {
        /* The anchor is the mean when the quiet period began, or, while the means are
         * still plain averages of the first few samples, the mean as it settles: the
         * mean of one or two samples is up to a degree from the settled one (the
         * accelerometer's noise at 50 Hz), which a turn of maximumTilt must not be. */
        if (detector->quietTime <= 0.0f || averaging) {
            memcpy(detector->accelAnchor, accelMean, sizeof detector->accelAnchor);
            detector->fieldAnchored = false;
        } else {
            quiet = WithinAngle(accelMean, detector->accelAnchor, c->tilt2);
        }
    }
    const bool wasQuietLongEnough = detector->quietTime >= c->minimumDuration;
    if (quiet && wasQuietLongEnough) {
        /* Still: the gyroscope's mean, settled by now (5 τ after it came within
         * gyroThreshold), must stay where it was when the rest began. */
        float change[3];
        LabanVectorSubtract(change, gyroMean, detector->gyroAnchor, 3);
        quiet = LabanVectorSquares(change, 3) < c->rateChange2;
    }
    if (quiet) {
        LabanVectorAddScalar(&detector->quietTime, dt);
    } else {
        detector->quietTime = 0.0f;
    }
    if (!wasQuietLongEnough && detector->quietTime >= c->minimumDuration) {
        memcpy(detector->gyroAnchor, gyroMean, sizeof detector->gyroAnchor);
    }
    return LabanStillnessIsStill(detector);
}

bool LabanStillnessUpdate(LabanStillness *const detector, const LabanVector3 gyroscope,
                          const LabanVector3 accelerometer, const float dt) {
    LabanStillnessBlock block;
    LabanStillnessBlockClear(&block);
    if (!LabanVector3IsFinite(gyroscope) || !LabanVector3IsFinite(accelerometer) || !isfinite(dt) || dt < 0.0f) {
        detector->quietTime = 0.0f;
        return false;
    }
    const float gyro[3] = {gyroscope.x, gyroscope.y, gyroscope.z};
    const float accel[3] = {accelerometer.x, accelerometer.y, accelerometer.z};
    LabanStillnessAccumulate(&block, gyro, accel, dt);
    return LabanStillnessUpdateBlock(detector, &block);
}

void LabanStillnessUpdateField(LabanStillness *const detector, const float *const magnetometer) {
    if (!LabanVectorIsFinite(magnetometer, 3) || !(LabanVectorSquares(magnetometer, 3) > 0.0f)) {
        return;
    }
    const float dt = detector->sinceField;
    detector->sinceField = 0.0f;
    /* Averaged longer than the other sensors: the field's horizontal part is small
     * (20 µT against 0.2-0.7 µT of noise), and turns shorter than this are seen anyway.
     * The first field is the mean (a gain of 1 from the zeros it starts at). */
    const float minimum = detector->coefficients.minimumDuration;
    const float gain = detector->fieldInitialised ? LabanLevelSteadyGain(dt, detector->coefficients.fieldRate) : 1.0f;
    LabanVectorBlend(detector->fieldMean, magnetometer, gain, 3);
    if (!detector->fieldInitialised) {
        detector->fieldInitialised = true;
        return;
    }
    if (detector->fieldAge < minimum) {
        LabanVectorAddScalar(&detector->fieldAge, dt);
    }
    if (detector->quietTime < detector->coefficients.fieldTau || detector->fieldAge < minimum) {
        return; /* the mean has not yet settled (into the quiet period, or at all) */
    }
    /* The field's part perpendicular to the mean gravity, scaled by |gravity|² (no division). */
    const float *const up = detector->mean[LABAN_STILLNESS_ACCELEROMETER];
    float horizontal[3];
    LabanVectorScale(horizontal, LabanVectorSquares(up, 3), detector->fieldMean, 3);
    LabanVectorAxpy(horizontal, -LabanVectorDot(detector->fieldMean, up, 3), up, 3);
    if (!detector->fieldAnchored) {
        memcpy(detector->fieldAnchor, horizontal, sizeof detector->fieldAnchor);
        detector->fieldAnchorTime = detector->quietTime;
        detector->fieldAnchored = true;
    } else if (!WithinAngle(horizontal, detector->fieldAnchor, detector->coefficients.tilt2)) {
        detector->quietTime = 0.0f; /* turning about the vertical */
    }
}

bool LabanStillnessIsStill(const LabanStillness *const detector) {
    const float minimum = detector->coefficients.minimumDuration;
    if (detector->quietTime < minimum) {
        return false;
    }
    /* With a magnetometer, the field too must have been steady for the minimum duration. */
    const bool fieldPresent = detector->fieldInitialised && detector->sinceField < minimum;
    return !fieldPresent || (detector->fieldAnchored && detector->quietTime - detector->fieldAnchorTime >= minimum);
}

LabanVector3 LabanStillnessGetGyroMean(const LabanStillness *const detector) {
    const float *const mean = detector->mean[LABAN_STILLNESS_GYROSCOPE];
    return LabanVector3Make(mean[0], mean[1], mean[2]);
}

size_t LabanStillnessRun(LabanStillness *const detector, const float *const gyroscope,
                         const float *const accelerometer, const float *const dt, const size_t dtStride,
                         const size_t count, uint8_t *const still) {
    size_t stillCount = 0;
    for (size_t index = 0; index < count; index++) {
        const bool isStill = LabanStillnessUpdate(detector, LabanVector3FromRow(gyroscope, index),
                                                  LabanVector3FromRow(accelerometer, index), dt[index * dtStride]);
        stillCount += isStill ? 1u : 0u;
        if (still != NULL) {
            still[index] = isStill ? 1u : 0u;
        }
    }
    return stillCount;
}
