/**
 * @file LabanVector.h
 * @brief Small-array arithmetic for the estimators' state: vectors as float[n] and
 *        quaternions as float[4] (w, x, y, z), passed by pointer, out of line.
 *
 * The estimators that run on the ATmega328P keep their state in arrays and do their
 * arithmetic through these functions: there every float operation is a call with its
 * register moves, so one loop in one place is a fraction of the flash that the same
 * operations written out at every use would take (n, the length, is a byte: on the 8-bit
 * core a 16-bit size_t costs its loops and every call an instruction more). The host's build inlines them
 * across files (IPO). Units are the caller's. Outputs may not alias inputs unless a
 * function says so.
 */
#ifndef LABAN_VECTOR_H
#define LABAN_VECTOR_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** x[i] = 0 for i < n. */
void LabanVectorClear(float *x, uint8_t n);

/** y[i] += x[i] for i < n (x may be y: doubles it). */
void LabanVectorAdd(float *y, const float *x, uint8_t n);

/**
 * out[i] = a·x[i] for i < n, summed into zeros: LabanVectorClear then LabanVectorAxpy,
 * so a product of -0 gives +0 (out may not be x).
 */
void LabanVectorScale(float *out, float a, const float *x, uint8_t n);

/**
 * *y += a: one addition out of line. On the ATmega328P the call is smaller than the
 * loads and stores of a state's float around an addition written in place.
 */
void LabanVectorAddScalar(float *y, float a);

/** x[i] *= a for i < n, in place. */
void LabanVectorMultiplyBy(float *x, float a, uint8_t n);

/**
 * x scaled by one Newton step for 1/|x|, (3 - |x|²)/2: unit length for an x within about
 * 1e-3 of it (a quaternion, or a turn about Up as (w, z)).
 */
void LabanVectorUnitStep(float *x, uint8_t n);

/** y[i] += a·x[i] for i < n (y may be x). */
void LabanVectorAxpy(float *y, float a, const float *x, uint8_t n);

/** y[i] += k·(x[i] - y[i]) for i < n: a first-order low-pass step towards x. */
void LabanVectorBlend(float *y, const float *x, float k, uint8_t n);

/** out[i] = a[i] - b[i] for i < n (out may be a or b). */
void LabanVectorSubtract(float *out, const float *a, const float *b, uint8_t n);

/** Σ a[i]·b[i] for i < n. */
float LabanVectorDot(const float *a, const float *b, uint8_t n);

/**
 * Σ x[i]² for i < n, n >= 1, summed from the first square: the same bits as
 * LabanVectorDot(x, x, n) (a square is never -0), one addition fewer.
 */
float LabanVectorSquares(const float *x, uint8_t n);

/** out = a × b, 3-vectors (out may not alias a or b). */
void LabanVectorCross(float *out, const float *a, const float *b);

/** True when all n values are finite. */
bool LabanVectorIsFinite(const float *x, uint8_t n);

/** out = a ⊗ b, quaternions (w, x, y, z) (out may not alias a or b): 16 products, 12 sums. */
void LabanVectorMultiply(float *out, const float *a, const float *b);

/**
 * out = v rotated by the unit quaternion q (inverse = false), or by its inverse
 * (inverse = true): v + 2w (u × v) + 2 u × (u × v), u = ±(x, y, z); 18 products,
 * 12 sums. out may not alias v.
 */
void LabanVectorRotate(float *out, const float *q, const float *v, bool inverse);

#ifdef __cplusplus
}
#endif

#endif
