/**
 * @file LabanBoardHmc5883l.c
 * @brief The HMC5883L on the simulated bus (Honeywell HMC5883L datasheet, rev E), and
 *        the look-alike with the same map whose status never shows RDY.
 *
 * What is modelled:
 *  - registers: CRA (0, default 0x10), CRB (1, 0x20: gain 1090 LSB/G), MODE (2, 0x01:
 *    single measurement), data X Z Y MSB first (3..8), status (9: LOCK bit 1, RDY bit 0),
 *    identification 'H' '4' '3' (10..12); other addresses read 0 and ignore writes;
 *  - the register pointer: set by the first byte written; after each byte it moves to
 *    the next register, except that after register 8 it goes back to 3 (the datasheet:
 *    "the HMC5883L will automatically re-point back to register 3 for the next 0x3D
 *    query") and after register 12 (or any address above) to 0;
 *  - measurements: in continuous mode, each magnetometer record of the feed (the twin's
 *    75 Hz clock, at the instant its conversion ends) whose measurement began in
 *    continuous mode (6 ms before) enters the data registers; another output rate
 *    than 75 Hz (CRA DO) keeps one record per configured period (with a warning). In
 *    single mode (a write of MD = 01, and at power-on), one measurement ends 6 ms after
 *    the request (56 ms after power-on) and the mode register reads idle (MD = 11).
 *    The bytes are those of the gain in force when the measurement began;
 *  - LOCK: set when some but not all six data registers have been read, or the mode
 *    register is read; while set no new data enters; cleared when all six are read,
 *    or MODE or CRA are written. A measurement that comes while locked (or during a
 *    transaction) waits and enters when the lock goes;
 *  - RDY: set when new data enters; in continuous mode clear for the 250 µs before each
 *    new measurement enters; in single mode clear from the request until its data.
 * Not modelled: self-test bias fields (CRA MS bits), averaging (CRA MA bits), the
 * DRDY pin, high-speed I2C (MODE HS bit), the power-up time before it answers.
 */
#include <stdlib.h>
#include <string.h>

#include "LabanBoardDevice.h"
#include "LabanBoardLog.h"

#define REGISTERS 13u
#define CRA 0u
#define CRB 1u
#define MODE 2u
#define DATA 3u
#define DATA_LAST 8u
#define STATUS 9u
#define ID_C 12u

#define MODE_CONTINUOUS 0u
#define MODE_SINGLE 1u

#define STATUS_RDY 0x01u
#define STATUS_LOCK 0x02u

#define CONVERSION_S 0.006
#define POWER_UP_S 0.056
#define RDY_LOW_S 0.00025
#define FEED_RATE_HZ 75.0

struct LabanBoardHmc5883l {
    bool readyBit;
    const LabanBoardFeed *feed;
    uint32_t frequency;
    uint8_t reg[REGISTERS];
    LabanBoardRegisterAccess access;
    bool ready;
    bool locked;
    uint8_t readMask; /* bit n: register 3 + n read since new data entered */
    bool pending;
    uint8_t pendingData[LABAN_BOARD_MAG_DATA];
    uint64_t continuousSince;
    bool singlePending;
    uint64_t singleDue;
    uint8_t singleGain;
    size_t nextRecord; /* the first magnetometer record not yet considered */
    size_t cursor;
    bool anyPlaced;
    uint64_t lastPlaced;
    uint8_t crbBefore;
    uint64_t crbChangedAt;
    uint64_t measurements, samplesLost;
    bool warnedRate;
};

static uint64_t Cycles(const LabanBoardHmc5883l *hmc, const double seconds) {
    return (uint64_t)(seconds * hmc->frequency + 0.5);
}

static unsigned Mode(const LabanBoardHmc5883l *hmc) {
    return hmc->reg[MODE] & 0x03u;
}

static void Place(LabanBoardHmc5883l *hmc, const uint8_t data[LABAN_BOARD_MAG_DATA], const uint64_t cycle) {
    hmc->lastPlaced = cycle;
    hmc->anyPlaced = true;
    if (hmc->locked || hmc->access.busy) {
        if (hmc->pending) {
            hmc->samplesLost++;
        }
        memcpy(hmc->pendingData, data, LABAN_BOARD_MAG_DATA);
        hmc->pending = true;
        return;
    }
    memcpy(hmc->reg + DATA, data, LABAN_BOARD_MAG_DATA);
    hmc->ready = true;
    hmc->readMask = 0;
    hmc->measurements++;
}

static void PlacePending(LabanBoardHmc5883l *hmc) {
    if (hmc->pending && !hmc->locked && !hmc->access.busy) {
        hmc->pending = false;
        memcpy(hmc->reg + DATA, hmc->pendingData, LABAN_BOARD_MAG_DATA);
        hmc->ready = true;
        hmc->readMask = 0;
        hmc->measurements++;
    }
}

/* The gain (CRB GN) of a measurement that began at `start`. */
static unsigned GainAt(const LabanBoardHmc5883l *hmc, const uint64_t start) {
    const uint8_t crb = hmc->crbChangedAt > start ? hmc->crbBefore : hmc->reg[CRB];
    return crb >> 5;
}

/* The configured output period in cycles, and whether it is the feed's 75 Hz. */
static uint64_t OutputPeriod(LabanBoardHmc5883l *hmc) {
    static const double rates[8] = {0.75, 1.5, 3.0, 7.5, 15.0, 30.0, 75.0, 75.0};
    const unsigned rate = (hmc->reg[CRA] >> 2) & 0x07u;
    if (rate != 6u && !hmc->warnedRate) {
        hmc->warnedRate = true;
        LabanBoardWarn("the firmware set the HMC5883L's output rate to %g Hz (CRA 0x%02x) and the feed's magnetometer "
                       "runs at 75 Hz: one feed sample is kept per configured period", rates[rate], hmc->reg[CRA]);
    }
    return Cycles(hmc, 1.0 / rates[rate]);
}

static void Advance(LabanBoardHmc5883l *hmc, const uint64_t cycle) {
    if (hmc->singlePending && hmc->singleDue <= cycle) {
        hmc->singlePending = false;
        if (hmc->feed != NULL) {
            const size_t i = LabanBoardFeedMagAt(hmc->feed, hmc->singleDue, &hmc->cursor);
            if (i != LABAN_BOARD_FEED_NONE) {
                Place(hmc, hmc->feed->mag[i].hmc[hmc->singleGain], hmc->singleDue);
            } else {
                Place(hmc, hmc->reg + DATA, hmc->singleDue);
            }
        } else {
            Place(hmc, hmc->reg + DATA, hmc->singleDue);
        }
        hmc->reg[MODE] |= 0x03u; /* idle */
    }
    if (hmc->feed == NULL) {
        return;
    }
    const uint64_t conversion = Cycles(hmc, CONVERSION_S);
    while (hmc->nextRecord < hmc->feed->magCount && hmc->feed->mag[hmc->nextRecord].cycle <= cycle) {
        const LabanBoardMagRecord *record = &hmc->feed->mag[hmc->nextRecord++];
        if (Mode(hmc) != MODE_CONTINUOUS || record->cycle < hmc->continuousSince + conversion) {
            continue;
        }
        const uint64_t period = OutputPeriod(hmc);
        const uint64_t halfFeedPeriod = Cycles(hmc, 0.5 / FEED_RATE_HZ);
        if (hmc->anyPlaced && record->cycle - hmc->lastPlaced + halfFeedPeriod < period) {
            continue;
        }
        Place(hmc, record->hmc[GainAt(hmc, record->cycle - conversion)], record->cycle);
    }
}

static bool ReadyNow(const LabanBoardHmc5883l *hmc, const uint64_t cycle) {
    if (!hmc->readyBit || !hmc->ready) {
        return false;
    }
    if (Mode(hmc) == MODE_CONTINUOUS && hmc->feed != NULL && hmc->nextRecord < hmc->feed->magCount) {
        const uint64_t next = hmc->feed->mag[hmc->nextRecord].cycle;
        if (cycle + Cycles(hmc, RDY_LOW_S) >= next) {
            return false;
        }
    }
    return true;
}

static void PowerOn(void *chip, const uint64_t cycle) {
    LabanBoardHmc5883l *hmc = chip;
    static const uint8_t defaults[REGISTERS] = {0x10, 0x20, 0x01, 0, 0, 0, 0, 0, 0, 0, 'H', '4', '3'};
    memcpy(hmc->reg, defaults, sizeof defaults);
    memset(&hmc->access, 0, sizeof hmc->access);
    hmc->ready = false;
    hmc->locked = false;
    hmc->readMask = 0;
    hmc->pending = false;
    hmc->continuousSince = cycle;
    hmc->singlePending = true; /* the default single mode measures once at power-up */
    hmc->singleDue = cycle + Cycles(hmc, POWER_UP_S);
    hmc->singleGain = hmc->reg[CRB] >> 5;
    hmc->anyPlaced = false;
    hmc->crbBefore = hmc->reg[CRB];
    hmc->crbChangedAt = 0;
    hmc->nextRecord = 0;
    if (hmc->feed != NULL) {
        const size_t i = LabanBoardFeedMagAt(hmc->feed, cycle, &hmc->cursor);
        hmc->nextRecord = i == LABAN_BOARD_FEED_NONE ? 0 : i + 1u;
    }
}

LabanBoardHmc5883l *LabanBoardHmc5883lCreate(const bool readyBit, const LabanBoardFeed *feed,
                                             const uint32_t frequency) {
    LabanBoardHmc5883l *hmc = calloc(1, sizeof *hmc);
    if (hmc == NULL) {
        return NULL;
    }
    hmc->readyBit = readyBit;
    hmc->feed = feed;
    hmc->frequency = frequency;
    PowerOn(hmc, 0);
    return hmc;
}

static uint8_t NextPointer(const uint8_t pointer) {
    if (pointer == DATA_LAST) {
        return DATA;
    }
    return pointer >= ID_C ? 0u : (uint8_t)(pointer + 1u);
}

static void Begin(void *chip, const bool read, const uint64_t cycle) {
    LabanBoardHmc5883l *hmc = chip;
    Advance(hmc, cycle);
    hmc->access.busy = true;
    hmc->access.expectPointer = !read;
}

static bool Write(void *chip, const uint8_t value, const uint64_t cycle) {
    LabanBoardHmc5883l *hmc = chip;
    Advance(hmc, cycle);
    if (hmc->access.expectPointer) {
        hmc->access.pointer = value;
        hmc->access.expectPointer = false;
        return true;
    }
    const uint8_t address = hmc->access.pointer;
    if (address == CRA) {
        hmc->reg[CRA] = value & 0x7Fu;
        hmc->locked = false;
    } else if (address == CRB) {
        hmc->crbBefore = hmc->reg[CRB];
        hmc->crbChangedAt = cycle;
        hmc->reg[CRB] = value & 0xE0u;
    } else if (address == MODE) {
        hmc->reg[MODE] = value & 0x83u;
        hmc->locked = false;
        hmc->singlePending = false;
        if (Mode(hmc) == MODE_CONTINUOUS) {
            hmc->continuousSince = cycle;
            hmc->anyPlaced = false;
        } else if (Mode(hmc) == MODE_SINGLE) {
            hmc->singlePending = true;
            hmc->singleDue = cycle + Cycles(hmc, CONVERSION_S);
            hmc->singleGain = hmc->reg[CRB] >> 5;
            hmc->ready = false;
        }
    }
    hmc->access.pointer = NextPointer(address);
    return true;
}

static uint8_t Read(void *chip, const uint64_t cycle) {
    LabanBoardHmc5883l *hmc = chip;
    Advance(hmc, cycle);
    const uint8_t address = hmc->access.pointer;
    uint8_t value = 0;
    if (address >= DATA && address <= DATA_LAST) {
        value = hmc->reg[address];
        hmc->readMask |= (uint8_t)(1u << (address - DATA));
        if (hmc->readMask == 0x3Fu) {
            hmc->readMask = 0;
            hmc->locked = false;
        } else {
            hmc->locked = true;
        }
    } else if (address == STATUS) {
        value = (uint8_t)((ReadyNow(hmc, cycle) ? STATUS_RDY : 0u) | (hmc->locked ? STATUS_LOCK : 0u));
    } else if (address < REGISTERS) {
        value = hmc->reg[address];
        if (address == MODE) {
            hmc->locked = true;
        }
    }
    hmc->access.pointer = NextPointer(address);
    return value;
}

static void Idle(void *chip, const uint64_t cycle) {
    LabanBoardHmc5883l *hmc = chip;
    Advance(hmc, cycle);
    hmc->access.busy = false;
    PlacePending(hmc);
}

static void Summary(const void *chip, FILE *out) {
    const LabanBoardHmc5883l *hmc = chip;
    fprintf(out, "\"measurements\": %llu, \"samples_lost\": %llu", (unsigned long long)hmc->measurements,
            (unsigned long long)hmc->samplesLost);
}

const LabanBoardChipOps LabanBoardHmc5883lOps = {Begin, Write, Read, Idle, PowerOn, Summary};
