/**
 * @file LabanBoardUart.c
 * @brief USART0 through simavr's UART IRQs, with simavr 1.6's known problems worked
 *        around.
 *
 *  - Output: the harness listens on UART_IRQ_OUTPUT (each byte written to UDR0) and
 *    passes the bytes on unchanged; it does not use simavr's uart_pty part, whose
 *    output stalls after some hundreds of lines in 1.6. A byte's end time is when its
 *    frame has left the pin (the transmitter sends one frame after the other).
 *  - Frame time: simavr 1.6 counts a parity bit in every frame (11 bits for 8N1), so
 *    the UART ran 10 % slow; the harness sets the frame time from UBRR0, U2X0, the data
 *    bits, parity and stop bits each time the firmware writes them (8N1 at 115200 with
 *    U2X: 17 × 8 × 10 = 1360 cycles, 85 µs).
 *  - Input: simavr 1.6 stops taking input after it has signalled XOFF (its receive FIFO
 *    was full) and never signals XON again. The harness never fills that FIFO: it hands
 *    keeps that FIFO a few bytes deep (INPUT_FILL), topped up once per frame time and
 *    only while the AVR's receiver is on; simavr's receive pump then makes one byte
 *    ready per frame time, as a serial line delivers them, however long the text. A
 *    firmware that does not read them holds the host back instead (no overrun is
 *    modelled).
 *  - simavr's polling usleep and console echo (AVR_UART_FLAG_POLL_SLEEP, _STDIO) are
 *    switched off: they cost wall time and print on stdout.
 */
#include "LabanBoardUart.h"

#include <inttypes.h>
#include <stdlib.h>
#include <string.h>

#include <avr_uart.h>
#include <sim_io.h>
#include <sim_irq.h>

#include "LabanBoardLog.h"

#define UCSR0A 0xC0u
#define UCSR0B 0xC1u
#define UCSR0C 0xC2u
#define UBRR0L 0xC4u
#define UBRR0H 0xC5u

#define U2X0 0x02u
#define RXEN0 0x10u
#define UCSZ02 0x04u

#define OUTPUT_BUFFER 4096u
/** Host bytes kept in simavr's receive FIFO at most (it holds 64; full raises XOFF). */
#define INPUT_FILL 4u

struct LabanBoardUart {
    avr_t *avr;
    avr_uart_t *port;
    LabanBoardUartSink sink;
    void *context;
    avr_irq_t *input;
    /* simavr's handlers that the harness calls before its own */
    avr_io_write_t chained[3];
    void *chainedParameter[3];
    uint64_t frameCycles;
    uint32_t baud;
    /* output */
    uint8_t out[OUTPUT_BUFFER];
    size_t outCount;
    uint64_t txEnd;
    uint64_t bytesOut, linesOut;
    /* input */
    uint8_t *in;
    size_t inHead, inCount, inCapacity;
    bool inputTimer;
    uint64_t bytesIn, inputDropped;
};

static uint64_t Now(const LabanBoardUart *uart) {
    return (uint64_t)uart->avr->cycle;
}

static void Frame(LabanBoardUart *uart) {
    const uint8_t *data = uart->avr->data;
    const unsigned divider = ((unsigned)(data[UBRR0H] & 0x0Fu) << 8) | data[UBRR0L];
    const unsigned perBit = (divider + 1u) * ((data[UCSR0A] & U2X0) != 0 ? 8u : 16u);
    const unsigned size = ((data[UCSR0C] >> 1) & 0x03u) | ((data[UCSR0B] & UCSZ02) != 0 ? 4u : 0u);
    static const unsigned dataBits[8] = {5, 6, 7, 8, 8, 8, 8, 9};
    const unsigned parity = (data[UCSR0C] & 0x30u) != 0 ? 1u : 0u;
    const unsigned stop = (data[UCSR0C] & 0x08u) != 0 ? 2u : 1u;
    uart->frameCycles = (uint64_t)perBit * (1u + dataBits[size] + parity + stop);
    uart->baud = (uint32_t)(uart->avr->frequency / perBit);
    uart->port->cycles_per_byte = uart->frameCycles;
}

static void OnConfig(avr_t *avr, avr_io_addr_t address, uint8_t value, void *parameter) {
    LabanBoardUart *uart = parameter;
    const unsigned slot = address == UCSR0A ? 0u : address == UBRR0L ? 1u : 2u;
    if (uart->chained[slot] != NULL) {
        uart->chained[slot](avr, address, value, uart->chainedParameter[slot]);
    } else {
        avr->data[address] = value;
    }
    Frame(uart);
}

static void Chain(LabanBoardUart *uart, const avr_io_addr_t address, const unsigned slot) {
    const unsigned index = AVR_DATA_TO_IO(address);
    uart->chained[slot] = uart->avr->io[index].w.c;
    uart->chainedParameter[slot] = uart->avr->io[index].w.param;
    uart->avr->io[index].w.c = OnConfig;
    uart->avr->io[index].w.param = uart;
}

static void OnOutput(avr_irq_t *irq, uint32_t value, void *parameter) {
    (void)irq;
    LabanBoardUart *uart = parameter;
    const uint64_t now = Now(uart);
    uart->txEnd = (uart->txEnd > now ? uart->txEnd : now) + uart->frameCycles;
    uart->out[uart->outCount++] = (uint8_t)value;
    uart->bytesOut++;
    if (value == '\n') {
        uart->linesOut++;
        uart->sink(uart->context, uart->out, uart->outCount, uart->txEnd, true);
        uart->outCount = 0;
    } else if (uart->outCount == OUTPUT_BUFFER) {
        LabanBoardUartFlush(uart);
    }
}

/* Bytes in simavr's receive FIFO (64 entries): they reach RXC one frame time apart. */
static unsigned InFifo(const LabanBoardUart *uart) {
    return (unsigned)(uart->port->input.write - uart->port->input.read) & (uart_fifo_fifo_size - 1u);
}

/* Every frame time while the host has bytes waiting: keep simavr's receive FIFO topped
 * up to a few bytes (never near full, which would raise XOFF), so that its receive pump,
 * which makes one byte ready per frame time, never runs dry while the host sends. */
static avr_cycle_count_t OnInput(avr_t *avr, avr_cycle_count_t when, void *parameter) {
    LabanBoardUart *uart = parameter;
    if ((avr->data[UCSR0B] & RXEN0) != 0) {
        while (uart->inCount > 0 && InFifo(uart) < INPUT_FILL) {
            const uint8_t byte = uart->in[uart->inHead++];
            uart->inCount--;
            uart->bytesIn++;
            avr_raise_irq(uart->input, byte);
        }
    }
    if (uart->inCount == 0) {
        uart->inHead = 0;
        uart->inputTimer = false;
        return 0;
    }
    return when + uart->frameCycles;
}

LabanBoardUart *LabanBoardUartAttach(avr_t *avr, LabanBoardUartSink sink, void *context) {
    avr_uart_t *port = NULL;
    for (avr_io_t *io = avr->io_port; io != NULL; io = io->next) {
        if (io->kind != NULL && strcmp(io->kind, "uart") == 0 && ((avr_uart_t *)io)->name == '0') {
            port = (avr_uart_t *)io;
        }
    }
    if (port == NULL) {
        LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "simavr's %s core has no USART0: laban-board needs an ATmega328P",
                       avr->mmcu);
    }
    LabanBoardUart *uart = calloc(1, sizeof *uart);
    if (uart == NULL) {
        LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "no memory for the UART");
    }
    uart->avr = avr;
    uart->port = port;
    uart->sink = sink;
    uart->context = context;
    uint32_t flags = 0;
    avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), OnOutput, uart);
    uart->input = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
    Chain(uart, UCSR0A, 0);
    Chain(uart, UBRR0L, 1);
    Chain(uart, UCSR0C, 2);
    Frame(uart);
    return uart;
}

void LabanBoardUartSend(LabanBoardUart *uart, const uint8_t *bytes, const size_t count) {
    if (count == 0) {
        return;
    }
    if (uart->inHead > 0 && uart->inHead + uart->inCount + count > uart->inCapacity) {
        memmove(uart->in, uart->in + uart->inHead, uart->inCount);
        uart->inHead = 0;
    }
    if (uart->inCount + count > uart->inCapacity) {
        size_t capacity = uart->inCapacity > 0 ? uart->inCapacity : 256u;
        while (capacity < uart->inCount + count) {
            capacity *= 2u;
        }
        uint8_t *grown = realloc(uart->in, capacity);
        if (grown == NULL) {
            LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "no memory for %zu bytes of UART input", capacity);
        }
        uart->in = grown;
        uart->inCapacity = capacity;
    }
    memcpy(uart->in + uart->inHead + uart->inCount, bytes, count);
    uart->inCount += count;
    if (!uart->inputTimer) {
        uart->inputTimer = true;
        avr_cycle_timer_register(uart->avr, 1, OnInput, uart);
    }
}

void LabanBoardUartFlush(LabanBoardUart *uart) {
    if (uart->outCount > 0) {
        uart->sink(uart->context, uart->out, uart->outCount, uart->txEnd, false);
        uart->outCount = 0;
    }
}

void LabanBoardUartReset(LabanBoardUart *uart) {
    /* avr_reset has cancelled the input timer with every other cycle timer. */
    uart->inputDropped += uart->inCount;
    uart->inCount = 0;
    uart->inHead = 0;
    uart->inputTimer = false;
    Frame(uart);
}

size_t LabanBoardUartPending(const LabanBoardUart *uart) {
    return uart->inCount;
}

void LabanBoardUartSummary(const LabanBoardUart *uart, FILE *out) {
    fprintf(out, "\"uart\": {\"baud\": %" PRIu32 ", \"frame_cycles\": %" PRIu64 ", \"bytes_out\": %" PRIu64
                 ", \"lines_out\": %" PRIu64 ", \"bytes_in\": %" PRIu64 ", \"input_pending\": %zu"
                 ", \"input_dropped_at_reset\": %" PRIu64 "}",
            uart->baud, uart->frameCycles, uart->bytesOut, uart->linesOut, uart->bytesIn, uart->inCount,
            uart->inputDropped);
}
