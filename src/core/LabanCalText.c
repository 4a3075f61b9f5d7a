/**
 * @file LabanCalText.c
 * @brief The `$LBCAL` line, one character at a time.
 */
#include "LabanCalText.h"

#include <string.h>

#include "LabanConfig.h"
#include "LabanNumber.h"

enum {
    PHASE_START,    /* before the '$' */
    PHASE_FIELDS,   /* between '$' and '*' */
    PHASE_CHECKSUM, /* after '*': `length` hex digits of HH so far */
    PHASE_DONE,
    PHASE_ERROR,
};

#define FIELD_VERSION 1u
#define FIELD_FLAGS 2u
#define FIELD_NUMBERS 3u /* the first number */

/* Numbers of a version-1 line: 26, the gyroscope matrix (9) missing. */
#define VERSION1_NUMBERS (LABAN_CALIBRATION_NUMBERS - 9u)

static LabanCalTextStatus Fail(LabanCalText *const parser, const LabanCalTextError error, const uint8_t field) {
    parser->phase = PHASE_ERROR;
    parser->error = (uint8_t)error;
    parser->field = field;
    return LABAN_CALTEXT_ERROR;
}

/* Fields of the line before the checksum: tag, version, flags, numbers. */
static uint8_t FieldCount(const LabanCalText *const parser) {
    return (uint8_t)(FIELD_NUMBERS + (parser->version == 1 ? VERSION1_NUMBERS : LABAN_CALIBRATION_NUMBERS));
}

/* The set's number a field holds (version 1 has no gyroscope matrix: 3..11). */
static uint8_t NumberIndex(const LabanCalText *const parser, const uint8_t field) {
    const uint8_t number = (uint8_t)(field - FIELD_NUMBERS);
    return (uint8_t)(parser->version == 1 && number >= 3u ? number + 9u : number);
}

static uint8_t FieldOfNumber(const LabanCalText *const parser, const uint8_t number) {
    return (uint8_t)(FIELD_NUMBERS + (parser->version == 1 && number >= 3u ? number - 9u : number));
}

/* The field just ended (at ',' or '*'): LABAN_CALTEXT_ERROR_NONE or why not. */
static LabanCalTextError ReadField(LabanCalText *const parser) {
    const char *const text = parser->text;
    const uint8_t length = parser->length;
    if (parser->field == 0) {
        /* letter by letter: a string constant would sit in the AVR's RAM */
        return length == 5 && text[0] == 'L' && text[1] == 'B' && text[2] == 'C' && text[3] == 'A' && text[4] == 'L'
                   ? LABAN_CALTEXT_ERROR_NONE
                   : LABAN_CALTEXT_ERROR_START;
    }
    if (parser->field == FIELD_VERSION) {
        if (length != 1 || (text[0] != '1' && text[0] != '2')) {
            return LABAN_CALTEXT_ERROR_VERSION;
        }
        parser->version = (uint8_t)(text[0] - '0');
        return LABAN_CALTEXT_ERROR_NONE;
    }
    if (parser->field == FIELD_FLAGS) {
        uint16_t flags = 0;
        for (uint8_t i = 0; i < length; i++) {
            if (text[i] < '0' || text[i] > '9' || flags > 255u) {
                return LABAN_CALTEXT_ERROR_FLAGS;
            }
            flags = (uint16_t)(flags * 10u + (uint8_t)(text[i] - '0'));
        }
        const uint8_t allowed = parser->version == 1 ? 0x0Fu : LABAN_CALIBRATION_ALL;
        if (length == 0 || (flags & (uint16_t)~allowed) != 0) {
            return LABAN_CALTEXT_ERROR_FLAGS;
        }
        parser->set.flags = (uint8_t)flags;
        return LABAN_CALTEXT_ERROR_NONE;
    }
    float value;
    const LabanNumberStatus status = LabanNumberRead(text, length, &value);
    if (status != LABAN_NUMBER_OK) {
        return status == LABAN_NUMBER_NOT_FINITE ? LABAN_CALTEXT_ERROR_NOT_FINITE : LABAN_CALTEXT_ERROR_NUMBER;
    }
    LabanCalibrationSetSetNumber(&parser->set, NumberIndex(parser, parser->field), value);
    return LABAN_CALTEXT_ERROR_NONE;
}

/* The bounds of LabanCalText.h, as keys (see Within), low and high, by kind of value. */
enum { BOUND_GYRO, BOUND_ACCEL, BOUND_MAG, BOUND_DIAGONAL, BOUND_CROSS, BOUND_DETERMINANT, BOUND_DECLINATION, BOUND_FIELD };
static const int32_t bounds[][2] LABAN_FLASH = {
    {-0x420BA05Cl, 0x420BA05Cl}, /* ±34.9066f rad/s: 2000 °/s */
    {-0x431CE80Al, 0x431CE80Al}, /* ±156.9064f m/s²: 16 g */
    {-0x444A8000l, 0x444A8000l}, /* ±810.0f µT: 8.1 Ga */
    {0x3F000000l, 0x40000000l},  /* 0.5f..2.0f */
    {-0x3F000000l, 0x3F000000l}, /* ±0.5f */
    {0x3E000000l, 0x41000000l},  /* 0.125f..8.0f */
    {-0x43340000l, 0x43340000l}, /* ±180.0f */
    {0, 0x447A0000l},            /* 0..1000.0f */
};

/* The float at `value` within bounds[kind]. A float's key is its order among all
 * finite floats as an int32 (-0 and +0 both 0): integer comparisons only. */
static bool Within(const void *const value, const uint8_t kind) {
    uint32_t bits;
    memcpy(&bits, value, sizeof bits);
    int32_t key = (int32_t)(bits & 0x7FFFFFFFul);
    if ((bits >> 31) != 0) {
        key = -key;
    }
    int32_t bound[2];
    for (uint8_t i = 0; i < sizeof bound; i++) {
        ((uint8_t *)bound)[i] = LABAN_FLASH_BYTE((const uint8_t *)bounds[kind] + i);
    }
    return key >= bound[0] && key <= bound[1];
}

/* The values of a complete line: the first bad one in the line's order (*number the
 * set's number at fault, or its matrix's first), or NONE. The set's floats are read
 * in their documented order (LabanCalibration.h): a sensor's offset (3) and matrix (9)
 * at 12 per sensor, number n the float n but for the soft iron's (both halves of the
 * symmetric matrix are checked, the same values), the declination float 36 (number
 * 33), the field 37 (number 34). */
static LabanCalTextError CheckValues(const LabanCalText *const parser, uint8_t *const number) {
    const uint8_t *const floats = (const uint8_t *)&parser->set;
    for (uint8_t f = 0; f < 38; f++) {
        const uint8_t sensor = (uint8_t)(f / 12u);
        const uint8_t place = (uint8_t)(f % 12u); /* 0..2 the offset, 3..11 the matrix */
        uint8_t kind = sensor; /* an offset's bounds */
        *number = f;
        if (sensor == 3) {
            kind = (uint8_t)(BOUND_DECLINATION + place);
            *number = (uint8_t)(33u + place);
        } else if (place >= 3u) {
            kind = (place - 3u) % 4u == 0 ? BOUND_DIAGONAL : BOUND_CROSS;
            *number = (uint8_t)(f - place + 3u);
        }
        if (!Within(floats + 4u * f, kind)) {
            return kind <= BOUND_MAG || kind >= BOUND_DECLINATION ? LABAN_CALTEXT_ERROR_RANGE
                                                                   : LABAN_CALTEXT_ERROR_MATRIX;
        }
        if (place == 11u) {
            /* a matrix a calibration can be: its determinant (LabanCalText.h) */
            LabanMatrix3 matrix;
            memcpy(&matrix, floats + 4u * (f - 8u), sizeof matrix);
            const float(*const m)[3] = matrix.m;
            float determinant = 0.0f;
            for (uint8_t i = 0; i < 3; i++) {
                const uint8_t a = (uint8_t)(i == 2 ? 0 : i + 1);
                const uint8_t b = (uint8_t)(i == 0 ? 2 : i - 1);
                determinant += m[0][i] * (m[1][a] * m[2][b] - m[1][b] * m[2][a]);
            }
            if (!Within(&determinant, BOUND_DETERMINANT)) {
                return LABAN_CALTEXT_ERROR_MATRIX;
            }
        }
    }
    return LABAN_CALTEXT_ERROR_NONE;
}

void LabanCalTextBegin(LabanCalText *const parser) {
    memset(parser, 0, sizeof *parser);
    LabanCalibrationSetDefaults(&parser->set);
    parser->phase = PHASE_START;
}

static uint8_t HexValue(const char c) {
    if (c >= '0' && c <= '9') {
        return (uint8_t)(c - '0');
    }
    const char lower = (char)(c | 0x20);
    return lower >= 'a' && lower <= 'f' ? (uint8_t)(lower - 'a' + 10) : 0xFFu;
}

LabanCalTextStatus LabanCalTextPush(LabanCalText *const parser, const char character) {
    if (parser->phase >= PHASE_DONE) {
        return LabanCalTextGetStatus(parser); /* swallowed, not counted */
    }
    if (parser->taken < 0xFFFFu) {
        parser->taken++;
    }
    if (character == '\r') {
        return LABAN_CALTEXT_MORE;
    }
    if (parser->phase == PHASE_START) {
        parser->phase = PHASE_FIELDS;
        if (character == '$') {
            return LABAN_CALTEXT_MORE;
        }
        if (character != 'L') {
            return Fail(parser, LABAN_CALTEXT_ERROR_START, 0);
        }
        if (parser->taken < 0xFFFFu) {
            parser->taken++; /* the '$' the caller took */
        }
    }
    const uint8_t fields = FieldCount(parser); /* before the checksum (38 until the version is read) */
    if (parser->phase == PHASE_CHECKSUM) {
        if (character == '\n' && parser->length == 2) {
            if (parser->checksum != parser->sum) {
                return Fail(parser, LABAN_CALTEXT_ERROR_CHECKSUM, fields);
            }
            uint8_t number;
            const LabanCalTextError error = CheckValues(parser, &number);
            if (error != LABAN_CALTEXT_ERROR_NONE) {
                return Fail(parser, error, FieldOfNumber(parser, number));
            }
            parser->phase = PHASE_DONE;
            return LABAN_CALTEXT_DONE;
        }
        const uint8_t digit = HexValue(character);
        if (digit == 0xFFu || parser->length == 2) {
            return Fail(parser, LABAN_CALTEXT_ERROR_NO_CHECKSUM, fields);
        }
        parser->checksum = (uint8_t)((parser->checksum << 4) | digit);
        parser->length++;
        return LABAN_CALTEXT_MORE;
    }
    /* PHASE_FIELDS: any fault in field 0 means the line is not "$LBCAL," at all. */
    const LabanCalTextError fault = parser->field == 0 ? LABAN_CALTEXT_ERROR_START : LABAN_CALTEXT_ERROR_NONE;
    if (character == ',' || character == '*') {
        const LabanCalTextError error = ReadField(parser);
        if (error != LABAN_CALTEXT_ERROR_NONE) {
            return Fail(parser, error, parser->field);
        }
        parser->length = 0;
        if (character == '*') {
            if (parser->field + 1u != fields) {
                return Fail(parser, fault ? fault : LABAN_CALTEXT_ERROR_TOO_FEW_FIELDS, parser->field);
            }
            parser->field++;
            parser->phase = PHASE_CHECKSUM;
            return LABAN_CALTEXT_MORE;
        }
        parser->sum ^= (uint8_t)character;
        parser->field++;
        if (parser->field >= FieldCount(parser)) {
            return Fail(parser, LABAN_CALTEXT_ERROR_TOO_MANY_FIELDS, parser->field);
        }
        return LABAN_CALTEXT_MORE;
    }
    if (character == '\n') {
        /* the end before the '*': every field there but no checksum, or fewer fields */
        return parser->field + 1u == fields
                   ? Fail(parser, LABAN_CALTEXT_ERROR_NO_CHECKSUM, fields)
                   : Fail(parser, fault ? fault : LABAN_CALTEXT_ERROR_TOO_FEW_FIELDS, parser->field);
    }
    if ((uint8_t)character < 0x20u || (uint8_t)character > 0x7Eu || character == '$') {
        return Fail(parser, fault ? fault : LABAN_CALTEXT_ERROR_CHARACTER, parser->field);
    }
    if (parser->length == LABAN_CALTEXT_FIELD_MAX) {
        return Fail(parser, fault ? fault : LABAN_CALTEXT_ERROR_FIELD_TOO_LONG, parser->field);
    }
    parser->sum ^= (uint8_t)character;
    parser->text[parser->length++] = character;
    return LABAN_CALTEXT_MORE;
}

LabanCalTextStatus LabanCalTextGetStatus(const LabanCalText *const parser) {
    return parser->phase == PHASE_DONE ? LABAN_CALTEXT_DONE
                                       : (parser->phase == PHASE_ERROR ? LABAN_CALTEXT_ERROR : LABAN_CALTEXT_MORE);
}

uint16_t LabanCalTextGetTaken(const LabanCalText *const parser) { return parser->taken; }

LabanCalTextError LabanCalTextGetError(const LabanCalText *const parser) {
    return (LabanCalTextError)parser->error;
}

uint8_t LabanCalTextGetErrorField(const LabanCalText *const parser) {
    return parser->phase == PHASE_ERROR ? parser->field : 0u;
}

uint8_t LabanCalTextGetVersion(const LabanCalText *const parser) { return parser->version; }

const LabanCalibrationSet *LabanCalTextGetSet(const LabanCalText *const parser) {
    return parser->phase == PHASE_DONE ? &parser->set : NULL;
}
