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

void LabanCalibrationSetDefaults(LabanCalibrationSet *const set) {
    set->gyroscope = LabanSensorCalibrationIdentity;
    set->accelerometer = LabanSensorCalibrationIdentity;
    set->magnetometer = LabanSensorCalibrationIdentity;
    set->declinationDeg = 0.0f;
    set->fieldUt = 0.0f;
    set->flags = 0;
}

/* Where number `index` lives; *mirror: the other half of a symmetric soft-iron pair
 * (the same place on the diagonal). NULL beyond 34. */
static float *NumberAddress(LabanCalibrationSet *const set, const uint8_t index, float **const mirror) {
    *mirror = NULL;
    if (index >= LABAN_CALIBRATION_NUMBERS) {
        return NULL;
    }
    if (index >= 33) {
        return index == 33 ? &set->declinationDeg : &set->fieldUt;
    }
    LabanSensorCalibration *const sensor =
        index < 12 ? &set->gyroscope : (index < 24 ? &set->accelerometer : &set->magnetometer);
    uint8_t i = (uint8_t)(index % 12u); /* 0..2 offset, then the matrix */
    if (i < 3) {
        return i == 0 ? &sensor->offset.x : (i == 1 ? &sensor->offset.y : &sensor->offset.z);
    }
    i = (uint8_t)(i - 3u);
    uint8_t row = (uint8_t)(i / 3u);
    uint8_t column = (uint8_t)(i % 3u);
    if (index >= 24) { /* upper triangle: 0 (0,0) 1 (0,1) 2 (0,2) 3 (1,1) 4 (1,2) 5 (2,2) */
        row = (uint8_t)((i >= 3u) + (i >= 5u));
        column = (uint8_t)(i - row * (5u - row) / 2u);
        *mirror = &sensor->matrix.m[column][row];
    }
    return &sensor->matrix.m[row][column];
}

float LabanCalibrationSetGetNumber(const LabanCalibrationSet *const set, const uint8_t index) {
    float *mirror;
    const float *const address = NumberAddress((LabanCalibrationSet *)set, index, &mirror);
    return address != NULL ? *address : 0.0f;
}

void LabanCalibrationSetSetNumber(LabanCalibrationSet *const set, const uint8_t index, const float value) {
    float *mirror;
    float *const address = NumberAddress(set, index, &mirror);
    if (address != NULL) {
        *address = value;
    }
    if (mirror != NULL) {
        *mirror = value;
    }
}
