/**
 * @file LabanLine.h
 * @brief Writing the firmware's output lines (docs/protocol.md): `$LB<TYPE>,<seq>,...*HH`
 *        with the sequence number and the NMEA checksum, character by character into a
 *        sink (the serial port), so that no line is kept in RAM.
 *
 * A line is written whole by LabanLinePrint from a format in flash, or piece by piece:
 * begun, given fields (each LabanLineField starts one; the Put functions append to the
 * current field), and ended. The plain form (Serial Plotter, MotionCal) has neither
 * the `$LB` frame, the sequence number nor the checksum.
 *
 * Format directives (a small printf, in flash; on the AVR an argument list is cheaper
 * in code than a call per field): %u unsigned int, %d int, %U uint32_t, %X a byte as
 * two hex digits, %S flash text, %.Nf a double with N decimals (N 0..9), %% a percent
 * sign (a signed 32-bit number or RAM text: LabanLinePutInteger, LabanLinePutText).
 * Floats are passed as (double), the same type on the AVR.
 *
 * Phrases: words several messages share are kept once in flash, and a format or a
 * flash text (LabanLinePutFlash) names one by a control character, the LABAN_PHRASE_
 * macros below, written out in its place (no line holds a control character of its
 * own: docs/protocol.md). A phrase holds no directive.
 */
#ifndef LABAN_LINE_H
#define LABAN_LINE_H

#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>

#include "LabanConfig.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The phrases, in the order of the table in LabanLine.c. */
#define LABAN_PHRASE_MPU6050 "\x01"     /* "MPU6050" */
#define LABAN_PHRASE_RETRY "\x02"       /* "; trying again every 2 s" */
#define LABAN_PHRASE_ROLL_PITCH "\x03"  /* ": roll and pitch only" */
#define LABAN_PHRASE_CHECK "\x04"       /* "check" */
#define LABAN_PHRASE_CALIBRAT "\x05"    /* "calibrat" (calibration, uncalibrated, calibrate) */
#define LABAN_PHRASE_AT_0X "\x06"       /* " at 0x" */
#define LABAN_PHRASE_HMC5883L "\x07"    /* "HMC5883L" */
#define LABAN_PHRASE_REGISTER "\x08"    /* " register" */
#define LABAN_PHRASE_EEPROM "\x09"      /* "eeprom" */
#define LABAN_PHRASE_FIELD "\x0A"       /* "field" */
#define LABAN_PHRASE_AND "\x0B"         /* " and " */
#define LABAN_PHRASE_NOT "\x0C"         /* "not " */
#define LABAN_PHRASE_OR "\x0E"          /* " or " (0x0D, a CR, is none) */
#define LABAN_PHRASE_NONE "\x0F"        /* "none" */
#define LABAN_PHRASE_NUMBER "\x10"      /* "number" */
#define LABAN_PHRASES 16u

/** Line types (docs/protocol.md); LABAN_LINE_PLAIN has no frame. */
typedef enum LABAN_ENUM {
    LABAN_LINE_HELLO = 0,
    LABAN_LINE_CAP,
    LABAN_LINE_INFO,
    LABAN_LINE_WARN,
    LABAN_LINE_ERR,
    LABAN_LINE_OK,
    LABAN_LINE_ACK,
    LABAN_LINE_ATT,
    LABAN_LINE_RAW,
    LABAN_LINE_CAL,
    LABAN_LINE_STAT,
    LABAN_LINE_PLAIN,
} LabanLineType;

/** Takes one character of output. */
typedef void (*LabanLineSink)(void *context, char character);

/** Line writer state. */
typedef struct {
    LabanLineSink sink;
    void *context;
    uint16_t sequence; /**< of the next framed line; 0 after LabanLineInitialise */
    uint8_t checksum;  /**< XOR of the characters since the `$` */
    bool framed;       /**< the current line has the `$LB` frame */
} LabanLine;

/** Starts a writer: sequence 0. */
void LabanLineInitialise(LabanLine *line, LabanLineSink sink, void *context);

/** `$LB<type>,<seq>` (LABAN_LINE_PLAIN: nothing, a plain line). */
void LabanLineBegin(LabanLine *line, LabanLineType type);

/** `,` : starts the next field. */
void LabanLineField(LabanLine *line);

/** Appends RAM text. */
void LabanLinePutText(LabanLine *line, const char *text);

/** Appends flash text (LABAN_FLASH). */
void LabanLinePutFlash(LabanLine *line, const char *textFlash);

/** Appends a signed decimal integer. */
void LabanLinePutInteger(LabanLine *line, int32_t value);

/** Appends an unsigned decimal integer. */
void LabanLinePutUnsigned(LabanLine *line, uint32_t value);

/** Appends a byte as two upper-case hex digits (an I2C address: "68"). */
void LabanLinePutHex(LabanLine *line, uint8_t value);

/** Appends a number with `decimals` digits after the point; nothing when it is not finite or too large. */
void LabanLinePutFixed(LabanLine *line, float value, uint8_t decimals);

/** Ends the line: `*HH\r\n` (framed; the sequence number advances) or `\r\n` (plain). */
void LabanLineEnd(LabanLine *line);

/** Appends the format (flash) with its arguments to the current line. */
void LabanLineAppendV(LabanLine *line, const char *formatFlash, va_list arguments);

/** Appends the format (flash) with its arguments to the current line. */
void LabanLineAppend(LabanLine *line, const char *formatFlash, ...);

/**
 * A whole line: `$LB<type>,<seq>,` then the format (LABAN_LINE_PLAIN: the format
 * only), then the end.
 */
void LabanLinePrint(LabanLine *line, LabanLineType type, const char *formatFlash, ...);

/**
 * A whole line of fixed text (flash, no directives: a `%` is written as it is), as
 * LabanLinePrint writes it: no argument list, so a call costs a third of the code.
 */
void LabanLinePrintText(LabanLine *line, LabanLineType type, const char *textFlash);

#ifdef __cplusplus
}
#endif

#endif
