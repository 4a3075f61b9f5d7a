/**
 * @file LabanBoardEeprom.c
 * @brief The EEPROM, modelled in place of simavr 1.6's avr_eeprom.
 *
 * simavr 1.6 writes a byte the moment EEPE is set and clears EEPE at once: a write
 * costs no time and eeprom_busy_wait() never waits (measured: 4 cycles). Its content
 * does survive avr_reset. The firmware polls EEPE (avr-libc's eeprom_write_byte does,
 * before every byte), so the harness takes the EEPROM registers over (the write
 * handler of EECR and a read handler that gives EEPE's state) and follows the
 * ATmega328P datasheet (section 8.4, "EEPROM Data Memory"):
 *  - EEPE starts a write only within 4 cycles of setting EEMPE, and only when no write
 *    is in progress; EEPM selects erase-and-write (3.4 ms), erase only or write only
 *    (1.8 ms each; write only can only clear bits). EEPE reads 1 until the write is
 *    done; EERE and EEPM are ignored meanwhile.
 *  - The byte is stored when the write starts: a reset during a write lets it finish,
 *    as the datasheet says ("the write operation will be completed provided that the
 *    power supply voltage is sufficient"); a power loss (LabanBoardEepromTripAfter with
 *    powerLoss) leaves it erased.
 *  - EE_READY (EERIE) is raised when a write ends and when EERIE is set with no write
 *    in progress (the datasheet's level interrupt, at its edges).
 * The ELF's .eeprom section is not loaded (a sketch upload does not write the EEPROM).
 */
#include "LabanBoardEeprom.h"

#include <errno.h>
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>

#include <avr_eeprom.h>
#include <sim_interrupts.h>
#include <sim_io.h>

#include "LabanBoardLog.h"

#define EECR 0x3Fu
#define EEDR 0x40u
#define EEARL 0x41u
#define EEARH 0x42u

#define EERE 0x01u
#define EEPE 0x02u
#define EEMPE 0x04u
#define EERIE 0x08u
#define EEPM 0x30u

#define ATOMIC_S 0.0034
#define SPLIT_S 0.0018

struct LabanBoardEeprom {
    avr_t *avr;
    avr_int_vector_t *ready;
    const char *path;
    uint8_t memory[LABAN_BOARD_EEPROM_BYTES];
    uint64_t masterUntil; /* EEMPE is set until this cycle */
    uint64_t busyUntil;   /* a write is in progress until this cycle */
    uint64_t writes, ignored, reads;
    uint64_t tripAfter;
    bool tripPowerLoss;
    LabanBoardEepromTrip trip;
    void *tripContext;
};

static uint64_t Now(const LabanBoardEeprom *e) {
    return (uint64_t)e->avr->cycle;
}

static uint16_t Address(const LabanBoardEeprom *e) {
    const uint8_t *data = e->avr->data;
    return (uint16_t)(((unsigned)data[EEARH] << 8 | data[EEARL]) & (LABAN_BOARD_EEPROM_BYTES - 1u));
}

static avr_cycle_count_t OnWriteDone(avr_t *avr, avr_cycle_count_t when, void *parameter) {
    (void)when;
    LabanBoardEeprom *e = parameter;
    if ((avr->data[EECR] & EERIE) != 0) {
        avr_raise_interrupt(avr, e->ready);
    }
    return 0;
}

static uint8_t OnControlRead(avr_t *avr, avr_io_addr_t address, void *parameter) {
    LabanBoardEeprom *e = parameter;
    const uint64_t now = Now(e);
    uint8_t value = (uint8_t)(avr->data[address] & (EERIE | EEPM));
    if (now <= e->masterUntil) {
        value |= EEMPE;
    }
    if (now < e->busyUntil) {
        value |= EEPE;
    }
    avr->data[address] = value;
    return value;
}

static void StartWrite(LabanBoardEeprom *e, const uint8_t mode) {
    const uint64_t now = Now(e);
    const uint16_t address = Address(e);
    const uint8_t value = e->avr->data[EEDR];
    double seconds = ATOMIC_S;
    e->writes++;
    const bool powerLoss = e->trip != NULL && e->tripPowerLoss && e->writes == e->tripAfter;
    switch (mode) {
    case 0x00u:
        e->memory[address] = powerLoss ? 0xFFu : value;
        break;
    case 0x10u:
        e->memory[address] = 0xFFu;
        seconds = SPLIT_S;
        break;
    case 0x20u:
        if (!powerLoss) {
            e->memory[address] &= value;
        }
        seconds = SPLIT_S;
        break;
    default:
        LabanBoardWarn("the firmware started an EEPROM write with the reserved EEPM = 3: nothing written");
        break;
    }
    e->busyUntil = now + (uint64_t)(seconds * e->avr->frequency + 0.5);
    e->masterUntil = 0;
    avr_cycle_timer_register(e->avr, e->busyUntil - now, OnWriteDone, e);
    if (e->trip != NULL && e->writes == e->tripAfter) {
        e->trip(e->tripContext, e->tripPowerLoss);
    }
}

static void OnControlWrite(avr_t *avr, avr_io_addr_t address, uint8_t value, void *parameter) {
    LabanBoardEeprom *e = parameter;
    const uint64_t now = Now(e);
    const bool busy = now < e->busyUntil;
    const bool master = now <= e->masterUntil;
    const uint8_t before = avr->data[address];
    uint8_t stored = (uint8_t)(value & EERIE);
    stored |= busy ? (uint8_t)(before & EEPM) : (uint8_t)(value & EEPM);
    avr->data[address] = stored;
    if ((value & EEPE) != 0) {
        if (busy) {
            e->ignored++;
        } else if (master) {
            StartWrite(e, stored & EEPM);
        }
    } else if ((value & EEMPE) != 0) {
        e->masterUntil = now + 4u;
    }
    if ((value & EERE) != 0 && !busy) {
        avr->data[EEDR] = e->memory[Address(e)];
        e->reads++;
    }
    if ((stored & EERIE) != 0 && (before & EERIE) == 0 && Now(e) >= e->busyUntil) {
        avr_raise_interrupt(avr, e->ready);
    }
}

LabanBoardEeprom *LabanBoardEepromAttach(avr_t *avr, const char *path) {
    avr_eeprom_t *port = NULL;
    for (avr_io_t *io = avr->io_port; io != NULL; io = io->next) {
        if (io->kind != NULL && strcmp(io->kind, "eeprom") == 0) {
            port = (avr_eeprom_t *)io;
        }
    }
    if (port == NULL) {
        LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "simavr's %s core has no EEPROM: laban-board needs an ATmega328P",
                       avr->mmcu);
    }
    LabanBoardEeprom *e = calloc(1, sizeof *e);
    if (e == NULL) {
        LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "no memory for the EEPROM");
    }
    e->avr = avr;
    e->ready = &port->ready;
    e->path = path;
    memset(e->memory, 0xFF, sizeof e->memory);
    if (path != NULL) {
        FILE *file = fopen(path, "rb");
        if (file != NULL) {
            const size_t got = fread(e->memory, 1, sizeof e->memory, file);
            const int extra = fgetc(file);
            fclose(file);
            if (got != sizeof e->memory || extra != EOF) {
                LabanBoardFail(LABAN_BOARD_EXIT_USAGE,
                               "the EEPROM file %s is not %u bytes: give a file laban-board wrote, or a new path",
                               path, LABAN_BOARD_EEPROM_BYTES);
            }
        } else if (errno != ENOENT) {
            LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "cannot read the EEPROM file %s: %s", path, strerror(errno));
        }
    }
    const unsigned index = AVR_DATA_TO_IO(EECR);
    avr->io[index].w.c = OnControlWrite;
    avr->io[index].w.param = e;
    avr->io[index].r.c = OnControlRead;
    avr->io[index].r.param = e;
    return e;
}

void LabanBoardEepromTripAfter(LabanBoardEeprom *e, const uint64_t writes, const bool powerLoss,
                               LabanBoardEepromTrip trip, void *context) {
    e->tripAfter = writes;
    e->tripPowerLoss = powerLoss;
    e->trip = trip;
    e->tripContext = context;
}

bool LabanBoardEepromSave(const LabanBoardEeprom *e, char *error, const size_t errorSize) {
    if (e->path == NULL) {
        return true;
    }
    char temporary[4096];
    snprintf(temporary, sizeof temporary, "%s.tmp", e->path);
    FILE *file = fopen(temporary, "wb");
    bool written = file != NULL && fwrite(e->memory, 1, sizeof e->memory, file) == sizeof e->memory;
    if (file != NULL) {
        written = fclose(file) == 0 && written;
    }
    if (!written || rename(temporary, e->path) != 0) {
        snprintf(error, errorSize, "cannot write the EEPROM file %s: %s", e->path, strerror(errno));
        remove(temporary);
        return false;
    }
    return true;
}

uint64_t LabanBoardEepromWrites(const LabanBoardEeprom *e) {
    return e->writes;
}

const uint8_t *LabanBoardEepromData(const LabanBoardEeprom *e) {
    return e->memory;
}

void LabanBoardEepromSummary(const LabanBoardEeprom *e, FILE *out) {
    fprintf(out, "\"eeprom\": {\"writes\": %" PRIu64 ", \"reads\": %" PRIu64 ", \"writes_refused_busy\": %" PRIu64
                 ", \"file\": ",
            e->writes, e->reads, e->ignored);
    if (e->path != NULL) {
        LabanBoardJsonString(out, e->path);
    } else {
        fputs("null", out);
    }
    fputc('}', out);
}
