/**
 * @file LabanCommand.c
 * @brief The firmware's commands (see the header).
 */
#include "LabanCommand.h"

#include <stddef.h>

#include "LabanConfig.h"
#include "LabanText.h"

/** Names, each ended by a NUL, in the order of the enums (commands from MODE). */
static const char commandNames[] LABAN_FLASH = "MODE\0RATE\0OUT\0DECL\0CONF\0UNCAL\0HELP\0";
static const char modeNames[] LABAN_FLASH = "att\0raw\0plot\0motioncal\0quiet\0";
static const char calibrationPrefix[] LABAN_FLASH = "$LBCAL,";

static char Lower(const char character) {
    return (character >= 'A' && character <= 'Z') ? (char)(character - 'A' + 'a') : character;
}

/** Whether text[0..length) equals the flash name, ignoring case. */
static bool SameName(const char *const text, const uint8_t length, const char *const nameFlash) {
    for (uint8_t index = 0; index < length; index++) {
        const char expected = (char)LABAN_FLASH_BYTE(nameFlash + index);
        if (expected == '\0' || Lower(text[index]) != Lower(expected)) {
            return false;
        }
    }
    return LABAN_FLASH_BYTE(nameFlash + length) == 0;
}

/** Index of text among a flash list of `count` names, or count. */
static uint8_t FindName(const char *const text, const uint8_t length, const char *const names, const uint8_t count) {
    uint8_t index = 0;
    while (index < count && !SameName(text, length, LabanTextListItem(names, index))) {
        index++;
    }
    return index;
}

LABAN_NOINLINE void LabanCommandReaderClear(LabanCommandReader *const reader) {
    reader->length = 0;
    reader->overlong = false;
    reader->text[0] = '\0';
}

LabanCommandInput LabanCommandPush(LabanCommandReader *const reader, const char character) {
    if (character == '\r') {
        return LABAN_COMMAND_MORE;
    }
    if (character == '\n') {
        const bool overlong = reader->overlong;
        reader->overlong = false;
        reader->text[reader->length] = '\0';
        if (overlong) {
            reader->length = 0;
            return LABAN_COMMAND_TOO_LONG;
        }
        return LABAN_COMMAND_LINE;
    }
    if (reader->overlong) {
        return LABAN_COMMAND_MORE;
    }
    if (reader->length >= LABAN_COMMAND_LENGTH) {
        reader->overlong = true;
        reader->length = 0;
        return LABAN_COMMAND_MORE;
    }
    reader->text[reader->length++] = character;
    reader->text[reader->length] = '\0';
    if (reader->length == LABAN_COMMAND_CALIBRATION_PREFIX &&
        SameName(reader->text, LABAN_COMMAND_CALIBRATION_PREFIX, calibrationPrefix)) {
        return LABAN_COMMAND_CALIBRATION;
    }
    return LABAN_COMMAND_MORE;
}

LABAN_NOINLINE LabanCommand LabanCommandParse(const char *text, uint8_t length) {
    LabanCommand command = {LABAN_COMMAND_EMPTY, text, 0};
    while (length > 0 && (text[length - 1] == ' ' || text[length - 1] == '\t')) {
        length--;
    }
    while (length > 0 && (*text == ' ' || *text == '\t')) {
        text++;
        length--;
    }
    if (length == 0) {
        return command;
    }
    /* An optional `*HH`: the XOR of the characters between `$` and `*`. */
    uint8_t end = length;
    for (uint8_t index = 0; index < length; index++) {
        if (text[index] == '*') {
            end = index;
            break;
        }
    }
    const bool dollar = text[0] == '$';
    if (end < length) {
        uint8_t checksum = 0;
        for (uint8_t index = dollar ? 1 : 0; index < end; index++) {
            checksum ^= (uint8_t)text[index];
        }
        /* the two digits end the line (end + 3 cannot wrap onto a length above end) */
        bool bad = !dollar || (uint8_t)(end + 3u) != length;
        if (!bad) {
            const uint8_t high = LabanTextHexValue(text[end + 1]);
            const uint8_t low = LabanTextHexValue(text[end + 2]);
            bad = (high | low) > 15u || (uint8_t)(high * 16u + low) != checksum;
        }
        if (bad) {
            command.name = LABAN_COMMAND_BAD_CHECKSUM;
            return command;
        }
    }
    /* The name: after `$LB` (or as typed, without it), up to the first `,` or space. */
    uint8_t start = 0;
    if (dollar) {
        if (end < 3 || Lower(text[1]) != 'l' || Lower(text[2]) != 'b') {
            command.name = LABAN_COMMAND_UNKNOWN;
            return command;
        }
        start = 3;
    }
    uint8_t stop = start;
    while (stop < end && text[stop] != ',' && text[stop] != ' ') {
        stop++;
    }
    const uint8_t index = FindName(text + start, (uint8_t)(stop - start), commandNames, LABAN_COMMAND_NAMES);
    command.name = index < LABAN_COMMAND_NAMES ? (LabanCommandName)(LABAN_COMMAND_MODE + index) : LABAN_COMMAND_UNKNOWN;
    if (stop < end) {
        command.argument = text + stop + 1;
        command.argumentLength = (uint8_t)(end - stop - 1);
    }
    return command;
}

LabanMode LabanCommandMode(const char *const name, const uint8_t length) {
    return (LabanMode)FindName(name, length, modeNames, LABAN_MODE_COUNT);
}

const char *LabanCommandModeName(const LabanMode mode) {
    return LabanTextListItem(modeNames, (uint8_t)mode);
}

const char *LabanCommandNameText(const LabanCommandName name) {
    return LabanTextListItem(commandNames, (uint8_t)(name - LABAN_COMMAND_MODE));
}
