/* LabanSensors against a fake I2C bus: finding the MPU6050 (0x68, 0x69, wrong IDs,
 * missing, stuck bus), its configuration read back, the magnetometers (HMC5883L,
 * QMC5883L, behind a GY-87's bypass, the QMC5883P and an unknown chip named), the
 * magnetometer's byte orders and overflows, and the FIFO's count and overflow. */
#include <string.h>

#include "LabanSensors.h"
#include "LabanTest.h"

/* The fake bus: register files for the parts present; the FIFO as a byte queue. */
typedef struct {
    bool mpu;           /* an MPU6050-like chip at mpuAddress */
    uint8_t mpuAddress;
    bool hmc;           /* an HMC5883L at 0x1E on the main bus */
    bool hmcAux;        /* ... or behind the MPU6050 (GY-87): visible with the bypass on */
    bool qmc;           /* a QMC5883L at 0x0D */
    bool qmcP;          /* a QMC5883P at 0x2C */
    bool stuck;         /* every transfer times out */
    bool deaf;          /* the MPU6050 ignores writes */
    uint8_t mpuRegisters[128];
    uint8_t hmcRegisters[13];
    uint8_t qmcRegisters[14];
    uint8_t fifo[LABAN_SENSORS_FIFO_SIZE];
    uint16_t fifoCount;
    unsigned writes;
} FakeBus;

static uint8_t *Registers(FakeBus *const bus, const uint8_t address, size_t *const size) {
    if (bus->mpu && address == bus->mpuAddress) {
        *size = sizeof bus->mpuRegisters;
        return bus->mpuRegisters;
    }
    const bool bypass = bus->mpu && (bus->mpuRegisters[LABAN_MPU6050_REGISTER_INT_PIN_CFG] & 0x02) != 0 &&
                        (bus->mpuRegisters[LABAN_MPU6050_REGISTER_USER_CTRL] & 0x20) == 0;
    if (address == 0x1E && (bus->hmc || (bus->hmcAux && bypass))) {
        *size = sizeof bus->hmcRegisters;
        return bus->hmcRegisters;
    }
    if (address == 0x0D && bus->qmc) {
        *size = sizeof bus->qmcRegisters;
        return bus->qmcRegisters;
    }
    return NULL;
}

static LabanI2cResult FakeRead(void *const context, const uint8_t address, const uint8_t reg, uint8_t *const data,
                               const uint8_t length) {
    FakeBus *const bus = (FakeBus *)context;
    if (bus->stuck) {
        return LABAN_I2C_TIMEOUT;
    }
    if (address == LABAN_QMC5883P_ADDRESS && bus->qmcP) {
        for (uint8_t index = 0; index < length; index++) {
            data[index] = reg + index == 0 ? LABAN_QMC5883P_CHIP_ID : 0;
        }
        return LABAN_I2C_OK;
    }
    size_t size = 0;
    uint8_t *const registers = Registers(bus, address, &size);
    if (registers == NULL) {
        return LABAN_I2C_NACK_ADDRESS;
    }
    for (uint8_t index = 0; index < length; index++) {
        if (registers == bus->mpuRegisters && reg == LABAN_MPU6050_REGISTER_FIFO_R_W) {
            data[index] = bus->fifo[0];
            memmove(bus->fifo, bus->fifo + 1, sizeof bus->fifo - 1);
            bus->fifoCount--;
            continue;
        }
        const size_t at = (reg + index) % size;
        if (registers == bus->mpuRegisters && at == LABAN_MPU6050_REGISTER_FIFO_COUNT_H) {
            data[index] = (uint8_t)(bus->fifoCount >> 8);
        } else if (registers == bus->mpuRegisters && at == LABAN_MPU6050_REGISTER_FIFO_COUNT_H + 1) {
            data[index] = (uint8_t)bus->fifoCount;
        } else {
            data[index] = registers[at];
        }
    }
    return LABAN_I2C_OK;
}

static LabanI2cResult FakeWrite(void *const context, const uint8_t address, const uint8_t reg, const uint8_t value) {
    FakeBus *const bus = (FakeBus *)context;
    if (bus->stuck) {
        return LABAN_I2C_TIMEOUT;
    }
    size_t size = 0;
    uint8_t *const registers = Registers(bus, address, &size);
    if (registers == NULL) {
        return LABAN_I2C_NACK_ADDRESS;
    }
    bus->writes++;
    if (registers == bus->mpuRegisters && bus->deaf) {
        return LABAN_I2C_OK;
    }
    if (registers == bus->mpuRegisters && reg == LABAN_MPU6050_REGISTER_USER_CTRL &&
        (value & LABAN_MPU6050_USER_CTRL_FIFO_RESET) != 0) {
        bus->fifoCount = 0;
        registers[reg] = (uint8_t)(value & ~LABAN_MPU6050_USER_CTRL_FIFO_RESET);
        return LABAN_I2C_OK;
    }
    registers[reg % size] = value;
    return LABAN_I2C_OK;
}

static void FakeBusInit(FakeBus *const bus) {
    memset(bus, 0, sizeof *bus);
    bus->mpu = true;
    bus->mpuAddress = 0x68;
    bus->mpuRegisters[LABAN_MPU6050_REGISTER_WHO_AM_I] = 0x68;
    bus->mpuRegisters[LABAN_MPU6050_REGISTER_PWR_MGMT_1] = 0x40;
    bus->hmcRegisters[10] = 'H';
    bus->hmcRegisters[11] = '4';
    bus->hmcRegisters[12] = '3';
    bus->qmcRegisters[LABAN_QMC5883L_REGISTER_CHIP_ID] = 0xFF;
}

static LabanI2c Transport(FakeBus *const bus) {
    const LabanI2c i2c = {FakeRead, FakeWrite, bus};
    return i2c;
}

static void TestFindImu(void) {
    FakeBus bus;
    LabanSensorSetup setup;
    FakeBusInit(&bus);
    LabanI2c i2c = Transport(&bus);
    LabanSensorsClear(&setup);
    CHECK(LabanSensorsFindImu(&i2c, &setup) == LABAN_SENSORS_OK);
    CHECK(setup.imuAddress == 0x68 && setup.whoAmI == 0x68 && setup.imuChip == LABAN_MPU6050_CHIP_MPU6050);

    FakeBusInit(&bus);
    bus.mpuAddress = 0x69; /* AD0 high */
    LabanSensorsClear(&setup);
    CHECK(LabanSensorsFindImu(&i2c, &setup) == LABAN_SENSORS_OK && setup.imuAddress == 0x69);

    FakeBusInit(&bus);
    bus.mpu = false;
    LabanSensorsClear(&setup);
    CHECK(LabanSensorsFindImu(&i2c, &setup) == LABAN_SENSORS_MISSING);
    CHECK(setup.lastResult == LABAN_I2C_NACK_ADDRESS && setup.imuAddress == 0);

    FakeBusInit(&bus);
    bus.stuck = true;
    LabanSensorsClear(&setup);
    CHECK(LabanSensorsFindImu(&i2c, &setup) == LABAN_SENSORS_BUS && setup.lastResult == LABAN_I2C_TIMEOUT);

    FakeBusInit(&bus);
    bus.mpuRegisters[LABAN_MPU6050_REGISTER_WHO_AM_I] = 0x70; /* MPU6500: same registers */
    LabanSensorsClear(&setup);
    CHECK(LabanSensorsFindImu(&i2c, &setup) == LABAN_SENSORS_OK && setup.imuChip == LABAN_MPU6050_CHIP_MPU6500);

    FakeBusInit(&bus);
    bus.mpuRegisters[LABAN_MPU6050_REGISTER_WHO_AM_I] = 0x42; /* ICM-42605: another map */
    LabanSensorsClear(&setup);
    CHECK(LabanSensorsFindImu(&i2c, &setup) == LABAN_SENSORS_UNSUPPORTED && setup.whoAmI == 0x42);
}

static void TestConfigureImu(void) {
    FakeBus bus;
    LabanSensorSetup setup;
    FakeBusInit(&bus);
    LabanI2c i2c = Transport(&bus);
    LabanSensorsClear(&setup);
    CHECK(LabanSensorsFindImu(&i2c, &setup) == LABAN_SENSORS_OK);
    CHECK(LabanSensorsConfigureImu(&i2c, &setup, &LabanMpu6050DefaultSettings) == LABAN_SENSORS_OK);
    /* The seed's registers, awake, the FIFO taking accelerometer, temperature and gyroscope. */
    CHECK(bus.mpuRegisters[LABAN_MPU6050_REGISTER_CONFIG] == 0x01);
    CHECK(bus.mpuRegisters[LABAN_MPU6050_REGISTER_GYRO_CONFIG] == 0x08);
    CHECK(bus.mpuRegisters[LABAN_MPU6050_REGISTER_ACCEL_CONFIG] == 0x10);
    CHECK(bus.mpuRegisters[LABAN_MPU6050_REGISTER_SMPLRT_DIV] == 4);
    CHECK((bus.mpuRegisters[LABAN_MPU6050_REGISTER_PWR_MGMT_1] & 0x40) == 0);
    CHECK(bus.mpuRegisters[LABAN_MPU6050_REGISTER_FIFO_EN] == 0xF8);
    CHECK(bus.mpuRegisters[LABAN_MPU6050_REGISTER_USER_CTRL] == LABAN_MPU6050_USER_CTRL_FIFO_EN);
    CHECK(bus.mpuRegisters[LABAN_MPU6050_REGISTER_INT_PIN_CFG] == 0); /* bypass off until needed */

    CHECK(LabanSensorsSetDivider(&i2c, &setup, 1) == LABAN_SENSORS_OK);
    CHECK(bus.mpuRegisters[LABAN_MPU6050_REGISTER_SMPLRT_DIV] == 1);

    /* A chip that acknowledges but keeps nothing: the read-back says which register. */
    FakeBusInit(&bus);
    bus.deaf = true;
    LabanSensorsClear(&setup);
    CHECK(LabanSensorsFindImu(&i2c, &setup) == LABAN_SENSORS_OK);
    CHECK(LabanSensorsConfigureImu(&i2c, &setup, &LabanMpu6050DefaultSettings) == LABAN_SENSORS_VERIFY);
    CHECK(setup.verifyRegister == LABAN_MPU6050_REGISTER_SMPLRT_DIV && setup.verifyWritten == 4 &&
          setup.verifyRead == 0);
}

static LabanSensorsStatus FindMag(FakeBus *const bus, LabanSensorSetup *const setup) {
    LabanI2c i2c = Transport(bus);
    LabanSensorsClear(setup);
    if (bus->mpu) {
        CHECK(LabanSensorsFindImu(&i2c, setup) == LABAN_SENSORS_OK);
        CHECK(LabanSensorsConfigureImu(&i2c, setup, &LabanMpu6050DefaultSettings) == LABAN_SENSORS_OK);
    }
    return LabanSensorsFindMagnetometer(&i2c, setup);
}

static void TestFindMagnetometer(void) {
    FakeBus bus;
    LabanSensorSetup setup;

    FakeBusInit(&bus);
    bus.hmc = true;
    CHECK(FindMag(&bus, &setup) == LABAN_SENSORS_OK);
    CHECK(setup.magChip == LABAN_MAG_HMC5883L && setup.magAddress == 0x1E && !setup.magBypass);

    FakeBusInit(&bus);
    bus.hmcAux = true; /* GY-87: found once the bypass is on */
    CHECK(FindMag(&bus, &setup) == LABAN_SENSORS_OK);
    CHECK(setup.magChip == LABAN_MAG_HMC5883L && setup.magBypass);
    CHECK(bus.mpuRegisters[LABAN_MPU6050_REGISTER_INT_PIN_CFG] == LABAN_MPU6050_INT_PIN_CFG_I2C_BYPASS_EN);

    FakeBusInit(&bus);
    bus.qmc = true;
    CHECK(FindMag(&bus, &setup) == LABAN_SENSORS_OK);
    CHECK(setup.magChip == LABAN_MAG_QMC5883L && setup.magAddress == 0x0D);

    FakeBusInit(&bus);
    bus.qmcP = true;
    CHECK(FindMag(&bus, &setup) == LABAN_SENSORS_MISSING);
    CHECK(setup.magChip == LABAN_MAG_NONE && setup.lookAlike == LABAN_LOOKALIKE_QMC5883P);

    FakeBusInit(&bus);
    bus.hmc = true;
    bus.hmcRegisters[10] = 'X'; /* something at 0x1E that is not an HMC5883L */
    CHECK(FindMag(&bus, &setup) == LABAN_SENSORS_MISSING);
    CHECK(setup.lookAlike == LABAN_LOOKALIKE_UNKNOWN_1E && setup.magId[0] == 'X' && setup.magId[1] == '4');

    FakeBusInit(&bus);
    CHECK(FindMag(&bus, &setup) == LABAN_SENSORS_MISSING);
    CHECK(setup.magChip == LABAN_MAG_NONE && setup.lookAlike == LABAN_LOOKALIKE_NONE);
}

static void PutBigEndian(uint8_t *const bytes, const int16_t value) {
    bytes[0] = (uint8_t)((uint16_t)value >> 8);
    bytes[1] = (uint8_t)((uint16_t)value & 0xFF);
}

static void TestReadMagnetometer(void) {
    FakeBus bus;
    LabanSensorSetup setup;
    int16_t counts[3] = {0, 0, 0};
    bool fresh = false;
    bool valid = false;

    FakeBusInit(&bus);
    bus.hmc = true;
    CHECK(FindMag(&bus, &setup) == LABAN_SENSORS_OK);
    LabanI2c i2c = Transport(&bus);
    /* Registers 3..8 hold X, Z, Y. */
    PutBigEndian(&bus.hmcRegisters[3], 100);
    PutBigEndian(&bus.hmcRegisters[5], -300);
    PutBigEndian(&bus.hmcRegisters[7], 200);
    bus.hmcRegisters[9] = 0; /* not ready: nothing read */
    CHECK(LabanSensorsReadMagnetometer(&i2c, &setup, counts, &fresh, &valid) == LABAN_SENSORS_OK && !fresh);
    bus.hmcRegisters[9] = LABAN_HMC5883L_STATUS_READY;
    CHECK(LabanSensorsReadMagnetometer(&i2c, &setup, counts, &fresh, &valid) == LABAN_SENSORS_OK);
    CHECK(fresh && valid && counts[0] == 100 && counts[1] == 200 && counts[2] == -300);
    PutBigEndian(&bus.hmcRegisters[5], LABAN_HMC5883L_OVERFLOW);
    CHECK(LabanSensorsReadMagnetometer(&i2c, &setup, counts, &fresh, &valid) == LABAN_SENSORS_OK);
    CHECK(fresh && !valid);
    /* A look-alike without RDY is read on time, whatever its status says. */
    setup.magChip = LABAN_MAG_HMC5883L_NO_RDY;
    bus.hmcRegisters[9] = 0;
    PutBigEndian(&bus.hmcRegisters[5], 7);
    CHECK(LabanSensorsReadMagnetometer(&i2c, &setup, counts, &fresh, &valid) == LABAN_SENSORS_OK);
    CHECK(fresh && valid && counts[2] == 7);
    CHECK_CLOSE(LabanSensorsMagnetometerScale(&setup, &LabanHmc5883lDefaultSettings, &LabanQmc5883lDefaultSettings),
                100.0 / 1090.0, 1e-6, 0);

    FakeBusInit(&bus);
    bus.qmc = true;
    CHECK(FindMag(&bus, &setup) == LABAN_SENSORS_OK);
    /* X, Y, Z little-endian, then the status. */
    const uint8_t data[7] = {0x34, 0x12, 0xFE, 0xFF, 0x00, 0x80, LABAN_QMC5883L_STATUS_DATA_READY};
    memcpy(bus.qmcRegisters, data, sizeof data);
    CHECK(LabanSensorsReadMagnetometer(&i2c, &setup, counts, &fresh, &valid) == LABAN_SENSORS_OK);
    CHECK(fresh && valid && counts[0] == 0x1234 && counts[1] == -2 && counts[2] == -32768);
    bus.qmcRegisters[6] = LABAN_QMC5883L_STATUS_DATA_READY | LABAN_QMC5883L_STATUS_OVERFLOW;
    CHECK(LabanSensorsReadMagnetometer(&i2c, &setup, counts, &fresh, &valid) == LABAN_SENSORS_OK && fresh && !valid);
    bus.qmcRegisters[6] = 0;
    CHECK(LabanSensorsReadMagnetometer(&i2c, &setup, counts, &fresh, &valid) == LABAN_SENSORS_OK && !fresh);
    CHECK_CLOSE(LabanSensorsMagnetometerScale(&setup, &LabanHmc5883lDefaultSettings, &LabanQmc5883lDefaultSettings),
                100.0 / 12000.0, 1e-6, 0);

    bus.stuck = true;
    CHECK(LabanSensorsReadMagnetometer(&i2c, &setup, counts, &fresh, &valid) == LABAN_SENSORS_BUS && !fresh);
}

static void TestFifo(void) {
    FakeBus bus;
    LabanSensorSetup setup;
    FakeBusInit(&bus);
    LabanI2c i2c = Transport(&bus);
    LabanSensorsClear(&setup);
    CHECK(LabanSensorsFindImu(&i2c, &setup) == LABAN_SENSORS_OK);
    CHECK(LabanSensorsConfigureImu(&i2c, &setup, &LabanMpu6050DefaultSettings) == LABAN_SENSORS_OK);
    for (uint16_t index = 0; index < 3 * LABAN_SENSORS_PACKET_LENGTH; index++) {
        bus.fifo[index] = (uint8_t)index;
    }
    bus.fifoCount = 3 * LABAN_SENSORS_PACKET_LENGTH;
    uint16_t count = 0;
    bool overflow = true;
    CHECK(LabanSensorsFifoCount(&i2c, &setup, &count, &overflow) == LABAN_SENSORS_OK);
    CHECK(count == 42 && !overflow);
    uint8_t packets[2 * LABAN_SENSORS_PACKET_LENGTH];
    CHECK(LabanSensorsReadFifo(&i2c, &setup, packets, 2) == LABAN_SENSORS_OK);
    CHECK(packets[0] == 0 && packets[27] == 27 && bus.fifoCount == 14);
    /* The overflow bit, or a full FIFO, is an overflow; a reset empties it. */
    bus.mpuRegisters[LABAN_MPU6050_REGISTER_INT_STATUS] = LABAN_MPU6050_INT_FIFO_OVERFLOW;
    CHECK(LabanSensorsFifoCount(&i2c, &setup, &count, &overflow) == LABAN_SENSORS_OK && overflow);
    bus.mpuRegisters[LABAN_MPU6050_REGISTER_INT_STATUS] = 0;
    bus.fifoCount = LABAN_SENSORS_FIFO_SIZE;
    CHECK(LabanSensorsFifoCount(&i2c, &setup, &count, &overflow) == LABAN_SENSORS_OK && overflow);
    CHECK(LabanSensorsResetFifo(&i2c, &setup) == LABAN_SENSORS_OK && bus.fifoCount == 0);
    CHECK(bus.mpuRegisters[LABAN_MPU6050_REGISTER_USER_CTRL] == LABAN_MPU6050_USER_CTRL_FIFO_EN);
}

int main(void) {
    TestFindImu();
    TestConfigureImu();
    TestFindMagnetometer();
    TestReadMagnetometer();
    TestFifo();
    return LabanTestFinish("test_sensors");
}
