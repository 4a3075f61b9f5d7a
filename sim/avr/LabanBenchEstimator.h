/**
 * @file LabanBenchEstimator.h
 * @brief What the bench program (LabanBench.c) needs from the code it measures: one
 *        implementation per build (LabanBenchEstimator.c for the estimators and the
 *        baseline, probes/LabanBenchProbe.c for the runner's own tests).
 *
 * Units of the input record: LabanBenchInputIndex (sim/LabanBenchMailbox.h).
 */
#ifndef LABAN_BENCH_ESTIMATOR_H
#define LABAN_BENCH_ESTIMATOR_H

#include <stdint.h>

/** The estimator's name, at most LABAN_BENCH_NAME_SIZE characters. */
extern const char LabanBenchEstimatorName[];

/** sizeof the estimator's state, bytes. */
uint16_t LabanBenchEstimatorStateSize(void);

/** Initialises the state with the estimator's default settings. */
void LabanBenchEstimatorInitialise(void);

/** One sample. Opens stage 1 (LABAN_STAGE) right before the estimator's update call and
 *  closes it (0) right after, so that only the update is counted. */
void LabanBenchEstimatorUpdate(const float *input);

/** The current output, LABAN_BENCH_OUTPUT_FLOATS floats (a quaternion w, x, y, z). */
void LabanBenchEstimatorOutput(float *output);

#endif
