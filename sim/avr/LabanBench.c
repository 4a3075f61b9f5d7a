/**
 * @file LabanBench.c
 * @brief The AVR side of the bench: initialises the code under test, announces its
 *        mailbox to the runner, then per step asks for an input record, updates, and
 *        leaves the output in the mailbox (protocol: sim/LabanBenchMailbox.h).
 *
 * Built with avr-gcc for the ATmega328P with the core's flags (tools/check_targets.sh);
 * the estimator calls are all in LabanBenchEstimator.c.
 */
#include <stdint.h>
#include <string.h>

#include "LabanBenchEstimator.h"
#include "LabanBenchMailbox.h"
#include "LabanConfig.h"

/** The linker's end of .data and .bss: the stack may grow down to here. */
extern char __heap_start;

static LabanBenchMailbox mailbox;

#define PORT(address) (*(volatile uint8_t *)(address))

/* The runner reads and writes the mailbox while the program writes a port: no access
 * to it may move across that write. */
#define BARRIER() __asm__ __volatile__("" ::: "memory")

static void Announce(void) {
    mailbox.magic = LABAN_BENCH_MAGIC;
    mailbox.version = LABAN_BENCH_VERSION;
    mailbox.stateSize = LabanBenchEstimatorStateSize();
    mailbox.staticEnd = (uint16_t)(uintptr_t)&__heap_start;
    mailbox.inputFloats = LABAN_BENCH_INPUT_FLOATS;
    mailbox.outputFloats = LABAN_BENCH_OUTPUT_FLOATS;
    strncpy(mailbox.name, LabanBenchEstimatorName, LABAN_BENCH_NAME_SIZE);
    const uint16_t address = (uint16_t)(uintptr_t)&mailbox;
    BARRIER();
    PORT(LABAN_BENCH_ADDRESS_PORT) = (uint8_t)address;
    PORT(LABAN_BENCH_ADDRESS_PORT) = (uint8_t)(address >> 8);
    PORT(LABAN_BENCH_COMMAND_PORT) = LABAN_BENCH_ANNOUNCE;
    BARRIER();
}

int main(void) {
    LabanBenchEstimatorInitialise();
    Announce();
    for (;;) {
        BARRIER();
        PORT(LABAN_BENCH_COMMAND_PORT) = LABAN_BENCH_NEXT;
        BARRIER();
        if (mailbox.status != LABAN_BENCH_INPUT) {
            break;
        }
        LabanBenchEstimatorUpdate(mailbox.input);
        LabanBenchEstimatorOutput(mailbox.output);
    }
    /* Sleep with interrupts off: simavr ends the run. */
    __asm__ __volatile__("cli\n\tsleep" ::: "memory");
    return 0;
}
