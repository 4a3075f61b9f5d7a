/**
 * @file LabanBoard.h
 * @brief The Arduino glue of the Laban firmware: gives the portable firmware
 *        (core/LabanDevice.h) the board's I2C, its serial port and its EEPROM. This file,
 *        LabanBoard.cpp, LabanAvrTwi.{h,c} and LabanWire.h are the only board-specific code.
 *
 * The bus is the ATmega328P's TWI driven by Laban (LabanAvrTwi.h: master only, polled,
 * about 2 kB of flash and 200 B of SRAM less than Wire), or any transport the sketch
 * passes in, such as Wire's when the bus is shared with other Wire devices (LabanWire.h):
 *
 *     #include <Laban.h>                    #include <Wire.h>
 *     LabanBoard board(Serial);             #include <LabanWire.h>
 *     void setup() { board.begin(); }       LabanBoard board(LabanWireTransport(Wire), Serial);
 *     void loop() { board.poll(); }         void setup() { LabanWireBegin(Wire); board.begin(); }
 */
#ifndef LABAN_BOARD_H
#define LABAN_BOARD_H

#include <Arduino.h>

#include "core/LabanDevice.h"

class LabanBoard {
public:
    /** The ATmega328P's TWI (LabanAvrTwi.h) and `serial` (neither opened until begin). */
    explicit LabanBoard(HardwareSerial &serial);

    /**
     * The sketch's own transport (core/LabanI2c.h), whose bus the sketch begins, and
     * `serial` (not opened until begin).
     */
    LabanBoard(const LabanI2c &i2c, HardwareSerial &serial);

    /**
     * Opens the port at settings->baud and, unless the sketch gave its own transport, the
     * TWI at 400 kHz (25 ms a transfer at most), then boots the firmware (banner, sensors,
     * calibration). NULL: the defaults (LabanDeviceDefaults).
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

    void Attach(const LabanI2c &i2c);

    HardwareSerial &serial_;
    bool ownBus_; /**< the TWI is Laban's (LabanAvrTwi), begun by begin */
    LabanDeviceIo io_;
    LabanDevice device_;
};

#endif
