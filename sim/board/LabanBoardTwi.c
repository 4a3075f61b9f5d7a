/**
 * @file LabanBoardTwi.c
 * @brief The ATmega328P's TWI master, cycle-timed, in place of simavr 1.6's avr_twi.
 *
 * Why not simavr's own: in simavr 1.6 a TWI transfer takes far less simulated time than
 * on a real bus (about 7 times less at 400 kHz: the firmware would see I2C as almost
 * free), and it raises TWINT before it updates TWSR, so a driver that polls TWINT can
 * read the previous status. The harness therefore takes the TWI's registers over (the
 * write handlers of TWCR, TWDR and TWSR, the read handler of TWDR) and models the
 * master side of the ATmega328P datasheet (chapter 22, "2-wire Serial Interface"):
 *
 *  - TWCR: writing TWINT = 1 clears it and starts the action the other bits ask for:
 *    TWSTA a (repeated) START, TWSTO a STOP (TWSTO clears itself when it is done),
 *    both a STOP then a START, neither a data byte (address, transmit or receive,
 *    depending on TWSR). When the action ends, TWSR takes its status first and then
 *    TWINT is set (with TWIE, the TWI interrupt is raised); TWSTA stays as written.
 *    Clearing TWEN abandons the transfer (the bus goes idle, TWSR = 0xF8).
 *  - TWDR written while TWINT is low sets TWWC and is ignored (Arduino's Wire relies
 *    on this for its repeated START).
 *  - Time: an SCL period is 16 + 2·TWBR·4^TWPS CPU cycles; a START, repeated START or
 *    STOP takes one period and a byte nine (eight bits and the acknowledge), so at
 *    400 kHz a 14-byte register read (START, address, register, repeated START,
 *    address, 14 bytes, STOP) takes 156 periods, 390 µs.
 *  - A stuck bus (SDA held low) lets no START complete: TWINT never rises and the
 *    firmware must give up on its own (Wire's setWireTimeout).
 * Not modelled: slave mode, arbitration, bus errors, clock stretching, general call.
 */
#include "LabanBoardTwi.h"

#include <inttypes.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include <avr_twi.h>
#include <sim_interrupts.h>
#include <sim_io.h>

#include "LabanBoardLog.h"

/* Data-space addresses (ATmega328P). */
#define TWBR 0xB8u
#define TWSR 0xB9u
#define TWDR 0xBBu
#define TWCR 0xBCu

#define TWINT 0x80u
#define TWEA 0x40u
#define TWSTA 0x20u
#define TWSTO 0x10u
#define TWWC 0x08u
#define TWEN 0x04u
#define TWIE 0x01u

/* TWSR status codes (master). */
#define ST_START 0x08u
#define ST_REP_START 0x10u
#define ST_MT_SLA_ACK 0x18u
#define ST_MT_SLA_NACK 0x20u
#define ST_MT_DATA_ACK 0x28u
#define ST_MT_DATA_NACK 0x30u
#define ST_MR_SLA_ACK 0x40u
#define ST_MR_SLA_NACK 0x48u
#define ST_MR_DATA_ACK 0x50u
#define ST_MR_DATA_NACK 0x58u
#define ST_IDLE 0xF8u

typedef enum {
    OP_NONE,
    OP_START,
    OP_ADDRESS,
    OP_TRANSMIT,
    OP_RECEIVE,
    OP_STOP,
} Operation;

struct LabanBoardTwi {
    avr_t *avr;
    avr_int_vector_t *vector;
    LabanBoardDevice *devices[LABAN_BOARD_TWI_DEVICES];
    unsigned count;
    bool stuck;
    bool trace;
    /* state */
    Operation op;          /* in progress */
    uint8_t opByte;        /* the byte sent, or received, by it */
    bool opAck;            /* the master's ACK (receive) */
    bool startAfterStop;   /* TWSTA and TWSTO together */
    bool holding;          /* the bus is ours: a START without its STOP yet */
    uint64_t transactionStart;
    LabanBoardDevice *peer;
    bool reading;
    /* statistics */
    uint64_t starts, repeatedStarts, stops, aborts, stuckStarts;
    uint64_t nacks[128];
    uint64_t busyCycles;
    uint32_t sclHz;
    bool warnedFast;
};

static uint64_t Now(const LabanBoardTwi *twi) {
    return (uint64_t)twi->avr->cycle;
}

static uint64_t SclPeriod(LabanBoardTwi *twi) {
    const uint8_t *data = twi->avr->data;
    const unsigned prescaler = 1u << (2u * (data[TWSR] & 0x03u));
    const uint64_t period = 16u + 2u * (uint64_t)data[TWBR] * prescaler;
    twi->sclHz = (uint32_t)(twi->avr->frequency / period);
    if (twi->sclHz > 410000u && !twi->warnedFast) {
        twi->warnedFast = true;
        LabanBoardWarn("the firmware runs I2C at %" PRIu32 " Hz (TWBR %u, TWPS %u): the MPU6050, HMC5883L and "
                       "QMC5883L are specified up to 400 kHz", twi->sclHz, data[TWBR], data[TWSR] & 0x03u);
    }
    return period;
}

static void Trace(const LabanBoardTwi *twi, const char *format, ...) __attribute__((format(printf, 2, 3)));
static void Trace(const LabanBoardTwi *twi, const char *format, ...) {
    if (!twi->trace) {
        return;
    }
    va_list arguments;
    va_start(arguments, format);
    fprintf(stderr, "i2c %.7f s: ", (double)Now(twi) / twi->avr->frequency);
    vfprintf(stderr, format, arguments);
    fputc('\n', stderr);
    va_end(arguments);
}

static void SetStatus(LabanBoardTwi *twi, const uint8_t status) {
    uint8_t *data = twi->avr->data;
    data[TWSR] = (uint8_t)((status & 0xF8u) | (data[TWSR] & 0x03u));
}

/* TWSR first, then TWINT (and the interrupt when TWIE is set). */
static void Finish(LabanBoardTwi *twi, const uint8_t status) {
    SetStatus(twi, status);
    avr_raise_interrupt(twi->avr, twi->vector);
    twi->avr->data[TWCR] |= TWINT;
}

/* The transaction ends (STOP, or the bus given up): the chips addressed in it go idle. */
static void EndTransaction(LabanBoardTwi *twi) {
    const uint64_t now = Now(twi);
    if (twi->holding) {
        twi->busyCycles += now - twi->transactionStart;
    }
    for (unsigned i = 0; i < twi->count; ++i) {
        LabanBoardDevice *device = twi->devices[i];
        if (device->inTransaction) {
            device->inTransaction = false;
            device->transactions++;
            device->busCycles += now - twi->transactionStart;
            device->ops->idle(device->chip, now);
        }
    }
    twi->holding = false;
    twi->peer = NULL;
}

static LabanBoardDevice *Find(const LabanBoardTwi *twi, const uint8_t address) {
    for (unsigned i = 0; i < twi->count; ++i) {
        LabanBoardDevice *device = twi->devices[i];
        if (device->address == address && (device->gate == NULL || device->gate(device->gateChip))) {
            return device;
        }
    }
    return NULL;
}

static avr_cycle_count_t OnDone(avr_t *avr, avr_cycle_count_t when, void *parameter);

static void Begin(LabanBoardTwi *twi, const Operation op, const uint64_t periods) {
    twi->op = op;
    avr_cycle_timer_register(twi->avr, (avr_cycle_count_t)(periods * SclPeriod(twi)), OnDone, twi);
}

static void StartCondition(LabanBoardTwi *twi) {
    if (twi->stuck) {
        twi->stuckStarts++;
        twi->op = OP_START; /* waits for a free bus that never comes */
        Trace(twi, "START held off: SDA is stuck low");
        return;
    }
    Begin(twi, OP_START, 1);
}

static avr_cycle_count_t OnDone(avr_t *avr, avr_cycle_count_t when, void *parameter) {
    (void)avr;
    (void)when;
    LabanBoardTwi *twi = parameter;
    const Operation op = twi->op;
    twi->op = OP_NONE;
    const uint64_t now = Now(twi);
    switch (op) {
    case OP_START: {
        const bool repeated = twi->holding;
        if (repeated) {
            twi->repeatedStarts++;
        } else {
            twi->starts++;
            twi->holding = true;
            twi->transactionStart = now;
        }
        twi->peer = NULL;
        Trace(twi, "%s", repeated ? "repeated START" : "START");
        Finish(twi, repeated ? ST_REP_START : ST_START);
        break;
    }
    case OP_ADDRESS: {
        const uint8_t address = twi->opByte >> 1;
        twi->reading = (twi->opByte & 1u) != 0;
        LabanBoardDevice *device = Find(twi, address);
        twi->peer = device;
        if (device != NULL) {
            device->transfers++;
            device->inTransaction = true;
            device->ops->begin(device->chip, twi->reading, now);
            Trace(twi, "0x%02x %s: ACK (%s)", address, twi->reading ? "read" : "write", device->name);
            Finish(twi, twi->reading ? ST_MR_SLA_ACK : ST_MT_SLA_ACK);
        } else {
            twi->nacks[address & 0x7Fu]++;
            Trace(twi, "0x%02x %s: NACK (nothing at that address)", address, twi->reading ? "read" : "write");
            Finish(twi, twi->reading ? ST_MR_SLA_NACK : ST_MT_SLA_NACK);
        }
        break;
    }
    case OP_TRANSMIT: {
        bool ack = false;
        if (twi->peer != NULL && !twi->reading) {
            ack = twi->peer->ops->write(twi->peer->chip, twi->opByte, now);
            twi->peer->bytesWritten++;
        }
        Trace(twi, "wrote 0x%02x: %s", twi->opByte, ack ? "ACK" : "NACK");
        Finish(twi, ack ? ST_MT_DATA_ACK : ST_MT_DATA_NACK);
        break;
    }
    case OP_RECEIVE:
        twi->avr->data[TWDR] = twi->opByte;
        Trace(twi, "read 0x%02x, %s", twi->opByte, twi->opAck ? "ACK" : "NACK");
        Finish(twi, twi->opAck ? ST_MR_DATA_ACK : ST_MR_DATA_NACK);
        break;
    case OP_STOP:
        twi->stops++;
        Trace(twi, "STOP");
        EndTransaction(twi);
        twi->avr->data[TWCR] &= (uint8_t)~TWSTO;
        SetStatus(twi, ST_IDLE);
        if (twi->startAfterStop) {
            twi->startAfterStop = false;
            StartCondition(twi);
        }
        break;
    case OP_NONE:
        break;
    }
    return 0;
}

/* TWINT was cleared with TWEN set: start what TWCR and TWSR ask for. */
static void Act(LabanBoardTwi *twi, const uint8_t control) {
    if (twi->op != OP_NONE) {
        return; /* an action is under way (TWINT was low already) */
    }
    const bool start = (control & TWSTA) != 0;
    const bool stop = (control & TWSTO) != 0;
    if (stop) {
        if (twi->stuck && !twi->holding) {
            twi->op = OP_STOP; /* SDA cannot rise: the STOP never completes */
            return;
        }
        twi->startAfterStop = start;
        Begin(twi, OP_STOP, 1);
        return;
    }
    if (start) {
        StartCondition(twi);
        return;
    }
    const uint8_t status = twi->avr->data[TWSR] & 0xF8u;
    switch (status) {
    case ST_START:
    case ST_REP_START:
        twi->opByte = twi->avr->data[TWDR];
        Begin(twi, OP_ADDRESS, 9);
        break;
    case ST_MT_SLA_ACK:
    case ST_MT_SLA_NACK:
    case ST_MT_DATA_ACK:
    case ST_MT_DATA_NACK:
        twi->opByte = twi->avr->data[TWDR];
        Begin(twi, OP_TRANSMIT, 9);
        break;
    case ST_MR_SLA_ACK:
    case ST_MR_DATA_ACK:
    case ST_MR_SLA_NACK:
    case ST_MR_DATA_NACK:
        twi->opAck = (control & TWEA) != 0;
        twi->opByte = 0xFFu; /* nobody drives SDA: the pull-ups read as ones */
        if (twi->peer != NULL && twi->reading && (status == ST_MR_SLA_ACK || status == ST_MR_DATA_ACK)) {
            twi->opByte = twi->peer->ops->read(twi->peer->chip, Now(twi));
            twi->peer->bytesRead++;
        }
        Begin(twi, OP_RECEIVE, 9);
        break;
    default:
        break; /* 0xF8: nothing to do without a START */
    }
}

static void Abandon(LabanBoardTwi *twi) {
    if (twi->op != OP_NONE || twi->holding) {
        twi->aborts++;
        Trace(twi, "TWI switched off mid-transfer: transfer abandoned");
    }
    avr_cycle_timer_cancel(twi->avr, OnDone, twi);
    twi->op = OP_NONE;
    twi->startAfterStop = false;
    EndTransaction(twi);
    SetStatus(twi, ST_IDLE);
}

static void OnControl(avr_t *avr, avr_io_addr_t address, uint8_t value, void *parameter) {
    LabanBoardTwi *twi = parameter;
    const uint8_t before = avr->data[address];
    const bool clearInterrupt = (value & TWINT) != 0;
    uint8_t next = (uint8_t)((value & ~(TWINT | TWWC)) | (before & (TWINT | TWWC)));
    if (clearInterrupt) {
        next &= (uint8_t)~TWINT;
        avr_clear_interrupt(avr, twi->vector);
    }
    if ((before & TWSTO) != 0 && twi->op == OP_STOP) {
        next |= TWSTO; /* a STOP under way: TWSTO reads 1 until it is done */
    }
    avr->data[address] = next;
    if ((next & TWEN) == 0) {
        if ((before & TWEN) != 0) {
            Abandon(twi);
        }
        avr->data[address] = (uint8_t)(next & ~(TWINT | TWSTO));
        return;
    }
    if (clearInterrupt) {
        Act(twi, next);
    } else if ((next & TWIE) != 0 && (next & TWINT) != 0 && (before & TWIE) == 0) {
        avr_raise_interrupt(avr, twi->vector); /* the interrupt is a level: enabling it with TWINT set fires it */
    }
}

static void OnData(avr_t *avr, avr_io_addr_t address, uint8_t value, void *parameter) {
    (void)parameter;
    const uint8_t control = avr->data[TWCR];
    if ((control & TWEN) != 0 && (control & TWINT) == 0) {
        avr->data[TWCR] = (uint8_t)(control | TWWC);
        return;
    }
    avr->data[TWCR] = (uint8_t)(control & ~TWWC);
    avr->data[address] = value;
}

static void OnStatus(avr_t *avr, avr_io_addr_t address, uint8_t value, void *parameter) {
    (void)parameter;
    avr->data[address] = (uint8_t)((avr->data[address] & 0xF8u) | (value & 0x03u)); /* only TWPS is writable */
}

static uint8_t OnDataRead(avr_t *avr, avr_io_addr_t address, void *parameter) {
    (void)parameter;
    return avr->data[address];
}

static void Take(avr_t *avr, const avr_io_addr_t address, avr_io_write_t write, avr_io_read_t read, void *parameter) {
    const unsigned index = AVR_DATA_TO_IO(address);
    avr->io[index].w.c = write;
    avr->io[index].w.param = parameter;
    avr->io[index].r.c = read;
    avr->io[index].r.param = parameter;
}

LabanBoardTwi *LabanBoardTwiAttach(avr_t *avr, const bool stuck, const bool trace) {
    avr_twi_t *port = NULL;
    for (avr_io_t *io = avr->io_port; io != NULL; io = io->next) {
        if (io->kind != NULL && strcmp(io->kind, "twi") == 0) {
            port = (avr_twi_t *)io;
        }
    }
    if (port == NULL) {
        LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "simavr's %s core has no TWI: laban-board needs an ATmega328P",
                       avr->mmcu);
    }
    LabanBoardTwi *twi = calloc(1, sizeof *twi);
    if (twi == NULL) {
        LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "no memory for the TWI");
    }
    twi->avr = avr;
    twi->vector = &port->twi;
    twi->vector->raise_sticky = 1; /* TWINT stays set when the interrupt routine runs */
    twi->stuck = stuck;
    twi->trace = trace;
    Take(avr, TWCR, OnControl, NULL, twi);
    Take(avr, TWDR, OnData, OnDataRead, twi);
    Take(avr, TWSR, OnStatus, NULL, twi);
    LabanBoardTwiReset(twi);
    return twi;
}

void LabanBoardTwiAdd(LabanBoardTwi *twi, LabanBoardDevice *device) {
    if (twi->count >= LABAN_BOARD_TWI_DEVICES) {
        LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "at most %d devices on the bus", LABAN_BOARD_TWI_DEVICES);
    }
    twi->devices[twi->count++] = device;
}

void LabanBoardTwiReset(LabanBoardTwi *twi) {
    avr_cycle_timer_cancel(twi->avr, OnDone, twi);
    twi->op = OP_NONE;
    twi->startAfterStop = false;
    EndTransaction(twi);
    uint8_t *data = twi->avr->data;
    data[TWCR] = 0;
    data[TWSR] = ST_IDLE;
    data[TWDR] = 0xFFu;
}

void LabanBoardTwiPowerOn(LabanBoardTwi *twi) {
    for (unsigned i = 0; i < twi->count; ++i) {
        twi->devices[i]->ops->powerOn(twi->devices[i]->chip, Now(twi));
    }
}

void LabanBoardTwiSummary(const LabanBoardTwi *twi, FILE *out) {
    fprintf(out, "\"i2c\": {\"scl_hz\": %" PRIu32 ", \"starts\": %" PRIu64 ", \"repeated_starts\": %" PRIu64
                 ", \"stops\": %" PRIu64 ", \"aborted\": %" PRIu64 ", \"starts_held_off\": %" PRIu64
                 ", \"busy_us\": %.1f, \"nacks\": {",
            twi->sclHz, twi->starts, twi->repeatedStarts, twi->stops, twi->aborts, twi->stuckStarts,
            (double)twi->busyCycles * 1e6 / twi->avr->frequency);
    bool first = true;
    for (unsigned a = 0; a < 128u; ++a) {
        if (twi->nacks[a] != 0) {
            fprintf(out, "%s\"0x%02x\": %" PRIu64, first ? "" : ", ", a, twi->nacks[a]);
            first = false;
        }
    }
    fprintf(out, "}, \"devices\": {");
    for (unsigned i = 0; i < twi->count; ++i) {
        const LabanBoardDevice *d = twi->devices[i];
        fprintf(out, "%s", i == 0 ? "" : ", ");
        LabanBoardJsonString(out, d->name);
        fprintf(out, ": {\"transactions\": %" PRIu64 ", \"transfers\": %" PRIu64 ", \"bytes_read\": %" PRIu64
                     ", \"bytes_written\": %" PRIu64 ", \"bus_us\": %.1f",
                d->transactions, d->transfers, d->bytesRead, d->bytesWritten,
                (double)d->busCycles * 1e6 / twi->avr->frequency);
        if (d->ops->summary != NULL) {
            fprintf(out, ", ");
            d->ops->summary(d->chip, out);
        }
        fprintf(out, "}");
    }
    fprintf(out, "}}");
}
