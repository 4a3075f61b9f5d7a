/**
 * @file LabanBenchPipeline.c
 * @brief The firmware's work per sample outside the bus, stage by stage, for
 *        benchmarks/firmware.py: the bench program (LabanBench.c) built with this file in
 *        place of LabanBenchEstimator.c. Each input record is turned into the bytes the
 *        chips would send (a 14-byte FIFO packet; on samples with a field, the HMC5883L's
 *        6 data bytes), then, as LabanDevice.c's ProcessSample, ServeMagnetometer,
 *        AttitudeLine and RawLine do (the same core calls, in the same order):
 *
 *   stage 12  decoding the packet, scaling and calibrating the gyroscope and accelerometer
 *   stage 13  decoding the magnetometer's bytes, scaling, axis map and calibration (75 Hz)
 *   1..7      LabanFilterUpdate (its own stage markers; their sum is the estimator)
 *   stage 11  the quaternion and its Euler angles (what an ATT or plotter line shows)
 *   stage 14  an ATT line: the filter's status, the line written
 *   stage 15  a RAW line written
 *
 * Lines go to a sink that only counts the characters (the serial port's own cost is
 * measured on the whole firmware in laban-board); the output record carries those
 * counts: [ATT characters, RAW characters, 0, 0].
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "LabanBenchEstimator.h"
#include "LabanBenchMailbox.h"
#include "LabanCalibration.h"
#include "LabanAxisMap.h"
#include "LabanConfig.h"
#include "LabanConvention.h"
#include "LabanFilter.h"
#include "LabanHmc5883l.h"
#include "LabanLine.h"
#include "LabanMath.h"
#include "LabanMpu6050.h"
#include "LabanQuaternion.h"
#include "LabanRegister.h"

#define STAGE_EULER 11
#define STAGE_DECODE 12
#define STAGE_MAGNETOMETER 13
#define STAGE_ATT_LINE 14
#define STAGE_RAW_LINE 15

/* The firmware's default ranges: ±8 g (4096 LSB/g), ±500 °/s (65.5 LSB/°/s), the
 * HMC5883L at ±1.3 Ga (1090 LSB/G = 10.9 LSB/µT). */
#define ACCEL_LSB_PER_MS2 (4096.0f / LABAN_STANDARD_GRAVITY)
#define GYRO_LSB_PER_RADS (65.5f / LABAN_RADIANS_PER_DEGREE)
#define MAG_LSB_PER_UT 10.9f
#define BIAS_SETTLED_DPS 0.1f /* LabanDevice.c's */

const char LabanBenchEstimatorName[] = "pipeline";

static LabanFilter filter;
static LabanCalibrationSet calibration;
static LabanLine line;
static float accelScale;
static float gyroScale;
static float magScale;
static uint8_t gyroShape;
static uint8_t accelShape;
static uint32_t sample;
static volatile uint16_t characters;
static uint16_t attCharacters;
static uint16_t rawCharacters;

static void Count(void *const context, const char character) {
    (void)context;
    (void)character;
    characters++;
}

uint16_t LabanBenchEstimatorStateSize(void) { return (uint16_t)sizeof filter; }

void LabanBenchEstimatorInitialise(void) {
    LabanFilterInitialise(&filter, &LabanFilterDefaultSettings);
    LabanLineInitialise(&line, Count, 0);
    /* A calibration as `laban calibrate` writes one: the gyroscope's bias alone (its
     * matrix is identity unless a turntable measured it), the accelerometer and the
     * magnetometer in full (a matrix with no zero element: the calibration skips zero
     * and unit elements, so the values decide the work). */
    LabanCalibrationSetDefaults(&calibration);
    LabanSensorCalibration *const sensors[3] = {&calibration.gyroscope, &calibration.accelerometer,
                                                &calibration.magnetometer};
    for (uint8_t s = 0; s < 3; s++) {
        sensors[s]->offset = LabanVector3Make(0.01f * (float)(s + 1), -0.02f, 0.03f);
        for (uint8_t i = 0; i < 3; i++) {
            for (uint8_t j = 0; j < 3; j++) {
                sensors[s]->matrix.m[i][j] = s == 0 ? (i == j ? 1.0f : 0.0f) : i == j ? 1.01f : 0.003f * (float)(i + j + 1);
            }
        }
    }
    calibration.flags = LABAN_CALIBRATION_ALL & ~LABAN_CALIBRATION_GYROSCOPE_MATRIX;
    gyroShape = LabanCalibrationShape(&calibration.gyroscope);
    accelShape = LabanCalibrationShape(&calibration.accelerometer);
    accelScale = 1.0f / ACCEL_LSB_PER_MS2;
    gyroScale = 1.0f / GYRO_LSB_PER_RADS;
    magScale = 1.0f / MAG_LSB_PER_UT;
}

static int16_t Count16(const float value, const float scale, const int16_t low, const int16_t high) {
    const float counts = roundf(value * scale);
    return counts < (float)low ? low : counts > (float)high ? high : (int16_t)counts;
}

static void PutBigEndian(uint8_t *const bytes, const int16_t value) {
    bytes[0] = (uint8_t)((uint16_t)value >> 8);
    bytes[1] = (uint8_t)value;
}

void LabanBenchEstimatorUpdate(const float *const input) {
    /* Not timed: the bytes the chips would send. */
    uint8_t packet[LABAN_MPU6050_BURST_LENGTH];
    for (uint8_t axis = 0; axis < 3; axis++) {
        PutBigEndian(&packet[2 * axis], Count16(input[LABAN_BENCH_ACCELEROMETER + axis], ACCEL_LSB_PER_MS2, -32768, 32767));
        PutBigEndian(&packet[8 + 2 * axis], Count16(input[LABAN_BENCH_GYROSCOPE + axis], GYRO_LSB_PER_RADS, -32768, 32767));
    }
    PutBigEndian(&packet[6], 1200); /* temperature */
    const bool withField = !isnan(input[LABAN_BENCH_MAGNETOMETER]);
    uint8_t magBytes[LABAN_HMC5883L_DATA_LENGTH];
    if (withField) {
        for (uint8_t axis = 0; axis < 3; axis++) { /* X, Z, Y on the chip */
            const uint8_t at = axis == 0 ? 0 : (uint8_t)(6 - 2 * axis);
            PutBigEndian(&magBytes[at], Count16(input[LABAN_BENCH_MAGNETOMETER + axis], MAG_LSB_PER_UT, -2048, 2047));
        }
    }
    const float dt = input[LABAN_BENCH_DT];

    LABAN_STAGE(STAGE_DECODE);
    const LabanMpu6050Raw raw = LabanMpu6050ParseBurst(packet);
    LabanVector3 readings[3];
    LabanAxisMapScaleCounts(NULL, raw.gyro, gyroScale, &readings[0].x);
    LabanCalibrationApplyShape(&calibration.gyroscope, gyroShape, &readings[0].x, &readings[0].x);
    LabanAxisMapScaleCounts(NULL, raw.accel, accelScale, &readings[1].x);
    LabanCalibrationApplyShape(&calibration.accelerometer, accelShape, &readings[1].x, &readings[1].x);
    readings[2] = LabanVector3Make(NAN, NAN, NAN);
    int16_t magCounts[3] = {0, 0, 0};
    if (withField) {
        LABAN_STAGE(STAGE_MAGNETOMETER);
        bool valid = true;
        for (uint8_t axis = 0; axis < 3; axis++) {
            magCounts[axis] = LabanRegisterBigEndianInt16(&magBytes[axis == 0 ? 0 : 6 - 2 * axis]);
            if (magCounts[axis] < LABAN_HMC5883L_RAW_MIN || magCounts[axis] > LABAN_HMC5883L_RAW_MAX) {
                valid = false;
            }
        }
        if (valid) {
            LabanAxisMapScaleCounts(&LabanAxisMapIdentity, magCounts, magScale, &readings[2].x);
            LabanCalibrationApplyShape(&calibration.magnetometer, LABAN_CALIBRATION_SHAPE_FULL, &readings[2].x,
                                       &readings[2].x);
        }
    }
    LABAN_STAGE(LABAN_STAGE_UPDATE);
    LabanFilterUpdate(&filter, &readings[0], &readings[1], &readings[2], dt);
    sample++;

    LABAN_STAGE(STAGE_EULER);
    const LabanEuler euler = LabanQuaternionToEuler(LabanFilterGetQuaternion(&filter));
    LABAN_STAGE(STAGE_ATT_LINE);
    characters = 0;
    const unsigned flags = LabanFilterGetStatus(&filter, BIAS_SETTLED_DPS);
    /* As AttitudeLine writes it: one piece at a time. */
    LabanLineBegin(&line, LABAN_LINE_ATT);
    LabanLineField(&line);
    LabanLinePutUnsigned(&line, sample);
    const float angles[3] = {euler.roll, euler.pitch, euler.heading};
    for (uint8_t index = 0; index < 3; index++) {
        LabanLineField(&line);
        LabanLinePutFixed(&line, angles[index], 2);
    }
    LabanLineField(&line);
    LabanLinePutUnsigned(&line, flags);
    LabanLineEnd(&line);
    attCharacters = characters;

    LABAN_STAGE(STAGE_RAW_LINE);
    characters = 0;
    LabanLineBegin(&line, LABAN_LINE_RAW);
    LabanLineField(&line);
    LabanLinePutUnsigned(&line, sample);
    for (uint8_t index = 0; index < 10; index++) {
        LabanLineField(&line);
        if (index < 7) {
            const int16_t count = index < 3 ? raw.accel[index] : index == 3 ? raw.temperature : raw.gyro[index - 4];
            LabanLinePutInteger(&line, count);
        } else if (withField) {
            LabanLinePutInteger(&line, magCounts[index - 7]);
        }
    }
    LabanLineEnd(&line);
    rawCharacters = characters;
    LABAN_STAGE(0);
}

void LabanBenchEstimatorOutput(float *const output) {
    output[0] = (float)attCharacters;
    output[1] = (float)rawCharacters;
    output[2] = 0.0f;
    output[3] = 0.0f;
}
