/**
 * @file LabanBoard.h
 * @brief The Arduino glue of the Laban firmware: gives the portable firmware
 *        (core/LabanDevice.h) the board's I2C (a TwoWire, passed in), its serial port
 *        and its EEPROM. This file and LabanBoard.cpp are the only board-specific code.
 *
 *     #include <Wire.h>
 *     #include <Laban.h>
 *     LabanBoard board(Wire, Serial);
 *     void setup() { board.begin(); }
 *     void loop() { board.poll(); }
 */
#ifndef LABAN_BOARD_H
#define LABAN_BOARD_H

#include <Arduino.h>
#include <Wire.h>

#include "core/LabanDevice.h"

/**
 * Laban's I2C transport (core/LabanI2c.h) over a TwoWire: register reads with a repeated
 * start, single-register writes, Wire's results and its timeout flag turned into
 * LabanI2cResult. The caller begins the bus (and sets its clock and timeout); the
 * transport keeps a pointer to `wire`.
 */
LabanI2c LabanWireTransport(TwoWire &wire);

class LabanBoard {
public:
    /** The bus and the port the board uses (not opened until begin). */
    LabanBoard(TwoWire &wire, HardwareSerial &serial);

    /**
     * Opens the port at settings->baud and the bus at 400 kHz with a 25 ms timeout,
     * then boots the firmware (banner, sensors, calibration). NULL: the defaults
     * (LabanDeviceDefaults).
     */
    void begin(const LabanDeviceSettings *settings = NULL);

    /** One pass of the loop; call it from loop() as often as possible. */
    void poll();

    /** The firmware's state (estimate, counters), read-only. */
    const LabanDevice &device() const { return device_; }

private:
    static uint8_t EepromRead(void *context, uint16_t address);
    static void EepromWrite(void *context, uint16_t address, uint8_t value);
    static bool EepromReady(void *context);
    static void SerialWrite(void *context, char character);
    static uint8_t SerialWritable(void *context);
    static int16_t SerialRead(void *context);
    static uint32_t Micros(void *context);
    static void Delay(void *context, uint16_t milliseconds);

    TwoWire &wire_;
    HardwareSerial &serial_;
    LabanDeviceIo io_;
    LabanDevice device_;
};

#endif
