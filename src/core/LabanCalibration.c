/**
 * @file LabanCalibration.c
 * @brief out = M · (in - offset).
 */
#include "LabanCalibration.h"

const LabanSensorCalibration LabanSensorCalibrationIdentity = {
    {0.0f, 0.0f, 0.0f},
    {{{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}}},
};

LabanVector3 LabanCalibrationApply(const LabanSensorCalibration *const calibration, const LabanVector3 reading) {
    /* Loops rather than the unrolled LabanMatrix3MultiplyVector: the same operations in
     * the same order (so the same results), a third of the code on the AVR. */
    const float *const in = &reading.x;
    const float *const offset = &calibration->offset.x;
    float difference[3];
    for (unsigned axis = 0; axis < 3; axis++) {
        difference[axis] = in[axis] - offset[axis];
    }
    LabanVector3 out;
    float *const result = &out.x;
    for (unsigned row = 0; row < 3; row++) {
        const float *const m = calibration->matrix.m[row];
        float sum = m[0] * difference[0];
        sum += m[1] * difference[1];
        sum += m[2] * difference[2];
        result[row] = sum;
    }
    return out;
}

void LabanCalibrationApplyMany(const LabanSensorCalibration *const calibration, const float *const in,
                               const size_t count, float *const out) {
    for (size_t index = 0; index < count; index++) {
        LabanVector3ToRow(out, index, LabanCalibrationApply(calibration, LabanVector3FromRow(in, index)));
    }
}
