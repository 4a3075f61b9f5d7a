/**
 * @file LabanNumber.h
 * @brief Decimal text to float32 and back, and integers to text, without printf,
 *        scanf or strtod (avr-libc's are large and its printf prints no float by
 *        default).
 *
 * Unit-free: a number is read and written as it is, in whatever unit its caller
 * gives it. Text is ASCII; nothing here needs a terminating NUL on input.
 *
 * Exactness. Reading rounds the decimal value correctly to the nearest float32 (ties
 * to even, subnormals included) for every input of up to 9 significant digits, at any
 * exponent: the float32 that Python's numpy.float32(text) gives. Longer mantissas are
 * cut to their first 9 significant digits (a relative change below 1e-8, a fifth of a
 * float32 step), the cut digits kept as a sticky bit: the result is then within one
 * step of the correct one (tests/c/test_number.c measures how often it is not exact).
 * Writing works on the float's exact binary value. Both use integer arithmetic only
 * (a 160-bit scratch number on the stack, about 50 bytes with its partner), so every
 * target computes the same bits: no float operation is involved at all.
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

#ifdef __cplusplus
extern "C" {
#endif

/** Characters LabanNumberFormatFixed writes at most ("-2.147483647"; NUL not counted). */
#define LABAN_NUMBER_FIXED_MAX 12
/** Decimals LabanNumberFormatFixed takes at most. */
#define LABAN_NUMBER_DECIMALS_MAX 9
/** Characters LabanNumberFormatSignificant writes at most ("-1.23456789e-38"). */
#define LABAN_NUMBER_SIGNIFICANT_MAX 15
/** Characters of an int32 at most ("-2147483648"). */
#define LABAN_NUMBER_INT32_MAX 11

/** What reading a number found. */
typedef enum {
    LABAN_NUMBER_OK = 0,     /**< a finite number */
    LABAN_NUMBER_SYNTAX,     /**< not a decimal number: empty, junk, a sign or point alone, spaces */
    LABAN_NUMBER_NOT_FINITE, /**< "nan", "inf" (any case, signed), or beyond ±3.4028235e38 */
} LabanNumberStatus;

/**
 * Reads `length` characters as one decimal number:
 *   [+|-] digits [. [digits]] [(e|E) [+|-] digits]   or   [+|-] . digits [exponent]
 * and nothing else (no spaces, no hexadecimal, no thousands separators; more than
 * 2000 zeros between the point and the first nonzero digit is refused as SYNTAX).
 * Values below half the smallest subnormal become ±0. `*value` is written only on
 * LABAN_NUMBER_OK.
 */
LabanNumberStatus LabanNumberRead(const char *text, size_t length, float *value);

/** LabanNumberRead(...) == LABAN_NUMBER_OK: false for empty text, junk and non-finite values. */
bool LabanNumberParse(const char *text, size_t length, float *value);

/**
 * `value` with `decimals` (0..9) digits after the point: the exact value of the float
 * rounded half away from zero ("12.35" for 12.345f at 2, whose float is 12.3450003).
 * A result that rounds to zero has no sign ("0.00", never "-0.00"). Returns 0 (writes
 * nothing) for NaN, ±inf, decimals above 9, and values whose scaled magnitude
 * |value|·10^decimals rounds beyond 2147483647.
 */
size_t LabanNumberFormatFixed(float value, uint8_t decimals, char *out, size_t capacity);

/**
 * `value` with the fewest of 7, 8 or 9 significant digits that LabanNumberRead (and
 * any correctly rounding reader) reads back as exactly `value`, the same bits (-0 as
 * "-0"); 9 always suffice. The text is printf's %.<P>g of the value at that precision
 * P (exact value, ties to even, trailing zeros dropped): plain when the decimal
 * exponent x is in -4 <= x < P ("0.0123", "12.5", "-3"), otherwise d.ddde±XX
 * ("1.5e-05", "3.4028235e+38"). Returns 0 for NaN and ±inf. A 7-digit text such as
 * Python's format(v, ".7g") writes, read into a float32, is written back as the same
 * text 99.9 % of the time (a few 7-digit decimals share one float32).
 */
size_t LabanNumberFormatSignificant(float value, char *out, size_t capacity);

/** Decimal, '-' for negative values. */
size_t LabanNumberFormatInt32(int32_t value, char *out, size_t capacity);

/** Decimal. */
size_t LabanNumberFormatUint32(uint32_t value, char *out, size_t capacity);

/** Two upper-case hexadecimal digits ("0A"), as an NMEA checksum is written. */
size_t LabanNumberFormatHex8(uint8_t value, char *out, size_t capacity);

#ifdef __cplusplus
}
#endif

#endif
