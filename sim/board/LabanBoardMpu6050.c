/**
 * @file LabanBoardMpu6050.c
 * @brief The MPU6050 on the simulated bus, register by register (InvenSense
 *        RM-MPU-6000A-00 rev 4.2, the register map, and PS-MPU-6000A-00 rev 3.4).
 *
 * What is modelled:
 *  - reset values: every register 0 except PWR_MGMT_1 = 0x40 (asleep) and WHO_AM_I;
 *    DEVICE_RESET (PWR_MGMT_1 bit 7) sets them again and clears itself;
 *  - the register pointer: set by the first byte of a write, incremented after every
 *    byte read or written, except at FIFO_R_W (0x74), where it stays;
 *  - the sample clock: the internal rate (8 kHz with DLPF_CFG 0 or 7, else 1 kHz)
 *    divided by 1 + SMPLRT_DIV, counted in simulated time from power-on; at each tick,
 *    while awake (PWR_MGMT_1.SLEEP clear), the chip takes the feed's latest MPU6050
 *    burst at or before the tick (accelerometer, temperature, gyroscope: registers
 *    0x3B..0x48), sets INT_STATUS.DATA_RDY and, with USER_CTRL.FIFO_EN, pushes the
 *    registers that FIFO_EN (0x23) selects, in register order, into the 1024-byte FIFO;
 *  - the user-facing data registers take a new sample only while the serial interface
 *    is idle (between transactions), so a burst read is of one sampling instant;
 *  - FIFO: a full FIFO drops its oldest bytes for the new ones (the packets no longer
 *    start at the FIFO's head) and sets INT_STATUS.FIFO_OFLOW; FIFO_COUNT_H/L are
 *    loaded when FIFO_COUNT_H is read; FIFO_R_W pops a byte per read and, when empty,
 *    returns the last byte popped; USER_CTRL.FIFO_RESET empties it and clears itself;
 *  - INT_STATUS clears when read (on any read with INT_PIN_CFG.INT_RD_CLEAR); its bits
 *    are set whatever INT_ENABLE says (the register map does not tie them to it);
 *  - INT_PIN_CFG.I2C_BYPASS_EN with USER_CTRL.I2C_MST_EN clear joins the auxiliary bus
 *    to the main one (LabanBoardMpu6050BypassOpen).
 * Not modelled: the I2C master (EXT_SENS_DATA stays 0), the DMP, self-test responses,
 * low-power cycle mode and standby axes (a warning says so), the INT pin, the start-up
 * time of the gyroscope after waking.
 */
#include <stdlib.h>
#include <string.h>

#include "LabanBoardDevice.h"
#include "LabanBoardLog.h"

#define REGISTERS 128u
#define FIFO_SIZE 1024u

#define SMPLRT_DIV 0x19u
#define CONFIG 0x1Au
#define GYRO_CONFIG 0x1Bu
#define ACCEL_CONFIG 0x1Cu
#define FIFO_EN 0x23u
#define INT_PIN_CFG 0x37u
#define INT_ENABLE 0x38u
#define INT_STATUS 0x3Au
#define ACCEL_XOUT_H 0x3Bu
#define EXT_SENS_DATA_23 0x60u
#define SIGNAL_PATH_RESET 0x68u
#define USER_CTRL 0x6Au
#define PWR_MGMT_1 0x6Bu
#define PWR_MGMT_2 0x6Cu
#define FIFO_COUNT_H 0x72u
#define FIFO_COUNT_L 0x73u
#define FIFO_R_W 0x74u
#define WHO_AM_I 0x75u

#define INT_DATA_RDY 0x01u
#define INT_FIFO_OFLOW 0x10u
#define PIN_BYPASS_EN 0x02u
#define PIN_INT_RD_CLEAR 0x10u
#define USER_FIFO_EN 0x40u
#define USER_I2C_MST_EN 0x20u
#define USER_FIFO_RESET 0x04u
#define USER_SELF_CLEARING 0x07u /* FIFO_RESET, I2C_MST_RESET, SIG_COND_RESET */
#define USER_SIG_COND_RESET 0x01u
#define PWR_DEVICE_RESET 0x80u
#define PWR_SLEEP 0x40u
#define PWR_CYCLE 0x20u

#define NEVER UINT64_MAX
/** A setting that differs from the feed's is only reported once it has lasted this long
 *  (the firmware wakes the chip before it has written every register). */
#define MISMATCH_GRACE_S 0.1

struct LabanBoardMpu6050 {
    uint8_t whoAmI;
    const LabanBoardFeed *feed;
    uint32_t frequency;
    uint8_t reg[REGISTERS];
    LabanBoardRegisterAccess access;
    uint8_t sample[LABAN_BOARD_MPU_BURST]; /* the latest sample (the internal registers) */
    bool samplePending;                    /* not yet copied to the user-facing registers */
    uint8_t fifo[FIFO_SIZE];
    unsigned fifoHead;  /* index of the oldest byte */
    unsigned fifoCount;
    uint8_t fifoLast;   /* the last byte popped */
    uint16_t countLatch;
    uint64_t period;    /* cycles between samples */
    uint64_t nextTick;
    size_t cursor;
    uint64_t samples, fifoOverflows, fifoBytesDropped;
    uint64_t rateMismatchSince, configMismatchSince; /* NEVER while they agree */
    bool warnedRate, warnedConfig, warnedPower;
};

static uint64_t Period(const LabanBoardMpu6050 *mpu) {
    const unsigned dlpf = mpu->reg[CONFIG] & 0x07u;
    const uint64_t internal = (dlpf == 0u || dlpf == 7u) ? 8000u : 1000u;
    return (uint64_t)mpu->frequency * (1u + mpu->reg[SMPLRT_DIV]) / internal;
}

static uint64_t TickAfter(const uint64_t period, const uint64_t cycle) {
    return (cycle / period + 1u) * period;
}

static void Defaults(LabanBoardMpu6050 *mpu) {
    memset(mpu->reg, 0, sizeof mpu->reg);
    mpu->reg[PWR_MGMT_1] = PWR_SLEEP;
    mpu->reg[WHO_AM_I] = mpu->whoAmI;
    memset(mpu->sample, 0, sizeof mpu->sample);
    mpu->samplePending = false;
    mpu->fifoHead = 0;
    mpu->fifoCount = 0;
    mpu->fifoLast = 0;
    mpu->countLatch = 0;
    mpu->period = Period(mpu);
}

static void FifoPush(LabanBoardMpu6050 *mpu, const uint8_t value, bool *overflowed) {
    if (mpu->fifoCount == FIFO_SIZE) {
        mpu->fifoHead = (mpu->fifoHead + 1u) % FIFO_SIZE;
        mpu->fifoCount--;
        mpu->fifoBytesDropped++;
        *overflowed = true;
    }
    mpu->fifo[(mpu->fifoHead + mpu->fifoCount) % FIFO_SIZE] = value;
    mpu->fifoCount++;
}

static uint8_t FifoPop(LabanBoardMpu6050 *mpu) {
    if (mpu->fifoCount > 0) {
        mpu->fifoLast = mpu->fifo[mpu->fifoHead];
        mpu->fifoHead = (mpu->fifoHead + 1u) % FIFO_SIZE;
        mpu->fifoCount--;
    }
    return mpu->fifoLast;
}

static bool FifoOn(const LabanBoardMpu6050 *mpu) {
    return (mpu->reg[USER_CTRL] & USER_FIFO_EN) != 0 && (mpu->reg[FIFO_EN] & 0xF8u) != 0;
}

/* Whether a difference that began at `*since` (NEVER: none) has lasted long enough to
 * report, at `tick`. */
static bool Lasting(uint64_t *since, const bool differs, const uint64_t tick, const uint64_t grace) {
    if (!differs) {
        *since = NEVER;
        return false;
    }
    if (*since == NEVER) {
        *since = tick;
    }
    return tick - *since >= grace;
}

static void CheckAgainstFeed(LabanBoardMpu6050 *mpu, const uint64_t tick) {
    const LabanBoardFeed *feed = mpu->feed;
    if (feed == NULL || feed->mpuCount == 0) {
        return;
    }
    const uint64_t grace = (uint64_t)(MISMATCH_GRACE_S * mpu->frequency);
    const bool rateDiffers = feed->mpuPeriod != 0 && mpu->period != feed->mpuPeriod;
    if (Lasting(&mpu->rateMismatchSince, rateDiffers, tick, grace) && !mpu->warnedRate) {
        mpu->warnedRate = true;
        LabanBoardWarn("the firmware samples the MPU6050 every %.4g ms (SMPLRT_DIV %u, DLPF_CFG %u) and the feed every "
                       "%.4g ms: each sample is the feed's latest at its tick; generate the twin at the firmware's rate",
                       (double)mpu->period * 1e3 / mpu->frequency, mpu->reg[SMPLRT_DIV], mpu->reg[CONFIG] & 0x07u,
                       (double)feed->mpuPeriod * 1e3 / mpu->frequency);
    }
    const bool configDiffers = (mpu->reg[CONFIG] & 0x07u) != (feed->mpuConfig & 0x07u) ||
                               (mpu->reg[GYRO_CONFIG] & 0x18u) != (feed->mpuGyroConfig & 0x18u) ||
                               (mpu->reg[ACCEL_CONFIG] & 0x18u) != (feed->mpuAccelConfig & 0x18u);
    if (Lasting(&mpu->configMismatchSince, configDiffers, tick, grace) && !mpu->warnedConfig) {
        mpu->warnedConfig = true;
        LabanBoardWarn("the firmware set the MPU6050 to CONFIG 0x%02x, GYRO_CONFIG 0x%02x, ACCEL_CONFIG 0x%02x and the "
                       "feed was made for 0x%02x, 0x%02x, 0x%02x: its bytes are of the feed's ranges and filter",
                       mpu->reg[CONFIG], mpu->reg[GYRO_CONFIG], mpu->reg[ACCEL_CONFIG], feed->mpuConfig,
                       feed->mpuGyroConfig, feed->mpuAccelConfig);
    }
}

/* One sample at `tick`: the internal registers, the user-facing ones when the bus is
 * idle, the FIFO, DATA_RDY. */
static void Tick(LabanBoardMpu6050 *mpu, const uint64_t tick, const bool fifo) {
    if (mpu->feed != NULL) {
        const size_t i = LabanBoardFeedMpuAt(mpu->feed, tick, &mpu->cursor);
        if (i != LABAN_BOARD_FEED_NONE) {
            memcpy(mpu->sample, mpu->feed->mpu[i].burst, sizeof mpu->sample);
        }
        CheckAgainstFeed(mpu, tick);
    }
    if (mpu->access.busy) {
        mpu->samplePending = true;
    } else {
        memcpy(mpu->reg + ACCEL_XOUT_H, mpu->sample, sizeof mpu->sample);
    }
    if (fifo) {
        static const struct {
            uint8_t flag, offset, length;
        } parts[] = {{0x08u, 0, 6}, {0x80u, 6, 2}, {0x40u, 8, 2}, {0x20u, 10, 2}, {0x10u, 12, 2}};
        bool overflowed = false;
        for (size_t p = 0; p < sizeof parts / sizeof parts[0]; ++p) {
            if ((mpu->reg[FIFO_EN] & parts[p].flag) != 0) {
                for (unsigned b = 0; b < parts[p].length; ++b) {
                    FifoPush(mpu, mpu->sample[parts[p].offset + b], &overflowed);
                }
            }
        }
        if (overflowed) {
            mpu->fifoOverflows++;
            mpu->reg[INT_STATUS] |= INT_FIFO_OFLOW;
        }
    }
    mpu->reg[INT_STATUS] |= INT_DATA_RDY;
    mpu->samples++;
}

/* Brings the chip's clock up to `cycle`. Without the FIFO only the last tick matters. */
static void Advance(LabanBoardMpu6050 *mpu, const uint64_t cycle) {
    if (mpu->nextTick > cycle) {
        return;
    }
    if ((mpu->reg[PWR_MGMT_1] & PWR_SLEEP) != 0) {
        mpu->nextTick = TickAfter(mpu->period, cycle);
        return;
    }
    const bool fifo = FifoOn(mpu);
    if (!fifo) {
        const uint64_t last = (cycle / mpu->period) * mpu->period;
        mpu->samples += (last - mpu->nextTick) / mpu->period;
        if (mpu->feed != NULL) {
            CheckAgainstFeed(mpu, mpu->nextTick); /* the settings have not changed since that tick */
        }
        Tick(mpu, last, false);
        mpu->nextTick = last + mpu->period;
        return;
    }
    while (mpu->nextTick <= cycle) {
        Tick(mpu, mpu->nextTick, true);
        mpu->nextTick += mpu->period;
    }
}

LabanBoardMpu6050 *LabanBoardMpu6050Create(const uint8_t whoAmI, const LabanBoardFeed *feed, const uint32_t frequency) {
    LabanBoardMpu6050 *mpu = calloc(1, sizeof *mpu);
    if (mpu == NULL) {
        return NULL;
    }
    mpu->whoAmI = whoAmI;
    mpu->feed = feed;
    mpu->frequency = frequency;
    mpu->rateMismatchSince = NEVER;
    mpu->configMismatchSince = NEVER;
    Defaults(mpu);
    mpu->nextTick = 0; /* the first sample is at power-on */
    return mpu;
}

bool LabanBoardMpu6050BypassOpen(const void *chip) {
    const LabanBoardMpu6050 *mpu = chip;
    return (mpu->reg[INT_PIN_CFG] & PIN_BYPASS_EN) != 0 && (mpu->reg[USER_CTRL] & USER_I2C_MST_EN) == 0;
}

static void Begin(void *chip, const bool read, const uint64_t cycle) {
    LabanBoardMpu6050 *mpu = chip;
    Advance(mpu, cycle);
    mpu->access.busy = true;
    mpu->access.expectPointer = !read;
}

static void WriteRegister(LabanBoardMpu6050 *mpu, const uint8_t address, const uint8_t value, const uint64_t cycle) {
    if ((address >= INT_STATUS && address <= EXT_SENS_DATA_23) || address == FIFO_COUNT_H ||
        address == FIFO_COUNT_L || address == WHO_AM_I || address >= REGISTERS) {
        return; /* read-only */
    }
    if (address == FIFO_R_W) {
        bool overflowed = false;
        FifoPush(mpu, value, &overflowed);
        return;
    }
    if (address == PWR_MGMT_1 && (value & PWR_DEVICE_RESET) != 0) {
        Defaults(mpu);
        mpu->nextTick = TickAfter(mpu->period, cycle);
        return;
    }
    if (address == USER_CTRL) {
        if ((value & USER_FIFO_RESET) != 0) {
            mpu->fifoHead = 0;
            mpu->fifoCount = 0;
        }
        if ((value & USER_SIG_COND_RESET) != 0) {
            memset(mpu->sample, 0, sizeof mpu->sample);
            memset(mpu->reg + ACCEL_XOUT_H, 0, sizeof mpu->sample);
        }
        mpu->reg[USER_CTRL] = value & (uint8_t)~USER_SELF_CLEARING;
        return;
    }
    if (address == SIGNAL_PATH_RESET) {
        return; /* self-clearing; it does not clear the sensor registers */
    }
    mpu->reg[address] = value;
    if (address == SMPLRT_DIV || address == CONFIG) {
        mpu->period = Period(mpu);
        mpu->nextTick = TickAfter(mpu->period, cycle);
    }
    if (!mpu->warnedPower && ((address == PWR_MGMT_1 && (value & PWR_CYCLE) != 0) ||
                              (address == PWR_MGMT_2 && value != 0))) {
        mpu->warnedPower = true;
        LabanBoardWarn("the firmware set the MPU6050's low-power cycle mode or standby axes (PWR_MGMT_1 0x%02x, "
                       "PWR_MGMT_2 0x%02x): not modelled, the chip samples as if awake",
                       mpu->reg[PWR_MGMT_1], mpu->reg[PWR_MGMT_2]);
    }
}

static bool Write(void *chip, const uint8_t value, const uint64_t cycle) {
    LabanBoardMpu6050 *mpu = chip;
    Advance(mpu, cycle);
    if (mpu->access.expectPointer) {
        mpu->access.pointer = value;
        mpu->access.expectPointer = false;
        return true;
    }
    const uint8_t address = mpu->access.pointer;
    WriteRegister(mpu, address, value, cycle);
    if (address != FIFO_R_W) {
        mpu->access.pointer = (uint8_t)((address + 1u) & (REGISTERS - 1u));
    }
    return true;
}

static uint8_t Read(void *chip, const uint64_t cycle) {
    LabanBoardMpu6050 *mpu = chip;
    Advance(mpu, cycle);
    const uint8_t address = mpu->access.pointer & (REGISTERS - 1u);
    uint8_t value;
    switch (address) {
    case FIFO_R_W:
        value = FifoPop(mpu);
        break;
    case FIFO_COUNT_H:
        mpu->countLatch = (uint16_t)mpu->fifoCount;
        value = (uint8_t)(mpu->countLatch >> 8);
        break;
    case FIFO_COUNT_L:
        value = (uint8_t)(mpu->countLatch & 0xFFu);
        break;
    case INT_STATUS:
        value = mpu->reg[INT_STATUS];
        mpu->reg[INT_STATUS] = 0;
        break;
    default:
        value = mpu->reg[address];
        break;
    }
    if ((mpu->reg[INT_PIN_CFG] & PIN_INT_RD_CLEAR) != 0) {
        mpu->reg[INT_STATUS] = 0;
    }
    if (address != FIFO_R_W) {
        mpu->access.pointer = (uint8_t)((address + 1u) & (REGISTERS - 1u));
    }
    return value;
}

static void Idle(void *chip, const uint64_t cycle) {
    LabanBoardMpu6050 *mpu = chip;
    Advance(mpu, cycle);
    mpu->access.busy = false;
    if (mpu->samplePending) {
        memcpy(mpu->reg + ACCEL_XOUT_H, mpu->sample, sizeof mpu->sample);
        mpu->samplePending = false;
    }
}

static void PowerOn(void *chip, const uint64_t cycle) {
    LabanBoardMpu6050 *mpu = chip;
    Defaults(mpu);
    mpu->access.busy = false;
    mpu->access.expectPointer = false;
    mpu->access.pointer = 0;
    mpu->nextTick = TickAfter(mpu->period, cycle);
}

static void Summary(const void *chip, FILE *out) {
    const LabanBoardMpu6050 *mpu = chip;
    fprintf(out, "\"samples\": %llu, \"fifo_overflows\": %llu, \"fifo_bytes_dropped\": %llu, \"fifo_count\": %u, "
                 "\"sample_period_cycles\": %llu",
            (unsigned long long)mpu->samples, (unsigned long long)mpu->fifoOverflows,
            (unsigned long long)mpu->fifoBytesDropped, mpu->fifoCount, (unsigned long long)mpu->period);
}

const LabanBoardChipOps LabanBoardMpu6050Ops = {Begin, Write, Read, Idle, PowerOn, Summary};
