/**
 * @file LabanSimRunner.c
 * @brief laban-sim: runs an AVR program (an ELF built with avr-gcc) in simavr, cycle
 *        by cycle, and measures it.
 *
 *   laban-sim [options] PROGRAM.elf
 *
 * Two modes:
 *  - bench (--input): the program is a bench program (sim/avr/LabanBench.c) that
 *    announces a mailbox (sim/LabanBenchMailbox.h). Per step the runner writes one
 *    input record from the --input file into it and, at the next step, takes the
 *    output; it writes one step record per input record to --output (see StepRecord)
 *    and a JSON summary to stdout;
 *  - plain (no --input): the program runs until it stops (sleep with interrupts off)
 *    or --cycles have passed; the summary gives the cycles per stage.
 * In both, writes to GPIOR0 mark stages (LABAN_BENCH_STAGE_PORT): the cycles from a
 * write of n to the next write are stage n's (a stage's count includes the one-cycle
 * OUT that opened it). An "update" is a span from a write of a nonzero stage after 0
 * to the next write of 0: its stack use is measured exactly (SRAM from the end of
 * static data to the stack pointer is filled with a pattern when it starts; the
 * deepest byte that changed is found when it ends).
 *
 * Errors say what went wrong and what to do, on stderr, with these exit codes:
 * 2 usage or files, 3 no mailbox, 4 the program crashed, 5 a time limit, 6 the
 * program broke the protocol. The simavr library's own messages are passed on,
 * prefixed "simavr:".
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <inttypes.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_io.h>

#include "LabanBenchMailbox.h"

#define EXIT_USAGE 2
#define EXIT_NO_MAILBOX 3
#define EXIT_CRASH 4
#define EXIT_TIMEOUT 5
#define EXIT_PROTOCOL 6

/** The byte SRAM below the stack is filled with; a stack byte that happens to equal it
 *  at the deepest point would be missed (one byte, rarely). */
#define STACK_PATTERN 0xA5u
/** First SRAM address of the ATmega328P (below: registers and I/O). */
#define SRAM_START 0x100u

/** One record per input record, in --output: little-endian, 4-byte fields. */
typedef struct {
    uint32_t cycles[LABAN_BENCH_STAGES]; /* [0]: all stages of the step; [n]: stage n */
    uint32_t stack;                      /* bytes: deepest update of the step, below the SP at its start */
    uint32_t updates;                    /* updates (stage spans) in the step */
    float output[LABAN_BENCH_OUTPUT_FLOATS];
} StepRecord;

typedef struct {
    const char *program;
    const char *mcu;
    uint32_t frequency;
    const char *inputPath;
    const char *outputPath;
    uint64_t stepCycles;  /* most cycles one step may take */
    uint64_t startCycles; /* most cycles before the mailbox is announced */
    uint64_t cycles;      /* plain mode: cycles to run */
    bool verbose;
} Options;

typedef struct {
    Options options;
    avr_t *avr;
    FILE *input;
    FILE *output;
    /* protocol */
    uint16_t addressLatch;
    unsigned addressBytes;
    bool announced;
    uint16_t mailbox;
    LabanBenchMailbox header;
    bool finished;
    uint64_t steps;       /* input records handed over */
    bool stepOpen;
    avr_cycle_count_t lastContact; /* cycle of the announce or the last request for input */
    StepRecord record;
    /* stages */
    uint8_t stage;
    avr_cycle_count_t stageSince;
    uint64_t stageTotals[LABAN_BENCH_STAGES];
    uint64_t updates;
    /* stack */
    uint16_t updateSp;
    uint32_t stackMax;
    uint16_t lowestTouched;
    /* failure inside a callback, reported by the main loop */
    int failure;
    char message[1024];
} Runner;

static Runner runner;

static char simavrLog[2048];

/* Keeps simavr's messages: the last ones are quoted in an error, all are passed on. */
static void Logger(avr_t *avr, const int level, const char *format, va_list arguments) {
    const int threshold = (avr != NULL) ? avr->log : LOG_ERROR;
    char line[512];
    vsnprintf(line, sizeof line, format, arguments);
    size_t length = strlen(line);
    while (length > 0 && (line[length - 1] == '\n' || line[length - 1] == ' ')) {
        line[--length] = '\0';
    }
    if (level <= LOG_ERROR && length > 0) {
        size_t used = strlen(simavrLog);
        const char *separator = used > 0 ? "; " : "";
        if (used + length + 3 >= sizeof simavrLog) {
            used = 0;
            separator = "";
        }
        snprintf(simavrLog + used, sizeof simavrLog - used, "%s%s", separator, line);
    }
    if (length > 0 && (level <= threshold || level <= LOG_ERROR)) {
        fprintf(stderr, "simavr: %s\n", line);
    }
}

static void Fail(const int code, const char *format, ...) {
    va_list arguments;
    va_start(arguments, format);
    fprintf(stderr, "laban-sim: error: ");
    vfprintf(stderr, format, arguments);
    fputc('\n', stderr);
    va_end(arguments);
    exit(code);
}

/* Records a failure found inside a simavr callback and stops the core; the main loop
 * reports it once avr_run returns. */
static void FailInside(const int code, const char *format, ...) {
    if (runner.failure != 0) {
        return;
    }
    va_list arguments;
    va_start(arguments, format);
    vsnprintf(runner.message, sizeof runner.message, format, arguments);
    va_end(arguments);
    runner.failure = code;
    runner.avr->state = cpu_Done;
}

static uint16_t StackPointer(const avr_t *avr) {
    return (uint16_t)(avr->data[R_SPL] | (avr->data[R_SPH] << 8));
}

static uint64_t Number(const char *text, const char *option) {
    char *end = NULL;
    errno = 0;
    const unsigned long long value = strtoull(text, &end, 0);
    if (errno != 0 || end == text || *end != '\0') {
        Fail(EXIT_USAGE, "%s takes a whole number, not '%s'", option, text);
    }
    return (uint64_t)value;
}

static void Usage(FILE *stream) {
    fprintf(stream,
            "usage: laban-sim [options] PROGRAM.elf\n"
            "Runs an AVR program in simavr and counts its cycles per stage (writes to GPIOR0).\n"
            "  --mcu NAME          simavr core (default atmega328p)\n"
            "  --frequency HZ      clock (default 16000000)\n"
            "  --input FILE        bench mode: float32 input records, streamed through the mailbox\n"
            "  --output FILE       bench mode: one step record per input record\n"
            "  --step-cycles N     most cycles one step may take (default 20000000)\n"
            "  --start-cycles N    most cycles before the mailbox is announced (default 20000000)\n"
            "  --cycles N          plain mode: cycles to run (default 100000000)\n"
            "  --verbose           pass on simavr's warnings too\n");
}

static Options ParseOptions(const int argc, char **argv) {
    Options options = {.mcu = "atmega328p", .frequency = 16000000u, .stepCycles = 20000000u,
                       .startCycles = 20000000u, .cycles = 100000000u};
    for (int i = 1; i < argc; ++i) {
        const char *argument = argv[i];
        const bool hasValue = i + 1 < argc;
        if (strcmp(argument, "--help") == 0 || strcmp(argument, "-h") == 0) {
            Usage(stdout);
            exit(0);
        } else if (strcmp(argument, "--verbose") == 0) {
            options.verbose = true;
        } else if (argument[0] == '-' && argument[1] == '-' && !hasValue) {
            Fail(EXIT_USAGE, "%s needs a value (see laban-sim --help)", argument);
        } else if (strcmp(argument, "--mcu") == 0) {
            options.mcu = argv[++i];
        } else if (strcmp(argument, "--frequency") == 0) {
            options.frequency = (uint32_t)Number(argv[++i], argument);
        } else if (strcmp(argument, "--input") == 0) {
            options.inputPath = argv[++i];
        } else if (strcmp(argument, "--output") == 0) {
            options.outputPath = argv[++i];
        } else if (strcmp(argument, "--step-cycles") == 0) {
            options.stepCycles = Number(argv[++i], argument);
        } else if (strcmp(argument, "--start-cycles") == 0) {
            options.startCycles = Number(argv[++i], argument);
        } else if (strcmp(argument, "--cycles") == 0) {
            options.cycles = Number(argv[++i], argument);
        } else if (argument[0] == '-') {
            Fail(EXIT_USAGE, "unknown option %s (see laban-sim --help)", argument);
        } else if (options.program == NULL) {
            options.program = argument;
        } else {
            Fail(EXIT_USAGE, "one program only: '%s' and '%s' given", options.program, argument);
        }
    }
    if (options.program == NULL) {
        Usage(stderr);
        Fail(EXIT_USAGE, "no program given: name an AVR ELF file, e.g. build/sim/avr/bench-laban.elf");
    }
    if ((options.inputPath == NULL) != (options.outputPath == NULL)) {
        Fail(EXIT_USAGE, "bench mode needs both --input and --output");
    }
    return options;
}

/* --- stages and stack ------------------------------------------------------------ */

static void StartUpdate(avr_t *avr) {
    runner.updateSp = StackPointer(avr);
    if (runner.announced && runner.updateSp >= runner.header.staticEnd) {
        /* Everything from the end of static data to the SP (inclusive: the SP points at
         * the next free byte) is free; mark it. */
        memset(avr->data + runner.header.staticEnd, STACK_PATTERN,
               (size_t)(runner.updateSp - runner.header.staticEnd) + 1u);
    }
}

static void EndUpdate(void) {
    if (!runner.announced) {
        return;
    }
    const uint16_t start = runner.header.staticEnd;
    uint16_t lowest = (uint16_t)(runner.updateSp + 1u);
    for (uint32_t address = start; address <= runner.updateSp; ++address) {
        if (runner.avr->data[address] != STACK_PATTERN) {
            lowest = (uint16_t)address;
            break;
        }
    }
    if (lowest == start) {
        FailInside(EXIT_CRASH,
                   "the stack reached the end of static data (0x%04x) during update %" PRIu64
                   ": the update needs more than %u bytes of stack, or overwrote static data; "
                   "make it use less stack (locals, call depth) or less static RAM",
                   start, runner.updates, (unsigned)(runner.updateSp - start + 1u));
        return;
    }
    const uint32_t depth = (uint32_t)(runner.updateSp + 1u - lowest);
    if (depth > runner.record.stack) {
        runner.record.stack = depth;
    }
    if (depth > runner.stackMax) {
        runner.stackMax = depth;
    }
    if (lowest < runner.lowestTouched) {
        runner.lowestTouched = lowest;
    }
}

static void OnStage(avr_t *avr, avr_io_addr_t address, uint8_t value, void *parameter) {
    (void)parameter;
    avr->data[address] = value;
    const avr_cycle_count_t now = avr->cycle;
    if (value >= LABAN_BENCH_STAGES) {
        FailInside(EXIT_PROTOCOL,
                   "stage marker %u written to GPIOR0: stages are 1..%u (0 closes); "
                   "use the LABAN_STAGE_* numbers of src/core/LabanConfig.h",
                   value, LABAN_BENCH_STAGES - 1u);
        return;
    }
    if (runner.stage != 0) {
        const uint64_t spent = now - runner.stageSince;
        runner.stageTotals[runner.stage] += spent;
        runner.record.cycles[runner.stage] += (uint32_t)spent;
        runner.record.cycles[0] += (uint32_t)spent;
    }
    if (runner.stage == 0 && value != 0) {
        runner.updates++;
        runner.record.updates++;
        StartUpdate(avr);
    } else if (runner.stage != 0 && value == 0) {
        EndUpdate();
    }
    runner.stage = value;
    runner.stageSince = now;
}

/* --- the mailbox ---------------------------------------------------------------- */

static void ReadMailbox(LabanBenchMailbox *box) {
    memcpy(box, runner.avr->data + runner.mailbox, sizeof *box);
}

static void OnAddress(avr_t *avr, avr_io_addr_t address, uint8_t value, void *parameter) {
    (void)parameter;
    avr->data[address] = value;
    runner.addressLatch = (uint16_t)((runner.addressLatch >> 8) | ((uint16_t)value << 8));
    runner.addressBytes++;
}

static void Announce(avr_t *avr) {
    if (runner.announced) {
        FailInside(EXIT_PROTOCOL,
                   "the mailbox was announced a second time (after %" PRIu64 " steps): the program restarted "
                   "(a reset, or a jump to address 0); look for a stray function pointer or a stack overflow",
                   runner.steps);
        return;
    }
    const uint16_t address = runner.addressLatch;
    if (runner.addressBytes < 2 || address < SRAM_START || (uint32_t)address + sizeof(LabanBenchMailbox) > avr->ramend + 1u) {
        FailInside(EXIT_NO_MAILBOX,
                   "the program announced a mailbox at 0x%04x, which is not in SRAM (0x%04x..0x%04x): it must write "
                   "the address to GPIOR2, low byte then high byte, before LABAN_BENCH_ANNOUNCE (sim/avr/LabanBench.c)",
                   address, SRAM_START, (unsigned)avr->ramend);
        return;
    }
    runner.mailbox = address;
    ReadMailbox(&runner.header);
    const LabanBenchMailbox *h = &runner.header;
    if (h->magic != LABAN_BENCH_MAGIC || h->version != LABAN_BENCH_VERSION) {
        FailInside(EXIT_NO_MAILBOX,
                   "the mailbox at 0x%04x has magic 0x%08" PRIx32 " version %u, expected 0x%08lx version %u: the program "
                   "was built against another sim/LabanBenchMailbox.h; rebuild it (make sim)",
                   address, h->magic, h->version, LABAN_BENCH_MAGIC, LABAN_BENCH_VERSION);
        return;
    }
    if (h->inputFloats != LABAN_BENCH_INPUT_FLOATS || h->outputFloats != LABAN_BENCH_OUTPUT_FLOATS) {
        FailInside(EXIT_NO_MAILBOX, "the mailbox takes %u floats in and %u out, this runner %u and %u: rebuild both (make sim)",
                   h->inputFloats, h->outputFloats, LABAN_BENCH_INPUT_FLOATS, LABAN_BENCH_OUTPUT_FLOATS);
        return;
    }
    if (h->staticEnd < SRAM_START || h->staticEnd > avr->ramend) {
        FailInside(EXIT_NO_MAILBOX, "the mailbox says static data ends at 0x%04x, outside SRAM: the program "
                   "must publish &__heap_start (sim/avr/LabanBench.c)", h->staticEnd);
        return;
    }
    runner.announced = true;
    runner.lastContact = avr->cycle;
    runner.lowestTouched = (uint16_t)(avr->ramend + 1u);
}

static void WriteRecord(void) {
    LabanBenchMailbox box;
    ReadMailbox(&box);
    memcpy(runner.record.output, box.output, sizeof runner.record.output);
    if (fwrite(&runner.record, sizeof runner.record, 1, runner.output) != 1) {
        FailInside(EXIT_USAGE, "cannot write %s: %s", runner.options.outputPath, strerror(errno));
    }
    memset(&runner.record, 0, sizeof runner.record);
}

static void Next(avr_t *avr) {
    if (!runner.announced) {
        FailInside(EXIT_NO_MAILBOX, "the program asked for input before announcing its mailbox "
                   "(LABAN_BENCH_ANNOUNCE first, see sim/avr/LabanBench.c)");
        return;
    }
    if (runner.stage != 0) {
        FailInside(EXIT_PROTOCOL,
                   "stage %u was still open when step %" PRIu64 " ended: the bench must write 0 to GPIOR0 after "
                   "each update", runner.stage, runner.steps);
        return;
    }
    if (runner.stepOpen) {
        WriteRecord();
        runner.stepOpen = false;
    }
    float record[LABAN_BENCH_INPUT_FLOATS];
    const size_t got = fread(record, sizeof(float), LABAN_BENCH_INPUT_FLOATS, runner.input);
    uint8_t status = LABAN_BENCH_INPUT;
    if (got == 0 && feof(runner.input)) {
        status = LABAN_BENCH_END;
        runner.finished = true;
        avr->state = cpu_Done;
    } else if (got != LABAN_BENCH_INPUT_FLOATS) {
        FailInside(EXIT_USAGE,
                   "%s ends inside record %" PRIu64 ": its size must be a multiple of %u bytes "
                   "(%u float32 per record)", runner.options.inputPath, runner.steps,
                   (unsigned)(LABAN_BENCH_INPUT_FLOATS * sizeof(float)), LABAN_BENCH_INPUT_FLOATS);
        return;
    } else {
        memcpy(avr->data + runner.mailbox + offsetof(LabanBenchMailbox, input), record, sizeof record);
        runner.steps++;
        runner.stepOpen = true;
    }
    runner.lastContact = avr->cycle;
    avr->data[runner.mailbox + offsetof(LabanBenchMailbox, status)] = status;
}

static void OnCommand(avr_t *avr, avr_io_addr_t address, uint8_t value, void *parameter) {
    (void)parameter;
    avr->data[address] = value;
    if (value == LABAN_BENCH_ANNOUNCE) {
        Announce(avr);
    } else if (value == LABAN_BENCH_NEXT) {
        if (runner.input == NULL) {
            FailInside(EXIT_USAGE, "the program is a bench program (it asks for input): run it with --input and --output");
            return;
        }
        Next(avr);
    } else {
        FailInside(EXIT_PROTOCOL, "unknown command 0x%02x written to GPIOR1 (see sim/LabanBenchMailbox.h)", value);
    }
}

/* The core would otherwise sleep in wall-clock time when the program sleeps. */
static void NoSleep(avr_t *avr, avr_cycle_count_t howLong) {
    (void)avr;
    (void)howLong;
}

/* --- running -------------------------------------------------------------------- */

/* A JSON string: quotes and backslashes escaped, control characters as \u00XX. */
static void PrintString(const char *key, const char *text, const size_t length) {
    printf("  \"%s\": \"", key);
    for (size_t i = 0; i < length && text[i] != '\0'; ++i) {
        const unsigned char c = (unsigned char)text[i];
        if (c == '"' || c == '\\') {
            printf("\\%c", c);
        } else if (c < 0x20) {
            printf("\\u%04x", c);
        } else {
            putchar(c);
        }
    }
    printf("\",\n");
}

static void PrintSummary(const char *how) {
    const avr_t *avr = runner.avr;
    printf("{\n");
    PrintString("program", runner.options.program, strlen(runner.options.program));
    PrintString("mcu", runner.options.mcu, strlen(runner.options.mcu));
    printf("  \"frequency_hz\": %" PRIu32 ",\n", runner.options.frequency);
    printf("  \"ended\": \"%s\",\n", how);
    printf("  \"cycles\": %" PRIu64 ",\n", (uint64_t)avr->cycle);
    printf("  \"steps\": %" PRIu64 ",\n", runner.steps);
    printf("  \"updates\": %" PRIu64 ",\n", runner.updates);
    printf("  \"stage_cycles\": {");
    bool first = true;
    for (unsigned stage = 1; stage < LABAN_BENCH_STAGES; ++stage) {
        if (runner.stageTotals[stage] != 0) {
            printf("%s\"%u\": %" PRIu64, first ? "" : ", ", stage, runner.stageTotals[stage]);
            first = false;
        }
    }
    printf("},\n");
    printf("  \"ramend\": %u,\n", (unsigned)avr->ramend);
    if (runner.announced) {
        PrintString("estimator", runner.header.name, LABAN_BENCH_NAME_SIZE);
        printf("  \"state_bytes\": %u,\n", runner.header.stateSize);
        printf("  \"static_end\": %u,\n", runner.header.staticEnd);
        printf("  \"mailbox\": %u,\n", runner.mailbox);
        printf("  \"input_floats\": %u,\n", runner.header.inputFloats);
        printf("  \"output_floats\": %u,\n", runner.header.outputFloats);
        printf("  \"stack_update_max\": %" PRIu32 ",\n", runner.stackMax);
        printf("  \"stack_lowest_address\": %u,\n", runner.lowestTouched);
    }
    printf("  \"record_bytes\": %u\n", (unsigned)sizeof(StepRecord));
    printf("}\n");
}

int main(int argc, char **argv) {
    runner.options = ParseOptions(argc, argv);
    const Options *options = &runner.options;
    avr_global_logger_set(Logger);

    FILE *probe = fopen(options->program, "rb");
    if (probe == NULL) {
        Fail(EXIT_USAGE, "cannot open the AVR program %s: %s; build it first (make sim builds build/sim/avr/*.elf)",
             options->program, strerror(errno));
    }
    unsigned char magic[4] = {0};
    const size_t magicBytes = fread(magic, 1, sizeof magic, probe);
    fclose(probe);
    if (magicBytes != 4 || memcmp(magic, "\177ELF", 4) != 0) {
        Fail(EXIT_USAGE, "%s is not an ELF file: give the .elf that avr-gcc links, not a .hex or .bin", options->program);
    }
    if (options->inputPath != NULL) {
        runner.input = fopen(options->inputPath, "rb");
        if (runner.input == NULL) {
            Fail(EXIT_USAGE, "cannot open the input records %s: %s", options->inputPath, strerror(errno));
        }
        runner.output = fopen(options->outputPath, "wb");
        if (runner.output == NULL) {
            Fail(EXIT_USAGE, "cannot write the step records %s: %s", options->outputPath, strerror(errno));
        }
    }

    elf_firmware_t firmware;
    memset(&firmware, 0, sizeof firmware);
    if (elf_read_firmware(options->program, &firmware) != 0) {
        Fail(EXIT_USAGE, "simavr cannot load %s (message above): is it an AVR ELF built by avr-gcc?", options->program);
    }
    avr_t *avr = avr_make_mcu_by_name(options->mcu);
    if (avr == NULL) {
        Fail(EXIT_USAGE, "simavr has no core named '%s': use e.g. --mcu atmega328p", options->mcu);
    }
    runner.avr = avr;
    avr_init(avr);
    avr->log = options->verbose ? LOG_WARNING : LOG_ERROR;
    avr->frequency = options->frequency;
    avr->sleep = NoSleep;
    avr_load_firmware(avr, &firmware);
    /* Pattern everywhere in SRAM, so that stack use before the first update shows too. */
    memset(avr->data + SRAM_START, STACK_PATTERN, (size_t)(avr->ramend + 1u - SRAM_START));

    avr_register_io_write(avr, LABAN_BENCH_STAGE_PORT, OnStage, NULL);
    avr_register_io_write(avr, LABAN_BENCH_COMMAND_PORT, OnCommand, NULL);
    avr_register_io_write(avr, LABAN_BENCH_ADDRESS_PORT, OnAddress, NULL);

    const bool bench = runner.input != NULL;
    const char *how = "stopped";
    for (;;) {
        const avr_flashaddr_t pc = avr->pc; /* avr_run runs one instruction: this one, if it crashes */
        const int state = avr_run(avr);
        if (runner.failure != 0) {
            Fail(runner.failure, "%s", runner.message);
        }
        if (runner.finished) {
            how = "input ended";
            break;
        }
        if (state == cpu_Crashed) {
            Fail(EXIT_CRASH,
                 "the AVR program crashed at PC 0x%04" PRIx32 " after %" PRIu64 " cycles, in step %" PRIu64
                 " (simavr: %s): look for a write outside SRAM, a jump outside the program, or a stack overflow",
                 (uint32_t)pc, (uint64_t)avr->cycle, runner.steps,
                 simavrLog[0] != '\0' ? simavrLog : "no message");
        }
        if (state == cpu_Done) {
            if (bench) {
                Fail(runner.announced ? EXIT_PROTOCOL : EXIT_NO_MAILBOX,
                     "the AVR program stopped (sleep with interrupts off, or main returned) at PC 0x%04" PRIx32
                     " after %" PRIu64 " steps, before the input ended%s",
                     (uint32_t)avr->pc, runner.steps,
                     runner.announced ? ": it must ask for input (LABAN_BENCH_NEXT) until the runner answers LABAN_BENCH_END"
                                      : " and without announcing a mailbox: is it a bench program (sim/avr/LabanBench.c)?");
            }
            break;
        }
        if (bench && !runner.announced && avr->cycle > options->startCycles) {
            Fail(EXIT_NO_MAILBOX,
                 "no mailbox was announced within %" PRIu64 " cycles: %s is not a bench program, or hangs before "
                 "announcing; link it with sim/avr/LabanBench.c (make sim), or raise --start-cycles",
                 options->startCycles, options->program);
        }
        if (bench && runner.announced && avr->cycle - runner.lastContact > options->stepCycles) {
            Fail(EXIT_TIMEOUT,
                 "step %" PRIu64 " has run %" PRIu64 " cycles without asking for the next input (PC 0x%04" PRIx32
                 ", stage %u): the program hangs in it, or a step needs more; find the loop, or raise --step-cycles",
                 runner.steps, options->stepCycles, (uint32_t)avr->pc, runner.stage);
        }
        if (!bench && avr->cycle >= options->cycles) {
            how = "cycle limit";
            break;
        }
    }
    /* The last update's stage may still be open in plain mode: count it to here. */
    if (runner.stage != 0) {
        runner.stageTotals[runner.stage] += avr->cycle - runner.stageSince;
    }
    if (runner.output != NULL && fclose(runner.output) != 0) {
        Fail(EXIT_USAGE, "cannot write %s: %s", options->outputPath, strerror(errno));
    }
    if (runner.input != NULL) {
        fclose(runner.input);
    }
    PrintSummary(how);
    avr_terminate(avr);
    return 0;
}
