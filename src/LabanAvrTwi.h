/**
 * @file LabanAvrTwi.h
 * @brief Laban's own I2C master on the ATmega328P's TWI (the Uno's and Nano's SDA = A4,
 *        SCL = A5; any AVR board's SDA and SCL pins), in place of Arduino's Wire for a
 *        sketch that has the bus to itself.
 *
 * Master only and polled (no interrupt, no buffer, no state in SRAM): each call drives a
 * whole transfer through the TWI's registers and returns when it is done. 400 kHz.
 * A transfer that has not completed 25 ms after it began (a stuck bus: SDA or SCL held
 * low) ends with LABAN_I2C_TIMEOUT and the TWI is reset, as Wire's setWireTimeout(25000,
 * true) does; a part that does not acknowledge its address, or a register byte, gives
 * LABAN_I2C_NACK_ADDRESS or LABAN_I2C_NACK_DATA, and one that does not acknowledge its
 * address for the read LABAN_I2C_SHORT (nothing came back), as LabanWireTransport reports.
 * A sketch that shares the bus with other Wire devices uses LabanWire.h instead.
 */
#ifndef LABAN_AVR_TWI_H
#define LABAN_AVR_TWI_H

#include "core/LabanI2c.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Switches the TWI on at 400 kHz with the internal pull-ups on SDA and SCL, as Wire.begin does. */
void LabanAvrTwiBegin(void);

/** The transport (core/LabanI2c.h) over the TWI; its context is unused (NULL). */
LabanI2c LabanAvrTwiTransport(void);

#ifdef __cplusplus
}
#endif

#endif
