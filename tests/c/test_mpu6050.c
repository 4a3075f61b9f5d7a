/* MPU6050: register bytes built from the register map's layout, every range,
 * sign extension, saturation, configuration bytes and WHO_AM_I look-alikes. */
#include <string.h>

#include "LabanMpu6050.h"
#include "LabanTest.h"

/* Burst as the register map lays it out: ACCEL_XOUT_H..GYRO_ZOUT_L, MSB first. */
static void BuildBurst(uint8_t burst[14], const int16_t accel[3], const int16_t temperature, const int16_t gyro[3]) {
    const int16_t words[7] = {accel[0], accel[1], accel[2], temperature, gyro[0], gyro[1], gyro[2]};
    for (int i = 0; i < 7; i++) {
        const uint16_t word = (uint16_t)words[i];
        burst[2 * i] = (uint8_t)(word >> 8);
        burst[2 * i + 1] = (uint8_t)(word & 0xFF);
    }
}

static void TestParseByteOrderAndSign(void) {
    const uint8_t burst[14] = {0x12, 0x34, 0xFF, 0xFF, 0x80, 0x00, 0xF2, 0xF8,
                               0x7F, 0xFF, 0x00, 0x01, 0xAB, 0xCD};
    const LabanMpu6050Raw raw = LabanMpu6050ParseBurst(burst);
    CHECK(raw.accel[0] == 0x1234);
    CHECK(raw.accel[1] == -1);
    CHECK(raw.accel[2] == -32768);
    CHECK(raw.temperature == (int16_t)0xF2F8); /* -3336 */
    CHECK(raw.gyro[0] == 32767);
    CHECK(raw.gyro[1] == 1);
    CHECK(raw.gyro[2] == (int16_t)0xABCD); /* -21555 */
}

static void TestEveryAccelRange(void) {
    const float lsbPerG[4] = {16384.0f, 8192.0f, 4096.0f, 2048.0f};
    for (int range = 0; range < 4; range++) {
        CHECK_NEAR(LabanMpu6050AccelSensitivity((LabanMpu6050AccelRange)range), lsbPerG[range], 0.0);
        /* the table of scales: the very float the division gives */
        const float accelScale = LABAN_STANDARD_GRAVITY / LabanMpu6050AccelSensitivity((LabanMpu6050AccelRange)range);
        CHECK(LabanMpu6050AccelScale((LabanMpu6050AccelRange)range) == accelScale);
        /* +1 g on X, -0.5 g on Y, +0.25 g on Z */
        const int16_t accel[3] = {(int16_t)lsbPerG[range], (int16_t)(-lsbPerG[range] / 2),
                                  (int16_t)(lsbPerG[range] / 4)};
        const int16_t gyro[3] = {0, 0, 0};
        uint8_t burst[14];
        BuildBurst(burst, accel, 0, gyro);
        const LabanMpu6050Sample sample =
            LabanMpu6050DecodeBurst(burst, (LabanMpu6050AccelRange)range, LABAN_MPU6050_GYRO_RANGE_250DPS);
        CHECK_CLOSE(sample.accelerometer.x, 9.80665, 1e-6, 0);
        CHECK_CLOSE(sample.accelerometer.y, -9.80665 / 2, 1e-6, 0);
        CHECK_CLOSE(sample.accelerometer.z, 9.80665 / 4, 1e-6, 0);
        CHECK(sample.saturated == 0);
    }
    /* The seed's ±8 g: its 4096 LSB per g. */
    const uint8_t seedBurst[14] = {0x10, 0x00, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    CHECK_CLOSE(LabanMpu6050DecodeBurst(seedBurst, LABAN_MPU6050_ACCEL_RANGE_8G, LABAN_MPU6050_GYRO_RANGE_500DPS)
                    .accelerometer.x,
                9.80665, 1e-6, 0);
}

static void TestEveryGyroRange(void) {
    const double lsbPerDps[4] = {131.0, 65.5, 32.8, 16.4};
    const double radiansPerDegree = 3.14159265358979323846 / 180.0;
    for (int range = 0; range < 4; range++) {
        CHECK_NEAR(LabanMpu6050GyroSensitivity((LabanMpu6050GyroRange)range), lsbPerDps[range], 1e-6);
        const float gyroScale = LABAN_RADIANS_PER_DEGREE / LabanMpu6050GyroSensitivity((LabanMpu6050GyroRange)range);
        CHECK(LabanMpu6050GyroScale((LabanMpu6050GyroRange)range) == gyroScale);
        const int16_t accel[3] = {0, 0, 0};
        const int16_t gyro[3] = {1000, -1000, -32000};
        uint8_t burst[14];
        BuildBurst(burst, accel, 0, gyro);
        const LabanMpu6050Sample sample =
            LabanMpu6050DecodeBurst(burst, LABAN_MPU6050_ACCEL_RANGE_2G, (LabanMpu6050GyroRange)range);
        CHECK_CLOSE(sample.gyroscope.x, 1000.0 / lsbPerDps[range] * radiansPerDegree, 1e-6, 0);
        CHECK_CLOSE(sample.gyroscope.y, -1000.0 / lsbPerDps[range] * radiansPerDegree, 1e-6, 0);
        CHECK_CLOSE(sample.gyroscope.z, -32000.0 / lsbPerDps[range] * radiansPerDegree, 1e-6, 0);
    }
}

static void TestTemperature(void) {
    CHECK_NEAR(LabanMpu6050Temperature(0), 36.53, 1e-5);
    CHECK_NEAR(LabanMpu6050Temperature(340), 37.53, 1e-5);
    CHECK_NEAR(LabanMpu6050Temperature(-3336), -3336.0 / 340.0 + 36.53, 1e-5);
}

static void TestSaturationFlags(void) {
    const int16_t accel[3] = {32767, 0, -32768};
    const int16_t gyro[3] = {0, -32768, 32766};
    uint8_t burst[14];
    BuildBurst(burst, accel, 0, gyro);
    const LabanMpu6050Sample sample =
        LabanMpu6050DecodeBurst(burst, LABAN_MPU6050_ACCEL_RANGE_16G, LABAN_MPU6050_GYRO_RANGE_2000DPS);
    CHECK(sample.saturated == (LABAN_MPU6050_SATURATED_ACCEL_X | LABAN_MPU6050_SATURATED_ACCEL_Z |
                               LABAN_MPU6050_SATURATED_GYRO_Y));
}

static void TestBatchMatchesSingle(void) {
    uint8_t bursts[3 * 14];
    for (int i = 0; i < 3 * 14; i++) {
        bursts[i] = (uint8_t)(i * 37 + 11);
    }
    float accel[9], temperature[3], gyro[9];
    uint8_t saturated[3];
    LabanMpu6050DecodeBursts(bursts, 3, LABAN_MPU6050_ACCEL_RANGE_4G, LABAN_MPU6050_GYRO_RANGE_1000DPS, accel,
                             temperature, gyro, saturated);
    for (int k = 0; k < 3; k++) {
        const LabanMpu6050Sample s =
            LabanMpu6050DecodeBurst(&bursts[14 * k], LABAN_MPU6050_ACCEL_RANGE_4G, LABAN_MPU6050_GYRO_RANGE_1000DPS);
        CHECK(accel[3 * k] == s.accelerometer.x && accel[3 * k + 2] == s.accelerometer.z);
        CHECK(gyro[3 * k + 1] == s.gyroscope.y && temperature[k] == s.temperature);
    }
    /* Every output may be NULL. */
    LabanMpu6050DecodeBursts(bursts, 3, LABAN_MPU6050_ACCEL_RANGE_4G, LABAN_MPU6050_GYRO_RANGE_1000DPS, NULL, NULL,
                             NULL, NULL);
}

static void TestConfigurationBytes(void) {
    /* The seed's writes. */
    CHECK(LabanMpu6050ConfigByte(LABAN_MPU6050_DLPF_184_188HZ) == 0x01);
    CHECK(LabanMpu6050AccelConfigByte(LABAN_MPU6050_ACCEL_RANGE_8G) == 0x10);
    CHECK(LabanMpu6050GyroConfigByte(LABAN_MPU6050_GYRO_RANGE_500DPS) == 0x08);
    for (int dlpf = 0; dlpf < LABAN_MPU6050_DLPF_COUNT; dlpf++) {
        CHECK(LabanMpu6050ConfigByte((LabanMpu6050Dlpf)dlpf) == dlpf);
    }
    for (int range = 0; range < 4; range++) {
        CHECK(LabanMpu6050GyroConfigByte((LabanMpu6050GyroRange)range) == (range << 3));
        CHECK(LabanMpu6050AccelConfigByte((LabanMpu6050AccelRange)range) == (range << 3));
    }
    CHECK(LabanMpu6050PowerManagementByte(LABAN_MPU6050_CLOCK_INTERNAL_8MHZ, false) == 0x00);
    CHECK(LabanMpu6050PowerManagementByte(LABAN_MPU6050_CLOCK_PLL_GYRO_X, false) == 0x01);
    CHECK(LabanMpu6050PowerManagementByte(LABAN_MPU6050_CLOCK_PLL_GYRO_Z, true) == 0x43);

    LabanRegisterWrite writes[LABAN_MPU6050_CONFIGURATION_LENGTH];
    const size_t count = LabanMpu6050ConfigurationSequence(&LabanMpu6050DefaultSettings, writes);
    CHECK(count == LABAN_MPU6050_CONFIGURATION_LENGTH);
    CHECK(writes[0].reg == 0x6B && writes[0].value == 0x01); /* wake first */
    int sawConfig = 0;
    for (size_t i = 0; i < count; i++) {
        sawConfig += writes[i].reg == 0x1A && writes[i].value == 0x01;
        sawConfig += writes[i].reg == 0x1B && writes[i].value == 0x08;
        sawConfig += writes[i].reg == 0x1C && writes[i].value == 0x10;
        sawConfig += writes[i].reg == 0x37 && writes[i].value == 0x02;
    }
    CHECK(sawConfig == 4);
}

static void TestDlpfAndSampleRate(void) {
    CHECK_NEAR(LabanMpu6050GetDlpfInfo(LABAN_MPU6050_DLPF_184_188HZ).accelDelay, 2.0e-3, 1e-9);
    CHECK_NEAR(LabanMpu6050GetDlpfInfo(LABAN_MPU6050_DLPF_184_188HZ).gyroBandwidth, 188.0, 0);
    CHECK_NEAR(LabanMpu6050GetDlpfInfo(LABAN_MPU6050_DLPF_260_256HZ).gyroOutputRate, 8000.0, 0);
    CHECK_NEAR(LabanMpu6050GetDlpfInfo(LABAN_MPU6050_DLPF_5_5HZ).gyroDelay, 18.6e-3, 1e-9);
    for (int dlpf = 1; dlpf < LABAN_MPU6050_DLPF_COUNT; dlpf++) {
        CHECK_NEAR(LabanMpu6050GetDlpfInfo((LabanMpu6050Dlpf)dlpf).gyroOutputRate, 1000.0, 0);
        CHECK(LabanMpu6050GetDlpfInfo((LabanMpu6050Dlpf)dlpf).accelBandwidth <
              LabanMpu6050GetDlpfInfo((LabanMpu6050Dlpf)(dlpf - 1)).accelBandwidth);
    }
    CHECK_NEAR(LabanMpu6050SampleRate(LABAN_MPU6050_DLPF_184_188HZ, 4), 200.0, 1e-4);
    CHECK_NEAR(LabanMpu6050SampleRate(LABAN_MPU6050_DLPF_260_256HZ, 7), 1000.0, 1e-3);
    CHECK(LabanMpu6050SampleRateDivider(LABAN_MPU6050_DLPF_184_188HZ, 200.0f) == 4);
    CHECK(LabanMpu6050SampleRateDivider(LABAN_MPU6050_DLPF_184_188HZ, 5000.0f) == 0);
    CHECK(LabanMpu6050SampleRateDivider(LABAN_MPU6050_DLPF_184_188HZ, 1.0f) == 255);
    CHECK(LabanMpu6050SampleRateDivider(LABAN_MPU6050_DLPF_184_188HZ, -1.0f) == 255);
}

static void TestIdentification(void) {
    CHECK(LabanMpu6050Identify(0x68) == LABAN_MPU6050_CHIP_MPU6050);
    CHECK(LabanMpu6050GetSupport(LabanMpu6050Identify(0x68)) == LABAN_MPU6050_SUPPORT_FULL);
    CHECK(LabanMpu6050Identify(0x70) == LABAN_MPU6050_CHIP_MPU6500);
    CHECK(LabanMpu6050Identify(0x71) == LABAN_MPU6050_CHIP_MPU9250);
    CHECK(LabanMpu6050Identify(0x73) == LABAN_MPU6050_CHIP_MPU9255);
    CHECK(LabanMpu6050Identify(0x98) == LABAN_MPU6050_CHIP_CLONE_0x98);
    CHECK(LabanMpu6050GetSupport(LabanMpu6050Identify(0x70)) == LABAN_MPU6050_SUPPORT_COMPATIBLE);
    CHECK(LabanMpu6050GetSupport(LabanMpu6050Identify(0x47)) == LABAN_MPU6050_SUPPORT_NONE);
    CHECK(LabanMpu6050Identify(0xFF) == LABAN_MPU6050_CHIP_NO_RESPONSE);
    CHECK(LabanMpu6050Identify(0x00) == LABAN_MPU6050_CHIP_NO_RESPONSE);
    CHECK(LabanMpu6050Identify(0x5A) == LABAN_MPU6050_CHIP_UNKNOWN);
    CHECK(strcmp(LabanMpu6050ChipName(LABAN_MPU6050_CHIP_MPU6500), "MPU6500") == 0);
    CHECK(strstr(LabanMpu6050ChipAdvice(LABAN_MPU6050_CHIP_NO_RESPONSE), "SDA") != NULL);
    /* Every value maps to a name and an advice. */
    for (int value = 0; value < 256; value++) {
        const LabanMpu6050Chip chip = LabanMpu6050Identify((uint8_t)value);
        CHECK(LabanMpu6050ChipName(chip)[0] != '\0' && LabanMpu6050ChipAdvice(chip)[0] != '\0');
    }
}

int main(void) {
    TestParseByteOrderAndSign();
    TestEveryAccelRange();
    TestEveryGyroRange();
    TestTemperature();
    TestSaturationFlags();
    TestBatchMatchesSingle();
    TestConfigurationBytes();
    TestDlpfAndSampleRate();
    TestIdentification();
    return LabanTestFinish("test_mpu6050");
}
