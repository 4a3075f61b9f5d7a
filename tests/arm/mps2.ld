/*
 * Memory map of the Arm MPS2 boards with the AN385 (Cortex-M3) and AN386 (Cortex-M4)
 * FPGA images, as QEMU's mps2-an385 and mps2-an386 machines model them (the two have
 * the same map; QEMU's docs/system/arm/mps2.rst and hw/arm/mps2.c):
 *   0x00000000  ZBT SSRAM1, 4 MiB: where the core reads its vector table at reset;
 *               the program runs from here as it would from flash;
 *   0x20000000  ZBT SSRAM2 and 3, 4 MiB: data, stack and heap.
 * The stack sits at the bottom of RAM, below the data, so that an overflow never
 * overwrites a test's variables; its lowest words are a guard that LabanArmStartup.c
 * checks when main returns.
 */
MEMORY
{
    CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM  (rw)  : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(LabanArmReset)

/* Some tests keep their arrays on the stack (test_kalman2 about 40 kB); the guard at
 * the bottom says when this is too small. */
LABAN_ARM_STACK_SIZE = 128K;

SECTIONS
{
    .text :
    {
        LONG(__stack_top)           /* vector 0: the initial stack pointer */
        KEEP(*(.vectors))           /* vectors 1..15: reset and the faults */
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > CODE

    .ARM.exidx :
    {
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    } > CODE

    .stack (NOLOAD) :
    {
        . = ALIGN(8);
        __stack_bottom = .;
        . += LABAN_ARM_STACK_SIZE;
        __stack_top = .;
    } > RAM

    /* Initialised data: stored after the code, copied into RAM at reset. */
    .data :
    {
        . = ALIGN(4);
        __data_start = .;
        *(.data .data.*)
        . = ALIGN(4);
        __data_end = .;
    } > RAM AT > CODE
    __data_load = LOADADDR(.data);

    .bss (NOLOAD) :
    {
        . = ALIGN(4);
        __bss_start = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        __bss_end = .;
    } > RAM

    /* The heap (newlib's malloc, through _sbrk) takes the rest of RAM. */
    __heap_start = ALIGN(__bss_end, 8);
    __heap_end = ORIGIN(RAM) + LENGTH(RAM);
    PROVIDE(end = __heap_start);
}
