// TwiPoll: the TWI driven by polling TWINT, without Wire (sim/board, docs/sim.md).
//
// It reads the MPU6050's WHO_AM_I at 400 kHz step by step and prints, for each step, the
// status TWSR held as soon as TWINT rose and the CPU cycles the step took (Timer1 at
// clk/1): "<status> <cycles>" for START, SLA+W, the register, repeated START, SLA+R,
// the byte read with NACK, then the byte. simavr 1.6's own TWI gives the wrong status
// here; the harness must give the datasheet's.
static uint8_t status[6];
static uint16_t cycles[6];

static void step(uint8_t i, uint8_t control) {
  uint16_t start = TCNT1;
  TWCR = control;
  while (!(TWCR & _BV(TWINT))) {
  }
  status[i] = TWSR & 0xF8;
  cycles[i] = TCNT1 - start;
}

void setup() {
  Serial.begin(115200);
  TCCR1A = 0;
  TCCR1B = _BV(CS10);
  TWSR = 0;
  TWBR = 12;  // 400 kHz: 16 + 2 * 12 = 40 cycles a period
  step(0, _BV(TWINT) | _BV(TWSTA) | _BV(TWEN));
  TWDR = 0x68 << 1;
  step(1, _BV(TWINT) | _BV(TWEN));
  TWDR = 0x75;
  step(2, _BV(TWINT) | _BV(TWEN));
  step(3, _BV(TWINT) | _BV(TWSTA) | _BV(TWEN));
  TWDR = (0x68 << 1) | 1;
  step(4, _BV(TWINT) | _BV(TWEN));
  step(5, _BV(TWINT) | _BV(TWEN));  // no TWEA: NACK the byte
  uint8_t value = TWDR;
  TWCR = _BV(TWINT) | _BV(TWSTO) | _BV(TWEN);
  for (uint8_t i = 0; i < 6; i++) {
    Serial.print(status[i], HEX);
    Serial.print(' ');
    Serial.println(cycles[i]);
  }
  Serial.print(F("value "));
  Serial.println(value, HEX);
}

void loop() {
}
