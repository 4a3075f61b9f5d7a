/**
 * @file LabanBoardTwi.h
 * @brief The ATmega328P's TWI as a bus master, modelled in the harness in place of
 *        simavr 1.6's avr_twi (see LabanBoardTwi.c for why), with the board's chips
 *        on its bus.
 */
#ifndef LABAN_BOARD_TWI_H
#define LABAN_BOARD_TWI_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include <sim_avr.h>

#include "LabanBoardDevice.h"

#define LABAN_BOARD_TWI_DEVICES 8

typedef struct LabanBoardTwi LabanBoardTwi;

/** Takes over the TWI registers of `avr` (an ATmega328P). `stuck`: SDA is held low, so
 *  no START ever completes. `trace`: every bus event on stderr. */
LabanBoardTwi *LabanBoardTwiAttach(avr_t *avr, bool stuck, bool trace);

/** Puts a device on the bus (at most LABAN_BOARD_TWI_DEVICES). */
void LabanBoardTwiAdd(LabanBoardTwi *twi, LabanBoardDevice *device);

/** The AVR was reset: the TWI is off again and a transaction in progress is abandoned
 *  (the chips see the bus go idle). */
void LabanBoardTwiReset(LabanBoardTwi *twi);

/** Power-on reset of every chip on the bus. */
void LabanBoardTwiPowerOn(LabanBoardTwi *twi);

/** Writes the "i2c" member of the summary (no trailing comma). */
void LabanBoardTwiSummary(const LabanBoardTwi *twi, FILE *out);

#endif
