/**
 * @file LabanBoard.cpp
 * @brief The Arduino glue of the Laban firmware (see LabanBoard.h).
 */
#include "LabanBoard.h"

#include <EEPROM.h>

#include "LabanAvrTwi.h"

#if defined(__AVR__)
#include <avr/eeprom.h>
#include <avr/io.h>
#include <util/delay.h>
#endif

namespace {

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

}  // namespace

LabanBoard::LabanBoard(const LabanSerialPort &port) : ownBus_(true) {
    Attach(LabanAvrTwiTransport(), port);
}

LabanBoard::LabanBoard(const LabanI2c &i2c, const LabanSerialPort &port) : ownBus_(false) {
    Attach(i2c, port);
}

void LabanBoard::Attach(const LabanI2c &i2c, const LabanSerialPort &port) {
    /* The board's own functions from a copy in flash (on the AVR a pointer stored by
     * code costs four instructions), then the transport, the port and the contexts
     * (Micros and Delay take the port's and ignore it). */
    static const LabanDeviceIo functions PROGMEM = {
        {NULL, NULL, NULL},
        {EepromRead, EepromWrite, EepromReady, NULL},
        NULL,
        NULL,
        NULL,
        Micros,
        Delay,
        NULL,
    };
    memcpy_P(&io_, &functions, sizeof io_);
    io_.i2c = i2c;
    io_.eeprom.context = this;
    io_.write = port.write;
    io_.writable = port.writable;
    io_.read = port.read;
    io_.context = port.context;
    open_ = port.open;
    LabanDeviceDefaults(&device_.settings);
}

void LabanBoard::begin(const LabanDeviceSettings *const settings) {
    /* No copy of the settings on the stack: begin is inlined into main (setup and loop
     * are), and a local of 27 bytes stayed there under every poll. */
    if (settings != NULL) {
        device_.settings = *settings;
    }
    const LabanResetCause cause = ResetCause();
    open_(io_.context, device_.settings.baud);
    if (ownBus_) {
        LabanAvrTwiBegin();
    }
    LabanDeviceBegin(&device_, &io_, &device_.settings, cause);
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

uint32_t LabanBoard::Micros(void *) {
    return micros();
}

void LabanBoard::Delay(void *, uint16_t milliseconds) {
    /* Busy milliseconds (boot only) rather than Arduino's delay(): 32 bytes less (92 as
     * the IDE builds it); the interrupts make each a few microseconds longer. */
#if defined(__AVR__)
    for (; milliseconds != 0; milliseconds--) {
        _delay_ms(1);
    }
#else
    delay(milliseconds);
#endif
}
