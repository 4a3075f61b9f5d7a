/**
 * @file LabanCalStore.h
 * @brief The calibration (LabanCalibrationSet) in EEPROM, in two slots, safe against a
 *        reset or power loss at any moment of a save.
 *
 * Layout, from the caller's base address (a parameter: the ATmega328P's EEPROM is
 * 1024 bytes; Laban takes [base, base + LABAN_CALSTORE_SIZE) = 318 bytes and leaves
 * the rest to the sketch). Slot s (0, 1) starts at base + s·159:
 *
 *   offset  bytes  field
 *        0      1  marker: 0x4C ('L') when the slot holds a record; 0xFF when not
 *        1      1  format version of the record: 1
 *        2      2  sequence number, little-endian, one more at every save (wrapping)
 *        4      1  flags (LABAN_CALIBRATION_*)
 *        5    152  the set's 38 floats (LABAN_CALIBRATION_FLOATS' order: gyroscope
 *                  bias, rad/s, and matrix; accelerometer offset, m/s², and matrix;
 *                  hard iron, µT, and soft iron, all nine; declination, degrees;
 *                  field, µT), float32 little-endian, matrices by rows
 *      157      2  CRC-16/CCITT-FALSE (polynomial 0x1021, initial 0xFFFF, no
 *                  reflection, no final XOR) of offsets 1..156, little-endian
 *
 * A save writes the slot that does not hold the record in use: its marker first
 * (to 0xFF, if it was 0x4C), then offsets 1..156, then the CRC, then the marker
 * (0x4C) last. Until that last byte the slot is not a record, so a save cut short at
 * any byte (even with that byte torn) leaves the previous record in use; once it is
 * written the new record is complete. Bytes that already hold their value are not
 * written again (as EEPROM.update does): saving a set that changed little writes
 * little. The record in use is the slot with a marker, a right CRC and the newer
 * sequence number (compared modulo 2^16). The floats are the set's own bytes (every
 * Laban target is little-endian and lays them out alike: LabanCalibration.h checks).
 *
 * The EEPROM is reached through the caller's functions (LabanEeprom): on the AVR an
 * EEPROM byte write takes 3.4 ms, so a whole slot is half a second. Saving is
 * therefore incremental: LabanCalStoreBeginSave, then LabanCalStoreStep from the
 * main loop, which writes at most one byte per call and only when the EEPROM is
 * ready (it returns at once otherwise). Erasing is incremental too, by the same Step
 * (two bytes: 7 ms would already cost a 400 Hz loop three samples without its FIFO).
 * Loading reads only (159·2 bytes, well under a millisecond) and waits for `ready`.
 */
#ifndef LABAN_CAL_STORE_H
#define LABAN_CAL_STORE_H

#include <stdbool.h>
#include <stdint.h>

#include "LabanConfig.h"
#include "LabanCalibration.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Byte access to an EEPROM, through the caller's functions (no globals here). */
typedef struct {
    /** The byte at `address`; called only when `ready` said so. */
    uint8_t (*read)(void *context, uint16_t address);
    /** Starts writing `value` at `address`; called only when `ready` said so. */
    void (*write)(void *context, uint16_t address, uint8_t value);
    /** True when no write is in progress (on the AVR: EECR's EEPE bit clear). */
    bool (*ready)(void *context);
    /** Passed to each function as it is. */
    void *context;
} LabanEeprom;

/** The record format this code reads and writes. */
#define LABAN_CALSTORE_FORMAT 1u
/** Marker of a slot that holds a record (offset 0), written last. */
#define LABAN_CALSTORE_MARKER 0x4Cu
/** Bytes of one slot: marker, version, sequence, flags, 38 floats, CRC: 159. */
#define LABAN_CALSTORE_SLOT_SIZE (5u + 4u * LABAN_CALIBRATION_FLOATS + 2u)
/** EEPROM bytes the store takes from its base address: two slots, 318. */
#define LABAN_CALSTORE_SIZE (2u * LABAN_CALSTORE_SLOT_SIZE)

/** What LabanCalStoreLoad found. In every case but LOADED the set is the defaults. */
typedef enum LABAN_ENUM {
    LABAN_CALSTORE_LOADED = 0,      /**< a record: the set holds it */
    LABAN_CALSTORE_EMPTY,           /**< nothing stored: a new board (EEPROM all 0xFF) or after an erase */
    LABAN_CALSTORE_CORRUPT,         /**< something there but no slot with a right CRC: damage, or another
                                         sketch's data */
    LABAN_CALSTORE_VERSION_UNKNOWN, /**< the newest record is of a format this code does not read (a newer
                                         firmware wrote it); it is kept until the next save */
} LabanCalStoreStatus;

/** LabanCalStoreLoad's report. */
typedef struct {
    LabanCalStoreStatus status;
    uint8_t slot;      /**< the slot of the record (LOADED, VERSION_UNKNOWN), else 0 */
    uint16_t sequence; /**< its sequence number (LOADED, VERSION_UNKNOWN), else 0 */
} LabanCalStoreReport;

/** The store: where it is, the record in use, and the save or erase in progress.
 *  Plain data, all members private. */
typedef struct {
    LabanEeprom eeprom;
    const LabanCalibrationSet *source; /* the set being saved */
    uint16_t base;                     /* EEPROM address of slot 0 */
    uint16_t sequence;                 /* of the record in use */
    uint16_t crc;                      /* of the bytes of the slot being written, so far */
    uint8_t current;                   /* slot of the record in use; 0xFF none; 0xFE not looked at yet */
    uint8_t job;                       /* none, save, erase */
    uint8_t target;                    /* slot being written */
    uint8_t position;                  /* its next byte; the step of an erase */
} LabanCalStore;

/** Sets the EEPROM functions (copied) and the base address; reads nothing yet. */
void LabanCalStoreInitialise(LabanCalStore *store, const LabanEeprom *eeprom, uint16_t base);

/**
 * Reads both slots and fills `set` with the record in use, or with
 * LabanCalibrationSetDefaults. Waits for `ready` (a save in progress is abandoned:
 * load at start-up, before any save).
 */
LabanCalStoreReport LabanCalStoreLoad(LabanCalStore *store, LabanCalibrationSet *set);

/**
 * Starts saving `set` (kept by pointer: leave it unchanged until Step returns true,
 * or call BeginSave again with it after changing it: the slot being written is
 * simply written on). Replaces a save or erase in progress. Loads the slots' state
 * first if Load has not been called.
 */
void LabanCalStoreBeginSave(LabanCalStore *store, const LabanCalibrationSet *set);

/**
 * Starts erasing: both slots are marked empty, the one not in use first, so that an
 * erase cut short leaves the record in use as it was. Replaces a save in progress.
 */
void LabanCalStoreBeginErase(LabanCalStore *store);

/**
 * Does the next part of the save or erase: at most one byte written, and only if the
 * EEPROM is ready (else nothing). True when nothing is left to do (also when idle).
 */
bool LabanCalStoreStep(LabanCalStore *store);

/** True while a save or an erase is in progress. */
bool LabanCalStoreIsBusy(const LabanCalStore *store);

/** Saves `set`, waiting for the EEPROM between bytes (about 0.5 s on the AVR). */
void LabanCalStoreSave(LabanCalStore *store, const LabanCalibrationSet *set);

/** Erases, waiting (about 7 ms on the AVR). */
void LabanCalStoreErase(LabanCalStore *store);

/**
 * The set's fingerprint: CRC-16/CCITT-FALSE of its flags byte then its 38 floats as
 * float32 little-endian (the record's offsets 4..156, LABAN_CALIBRATION_FLOATS'
 * order). The board reports it after an upload and with its CAL line, so that a host
 * checks what the board holds bit for bit (Python: binascii.crc_hqx(data, 0xFFFF)).
 */
uint16_t LabanCalStoreFingerprint(const LabanCalibrationSet *set);

/** One byte into a CRC-16/CCITT-FALSE (start from 0xFFFF; "123456789" gives 0x29B1). */
uint16_t LabanCalStoreCrc16(uint16_t crc, uint8_t byte);

#ifdef __cplusplus
}
#endif

#endif
