/* LabanNumber on the host and on the ATmega328P (simavr): the same seeded texts read and
 * the same floats written on both, and a CRC-32 of every status, float and text, which
 * tests/python/test_number_parity.py requires to be equal. The board reports a CRC of
 * the calibration it read from a $LBCAL line (LabanCalStore.h) that the host
 * recomputes from its own reading of the line: this is what makes the two agree. */
#include <stdint.h>
#include <string.h>
#include "LabanNumber.h"
#ifdef __AVR__
#include <avr/io.h>
#include <avr/interrupt.h>
#include <avr/sleep.h>
static void Put(char c) { while (!(UCSR0A & (1 << UDRE0))) {} UDR0 = (uint8_t)c; }
#else
#include <stdio.h>
static void Put(char c) { putchar(c); }
#endif
static void PutText(const char *t) { while (*t) Put(*t++); }
static uint32_t state = 2463534242u;
static uint32_t Next(void) { state ^= state << 13; state ^= state >> 17; state ^= state << 5; return state; }
static uint32_t crc = 0xFFFFFFFFu;
static void Crc(uint8_t b) { crc ^= b; for (uint8_t i = 0; i < 8; i++) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u))); }
static void CrcBytes(const void *p, uint8_t n) { const uint8_t *b = p; while (n--) Crc(*b++); }
static void Report(const char *label) {
    char t[12]; PutText(label); PutText(" "); LabanNumberFormatUint32(crc, t, sizeof t); PutText(t); PutText("\n");
}
int main(void) {
#ifdef __AVR__
    UCSR0B = (1 << TXEN0);
#endif
    char text[40];
    for (uint16_t n = 0; n < 3000; n++) {
        /* sign, up to 12 digits, a point somewhere, an exponent -60..45 */
        uint8_t len = 0;
        uint32_t r = Next();
        if (r & 1) text[len++] = '-';
        uint8_t digits = (uint8_t)(1 + (r >> 1) % 12);
        uint8_t point = (uint8_t)((r >> 5) % (digits + 1));
        for (uint8_t i = 0; i < digits; i++) {
            if (i == point && i != 0) text[len++] = '.';
            text[len++] = (char)('0' + Next() % 10u);
        }
        int16_t exponent = (int16_t)(Next() % 106) - 60;
        if (n % 4 != 0) exponent = (int16_t)(exponent / 8); /* calibration-sized, mostly */
        text[len++] = 'e';
        char e[8]; e[0] = exponent < 0 ? '-' : '+';
        LabanNumberFormatUint32((uint32_t)(exponent < 0 ? -exponent : exponent), e + 1, sizeof e - 1);
        memcpy(text + len, e, strlen(e)); len = (uint8_t)(len + strlen(e));
        float v = 0;
        uint8_t status = (uint8_t)LabanNumberRead(text, len, &v);
        Crc(status);
        if (status == 0) CrcBytes(&v, 4);
        if (n < 3) { text[len] = 0; PutText(text); PutText("\n"); }
    }
    Report("read");
    for (uint16_t n = 0; n < 3000; n++) {
        uint32_t bits = Next();
        if (n % 2) bits = (bits & 0x807FFFFFu) | ((uint32_t)(100 + Next() % 60) << 23);
        float v; memcpy(&v, &bits, 4);
        uint8_t decimals = (uint8_t)(Next() % 10);
        size_t length = LabanNumberFormatFixed(v, decimals, text, sizeof text);
        Crc((uint8_t)length); CrcBytes(text, (uint8_t)length);
    }
    Report("fixed");
#ifdef __AVR__
    cli(); sleep_mode();
#endif
    return 0;
}
