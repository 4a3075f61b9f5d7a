/**
 * @file LabanNumber.h
 * @brief Decimal text to float32 and back, and integers to text, without printf,
 *        scanf or strtod (avr-libc's are large and its printf prints no float by
 *        default).
 *
 * Unit-free: a number is read and written as it is, in whatever unit its caller
 * gives it. Text is ASCII; nothing here needs a terminating NUL on input.
 *
 * Reading keeps the first 19 significant digits (more are cut, the cut ones kept as a
 * sticky bit) and scales them by the power of ten in 64-bit integer arithmetic (bytes
 * on the stack, no float operation): every target computes the same bits, which the
 * calibration's fingerprint (LabanCalStore.h) relies on (tests/python/
 * test_number_parity.py holds the host and the ATmega328P to it). The result, for
 * every input, subnormals included, is within one float32 step of the correctly
 * rounded value (C's strtof; Python's numpy.float32(text), which reads through a
 * double, agrees but for rare double roundings), and is that value unless the text
 * lies within 2^-49 of its magnitude of a half-way point between two float32, which
 * no test has met (tests/c/test_number.c counts it over 270,000 seeded random texts
 * of 3 to 20 digits). Writing a fixed-point number works on the float's exact value
 * the same way and is exact.
 *
 * Output. Every Format function writes its characters and a terminating NUL and
 * returns the number of characters (NUL not counted); when they do not fit in
 * `capacity` bytes (the NUL included), or the value cannot be written, it returns 0
 * and leaves `out` as "" (when capacity >= 1).
 */
#ifndef LABAN_NUMBER_H
#define LABAN_NUMBER_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "LabanConfig.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Characters LabanNumberFormatFixed writes at most ("-2.147483647"; NUL not counted). */
#define LABAN_NUMBER_FIXED_MAX 12
/** Decimals LabanNumberFormatFixed takes at most. */
#define LABAN_NUMBER_DECIMALS_MAX 9
/** Characters of a uint32 at most ("4294967295"). */
#define LABAN_NUMBER_UINT32_MAX 10

/** What reading a number found. */
typedef enum LABAN_ENUM {
    LABAN_NUMBER_OK = 0,     /**< a finite number */
    LABAN_NUMBER_SYNTAX,     /**< not a decimal number: empty, junk, a sign or point alone, spaces */
    LABAN_NUMBER_NOT_FINITE, /**< "nan", "inf" (any case, signed), or beyond ±3.4028235e38 */
} LabanNumberStatus;

/**
 * Reads `length` characters as one decimal number:
 *   [+|-] digits [. [digits]] [(e|E) [+|-] digits]   or   [+|-] . digits [exponent]
 * and nothing else (no spaces, no hexadecimal, no thousands separators; a text that
 * puts its last kept digit more than 2000 places from the point, thousands of zeros
 * after it or of digits before it, is refused as SYNTAX).
 * Values below half the smallest subnormal become ±0. `*value` is written only on
 * LABAN_NUMBER_OK.
 */
LabanNumberStatus LabanNumberRead(const char *text, size_t length, float *value);

/** LabanNumberRead(...) == LABAN_NUMBER_OK: false for empty text, junk and non-finite values. */
bool LabanNumberParse(const char *text, size_t length, float *value);

/**
 * `value` with `decimals` (0..9) digits after the point: the exact value of the float
 * rounded to nearest, ties to even, as C's printf("%.*f") and Python's
 * format(value, ".Nf") write it ("12.35" for 12.345f at 2, whose float is 12.3450003;
 * "0.12" for 0.125f, a tie). A result that rounds to zero has no sign ("0.00", never
 * "-0.00"). Returns 0 (writes nothing) for NaN, ±inf, decimals above 9, and values
 * whose scaled magnitude |value|·10^decimals rounds beyond 2147483647.
 */
size_t LabanNumberFormatFixed(float value, uint8_t decimals, char *out, size_t capacity);

/** Decimal. */
size_t LabanNumberFormatUint32(uint32_t value, char *out, size_t capacity);

#ifdef __cplusplus
}
#endif

#endif
