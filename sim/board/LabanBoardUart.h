/**
 * @file LabanBoardUart.h
 * @brief USART0 to the host: the AVR's output bytes as they are sent, the host's input
 *        paced as a serial line delivers it.
 */
#ifndef LABAN_BOARD_UART_H
#define LABAN_BOARD_UART_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <sim_avr.h>

typedef struct LabanBoardUart LabanBoardUart;

/** Called with the bytes the AVR sent: at each '\n' (lineEnd), when the buffer fills,
 *  and on LabanBoardUartFlush. `endCycle`: when the last byte's stop bit has left the
 *  pin. */
typedef void (*LabanBoardUartSink)(void *context, const uint8_t *bytes, size_t count, uint64_t endCycle,
                                   bool lineEnd);

LabanBoardUart *LabanBoardUartAttach(avr_t *avr, LabanBoardUartSink sink, void *context);

/** Queues bytes from the host; they reach the AVR one frame time apart, each when its
 *  receiver has taken the one before. */
void LabanBoardUartSend(LabanBoardUart *uart, const uint8_t *bytes, size_t count);

/** Hands buffered output to the sink. */
void LabanBoardUartFlush(LabanBoardUart *uart);

/** The AVR was reset: host bytes not yet delivered are lost (counted), as on a board
 *  whose receiver is off until the firmware starts it. */
void LabanBoardUartReset(LabanBoardUart *uart);

/** Host bytes waiting to be delivered. */
size_t LabanBoardUartPending(const LabanBoardUart *uart);

/** Writes the "uart" member of the summary (no trailing comma). */
void LabanBoardUartSummary(const LabanBoardUart *uart, FILE *out);

#endif
