/**
 * @file LabanBenchConfig.h
 * @brief Forced into every source of a bench build (avr-gcc -include): turns the core's
 *        stage markers (LABAN_STAGE, src/core/LabanConfig.h) into one write of the
 *        stage number to GPIOR0, which the runner watches (sim/LabanBenchMailbox.h).
 *        An OUT instruction: one cycle and two bytes of flash per marker.
 */
#ifndef LABAN_BENCH_CONFIG_H
#define LABAN_BENCH_CONFIG_H

#include "LabanBenchMailbox.h"

#define LABAN_STAGE(n) (*(volatile uint8_t *)LABAN_BENCH_STAGE_PORT = (uint8_t)(n))

#endif
