/**
 * @file LabanI2c.h
 * @brief The I2C transport the sensor code talks through: passed in by the board's
 *        glue (the Arduino TwoWire in src/LabanBoard.cpp, a fake in host tests).
 *
 * Addresses are 7-bit. Every call returns what happened on the bus, so a missing
 * part (no acknowledge), a part that stops mid-transfer and a stuck bus (timeout)
 * are told apart and reported, never mistaken for data.
 */
#ifndef LABAN_I2C_H
#define LABAN_I2C_H

#include <stdint.h>

#include "LabanConfig.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Outcome of one transfer. */
typedef enum LABAN_ENUM {
    LABAN_I2C_OK = 0,
    LABAN_I2C_NACK_ADDRESS, /**< nothing acknowledged the address: no part there (or unpowered, unwired) */
    LABAN_I2C_NACK_DATA,    /**< the part stopped acknowledging a byte */
    LABAN_I2C_TIMEOUT,      /**< the bus did not complete in time: SDA or SCL held low */
    LABAN_I2C_SHORT,        /**< fewer bytes came back than asked for */
    LABAN_I2C_OTHER,        /**< any other error the transport reports */
} LabanI2cResult;

/** Register-oriented transport: write a register, or read `length` bytes from `reg` on. */
typedef struct {
    LabanI2cResult (*read)(void *context, uint8_t address, uint8_t reg, uint8_t *data, uint8_t length);
    LabanI2cResult (*write)(void *context, uint8_t address, uint8_t reg, uint8_t value);
    void *context; /**< passed back to both */
} LabanI2c;

#ifdef __cplusplus
}
#endif

#endif
