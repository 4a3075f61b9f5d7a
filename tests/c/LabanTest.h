/*
 * Minimal assertion helpers for Laban's C unit tests: each test program counts
 * failed checks, prints each with file and line, and exits non-zero on any.
 *
 * Every test program runs on the host (ctest) and, unchanged, on an emulated Cortex-M3
 * and Cortex-M4F (tests/arm, `make test-arm`), where stdio reaches the host through
 * semihosting. So a test uses only <stdio.h> output, <math.h> and plain C99, keeps
 * large arrays static (the stack is 128 kB there), and ends with
 * `return LabanTestFinish("test_name");` from main: the ARM runner also requires that
 * summary line.
 */
#ifndef LABAN_TEST_H
#define LABAN_TEST_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>

static int labanTestFailures = 0;
static int labanTestChecks = 0;

#define CHECK(condition)                                                          \
    do {                                                                          \
        labanTestChecks++;                                                        \
        if (!(condition)) {                                                       \
            labanTestFailures++;                                                  \
            fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #condition); \
        }                                                                         \
    } while (0)

#define CHECK_NEAR(actual, expected, tolerance)                                   \
    do {                                                                          \
        const double labanActual = (double)(actual);                              \
        const double labanExpected = (double)(expected);                          \
        labanTestChecks++;                                                        \
        if (!(fabs(labanActual - labanExpected) <= (double)(tolerance))) {        \
            labanTestFailures++;                                                  \
            fprintf(stderr, "%s:%d: %s = %.9g, expected %.9g (tolerance %.3g)\n",  \
                    __FILE__, __LINE__, #actual, labanActual, labanExpected, (double)(tolerance)); \
        }                                                                         \
    } while (0)

/* Relative comparison: |a - e| <= rtol·|e| + atol. */
#define CHECK_CLOSE(actual, expected, rtol, atol)                                 \
    CHECK_NEAR(actual, expected, (double)(rtol) * fabs((double)(expected)) + (double)(atol))

/* Ends a test program: prints a summary, returns the exit status. */
static inline int LabanTestFinish(const char *const name) {
    printf("%s: %d checks, %d failed\n", name, labanTestChecks, labanTestFailures);
    return labanTestFailures == 0 ? 0 : 1;
}

/* a - b in degrees, wrapped into [-180, 180]. */
static inline double LabanTestAngleDifference(const double a, const double b) {
    double d = fmod(a - b, 360.0);
    if (d > 180.0) d -= 360.0;
    if (d < -180.0) d += 360.0;
    return d;
}

/* Seeded pseudo-random numbers (xorshift64*), uniform in [low, high). */
typedef struct {
    uint64_t state;
} LabanTestRandom;

static inline double LabanTestUniform(LabanTestRandom *const random, const double low, const double high) {
    random->state ^= random->state >> 12;
    random->state ^= random->state << 25;
    random->state ^= random->state >> 27;
    const uint64_t value = random->state * 2685821657736338717ull;
    return low + (high - low) * (double)(value >> 11) / 9007199254740992.0;
}

#endif
