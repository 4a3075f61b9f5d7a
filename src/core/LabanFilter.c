/**
 * @file LabanFilter.c
 * @brief The "laban" estimator: strapdown every sample, corrections every block.
 *
 * Each sample (the fast path): the strapdown step, the block's sums, and a field's
 * body-frame sum. At the block's end the corrections run in two halves on two samples,
 * so that no sample carries both: the inclination and the rest detection when the
 * block closes, the heading and the bias on the next sample. The slow path's arithmetic
 * goes through LabanVector's loops (flash counts on the ATmega328P), and so does the fast
 * path's strapdown step (docs/avr.md, "The third pass"). The stages are marked for the simavr bench
 * (LabanConfig.h); docs/estimators.md gives the cycles per stage.
 */
#include "LabanFilter.h"

#include <string.h>

#include "LabanConfig.h"
#include "LabanLevel.h"
#include "LabanVector.h"

const LabanFilterSettings LabanFilterDefaultSettings = LABAN_FILTER_DEFAULTS;

/** Time constant with which the field reference follows an undisturbed field, s. */
#define REFERENCE_TIME_CONSTANT 30.0f
/** Time the heading averages fields before their error is limited and they feed the bias, s. */
#define HEADING_WARM_UP 1.0f
/** Smoothing of the field's magnitude and dip before they are judged, s. */
#define INDICATOR_TIME_CONSTANT 0.3f

/** Time constant of the inclination at rest, s: the accelerometer then reads gravity and its
 * noise alone (0.6° a sample at 200 Hz, 0.04° over a second), and the rest detector has
 * seen a second of quiet (its minimumDuration) before it says so. */
#define REST_ACCEL_TIME_CONSTANT 1.0f
/** The gyroscope's noise per sample, rad/s (0.1 °/s: the MPU6050 at its 188 Hz bandwidth). */
#define REST_GYRO_NOISE (0.1f * LABAN_RADIANS_PER_DEGREE)

/* LabanFilterCoefficients in their order, from LabanFilterSettings' floats (LabanLevelDerive):
 * 2/τ, rates 1/τ, radians, squares. */
static const uint8_t kDerived[] LABAN_FLASH = {
    LABAN_LEVEL_ENTRY(0, LABAN_LEVEL_HALF | LABAN_LEVEL_RATE),      /* accelStageRate: 1/(τ/2), the same bits as 2/τ */
    LABAN_LEVEL_ENTRY(1, LABAN_LEVEL_RATE),                         /* magRate */
    LABAN_LEVEL_ENTRY(2, LABAN_LEVEL_RATE),                         /* restMagRate */
    LABAN_LEVEL_ENTRY(3, LABAN_LEVEL_RADIANS),                      /* headingLimit */
    LABAN_LEVEL_ENTRY(4, LABAN_LEVEL_PERCENT | LABAN_LEVEL_SQUARE), /* tolerance2 */
    LABAN_LEVEL_ENTRY(8, LABAN_LEVEL_RADIANS | LABAN_LEVEL_SQUARE), /* biasVariance0 */
    LABAN_LEVEL_ENTRY(9, LABAN_LEVEL_RADIANS | LABAN_LEVEL_SQUARE), /* biasWalk2 */
    LABAN_LEVEL_ENTRY(10, LABAN_LEVEL_RADIANS | LABAN_LEVEL_SQUARE), /* biasNoise2 */
    LABAN_LEVEL_ENTRY(11, LABAN_LEVEL_RADIANS),                     /* biasLimit */
    LABAN_LEVEL_ENTRY(12, LABAN_LEVEL_SQUARE | LABAN_LEVEL_RATE),    /* inversePush2 */
    LABAN_LEVEL_ENTRY(13, LABAN_LEVEL_RATE),                        /* restBiasRate */
    LABAN_LEVEL_ENTRY(14, 0u),                                      /* correctionInterval */
    LABAN_LEVEL_ENTRY(5, 0u),                                       /* fieldTimes[0]: firstFieldTime */
    LABAN_LEVEL_ENTRY(6, 0u),                                       /* fieldTimes[1]: newFieldTime */
    LABAN_LEVEL_ENTRY(7, LABAN_LEVEL_RADIANS),                      /* proofTurn */
};

void LabanFilterSetSettings(LabanFilter *const filter, const LabanFilterSettings *const settings) {
    const LabanFilterSettings *const s = settings;
    LabanFilterCoefficients *const c = &filter->coefficients;
    LabanLevelDerive(&c->accelStageRate, &s->accelTimeConstant, kDerived, sizeof kDerived);
    LabanLevelTurnTo(c->declinationTurn, -LabanRadiansFromDegrees(s->declination));
    LabanStillnessSetSettings(&filter->rest, &s->rest);
}

void LabanFilterInitialise(LabanFilter *const filter, const LabanFilterSettings *const settings) {
    memset(filter, 0, sizeof *filter);
    filter->strapdown[0] = 1.0f;
    filter->inclination[0] = 1.0f;
    filter->heading[0] = 1.0f;
    LabanStillnessInitialise(&filter->rest, &settings->rest);
    LabanFilterSetSettings(filter, settings);
    filter->biasVariance = filter->coefficients.biasVariance0;
}

/* The block's field turned into I (out), from its mean in the body (left by CloseBlock,
 * used up here). While the fields were read the body turned: field k, read lag_k
 * before the block's end, is turned back by φ_k = ω·lag_k (ω the block's rate) to
 * belong with the strapdown orientation at the end. To first order that is
 * m_k - ω × (lag_k m_k); the field is near constant over a block, so Σ lag_k m_k ≈
 * lag Σ m_k with `lag` the mean lag; the second order is left out: a direction error
 * of φ²/2 (2e-3 rad at 200°/s over half of 40 ms, 1e-4 rad at 50°/s). */
static void FieldIntoInertial(LabanFilter *const filter, float *const out, const float *const rate) {
    const float lag = filter->block.samples.duration - filter->block.fieldTimes; /* the mean time, by CloseBlock */
    float *const mean = filter->block.fieldSum; /* Σ m_k / n, by CloseBlock */
    float first[3];
    LabanVectorCross(first, rate, mean);
    LabanVectorAxpy(mean, -lag, first, 3); /* m - ω × (lag m) */
    LabanVectorRotate(out, filter->strapdown, mean, false);
}

/* Inclination: gravity in I low-passed by two stages; writes the correction's change
 * (a rotation vector in I, rad) and returns whether it is a word on the bias (once the
 * start-up is over). */
static bool CorrectInclination(LabanFilter *const filter, const float *const accel, const float dt,
                               float *const drift) {
    /* drift: float[2], the change's (x, y); its z is 0. At start-up the blocks are
     * averaged (each block the same time, and so the same samples, as the others). */
    /* Each stage has half the time constant; at rest the shorter of the two. */
    const float motionRate = filter->coefficients.accelStageRate;
    const float restRate = 2.0f / REST_ACCEL_TIME_CONSTANT;
    const float rate = filter->half.still && restRate > motionRate ? restRate : motionRate; /* the last block's verdict */
    float *const first = filter->accelStage[0];
    float *const second = filter->accelStage[1];
    bool startUp;
    const float k = LabanLevelGain(dt, rate, filter->accelCount, &startUp);
    LabanVectorBlend(first, accel, k, 3);
    /* At start-up the first stage is the average of all blocks so far; a second average
     * of those averages would keep the first readings' weight for longer. */
    LabanVectorBlend(second, first, startUp ? 1.0f : k, 3);
    LabanVectorAddScalar(&filter->accelCount, 1.0f);
    memcpy(drift, filter->correction, sizeof filter->correction); /* unchanged if no upright exists */
    (void)LabanLevelUprightTo(filter->inclination, second, filter->correction);
    LabanVectorSubtract(drift, filter->correction, drift, 2);
    return !startUp && filter->accelCount * dt * rate > 2.0f;
}

/* True when the field (its horizontal and vertical parts in the level frame, µT) is
 * within the tolerance of a reference: |f - reference| <= tolerance·|reference|. */
static bool Near(const LabanFilter *const filter, const float *const field, const float *const reference) {
    float difference[2];
    LabanVectorSubtract(difference, field, reference, 2);
    const float tolerance2 = filter->coefficients.tolerance2;
    return LabanVectorSquares(difference, 2) <= tolerance2 * LabanVectorSquares(reference, 2);
}

/* Follows the field's candidate for a new reference: the running mean of the field
 * since it became steady (within the tolerance of that mean), with the turn of the
 * body meanwhile. */
static void FollowCandidate(LabanFilter *const filter, const bool follow, const float dt) {
    /* None yet: the candidate (0, 0) is near no field. */
    if (follow && Near(filter, filter->fieldSmooth, filter->candidate)) {
        LabanVectorAddScalar(&filter->steadyTime, dt);
        /* the block's mean rate (less the bias): CorrectHeading's block, closed (a first
         * field, from an open block, finds no candidate to follow) */
        LabanVectorAddScalar(&filter->steadyTurn, sqrtf(LabanVectorSquares(filter->block.sums.closed.rate, 3)) * dt);
    } else {
        filter->steadyTime = 0.0f;
        filter->steadyTurn = 0.0f;
        filter->candidateCount = 0.0f; /* the mean starts again: a gain of 1 */
    }
    LabanVectorAddScalar(&filter->candidateCount, 1.0f);
    LabanVectorBlend(filter->candidate, filter->fieldSmooth, 1.0f / filter->candidateCount, 2);
}

/* Judges the field (its horizontal and vertical parts in the level frame, µT, smoothed,
 * against the reference) and returns true when it may correct the heading. A disturbed
 * field that stays steady while the body turns far enough becomes the reference, and
 * the heading starts again. */
LABAN_NOINLINE static bool AcceptField(LabanFilter *const filter, const float *const field, const float dt) {
    const float smooth = LabanLevelGain(dt, 1.0f / INDICATOR_TIME_CONSTANT, filter->smoothCount, NULL);
    LabanVectorAddScalar(&filter->smoothCount, 1.0f);
    LabanVectorBlend(filter->fieldSmooth, field, smooth, 2);
    filter->fieldSeen = true;
    /* The first readings form the reference (the first one through the blend at the
     * end, with a gain of 1). */
    const bool forming = !filter->fieldProven && filter->headingTime < HEADING_WARM_UP;
    const bool matches = forming || Near(filter, filter->fieldSmooth, filter->reference);
    /* A disturbed field, or any before a reference is proven, is a candidate: steady for
     * long enough (firstFieldTime before the first proof, newFieldTime after) while the
     * body turned, it is the Earth's, here. */
    const bool candidate = !matches || !filter->fieldProven;
    FollowCandidate(filter, candidate, dt);
    const bool proof =
        candidate &&
        filter->steadyTime >= filter->coefficients.fieldTimes[filter->fieldProven] &&
        filter->steadyTurn >= filter->coefficients.proofTurn;
    if (!matches) {
        if (!proof) {
            filter->magDisturbed = true;
            return false;
        }
        /* A new field: the reference (through the blend below, with a gain of 1 from a
         * count of 0), and the heading starts again. */
        filter->magCount = 0.0f;
        filter->headingTime = 0.0f;
        filter->steadyTime = 0.0f;
        filter->steadyTurn = 0.0f;
    }
    filter->fieldProven = filter->fieldProven || proof;
    filter->magDisturbed = false;
    LabanVectorBlend(filter->reference, field, LabanLevelGain(dt, 1.0f / REFERENCE_TIME_CONSTANT, filter->magCount, NULL),
                     2);
    return true;
}

/* Heading: the block's field turned into I and levelled; writes the heading
 * correction's drift (a turn about Up, seen in I, rad) and returns true when it is a
 * word on the bias (settled, from a proven field). */
LABAN_NOINLINE static bool CorrectHeading(LabanFilter *const filter, const float *const fieldInertial,
                                          const float fields, float *const drift) {
    /* fields: how many readings fieldInertial is the mean of */
    const LabanFilterCoefficients *const c = &filter->coefficients;
    const float dt = filter->fieldTime;
    const bool still = filter->half.still;
    filter->fieldTime = 0.0f;
    /* The field in the magnetic frame the heading makes of the level one: turned by
     * heading ⊗ inclination, I -> magnetic NWU: (north, west, up). */
    float toMagnetic[4];
    LabanLevelTurnProduct(toMagnetic, filter->heading, filter->inclination, 4);
    float magnetic[3];
    LabanVectorRotate(magnetic, toMagnetic, fieldInertial, false);
    const float *const horizontal = magnetic; /* north, west */
    const float horizontal2 = LabanVectorSquares(horizontal, 2);
    const float norm2 = horizontal2 + magnetic[2] * magnetic[2];
    if (!(horizontal2 > 1e-6f * norm2)) { /* also false for an infinite or NaN field (inf > inf) */
        return false;
    }
    const float field[2] = {sqrtf(horizontal2), magnetic[2]};
    if (!AcceptField(filter, field, dt)) {
        return false;
    }
    const bool warm = filter->headingTime >= HEADING_WARM_UP;
    /* The error e (the field's angle west of north) as the measure 4·tan(e/4), within
     * e³/48 of e (0.06 % at 10°, 4 for π at 180°), by the half angle's cosine as in
     * LabanLevelUprightTo, no atan2: tan(e/4) = west / (|h| + north + √(2|h| (|h| + north))).
     * Settled, an error beyond the limit counts as the limit. */
    const float sum = field[0] + horizontal[0]; /* >= 0: the rounded √ is never below |north| */
    const float denominator = sum + sqrtf((field[0] + field[0]) * sum);
    const float quarter = denominator > 0.0f ? horizontal[1] / denominator : 1.0f; /* exactly south: 180° */
    const float error = LabanLevelClamp(4.0f * quarter, warm ? c->headingLimit : (float)INFINITY);
    bool startUp;
    const float gain = LabanLevelGain(dt, still ? c->restMagRate : c->magRate, filter->magCount / fields, &startUp);
    const float change = -gain * error;
    /* The step: the turn by 4·atan(change/4), the measure's inverse (by e itself when the
     * gain is 1). */
    float step[2];
    LabanLevelTurnBy(step, change);
    float heading[2]; /* the step composed with the heading, kept at unit length (rounding shrinks it) */
    LabanLevelTurnProduct(heading, step, filter->heading, 2);
    LabanVectorUnitStep(heading, 2);
    memcpy(filter->heading, heading, sizeof heading);
    LabanVectorAddScalar(&filter->magCount, fields);
    LabanVectorAddScalar(&filter->headingTime, dt);
    if (!(warm && !startUp && filter->fieldProven)) {
        return false;
    }
    /* A turn about Up, seen in I: Up turned back by the inclination. */
    const float up[3] = {0.0f, 0.0f, change};
    LabanVectorRotate(drift, filter->inclination, up, true);
    return true;
}

/* One word on the bias, a correction's drift (rad in I over the block) against noise
 * `noise2` ((rad/s)²): its Kalman gain times the drift added into `sum`, the variance
 * reduced by the share of the three axes it tells about; returns the gain. */
static float BiasWord(LabanFilter *const filter, float *const sum, const float *const drift, const float noise2,
                      const float share) {
    const float gain = filter->biasVariance / (filter->biasVariance + noise2);
    filter->biasVariance *= 1.0f - share * gain;
    LabanVectorAxpy(sum, gain, drift, 3);
    return gain;
}

/* The first half of a block's corrections, when it closes: inclination and rest. The
 * block's sums of turns are spent here; their place keeps the block's mean rate (less the
 * bias) for the second half, and the field's sums become its means. */
static void CloseBlock(LabanFilter *const filter) {
    LABAN_STAGE(LABAN_STAGE_ACCELEROMETER);
    LabanFilterHalf *const half = &filter->half;
    const LabanStillnessBlock *const block = &filter->block.samples;
    const float dt = block->duration;
    const float inverse = 1.0f / block->count;
    float accel[3];
    {
        /* Σ φ_k × a_k = Φ × Σ a_k - Σ Φ_k × a_k: the exact first-order turn of each sample
         * (summed as halves, Φ/2: the same bits halved, so 2/n undoes it exactly). */
        float mean[3];
        float first[3];
        LabanVectorScale(mean, inverse, block->sum[LABAN_STILLNESS_ACCELEROMETER], 3);
        LabanVectorCross(first, filter->block.sums.open.angle, block->sum[LABAN_STILLNESS_ACCELEROMETER]);
        LabanVectorAxpy(first, -1.0f, filter->block.sums.open.accelMoment, 3);
        LabanVectorAxpy(mean, -(inverse + inverse), first, 3);
        LabanVectorRotate(accel, filter->strapdown, mean, false);
    }
    float *const rate = filter->block.sums.closed.rate;
    LabanVectorScale(rate, inverse, block->sum[LABAN_STILLNESS_GYROSCOPE], 3);
    LabanVectorSubtract(rate, rate, filter->bias, 3);
    float push[3];
    LabanVectorSubtract(push, accel, filter->accelStage[1], 3);
    half->push2 = LabanVectorSquares(push, 3);
    half->accelWord = CorrectInclination(filter, accel, dt, half->accelDrift);

    LABAN_STAGE(LABAN_STAGE_REST);
    (void)LabanStillnessUpdateBlock(&filter->rest, block);
    if (filter->block.fieldCount > 0.0f) {
        /* the fields' mean and their times' mean in place of their sums (FieldIntoInertial) */
        LabanVectorMultiplyBy(filter->block.fieldSum, 1.0f / filter->block.fieldCount, 4);
        LabanStillnessUpdateField(&filter->rest, filter->block.fieldSum);
    }
    half->still = LabanStillnessIsStill(&filter->rest);
    half->pending = true;
}

/* The second half, on the next sample (before its strapdown step): heading and bias. */
static void FinishBlock(LabanFilter *const filter) {
    LABAN_STAGE(LABAN_STAGE_MAGNETOMETER);
    const LabanFilterCoefficients *const c = &filter->coefficients;
    LabanFilterHalf *const half = &filter->half;
    const float dt = filter->block.samples.duration;
    const float *const rate = filter->block.sums.closed.rate; /* the bias has not changed since */
    float magDrift[3];
    bool magWord = false;
    if (filter->block.fieldCount > 0.0f) {
        float field[3];
        FieldIntoInertial(filter, field, rate);
        magWord = CorrectHeading(filter, field, filter->block.fieldCount, magDrift);
    }

    LABAN_STAGE(LABAN_STAGE_BIAS);
    if (half->still) {
        /* The block's mean gyroscope (noise σ²/n) with the Kalman gain P/(P + σ²/n) while
         * that exceeds the low-pass's: a rest's first block gives an uncertain bias at once
         * (a fresh board's offset), a long rest settles to restBiasTimeConstant. */
        const float noise = REST_GYRO_NOISE * REST_GYRO_NOISE / filter->block.samples.count;
        const float steady = LabanLevelSteadyGain(dt, c->restBiasRate);
        const float optimal = filter->biasVariance / (filter->biasVariance + noise);
        const float k = optimal > steady ? optimal : steady;
        LabanVectorAxpy(filter->bias, k, rate, 3); /* k·(gyro - bias): the same bits as a blend */
        /* The estimate's variance as the low-pass filter carries it: the old error fades
         * as (1 - k)², the block mean's noise adds k²·σ²/n. */
        filter->biasVariance = (1.0f - k) * (1.0f - k) * filter->biasVariance + k * k * noise;
    } else if (dt > 0.0f) {
        LabanVectorAddScalar(&filter->biasVariance, c->biasWalk2 * dt);
        /* at most the uncertainty before any rest (the variance is never negative) */
        filter->biasVariance = LabanLevelClamp(filter->biasVariance, c->biasVariance0);
        const float inverseDt = 1.0f / dt;
        const float noise2 = c->biasNoise2 * inverseDt;
        /* The accelerometer tells about the two axes across gravity, the field about the
         * third: their gains one after the other, their drifts so weighted turned into the
         * body at once, each axis's word limited to the gains' share of the limit. */
        float drift[3] = {0.0f, 0.0f, 0.0f};
        float gains = 0.0f;
        if (half->accelWord) {
            gains = BiasWord(filter, drift, half->accelDrift, noise2 * (1.0f + half->push2 * c->inversePush2), 2.0f / 3.0f);
        }
        if (magWord) {
            gains += BiasWord(filter, drift, magDrift, noise2, 1.0f / 3.0f);
        }
        float body[3];
        LabanVectorRotate(body, filter->strapdown, drift, true);
        const float limit = gains * c->biasLimit;
        for (size_t i = 0; i < 3; i++) {
            filter->bias[i] += LabanLevelClamp(-body[i] * inverseDt, limit);
        }
    }
    /* The strapdown back to a unit quaternion once a block (each step grows it by |g|²,
     * θ²/4 for a sample's turn θ): a square root and a division, whatever it strayed by. */
    float *const q = filter->strapdown;
    LabanVectorMultiplyBy(q, 1.0f / sqrtf(LabanVectorSquares(q, 4)), 4);
    memset(&filter->block, 0, sizeof filter->block);
    half->pending = false;
}

/* The strapdown step, q ⊗ (1, g) with h = (ω - b)·dt/2 and g = h·(1 + |h|²/3), the
 * series of tan|h| (renormalised once a block): w' = w - v·g, v' = v + (v × g + w g);
 * and the body's turn since the block began, Φ += 2h (kept as Φ/2: one addition per
 * axis). Renormalised, (1, g) turns by 2·atan|g| = 2|h| - (4/15)|h|⁵ + …: the sample's
 * turn to fifth order, where the plain (1, h) turns by 2·atan|h|, short by (2/3)|h|³ a
 * sample (0.58° in 2 s at 460 °/s and 50 Hz; tests/python/test_estimators.py). It runs
 * every sample, through LabanVector's loops (flash). */
static void Integrate(LabanFilter *const filter, const float *const gyro, const float half) {
    float *const q = filter->strapdown;
    float *const v = &q[1];
    float h[3];
    LabanVectorSubtract(h, gyro, filter->bias, 3);
    LabanVectorMultiplyBy(h, half, 3);
    LabanVectorAdd(filter->block.sums.open.angle, h, 3); /* Φ/2 += h */
    LabanVectorMultiplyBy(h, 1.0f + LabanVectorSquares(h, 3) * (1.0f / 3.0f), 3); /* g */
    float turn[3];
    LabanVectorCross(turn, v, h);
    LabanVectorAxpy(turn, q[0], h, 3);
    q[0] -= LabanVectorDot(v, h, 3);
    LabanVectorAdd(v, turn, 3);
}

/* The block's sums (LabanStillnessBlock) and Σ Φ_k/2 × a_k, for turning its mean
 * accelerometer into I exactly to first order (CloseBlock). */
static void Accumulate(LabanFilter *const filter, const float *const gyro, const float *const accel,
                                      const float dt) {
    float moment[3]; /* Φ × a, added: the same rounding as written out */
    LabanVectorCross(moment, filter->block.sums.open.angle, accel);
    LabanVectorAdd(filter->block.sums.open.accelMoment, moment, 3);
    LabanStillnessAccumulate(&filter->block.samples, gyro, accel, dt);
}

void LabanFilterUpdate(LabanFilter *const filter, const LabanVector3 *const gyroscope,
                       const LabanVector3 *const accelerometer, const LabanVector3 *const magnetometer, const float dt) {
    /* A LabanVector3 is three floats in a row: read in place, not copied. */
    const float *const gyro = &gyroscope->x;
    const float *const accel = &accelerometer->x;
    if (!LabanVectorIsFinite(gyro, 3) || !LabanVectorIsFinite(accel, 3) || !isfinite(dt) || dt < 0.0f) {
        return;
    }
    const float *const field = magnetometer != NULL ? &magnetometer->x : NULL;
    const bool hasField = field != NULL && LabanVectorIsFinite(field, 3) && LabanVectorSquares(field, 3) > 0.0f;
    if (filter->half.pending) {
        FinishBlock(filter);
    }
    LABAN_STAGE(LABAN_STAGE_STRAPDOWN);
    const float halfDt = 0.5f * dt;
    if (!filter->initialised) {
        /* The first reading: the strapdown frame starts level (its roll and pitch). The
         * blocks do the rest: the first block's gravity enters with a gain of 1
         * (LabanLevelGain averages at first), and so does the first field, on its own
         * sample (below). */
        if (!LabanLevelUprightTo(filter->strapdown, accel, NULL)) {
            return; /* a zero or downward reading (the strapdown stays the identity): wait for another */
        }
        filter->initialised = true;
    } else {
        Integrate(filter, gyro, halfDt);
    }
    Accumulate(filter, gyro, accel, dt);
    LabanVectorAddScalar(&filter->fieldTime, dt);
    const bool firstField = hasField && !filter->fieldSeen;
    if (hasField && !firstField) {
        LabanVectorAdd(filter->block.fieldSum, field, 3);
        LabanVectorAddScalar(&filter->block.fieldTimes, filter->block.samples.duration);
        LabanVectorAddScalar(&filter->block.fieldCount, 1.0f);
    }
    /* A block ends at the sample nearest correctionInterval (half a sample early, so
     * that float rounding of the summed dt never decides). */
    if (filter->block.samples.duration + halfDt >= filter->coefficients.correctionInterval) {
        CloseBlock(filter);
    }
    if (firstField) {
        /* The first field (not summed): the reference and the heading form from it at
         * once, on its own sample, with a gain of 1. */
        LABAN_STAGE(LABAN_STAGE_MAGNETOMETER);
        float inertial[3];
        float none[3]; /* no drift before the heading has settled */
        LabanVectorRotate(inertial, filter->strapdown, field, false);
        CorrectHeading(filter, inertial, 1.0f, none);
        LabanStillnessUpdateField(&filter->rest, field);
    }
    LABAN_STAGE(LABAN_STAGE_UPDATE);
}

LabanQuaternion LabanFilterGetQuaternion(const LabanFilter *const filter) {
    float turn[2];
    float product[4];
    LabanQuaternion unit; /* four floats in a row (w, x, y, z), as a LabanVector3 is three: written in place */
    float *const q = &unit.w;
    /* The turns' product as it is: the Newton step below scales the whole quaternion to
     * unit length (the strapdown's norm grows by up to 1e-5 within a block; the two unit
     * turns' product is a rounding away from it). */
    LabanLevelTurnProduct(turn, filter->coefficients.declinationTurn, filter->heading, 2);
    LabanVectorMultiply(product, filter->inclination, filter->strapdown);
    LabanLevelTurnProduct(q, turn, product, 4);
    LabanVectorUnitStep(q, 4);
    return unit;
}

LabanQuaternion LabanFilterGetStrapdown(const LabanFilter *const filter) {
    float q[4];
    memcpy(q, filter->strapdown, sizeof q);
    LabanVectorUnitStep(q, 4); /* unit length, as GetQuaternion */
    const LabanQuaternion strapdown = {q[0], q[1], q[2], q[3]};
    return strapdown;
}

bool LabanFilterFieldUsed(const LabanFilter *const filter) { return filter->fieldSeen && !filter->magDisturbed; }

uint8_t LabanFilterGetStatus(const LabanFilter *const filter, const float settledDps) {
    const float settled = LabanRadiansFromDegrees(settledDps);
    return (uint8_t)((LabanFilterFieldUsed(filter) ? LABAN_FILTER_STATUS_FIELD_USED : 0u) |
                     (LabanStillnessIsStill(&filter->rest) ? LABAN_FILTER_STATUS_STILL : 0u) |
                     (filter->biasVariance > settled * settled ? LABAN_FILTER_STATUS_BIAS_UNSETTLED : 0u));
}

LabanFilterDiagnostics LabanFilterGetDiagnostics(const LabanFilter *const filter) {
    LabanFilterDiagnostics diagnostics;
    diagnostics.initialised = filter->initialised;
    diagnostics.still = LabanStillnessIsStill(&filter->rest);
    diagnostics.magDisturbed = filter->magDisturbed;
    diagnostics.fieldProven = filter->fieldProven;
    diagnostics.magNormReference = sqrtf(LabanVectorSquares(filter->reference, 2));
    diagnostics.magDipReference = LabanDegreesFromRadians(LabanLevelAtan2(-filter->reference[1], filter->reference[0]));
    diagnostics.bias = LabanVector3Make(filter->bias[0], filter->bias[1], filter->bias[2]);
    diagnostics.biasUncertainty = LabanDegreesFromRadians(sqrtf(filter->biasVariance));
    return diagnostics;
}

void LabanFilterRun(LabanFilter *const filter, const float *const gyroscope, const float *const accelerometer,
                    const float *const magnetometer, const float *const dt, const size_t dtStride, const size_t count,
                    float *const quaternions) {
    const LabanVector3 none = LabanVector3Make(NAN, NAN, NAN);
    for (size_t index = 0; index < count; index++) {
        const LabanVector3 gyro = LabanVector3FromRow(gyroscope, index);
        const LabanVector3 accel = LabanVector3FromRow(accelerometer, index);
        const LabanVector3 field = magnetometer != NULL ? LabanVector3FromRow(magnetometer, index) : none;
        LabanFilterUpdate(filter, &gyro, &accel, &field, dt[index * dtStride]);
        const LabanQuaternion q = LabanFilterGetQuaternion(filter);
        quaternions[4 * index + 0] = q.w;
        quaternions[4 * index + 1] = q.x;
        quaternions[4 * index + 2] = q.y;
        quaternions[4 * index + 3] = q.z;
    }
}
