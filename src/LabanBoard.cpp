/**
 * @file LabanBoard.cpp
 * @brief The Arduino glue of the Laban firmware (see LabanBoard.h).
 */
#include "LabanBoard.h"

#include <EEPROM.h>

#if defined(__AVR__)
#include <avr/eeprom.h>
#include <avr/io.h>
#endif

namespace {

/** The bus clock and how long a transfer may take before the bus counts as stuck. */
const uint32_t kI2cClock = 400000UL;
const uint32_t kI2cTimeoutMicros = 25000UL;

/** TwoWire::endTransmission's codes (Arduino AVR core 1.8.x). */
LabanI2cResult FromWire(const uint8_t code) {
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

LabanResetCause ResetCause() {
#if defined(__AVR__) && defined(MCUSR)
    const uint8_t flags = MCUSR;
    MCUSR = 0;
    if (flags & _BV(WDRF)) {
        return LABAN_RESET_WATCHDOG;
    }
    if (flags & _BV(BORF)) {
        return LABAN_RESET_BROWNOUT;
    }
    if (flags & _BV(EXTRF)) {
        return LABAN_RESET_EXTERNAL;
    }
    if (flags & _BV(PORF)) {
        return LABAN_RESET_POWER;
    }
#endif
    return LABAN_RESET_UNKNOWN;
}

LabanI2cResult WireRead(void *const context, const uint8_t address, const uint8_t reg, uint8_t *const data,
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

LabanI2cResult WireWrite(void *const context, const uint8_t address, const uint8_t reg, const uint8_t value) {
    TwoWire &wire = *static_cast<TwoWire *>(context);
    wire.beginTransmission(address);
    wire.write(reg);
    wire.write(value);
    return FromWire(wire.endTransmission(true));
}

}  // namespace

LabanI2c LabanWireTransport(TwoWire &wire) {
    LabanI2c transport;
    transport.read = WireRead;
    transport.write = WireWrite;
    transport.context = &wire;
    return transport;
}

LabanBoard::LabanBoard(TwoWire &wire, HardwareSerial &serial) : wire_(wire), serial_(serial) {
    /* The functions from a copy in flash (on the AVR a pointer stored by code costs four
     * instructions), then the three contexts. */
    static const LabanDeviceIo functions PROGMEM = {
        {WireRead, WireWrite, NULL},
        {EepromRead, EepromWrite, EepromReady, NULL},
        SerialWrite,
        SerialWritable,
        SerialRead,
        Micros,
        Delay,
        NULL,
    };
    memcpy_P(&io_, &functions, sizeof io_);
    io_.i2c.context = &wire;
    io_.eeprom.context = this;
    io_.context = this;
}

void LabanBoard::begin(const LabanDeviceSettings *settings) {
    LabanDeviceSettings defaults;
    if (settings == NULL) {
        LabanDeviceDefaults(&defaults);
        settings = &defaults;
    }
    const LabanResetCause cause = ResetCause();
    serial_.begin(settings->baud);
    wire_.begin();
    wire_.setClock(kI2cClock);
    wire_.setWireTimeout(kI2cTimeoutMicros, true);
    LabanDeviceBegin(&device_, &io_, settings, cause);
}

void LabanBoard::poll() {
    LabanDevicePoll(&device_);
}

uint8_t LabanBoard::EepromRead(void *, const uint16_t address) {
    return EEPROM.read(address);
}

void LabanBoard::EepromWrite(void *, const uint16_t address, const uint8_t value) {
    EEPROM.write(address, value);
}

bool LabanBoard::EepromReady(void *) {
#if defined(__AVR__)
    return eeprom_is_ready();
#else
    return true;
#endif
}

void LabanBoard::SerialWrite(void *const context, const char character) {
    static_cast<LabanBoard *>(context)->serial_.write(static_cast<uint8_t>(character));
}

uint8_t LabanBoard::SerialWritable(void *const context) {
    const int room = static_cast<LabanBoard *>(context)->serial_.availableForWrite();
    return static_cast<uint8_t>(room > 255 ? 255 : room);
}

int16_t LabanBoard::SerialRead(void *const context) {
    return static_cast<int16_t>(static_cast<LabanBoard *>(context)->serial_.read());
}

uint32_t LabanBoard::Micros(void *) {
    return micros();
}

void LabanBoard::Delay(void *, const uint16_t milliseconds) {
    delay(milliseconds);
}
