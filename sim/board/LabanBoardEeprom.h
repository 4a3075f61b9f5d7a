/**
 * @file LabanBoardEeprom.h
 * @brief The ATmega328P's 1 KiB EEPROM: timed writes, kept in a file, and a reset
 *        after the k-th byte written (to test interrupted calibration writes).
 */
#ifndef LABAN_BOARD_EEPROM_H
#define LABAN_BOARD_EEPROM_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include <sim_avr.h>

#define LABAN_BOARD_EEPROM_BYTES 1024u

typedef struct LabanBoardEeprom LabanBoardEeprom;

/** Called when the k-th write has started (`powerLoss`: the board loses power then). */
typedef void (*LabanBoardEepromTrip)(void *context, bool powerLoss);

/** Takes over the EEPROM registers; loads `path` (1024 bytes) if it exists, else the
 *  memory is erased (0xFF). */
LabanBoardEeprom *LabanBoardEepromAttach(avr_t *avr, const char *path);

/** After the `writes`-th byte write (counted from the start of the run) starts, calls
 *  `trip`. With `powerLoss` that byte is left erased (0xFF) instead of written. */
void LabanBoardEepromTripAfter(LabanBoardEeprom *eeprom, uint64_t writes, bool powerLoss,
                               LabanBoardEepromTrip trip, void *context);

/** Byte writes started since the harness began. */
uint64_t LabanBoardEepromWrites(const LabanBoardEeprom *eeprom);

/** Writes the memory back to its file (nothing without a file); false on failure. */
bool LabanBoardEepromSave(const LabanBoardEeprom *eeprom, char *error, size_t errorSize);

const uint8_t *LabanBoardEepromData(const LabanBoardEeprom *eeprom);

/** Writes the "eeprom" member of the summary (no trailing comma). */
void LabanBoardEepromSummary(const LabanBoardEeprom *eeprom, FILE *out);

#endif
