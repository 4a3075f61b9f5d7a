/**
 * @file LabanSensors.h
 * @brief Finding, setting up and reading the board's sensors over I2C (LabanI2c.h):
 *        the MPU6050 (or a compatible chip) and a magnetometer (HMC5883L, its
 *        QMC5883L clone, or an HMC5883L behind a GY-86/GY-87's MPU6050).
 *
 * What each step found is kept in LabanSensorSetup, with the bytes read and the bus
 * result of a failure, so that the firmware can print one line naming the part, the
 * address, what was read and the likely fix. The caller waits where the chips need
 * it (after a reset, before the first data); the functions here never wait.
 *
 * Samples come from the MPU6050's FIFO: accelerometer, temperature and gyroscope
 * (14 bytes, the same order as the burst from ACCEL_XOUT_H), one packet per sample
 * at 1 kHz / (1 + SMPLRT_DIV), so that a slow loop loses nothing up to the FIFO's
 * 1024 bytes (73 samples); an overflow is detected and the FIFO restarted.
 */
#ifndef LABAN_SENSORS_H
#define LABAN_SENSORS_H

#include <stdbool.h>
#include <stdint.h>

#include "LabanConfig.h"
#include "LabanHmc5883l.h"
#include "LabanI2c.h"
#include "LabanMpu6050.h"
#include "LabanQmc5883l.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Bytes per FIFO packet: accelerometer 6, temperature 2, gyroscope 6. */
#define LABAN_SENSORS_PACKET_LENGTH 14
/** The MPU6050's FIFO size, bytes. */
#define LABAN_SENSORS_FIFO_SIZE 1024

/** The magnetometer found. */
typedef enum LABAN_ENUM {
    LABAN_MAG_NONE = 0,
    LABAN_MAG_HMC5883L,        /**< at 0x1E, ID 'H43' */
    LABAN_MAG_HMC5883L_NO_RDY, /**< at 0x1E, ID 'H43', but its status never shows RDY (a "DA5883"): read on time */
    LABAN_MAG_QMC5883L,        /**< at 0x0D, chip ID 0xFF */
} LabanMagChip;

/** Chips found that Laban names but does not drive. */
typedef enum LABAN_ENUM {
    LABAN_LOOKALIKE_NONE = 0,
    LABAN_LOOKALIKE_QMC5883P,  /**< at 0x2C, register 0x00 = 0x80: another register map */
    LABAN_LOOKALIKE_UNKNOWN_1E, /**< something at 0x1E whose ID is not 'H43' */
} LabanLookAlike;

/** 7-bit address of the QMC5883P. */
#define LABAN_QMC5883P_ADDRESS 0x2C
/** Its chip ID register and value. */
#define LABAN_QMC5883P_REGISTER_CHIP_ID 0x00
#define LABAN_QMC5883P_CHIP_ID 0x80

/** Outcome of a step. */
typedef enum LABAN_ENUM {
    LABAN_SENSORS_OK = 0,
    LABAN_SENSORS_MISSING,     /**< no acknowledge at any address tried */
    LABAN_SENSORS_BUS,         /**< the bus timed out or failed mid-transfer (result in lastResult) */
    LABAN_SENSORS_UNSUPPORTED, /**< a chip answered whose ID Laban cannot drive */
    LABAN_SENSORS_VERIFY,      /**< a configuration register did not read back as written */
} LabanSensorsStatus;

/** What was found, with what was read (for messages). */
typedef struct {
    uint8_t imuAddress;       /**< 0x68 or 0x69 (0 until found) */
    uint8_t whoAmI;           /**< WHO_AM_I as read */
    LabanMpu6050Chip imuChip; /**< LabanMpu6050Identify(whoAmI) */
    LabanMagChip magChip;
    uint8_t magAddress;       /**< 7-bit, 0 when none */
    bool magBypass;           /**< reached through the MPU6050's I2C bypass (GY-86/GY-87) */
    uint8_t magId[3];         /**< the magnetometer's ID bytes as read (HMC5883L: 'H','4','3'; QMC5883L: [0]) */
    LabanLookAlike lookAlike; /**< a chip found and named but not driven */
    uint8_t verifyRegister;   /**< LABAN_SENSORS_VERIFY: the register, */
    uint8_t verifyWritten;    /**<  what was written */
    uint8_t verifyRead;       /**<  and what came back */
    LabanI2cResult lastResult; /**< the bus result of the last failed transfer */
} LabanSensorSetup;

/** Clears a setup (nothing found). */
void LabanSensorsClear(LabanSensorSetup *setup);

/**
 * Looks for the MPU6050 at 0x68, then 0x69, reads WHO_AM_I and, if the chip is usable,
 * resets it (PWR_MGMT_1 bit 7; wait 100 ms before LabanSensorsConfigureImu).
 */
LabanSensorsStatus LabanSensorsFindImu(const LabanI2c *i2c, LabanSensorSetup *setup);

/**
 * Wakes and configures the MPU6050 (settings: ranges, DLPF, divider; the bypass is
 * left off until LabanSensorsFindMagnetometer needs it), checks the configuration
 * reads back, and starts the FIFO with accelerometer, temperature and gyroscope.
 */
LabanSensorsStatus LabanSensorsConfigureImu(const LabanI2c *i2c, LabanSensorSetup *setup,
                                            const LabanMpu6050Settings *settings);

/** Writes SMPLRT_DIV (sample rate 1 kHz / (1 + divider) with the DLPF on) and restarts the FIFO. */
LabanSensorsStatus LabanSensorsSetDivider(const LabanI2c *i2c, LabanSensorSetup *setup, uint8_t divider);

/**
 * Looks for a magnetometer: HMC5883L at 0x1E, QMC5883L at 0x0D, the QMC5883P at 0x2C
 * (named, not driven); if none answers, turns on the MPU6050's bypass (I2C master
 * off) and looks again. MISSING when there is none (the firmware goes on without).
 */
LabanSensorsStatus LabanSensorsFindMagnetometer(const LabanI2c *i2c, LabanSensorSetup *setup);

/** Configures the magnetometer found (continuous mode, its settings). */
LabanSensorsStatus LabanSensorsConfigureMagnetometer(const LabanI2c *i2c, LabanSensorSetup *setup,
                                                     const LabanHmc5883lSettings *hmc, const LabanQmc5883lSettings *qmc);

/**
 * Reads the magnetometer's status and, when it has a new sample (or always, for a
 * chip without a working RDY), its data as chip-axis counts x, y, z (the HMC5883L's
 * X, Z, Y order undone; the QMC5883L's little-endian bytes read). *fresh says whether
 * counts were read, *valid whether they are a field (not an overflow: an HMC5883L
 * channel outside -2048..2047, the QMC5883L's OVL bit).
 */
LabanSensorsStatus LabanSensorsReadMagnetometer(const LabanI2c *i2c, LabanSensorSetup *setup, int16_t counts[3],
                                                bool *fresh, bool *valid);

/** µT per count of the magnetometer found, at its settings' gain or range (0 without one). */
float LabanSensorsMagnetometerScale(const LabanSensorSetup *setup, const LabanHmc5883lSettings *hmc,
                                    const LabanQmc5883lSettings *qmc);

/**
 * Bytes waiting in the FIFO, and whether it overflowed since the last call
 * (INT_STATUS bit 4, or a count at the FIFO's size).
 */
LabanSensorsStatus LabanSensorsFifoCount(const LabanI2c *i2c, LabanSensorSetup *setup, uint16_t *count,
                                         bool *overflow);

/** Reads `packets` FIFO packets (1 or 2: the Arduino Wire buffer holds 32 bytes) into data. */
LabanSensorsStatus LabanSensorsReadFifo(const LabanI2c *i2c, LabanSensorSetup *setup, uint8_t *data,
                                        uint8_t packets);

/** Empties the FIFO and starts it again (after an overflow the packets are misaligned). */
LabanSensorsStatus LabanSensorsResetFifo(const LabanI2c *i2c, LabanSensorSetup *setup);

#ifdef __cplusplus
}
#endif

#endif
