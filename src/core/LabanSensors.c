/**
 * @file LabanSensors.c
 * @brief Finding, setting up and reading the sensors over I2C (see the header).
 */
#include "LabanSensors.h"
#include "LabanConfig.h"

#include <stddef.h>
#include <string.h>

#include "LabanConvention.h"
#include "LabanRegister.h"

#define MPU_RESET 0x80u
#define MAG_NOT_FOUND 0u

void LabanSensorsClear(LabanSensorSetup *const setup) {
    memset(setup, 0, sizeof *setup);
}

/** A failed transfer as a status: no acknowledge of the address is "missing", the rest the bus. */
static LabanSensorsStatus Failed(LabanSensorSetup *const setup, const LabanI2cResult result) {
    setup->lastResult = result;
    return result == LABAN_I2C_NACK_ADDRESS ? LABAN_SENSORS_MISSING : LABAN_SENSORS_BUS;
}

static LabanSensorsStatus Write(const LabanI2c *const i2c, LabanSensorSetup *const setup, const uint8_t address,
                                const uint8_t reg, const uint8_t value) {
    const LabanI2cResult result = i2c->write(i2c->context, address, reg, value);
    return result == LABAN_I2C_OK ? LABAN_SENSORS_OK : Failed(setup, result);
}

static LabanSensorsStatus Read(const LabanI2c *const i2c, LabanSensorSetup *const setup, const uint8_t address,
                               const uint8_t reg, uint8_t *const data, const uint8_t length) {
    const LabanI2cResult result = i2c->read(i2c->context, address, reg, data, length);
    return result == LABAN_I2C_OK ? LABAN_SENSORS_OK : Failed(setup, result);
}

/** Writes the register writes in order; stops at the first failure. */
static LabanSensorsStatus WriteAll(const LabanI2c *const i2c, LabanSensorSetup *const setup, const uint8_t address,
                                   const LabanRegisterWrite *const writes, const size_t count) {
    for (size_t index = 0; index < count; index++) {
        const LabanSensorsStatus status = Write(i2c, setup, address, writes[index].reg, writes[index].value);
        if (status != LABAN_SENSORS_OK) {
            return status;
        }
    }
    return LABAN_SENSORS_OK;
}

LabanSensorsStatus LabanSensorsFindImu(const LabanI2c *const i2c, LabanSensorSetup *const setup) {
    static const uint8_t addresses[2] = {LABAN_MPU6050_ADDRESS, LABAN_MPU6050_ADDRESS_AD0_HIGH};
    LabanSensorsStatus status = LABAN_SENSORS_MISSING;
    for (uint8_t index = 0; index < 2 && status == LABAN_SENSORS_MISSING; index++) {
        status = Read(i2c, setup, addresses[index], LABAN_MPU6050_REGISTER_WHO_AM_I, &setup->whoAmI, 1);
        if (status == LABAN_SENSORS_OK) {
            setup->imuAddress = addresses[index];
        }
    }
    if (status != LABAN_SENSORS_OK) {
        return status;
    }
    setup->imuChip = LabanMpu6050Identify(setup->whoAmI);
    if (LabanMpu6050GetSupport(setup->imuChip) == LABAN_MPU6050_SUPPORT_NONE) {
        return LABAN_SENSORS_UNSUPPORTED;
    }
    return Write(i2c, setup, setup->imuAddress, LABAN_MPU6050_REGISTER_PWR_MGMT_1, MPU_RESET);
}

/** Reads `length` consecutive registers from the first of `writes` and compares them
 *  with the values written there. */
static LabanSensorsStatus Verify(const LabanI2c *const i2c, LabanSensorSetup *const setup, const uint8_t address,
                                 const LabanRegisterWrite *const writes, const uint8_t length) {
    uint8_t read[4];
    const LabanSensorsStatus status = Read(i2c, setup, address, writes[0].reg, read, length);
    if (status != LABAN_SENSORS_OK) {
        return status;
    }
    for (uint8_t index = 0; index < length; index++) {
        if (read[index] != writes[index].value) {
            setup->verifyRegister = writes[index].reg;
            setup->verifyWritten = writes[index].value;
            setup->verifyRead = read[index];
            return LABAN_SENSORS_VERIFY;
        }
    }
    return LABAN_SENSORS_OK;
}

LabanSensorsStatus LabanSensorsConfigureImu(const LabanI2c *const i2c, LabanSensorSetup *const setup,
                                            const LabanMpu6050Settings *const settings) {
    LabanMpu6050Settings noBypass = *settings;
    noBypass.i2cBypass = false;
    LabanRegisterWrite writes[LABAN_MPU6050_CONFIGURATION_LENGTH + 2];
    size_t count = LabanMpu6050ConfigurationSequence(&noBypass, writes);
    writes[count].reg = LABAN_MPU6050_REGISTER_FIFO_EN;
    writes[count++].value = LABAN_MPU6050_FIFO_EN_SAMPLE;
    writes[count].reg = LABAN_MPU6050_REGISTER_INT_ENABLE;
    writes[count++].value = LABAN_MPU6050_INT_FIFO_OVERFLOW;
    LabanSensorsStatus status = WriteAll(i2c, setup, setup->imuAddress, writes, count);
    if (status != LABAN_SENSORS_OK) {
        return status;
    }
    /* SMPLRT_DIV, CONFIG, GYRO_CONFIG, ACCEL_CONFIG are consecutive registers, written
     * in that order by the sequence (writes 1..4). */
    status = Verify(i2c, setup, setup->imuAddress, &writes[1], 4);
    return status != LABAN_SENSORS_OK ? status : LabanSensorsResetFifo(i2c, setup);
}

LabanSensorsStatus LabanSensorsSetDivider(const LabanI2c *const i2c, LabanSensorSetup *const setup,
                                          const uint8_t divider) {
    const LabanSensorsStatus status =
        Write(i2c, setup, setup->imuAddress, LABAN_MPU6050_REGISTER_SMPLRT_DIV, divider);
    return status != LABAN_SENSORS_OK ? status : LabanSensorsResetFifo(i2c, setup);
}

/** Probes the three magnetometer addresses once; fills setup when one is found. */
static LabanSensorsStatus Probe(const LabanI2c *const i2c, LabanSensorSetup *const setup) {
    uint8_t *const id = setup->magId;
    LabanSensorsStatus status = Read(i2c, setup, LABAN_HMC5883L_ADDRESS, LABAN_HMC5883L_REGISTER_ID_A, id, 3);
    if (status == LABAN_SENSORS_OK) {
        if (LabanHmc5883lIdentify(id) == LABAN_HMC5883L_ID_HMC5883L) {
            setup->magChip = LABAN_MAG_HMC5883L;
            setup->magAddress = LABAN_HMC5883L_ADDRESS;
            return LABAN_SENSORS_OK;
        }
        setup->lookAlike = LABAN_LOOKALIKE_UNKNOWN_1E;
    } else if (status == LABAN_SENSORS_BUS) {
        return status;
    }
    status = Read(i2c, setup, LABAN_QMC5883L_ADDRESS, LABAN_QMC5883L_REGISTER_CHIP_ID, id, 1);
    if (status == LABAN_SENSORS_OK && LabanQmc5883lIdentify(id[0]) == LABAN_QMC5883L_ID_QMC5883L) {
        setup->magChip = LABAN_MAG_QMC5883L;
        setup->magAddress = LABAN_QMC5883L_ADDRESS;
        return LABAN_SENSORS_OK;
    }
    if (status == LABAN_SENSORS_BUS) {
        return status;
    }
    uint8_t chipId = 0;
    if (Read(i2c, setup, LABAN_QMC5883P_ADDRESS, LABAN_QMC5883P_REGISTER_CHIP_ID, &chipId, 1) == LABAN_SENSORS_OK &&
        chipId == LABAN_QMC5883P_CHIP_ID) {
        setup->lookAlike = LABAN_LOOKALIKE_QMC5883P;
        id[0] = chipId;
    }
    return LABAN_SENSORS_MISSING;
}

LabanSensorsStatus LabanSensorsFindMagnetometer(const LabanI2c *const i2c, LabanSensorSetup *const setup) {
    setup->magChip = LABAN_MAG_NONE;
    setup->magAddress = MAG_NOT_FOUND;
    setup->magBypass = false;
    setup->lookAlike = LABAN_LOOKALIKE_NONE;
    /* Probed once, and a second time behind the MPU6050 (one call of Probe: inlined). */
    for (;;) {
        LabanSensorsStatus status = Probe(i2c, setup);
        if (setup->magBypass) {
            setup->magBypass = status == LABAN_SENSORS_OK;
            return status;
        }
        if (status != LABAN_SENSORS_MISSING || setup->lookAlike != LABAN_LOOKALIKE_NONE || setup->imuAddress == 0) {
            return status;
        }
        /* A GY-86/GY-87: the HMC5883L sits on the MPU6050's auxiliary bus, reachable only
         * with the MPU6050's I2C master off and its bypass on. */
        status = Write(i2c, setup, setup->imuAddress, LABAN_MPU6050_REGISTER_INT_PIN_CFG,
                       LABAN_MPU6050_INT_PIN_CFG_I2C_BYPASS_EN);
        if (status != LABAN_SENSORS_OK) {
            return status;
        }
        setup->magBypass = true; /* the second look */
    }
}

LabanSensorsStatus LabanSensorsConfigureMagnetometer(const LabanI2c *const i2c, LabanSensorSetup *const setup,
                                                     const LabanHmc5883lSettings *const hmc,
                                                     const LabanQmc5883lSettings *const qmc) {
    LabanRegisterWrite writes[LABAN_HMC5883L_CONFIGURATION_LENGTH + LABAN_QMC5883L_CONFIGURATION_LENGTH];
    size_t count = 0;
    if (setup->magChip == LABAN_MAG_QMC5883L) {
        count = LabanQmc5883lConfigurationSequence(qmc, writes);
    } else if (setup->magChip != LABAN_MAG_NONE) {
        count = LabanHmc5883lConfigurationSequence(hmc, writes);
    }
    return WriteAll(i2c, setup, setup->magAddress, writes, count);
}

LabanSensorsStatus LabanSensorsReadMagnetometer(const LabanI2c *const i2c, LabanSensorSetup *const setup,
                                                int16_t counts[3], bool *const fresh, bool *const valid) {
    uint8_t data[LABAN_QMC5883L_DATA_LENGTH + 1];
    const bool qmc = setup->magChip == LABAN_MAG_QMC5883L;
    *fresh = false;
    *valid = false;
    if (setup->magChip == LABAN_MAG_NONE) {
        return LABAN_SENSORS_MISSING;
    }
    if (setup->magChip == LABAN_MAG_HMC5883L) {
        uint8_t status = 0;
        const LabanSensorsStatus result =
            Read(i2c, setup, setup->magAddress, LABAN_HMC5883L_REGISTER_STATUS, &status, 1);
        if (result != LABAN_SENSORS_OK || (status & LABAN_HMC5883L_STATUS_READY) == 0) {
            return result;
        }
    }
    /* The QMC5883L's data and status in one burst (its pointer rolls over after the status). */
    const LabanSensorsStatus result =
        Read(i2c, setup, setup->magAddress, qmc ? LABAN_QMC5883L_REGISTER_DATA_X_LSB : LABAN_HMC5883L_REGISTER_DATA_X_MSB,
             data, qmc ? LABAN_QMC5883L_DATA_LENGTH + 1 : LABAN_HMC5883L_DATA_LENGTH);
    if (result != LABAN_SENSORS_OK || (qmc && (data[6] & LABAN_QMC5883L_STATUS_DATA_READY) == 0)) {
        return result;
    }
    *fresh = true;
    if (qmc) {
        for (uint8_t axis = 0; axis < 3; axis++) {
            counts[axis] = LabanRegisterLittleEndianInt16(&data[2 * axis]);
        }
        *valid = (data[6] & LABAN_QMC5883L_STATUS_OVERFLOW) == 0;
        return LABAN_SENSORS_OK;
    }
    /* The HMC5883L sends X, Z, Y: x from bytes 0-1, y from 4-5, z from 2-3. */
    *valid = true;
    for (uint8_t axis = 0; axis < 3; axis++) {
        counts[axis] = LabanRegisterBigEndianInt16(&data[axis == 0 ? 0 : 6 - 2 * axis]);
        if (counts[axis] < LABAN_HMC5883L_RAW_MIN || counts[axis] > LABAN_HMC5883L_RAW_MAX) {
            *valid = false;
        }
    }
    return LABAN_SENSORS_OK;
}

float LabanSensorsMagnetometerScale(const LabanSensorSetup *const setup, const LabanHmc5883lSettings *const hmc,
                                    const LabanQmc5883lSettings *const qmc) {
    if (setup->magChip == LABAN_MAG_NONE) {
        return 0.0f;
    }
    return LABAN_MICROTESLA_PER_GAUSS / (setup->magChip == LABAN_MAG_QMC5883L
                                             ? LabanQmc5883lSensitivityLsbPerGauss(qmc->range)
                                             : LabanHmc5883lGainLsbPerGauss(hmc->gain));
}

LabanSensorsStatus LabanSensorsFifoCount(const LabanI2c *const i2c, LabanSensorSetup *const setup,
                                         uint16_t *const count, bool *const overflow) {
    uint8_t bytes[2];
    LabanSensorsStatus status = Read(i2c, setup, setup->imuAddress, LABAN_MPU6050_REGISTER_INT_STATUS, bytes, 1);
    if (status != LABAN_SENSORS_OK) {
        return status;
    }
    *overflow = (bytes[0] & LABAN_MPU6050_INT_FIFO_OVERFLOW) != 0;
    status = Read(i2c, setup, setup->imuAddress, LABAN_MPU6050_REGISTER_FIFO_COUNT_H, bytes, 2);
    if (status != LABAN_SENSORS_OK) {
        return status;
    }
    *count = (uint16_t)(((uint16_t)bytes[0] << 8) | bytes[1]);
    if (*count >= LABAN_SENSORS_FIFO_SIZE) {
        *overflow = true;
    }
    return LABAN_SENSORS_OK;
}

LabanSensorsStatus LabanSensorsReadFifo(const LabanI2c *const i2c, LabanSensorSetup *const setup,
                                        uint8_t *const data, const uint8_t packets) {
    return Read(i2c, setup, setup->imuAddress, LABAN_MPU6050_REGISTER_FIFO_R_W, data,
                (uint8_t)(packets * LABAN_SENSORS_PACKET_LENGTH));
}

LabanSensorsStatus LabanSensorsResetFifo(const LabanI2c *const i2c, LabanSensorSetup *const setup) {
    const uint8_t address = setup->imuAddress;
    /* FIFO off, reset it (self-clearing), on again; the I2C master stays off for the bypass. */
    LabanSensorsStatus status = Write(i2c, setup, address, LABAN_MPU6050_REGISTER_USER_CTRL, 0);
    if (status == LABAN_SENSORS_OK) {
        status = Write(i2c, setup, address, LABAN_MPU6050_REGISTER_USER_CTRL, LABAN_MPU6050_USER_CTRL_FIFO_RESET);
    }
    if (status == LABAN_SENSORS_OK) {
        status = Write(i2c, setup, address, LABAN_MPU6050_REGISTER_USER_CTRL, LABAN_MPU6050_USER_CTRL_FIFO_EN);
    }
    return status;
}
