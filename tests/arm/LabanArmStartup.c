/*
 * Start-up for the C unit tests on an emulated Cortex-M3 or Cortex-M4F (QEMU's
 * mps2-an385 and mps2-an386, memory map in mps2.ld), linked with newlib and its
 * semihosting library (rdimon) instead of newlib's own start-up (-nostartfiles):
 *   - the vector table (the initial stack pointer is word 0, written by mps2.ld);
 *   - reset: the FPU switched on (hard-float builds), .data copied, .bss zeroed, the
 *     stack painted, semihosting's stdin/stdout/stderr opened, then exit(main()):
 *     exit reaches QEMU through semihosting and becomes its exit status;
 *   - _sbrk bounded by the heap that mps2.ld leaves;
 *   - a fault, or a stack that overflowed into its guard, prints what happened and
 *     ends QEMU with a failure instead of hanging or passing.
 */
#include <errno.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

/* Defined by mps2.ld. */
extern uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[];
extern uint32_t __stack_bottom[], __stack_top[];
extern char __heap_start[], __heap_end[];

/* newlib's semihosting library (librdimon). */
extern void initialise_monitor_handles(void);

extern int main(void);

void LabanArmReset(void);
void LabanArmFault(void);
void LabanArmFaultReport(const uint32_t *frame, uint32_t exceptionReturn);
extern uint64_t labanArmFaultStack[128];
void *_sbrk(ptrdiff_t increment);

#define STACK_PAINT 0x57ac57acu
#define STACK_GUARD_WORDS 64u /* the lowest 256 bytes of the stack */

/* Semihosting operations (Arm's "Semihosting for AArch32 and AArch64"). */
#define SEMIHOSTING_SYS_WRITE0 0x04u
#define SEMIHOSTING_SYS_EXIT 0x18u
#define SEMIHOSTING_ADP_STOPPED_RUN_TIME_ERROR 0x20023u /* QEMU exits with status 1 */

static uint32_t Semihosting(uint32_t operation, const void *argument) {
    register uint32_t r0 __asm__("r0") = operation;
    register const void *r1 __asm__("r1") = argument;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

static void Write(const char *const text) { (void)Semihosting(SEMIHOSTING_SYS_WRITE0, text); }

static void WriteHex(const char *const name, const uint32_t value) {
    char text[16] = " ";
    size_t i = 1;
    for (const char *c = name; *c != '\0' && i < 5; c++) text[i++] = *c;
    text[i++] = '=';
    for (int shift = 28; shift >= 0; shift -= 4) text[i++] = "0123456789abcdef"[(value >> shift) & 0xfu];
    text[i] = '\0';
    Write(text);
}

/* Ends QEMU with a failure, without going through newlib (whose state may be broken). */
static void Abort(void) {
    for (;;) (void)Semihosting(SEMIHOSTING_SYS_EXIT, (const void *)SEMIHOSTING_ADP_STOPPED_RUN_TIME_ERROR);
}

void LabanArmReset(void) {
#if defined(__ARM_FP)
    /* CPACR: full access to coprocessors 10 and 11 (the FPU) before any float instruction. */
    *(volatile uint32_t *)0xe000ed88u |= 0xfu << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
#endif
    for (uint32_t *source = __data_load, *target = __data_start; target < __data_end;) *target++ = *source++;
    for (uint32_t *target = __bss_start; target < __bss_end;) *target++ = 0;
    /* Paint the stack below the current frame: a guard word found overwritten means overflow. */
    uint32_t *stack;
    __asm__ volatile("mov %0, sp" : "=r"(stack));
    for (volatile uint32_t *word = __stack_bottom; word < stack - 16;) *word++ = STACK_PAINT;

    initialise_monitor_handles();
    const int status = main();
    for (uint32_t i = 0; i < STACK_GUARD_WORDS; i++) {
        if (__stack_bottom[i] != STACK_PAINT) {
            fprintf(stderr, "error: the stack overflowed its %u bytes (LABAN_ARM_STACK_SIZE in mps2.ld)\n",
                    (unsigned)((uintptr_t)__stack_top - (uintptr_t)__stack_bottom));
            exit(3);
        }
    }
    exit(status);
}

/* The report runs on a stack of its own: the fault may come from a stack overflow. */
uint64_t labanArmFaultStack[128];

/* Every fault (HardFault, MemManage, BusFault, UsageFault, NMI) comes here: which stack
 * the exception frame is on is in bit 2 of EXC_RETURN (lr). */
__attribute__((naked)) void LabanArmFault(void) {
    __asm__ volatile(
        "tst lr, #4\n\t"
        "ite eq\n\t"
        "mrseq r0, msp\n\t"
        "mrsne r0, psp\n\t"
        "mov r1, lr\n\t"
        "ldr r2, =labanArmFaultStack + 1024\n\t"
        "mov sp, r2\n\t"
        "b LabanArmFaultReport\n\t");
}

void LabanArmFaultReport(const uint32_t *const frame, const uint32_t exceptionReturn) {
    volatile const uint32_t *const scb = (volatile const uint32_t *)0xe000ed00u;
    if (frame < __stack_bottom + 8) {
        Write("error: fault after the stack overflowed (LABAN_ARM_STACK_SIZE in mps2.ld)\n");
        Abort();
    }
    Write("error: fault");
    WriteHex("pc", frame[6]);
    WriteHex("lr", frame[5]);
    WriteHex("xpsr", frame[7]);
    WriteHex("icsr", scb[0x04 / 4]);  /* the active exception's number */
    WriteHex("cfsr", scb[0x28 / 4]);  /* MemManage, BusFault and UsageFault status */
    WriteHex("hfsr", scb[0x2c / 4]);
    WriteHex("mmfa", scb[0x34 / 4]);  /* MemManage fault address */
    WriteHex("bfar", scb[0x38 / 4]);  /* BusFault address */
    WriteHex("excr", exceptionReturn);
    Write("\n(arm-none-eabi-addr2line -e TEST.elf PC names the function)\n");
    Abort();
}

void *_sbrk(const ptrdiff_t increment) {
    static char *top = __heap_start;
    if (increment > __heap_end - top || increment < __heap_start - top) {
        errno = ENOMEM;
        return (void *)-1;
    }
    char *const previous = top;
    top += increment;
    return previous;
}

typedef void (*LabanArmHandler)(void);

/* Vectors 1..15; vector 0, the initial stack pointer, comes first from mps2.ld. The
 * tests enable no interrupt, so none of the external vectors is needed. */
__attribute__((section(".vectors"), used)) static const LabanArmHandler kVectors[15] = {
    LabanArmReset, /* 1 reset */
    LabanArmFault, /* 2 NMI */
    LabanArmFault, /* 3 HardFault */
    LabanArmFault, /* 4 MemManage */
    LabanArmFault, /* 5 BusFault */
    LabanArmFault, /* 6 UsageFault */
    NULL,          /* 7..10 reserved */
    NULL,
    NULL,
    NULL,
    LabanArmFault, /* 11 SVCall */
    LabanArmFault, /* 12 DebugMonitor */
    NULL,          /* 13 reserved */
    LabanArmFault, /* 14 PendSV */
    LabanArmFault, /* 15 SysTick */
};
