/**
 * @file LabanBoardQmc5883l.c
 * @brief The QMC5883L on the simulated bus (QST QMC5883L datasheet rev C), and the
 *        QMC5883P look-alike at 0x2C, modelled only as far as it is found and named.
 *
 * QMC5883L, what is modelled:
 *  - registers: data X Y Z LSB first (0..5), status (6: DRDY bit 0, OVL bit 1, DOR
 *    bit 2), temperature LSB first (7, 8), control 1 (9: OSR, RNG, ODR, MODE), control
 *    2 (0x0A: SOFT_RST bit 7, ROL_PNT bit 6, INT_ENB bit 0), SET/RESET period (0x0B),
 *    chip ID (0x0D) = 0xFF; every register 0 after power-on and after SOFT_RST;
 *  - the register pointer: set by the first byte written, incremented after each byte;
 *    with ROL_PNT it goes from 6 back to 0 (data and status in one burst);
 *  - measurements: in continuous mode (MODE = 01) one per output period (ODR 10, 50,
 *    100 or 200 Hz) from the mode write; each takes the feed's latest magnetometer
 *    record (the twin's 75 Hz samples, so a faster ODR repeats values), in counts of
 *    the range the firmware set (±2 G: 12000 LSB/G, ±8 G: 3000 LSB/G, converted by the
 *    feed writer), with its OVL flag and temperature; DRDY is set; a measurement that
 *    replaces data never read sets DOR; reading any data register clears DRDY and DOR
 *    when the transaction ends (a burst of data then status reads the status of the
 *    data it read). No data enters during a transaction (it waits for the STOP).
 * Not modelled: over-sampling (OSR) and its noise, the interrupt pin.
 */
#include <stdlib.h>
#include <string.h>

#include "LabanBoardDevice.h"
#include "LabanBoardLog.h"

#define REGISTERS 0x0Eu
#define STATUS 0x06u
#define TEMP_L 0x07u
#define TEMP_H 0x08u
#define CONTROL_1 0x09u
#define CONTROL_2 0x0Au
#define SET_RESET 0x0Bu
#define CHIP_ID 0x0Du

#define STATUS_DRDY 0x01u
#define STATUS_OVL 0x02u
#define STATUS_DOR 0x04u
#define CONTROL_2_SOFT_RST 0x80u
#define CONTROL_2_ROL_PNT 0x40u
#define CONTROL_2_INT_ENB 0x01u

struct LabanBoardQmc5883l {
    const LabanBoardFeed *feed;
    uint32_t frequency;
    uint8_t reg[REGISTERS];
    LabanBoardRegisterAccess access;
    bool dataRead; /* a data register was read in this transaction */
    uint64_t nextTick;
    size_t cursor;
    bool pending;
    uint8_t pendingData[LABAN_BOARD_MAG_DATA];
    bool pendingOverflow;
    int16_t pendingTemperature;
    uint64_t measurements, skipped;
};

static bool Continuous(const LabanBoardQmc5883l *qmc) {
    return (qmc->reg[CONTROL_1] & 0x03u) == 0x01u;
}

static uint64_t Period(const LabanBoardQmc5883l *qmc) {
    static const unsigned rates[4] = {10u, 50u, 100u, 200u};
    return qmc->frequency / rates[(qmc->reg[CONTROL_1] >> 2) & 0x03u];
}

static void Enter(LabanBoardQmc5883l *qmc, const uint8_t data[LABAN_BOARD_MAG_DATA], const bool overflow,
                  const int16_t temperature) {
    uint8_t status = qmc->reg[STATUS];
    if ((status & STATUS_DRDY) != 0) {
        status |= STATUS_DOR;
        qmc->skipped++;
    }
    status |= STATUS_DRDY;
    status = overflow ? (uint8_t)(status | STATUS_OVL) : (uint8_t)(status & ~STATUS_OVL);
    qmc->reg[STATUS] = status;
    memcpy(qmc->reg, data, LABAN_BOARD_MAG_DATA);
    qmc->reg[TEMP_L] = (uint8_t)((uint16_t)temperature & 0xFFu);
    qmc->reg[TEMP_H] = (uint8_t)((uint16_t)temperature >> 8);
    qmc->measurements++;
}

static void Measure(LabanBoardQmc5883l *qmc, const uint64_t tick) {
    static const uint8_t zeros[LABAN_BOARD_MAG_DATA] = {0};
    const uint8_t *data = zeros;
    bool overflow = false;
    int16_t temperature = 0;
    const unsigned range = (qmc->reg[CONTROL_1] >> 4) & 0x01u; /* RNG 10, 11 are reserved: read as ±8 G */
    if (qmc->feed != NULL) {
        const size_t i = LabanBoardFeedMagAt(qmc->feed, tick, &qmc->cursor);
        if (i != LABAN_BOARD_FEED_NONE) {
            const LabanBoardMagRecord *record = &qmc->feed->mag[i];
            data = record->qmc[range];
            overflow = record->qmcOverflow[range] != 0;
            temperature = record->qmcTemperature;
        }
    }
    if (qmc->access.busy) {
        memcpy(qmc->pendingData, data, LABAN_BOARD_MAG_DATA);
        qmc->pendingOverflow = overflow;
        qmc->pendingTemperature = temperature;
        qmc->pending = true;
        return;
    }
    Enter(qmc, data, overflow, temperature);
}

static void Advance(LabanBoardQmc5883l *qmc, const uint64_t cycle) {
    if (!Continuous(qmc)) {
        return;
    }
    const uint64_t period = Period(qmc);
    while (qmc->nextTick <= cycle) {
        Measure(qmc, qmc->nextTick);
        qmc->nextTick += period;
    }
}

static void PowerOn(void *chip, const uint64_t cycle) {
    LabanBoardQmc5883l *qmc = chip;
    (void)cycle;
    memset(qmc->reg, 0, sizeof qmc->reg);
    qmc->reg[CHIP_ID] = 0xFFu;
    memset(&qmc->access, 0, sizeof qmc->access);
    qmc->dataRead = false;
    qmc->pending = false;
}

LabanBoardQmc5883l *LabanBoardQmc5883lCreate(const LabanBoardFeed *feed, const uint32_t frequency) {
    LabanBoardQmc5883l *qmc = calloc(1, sizeof *qmc);
    if (qmc == NULL) {
        return NULL;
    }
    qmc->feed = feed;
    qmc->frequency = frequency;
    PowerOn(qmc, 0);
    return qmc;
}

static uint8_t NextPointer(const LabanBoardQmc5883l *qmc, const uint8_t pointer) {
    if ((qmc->reg[CONTROL_2] & CONTROL_2_ROL_PNT) != 0 && pointer == STATUS) {
        return 0;
    }
    return (uint8_t)(pointer + 1u);
}

static void Begin(void *chip, const bool read, const uint64_t cycle) {
    LabanBoardQmc5883l *qmc = chip;
    Advance(qmc, cycle);
    qmc->access.busy = true;
    qmc->access.expectPointer = !read;
}

static bool Write(void *chip, const uint8_t value, const uint64_t cycle) {
    LabanBoardQmc5883l *qmc = chip;
    Advance(qmc, cycle);
    if (qmc->access.expectPointer) {
        qmc->access.pointer = value;
        qmc->access.expectPointer = false;
        return true;
    }
    const uint8_t address = qmc->access.pointer;
    if (address == CONTROL_1) {
        const bool wasContinuous = Continuous(qmc);
        const uint8_t before = qmc->reg[CONTROL_1];
        qmc->reg[CONTROL_1] = value;
        if (Continuous(qmc) && (!wasContinuous || ((before ^ value) & 0x0Cu) != 0)) {
            qmc->nextTick = cycle + Period(qmc);
        }
    } else if (address == CONTROL_2) {
        if ((value & CONTROL_2_SOFT_RST) != 0) {
            const LabanBoardRegisterAccess access = qmc->access;
            PowerOn(qmc, cycle);
            qmc->access = access;
        } else {
            qmc->reg[CONTROL_2] = value & (CONTROL_2_ROL_PNT | CONTROL_2_INT_ENB);
        }
    } else if (address == SET_RESET || address == 0x0Cu) {
        qmc->reg[address] = value;
    }
    qmc->access.pointer = NextPointer(qmc, address);
    return true;
}

static uint8_t Read(void *chip, const uint64_t cycle) {
    LabanBoardQmc5883l *qmc = chip;
    Advance(qmc, cycle);
    const uint8_t address = qmc->access.pointer;
    const uint8_t value = address < REGISTERS ? qmc->reg[address] : 0u;
    if (address < STATUS) {
        qmc->dataRead = true;
    }
    qmc->access.pointer = NextPointer(qmc, address);
    return value;
}

static void Idle(void *chip, const uint64_t cycle) {
    LabanBoardQmc5883l *qmc = chip;
    Advance(qmc, cycle);
    qmc->access.busy = false;
    if (qmc->dataRead) {
        qmc->dataRead = false;
        qmc->reg[STATUS] &= (uint8_t)~(STATUS_DRDY | STATUS_DOR);
    }
    if (qmc->pending) {
        qmc->pending = false;
        Enter(qmc, qmc->pendingData, qmc->pendingOverflow, qmc->pendingTemperature);
    }
}

static void Summary(const void *chip, FILE *out) {
    const LabanBoardQmc5883l *qmc = chip;
    fprintf(out, "\"measurements\": %llu, \"skipped\": %llu", (unsigned long long)qmc->measurements,
            (unsigned long long)qmc->skipped);
}

const LabanBoardChipOps LabanBoardQmc5883lOps = {Begin, Write, Read, Idle, PowerOn, Summary};

/* --- QMC5883P ---------------------------------------------------------------------- */

#define QMC5883P_REGISTERS 0x40u
#define QMC5883P_CHIP_ID 0x80u

struct LabanBoardQmc5883p {
    uint8_t reg[QMC5883P_REGISTERS];
    LabanBoardRegisterAccess access;
};

static void PowerOnP(void *chip, const uint64_t cycle) {
    LabanBoardQmc5883p *p = chip;
    (void)cycle;
    memset(p->reg, 0, sizeof p->reg);
    p->reg[0] = QMC5883P_CHIP_ID;
    memset(&p->access, 0, sizeof p->access);
}

LabanBoardQmc5883p *LabanBoardQmc5883pCreate(void) {
    LabanBoardQmc5883p *p = calloc(1, sizeof *p);
    if (p != NULL) {
        PowerOnP(p, 0);
    }
    return p;
}

static void BeginP(void *chip, const bool read, const uint64_t cycle) {
    LabanBoardQmc5883p *p = chip;
    (void)cycle;
    p->access.busy = true;
    p->access.expectPointer = !read;
}

static bool WriteP(void *chip, const uint8_t value, const uint64_t cycle) {
    LabanBoardQmc5883p *p = chip;
    (void)cycle;
    if (p->access.expectPointer) {
        p->access.pointer = value;
        p->access.expectPointer = false;
        return true;
    }
    const uint8_t address = p->access.pointer;
    if (address == 0x0Au || address == 0x0Bu) { /* control 1 and 2 */
        p->reg[address] = value;
    }
    p->access.pointer = (uint8_t)(address + 1u);
    return true;
}

static uint8_t ReadP(void *chip, const uint64_t cycle) {
    LabanBoardQmc5883p *p = chip;
    (void)cycle;
    const uint8_t address = p->access.pointer;
    p->access.pointer = (uint8_t)(address + 1u);
    return address < QMC5883P_REGISTERS ? p->reg[address] : 0u;
}

static void IdleP(void *chip, const uint64_t cycle) {
    LabanBoardQmc5883p *p = chip;
    (void)cycle;
    p->access.busy = false;
}

const LabanBoardChipOps LabanBoardQmc5883pOps = {BeginP, WriteP, ReadP, IdleP, PowerOnP, NULL};
