/**
 * @file LabanWire.h
 * @brief Laban's I2C transport (core/LabanI2c.h) over Arduino's Wire, for a sketch that
 *        shares the bus with other Wire devices (the firmware otherwise drives the TWI
 *        itself, LabanAvrTwi.h, without Wire's code and buffers).
 *
 *     #include <Wire.h>
 *     #include <LabanWire.h>
 *     LabanBoard board(LabanWireTransport(Wire), Serial);
 *     void setup() { LabanWireBegin(Wire); board.begin(); }
 *
 * Header only, on purpose: the Arduino build links Wire into every sketch whose sources,
 * the library's included, include <Wire.h>; only the sketches that include this header do.
 */
#ifndef LABAN_WIRE_H
#define LABAN_WIRE_H

#include <Arduino.h>
#include <Wire.h>

#include "Laban.h"

namespace LabanWireDetail {

/** TwoWire::endTransmission's codes (Arduino AVR core 1.8.x). */
inline LabanI2cResult FromWire(const uint8_t code) {
    switch (code) {
    case 0:
        return LABAN_I2C_OK;
    case 2:
        return LABAN_I2C_NACK_ADDRESS;
    case 3:
        return LABAN_I2C_NACK_DATA;
    case 5:
        return LABAN_I2C_TIMEOUT;
    default:
        return LABAN_I2C_OTHER;
    }
}

inline LabanI2cResult Read(void *const context, const uint8_t address, const uint8_t reg, uint8_t *const data,
                           const uint8_t length) {
    TwoWire &wire = *static_cast<TwoWire *>(context);
    wire.beginTransmission(address);
    wire.write(reg);
    const LabanI2cResult result = FromWire(wire.endTransmission(false));
    if (result != LABAN_I2C_OK) {
        return result;
    }
    wire.clearWireTimeoutFlag();
    const uint8_t received = wire.requestFrom(address, length, static_cast<uint8_t>(true));
    for (uint8_t index = 0; index < received && index < length; index++) {
        data[index] = static_cast<uint8_t>(wire.read());
    }
    if (received == length) {
        return LABAN_I2C_OK;
    }
    return wire.getWireTimeoutFlag() ? LABAN_I2C_TIMEOUT : LABAN_I2C_SHORT;
}

inline LabanI2cResult Write(void *const context, const uint8_t address, const uint8_t reg, const uint8_t value) {
    TwoWire &wire = *static_cast<TwoWire *>(context);
    wire.beginTransmission(address);
    wire.write(reg);
    wire.write(value);
    return FromWire(wire.endTransmission(true));
}

}  // namespace LabanWireDetail

/**
 * The transport over `wire`: register reads with a repeated start, single-register
 * writes, Wire's results and its timeout flag turned into LabanI2cResult. It keeps a
 * pointer to `wire`; the sketch begins the bus (LabanWireBegin).
 */
inline LabanI2c LabanWireTransport(TwoWire &wire) {
    LabanI2c transport;
    transport.read = LabanWireDetail::Read;
    transport.write = LabanWireDetail::Write;
    transport.context = &wire;
    return transport;
}

/** Begins `wire` as Laban's own TWI runs: 400 kHz, a transfer given up (and the TWI reset) after 25 ms. */
inline void LabanWireBegin(TwoWire &wire) {
    wire.begin();
    wire.setClock(400000UL);
    wire.setWireTimeout(25000UL, true);
}

#endif
