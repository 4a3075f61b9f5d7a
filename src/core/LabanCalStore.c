/**
 * @file LabanCalStore.c
 * @brief Two slots, the marker written last (layout and order in LabanCalStore.h).
 */
#include "LabanCalStore.h"
#include "LabanConfig.h"

#include <string.h>

#define JOB_NONE 0u
#define JOB_SAVE 1u
#define JOB_ERASE 2u

#define SLOT_NONE 0xFFu        /* no record in use */
#define SLOT_NOT_LOOKED 0xFEu  /* the slots not read yet */
#define BLANK 0xFFu            /* the marker of a slot without a record */

#define OFFSET_VERSION 1u
#define OFFSET_SEQUENCE 2u
#define OFFSET_FLAGS 4u
#define OFFSET_FLOATS 5u
#define OFFSET_CRC (LABAN_CALSTORE_SLOT_SIZE - 2u) /* 157 */

/* A slot holds a record from SLOT_RECORD on (Scan). */
typedef enum { SLOT_BLANK, SLOT_DAMAGED, SLOT_RECORD, SLOT_OTHER_FORMAT } SlotState;

uint16_t LabanCalStoreCrc16(uint16_t crc, const uint8_t byte) {
    crc ^= (uint16_t)((uint16_t)byte << 8);
    for (uint8_t bit = 0; bit < 8; bit++) {
        crc = (crc & 0x8000u) != 0 ? (uint16_t)((crc << 1) ^ 0x1021u) : (uint16_t)(crc << 1);
    }
    return crc;
}

uint16_t LabanCalStoreFingerprint(const LabanCalibrationSet *const set) {
    uint16_t crc = LabanCalStoreCrc16(0xFFFFu, set->flags);
    const uint8_t *const bytes = (const uint8_t *)set;
    for (uint8_t i = 0; i < 4u * LABAN_CALIBRATION_FLOATS; i++) {
        crc = LabanCalStoreCrc16(crc, bytes[i]);
    }
    return crc;
}

LABAN_NOINLINE static uint16_t SlotAddress(const LabanCalStore *const store, const uint8_t slot) {
    return (uint16_t)(store->base + (slot != 0 ? LABAN_CALSTORE_SLOT_SIZE : 0u));
}

/* A read when the EEPROM is ready (the AVR cannot read during a write). */
static uint8_t ReadByte(const LabanCalStore *const store, const uint16_t address) {
    while (!store->eeprom.ready(store->eeprom.context)) {
    }
    return store->eeprom.read(store->eeprom.context, address);
}

static uint16_t ReadWord(const LabanCalStore *const store, const uint16_t address) {
    return (uint16_t)(ReadByte(store, address) | (uint16_t)ReadByte(store, (uint16_t)(address + 1u)) << 8);
}

/* a is newer than b, modulo 2^16 (by less than half the circle). */
static bool Newer(const uint16_t a, const uint16_t b) { return (uint16_t)(a - b - 1u) < 0x7FFFu; }

static SlotState ReadSlot(const LabanCalStore *const store, const uint8_t slot, uint16_t *const sequence) {
    const uint16_t address = SlotAddress(store, slot);
    const uint8_t marker = ReadByte(store, address);
    if (marker != LABAN_CALSTORE_MARKER) {
        return marker == BLANK ? SLOT_BLANK : SLOT_DAMAGED;
    }
    uint16_t crc = 0xFFFFu;
    for (uint8_t offset = OFFSET_VERSION; offset < OFFSET_CRC; offset++) {
        crc = LabanCalStoreCrc16(crc, ReadByte(store, (uint16_t)(address + offset)));
    }
    if (crc != ReadWord(store, (uint16_t)(address + OFFSET_CRC))) {
        return SLOT_DAMAGED;
    }
    *sequence = ReadWord(store, (uint16_t)(address + OFFSET_SEQUENCE));
    return ReadByte(store, (uint16_t)(address + OFFSET_VERSION)) == LABAN_CALSTORE_FORMAT ? SLOT_RECORD
                                                                                          : SLOT_OTHER_FORMAT;
}

/* Finds the record in use (store->current, ->sequence) and says what it is. */
static LabanCalStoreReport Scan(LabanCalStore *const store) {
    LabanCalStoreReport report = {LABAN_CALSTORE_EMPTY, 0, 0};
    bool blank = true;   /* both slots blank */
    bool loaded = false; /* the newest record is of this format */
    store->current = SLOT_NONE;
    store->sequence = 0;
    for (uint8_t slot = 0; slot < 2; slot++) {
        uint16_t sequence = 0;
        const SlotState state = ReadSlot(store, slot, &sequence);
        blank = blank && state == SLOT_BLANK;
        /* a record (of this format or another) */
        if (state >= SLOT_RECORD && (store->current == SLOT_NONE || Newer(sequence, store->sequence))) {
            store->current = slot;
            store->sequence = sequence;
            loaded = state == SLOT_RECORD;
        }
    }
    if (store->current != SLOT_NONE) {
        report.status = loaded ? LABAN_CALSTORE_LOADED : LABAN_CALSTORE_VERSION_UNKNOWN;
        report.slot = store->current;
        report.sequence = store->sequence;
    } else if (!blank) {
        report.status = LABAN_CALSTORE_CORRUPT;
    }
    return report;
}

void LabanCalStoreInitialise(LabanCalStore *const store, const LabanEeprom *const eeprom, const uint16_t base) {
    memset(store, 0, sizeof *store);
    store->eeprom = *eeprom;
    store->base = base;
    store->current = SLOT_NOT_LOOKED;
    store->job = JOB_NONE;
}

LabanCalStoreReport LabanCalStoreLoad(LabanCalStore *const store, LabanCalibrationSet *const set) {
    store->job = JOB_NONE;
    LabanCalibrationSetDefaults(set);
    const LabanCalStoreReport report = Scan(store);
    if (report.status == LABAN_CALSTORE_LOADED) {
        /* the set's floats byte by byte, as they were saved (LABAN_CALIBRATION_FLOATS) */
        const uint16_t address = SlotAddress(store, report.slot);
        uint8_t *const bytes = (uint8_t *)set;
        for (uint8_t i = 0; i < 4u * LABAN_CALIBRATION_FLOATS; i++) {
            bytes[i] = ReadByte(store, (uint16_t)(address + OFFSET_FLOATS + i));
        }
        set->flags = ReadByte(store, (uint16_t)(address + OFFSET_FLAGS));
    }
    return report;
}

void LabanCalStoreBeginSave(LabanCalStore *const store, const LabanCalibrationSet *const set) {
    if (store->current == SLOT_NOT_LOOKED) {
        (void)Scan(store);
    }
    if (store->job != JOB_SAVE) { /* a new save: the other slot, the next number */
        store->target = store->current == 0 ? 1u : 0u;
        store->sequence = store->current == SLOT_NONE ? 0u : (uint16_t)(store->sequence + 1u);
    }
    store->source = set;
    store->job = JOB_SAVE;
    store->position = 0;
    store->crc = 0xFFFFu;
}

void LabanCalStoreBeginErase(LabanCalStore *const store) {
    if (store->current == SLOT_NOT_LOOKED) {
        (void)Scan(store);
    }
    if (store->job == JOB_SAVE) { /* the record in use is still the one before the save */
        store->sequence = (uint16_t)(store->sequence - 1u);
    }
    store->job = JOB_ERASE;
    store->position = 0;
}

bool LabanCalStoreIsBusy(const LabanCalStore *const store) { return store->job != JOB_NONE; }

/* Byte `offset` (1..158) of the record being saved; the CRC bytes from store->crc. */
static uint8_t RecordByte(const LabanCalStore *const store, const uint8_t offset) {
    switch (offset) {
    case OFFSET_VERSION:
        return LABAN_CALSTORE_FORMAT;
    case OFFSET_SEQUENCE:
        return (uint8_t)store->sequence;
    case OFFSET_SEQUENCE + 1u:
        return (uint8_t)(store->sequence >> 8);
    case OFFSET_FLAGS:
        return store->source->flags;
    case OFFSET_CRC:
        return (uint8_t)store->crc;
    case OFFSET_CRC + 1u:
        return (uint8_t)(store->crc >> 8);
    default:
        return ((const uint8_t *)store->source)[offset - OFFSET_FLOATS]; /* the set's floats as they are */
    }
}

/* Writes `value` at `address` unless it is there already; whether it wrote. */
static bool Update(const LabanEeprom *const eeprom, const uint16_t address, const uint8_t value) {
    if (eeprom->read(eeprom->context, address) == value) {
        return false;
    }
    eeprom->write(eeprom->context, address, value);
    return true;
}

bool LabanCalStoreStep(LabanCalStore *const store) {
    const LabanEeprom *const eeprom = &store->eeprom;
    if (store->job == JOB_NONE) {
        return true;
    }
    if (!eeprom->ready(eeprom->context)) {
        return false;
    }
    /* Saving, position 0: the marker cleared; 1..158: the record; 159: the marker set.
     * Erasing, position 0: the slot not in use, 1: the one in use, each marker blank.
     * One loop, one Update. */
    const bool erase = store->job == JOB_ERASE;
    const uint16_t slot = SlotAddress(store, store->target);
    while (store->position <= (erase ? 1u : LABAN_CALSTORE_SLOT_SIZE)) {
        const uint8_t position = store->position++;
        uint8_t value = LABAN_CALSTORE_MARKER;
        uint16_t address = slot;
        if (erase) {
            address = SlotAddress(store, (store->current == 0) == (position == 0) ? 1u : 0u);
            value = BLANK;
        } else if (position == 0) {
            if (eeprom->read(eeprom->context, slot) != LABAN_CALSTORE_MARKER) {
                continue; /* not a record already */
            }
            value = BLANK;
        } else if (position < LABAN_CALSTORE_SLOT_SIZE) {
            value = RecordByte(store, position);
            address = (uint16_t)(slot + position);
            if (position < OFFSET_CRC) {
                store->crc = LabanCalStoreCrc16(store->crc, value);
            }
        }
        if (Update(eeprom, address, value)) {
            return false;
        }
    }
    store->job = JOB_NONE;
    store->current = erase ? SLOT_NONE : store->target;
    return true;
}

void LabanCalStoreSave(LabanCalStore *const store, const LabanCalibrationSet *const set) {
    LabanCalStoreBeginSave(store, set);
    while (!LabanCalStoreStep(store)) {
    }
}

void LabanCalStoreErase(LabanCalStore *const store) {
    LabanCalStoreBeginErase(store);
    while (!LabanCalStoreStep(store)) {
    }
}
