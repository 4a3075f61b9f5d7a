/**
 * @file LabanCalibration.c
 * @brief out = M · (in - offset).
 */
#include "LabanCalibration.h"
#include "LabanConfig.h"
#include "LabanVector.h"

#include <string.h>

const LabanSensorCalibration LabanSensorCalibrationIdentity = {
    {0.0f, 0.0f, 0.0f},
    {{{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}}},
};

/* out = M · (in - offset), M of the given shape (a LABAN_CALIBRATION_SHAPE_*): each row's
 * dot product (LabanVectorDot: the same products and sums in the same order as
 * LabanMatrix3MultiplyVector's, from a zero, so the same numbers but for the sign of a
 * zero result), or for a diagonal or identity matrix the same without its terms of zero
 * (x + y·0 is x) and, for the identity, the products by one. By pointer, as the AVR
 * passes structs by value at a cost of their size in moves on every call; one function
 * for the three shapes and LabanVector's loops: the least code on the AVR. */
void LabanCalibrationApplyShape(const LabanSensorCalibration *const calibration, const uint8_t shape,
                                const float *const in, float *const out) {
    float difference[3];
    LabanVectorSubtract(difference, in, &calibration->offset.x, 3);
    for (uint8_t row = 0; row < 3; row++) {
        const float *const m = calibration->matrix.m[row];
        float sum = difference[row];
        if (shape == LABAN_CALIBRATION_SHAPE_FULL) {
            sum = LabanVectorDot(m, difference, 3);
        } else if (shape == LABAN_CALIBRATION_SHAPE_DIAGONAL) {
            sum = m[row] * sum;
        }
        out[row] = sum;
    }
}

LabanVector3 LabanCalibrationApply(const LabanSensorCalibration *const calibration, const LabanVector3 reading) {
    LabanVector3 out;
    LabanCalibrationApplyShape(calibration, LABAN_CALIBRATION_SHAPE_FULL, &reading.x, &out.x);
    return out;
}

void LabanCalibrationApplyMany(const LabanSensorCalibration *const calibration, const float *const in,
                               const size_t count, float *const out) {
    for (size_t index = 0; index < count; index++) {
        LabanCalibrationApplyShape(calibration, LABAN_CALIBRATION_SHAPE_FULL, &in[3 * index], &out[3 * index]);
    }
}

uint8_t LabanCalibrationShape(const LabanSensorCalibration *const calibration) {
    /* By the elements' bits, as the float comparisons would judge them (a float is 0
     * when its bits but the sign are, 1 when its bits are 1.0f's; NaN is neither), in
     * integer compares: on the AVR each float comparison is a library call. */
    uint8_t shape = LABAN_CALIBRATION_SHAPE_IDENTITY;
    const uint8_t *const elements = (const uint8_t *)&calibration->matrix.m[0][0];
    for (uint8_t element = 0; element < 9; element++) {
        uint32_t bits;
        memcpy(&bits, elements + 4u * element, sizeof bits);
        if (element % 4u != 0) { /* off the diagonal (row-major 0, 4, 8 are on it) */
            if ((uint32_t)(bits << 1) != 0) {
                return LABAN_CALIBRATION_SHAPE_FULL;
            }
        } else if (bits != 0x3F800000ul) {
            shape = LABAN_CALIBRATION_SHAPE_DIAGONAL;
        }
    }
    return shape;
}

void LabanCalibrationSetDefaults(LabanCalibrationSet *const set) {
    /* zeros, then the three diagonals; no use of LabanSensorCalibrationIdentity, which
     * the AVR would have to copy into RAM for this. In the set's floats (in the order of
     * LABAN_CALIBRATION_FLOATS, 12 per sensor: offset 0..2, matrix rows 3..11) the
     * diagonals are floats 3, 7, 11 of each sensor: every fourth float from float 3. */
    memset(set, 0, sizeof *set);
    const float one = 1.0f;
    for (uint8_t index = 3; index < 36; index = (uint8_t)(index + 4u)) {
        memcpy((uint8_t *)set + 4u * index, &one, sizeof one);
    }
}

/* The float (LABAN_CALIBRATION_FLOATS' order) that number `index` is, and its mirror
 * across the soft iron's diagonal (the same float on the diagonal). */
static uint8_t FloatOfNumber(const uint8_t index, uint8_t *const mirror) {
    uint8_t slot = index;
    if (index >= 33) {
        slot = (uint8_t)(index + 3u); /* declination and field after the full soft iron */
    } else if (index >= 27) {
        /* the upper triangle 0..5 is the full matrix's 0 1 2 4 5 8 */
        const uint8_t n = (uint8_t)(index - 27u);
        const uint8_t element = (uint8_t)(n + (n >= 3u) + (n >= 5u ? 2u : 0u));
        const uint8_t row = (uint8_t)(element / 3u);
        const uint8_t column = (uint8_t)(element % 3u);
        slot = (uint8_t)(27u + element);
        *mirror = (uint8_t)(27u + column * 3u + row);
        return slot;
    }
    *mirror = slot;
    return slot;
}

float LabanCalibrationSetGetNumber(const LabanCalibrationSet *const set, const uint8_t index) {
    float value = 0.0f;
    uint8_t mirror;
    if (index < LABAN_CALIBRATION_NUMBERS) {
        memcpy(&value, (const uint8_t *)set + 4u * FloatOfNumber(index, &mirror), sizeof value);
    }
    return value;
}

LABAN_NOINLINE
void LabanCalibrationSetSetNumber(LabanCalibrationSet *const set, const uint8_t index, const float value) {
    uint8_t mirror;
    if (index < LABAN_CALIBRATION_NUMBERS) {
        memcpy((uint8_t *)set + 4u * FloatOfNumber(index, &mirror), &value, sizeof value);
        memcpy((uint8_t *)set + 4u * mirror, &value, sizeof value);
    }
}
