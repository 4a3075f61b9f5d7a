/**
 * @file LabanBenchMailbox.h
 * @brief The contract between the simavr runner (sim/LabanSimRunner.c, on the host) and
 *        an AVR bench program (sim/avr/LabanBench.c): the mailbox in the AVR's SRAM and
 *        the three general-purpose I/O registers the two talk through.
 *
 * Both sides include this header, so the layout is written once. It uses fixed-width
 * fields only, each at an offset that is a multiple of its size, so that avr-gcc (no
 * alignment) and the host compiler (natural alignment) lay it out identically; the
 * checks at the end fail the build if they ever differ. Floats are IEEE 754 binary32,
 * little-endian, on both.
 *
 * Protocol (all writes by the AVR program; the runner acts inside the write):
 *  1. the program writes the mailbox's SRAM address to LABAN_BENCH_ADDRESS_PORT, low
 *     byte then high byte, fills the header, and writes LABAN_BENCH_ANNOUNCE to
 *     LABAN_BENCH_COMMAND_PORT: the runner checks the header;
 *  2. per step it writes LABAN_BENCH_NEXT: the runner takes the previous step's output
 *     (if any) from `output`, writes the next input record into `input` and sets
 *     `status` to LABAN_BENCH_INPUT, or to LABAN_BENCH_END after the last record;
 *  3. between the two, LABAN_BENCH_STAGE_PORT marks what runs: a write of n (1..15)
 *     means "the cycles from here on belong to stage n", a write of 0 "outside any
 *     stage". The bench writes 1 just before the estimator's update call and 0 just
 *     after it; markers inside the core (LABAN_STAGE in LabanConfig.h) split stage 1.
 *
 * Units: input records as LabanBenchInputIndex says (rad/s, m/s², µT, s); output a
 * quaternion body -> NWU (w, x, y, z).
 */
#ifndef LABAN_BENCH_MAILBOX_H
#define LABAN_BENCH_MAILBOX_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** GPIOR0 (I/O 0x1E): stage marker, as a data-space address. */
#define LABAN_BENCH_STAGE_PORT 0x3E
/** GPIOR1 (I/O 0x2A): commands to the runner. */
#define LABAN_BENCH_COMMAND_PORT 0x4A
/** GPIOR2 (I/O 0x2B): the mailbox's address, low byte then high byte, before ANNOUNCE. */
#define LABAN_BENCH_ADDRESS_PORT 0x4B

/** Commands written to LABAN_BENCH_COMMAND_PORT. */
#define LABAN_BENCH_ANNOUNCE 0x01u
#define LABAN_BENCH_NEXT 0x02u

/** Values of LabanBenchMailbox.status, written by the runner. */
#define LABAN_BENCH_END 0x00u
#define LABAN_BENCH_INPUT 0x01u

/** "LBN1" as a little-endian 32-bit word. */
#define LABAN_BENCH_MAGIC 0x314E424CUL
/** Bumped whenever this layout or the protocol changes. */
#define LABAN_BENCH_VERSION 1u

/** Stages 1..LABAN_BENCH_STAGES-1 are counted; 0 is "outside". */
#define LABAN_BENCH_STAGES 16u

#define LABAN_BENCH_INPUT_FLOATS 10u
#define LABAN_BENCH_OUTPUT_FLOATS 4u
#define LABAN_BENCH_NAME_SIZE 12u

/** Where each quantity sits in an input record. */
enum LabanBenchInputIndex {
    LABAN_BENCH_GYROSCOPE = 0,     /**< x, y, z, rad/s, body frame */
    LABAN_BENCH_ACCELEROMETER = 3, /**< x, y, z, m/s², body frame */
    LABAN_BENCH_MAGNETOMETER = 6,  /**< x, y, z, µT, body frame; NaN: no new sample */
    LABAN_BENCH_DT = 9             /**< s since the previous sample */
};

/** The mailbox, in the AVR's SRAM. */
typedef struct {
    uint32_t magic;                         /**< LABAN_BENCH_MAGIC */
    uint16_t version;                       /**< LABAN_BENCH_VERSION */
    uint16_t stateSize;                     /**< sizeof the estimator's state, bytes */
    uint16_t staticEnd;                     /**< first SRAM address after .data and .bss (__heap_start) */
    uint8_t inputFloats;                    /**< floats per input record */
    uint8_t outputFloats;                   /**< floats per output record */
    char name[LABAN_BENCH_NAME_SIZE];       /**< the estimator's name, NUL-padded */
    uint8_t status;                         /**< LABAN_BENCH_INPUT or LABAN_BENCH_END (runner) */
    uint8_t reserved[3];                    /**< zero */
    float input[LABAN_BENCH_INPUT_FLOATS];   /**< the current record (runner) */
    float output[LABAN_BENCH_OUTPUT_FLOATS]; /**< the current result (AVR) */
} LabanBenchMailbox;

/* The layout is the same on both compilers, or the build fails here. */
#define LABAN_BENCH_CHECK(name, condition) typedef char LabanBenchCheck_##name[(condition) ? 1 : -1]
LABAN_BENCH_CHECK(float_size, sizeof(float) == 4);
LABAN_BENCH_CHECK(status_offset, offsetof(LabanBenchMailbox, status) == 24);
LABAN_BENCH_CHECK(input_offset, offsetof(LabanBenchMailbox, input) == 28);
LABAN_BENCH_CHECK(output_offset, offsetof(LabanBenchMailbox, output) == 68);
LABAN_BENCH_CHECK(size, sizeof(LabanBenchMailbox) == 84);

#ifdef __cplusplus
}
#endif

#endif
