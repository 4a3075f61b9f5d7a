/**
 * @file LabanCalText.c
 * @brief The `$LBCAL` line, one character at a time.
 */
#include "LabanCalText.h"

#include <string.h>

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

static bool Within(const float value, const float low, const float high) { return value >= low && value <= high; }

/* A matrix a calibration can be (LabanCalText.h says why these bounds). */
static bool MatrixUsable(const LabanMatrix3 *const matrix) {
    const float(*const m)[3] = matrix->m;
    for (uint8_t i = 0; i < 3; i++) {
        for (uint8_t j = 0; j < 3; j++) {
            if (!(i == j ? Within(m[i][j], 0.5f, 2.0f) : Within(m[i][j], -0.5f, 0.5f))) {
                return false;
            }
        }
    }
    const float determinant = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                              m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                              m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    return Within(determinant, 0.125f, 8.0f);
}

/* The values of a complete line, in the line's order: the first bad one, or NONE. */
static LabanCalTextError CheckValues(LabanCalText *const parser, uint8_t *const field) {
    const LabanCalibrationSet *const set = &parser->set;
    for (uint8_t s = 0; s < 3; s++) {
        const LabanSensorCalibration *const sensor =
            s == 0 ? &set->gyroscope : (s == 1 ? &set->accelerometer : &set->magnetometer);
        /* Largest full scales: 2000 °/s in rad/s, 16 g in m/s², 8.1 Ga in µT (no
         * table: a constant array would sit in the AVR's RAM). */
        const float limit = s == 0 ? 34.9066f : (s == 1 ? 156.9064f : 810.0f);
        const uint8_t first = (uint8_t)(12u * s); /* the sensor's first number */
        for (uint8_t i = 0; i < 3; i++) {
            if (!Within(LabanCalibrationSetGetNumber(set, (uint8_t)(first + i)), -limit, limit)) {
                *field = FieldOfNumber(parser, (uint8_t)(first + i));
                return LABAN_CALTEXT_ERROR_RANGE;
            }
        }
        if (!MatrixUsable(&sensor->matrix)) {
            *field = FieldOfNumber(parser, (uint8_t)(first + 3u));
            return LABAN_CALTEXT_ERROR_MATRIX;
        }
    }
    if (!Within(set->declinationDeg, -180.0f, 180.0f)) {
        *field = FieldOfNumber(parser, 33);
        return LABAN_CALTEXT_ERROR_RANGE;
    }
    if (!Within(set->fieldUt, 0.0f, 1000.0f)) {
        *field = FieldOfNumber(parser, 34);
        return LABAN_CALTEXT_ERROR_RANGE;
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
            uint8_t field = fields;
            const LabanCalTextError error =
                parser->checksum != parser->sum ? LABAN_CALTEXT_ERROR_CHECKSUM : CheckValues(parser, &field);
            if (error != LABAN_CALTEXT_ERROR_NONE) {
                return Fail(parser, error, field);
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
