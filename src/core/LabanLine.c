/**
 * @file LabanLine.c
 * @brief Writing the firmware's output lines (see the header).
 */
#include "LabanLine.h"

#include <stddef.h>

#include "LabanConfig.h"
#include "LabanNumber.h"
#include "LabanText.h"

static const char framePrefix[] LABAN_FLASH = "$LB";
static const char typeNames[] LABAN_FLASH = "HELLO\0CAP\0INFO\0WARN\0ERR\0OK\0ACK\0ATT\0RAW\0CAL\0STAT\0";

/* The texts of LABAN_PHRASE_MPU6050 and the others (LabanLine.h), in their order. */
static const char phrases[] LABAN_FLASH = "MPU6050\0"
                                          "; trying again every 2 s\0"
                                          ": roll and pitch only\0"
                                          "check\0"
                                          "calibrat\0"
                                          " at 0x\0"
                                          "HMC5883L\0"
                                          " register\0"
                                          "eeprom\0"
                                          "field\0"
                                          " and \0"
                                          "not \0"
                                          "\0" /* 0x0D, a CR: no phrase */
                                          " or \0"
                                          "none\0"
                                          "number\0";

static void Put(LabanLine *const line, const char character) {
    line->checksum ^= (uint8_t)character;
    line->sink(line->context, character);
}

static void PutBuffer(LabanLine *const line, const char *const text, const size_t length) {
    for (size_t index = 0; index < length; index++) {
        Put(line, text[index]);
    }
}

void LabanLineInitialise(LabanLine *const line, const LabanLineSink sink, void *const context) {
    line->sink = sink;
    line->context = context;
    line->sequence = 0;
    line->checksum = 0;
    line->framed = false;
}

void LabanLineBegin(LabanLine *const line, const LabanLineType type) {
    line->framed = type != LABAN_LINE_PLAIN;
    line->checksum = 0;
    if (!line->framed) {
        return;
    }
    LabanLinePutFlash(line, framePrefix);
    line->checksum = 'L' ^ 'B'; /* the checksum starts after the `$` */
    LabanLinePutFlash(line, LabanTextListItem(typeNames, (uint8_t)type));
    LabanLineField(line);
    LabanLinePutUnsigned(line, line->sequence);
}

void LabanLineField(LabanLine *const line) {
    Put(line, ',');
}

void LabanLinePutText(LabanLine *const line, const char *const text) {
    for (const char *cursor = text; *cursor != '\0'; cursor++) {
        Put(line, *cursor);
    }
}

/* A character of flash text: a phrase's code as the phrase. */
static void PutFlashCharacter(LabanLine *const line, const char character) {
    if ((uint8_t)(character - 1) < LABAN_PHRASES) {
        LabanLinePutFlash(line, LabanTextListItem(phrases, (uint8_t)(character - 1)));
    } else {
        Put(line, character);
    }
}

void LabanLinePutFlash(LabanLine *const line, const char *textFlash) {
    for (char character; (character = (char)LABAN_FLASH_BYTE(textFlash)) != '\0'; textFlash++) {
        PutFlashCharacter(line, character);
    }
}

void LabanLinePutInteger(LabanLine *const line, const int32_t value) {
    /* The sign, then the magnitude (INT32_MIN's too: its negation is exact in uint32_t). */
    uint32_t magnitude = (uint32_t)value;
    if (value < 0) {
        Put(line, '-');
        magnitude = 0u - magnitude;
    }
    LabanLinePutUnsigned(line, magnitude);
}

void LabanLinePutUnsigned(LabanLine *const line, const uint32_t value) {
    char text[11];
    PutBuffer(line, text, LabanNumberFormatUint32(value, text, sizeof text));
}

void LabanLinePutHex(LabanLine *const line, const uint8_t value) {
    for (uint8_t shift = 8; shift > 0;) {
        shift = (uint8_t)(shift - 4u);
        const uint8_t nibble = (uint8_t)((value >> shift) & 0x0Fu);
        Put(line, (char)(nibble < 10u ? '0' + nibble : 'A' - 10 + nibble));
    }
}

void LabanLinePutFixed(LabanLine *const line, const float value, const uint8_t decimals) {
    char text[16];
    PutBuffer(line, text, LabanNumberFormatFixed(value, decimals, text, sizeof text));
}

void LabanLineEnd(LabanLine *const line) {
    if (line->framed) {
        /* The checksum is taken before the `*`; what Put adds to it after is unused. */
        const uint8_t checksum = line->checksum;
        Put(line, '*');
        LabanLinePutHex(line, checksum);
        line->sequence++;
        line->framed = false;
    }
    Put(line, '\r');
    Put(line, '\n');
}

void LabanLineAppendV(LabanLine *const line, const char *formatFlash, va_list arguments) {
    for (;; formatFlash++) {
        char character = (char)LABAN_FLASH_BYTE(formatFlash);
        if (character == '\0') {
            return;
        }
        if (character != '%') {
            PutFlashCharacter(line, character);
            continue;
        }
        character = (char)LABAN_FLASH_BYTE(++formatFlash);
        uint8_t decimals = 0;
        if (character == '.') {
            decimals = (uint8_t)(LABAN_FLASH_BYTE(++formatFlash) - '0');
            character = (char)LABAN_FLASH_BYTE(++formatFlash);
        }
        switch (character) {
        case 'u':
            LabanLinePutUnsigned(line, va_arg(arguments, unsigned int));
            break;
        case 'd':
            LabanLinePutInteger(line, va_arg(arguments, int));
            break;
        case 'U':
            LabanLinePutUnsigned(line, va_arg(arguments, uint32_t));
            break;
        case 'X':
            LabanLinePutHex(line, (uint8_t)va_arg(arguments, unsigned int));
            break;
        case 'S':
            LabanLinePutFlash(line, va_arg(arguments, const char *));
            break;
        case 'f':
            LabanLinePutFixed(line, (float)va_arg(arguments, double), decimals);
            break;
        default:
            Put(line, character);
            break;
        }
    }
}

void LabanLineAppend(LabanLine *const line, const char *const formatFlash, ...) {
    va_list arguments;
    va_start(arguments, formatFlash);
    LabanLineAppendV(line, formatFlash, arguments);
    va_end(arguments);
}

void LabanLinePrintText(LabanLine *const line, const LabanLineType type, const char *const textFlash) {
    LabanLineBegin(line, type);
    if (type != LABAN_LINE_PLAIN) {
        Put(line, ',');
    }
    LabanLinePutFlash(line, textFlash);
    LabanLineEnd(line);
}

void LabanLinePrint(LabanLine *const line, const LabanLineType type, const char *const formatFlash, ...) {
    LabanLineBegin(line, type);
    if (type != LABAN_LINE_PLAIN) {
        Put(line, ',');
    }
    va_list arguments;
    va_start(arguments, formatFlash);
    LabanLineAppendV(line, formatFlash, arguments);
    va_end(arguments);
    LabanLineEnd(line);
}
