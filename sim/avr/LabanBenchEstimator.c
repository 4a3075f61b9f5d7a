/**
 * @file LabanBenchEstimator.c
 * @brief Every call the bench makes to an estimator, in one place: when an estimator's
 *        API changes, this is the file to edit. One variant per build:
 *        LABAN_BENCH_LABAN (LabanFilter), LABAN_BENCH_SEED (LabanSeedFilter), or neither:
 *        the baseline, which links no estimator (its flash and RAM are the bench's own).
 *
 * Each estimator runs with its documented default settings, as the host's
 * laban.estimators.estimate does when given no settings.
 */
#include "LabanBenchEstimator.h"

#include "LabanBenchMailbox.h"
#include "LabanConfig.h"

#if defined(LABAN_BENCH_LABAN) || defined(LABAN_BENCH_SEED)
#include "LabanMath.h"

static LabanVector3 Row(const float *const input, const int index) {
    return LabanVector3Make(input[index], input[index + 1], input[index + 2]);
}

static void Quaternion(const LabanQuaternion q, float *const output) {
    output[0] = q.w;
    output[1] = q.x;
    output[2] = q.y;
    output[3] = q.z;
}
#endif

#if defined(LABAN_BENCH_LABAN)
#include "LabanFilter.h"

const char LabanBenchEstimatorName[] = "laban";
static LabanFilter state;

uint16_t LabanBenchEstimatorStateSize(void) { return (uint16_t)sizeof state; }

void LabanBenchEstimatorInitialise(void) { LabanFilterInitialise(&state, &LabanFilterDefaultSettings); }

void LabanBenchEstimatorUpdate(const float *const input) {
    const LabanVector3 gyroscope = Row(input, LABAN_BENCH_GYROSCOPE);
    const LabanVector3 accelerometer = Row(input, LABAN_BENCH_ACCELEROMETER);
    const LabanVector3 magnetometer = Row(input, LABAN_BENCH_MAGNETOMETER);
    const float dt = input[LABAN_BENCH_DT];
    LABAN_STAGE(LABAN_STAGE_UPDATE);
    LabanFilterUpdate(&state, &gyroscope, &accelerometer, &magnetometer, dt);
    LABAN_STAGE(0);
}

void LabanBenchEstimatorOutput(float *const output) { Quaternion(LabanFilterGetQuaternion(&state), output); }

#elif defined(LABAN_BENCH_SEED)
#include "LabanSeedFilter.h"

const char LabanBenchEstimatorName[] = "seed";
static LabanSeedFilter state;

uint16_t LabanBenchEstimatorStateSize(void) { return (uint16_t)sizeof state; }

void LabanBenchEstimatorInitialise(void) { LabanSeedFilterInitialise(&state, &LabanSeedFilterDefaultSettings); }

void LabanBenchEstimatorUpdate(const float *const input) {
    const LabanVector3 gyroscope = Row(input, LABAN_BENCH_GYROSCOPE);
    const LabanVector3 accelerometer = Row(input, LABAN_BENCH_ACCELEROMETER);
    const LabanVector3 magnetometer = Row(input, LABAN_BENCH_MAGNETOMETER);
    const float dt = input[LABAN_BENCH_DT];
    LABAN_STAGE(LABAN_STAGE_UPDATE);
    LabanSeedFilterUpdate(&state, &gyroscope, &accelerometer, &magnetometer, dt);
    LABAN_STAGE(0);
}

void LabanBenchEstimatorOutput(float *const output) { Quaternion(LabanSeedFilterGetQuaternion(&state), output); }

#else /* the baseline: the bench alone */

const char LabanBenchEstimatorName[] = "none";

uint16_t LabanBenchEstimatorStateSize(void) { return 0; }

void LabanBenchEstimatorInitialise(void) {}

void LabanBenchEstimatorUpdate(const float *const input) {
    (void)input;
    LABAN_STAGE(LABAN_STAGE_UPDATE);
    LABAN_STAGE(0);
}

void LabanBenchEstimatorOutput(float *const output) {
    output[0] = 1.0f;
    output[1] = 0.0f;
    output[2] = 0.0f;
    output[3] = 0.0f;
}

#endif
