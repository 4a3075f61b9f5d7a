// BoardProbe: the firmware-in-the-loop harness's own test sketch (sim/board, docs/sim.md).
//
// It does what the Laban firmware will do to the simulated board, one command at a time,
// and prints what it saw, so that tests/python/test_sim_board.py can check the virtual
// chips register by register, the serial line both ways and the EEPROM. Commands (one
// per line; numbers in hex unless said; every answer is one line starting with the
// command's letter):
//   r A R N      read N (decimal) bytes from register R of the chip at A:
//                "r <endTransmission status> <bytes got> <hex bytes> <micros>"
//   R A N        read N bytes without setting the register pointer first
//   w A R B...   write the bytes B... from register R: "w <status> <micros>"
//   p A          is anything at A: "p <status>"
//   c HZ         Wire.setClock(HZ, decimal)            t US  Wire.setWireTimeout(US, decimal)
//   d MS         delay(MS, decimal)                    u     "u <micros>"
//   b BAUD       Serial.begin(BAUD, decimal), then "b <BAUD>" at the new rate
//   m A K        K (decimal) MPU6050 samples: poll INT_STATUS until DATA_RDY, read the 14
//                data bytes: "m <hex>" each
//   f A N        read N (decimal) bytes from FIFO_R_W in pieces of 28: "f <hex>"
//   P A R N      read register R of the chip at A N (decimal) times, back to back: "P <hex>"
//   L N W        print N lines "L <i> <W-byte filler>" (decimal)
//   x N          take N raw bytes (decimal): "a <count>" after every 32, then
//                "x <count> <crc32>"
//   y N          echo N raw bytes back as they come, then "y <count>"
//   s N          recurse N (decimal) calls deep, 64 bytes of locals each: "s <SP at the deepest>"
//   ew ADDR B... write EEPROM bytes (EEPROM.write): "ew <count> <micros>"
//   er ADDR N    read N (decimal) EEPROM bytes: "er <hex>"
//   q            stop: sleep with interrupts off
//   z            crash: jump to the last word of flash, after which execution leaves it
//   W            hang with the watchdog on (15 ms): it resets the board
// At start it prints "boot <MCUSR>" (the reset cause) and clears MCUSR.
#include <EEPROM.h>
#include <Wire.h>
#include <avr/interrupt.h>
#include <avr/sleep.h>
#include <avr/wdt.h>

static char line[200];
static uint8_t length;
static uint8_t buffer[32];

static void hex(uint8_t v) {
  static const char digits[] = "0123456789abcdef";
  Serial.write(digits[v >> 4]);
  Serial.write(digits[v & 15]);
}

static char *next(char **cursor) {
  char *p = *cursor;
  while (*p == ' ') p++;
  if (*p == '\0') return NULL;
  char *start = p;
  while (*p != '\0' && *p != ' ') p++;
  if (*p == ' ') *p++ = '\0';
  *cursor = p;
  return start;
}

// The stack pointer N calls down, each frame holding 64 bytes (pad is used after the
// call, so the compiler can neither inline nor turn the recursion into a loop).
static uint16_t __attribute__((noinline)) deepest(unsigned depth) {
  volatile uint8_t pad[64];
  pad[0] = (uint8_t)depth;
  if (depth == 0) return SP;
  uint16_t sp = deepest(depth - 1);
  return sp + pad[0] - (uint8_t)depth;
}

static unsigned long number(char **cursor, int base) {
  char *t = next(cursor);
  return t == NULL ? 0 : strtoul(t, NULL, base);
}

static int readByte() {
  while (!Serial.available()) {
  }
  return Serial.read();
}

static uint32_t crc32(uint32_t crc, uint8_t b) {
  crc ^= b;
  for (uint8_t k = 0; k < 8; k++) crc = (crc >> 1) ^ (0xEDB88320UL & (0UL - (crc & 1)));
  return crc;
}

static void readRegisters(uint8_t address, uint8_t reg, uint8_t count, bool pointer) {
  unsigned long start = micros();
  uint8_t status = 0;
  if (pointer) {
    Wire.beginTransmission(address);
    Wire.write(reg);
    status = Wire.endTransmission(false);
  }
  uint8_t got = Wire.requestFrom(address, count);
  for (uint8_t i = 0; i < got && i < sizeof buffer; i++) buffer[i] = Wire.read();
  unsigned long elapsed = micros() - start;
  Serial.write(pointer ? 'r' : 'R');
  if (pointer) {
    Serial.write(' ');
    Serial.print(status);
  }
  Serial.write(' ');
  Serial.print(got);
  Serial.write(' ');
  for (uint8_t i = 0; i < got; i++) hex(buffer[i]);
  if (got == 0) Serial.write('-');
  Serial.write(' ');
  Serial.println(elapsed);
}

static void command(char *cursor) {
  char *name = next(&cursor);
  if (name == NULL) return;
  if (strcmp(name, "r") == 0 || strcmp(name, "R") == 0) {
    uint8_t address = number(&cursor, 16);
    bool pointer = name[0] == 'r';
    uint8_t reg = pointer ? number(&cursor, 16) : 0;
    readRegisters(address, reg, number(&cursor, 10), pointer);
  } else if (strcmp(name, "w") == 0) {
    uint8_t address = number(&cursor, 16);
    unsigned long start = micros();
    Wire.beginTransmission(address);
    for (char *t; (t = next(&cursor)) != NULL;) Wire.write((uint8_t)strtoul(t, NULL, 16));
    uint8_t status = Wire.endTransmission();
    unsigned long elapsed = micros() - start;
    Serial.print(F("w "));
    Serial.print(status);
    Serial.write(' ');
    Serial.println(elapsed);
  } else if (strcmp(name, "p") == 0) {
    Wire.beginTransmission((uint8_t)number(&cursor, 16));
    Serial.print(F("p "));
    Serial.println(Wire.endTransmission());
  } else if (strcmp(name, "c") == 0) {
    Wire.setClock(number(&cursor, 10));
    Serial.println(F("c ok"));
  } else if (strcmp(name, "t") == 0) {
    Wire.setWireTimeout(number(&cursor, 10), true);
    Serial.println(F("t ok"));
  } else if (strcmp(name, "d") == 0) {
    delay(number(&cursor, 10));
    Serial.println(F("d ok"));
  } else if (strcmp(name, "b") == 0) {
    unsigned long baud = number(&cursor, 10);
    Serial.flush();
    Serial.end();
    Serial.begin(baud);
    Serial.print(F("b "));
    Serial.println(baud);
  } else if (strcmp(name, "u") == 0) {
    Serial.print(F("u "));
    Serial.println(micros());
  } else if (strcmp(name, "m") == 0) {
    uint8_t address = number(&cursor, 16);
    unsigned long count = number(&cursor, 10);
    for (unsigned long k = 0; k < count; k++) {
      uint8_t status = 0;
      while (!(status & 1)) {
        Wire.beginTransmission(address);
        Wire.write(0x3A);
        Wire.endTransmission(false);
        Wire.requestFrom(address, (uint8_t)1);
        status = Wire.read();
      }
      Wire.beginTransmission(address);
      Wire.write(0x3B);
      Wire.endTransmission(false);
      uint8_t got = Wire.requestFrom(address, (uint8_t)14);
      Serial.print(F("m "));
      for (uint8_t i = 0; i < got; i++) hex(Wire.read());
      Serial.println();
    }
  } else if (strcmp(name, "f") == 0) {
    uint8_t address = number(&cursor, 16);
    unsigned long count = number(&cursor, 10);
    Serial.print(F("f "));
    while (count > 0) {
      uint8_t piece = count > 28 ? 28 : count;
      Wire.beginTransmission(address);
      Wire.write(0x74);
      Wire.endTransmission(false);
      uint8_t got = Wire.requestFrom(address, piece);
      for (uint8_t i = 0; i < got; i++) hex(Wire.read());
      count -= piece;
    }
    Serial.println();
  } else if (strcmp(name, "P") == 0) {
    uint8_t address = number(&cursor, 16);
    uint8_t reg = number(&cursor, 16);
    unsigned long count = number(&cursor, 10);
    Serial.print(F("P "));
    for (unsigned long k = 0; k < count; k++) {
      Wire.beginTransmission(address);
      Wire.write(reg);
      Wire.endTransmission(false);
      Wire.requestFrom(address, (uint8_t)1);
      hex(Wire.read());
    }
    Serial.println();
  } else if (strcmp(name, "L") == 0) {
    unsigned long count = number(&cursor, 10);
    unsigned long width = number(&cursor, 10);
    for (unsigned long i = 0; i < count; i++) {
      Serial.print(F("L "));
      Serial.print(i);
      Serial.write(' ');
      char c = 'a' + i % 26;
      for (unsigned long k = 0; k < width; k++) {
        Serial.write(c);
        c = c == 'z' ? 'a' : c + 1;
      }
      Serial.println();
    }
  } else if (strcmp(name, "x") == 0) {
    unsigned long count = number(&cursor, 10);
    uint32_t crc = 0xFFFFFFFFUL;
    for (unsigned long i = 0; i < count; i++) {
      crc = crc32(crc, (uint8_t)readByte());
      if ((i + 1) % 32 == 0) {
        Serial.print(F("a "));
        Serial.println(i + 1);
      }
    }
    Serial.print(F("x "));
    Serial.print(count);
    Serial.write(' ');
    Serial.println(crc ^ 0xFFFFFFFFUL, HEX);
  } else if (strcmp(name, "y") == 0) {
    unsigned long count = number(&cursor, 10);
    for (unsigned long i = 0; i < count; i++) Serial.write((uint8_t)readByte());
    Serial.print(F("y "));
    Serial.println(count);
  } else if (strcmp(name, "s") == 0) {
    uint16_t sp = deepest(number(&cursor, 10));
    Serial.print(F("s "));
    Serial.println(sp);
  } else if (strcmp(name, "ew") == 0) {
    unsigned address = number(&cursor, 16);
    unsigned count = 0;
    unsigned long start = micros();
    for (char *t; (t = next(&cursor)) != NULL; count++) EEPROM.write(address + count, (uint8_t)strtoul(t, NULL, 16));
    unsigned long elapsed = micros() - start;
    Serial.print(F("ew "));
    Serial.print(count);
    Serial.write(' ');
    Serial.println(elapsed);
  } else if (strcmp(name, "er") == 0) {
    unsigned address = number(&cursor, 16);
    unsigned long count = number(&cursor, 10);
    Serial.print(F("er "));
    for (unsigned long i = 0; i < count; i++) hex(EEPROM.read(address + i));
    Serial.println();
  } else if (strcmp(name, "q") == 0) {
    Serial.println(F("q ok"));
    Serial.flush();
    cli();
    set_sleep_mode(SLEEP_MODE_PWR_DOWN);
    sleep_enable();
    sleep_cpu();
  } else if (strcmp(name, "W") == 0) {
    Serial.println(F("W ok"));
    Serial.flush();
    wdt_enable(WDTO_15MS);
    for (;;) {
    }
  } else if (strcmp(name, "z") == 0) {
    Serial.println(F("z ok"));
    Serial.flush();
    ((void (*)(void))0x3FFF)();
  } else {
    Serial.print(F("? "));
    Serial.println(name);
  }
}

void setup() {
  uint8_t cause = MCUSR;
  MCUSR = 0;
  wdt_disable();  // after a watchdog reset it is still on
  Serial.begin(115200);
  Wire.begin();
  Wire.setClock(400000);
  Wire.setWireTimeout(25000, true);
  Serial.print(F("boot "));
  hex(cause);
  Serial.println();
}

void loop() {
  while (Serial.available()) {
    char c = Serial.read();
    if (c == '\r') continue;
    if (c == '\n') {
      line[length] = '\0';
      command(line);
      length = 0;
    } else if (length < sizeof line - 1) {
      line[length++] = c;
    }
  }
}
