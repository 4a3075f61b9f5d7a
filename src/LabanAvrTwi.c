/**
 * @file LabanAvrTwi.c
 * @brief Laban's polled I2C master on the ATmega328P's TWI (see LabanAvrTwi.h), after
 *        the datasheet's chapter 22 ("2-wire Serial Interface", master transmitter and
 *        master receiver modes).
 */
#include "LabanAvrTwi.h"

#if defined(__AVR__) && defined(TWCR)

#include <Arduino.h>
#include <util/twi.h>

/** The bus clock, and how long a transfer may take before the bus counts as stuck. */
#define LABAN_TWI_CLOCK 400000UL
#define LABAN_TWI_TIMEOUT_MICROS 25000UL

/** TWCR: clear TWINT (start the next action) with the TWI on, optionally more. */
#define LABAN_TWI_GO (_BV(TWINT) | _BV(TWEN))

/** One transfer under way: when it began (micros) and how it stands. */
typedef struct {
    uint32_t began;
    LabanI2cResult result;
} Transfer;

/** Whether the transfer's time is up. Out of line (30 B less): the wait loops' turns
 *  test only spin (Late). */
LABAN_NOINLINE static bool Expired(const Transfer *transfer) {
    return micros() - transfer->began >= LABAN_TWI_TIMEOUT_MICROS;
}

/**
 * Whether the transfer has run out of time, asked in a wait loop at its spin-th turn:
 * micros() (about 60 cycles) only every 256th turn, so that the loop sees TWINT or TWSTO
 * within a few cycles (a byte at 400 kHz is 360 cycles) and the timeout still ends
 * within 0.1 ms of its 25.
 */
static bool Late(const Transfer *transfer, const uint8_t spin) {
    return spin == 0 && Expired(transfer);
}

/** The outcome of an action whose status should have been `wanted`. */
static LabanI2cResult Outcome(const uint8_t status, const uint8_t wanted) {
    /* A transfer's START may report a repeated START (0x10): after a reset in the middle
     * of a transfer the bus can still count as ours. Wire takes either too. */
    if (status == wanted || (wanted == TW_START && status == TW_REP_START)) {
        return LABAN_I2C_OK;
    }
    switch (status) {
    case TW_MT_SLA_NACK:
        return LABAN_I2C_NACK_ADDRESS;
    case TW_MT_DATA_NACK:
        return LABAN_I2C_NACK_DATA;
    case TW_MR_SLA_NACK:
        return LABAN_I2C_SHORT; /* nothing came back, as Wire's requestFrom reports it */
    default:
        return LABAN_I2C_OTHER;
    }
}

/** Starts the action `control` asks for and waits for it, unless the transfer has failed. */
static void Act(Transfer *transfer, const uint8_t control, const uint8_t wanted) {
    if (transfer->result != LABAN_I2C_OK) {
        return;
    }
    TWCR = control;
    uint8_t spin = 0;
    while (!(TWCR & _BV(TWINT))) {
        if (Late(transfer, ++spin)) {
            transfer->result = LABAN_I2C_TIMEOUT;
            return;
        }
    }
    transfer->result = Outcome(TW_STATUS, wanted);
}

/** Sends one byte (an address or data), unless the transfer has failed. */
static void Send(Transfer *transfer, const uint8_t byte, const uint8_t wanted) {
    if (transfer->result == LABAN_I2C_OK) {
        TWDR = byte;
        Act(transfer, LABAN_TWI_GO, wanted);
    }
}

/** START, the address for a write and the register. */
static void Select(Transfer *transfer, const uint8_t address, const uint8_t reg) {
    transfer->began = micros();
    transfer->result = LABAN_I2C_OK;
    Act(transfer, LABAN_TWI_GO | _BV(TWSTA), TW_START);
    Send(transfer, (uint8_t)(address << 1), TW_MT_SLA_ACK);
    Send(transfer, reg, TW_MT_DATA_ACK);
}

/** Ends the transfer: a STOP, or after a timeout the TWI reset so that it lets go of the lines. */
static LabanI2cResult Finish(Transfer *transfer) {
    if (transfer->result != LABAN_I2C_TIMEOUT) {
        TWCR = LABAN_TWI_GO | _BV(TWSTO);
        uint8_t spin = 0;
        while (TWCR & _BV(TWSTO)) {
            if (Late(transfer, ++spin)) {
                transfer->result = LABAN_I2C_TIMEOUT;
                break;
            }
        }
    }
    if (transfer->result == LABAN_I2C_TIMEOUT) {
        TWCR = 0;
        TWCR = _BV(TWEN);
    }
    return transfer->result;
}

static LabanI2cResult Read(void *const context, const uint8_t address, const uint8_t reg,
                                   uint8_t *const data, const uint8_t length) {
    (void)context;
    Transfer transfer;
    Select(&transfer, address, reg);
    Act(&transfer, LABAN_TWI_GO | _BV(TWSTA), TW_REP_START);
    Send(&transfer, (uint8_t)((address << 1) | TW_READ), TW_MR_SLA_ACK);
    for (uint8_t index = 0; index < length && transfer.result == LABAN_I2C_OK; index++) {
        /* Acknowledge every byte but the last. */
        if ((uint8_t)(index + 1u) == length) {
            Act(&transfer, LABAN_TWI_GO, TW_MR_DATA_NACK);
        } else {
            Act(&transfer, LABAN_TWI_GO | _BV(TWEA), TW_MR_DATA_ACK);
        }
        data[index] = TWDR;
    }
    return Finish(&transfer);
}

static LabanI2cResult Write(void *const context, const uint8_t address, const uint8_t reg,
                                    const uint8_t value) {
    (void)context;
    Transfer transfer;
    Select(&transfer, address, reg);
    Send(&transfer, value, TW_MT_DATA_ACK);
    return Finish(&transfer);
}

void LabanAvrTwiBegin(void) {
#if defined(__AVR_ATmega328P__) || defined(__AVR_ATmega328__) || defined(__AVR_ATmega168__) || \
    defined(__AVR_ATmega168P__)
    PORTC |= _BV(PORTC4) | _BV(PORTC5); /* SDA = PC4 (A4), SCL = PC5 (A5) */
#else
    digitalWrite(SDA, HIGH); /* the other AVR boards' TWI pins, by the core's pin tables */
    digitalWrite(SCL, HIGH);
#endif
    TWSR = 0; /* prescaler 1 */
    TWBR = (uint8_t)((F_CPU / LABAN_TWI_CLOCK - 16u) / 2u);
    TWCR = _BV(TWEN);
}

LabanI2c LabanAvrTwiTransport(void) {
    LabanI2c transport;
    transport.read = Read;
    transport.write = Write;
    transport.context = NULL;
    return transport;
}

#endif
