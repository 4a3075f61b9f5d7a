/*
 * What Laban's libFuzzer harnesses (tests/fuzz/fuzz_*.c) share: a check that aborts
 * (so that libFuzzer stops, saves the input and fails the run), the protocol's
 * checksum written out as the textbook XOR, independently of the core, and a fixer
 * that writes the right checksum into the lines of an input, so that the fuzzer gets
 * past the checksum to the fields behind it.
 *
 * Every harness takes `data` as the bytes received over the serial port.
 */
#ifndef LABAN_FUZZ_H
#define LABAN_FUZZ_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

/* An invariant of the parser: on violation, say which and abort (libFuzzer keeps the input). */
#define FUZZ_CHECK(condition)                                                                       \
    do {                                                                                            \
        if (!(condition)) {                                                                         \
            fprintf(stderr, "%s:%d: invariant violated: %s\n", __FILE__, __LINE__, #condition);     \
            abort();                                                                                \
        }                                                                                           \
    } while (0)

/* XOR of the bytes in text[0..length), '\r' left out (the board drops it before the
 * checksum: docs/protocol.md). */
static inline uint8_t LabanFuzzXor(const char *const text, const size_t length) {
    uint8_t sum = 0;
    for (size_t index = 0; index < length; index++) {
        if (text[index] != '\r') {
            sum ^= (uint8_t)text[index];
        }
    }
    return sum;
}

static inline char LabanFuzzHexDigit(const unsigned value) {
    return "0123456789ABCDEF"[value & 0xFu];
}

/* In every line of text[0..length) ('\n' ends one) that starts with '$' and has a '*'
 * with two characters after it, those two become the XOR of the bytes between the '$'
 * and the '*' in upper-case hex. */
static inline void LabanFuzzFixChecksums(char *const text, const size_t length) {
    size_t start = 0;
    while (start < length) {
        size_t end = start;
        while (end < length && text[end] != '\n') {
            end++;
        }
        if (text[start] == '$') {
            for (size_t star = start + 1; star < end; star++) {
                if (text[star] == '*') {
                    if (star + 2 < end) {
                        const uint8_t sum = LabanFuzzXor(text + start + 1, star - start - 1);
                        text[star + 1] = LabanFuzzHexDigit(sum >> 4);
                        text[star + 2] = LabanFuzzHexDigit(sum);
                    }
                    break;
                }
            }
        }
        start = end + 1;
    }
}

#endif
