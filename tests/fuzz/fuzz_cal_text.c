/*
 * libFuzzer harness: the `$LBCAL` upload parser (LabanCalText), fed a line one byte
 * at a time as the board receives it. Checked on every input:
 *   - the status: MORE until DONE or ERROR, which then stay, with the count of
 *     characters taken frozen; GetStatus agrees with the last Push;
 *   - every refusal has a reason (an error code of LabanCalText.h, not NONE) and names
 *     a field of the line;
 *   - an accepted line is what docs/calibration.md describes, checked here from its
 *     bytes ("$LBCAL,", version 1 or 2, its number of fields, `*HH` the textbook XOR
 *     of the bytes between '$' and '*', the '\n' that ended it), and its values are
 *     finite and within the documented ranges;
 *   - an accepted set written again as a version-2 line (9 significant digits, the
 *     float32 exactly) is accepted again with the same bits.
 *
 * Input: one byte of options (bit 0: write the right checksum into the line first, so
 * that the fuzzer reaches the value checks; bit 1: leave out the '$', as a caller that
 * took it does), then the line.
 */
#include <math.h>
#include <string.h>

#include "LabanCalText.h"
#include "LabanFuzz.h"

#define LINE_MAX 4096

static LabanCalTextStatus Feed(LabanCalText *const parser, const char *const text, const size_t length,
                               size_t *const used) {
    LabanCalTextStatus status = LabanCalTextGetStatus(parser);
    FUZZ_CHECK(status == LABAN_CALTEXT_MORE);
    uint16_t frozen = 0;
    for (size_t index = 0; index < length; index++) {
        const LabanCalTextStatus next = LabanCalTextPush(parser, text[index]);
        FUZZ_CHECK(next == LabanCalTextGetStatus(parser));
        if (status != LABAN_CALTEXT_MORE) {
            FUZZ_CHECK(next == status && LabanCalTextGetTaken(parser) == frozen); /* DONE and ERROR stay */
            continue;
        }
        status = next;
        if (status != LABAN_CALTEXT_MORE) {
            frozen = LabanCalTextGetTaken(parser);
            *used = index + 1;
        }
    }
    if (status == LABAN_CALTEXT_MORE) {
        *used = length;
    }
    return status;
}

/* The set's numbers within the ranges of LabanCalText.h. */
static void CheckValues(const LabanCalibrationSet *const set) {
    const LabanSensorCalibration *const parts[3] = {&set->gyroscope, &set->accelerometer, &set->magnetometer};
    const float offsets[3] = {34.9066f, 156.9064f, 810.0f};
    for (int p = 0; p < 3; p++) {
        const float offset[3] = {parts[p]->offset.x, parts[p]->offset.y, parts[p]->offset.z};
        double m[3][3];
        for (int i = 0; i < 3; i++) {
            FUZZ_CHECK(isfinite(offset[i]) && fabsf(offset[i]) <= offsets[p]);
            for (int j = 0; j < 3; j++) {
                const float value = parts[p]->matrix.m[i][j];
                FUZZ_CHECK(isfinite(value));
                FUZZ_CHECK(i == j ? (value >= 0.5f && value <= 2.0f) : fabsf(value) <= 0.5f);
                m[i][j] = (double)value;
            }
        }
        const double determinant = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                                   m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                                   m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        FUZZ_CHECK(determinant >= 0.125 * (1.0 - 1e-5) && determinant <= 8.0 * (1.0 + 1e-5));
    }
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            FUZZ_CHECK(set->magnetometer.matrix.m[i][j] == set->magnetometer.matrix.m[j][i]); /* symmetric */
        }
    }
    FUZZ_CHECK(isfinite(set->declinationDeg) && fabsf(set->declinationDeg) <= 180.0f);
    FUZZ_CHECK(isfinite(set->fieldUt) && set->fieldUt >= 0.0f && set->fieldUt <= 1000.0f);
    FUZZ_CHECK((set->flags & ~LABAN_CALIBRATION_ALL) == 0);
}

/* The bytes of an accepted line: "$LBCAL,<1|2>,", its commas, "*HH" and '\n'. */
static void CheckAcceptedLine(const char *const text, const size_t length, const uint8_t version) {
    char line[LINE_MAX];
    size_t n = 0;
    for (size_t i = 0; i < length; i++) {
        if (text[i] != '\r') {
            line[n++] = text[i];
        }
    }
    const size_t start = line[0] == '$' ? 1 : 0;
    FUZZ_CHECK(n >= start + 10 && memcmp(line + start, "LBCAL,", 6) == 0);
    FUZZ_CHECK(line[start + 6] == (char)('0' + version) && line[start + 7] == ',');
    FUZZ_CHECK(line[n - 1] == '\n' && line[n - 4] == '*');
    size_t commas = 0;
    for (size_t i = start; i < n - 4; i++) {
        FUZZ_CHECK(line[i] >= 0x20 && line[i] <= 0x7E && line[i] != '$' && line[i] != '*');
        commas += line[i] == ',';
    }
    FUZZ_CHECK(commas == (version == 1 ? 28u : 37u));
    char hex[3];
    snprintf(hex, sizeof hex, "%02X", (unsigned)LabanFuzzXor(line + start, n - 4 - start));
    FUZZ_CHECK((line[n - 3] | 0x20) == (hex[0] | 0x20) && (line[n - 2] | 0x20) == (hex[1] | 0x20));
}

/* The set as a version-2 line, read again: the same bits. */
static void CheckReparse(const LabanCalibrationSet *const set) {
    char line[LINE_MAX];
    int n = snprintf(line, sizeof line, "$LBCAL,2,%u", (unsigned)set->flags);
    for (uint8_t i = 0; i < LABAN_CALIBRATION_NUMBERS; i++) {
        n += snprintf(line + n, sizeof line - (size_t)n, ",%.9g", (double)LabanCalibrationSetGetNumber(set, i));
    }
    n += snprintf(line + n, sizeof line - (size_t)n, "*%02X\r\n", (unsigned)LabanFuzzXor(line + 1, (size_t)n - 1));
    LabanCalText again;
    LabanCalTextBegin(&again);
    size_t used = 0;
    FUZZ_CHECK(Feed(&again, line, (size_t)n, &used) == LABAN_CALTEXT_DONE && used == (size_t)n);
    const LabanCalibrationSet *const back = LabanCalTextGetSet(&again);
    FUZZ_CHECK(back != NULL && back->flags == set->flags);
    FUZZ_CHECK(memcmp(back, set, LABAN_CALIBRATION_FLOATS * sizeof(float)) == 0);
}

int LLVMFuzzerTestOneInput(const uint8_t *const data, const size_t size) {
    if (size == 0 || size > LINE_MAX) {
        return 0;
    }
    char text[LINE_MAX];
    size_t length = size - 1;
    memcpy(text, data + 1, length);
    if (data[0] & 1u) {
        LabanFuzzFixChecksums(text, length);
    }
    const char *line = text;
    if ((data[0] & 2u) && length > 0 && text[0] == '$') {
        line++, length--;
    }
    LabanCalText parser;
    LabanCalTextBegin(&parser);
    FUZZ_CHECK(LabanCalTextGetSet(&parser) == NULL && LabanCalTextGetError(&parser) == LABAN_CALTEXT_ERROR_NONE);
    size_t used = 0;
    const LabanCalTextStatus status = Feed(&parser, line, length, &used);
    const LabanCalTextError error = LabanCalTextGetError(&parser);
    /* The '$' a caller took is counted as taken: one more than pushed. */
    FUZZ_CHECK(LabanCalTextGetTaken(&parser) <= used + 1);
    if (status == LABAN_CALTEXT_MORE) {
        FUZZ_CHECK(error == LABAN_CALTEXT_ERROR_NONE && LabanCalTextGetSet(&parser) == NULL);
        return 0;
    }
    if (status == LABAN_CALTEXT_ERROR) {
        FUZZ_CHECK(error > LABAN_CALTEXT_ERROR_NONE && error <= LABAN_CALTEXT_ERROR_MATRIX);
        FUZZ_CHECK(LabanCalTextGetErrorField(&parser) <= 3 + LABAN_CALIBRATION_NUMBERS);
        FUZZ_CHECK(LabanCalTextGetSet(&parser) == NULL);
        return 0;
    }
    FUZZ_CHECK(status == LABAN_CALTEXT_DONE && error == LABAN_CALTEXT_ERROR_NONE);
    const uint8_t version = LabanCalTextGetVersion(&parser);
    FUZZ_CHECK(version == 1 || version == 2);
    CheckAcceptedLine(line, used, version);
    const LabanCalibrationSet *const set = LabanCalTextGetSet(&parser);
    FUZZ_CHECK(set != NULL);
    CheckValues(set);
    CheckReparse(set);
    return 0;
}
