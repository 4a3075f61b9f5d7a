/**
 * @file LabanBoardLog.h
 * @brief laban-board's messages: one-line errors with an exit code, warnings given
 *        once each on stderr and kept for the summary, and JSON string output.
 */
#ifndef LABAN_BOARD_LOG_H
#define LABAN_BOARD_LOG_H

#include <stddef.h>
#include <stdio.h>

/** Exit codes (the same meanings as laban-sim's, sim/LabanSimRunner.c). */
#define LABAN_BOARD_EXIT_USAGE 2    /**< bad options, a missing or unreadable file, a bad ELF, feed or EEPROM file */
#define LABAN_BOARD_EXIT_CRASH 4    /**< the AVR program crashed */
#define LABAN_BOARD_EXIT_PROTOCOL 6 /**< a control command the harness does not know */

/** Prints "laban-board: error: ..." on stderr and exits with `code`. */
void LabanBoardFail(int code, const char *format, ...) __attribute__((noreturn, format(printf, 2, 3)));

/** Prints "laban-board: warning: ..." on stderr the first time a message is given, and
 *  keeps it for the summary; later identical messages only count. */
void LabanBoardWarn(const char *format, ...) __attribute__((format(printf, 1, 2)));

/** Warnings given so far (distinct messages). */
size_t LabanBoardWarningCount(void);
const char *LabanBoardWarning(size_t index);

/** Writes `text` as a JSON string (quotes included). */
void LabanBoardJsonString(FILE *out, const char *text);

#endif
