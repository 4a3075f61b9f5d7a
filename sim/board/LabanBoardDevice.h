/**
 * @file LabanBoardDevice.h
 * @brief A chip on the simulated board's I2C bus, as the TWI master (LabanBoardTwi.c)
 *        sees it, and the chips laban-board models.
 *
 * Times are CPU cycles since the harness started (they run on across AVR resets). Each
 * chip keeps its registers as its datasheet says and brings its own clock up to the
 * cycle it is given before it answers (nothing runs between bus accesses: a chip's
 * samples, FIFO and flags are worked out when it is next spoken to or looked at).
 *
 * The bus calls, for each transfer: begin (its address was acknowledged, read or
 * write), write or read once per data byte, and idle when the master sends STOP (or
 * gives up the bus): a register pointer, shadow registers and the like are per
 * transaction (START .. STOP, repeated STARTs included).
 */
#ifndef LABAN_BOARD_DEVICE_H
#define LABAN_BOARD_DEVICE_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "LabanBoardFeed.h"

typedef struct {
    void (*begin)(void *chip, bool read, uint64_t cycle);
    bool (*write)(void *chip, uint8_t value, uint64_t cycle); /**< returns the chip's ACK */
    uint8_t (*read)(void *chip, uint64_t cycle);
    void (*idle)(void *chip, uint64_t cycle);
    void (*powerOn)(void *chip, uint64_t cycle); /**< power-on reset: every register to its default */
    void (*summary)(const void *chip, FILE *out); /**< extra JSON members ("key": value, ...), or NULL */
} LabanBoardChipOps;

typedef struct LabanBoardDevice {
    char name[32];       /**< e.g. "MPU6050@68" */
    uint8_t address;     /**< 7-bit */
    void *chip;
    const LabanBoardChipOps *ops;
    /** When not NULL, the device is on the bus only while gate(gateChip) is true (the
     *  GY-87's HMC5883L behind the MPU6050's bypass switch). */
    bool (*gate)(const void *gateChip);
    const void *gateChip;
    /* statistics */
    uint64_t transactions; /**< START..STOP sequences that addressed it */
    uint64_t transfers;    /**< address phases it acknowledged */
    uint64_t bytesRead, bytesWritten; /**< data bytes, without the address bytes */
    uint64_t busCycles;    /**< cycles from the START of its transactions to their STOP */
    bool inTransaction;
} LabanBoardDevice;

/** The shared conventions of the chips' register files. */
typedef struct {
    uint8_t pointer;
    bool expectPointer; /**< the next written byte sets the pointer (first byte after SLA+W) */
    bool busy;          /**< addressed since the last STOP */
} LabanBoardRegisterAccess;

/* --- the chips ------------------------------------------------------------------- */

typedef struct LabanBoardMpu6050 LabanBoardMpu6050;
typedef struct LabanBoardHmc5883l LabanBoardHmc5883l;
typedef struct LabanBoardQmc5883l LabanBoardQmc5883l;
typedef struct LabanBoardQmc5883p LabanBoardQmc5883p;

/** An MPU6050 answering WHO_AM_I with `whoAmI`, fed from `feed` (may be NULL: data
 *  registers read 0), on a board clocked at `frequency` Hz. */
LabanBoardMpu6050 *LabanBoardMpu6050Create(uint8_t whoAmI, const LabanBoardFeed *feed, uint32_t frequency);
extern const LabanBoardChipOps LabanBoardMpu6050Ops;
/** True while INT_PIN_CFG.I2C_BYPASS_EN is set and USER_CTRL.I2C_MST_EN is clear: the
 *  auxiliary bus (the GY-87's HMC5883L) is joined to the main bus. */
bool LabanBoardMpu6050BypassOpen(const void *mpu);

/** An HMC5883L; `readyBit` false makes the look-alike whose status never shows RDY
 *  (the "DA5883" of some GY-271 boards). */
LabanBoardHmc5883l *LabanBoardHmc5883lCreate(bool readyBit, const LabanBoardFeed *feed, uint32_t frequency);
extern const LabanBoardChipOps LabanBoardHmc5883lOps;

LabanBoardQmc5883l *LabanBoardQmc5883lCreate(const LabanBoardFeed *feed, uint32_t frequency);
extern const LabanBoardChipOps LabanBoardQmc5883lOps;

/** The QMC5883P at 0x2C: its chip ID (register 0x00 reads 0x80) and writable control
 *  registers, no measurements (enough to be found and named). */
LabanBoardQmc5883p *LabanBoardQmc5883pCreate(void);
extern const LabanBoardChipOps LabanBoardQmc5883pOps;

#endif
