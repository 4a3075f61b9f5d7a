/**
 * @file LabanVector.c
 * @brief Small-array arithmetic, one loop per operation.
 */
#include "LabanVector.h"
#include "LabanConfig.h"

#include <math.h>

LABAN_NOINLINE void LabanVectorClear(float *const x, const uint8_t n) {
    for (uint8_t i = 0; i < n; i++) {
        x[i] = 0.0f;
    }
}

void LabanVectorAdd(float *const y, const float *const x, const uint8_t n) {
    for (uint8_t i = 0; i < n; i++) {
        y[i] += x[i];
    }
}

LABAN_NOINLINE void LabanVectorAddScalar(float *const y, const float a) { *y += a; }

LABAN_NOINLINE void LabanVectorMultiplyBy(float *const x, const float a, const uint8_t n) {
    for (uint8_t i = 0; i < n; i++) {
        x[i] *= a;
    }
}

void LabanVectorUnitStep(float *const x, const uint8_t n) {
    LabanVectorMultiplyBy(x, 1.5f - 0.5f * LabanVectorSquares(x, n), n);
}

void LabanVectorScale(float *const out, const float a, const float *const x, const uint8_t n) {
    LabanVectorClear(out, n);
    LabanVectorAxpy(out, a, x, n);
}

void LabanVectorAxpy(float *const y, const float a, const float *const x, const uint8_t n) {
    for (uint8_t i = 0; i < n; i++) {
        y[i] += a * x[i];
    }
}

void LabanVectorBlend(float *const y, const float *const x, const float k, const uint8_t n) {
    for (uint8_t i = 0; i < n; i++) {
        y[i] += k * (x[i] - y[i]);
    }
}

void LabanVectorSubtract(float *const out, const float *const a, const float *const b, const uint8_t n) {
    for (uint8_t i = 0; i < n; i++) {
        out[i] = a[i] - b[i];
    }
}

float LabanVectorDot(const float *const a, const float *const b, const uint8_t n) {
    float sum = 0.0f;
    for (uint8_t i = 0; i < n; i++) {
        sum += a[i] * b[i];
    }
    return sum;
}

float LabanVectorSquares(const float *const x, const uint8_t n) {
    float sum = x[0] * x[0];
    for (uint8_t i = 1; i < n; i++) {
        sum += x[i] * x[i];
    }
    return sum;
}

void LabanVectorCross(float *const out, const float *const a, const float *const b) {
    /* out[i] = a[i+1] b[i+2] - a[i+2] b[i+1], indices mod 3: j and k walk 1, 2, 0 and 2, 0, 1. */
    uint8_t j = 1;
    uint8_t k = 2;
    for (uint8_t i = 0; i < 3; i++) {
        out[i] = a[j] * b[k] - a[k] * b[j];
        j = k;
        k = i;
    }
}

bool LabanVectorIsFinite(const float *const x, const uint8_t n) {
    for (uint8_t i = 0; i < n; i++) {
        if (!isfinite(x[i])) {
            return false;
        }
    }
    return true;
}

void LabanVectorMultiply(float *const out, const float *const a, const float *const b) {
    /* out_w = a_w b_w - a_v · b_v;  out_v = a_v × b_v + a_w b_v + b_w a_v. */
    LabanVectorCross(&out[1], &a[1], &b[1]);
    out[0] = a[0] * b[0] - LabanVectorDot(&a[1], &b[1], 3);
    LabanVectorAxpy(&out[1], a[0], &b[1], 3);
    LabanVectorAxpy(&out[1], b[0], &a[1], 3);
}

void LabanVectorRotate(float *const out, const float *const q, const float *const v, const bool inverse) {
    float u[3]; /* the vector part, negated for the inverse */
    float t[3]; /* 2 (u × v) */
    for (uint8_t i = 0; i < 3; i++) {
        u[i] = inverse ? -q[i + 1] : q[i + 1];
    }
    LabanVectorCross(t, u, v);
    LabanVectorAdd(t, t, 3);
    LabanVectorCross(out, u, t);
    LabanVectorAdd(out, v, 3);
    LabanVectorAxpy(out, q[0], t, 3);
}
