/**
 * @file LabanNumber.c
 * @brief Decimal ⇄ float32 by exact integer arithmetic.
 *
 * A finite float is m·2^e (m < 2^24); a decimal is M·10^k (M < 10^9 < 2^30). Both
 * directions come down to one operation on a small fixed-size big integer: the
 * quotient num/den of two products of m or M with powers of 2 and 5, scaled so that
 * the quotient has the bits wanted (27 when reading, to round to the float's 24 with a
 * guard bit and the remainder as sticky bit; up to 31 when writing). Bit-by-bit long
 * division: slow beside hardware floating point, but a few thousand AVR cycles per
 * number, the same bits on every target, and no libgcc 64-bit routines.
 */
#include "LabanNumber.h"

#include <string.h>

/* 160 bits: the largest operand is 5^54·2^26 (reading 1e-46 with 9 digits, 152 bits).
 * Bytes, because the ATmega328P works on bytes: the loops are the shortest there. */
#define LABAN_NUMBER_BYTES 20

typedef struct {
    uint8_t byte[LABAN_NUMBER_BYTES]; /* little-endian */
} LabanNumberBig;

static void BigSet(LabanNumberBig *const big, uint32_t value) {
    memset(big, 0, sizeof *big);
    for (uint8_t i = 0; i < 4; i++) {
        big->byte[i] = (uint8_t)value;
        value >>= 8;
    }
}

/* big·factor^count (factor 2 or 5). */
static void BigMultiply(LabanNumberBig *const big, const uint8_t factor, uint16_t count) {
    while (count-- > 0) {
        uint8_t carry = 0;
        for (uint8_t i = 0; i < LABAN_NUMBER_BYTES; i++) {
            const uint16_t product = (uint16_t)(big->byte[i] * factor + carry);
            big->byte[i] = (uint8_t)product;
            carry = (uint8_t)(product >> 8);
        }
    }
}

static void BigShiftRightOne(LabanNumberBig *const big) {
    uint8_t carry = 0;
    for (uint8_t i = LABAN_NUMBER_BYTES; i-- > 0;) {
        const uint8_t next = (uint8_t)(big->byte[i] << 7);
        big->byte[i] = (uint8_t)((big->byte[i] >> 1) | carry);
        carry = next;
    }
}

/* -1, 0, 1 as a <, =, > b. */
static int8_t BigCompare(const LabanNumberBig *const a, const LabanNumberBig *const b) {
    for (uint8_t i = LABAN_NUMBER_BYTES; i-- > 0;) {
        if (a->byte[i] != b->byte[i]) {
            return a->byte[i] > b->byte[i] ? 1 : -1;
        }
    }
    return 0;
}

/* a -= b, for a >= b. */
static void BigSubtract(LabanNumberBig *const a, const LabanNumberBig *const b) {
    uint8_t borrow = 0;
    for (uint8_t i = 0; i < LABAN_NUMBER_BYTES; i++) {
        const uint16_t value = (uint16_t)(a->byte[i] - b->byte[i] - borrow);
        a->byte[i] = (uint8_t)value;
        borrow = (uint8_t)(value >> 15);
    }
}

/* Bits up to and including the highest set one (0 for zero). */
static uint8_t BigBitLength(const LabanNumberBig *const big) {
    for (uint8_t i = LABAN_NUMBER_BYTES; i-- > 0;) {
        uint8_t byte = big->byte[i];
        if (byte != 0) {
            uint8_t length = (uint8_t)(i * 8u);
            while (byte != 0) {
                length++;
                byte >>= 1;
            }
            return length;
        }
    }
    return 0;
}

/* floor(num / den) for a quotient below 2^bits (bits <= 32); num is left holding the
 * remainder, den as it was. */
static uint32_t BigDivide(LabanNumberBig *const num, LabanNumberBig *const den, const uint8_t bits) {
    BigMultiply(den, 2, (uint16_t)(bits - 1u));
    uint32_t quotient = 0;
    for (uint8_t i = bits; i-- > 0;) {
        quotient <<= 1;
        if (BigCompare(num, den) >= 0) {
            BigSubtract(num, den);
            quotient |= 1u;
        }
        if (i > 0) {
            BigShiftRightOne(den);
        }
    }
    return quotient;
}

static uint8_t BitLength32(uint32_t value) {
    uint8_t length = 0;
    while (value != 0) {
        length++;
        value >>= 1;
    }
    return length;
}

static float FloatFromBits(const uint32_t bits) {
    float value;
    memcpy(&value, &bits, sizeof value);
    return value;
}

static uint32_t BitsFromFloat(const float value) {
    uint32_t bits;
    memcpy(&bits, &value, sizeof bits);
    return bits;
}

typedef enum { LABAN_NUMBER_ZERO, LABAN_NUMBER_FINITE, LABAN_NUMBER_INFINITE_OR_NAN } LabanNumberKind;

/* A float as its sign and m·2^e, m < 2^24 (for FINITE: nonzero and finite). */
static LabanNumberKind Decompose(const float value, uint32_t *const mantissa, int16_t *const exponent,
                                 bool *const negative) {
    const uint32_t bits = BitsFromFloat(value);
    const uint8_t biased = (uint8_t)(bits >> 23);
    *negative = (bits >> 31) != 0;
    *mantissa = bits & 0x7FFFFFul;
    *exponent = -149;
    if (biased == 0xFFu) {
        return LABAN_NUMBER_INFINITE_OR_NAN;
    }
    if (biased != 0) {
        *mantissa |= 0x800000ul;
        *exponent = (int16_t)(biased - 150);
    }
    return *mantissa != 0 ? LABAN_NUMBER_FINITE : LABAN_NUMBER_ZERO;
}

/* num/den = a·2^twos·5^fives (a < 2^32). */
static void BigRatio(LabanNumberBig *const num, LabanNumberBig *const den, const uint32_t a, const int16_t fives) {
    BigSet(num, a);
    BigSet(den, 1);
    BigMultiply(fives >= 0 ? num : den, 5, (uint16_t)(fives >= 0 ? fives : -fives));
}

/* num·2^twos / den: the shift goes to num or den by its sign. */
static void BigScale(LabanNumberBig *const num, LabanNumberBig *const den, const int16_t twos) {
    BigMultiply(twos >= 0 ? num : den, 2, (uint16_t)(twos >= 0 ? twos : -twos));
}

/* log2 of num/den to within one: the ratio lies in (2^(L-1), 2^(L+1)). */
static int16_t BigLog2(const LabanNumberBig *const num, const LabanNumberBig *const den) {
    return (int16_t)((int16_t)BigBitLength(num) - (int16_t)BigBitLength(den));
}

/* decimal·10^exponent10 (plus a nonzero tail below its last digit when sticky),
 * decimal < 2^30, rounded to the nearest float32 (ties to even), subnormals included. */
static LabanNumberStatus DecimalToFloat(const uint32_t decimal, const int16_t exponent10, bool sticky,
                                        const bool negative, float *const value) {
    uint32_t bits = 0;
    if (exponent10 > 38) {
        return decimal == 0 ? (*value = FloatFromBits(negative ? 0x80000000ul : 0ul), LABAN_NUMBER_OK)
                            : LABAN_NUMBER_NOT_FINITE; /* at least 1e39 */
    }
    if (decimal != 0 && exponent10 >= -54) { /* below: under 1e-46, half the smallest subnormal */
        /* decimal·10^k = num/den·2^k, scaled by 2^shift to put the quotient q in (2^25, 2^27). */
        LabanNumberBig num;
        LabanNumberBig den;
        BigRatio(&num, &den, decimal, exponent10);
        const int16_t shift = (int16_t)(26 - BigLog2(&num, &den));
        BigScale(&num, &den, shift);
        uint32_t quotient = BigDivide(&num, &den, 27);
        sticky = sticky || BigBitLength(&num) != 0;
        /* value = (q + θ)·2^exponent; keep 24 bits, or fewer for a subnormal (last bit 2^-149). */
        const int16_t exponent = (int16_t)(exponent10 - shift);
        const int16_t lead = (int16_t)(exponent + BitLength32(quotient) - 1);
        if (lead > 127) {
            return LABAN_NUMBER_NOT_FINITE;
        }
        int16_t drop = (int16_t)(BitLength32(quotient) - 24);
        if (lead < -126) {
            drop = (int16_t)(drop + (-126 - lead));
        }
        bool guard = false;
        for (; drop > 0; drop--) {
            sticky = sticky || guard;
            guard = (quotient & 1u) != 0;
            quotient >>= 1;
        }
        if (guard && (sticky || (quotient & 1u) != 0)) {
            quotient++;
        }
        /* ((lead + 127) << 23) + (q - 2^23) for a normal number; a q rounded up to 2^24
         * carries into the exponent, a subnormal rounded up to 2^23 becomes the smallest
         * normal number: both by the same addition. */
        bits = (lead < -126 ? 0ul : (uint32_t)(lead + 126) << 23) + quotient;
        if (bits >= 0x7F800000ul) {
            return LABAN_NUMBER_NOT_FINITE;
        }
    }
    *value = FloatFromBits(bits | (negative ? 0x80000000ul : 0ul));
    return LABAN_NUMBER_OK;
}

/* m·2^e·10^power (m < 2^24, power -54..54) rounded to an integer into *scaled, a tie
 * to even or away from zero; false when that is above 2^31 - 1. */
static bool ScaledInteger(const uint32_t mantissa, const int16_t exponent, const int8_t power, const bool toEven,
                          uint32_t *const scaled) {
    const int16_t twos = (int16_t)(exponent + power); /* 10^power = 5^power·2^power */
    int8_t above = -1; /* the part cut off against one half: -1 below, 0 equal, 1 above */
    uint32_t quotient = 0;
    if (power >= 0 && power <= 3 && twos < 0) {
        /* Short path, exact as well, for the decimals of an attitude line: m·5^power
         * fits 32 bits, and 2^twos is a shift. */
        quotient = mantissa;
        for (int8_t i = 0; i < power; i++) {
            quotient *= 5u;
        }
        bool half = false;
        bool rest = false;
        for (int16_t i = twos; i < 0; i++) {
            rest = rest || half;
            half = (quotient & 1u) != 0;
            quotient >>= 1;
        }
        above = half ? (rest ? 1 : 0) : -1;
    } else {
        LabanNumberBig num;
        LabanNumberBig den;
        BigRatio(&num, &den, mantissa, power);
        /* The quotient lies in (2^(L-1), 2^(L+1)). */
        const int16_t length = (int16_t)(BigLog2(&num, &den) + twos);
        if (length > 31) {
            return false; /* above 2^30 at least, and then rounded: see the check below */
        }
        if (length >= -1) { /* else below 1/2: zero */
            BigScale(&num, &den, twos);
            quotient = BigDivide(&num, &den, 32);
            BigMultiply(&num, 2, 1);
            above = BigCompare(&num, &den); /* twice the remainder against the divisor */
        }
    }
    if (above > 0 || (above == 0 && (!toEven || (quotient & 1u) != 0))) {
        if (quotient >= 0x7FFFFFFFul) {
            return false;
        }
        quotient++;
    }
    if (quotient > 0x7FFFFFFFul) {
        return false;
    }
    *scaled = quotient;
    return true;
}

/* --- reading --------------------------------------------------------------------- */

static bool IsDigit(const char c) { return c >= '0' && c <= '9'; }

/* "nan" or "inf", any case. */
static bool IsNonFiniteWord(const char *const text, const size_t length) {
    if (length != 3) {
        return false;
    }
    const char a = (char)(text[0] | 0x20);
    const char b = (char)(text[1] | 0x20);
    const char c = (char)(text[2] | 0x20);
    return (a == 'n' && b == 'a' && c == 'n') || (a == 'i' && b == 'n' && c == 'f');
}

LabanNumberStatus LabanNumberRead(const char *const text, const size_t length, float *const value) {
    size_t i = 0;
    bool negative = false;
    if (length > 0 && (text[0] == '+' || text[0] == '-')) {
        negative = text[0] == '-';
        i++;
    }
    if (length > 0 && IsNonFiniteWord(text + i, length - i)) {
        return LABAN_NUMBER_NOT_FINITE;
    }
    uint32_t decimal = 0;   /* the first 9 significant digits */
    uint8_t kept = 0;
    int16_t exponent10 = 0; /* of decimal's last digit */
    bool sticky = false;    /* a nonzero digit after the 9 kept */
    uint8_t seen = 0;       /* 1: a digit; 2: the point */
    for (; i < length; i++) {
        const char c = text[i];
        if (c == '.' && (seen & 2u) == 0) {
            seen |= 2u;
            continue;
        }
        if (!IsDigit(c)) {
            break;
        }
        seen |= 1u;
        const uint8_t digit = (uint8_t)(c - '0');
        const bool point = (seen & 2u) != 0;
        if (kept < 9 && (decimal != 0 || digit != 0)) {
            decimal = decimal * 10u + digit;
            kept++;
        } else if (decimal != 0) { /* past the ninth digit: the point moves, or nothing */
            sticky = sticky || digit != 0;
            exponent10 = (int16_t)(exponent10 + (point ? 0 : 1));
            continue;
        }
        if (point) { /* a kept digit or a leading zero after the point */
            if (exponent10 < -2000) {
                return LABAN_NUMBER_SYNTAX; /* thousands of zeros: not a number anyone wrote */
            }
            exponent10--;
        }
    }
    if ((seen & 1u) == 0) {
        return LABAN_NUMBER_SYNTAX;
    }
    if (i < length && (text[i] | 0x20) == 'e') {
        i++;
        bool exponentNegative = false;
        if (i < length && (text[i] == '+' || text[i] == '-')) {
            exponentNegative = text[i] == '-';
            i++;
        }
        if (i == length || !IsDigit(text[i])) {
            return LABAN_NUMBER_SYNTAX;
        }
        int16_t exponent = 0;
        for (; i < length && IsDigit(text[i]); i++) {
            if (exponent < 1000) { /* beyond any float: kept from overflowing */
                exponent = (int16_t)(exponent * 10 + (text[i] - '0'));
            }
        }
        exponent10 = (int16_t)(exponent10 + (exponentNegative ? -exponent : exponent));
    }
    if (i != length) {
        return LABAN_NUMBER_SYNTAX;
    }
    return DecimalToFloat(decimal, exponent10, sticky, negative, value);
}

bool LabanNumberParse(const char *const text, const size_t length, float *const value) {
    return LabanNumberRead(text, length, value) == LABAN_NUMBER_OK;
}

/* --- writing --------------------------------------------------------------------- */

/* Copies length characters and a NUL when they fit; otherwise "" and 0. */
static size_t Emit(const char *const text, const size_t length, char *const out, const size_t capacity) {
    if (length + 1u > capacity) {
        if (capacity >= 1u) {
            out[0] = '\0';
        }
        return 0;
    }
    memcpy(out, text, length);
    out[length] = '\0';
    return length;
}

/* Writes value's decimal digits ending just before end; returns where they start. */
static char *WriteDigits(uint32_t value, char *end) {
    do {
        /* 16-bit division once it fits: a quarter of the 32-bit one's cycles on the AVR. */
        if (value <= 0xFFFFu) {
            const uint16_t small = (uint16_t)value;
            *--end = (char)('0' + small % 10u);
            value = small / 10u;
        } else {
            *--end = (char)('0' + value % 10u);
            value /= 10u;
        }
    } while (value != 0);
    return end;
}

/* value/10^decimals with `decimals` digits after the point ("0.05" for 5 at 2), after
 * `length` characters already in text; returns the new length. text holds 22. */
static uint8_t WriteDecimal(char *const text, uint8_t length, const uint32_t value, const uint8_t decimals) {
    char digits[20]; /* value's digits right-aligned, after as many zeros as decimals may need */
    memset(digits, '0', sizeof digits);
    const char *start = WriteDigits(value, digits + sizeof digits);
    const char *const point = digits + sizeof digits - decimals;
    if (start >= point) {
        start = point - 1; /* one digit before the point, a zero when value < 10^decimals */
    }
    for (const char *c = start; c < digits + sizeof digits; c++) {
        if (c == point) {
            text[length++] = '.';
        }
        text[length++] = *c;
    }
    return length;
}

size_t LabanNumberFormatFixed(const float value, const uint8_t decimals, char *const out, const size_t capacity) {
    uint32_t mantissa;
    int16_t exponent;
    bool negative;
    uint32_t scaled = 0;
    const LabanNumberKind kind = Decompose(value, &mantissa, &exponent, &negative);
    if (decimals > LABAN_NUMBER_DECIMALS_MAX || kind == LABAN_NUMBER_INFINITE_OR_NAN ||
        (kind == LABAN_NUMBER_FINITE && !ScaledInteger(mantissa, exponent, (int8_t)decimals, false, &scaled))) {
        return Emit("", 0, out, capacity);
    }
    char text[22];
    uint8_t length = 0;
    if (negative && scaled != 0) {
        text[length++] = '-';
    }
    return Emit(text, WriteDecimal(text, length, scaled, decimals), out, capacity);
}

size_t LabanNumberFormatSignificant(const float value, char *const out, const size_t capacity) {
    uint32_t mantissa;
    int16_t exponent;
    bool negative;
    char text[22];
    uint8_t length = 0;
    const LabanNumberKind kind = Decompose(value, &mantissa, &exponent, &negative);
    if (kind == LABAN_NUMBER_INFINITE_OR_NAN) {
        return Emit("", 0, out, capacity);
    }
    if (negative) {
        text[length++] = '-';
    }
    if (kind == LABAN_NUMBER_ZERO) {
        text[length++] = '0';
        return Emit(text, length, out, capacity);
    }
    /* floor(log10 |value|) to within one from the binary exponent (77/256 is log10 2 to
     * 0.1 %); the loop below corrects it. +16384 keeps >> off negative numbers. */
    const int16_t binary = (int16_t)(exponent + BitLength32(mantissa) - 1);
    int16_t leading = (int16_t)(((binary * 77 + 16384) >> 8) - 64);
    uint32_t decimal = 0;
    uint32_t limit = 1000000ul; /* 10^(precision - 1) */
    uint8_t precision = 7;
    for (;; precision++, limit *= 10u) {
        /* decimal = |value|·10^(precision - 1 - leading): precision digits. */
        for (uint8_t attempt = 0; attempt < 3; attempt++) {
            (void)ScaledInteger(mantissa, exponent, (int8_t)(precision - 1 - leading), true, &decimal);
            if (decimal >= limit * 10u) {
                leading++;
            } else if (decimal < limit) {
                leading--;
            } else {
                break;
            }
        }
        float back;
        if (precision == 9 ||
            (DecimalToFloat(decimal, (int16_t)(leading - (precision - 1)), false, negative, &back) == LABAN_NUMBER_OK &&
             BitsFromFloat(back) == BitsFromFloat(value))) {
            break;
        }
    }
    /* %g: plain for -4 <= leading < precision, else d.ddd e±XX; trailing zeros of the
     * fraction dropped. */
    const bool scientific = leading < -4 || leading >= precision;
    uint8_t decimals = (uint8_t)(precision - 1 - (scientific ? 0 : leading));
    while (decimals > 0 && decimal % 10u == 0) {
        decimal /= 10u;
        decimals--;
    }
    length = WriteDecimal(text, length, decimal, decimals);
    if (scientific) {
        const uint8_t magnitude = (uint8_t)(leading < 0 ? -leading : leading);
        text[length++] = 'e';
        text[length++] = leading < 0 ? '-' : '+';
        text[length++] = (char)('0' + magnitude / 10u);
        text[length++] = (char)('0' + magnitude % 10u);
    }
    return Emit(text, length, out, capacity);
}

size_t LabanNumberFormatUint32(const uint32_t value, char *const out, const size_t capacity) {
    char text[10];
    const char *const start = WriteDigits(value, text + sizeof text);
    return Emit(start, (size_t)(text + sizeof text - start), out, capacity);
}

size_t LabanNumberFormatInt32(const int32_t value, char *const out, const size_t capacity) {
    char text[LABAN_NUMBER_INT32_MAX];
    char *start = WriteDigits(value < 0 ? 0u - (uint32_t)value : (uint32_t)value, text + sizeof text);
    if (value < 0) {
        *--start = '-';
    }
    return Emit(start, (size_t)(text + sizeof text - start), out, capacity);
}

size_t LabanNumberFormatHex8(const uint8_t value, char *const out, const size_t capacity) {
    char text[2];
    for (uint8_t i = 0; i < 2; i++) {
        const uint8_t nibble = (uint8_t)((i == 0 ? value >> 4 : value) & 0x0Fu);
        text[i] = (char)(nibble < 10u ? '0' + nibble : 'A' - 10 + nibble);
    }
    return Emit(text, 2, out, capacity);
}
