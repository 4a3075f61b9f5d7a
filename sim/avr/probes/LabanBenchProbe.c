/**
 * @file LabanBenchProbe.c
 * @brief A stand-in for an estimator whose cycles and stack are known exactly, so that
 *        the runner's measurements can be checked (tests/python/test_avr.py). It takes
 *        the place of LabanBenchEstimator.c in the "probe" build.
 *
 * Each input record chooses: input[0] the probe, input[1] its size n:
 *  0 cycles: stage 2 runs OUT + 7 NOP (8 cycles: OUT and NOP take one cycle each, per
 *    the AVR instruction set manual), stage 3 runs OUT + a loop of n passes of
 *    SBIW (2 cycles) and BRNE (2 taken, 1 not): 1 + 4n - 1 = 4n cycles; n >= 1;
 *  1 stack: a recursion n deep in which every level pushes one byte and calls the next
 *    (2 bytes of return address), and the deepest pushes one byte: the update then
 *    needs exactly 3n + 3 bytes below the stack pointer at its start (the first call's
 *    return address is 2 of them);
 *  2 crash: a jump to the last word of flash, after which execution leaves the flash;
 *  3 hang: a loop that never ends;
 *  4 a stage marker out of range (16);
 *  5 an update that returns with its stage still open.
 */
#include <stdint.h>

#include "../LabanBenchEstimator.h"
#include "LabanBenchMailbox.h"
#include "LabanConfig.h"

const char LabanBenchEstimatorName[] = "probe";

static float last;

uint16_t LabanBenchEstimatorStateSize(void) { return (uint16_t)sizeof last; }

void LabanBenchEstimatorInitialise(void) { last = 0.0f; }

/* r24 = depth: push, recurse, pop; the deepest level pushes r1 (always 0). */
__asm__(".section .text.LabanProbeRecurse,\"ax\",@progbits\n"
        "LabanProbeRecurse:\n"
        "    tst r24\n"
        "    breq 1f\n"
        "    push r24\n"
        "    dec r24\n"
        "    rcall LabanProbeRecurse\n"
        "    pop r24\n"
        "    ret\n"
        "1:  push r1\n"
        "    pop r1\n"
        "    ret\n"
        ".text\n");

static void Cycles(uint16_t passes) {
    __asm__ __volatile__("out %[port], %[two]\n\t"
                         "nop\n\tnop\n\tnop\n\tnop\n\tnop\n\tnop\n\tnop\n\t"
                         "out %[port], %[three]\n\t"
                         "1: sbiw %[passes], 1\n\t"
                         "brne 1b\n\t"
                         "out %[port], %[one]\n\t"
                         : [passes] "+w"(passes)
                         : [port] "I"(LABAN_BENCH_STAGE_PORT - 0x20), [one] "r"((uint8_t)1), [two] "r"((uint8_t)2),
                           [three] "r"((uint8_t)3));
}

static void Stack(uint8_t depth) {
    __asm__ __volatile__("mov r24, %[depth]\n\t"
                         "call LabanProbeRecurse\n\t"
                         :
                         : [depth] "r"(depth)
                         : "r24", "memory");
}

void LabanBenchEstimatorUpdate(const float *const input) {
    const uint8_t probe = (uint8_t)input[0];
    const uint16_t size = (uint16_t)input[1];
    LABAN_STAGE(LABAN_STAGE_UPDATE);
    if (probe == 0) {
        Cycles(size);
    } else if (probe == 1) {
        Stack((uint8_t)size);
    } else if (probe == 2) {
        __asm__ __volatile__("jmp 0x7ffe");
    } else if (probe == 3) {
        for (;;) {
            __asm__ __volatile__("");
        }
    } else if (probe == 4) {
        LABAN_STAGE(LABAN_BENCH_STAGES);
    } else if (probe == 5) {
        return;
    }
    LABAN_STAGE(0);
    last = input[1];
}

void LabanBenchEstimatorOutput(float *const output) {
    output[0] = last;
    output[1] = 0.0f;
    output[2] = 0.0f;
    output[3] = 0.0f;
}
