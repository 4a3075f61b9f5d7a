/* LabanCalText: lines written from random sets read back bit for bit (version 2 and
 * version 1, with and without the '$', \r\n or \n), the line of docs/calibration.md,
 * and every error at the field it names; an error or a result stays until Begin. */
#include <string.h>

#include "LabanCalText.h"
#include "LabanNumber.h"
#include "LabanTest.h"

#define LINE_SIZE 800

static uint8_t Xor(const char *const body, const size_t length) {
    uint8_t sum = 0;
    for (size_t i = 0; i < length; i++) {
        sum ^= (uint8_t)body[i];
    }
    return sum;
}

/* Fields joined by ',' after the '$', then "*HH" and the ending. */
static void Join(char fields[][40], const int count, const char *const ending, char *const line) {
    size_t length = 0;
    line[length++] = '$';
    for (int i = 0; i < count; i++) {
        if (i > 0) {
            line[length++] = ',';
        }
        const size_t size = strlen(fields[i]);
        memcpy(line + length, fields[i], size);
        length += size;
    }
    snprintf(line + length, LINE_SIZE - length, "*%02X%s", (unsigned)Xor(line + 1, length - 1), ending);
}

/* The line's fields for a set: version 2, or 1 (no gyroscope matrix). */
static int Fields(const LabanCalibrationSet *const set, const int version, char fields[][40]) {
    int count = 0;
    snprintf(fields[count++], 40, "LBCAL");
    snprintf(fields[count++], 40, "%d", version);
    snprintf(fields[count++], 40, "%u", (unsigned)set->flags);
    for (uint8_t i = 0; i < LABAN_CALIBRATION_NUMBERS; i++) {
        if (version == 1 && i >= 3 && i < 12) {
            continue;
        }
        /* 9 significant digits: the float32 again, read correctly rounded */
        snprintf(fields[count++], 40, "%.9g", (double)LabanCalibrationSetGetNumber(set, i));
    }
    return count;
}

static LabanCalTextStatus Feed(LabanCalText *const parser, const char *const text) {
    LabanCalTextStatus status = LabanCalTextGetStatus(parser);
    for (const char *c = text; *c != '\0'; c++) {
        const LabanCalTextStatus next = LabanCalTextPush(parser, *c);
        CHECK(status == LABAN_CALTEXT_MORE || next == status); /* DONE and ERROR stay */
        status = next;
    }
    return status;
}

static bool SameBits(const float a, const float b) { return memcmp(&a, &b, sizeof a) == 0; }

static LabanCalibrationSet RandomSet(LabanTestRandom *const random) {
    LabanCalibrationSet set;
    LabanCalibrationSetDefaults(&set);
    set.flags = (uint8_t)LabanTestUniform(random, 0, 32);
    for (uint8_t i = 0; i < LABAN_CALIBRATION_NUMBERS; i++) {
        float value;
        if (i < 3) {
            value = (float)LabanTestUniform(random, -0.35, 0.35); /* rad/s */
        } else if (i < 12 || (i >= 15 && i < 24) || (i >= 27 && i < 33)) {
            const bool diagonal = (i < 12 && (i - 3) % 4 == 0) || (i >= 15 && i < 24 && (i - 15) % 4 == 0) ||
                                  i == 27 || i == 30 || i == 32;
            value = (float)(diagonal ? LabanTestUniform(random, 0.8, 1.25) : LabanTestUniform(random, -0.05, 0.05));
            if (!diagonal && LabanTestUniform(random, 0, 1) < 0.2) {
                value = (float)LabanTestUniform(random, -1e-5, 1e-5); /* tiny cross terms */
            }
        } else if (i < 15) {
            value = (float)LabanTestUniform(random, -2.0, 2.0); /* m/s² */
        } else if (i < 27) {
            value = (float)LabanTestUniform(random, -200.0, 200.0); /* µT */
        } else if (i == 33) {
            value = (float)LabanTestUniform(random, -180.0, 180.0);
        } else {
            value = (float)LabanTestUniform(random, 20.0, 70.0);
        }
        LabanCalibrationSetSetNumber(&set, i, value);
    }
    return set;
}

static void TestRoundTrip(void) {
    LabanTestRandom random = {0x1234567887654321ull};
    char fields[64][40];
    char line[LINE_SIZE];
    for (int trial = 0; trial < 2000; trial++) {
        LabanCalibrationSet set = RandomSet(&random);
        const int version = trial % 4 == 3 ? 1 : 2;
        if (version == 1) {
            set.flags &= 0x0F;
            set.gyroscope.matrix = LabanSensorCalibrationIdentity.matrix;
        }
        Join(fields, Fields(&set, version, fields), trial % 2 == 0 ? "\r\n" : "\n", line);
        LabanCalText parser;
        LabanCalTextBegin(&parser);
        CHECK(LabanCalTextGetSet(&parser) == NULL);
        /* without the '$' every other time: the '$' still counted */
        const LabanCalTextStatus status = Feed(&parser, trial % 3 == 0 ? line + 1 : line);
        CHECK(status == LABAN_CALTEXT_DONE);
        CHECK(LabanCalTextGetTaken(&parser) == strlen(line));
        CHECK(LabanCalTextGetVersion(&parser) == version);
        CHECK(LabanCalTextGetError(&parser) == LABAN_CALTEXT_ERROR_NONE);
        const LabanCalibrationSet *const back = LabanCalTextGetSet(&parser);
        CHECK(back != NULL);
        if (back == NULL) {
            continue;
        }
        CHECK(back->flags == set.flags);
        for (uint8_t i = 0; i < LABAN_CALIBRATION_NUMBERS; i++) {
            CHECK(SameBits(LabanCalibrationSetGetNumber(back, i), LabanCalibrationSetGetNumber(&set, i)));
        }
        CHECK(memcmp(&back->magnetometer, &set.magnetometer, sizeof set.magnetometer) == 0); /* symmetric */
        CHECK(memcmp(&back->gyroscope, &set.gyroscope, sizeof set.gyroscope) == 0);
        CHECK(memcmp(&back->accelerometer, &set.accelerometer, sizeof set.accelerometer) == 0);
        CHECK(Feed(&parser, "junk\n") == LABAN_CALTEXT_DONE); /* stays DONE until Begin */
        CHECK(LabanCalTextGetTaken(&parser) == strlen(line));
    }
}

static void TestDocumentedLine(void) {
    /* docs/calibration.md's example, as Calibration.upload_line writes it (.7g) */
    const char *const numbers =
        "0.0877,-0.0316,-0.0294,1.0268,0.0188,-0.0203,-0.0073,1.0119,0.0021,0.0065,0.0136,1.0036,"
        "0.578,-0.222,-0.272,1.0237,-0.0106,0.0043,-0.0106,1.0253,-0.0039,0.0043,-0.0039,1.0264,"
        "-13.64,8.9,6.89,0.9827,-0.0156,0.0054,0.9599,-0.0032,0.8898,-1.738,45.7";
    char body[LINE_SIZE / 2];
    char line[LINE_SIZE];
    snprintf(body, sizeof body, "LBCAL,2,31,%s", numbers);
    snprintf(line, sizeof line, "$%s*%02X\r\n", body, Xor(body, strlen(body)));
    LabanCalText parser;
    LabanCalTextBegin(&parser);
    CHECK(Feed(&parser, line) == LABAN_CALTEXT_DONE);
    const LabanCalibrationSet *const set = LabanCalTextGetSet(&parser);
    CHECK(set != NULL && set->flags == 31);
    if (set == NULL) {
        return;
    }
    CHECK(set->gyroscope.offset.x == 0.0877f && set->gyroscope.matrix.m[1][0] == -0.0073f);
    CHECK(set->accelerometer.matrix.m[2][2] == 1.0264f && set->magnetometer.offset.y == 8.9f);
    CHECK(set->magnetometer.matrix.m[0][1] == -0.0156f && set->magnetometer.matrix.m[1][0] == -0.0156f);
    CHECK(set->magnetometer.matrix.m[2][1] == -0.0032f && set->magnetometer.matrix.m[2][2] == 0.8898f);
    CHECK(set->declinationDeg == -1.738f && set->fieldUt == 45.7f);
    /* lower-case hexadecimal is taken too */
    snprintf(line, sizeof line, "$%s*%02x\n", body, Xor(body, strlen(body)));
    LabanCalTextBegin(&parser);
    CHECK(Feed(&parser, line) == LABAN_CALTEXT_DONE);
}

/* A good line of `version` with field `field` replaced by `text` (or removed, NULL),
 * or an extra field at the end (field == count). */
static void Mutated(const int version, const int field, const char *const text, char *const line) {
    LabanCalibrationSet set;
    LabanCalibrationSetDefaults(&set);
    set.flags = 7;
    set.declinationDeg = -1.5f;
    set.fieldUt = 45.0f;
    char fields[64][40];
    int count = Fields(&set, version, fields);
    if (field == count) {
        snprintf(fields[count++], 40, "%s", text);
    } else if (text == NULL) {
        memmove(fields[field], fields[field + 1], (size_t)(count - field - 1) * 40);
        count--;
    } else {
        snprintf(fields[field], 40, "%s", text);
    }
    Join(fields, count, "\r\n", line);
}

static void ExpectError(const char *const line, const LabanCalTextError error, const int field, const char *const what) {
    LabanCalText parser;
    LabanCalTextBegin(&parser);
    const LabanCalTextStatus status = Feed(&parser, line);
    if (status != LABAN_CALTEXT_ERROR || LabanCalTextGetError(&parser) != error ||
        LabanCalTextGetErrorField(&parser) != field) {
        fprintf(stderr, "%s: status %d error %d field %d, expected error %d field %d\n  %s", what, (int)status,
                (int)LabanCalTextGetError(&parser), (int)LabanCalTextGetErrorField(&parser), (int)error, field, line);
    }
    CHECK(status == LABAN_CALTEXT_ERROR);
    CHECK(LabanCalTextGetError(&parser) == error);
    CHECK(LabanCalTextGetErrorField(&parser) == field);
    CHECK(LabanCalTextGetSet(&parser) == NULL);
    CHECK(LabanCalTextGetTaken(&parser) <= strlen(line)); /* up to the fault; the rest swallowed */
    CHECK(Feed(&parser, "$LBCAL,2,0\n") == LABAN_CALTEXT_ERROR && LabanCalTextGetError(&parser) == error);
}

static void TestErrors(void) {
    char line[LINE_SIZE];
    ExpectError("\n", LABAN_CALTEXT_ERROR_START, 0, "empty line");
    ExpectError("$\n", LABAN_CALTEXT_ERROR_START, 0, "a lone $");
    ExpectError("#LBCAL,2\n", LABAN_CALTEXT_ERROR_START, 0, "no $");
    ExpectError("$LBCFG,2,0\n", LABAN_CALTEXT_ERROR_START, 0, "another command");
    {
        LabanCalText parser;
        LabanCalTextBegin(&parser);
        Feed(&parser, "$LBCFG,2,0\n");
        CHECK(LabanCalTextGetTaken(&parser) == 7); /* the ',' that ended "LBCFG" */
    }
    ExpectError("$LBCALIBRATE,2\n", LABAN_CALTEXT_ERROR_START, 0, "a longer tag");
    ExpectError("$LBCA\n", LABAN_CALTEXT_ERROR_START, 0, "cut in the tag");
    Mutated(2, 1, "3", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_VERSION, 1, "version 3");
    Mutated(2, 1, "02", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_VERSION, 1, "version 02");
    Mutated(2, 2, "32", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_FLAGS, 2, "flags 32");
    Mutated(1, 2, "16", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_FLAGS, 2, "flags 16 in version 1");
    Mutated(2, 2, "", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_FLAGS, 2, "no flags");
    Mutated(2, 2, "1e1", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_FLAGS, 2, "flags 1e1");
    Mutated(2, 2, "99999", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_FLAGS, 2, "flags 99999");
    Mutated(2, 15, "1.2.3", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_NUMBER, 15, "a bad number");
    Mutated(2, 4, "", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_NUMBER, 4, "an empty number");
    Mutated(2, 20, " 1", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_NUMBER, 20, "a space");
    Mutated(2, 5, "nan", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_NOT_FINITE, 5, "nan");
    Mutated(2, 37, "1e39", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_NOT_FINITE, 37, "1e39");
    Mutated(2, 6, "1.000000000000001", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_FIELD_TOO_LONG, 6, "a 17-character field");
    Mutated(2, 6, "1.00000000000001", line); /* 16: taken */
    LabanCalText parser;
    LabanCalTextBegin(&parser);
    CHECK(Feed(&parser, line) == LABAN_CALTEXT_DONE);
    Mutated(2, 10, NULL, line);
    ExpectError(line, LABAN_CALTEXT_ERROR_TOO_FEW_FIELDS, 36, "a field missing");
    ExpectError("$LBCAL,2,31,1.5\n", LABAN_CALTEXT_ERROR_TOO_FEW_FIELDS, 3, "cut short");
    ExpectError("$LBCAL,2,31,1.5,\n", LABAN_CALTEXT_ERROR_TOO_FEW_FIELDS, 4, "cut short after a comma");
    Mutated(2, 38, "1", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_TOO_MANY_FIELDS, 38, "a field too many");
    Mutated(1, 29, "1", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_TOO_MANY_FIELDS, 29, "version 1 with a field too many");
    Mutated(2, 10, "1\t", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_CHARACTER, 10, "a tab");
    Mutated(2, 11, "$1", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_CHARACTER, 11, "a $ in the line");
    Mutated(2, 12, "1\x80", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_CHARACTER, 12, "a byte above 0x7E");
    ExpectError("$LB\x01", LABAN_CALTEXT_ERROR_START, 0, "a control character in the tag");

    /* the checksum */
    Mutated(2, 3, "0", line);
    char *const star = strchr(line, '*');
    const char good[3] = {star[1], star[2], '\0'};
    star[1] = star[1] == '0' ? '1' : '0';
    ExpectError(line, LABAN_CALTEXT_ERROR_CHECKSUM, 38, "a wrong checksum");
    star[1] = good[0];
    star[2] = (char)(good[1] | 0x20) == good[1] ? good[1] : (char)(good[1] | 0x20); /* case does not matter */
    LabanCalTextBegin(&parser);
    CHECK(Feed(&parser, line) == LABAN_CALTEXT_DONE);
    strcpy(star, "\r\n");
    ExpectError(line, LABAN_CALTEXT_ERROR_NO_CHECKSUM, 38, "no checksum");
    strcpy(star, "*4\n");
    ExpectError(line, LABAN_CALTEXT_ERROR_NO_CHECKSUM, 38, "one digit");
    strcpy(star, "*4G\n");
    ExpectError(line, LABAN_CALTEXT_ERROR_NO_CHECKSUM, 38, "not hexadecimal");
    strcpy(star, "*");
    strcat(star, good);
    strcat(star, "0\n");
    ExpectError(line, LABAN_CALTEXT_ERROR_NO_CHECKSUM, 38, "three digits");
    strcpy(star, "*");
    strcat(star, good);
    strcat(star, ",\n");
    ExpectError(line, LABAN_CALTEXT_ERROR_NO_CHECKSUM, 38, "something after the checksum");
    Mutated(2, 3, "1,2", line); /* one number too many inside the line */
    ExpectError(line, LABAN_CALTEXT_ERROR_TOO_MANY_FIELDS, 38, "an extra comma");

    /* values */
    Mutated(2, 36, "180.5", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_RANGE, 36, "declination 180.5");
    Mutated(2, 36, "-180", line);
    LabanCalTextBegin(&parser);
    CHECK(Feed(&parser, line) == LABAN_CALTEXT_DONE);
    Mutated(2, 37, "-1", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_RANGE, 37, "a negative field");
    Mutated(2, 5, "40", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_RANGE, 5, "a gyroscope bias beyond 2000 deg/s");
    Mutated(2, 16, "-160", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_RANGE, 16, "an accelerometer offset beyond 16 g");
    Mutated(2, 27, "900", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_RANGE, 27, "hard iron beyond 8.1 Ga");
    Mutated(2, 18, "2.5", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_MATRIX, 18, "an accelerometer scale of 2.5");
    Mutated(2, 7, "0.6", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_MATRIX, 6, "a gyroscope cross term of 0.6");
    Mutated(2, 30, "-1", line);
    ExpectError(line, LABAN_CALTEXT_ERROR_MATRIX, 30, "a mirrored soft iron");
    Mutated(2, 31, "0.5", line); /* a01 = 0.5 with a00 = a11 = 1: fine, det 0.75 */
    LabanCalTextBegin(&parser);
    CHECK(Feed(&parser, line) == LABAN_CALTEXT_DONE);
    {
        /* determinant alone: rows (0.5 0.5 0) (0.5 0.5 0) (0 0 1) is singular */
        LabanCalibrationSet set;
        LabanCalibrationSetDefaults(&set);
        set.accelerometer.matrix = (LabanMatrix3){{{0.5f, 0.5f, 0.0f}, {0.5f, 0.5f, 0.0f}, {0.0f, 0.0f, 1.0f}}};
        char fields[64][40];
        Join(fields, Fields(&set, 2, fields), "\n", line);
        ExpectError(line, LABAN_CALTEXT_ERROR_MATRIX, 18, "a singular accelerometer matrix");
    }
}

static void TestSize(void) {
    printf("sizeof(LabanCalText) = %u bytes on this host (LabanCalibrationSet %u)\n", (unsigned)sizeof(LabanCalText),
           (unsigned)sizeof(LabanCalibrationSet));
    CHECK(sizeof(LabanCalText) < 200);
}

int main(void) {
    TestRoundTrip();
    TestDocumentedLine();
    TestErrors();
    TestSize();
    return LabanTestFinish("test_cal_text");
}
