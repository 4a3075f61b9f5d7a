/**
 * @file LabanBoard.h
 * @brief The Arduino glue of the Laban firmware: gives the portable firmware
 *        (core/LabanDevice.h) the board's I2C, its serial port and its EEPROM. This file,
 *        LabanBoard.cpp, LabanAvrTwi.{h,c} and LabanWire.h are the only board-specific code.
 *
 * The bus is the ATmega328P's TWI driven by Laban (LabanAvrTwi.h: master only, polled,
 * about 2 kB of flash and 200 B of SRAM less than Wire), or any transport the sketch
 * passes in, such as Wire's when the bus is shared with other Wire devices (LabanWire.h).
 * The serial port is Laban's own USART driver (LabanAvrUart.h: 43 B of SRAM and about
 * 0.6 kB of flash less than Serial), or Arduino's Serial when the sketch prints on it too:
 *
 *     #include <Laban.h>                    #include <Wire.h>
 *     #include <LabanAvrUart.h>             #include <LabanWire.h>
 *     LabanBoard board(LabanAvrUartPort()); LabanBoard board(LabanWireTransport(Wire), Serial);
 *     void setup() { board.begin(); }       void setup() { LabanWireBegin(Wire); board.begin(); }
 *     void loop() { board.poll(); }         void loop() { board.poll(); }
 */
#ifndef LABAN_BOARD_H
#define LABAN_BOARD_H

#include <Arduino.h>

#include "core/LabanDevice.h"

/** A serial port for LabanBoard: opened by begin, then the firmware's characters
 *  (LabanDeviceIo's write, writable and read, with this context). */
struct LabanSerialPort {
    void (*open)(void *context, uint32_t baud);
    void (*write)(void *context, char character);
    uint8_t (*writable)(void *context);
    int16_t (*read)(void *context);
    void *context;
};

class LabanBoard {
public:
    /** The ATmega328P's TWI (LabanAvrTwi.h) and a port (LabanAvrUartPort()); neither
     *  opened until begin. */
    explicit LabanBoard(const LabanSerialPort &port);

    /** The ATmega328P's TWI and Arduino's `serial` (neither opened until begin). */
    explicit LabanBoard(HardwareSerial &serial);

    /**
     * The sketch's own transport (core/LabanI2c.h), whose bus the sketch begins, and a
     * port or Arduino's `serial` (not opened until begin).
     */
    LabanBoard(const LabanI2c &i2c, const LabanSerialPort &port);
    LabanBoard(const LabanI2c &i2c, HardwareSerial &serial);

    /**
     * The settings begin() boots with: the defaults (LabanDeviceDefaults) until a sketch
     * changes them here, before begin, in place of a LabanDeviceSettings of its own:
     *     board.settings().mode = LABAN_MODE_PLOT;  board.begin();
     * (a sketch's setup() is inlined into main, and a local there stays on the stack
     * under every poll: 27 bytes.)
     */
    LabanDeviceSettings &settings() { return device_.settings; }

    /**
     * Opens the port at the settings' baud and, unless the sketch gave its own
     * transport, the TWI at 400 kHz (25 ms a transfer at most), then boots the firmware
     * (banner, sensors, calibration). `settings` NULL: settings() (the defaults unless
     * changed); else a copy of *settings.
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
    static uint32_t Micros(void *context);
    static void Delay(void *context, uint16_t milliseconds);
    /** Arduino's Serial as a LabanSerialPort (context: the HardwareSerial). Inline, as
     *  the constructors that take one: only a sketch that passes Serial links
     *  HardwareSerial's code (a sketch on LabanAvrUart.h none of it, not even its
     *  serialEventRun). */
    static LabanSerialPort HardwarePort(HardwareSerial &serial);

    void Attach(const LabanI2c &i2c, const LabanSerialPort &port);

    void (*open_)(void *context, uint32_t baud); /**< the port's open (its context: io_.context) */
    bool ownBus_; /**< the TWI is Laban's (LabanAvrTwi), begun by begin */
    LabanDeviceIo io_;
    LabanDevice device_;
};

/* Arduino's Serial through the port's functions, the HardwareSerial their context. */
namespace LabanBoardHardware {

inline void Open(void *const context, const uint32_t baud) {
    static_cast<HardwareSerial *>(context)->begin(baud);
}

inline void Write(void *const context, const char character) {
    static_cast<HardwareSerial *>(context)->write(static_cast<uint8_t>(character));
}

inline uint8_t Writable(void *const context) {
    const int room = static_cast<HardwareSerial *>(context)->availableForWrite();
    return static_cast<uint8_t>(room > 255 ? 255 : room);
}

inline int16_t Read(void *const context) {
    return static_cast<int16_t>(static_cast<HardwareSerial *>(context)->read());
}

}  // namespace LabanBoardHardware

inline LabanSerialPort LabanBoard::HardwarePort(HardwareSerial &serial) {
    const LabanSerialPort port = {LabanBoardHardware::Open, LabanBoardHardware::Write, LabanBoardHardware::Writable,
                                  LabanBoardHardware::Read, &serial};
    return port;
}

inline LabanBoard::LabanBoard(HardwareSerial &serial) : LabanBoard(HardwarePort(serial)) {}

inline LabanBoard::LabanBoard(const LabanI2c &i2c, HardwareSerial &serial) : LabanBoard(i2c, HardwarePort(serial)) {}

#endif
