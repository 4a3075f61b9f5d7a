/*
 * libFuzzer harness: LabanNumberRead, the decimal reader behind every number a command
 * or the `$LBCAL` line carries, against the C library. A text the grammar of
 * LabanNumber.h admits must give OK and a float within one float32 step of strtof's
 * (the header's promise), or NOT_FINITE when strtod says it is beyond the float32
 * range; "nan" and "inf" give NOT_FINITE; every other text gives SYNTAX. A number
 * read is written back with 9 significant digits (enough to name every float32) and
 * must read back to the same bits. The grammar is checked here independently.
 *
 * Input: the text itself (at most 1000 bytes: the reader's 2000-place limit is then
 * never reached, see LabanNumber.h).
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "LabanFuzz.h"
#include "LabanNumber.h"

static bool Digit(const char c) { return c >= '0' && c <= '9'; }

/* [+|-] (digits [. [digits]] | . digits) [(e|E) [+|-] digits], the whole text. */
static bool Grammar(const char *const text, const size_t length) {
    size_t i = 0;
    if (i < length && (text[i] == '+' || text[i] == '-')) i++;
    size_t digits = 0;
    while (i < length && Digit(text[i])) i++, digits++;
    if (i < length && text[i] == '.') {
        i++;
        while (i < length && Digit(text[i])) i++, digits++;
    }
    if (digits == 0) return false;
    if (i < length && (text[i] == 'e' || text[i] == 'E')) {
        i++;
        if (i < length && (text[i] == '+' || text[i] == '-')) i++;
        size_t exponent = 0;
        while (i < length && Digit(text[i])) i++, exponent++;
        if (exponent == 0) return false;
    }
    return i == length;
}

static bool NotANumberWord(const char *text, size_t length) {
    if (length > 0 && (text[0] == '+' || text[0] == '-')) text++, length--;
    if (length != 3) return false;
    char word[4] = {0};
    for (size_t i = 0; i < 3; i++) word[i] = (char)(text[i] | 0x20);
    return strcmp(word, "nan") == 0 || strcmp(word, "inf") == 0;
}

static uint32_t Bits(const float value) {
    uint32_t bits;
    memcpy(&bits, &value, sizeof bits);
    return bits;
}

int LLVMFuzzerTestOneInput(const uint8_t *const data, const size_t size) {
    if (size > 1000) {
        return 0;
    }
    char text[1001];
    memcpy(text, data, size);
    text[size] = '\0';
    float value = 12345.0f;
    const LabanNumberStatus status = LabanNumberRead(text, size, &value);
    FUZZ_CHECK(status == LABAN_NUMBER_OK || status == LABAN_NUMBER_SYNTAX || status == LABAN_NUMBER_NOT_FINITE);
    FUZZ_CHECK(LabanNumberParse(text, size, &(float){0.0f}) == (status == LABAN_NUMBER_OK));
    if (NotANumberWord(text, size)) {
        FUZZ_CHECK(status == LABAN_NUMBER_NOT_FINITE);
        return 0;
    }
    if (!Grammar(text, size) || memchr(text, '\0', size) != NULL) {
        FUZZ_CHECK(status == LABAN_NUMBER_SYNTAX);
        FUZZ_CHECK(value == 12345.0f); /* written only on OK */
        return 0;
    }
    /* The text is a decimal number: the C library reads it too. */
    const double wide = strtod(text, NULL);
    const float reference = strtof(text, NULL);
    if (fabs(wide) > (double)FLT_MAX * (1.0 + 0x1p-23)) {
        FUZZ_CHECK(status == LABAN_NUMBER_NOT_FINITE);
        return 0;
    }
    if (fabs(wide) > (double)FLT_MAX) {
        FUZZ_CHECK(status != LABAN_NUMBER_SYNTAX); /* the last half step: either is within a step */
        return 0;
    }
    FUZZ_CHECK(status == LABAN_NUMBER_OK);
    FUZZ_CHECK(isfinite(value));
    FUZZ_CHECK(signbit(value) == signbit(reference) || value == 0.0f || reference == 0.0f);
    FUZZ_CHECK(value == reference || nextafterf(value, reference) == reference);
    /* Written with 9 significant digits, it reads back to the same bits. */
    char again[32];
    const int written = snprintf(again, sizeof again, "%.9g", (double)value);
    FUZZ_CHECK(written > 0 && (size_t)written < sizeof again);
    float back = 0.0f;
    FUZZ_CHECK(LabanNumberRead(again, (size_t)written, &back) == LABAN_NUMBER_OK);
    FUZZ_CHECK(Bits(back) == Bits(value));
    return 0;
}
