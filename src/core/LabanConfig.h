/**
 * @file LabanConfig.h
 * @brief Build-time switches of the core, with defaults that change nothing.
 *
 * A build that wants one of these defines it before this header is read (on the
 * command line, or in a header it forces in with -include); every other build gets
 * the defaults below.
 *
 * Stage markers. LABAN_STAGE(n) says "the work from here on belongs to stage n" and
 * compiles to nothing by default. The simavr bench (sim/avr/LabanBenchConfig.h, see
 * docs/avr.md) defines it as one write of n to the AVR's GPIOR0, which the runner
 * watches to count cycles per stage: the time from one marker to the next goes to the
 * first one's stage. The bench opens stage LABAN_STAGE_UPDATE before it calls an
 * estimator's update and writes 0 after it returns, so what no marker inside the
 * update claims stays in LABAN_STAGE_UPDATE. Inside an update, write the markers in
 * the update function itself, one at the start of each stage, in the order they run
 * (a helper that several stages call would give its time to whichever stage called it
 * last); a marker inside a loop costs one cycle per pass.
 *
 * Out-of-line functions. LABAN_NOINLINE keeps a function out of line where the
 * compiler would inline it (GCC and Clang; nothing elsewhere, where it only costs
 * size). The estimators' slow paths use it on the ATmega328P: there every float
 * operation is a call, and a function inlined into a large caller shares that caller's
 * stack frame, whose far slots cost extra instructions at each use. It changes no
 * result: the same operations run in the same order.
 */
#ifndef LABAN_CONFIG_H
#define LABAN_CONFIG_H

#include <stdint.h>

#if defined(__AVR__)
#include <avr/pgmspace.h>
#endif

#ifdef __cplusplus
extern "C" {
#endif

/*
 * Constant text in flash. On the AVR, constants the compiler places in .rodata are
 * copied into the 2 KB of SRAM at start-up; text marked LABAN_FLASH stays in flash
 * and is read a byte at a time with LABAN_FLASH_BYTE (a float with LABAN_FLASH_FLOAT); LABAN_TEXT("...") is a literal
 * placed there. Elsewhere all three are plain C.
 */
#if defined(__AVR__)
#define LABAN_FLASH PROGMEM
#define LABAN_FLASH_BYTE(pointer) pgm_read_byte(pointer)
/** A float of a LABAN_FLASH table. */
#define LABAN_FLASH_FLOAT(pointer) pgm_read_float(pointer)
/** A string literal kept in flash, where it is written (avr-libc's PSTR). */
#define LABAN_TEXT(literal) PSTR(literal)
#else
#define LABAN_FLASH
#define LABAN_FLASH_BYTE(pointer) (*(const uint8_t *)(const void *)(pointer))
#define LABAN_FLASH_FLOAT(pointer) (*(const float *)(pointer))
#define LABAN_TEXT(literal) (literal)
#endif

#ifndef LABAN_STAGE
/** Marks the start of stage n (one of the LABAN_STAGE_* numbers); nothing by default. */
#define LABAN_STAGE(n) ((void)0)
#endif

/*
 * Enumerations in one byte on the AVR (LABAN_ENUM between `enum` and its braces), as
 * avr-gcc's -fshort-enums makes them: the Arduino IDE does not pass that option, and
 * on the 8-bit core an enum of two bytes costs an instruction at every use. Every
 * object of a build sees the same definition, so C and C++ agree on the sizes.
 * Elsewhere enums keep their usual size.
 */
#if defined(__AVR__) && defined(__GNUC__)
#define LABAN_ENUM __attribute__((packed))
#else
#define LABAN_ENUM
#endif

#ifndef LABAN_NOINLINE
#if defined(__GNUC__)
/** Keeps a function out of line (docs above); nothing on compilers without the attribute. */
#define LABAN_NOINLINE __attribute__((noinline))
#else
#define LABAN_NOINLINE
#endif
#endif

/** Stage numbers (1..15). The bench reports the update as the sum of all of them. */
#define LABAN_STAGE_UPDATE 1        /**< the update, outside any stage below */
#define LABAN_STAGE_STRAPDOWN 2     /**< integrating the gyroscope */
#define LABAN_STAGE_ACCELEROMETER 3 /**< the accelerometer (inclination) correction */
#define LABAN_STAGE_MAGNETOMETER 4  /**< the magnetometer (heading) correction */
#define LABAN_STAGE_REST 5          /**< rest detection */
#define LABAN_STAGE_BIAS 6          /**< learning the gyro bias */
#define LABAN_STAGE_OUTPUT 7        /**< composing the output orientation */

#ifdef __cplusplus
}
#endif

#endif
