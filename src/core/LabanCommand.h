/**
 * @file LabanCommand.h
 * @brief The firmware's commands (docs/protocol.md): collecting a line from the serial
 *        port into a bounded buffer, and telling which command it is.
 *
 * A line is at most LABAN_COMMAND_LENGTH characters; a longer one is swallowed to its
 * end and reported as too long, never written past the buffer. The calibration upload
 * (`$LBCAL,`, about 400 characters) is recognised by its first characters and handed
 * to the caller, which parses the rest as it arrives (LabanCalText.h).
 */
#ifndef LABAN_COMMAND_H
#define LABAN_COMMAND_H

#include <stdbool.h>
#include <stdint.h>

#include "LabanConfig.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Longest command line, characters (the line end not counted). */
#define LABAN_COMMAND_LENGTH 63

/** Characters of `$LBCAL,`, the start of a calibration upload (LABAN_COMMAND_CALIBRATION). */
#define LABAN_COMMAND_CALIBRATION_PREFIX 7

/** What a character completed. */
typedef enum LABAN_ENUM {
    LABAN_COMMAND_MORE = 0,     /**< nothing yet */
    LABAN_COMMAND_LINE,         /**< a line is in text[0..length) */
    LABAN_COMMAND_TOO_LONG,     /**< a line longer than LABAN_COMMAND_LENGTH ended (it was dropped) */
    LABAN_COMMAND_CALIBRATION,  /**< text holds `$LBCAL,`: the rest of the line is the caller's */
} LabanCommandInput;

/** The line being collected. */
typedef struct {
    char text[LABAN_COMMAND_LENGTH + 1];
    uint8_t length;
    bool overlong; /**< the current line passed the limit: swallowed to its end */
} LabanCommandReader;

/** Commands. */
typedef enum LABAN_ENUM {
    LABAN_COMMAND_EMPTY = 0,     /**< a blank line: ignored */
    LABAN_COMMAND_MODE,          /**< $LBMODE,<att|raw|plot|motioncal|quiet> */
    LABAN_COMMAND_RATE,          /**< $LBRATE,<Hz> */
    LABAN_COMMAND_OUT,           /**< $LBOUT,<Hz> */
    LABAN_COMMAND_DECL,          /**< $LBDECL,<degrees> */
    LABAN_COMMAND_CONF,          /**< $LBCONF */
    LABAN_COMMAND_UNCAL,         /**< $LBUNCAL */
    LABAN_COMMAND_HELP,          /**< $LBHELP */
    LABAN_COMMAND_UNKNOWN,       /**< not a command */
    LABAN_COMMAND_BAD_CHECKSUM,  /**< a `*HH` that does not match, or is not two hex digits */
} LabanCommandName;

/** Number of command names (EMPTY excluded, UNKNOWN not included): MODE..HELP. */
#define LABAN_COMMAND_NAMES 7

/** A parsed command: its name and its one argument (not terminated; may be empty). */
typedef struct {
    LabanCommandName name;
    const char *argument;
    uint8_t argumentLength;
} LabanCommand;

/** Output modes, in the order of LabanCommandModeName. */
typedef enum LABAN_ENUM {
    LABAN_MODE_ATTITUDE = 0, /**< "att" */
    LABAN_MODE_RAW,          /**< "raw" */
    LABAN_MODE_PLOT,         /**< "plot" */
    LABAN_MODE_MOTIONCAL,    /**< "motioncal" */
    LABAN_MODE_QUIET,        /**< "quiet" */
    LABAN_MODE_COUNT,
} LabanMode;

/** Empties the reader. */
void LabanCommandReaderClear(LabanCommandReader *reader);

/** Takes one received character; `\r` is ignored, `\n` ends a line. */
LabanCommandInput LabanCommandPush(LabanCommandReader *reader, char character);

/** Which command a line is (case does not matter; `$LB` may be left out; `*HH` is checked when present). */
LabanCommand LabanCommandParse(const char *text, uint8_t length);

/** A mode from its name; LABAN_MODE_COUNT when there is none of that name. */
LabanMode LabanCommandMode(const char *name, uint8_t length);

/** The name of a mode, flash text (LABAN_FLASH). */
const char *LabanCommandModeName(LabanMode mode);

/** The name of a command (MODE..HELP), flash text, upper case, without `$LB`. */
const char *LabanCommandNameText(LabanCommandName name);

#ifdef __cplusplus
}
#endif

#endif
