/**
 * @file LabanBoard.c
 * @brief laban-board: the real Arduino firmware (an ELF built for the Uno) on a
 *        simulated ATmega328P at 16 MHz in simavr 1.6, with virtual MPU6050, HMC5883L
 *        and QMC5883L chips on its I2C bus fed from the digital twin, its USART0
 *        connected to the host, and its EEPROM kept in a file (docs/sim.md).
 *
 *   laban-board [options] FIRMWARE.elf
 *
 * Two ways to talk to it:
 *  - raw (default): the AVR's serial output goes to stdout unchanged and stdin goes to
 *    its serial input (for a person, or a live view with --realtime);
 *  - --control: the protocol of the Python driver (python/laban/firmware/sim.py), on
 *    stdin and stdout, in which the simulation only runs when asked, so that the same
 *    inputs give the same outputs and cycle counts. Commands, one per line:
 *      run N        run N cycles
 *      line N       run until the AVR has sent a whole line ('\n' out of the pin), at
 *                   most N cycles
 *      send HEX     queue bytes for the AVR's serial input (they arrive as a serial
 *                   line delivers them, starting now)
 *      reset KIND   reset the AVR now: external (the reset pin) or power (power off
 *                   and on: the chips too)
 *      trip K KIND  reset (KIND external) or power off and on (power) just after the
 *                   K-th EEPROM byte write from now has started
 *      eeprom       the EEPROM's content
 *      quit         save the EEPROM, give the summary, exit
 *    Events, each a 13-byte header (type, u64 cycle, u32 length; little-endian) and
 *    `length` bytes: 'U' serial output (cycle: when its last byte left the pin; the
 *    chunks end at '\n'), 'S' stopped (after run and line; the reason: run, line,
 *    duration, feed, program), 'R' a reset (its cause), 'E' the EEPROM (1024 bytes),
 *    'J' the summary (JSON), 'X' a fatal error (its message; the exit code follows).
 *
 * Errors are one line on stderr ("laban-board: error: ..."), with exit codes 2 (usage,
 * files), 4 (the program crashed), 6 (a bad control command). simavr's own messages go
 * to stderr prefixed "simavr:".
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <inttypes.h>
#include <poll.h>
#include <signal.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_io.h>

#include "LabanBoardDevice.h"
#include "LabanBoardEeprom.h"
#include "LabanBoardFeed.h"
#include "LabanBoardLog.h"
#include "LabanBoardTwi.h"
#include "LabanBoardUart.h"

#define MCUSR 0x54u
#define PORF 0x01u
#define EXTRF 0x02u
#define WDRF 0x08u

#define MAX_RESETS_AT 64
#define MAX_RESETS_KEPT 256
#define NEVER UINT64_MAX

typedef struct {
    const char *program;
    const char *setup;
    uint8_t mpuAddress;
    uint8_t mpuId;
    const char *feedPath;
    bool holdAtEnd;
    double duration;
    const char *eepromPath;
    double resetAt[MAX_RESETS_AT];
    unsigned resetAtCount;
    uint64_t resetAfterWrites;
    bool powerOffAfterWrites;
    bool realtime;
    bool control;
    const char *summaryPath;
    uint32_t frequency;
    uint32_t flashSize;
    bool traceI2c;
    bool verbose;
} Options;

typedef struct {
    uint64_t cycle;
    const char *cause;
} ResetRecord;

typedef struct {
    Options options;
    avr_t *avr;
    LabanBoardFeed feed;
    bool hasFeed;
    LabanBoardTwi *twi;
    LabanBoardUart *uart;
    LabanBoardEeprom *eeprom;
    LabanBoardDevice devices[LABAN_BOARD_TWI_DEVICES];
    unsigned deviceCount;
    FILE *events; /* control mode: the driver's end of the protocol */
    /* the run loop */
    volatile bool attention; /* a callback wants the loop to look */
    bool waitLine;
    uint64_t lineStop;
    uint64_t durationEnd;
    uint64_t feedEnd;
    unsigned nextResetAt;
    const char *pendingReset; /* a reset a callback asked for, done between instructions */
    bool pendingPower;
    bool expectedReset;
    bool coreReset; /* simavr reset the core (ours, or the watchdog's) */
    void (*coreResetChained)(avr_t *avr);
    const char *ended;
    ResetRecord resets[MAX_RESETS_KEPT];
    unsigned resetCount;
    uint64_t totalResets;
    uint64_t paceCycle;
    struct timespec paceWall;
    struct timespec wallStart;
    bool stdinOpen;
    uint64_t bytesFromHost;
    uint16_t lowestSp;     /* the lowest stack pointer seen after any instruction, over the run */
    uint32_t staticBytes;  /* the ELF's .data and .bss: SRAM from its start that the stack must not reach */
    unsigned spHalfWritten; /* instructions left in which SPH has been written and SPL not yet */
} Board;

static Board board;
static volatile sig_atomic_t interrupted;
static char simavrLog[2048];

/* --- messages ------------------------------------------------------------------- */

static void Logger(avr_t *avr, const int level, const char *format, va_list arguments) {
    const int threshold = (avr != NULL) ? avr->log : LOG_ERROR;
    char line[512];
    vsnprintf(line, sizeof line, format, arguments);
    size_t length = strlen(line);
    while (length > 0 && (line[length - 1] == '\n' || line[length - 1] == ' ')) {
        line[--length] = '\0';
    }
    if (length == 0) {
        return;
    }
    if (level <= LOG_ERROR) {
        snprintf(simavrLog, sizeof simavrLog, "%s", line);
    }
    if (level <= threshold || level == LOG_ERROR) {
        fprintf(stderr, "simavr: %s\n", line);
    }
}

static double Seconds(const uint64_t cycles) {
    return (double)cycles / board.options.frequency;
}

static double WallSeconds(void) {
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    return (double)(now.tv_sec - board.wallStart.tv_sec) + (double)(now.tv_nsec - board.wallStart.tv_nsec) * 1e-9;
}

static void Emit(const char type, const uint64_t cycle, const void *bytes, const size_t length) {
    uint8_t header[13];
    header[0] = (uint8_t)type;
    for (unsigned i = 0; i < 8; ++i) {
        header[1 + i] = (uint8_t)(cycle >> (8 * i));
    }
    for (unsigned i = 0; i < 4; ++i) {
        header[9 + i] = (uint8_t)(length >> (8 * i));
    }
    fwrite(header, 1, sizeof header, board.events);
    if (length > 0) {
        fwrite(bytes, 1, length, board.events);
    }
}

static void EmitText(const char type, const char *text) {
    Emit(type, (uint64_t)board.avr->cycle, text, strlen(text));
}

/* --- options -------------------------------------------------------------------- */

static uint64_t Whole(const char *text, const char *option) {
    char *end = NULL;
    errno = 0;
    const unsigned long long value = strtoull(text, &end, 0);
    if (errno != 0 || end == text || *end != '\0' || text[0] == '-') {
        LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "%s takes a whole number, not '%s'", option, text);
    }
    return (uint64_t)value;
}

static double Real(const char *text, const char *option) {
    char *end = NULL;
    errno = 0;
    const double value = strtod(text, &end);
    if (errno != 0 || end == text || *end != '\0' || !(value >= 0.0)) {
        LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "%s takes seconds (a number >= 0), not '%s'", option, text);
    }
    return value;
}

static const char *const SETUPS[] = {"gy521+gy271", "gy87", "qmc", "nomag", "nompu", "stuck", "da5883", "qmc5883p"};

static void Usage(FILE *stream) {
    fprintf(stream,
            "usage: laban-board [options] FIRMWARE.elf\n"
            "Runs an Arduino Uno firmware (ATmega328P, 16 MHz) in simavr with virtual I2C sensors\n"
            "fed from the digital twin, its serial port on stdin/stdout (docs/sim.md).\n"
            "  --setup NAME        the sensors: gy521+gy271 (MPU6050 0x68 + HMC5883L 0x1E, default),\n"
            "                      gy87 (the HMC5883L behind the MPU6050's bypass), qmc (MPU6050 +\n"
            "                      QMC5883L 0x0D), nomag, nompu (HMC5883L only), stuck (SDA held low),\n"
            "                      da5883 (an HMC5883L whose status never shows RDY), qmc5883p (0x2C)\n"
            "  --mpu-address ADDR  the MPU6050's address, 0x68 (default) or 0x69 (AD0 high)\n"
            "  --mpu-id BYTE       its WHO_AM_I (default 0x68; clones: 0x98, an MPU6500: 0x70)\n"
            "  --feed FILE         the twin's register bytes (laban.firmware.write_feed)\n"
            "  --at-end hold|stop  when the feed ends: keep its last sample, or stop (default)\n"
            "  --duration S        stop after S simulated seconds\n"
            "  --eeprom FILE       the EEPROM: read at start (erased if the file is missing), written at exit\n"
            "  --reset-at S        reset the AVR (reset pin) at S simulated seconds (repeatable)\n"
            "  --reset-after-eeprom-writes K    reset it right after its K-th EEPROM byte write starts\n"
            "  --power-off-after-eeprom-writes K  power off and on then; that byte is left erased\n"
            "  --realtime          keep simulated time to the wall clock (default: as fast as it goes)\n"
            "  --control           the Python driver's protocol on stdin/stdout (laban.firmware.SimBoard)\n"
            "  --summary FILE      write the JSON summary to FILE (raw mode: else to stderr)\n"
            "  --frequency HZ      the AVR's clock (default 16000000)\n"
            "  --flash-size BYTES  program memory, 32768 (the ATmega328P, default) to 131072: room for a\n"
            "                      development build that does not fit the Uno yet (a warning says so)\n"
            "  --trace-i2c         every I2C event on stderr\n"
            "  --verbose           pass on simavr's warnings too\n");
}

static Options ParseOptions(const int argc, char **argv) {
    Options o = {.setup = "gy521+gy271", .mpuAddress = 0x68, .mpuId = 0x68, .frequency = 16000000u,
                 .flashSize = 32768u, .duration = -1.0};
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const bool hasValue = i + 1 < argc;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            Usage(stdout);
            exit(0);
        } else if (strcmp(a, "--realtime") == 0) {
            o.realtime = true;
        } else if (strcmp(a, "--control") == 0) {
            o.control = true;
        } else if (strcmp(a, "--trace-i2c") == 0) {
            o.traceI2c = true;
        } else if (strcmp(a, "--verbose") == 0) {
            o.verbose = true;
        } else if (a[0] == '-' && a[1] == '-' && !hasValue) {
            LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "%s needs a value (see laban-board --help)", a);
        } else if (strcmp(a, "--setup") == 0) {
            o.setup = argv[++i];
            bool known = false;
            for (size_t s = 0; s < sizeof SETUPS / sizeof SETUPS[0]; ++s) {
                known = known || strcmp(o.setup, SETUPS[s]) == 0;
            }
            if (!known) {
                LabanBoardFail(LABAN_BOARD_EXIT_USAGE,
                               "unknown --setup '%s': use gy521+gy271, gy87, qmc, nomag, nompu, stuck, da5883 or "
                               "qmc5883p", o.setup);
            }
        } else if (strcmp(a, "--mpu-address") == 0) {
            const uint64_t v = Whole(argv[++i], a);
            if (v != 0x68 && v != 0x69) {
                LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "--mpu-address is 0x68 or 0x69 (AD0 low or high), not %s",
                               argv[i]);
            }
            o.mpuAddress = (uint8_t)v;
        } else if (strcmp(a, "--flash-size") == 0) {
            const uint64_t v = Whole(argv[++i], a);
            if (v < 32768u || v > 131072u || (v & 1u) != 0) {
                LabanBoardFail(LABAN_BOARD_EXIT_USAGE,
                               "--flash-size is an even number of bytes from 32768 to 131072 (a 16-bit program "
                               "counter), not %s", argv[i]);
            }
            o.flashSize = (uint32_t)v;
        } else if (strcmp(a, "--mpu-id") == 0) {
            const uint64_t v = Whole(argv[++i], a);
            if (v > 0xFF) {
                LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "--mpu-id is a byte, not %s", argv[i]);
            }
            o.mpuId = (uint8_t)v;
        } else if (strcmp(a, "--feed") == 0) {
            o.feedPath = argv[++i];
        } else if (strcmp(a, "--at-end") == 0) {
            const char *v = argv[++i];
            if (strcmp(v, "hold") != 0 && strcmp(v, "stop") != 0) {
                LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "--at-end is hold or stop, not '%s'", v);
            }
            o.holdAtEnd = strcmp(v, "hold") == 0;
        } else if (strcmp(a, "--duration") == 0) {
            o.duration = Real(argv[++i], a);
        } else if (strcmp(a, "--eeprom") == 0) {
            o.eepromPath = argv[++i];
        } else if (strcmp(a, "--reset-at") == 0) {
            if (o.resetAtCount == MAX_RESETS_AT) {
                LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "at most %d --reset-at", MAX_RESETS_AT);
            }
            o.resetAt[o.resetAtCount++] = Real(argv[++i], a);
        } else if (strcmp(a, "--reset-after-eeprom-writes") == 0 ||
                   strcmp(a, "--power-off-after-eeprom-writes") == 0) {
            if (o.resetAfterWrites != 0) {
                LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "one of --reset-after-eeprom-writes and "
                               "--power-off-after-eeprom-writes, once");
            }
            o.resetAfterWrites = Whole(argv[++i], a);
            o.powerOffAfterWrites = a[2] == 'p';
            if (o.resetAfterWrites == 0) {
                LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "%s counts from 1 (the first byte written)", a);
            }
        } else if (strcmp(a, "--summary") == 0) {
            o.summaryPath = argv[++i];
        } else if (strcmp(a, "--frequency") == 0) {
            const uint64_t v = Whole(argv[++i], a);
            if (v < 1000000u || v > 32000000u) {
                LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "--frequency is 1000000..32000000 Hz, not %s", argv[i]);
            }
            o.frequency = (uint32_t)v;
        } else if (a[0] == '-') {
            LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "unknown option %s (see laban-board --help)", a);
        } else if (o.program == NULL) {
            o.program = a;
        } else {
            LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "one firmware only: '%s' and '%s' given", o.program, a);
        }
    }
    if (o.program == NULL) {
        Usage(stderr);
        LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "no firmware given: name the sketch's ELF file (make firmware prints it)");
    }
    for (unsigned i = 1; i < o.resetAtCount; ++i) {
        if (o.resetAt[i] <= o.resetAt[i - 1]) {
            LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "--reset-at times must increase (%g after %g)", o.resetAt[i],
                           o.resetAt[i - 1]);
        }
    }
    return o;
}

/* --- the board's chips -------------------------------------------------------------- */

static LabanBoardDevice *AddDevice(const char *chipName, const uint8_t address, void *chip,
                                   const LabanBoardChipOps *ops) {
    if (chip == NULL) {
        LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "no memory for the %s", chipName);
    }
    LabanBoardDevice *device = &board.devices[board.deviceCount++];
    memset(device, 0, sizeof *device);
    snprintf(device->name, sizeof device->name, "%s@%02X", chipName, address);
    device->address = address;
    device->chip = chip;
    device->ops = ops;
    LabanBoardTwiAdd(board.twi, device);
    return device;
}

static void BuildSetup(void) {
    const Options *o = &board.options;
    const LabanBoardFeed *feed = board.hasFeed ? &board.feed : NULL;
    const char *s = o->setup;
    const uint32_t f = o->frequency;
    const bool mpu = strcmp(s, "nompu") != 0;
    LabanBoardMpu6050 *imu = NULL;
    if (mpu) {
        imu = LabanBoardMpu6050Create(o->mpuId, feed, f);
        AddDevice("MPU6050", o->mpuAddress, imu, &LabanBoardMpu6050Ops);
    }
    if (strcmp(s, "gy521+gy271") == 0 || strcmp(s, "nompu") == 0 || strcmp(s, "stuck") == 0) {
        AddDevice("HMC5883L", 0x1E, LabanBoardHmc5883lCreate(true, feed, f), &LabanBoardHmc5883lOps);
    } else if (strcmp(s, "gy87") == 0) {
        LabanBoardDevice *hmc = AddDevice("HMC5883L", 0x1E, LabanBoardHmc5883lCreate(true, feed, f),
                                          &LabanBoardHmc5883lOps);
        hmc->gate = LabanBoardMpu6050BypassOpen;
        hmc->gateChip = imu;
    } else if (strcmp(s, "qmc") == 0) {
        AddDevice("QMC5883L", 0x0D, LabanBoardQmc5883lCreate(feed, f), &LabanBoardQmc5883lOps);
    } else if (strcmp(s, "da5883") == 0) {
        AddDevice("DA5883", 0x1E, LabanBoardHmc5883lCreate(false, feed, f), &LabanBoardHmc5883lOps);
    } else if (strcmp(s, "qmc5883p") == 0) {
        AddDevice("QMC5883P", 0x2C, LabanBoardQmc5883pCreate(), &LabanBoardQmc5883pOps);
    }
}

/* --- serial output ---------------------------------------------------------------- */

static void OnSerial(void *context, const uint8_t *bytes, const size_t count, const uint64_t endCycle,
                     const bool lineEnd) {
    (void)context;
    if (board.options.control) {
        Emit('U', endCycle, bytes, count);
        if (lineEnd && board.waitLine && board.lineStop == NEVER) {
            board.lineStop = endCycle;
            board.attention = true;
        }
    } else {
        fwrite(bytes, 1, count, stdout);
        if (lineEnd && board.options.realtime) {
            fflush(stdout);
        }
    }
}

/* --- resets ----------------------------------------------------------------------- */

static void OnCoreReset(avr_t *avr) {
    if (board.coreResetChained != NULL) {
        board.coreResetChained(avr);
    }
    board.coreReset = true;
    board.attention = true;
}

static void RequestReset(const char *cause, const bool power) {
    board.pendingReset = cause;
    board.pendingPower = power;
    board.attention = true;
}

static void OnEepromTrip(void *context, const bool powerLoss) {
    (void)context;
    RequestReset(powerLoss ? "power-off-after-eeprom-writes" : "reset-after-eeprom-writes", powerLoss);
}

/* After simavr has reset the core and its peripherals: the parts the harness keeps. */
static void AfterReset(const char *cause, const bool power, const uint8_t mcusr) {
    avr_t *avr = board.avr;
    LabanBoardTwiReset(board.twi);
    LabanBoardUartReset(board.uart);
    if (power) {
        LabanBoardTwiPowerOn(board.twi);
        avr->data[MCUSR] = PORF;
    } else if (strcmp(cause, "watchdog") == 0) {
        avr->data[MCUSR] = (uint8_t)(mcusr | avr->data[MCUSR] | WDRF);
    } else {
        avr->data[MCUSR] = (uint8_t)(mcusr | EXTRF);
    }
    board.totalResets++;
    if (board.resetCount < MAX_RESETS_KEPT) {
        board.resets[board.resetCount].cycle = (uint64_t)avr->cycle;
        board.resets[board.resetCount].cause = cause;
        board.resetCount++;
    }
    if (board.options.control) {
        EmitText('R', cause);
    }
}

static void Reset(const char *cause, const bool power) {
    avr_t *avr = board.avr;
    const uint8_t mcusr = avr->data[MCUSR];
    board.coreReset = false;
    avr_reset(avr);
    board.coreReset = false;
    AfterReset(cause, power, mcusr);
}

/* --- summary ---------------------------------------------------------------------- */

static void WriteSummary(FILE *out) {
    const avr_t *avr = board.avr;
    const double wall = WallSeconds();
    const double simulated = Seconds((uint64_t)avr->cycle);
    struct timespec cpuTime;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpuTime);
    const double cpu = (double)cpuTime.tv_sec + (double)cpuTime.tv_nsec * 1e-9;
    fprintf(out, "{\"program\": ");
    LabanBoardJsonString(out, board.options.program);
    fprintf(out, ", \"setup\": ");
    LabanBoardJsonString(out, board.options.setup);
    fprintf(out, ", \"frequency_hz\": %" PRIu32 ", \"ended\": ", board.options.frequency);
    LabanBoardJsonString(out, board.ended != NULL ? board.ended : "quit");
    fprintf(out, ", \"cycles\": %" PRIu64 ", \"simulated_s\": %.6f, \"wall_s\": %.3f, \"cpu_s\": %.3f, "
                 "\"simulated_per_wall\": %.3f, ",
            (uint64_t)avr->cycle, simulated, wall, cpu, wall > 0.0 ? simulated / wall : 0.0);
    /* The stack grows down from RAMEND; SP points at the next free byte. */
    const unsigned sramStart = avr->ioend + 1u;
    const unsigned staticEnd = sramStart + board.staticBytes;
    fprintf(out, "\"stack\": {\"ramend\": %u, \"lowest_sp\": %u, \"peak_bytes\": %u, \"static_bytes\": %" PRIu32
                 ", \"free_bytes\": %d}, ",
            (unsigned)avr->ramend, (unsigned)board.lowestSp, (unsigned)avr->ramend - board.lowestSp, board.staticBytes,
            (int)board.lowestSp + 1 - (int)staticEnd);
    fprintf(out, "\"resets\": %" PRIu64 ", \"reset_log\": [", board.totalResets);
    for (unsigned i = 0; i < board.resetCount; ++i) {
        fprintf(out, "%s{\"cycle\": %" PRIu64 ", \"cause\": \"%s\"}", i == 0 ? "" : ", ", board.resets[i].cycle,
                board.resets[i].cause);
    }
    fprintf(out, "], ");
    LabanBoardUartSummary(board.uart, out);
    fprintf(out, ", ");
    LabanBoardTwiSummary(board.twi, out);
    fprintf(out, ", ");
    LabanBoardEepromSummary(board.eeprom, out);
    fprintf(out, ", \"feed\": ");
    if (board.hasFeed) {
        fprintf(out, "{\"file\": ");
        LabanBoardJsonString(out, board.options.feedPath);
        fprintf(out, ", \"mpu6050_records\": %zu, \"magnetometer_records\": %zu, \"end_s\": %.6f, \"at_end\": \"%s\"}",
                board.feed.mpuCount, board.feed.magCount, Seconds(board.feed.endCycle),
                board.options.holdAtEnd ? "hold" : "stop");
    } else {
        fprintf(out, "null");
    }
    fprintf(out, ", \"warnings\": [");
    for (size_t i = 0; i < LabanBoardWarningCount(); ++i) {
        fprintf(out, "%s", i == 0 ? "" : ", ");
        LabanBoardJsonString(out, LabanBoardWarning(i));
    }
    fprintf(out, "]}\n");
}

static void Finish(const int code) {
    char error[512];
    const bool saved = LabanBoardEepromSave(board.eeprom, error, sizeof error);
    if (!saved) {
        fprintf(stderr, "laban-board: error: %s\n", error);
    }
    char *text = NULL;
    size_t length = 0;
    FILE *memory = open_memstream(&text, &length);
    if (memory != NULL) {
        WriteSummary(memory);
        fclose(memory);
    }
    if (board.options.summaryPath != NULL && text != NULL) {
        FILE *file = fopen(board.options.summaryPath, "w");
        if (file == NULL || fputs(text, file) == EOF || fclose(file) != 0) {
            fprintf(stderr, "laban-board: error: cannot write the summary %s: %s\n", board.options.summaryPath,
                    strerror(errno));
        }
    }
    if (board.options.control) {
        if (text != NULL) {
            Emit('J', (uint64_t)board.avr->cycle, text, length);
        }
        fflush(board.events);
    } else {
        fflush(stdout);
        if (board.options.summaryPath == NULL && text != NULL) {
            fputs(text, stderr);
        }
    }
    free(text);
    exit(code != 0 ? code : (saved ? 0 : LABAN_BOARD_EXIT_USAGE));
}

/* A failure while the firmware runs: the EEPROM is kept, the driver told. */
static void Fatal(const int code, const char *format, ...) __attribute__((noreturn, format(printf, 2, 3)));
static void Fatal(const int code, const char *format, ...) {
    char message[1024];
    va_list arguments;
    va_start(arguments, format);
    vsnprintf(message, sizeof message, format, arguments);
    va_end(arguments);
    fprintf(stderr, "laban-board: error: %s\n", message);
    if (board.options.control) {
        LabanBoardUartFlush(board.uart);
        EmitText('X', message);
    }
    board.ended = "error";
    Finish(code);
    exit(code); /* not reached */
}

/* --- running ---------------------------------------------------------------------- */

/* The core would otherwise sleep in wall-clock time when the program sleeps. */
static void NoSleep(avr_t *avr, avr_cycle_count_t howLong) {
    (void)avr;
    (void)howLong;
}

static uint64_t Cycles(const double seconds) {
    return (uint64_t)(seconds * board.options.frequency + 0.5);
}

static void StartPacing(void) {
    board.paceCycle = (uint64_t)board.avr->cycle;
    clock_gettime(CLOCK_MONOTONIC, &board.paceWall);
}

/* Every millisecond of simulated time: --realtime sleeps until the wall clock catches
 * up; raw mode takes what the host has typed. */
static void Housekeeping(void) {
    if (board.options.realtime) {
        const double ahead = Seconds((uint64_t)board.avr->cycle - board.paceCycle);
        struct timespec now;
        clock_gettime(CLOCK_MONOTONIC, &now);
        const double elapsed = (double)(now.tv_sec - board.paceWall.tv_sec) +
                               (double)(now.tv_nsec - board.paceWall.tv_nsec) * 1e-9;
        if (ahead > elapsed) {
            const double wait = ahead - elapsed;
            struct timespec pause = {.tv_sec = (time_t)wait, .tv_nsec = (long)((wait - (double)(time_t)wait) * 1e9)};
            nanosleep(&pause, NULL);
        }
    }
    if (!board.options.control && board.stdinOpen) {
        struct pollfd input = {.fd = STDIN_FILENO, .events = POLLIN};
        while (poll(&input, 1, 0) > 0 && (input.revents & (POLLIN | POLLHUP)) != 0) {
            uint8_t bytes[4096];
            const ssize_t got = read(STDIN_FILENO, bytes, sizeof bytes);
            if (got <= 0) {
                board.stdinOpen = false;
                break;
            }
            LabanBoardUartSend(board.uart, bytes, (size_t)got);
            board.bytesFromHost += (uint64_t)got;
        }
    }
}

/* Runs the AVR until `limit` (a cycle), the end of the next line when asked, or an end
 * of the run; returns why it stopped. */
static const char *Run(const uint64_t limit, const bool waitLine) {
    avr_t *avr = board.avr;
    if (board.ended != NULL) {
        return board.ended;
    }
    board.waitLine = waitLine;
    board.lineStop = NEVER;
    const uint64_t housekeepingPeriod = board.options.frequency / 1000u;
    uint64_t nextHousekeeping = (uint64_t)avr->cycle + housekeepingPeriod;
    for (;;) {
        uint64_t next = limit;
        const uint64_t candidates[] = {
            board.lineStop, board.durationEnd, board.feedEnd,
            board.nextResetAt < board.options.resetAtCount ? Cycles(board.options.resetAt[board.nextResetAt]) : NEVER,
            (board.options.realtime || !board.options.control) ? nextHousekeeping : NEVER};
        for (size_t i = 0; i < sizeof candidates / sizeof candidates[0]; ++i) {
            next = candidates[i] < next ? candidates[i] : next;
        }
        board.attention = false;
        int state = cpu_Running;
        while ((uint64_t)avr->cycle < next && !board.attention && !interrupted) {
            const avr_flashaddr_t pc = avr->pc;
            const uint16_t opcode =
                pc < avr->flashend ? (uint16_t)(avr->flash[pc] | (avr->flash[pc + 1] << 8)) : 0u;
            state = avr_run(avr);
            /* The stack's peak. SP lives in the data space, and an instruction (a CALL, a
             * PUSH, an interrupt's entry) only lowers it by its own pushes, so its value
             * after each is that instruction's lowest. A frame is set up or released by
             * writing SPH, then SPL (OUT 0x3E, OUT 0x3F, OUT 0x3D, interrupts off): in
             * between SP is half old, half new, up to 255 bytes off, and not looked at. */
            if ((opcode & 0xFE0Fu) == 0xBE0Eu) {
                board.spHalfWritten = 8; /* OUT SPH: SPL follows within a few instructions */
            } else if ((opcode & 0xFE0Fu) == 0xBE0Du) {
                board.spHalfWritten = 0; /* OUT SPL */
            } else if (board.spHalfWritten > 0) {
                --board.spHalfWritten;
            }
            if (board.spHalfWritten == 0) {
                const uint16_t sp = (uint16_t)(avr->data[R_SPL] | (avr->data[R_SPH] << 8));
                board.lowestSp = sp < board.lowestSp ? sp : board.lowestSp;
            }
            if (state == cpu_Crashed) {
                Fatal(LABAN_BOARD_EXIT_CRASH,
                      "the firmware crashed at PC 0x%04" PRIx32 " after %.6f s (simavr: %s): look for a write "
                      "outside SRAM, a jump outside the program, or a stack overflow",
                      (uint32_t)pc, Seconds((uint64_t)avr->cycle), simavrLog[0] != '\0' ? simavrLog : "no message");
            }
            if (state == cpu_Done) {
                break;
            }
        }
        if (interrupted) {
            board.ended = "interrupted";
            return board.ended;
        }
        if (board.coreReset && board.pendingReset == NULL) {
            board.coreReset = false;
            AfterReset("watchdog", false, 0);
        }
        if (board.pendingReset != NULL) {
            const char *cause = board.pendingReset;
            board.pendingReset = NULL;
            Reset(cause, board.pendingPower);
            continue;
        }
        if (state == cpu_Done) {
            board.ended = "program";
            LabanBoardWarn("the firmware stopped at PC 0x%04" PRIx32 " after %.6f s (sleep with interrupts off, or "
                           "main returned)", (uint32_t)avr->pc, Seconds((uint64_t)avr->cycle));
            return board.ended;
        }
        const uint64_t now = (uint64_t)avr->cycle;
        if (now >= board.durationEnd) {
            board.ended = "duration";
            return board.ended;
        }
        if (now >= board.feedEnd) {
            board.ended = "feed";
            return board.ended;
        }
        if (board.nextResetAt < board.options.resetAtCount && now >= Cycles(board.options.resetAt[board.nextResetAt])) {
            board.nextResetAt++;
            Reset("reset-at", false);
            continue;
        }
        if (now >= board.lineStop) {
            return "line";
        }
        if (now >= limit) {
            return "run";
        }
        if (now >= nextHousekeeping) {
            Housekeeping();
            nextHousekeeping = now + housekeepingPeriod;
        }
    }
}

static int HexValue(const char c) {
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    return -1;
}

static void Stopped(const char *reason) {
    LabanBoardUartFlush(board.uart);
    EmitText('S', reason);
    fflush(board.events);
}

static void ControlLoop(void) {
    char *line = NULL;
    size_t capacity = 0;
    ssize_t length;
    while ((length = getline(&line, &capacity, stdin)) >= 0) {
        while (length > 0 && (line[length - 1] == '\n' || line[length - 1] == '\r')) {
            line[--length] = '\0';
        }
        char *argument = strchr(line, ' ');
        if (argument != NULL) {
            *argument++ = '\0';
        }
        if (strcmp(line, "run") == 0 || strcmp(line, "line") == 0) {
            const uint64_t cycles = Whole(argument != NULL ? argument : "", line);
            StartPacing();
            const uint64_t now = (uint64_t)board.avr->cycle;
            Stopped(Run(cycles > NEVER - now ? NEVER : now + cycles, line[0] == 'l'));
        } else if (strcmp(line, "send") == 0) {
            const size_t digits = argument != NULL ? strlen(argument) : 0;
            if (digits % 2 != 0) {
                Fatal(LABAN_BOARD_EXIT_PROTOCOL, "send takes an even number of hex digits, got %zu", digits);
            }
            uint8_t *bytes = malloc(digits / 2 + 1);
            if (bytes == NULL) {
                Fatal(LABAN_BOARD_EXIT_PROTOCOL, "no memory for %zu bytes to send", digits / 2);
            }
            for (size_t i = 0; i < digits / 2; ++i) {
                const int high = HexValue(argument[2 * i]);
                const int low = HexValue(argument[2 * i + 1]);
                if (high < 0 || low < 0) {
                    Fatal(LABAN_BOARD_EXIT_PROTOCOL, "send takes hex digits, not '%c%c'", argument[2 * i],
                          argument[2 * i + 1]);
                }
                bytes[i] = (uint8_t)(high << 4 | low);
            }
            LabanBoardUartSend(board.uart, bytes, digits / 2);
            board.bytesFromHost += digits / 2;
            free(bytes);
        } else if (strcmp(line, "reset") == 0) {
            const char *kind = argument != NULL ? argument : "external";
            if (strcmp(kind, "external") != 0 && strcmp(kind, "power") != 0) {
                Fatal(LABAN_BOARD_EXIT_PROTOCOL, "reset is external or power, not '%s'", kind);
            }
            const bool power = strcmp(kind, "power") == 0;
            Reset(power ? "power" : "external", power); /* kept in the summary: a literal, not the line */
            fflush(board.events);
        } else if (strcmp(line, "trip") == 0) {
            char *kind = argument != NULL ? strchr(argument, ' ') : NULL;
            if (kind != NULL) {
                *kind++ = '\0';
            }
            const uint64_t writes = Whole(argument != NULL ? argument : "", "trip");
            if (writes == 0 || kind == NULL || (strcmp(kind, "external") != 0 && strcmp(kind, "power") != 0)) {
                Fatal(LABAN_BOARD_EXIT_PROTOCOL, "trip takes a count from 1 and external or power");
            }
            LabanBoardEepromTripAfter(board.eeprom, LabanBoardEepromWrites(board.eeprom) + writes,
                                      strcmp(kind, "power") == 0, OnEepromTrip, NULL);
        } else if (strcmp(line, "eeprom") == 0) {
            Emit('E', (uint64_t)board.avr->cycle, LabanBoardEepromData(board.eeprom), LABAN_BOARD_EEPROM_BYTES);
            fflush(board.events);
        } else if (strcmp(line, "quit") == 0) {
            break;
        } else {
            Fatal(LABAN_BOARD_EXIT_PROTOCOL, "unknown control command '%s' (run, line, send, reset, trip, eeprom, quit)",
                  line);
        }
    }
    free(line);
    LabanBoardUartFlush(board.uart);
    Finish(0);
}

static void OnSignal(const int signal) {
    (void)signal;
    interrupted = 1;
}

int main(int argc, char **argv) {
    board.options = ParseOptions(argc, argv);
    const Options *o = &board.options;
    clock_gettime(CLOCK_MONOTONIC, &board.wallStart);
    avr_global_logger_set(Logger);

    if (o->control) {
        /* The protocol gets its own descriptor; anything else printed on stdout (by
         * simavr, say) goes to stderr instead of into the protocol. */
        const int protocol = dup(STDOUT_FILENO);
        if (protocol < 0 || dup2(STDERR_FILENO, STDOUT_FILENO) < 0 ||
            (board.events = fdopen(protocol, "wb")) == NULL) {
            LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "cannot set up the control channel: %s", strerror(errno));
        }
        setvbuf(board.events, NULL, _IOFBF, 1u << 16);
    } else {
        setvbuf(stdout, NULL, _IOFBF, 1u << 16);
    }

    FILE *probe = fopen(o->program, "rb");
    if (probe == NULL) {
        LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "cannot open the firmware %s: %s; build it first (make firmware)",
                       o->program, strerror(errno));
    }
    unsigned char magic[4] = {0};
    const size_t magicBytes = fread(magic, 1, sizeof magic, probe);
    fclose(probe);
    if (magicBytes != 4 || memcmp(magic, "\177ELF", 4) != 0) {
        LabanBoardFail(LABAN_BOARD_EXIT_USAGE,
                       "%s is not an ELF file: give the .elf the sketch build writes, not the .hex", o->program);
    }
    if (o->feedPath != NULL) {
        char error[1024];
        if (!LabanBoardFeedLoad(&board.feed, o->feedPath, o->frequency, error, sizeof error)) {
            LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "%s", error);
        }
        board.hasFeed = true;
    }

    elf_firmware_t firmware;
    memset(&firmware, 0, sizeof firmware);
    if (elf_read_firmware(o->program, &firmware) != 0) {
        LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "simavr cannot load %s (message above): is it an AVR ELF?", o->program);
    }
    if (firmware.mmcu[0] != '\0' && strcmp(firmware.mmcu, "atmega328p") != 0) {
        LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "%s is built for %s: laban-board runs an ATmega328P (Uno, Nano)",
                       o->program, firmware.mmcu);
    }
    firmware.eeprom = NULL; /* an upload leaves the EEPROM alone; --eeprom holds it */
    firmware.eesize = 0;
    avr_t *avr = avr_make_mcu_by_name("atmega328p");
    if (avr == NULL) {
        LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "simavr has no atmega328p core");
    }
    board.avr = avr;
    avr_init(avr);
    avr->log = o->verbose ? LOG_WARNING : LOG_ERROR;
    avr->frequency = o->frequency; /* the ELF has no clock section: simavr would not know */
    avr->sleep = NoSleep;
    if (o->flashSize > avr->flashend + 1u) {
        /* A larger program memory than the part's, for a development build (--flash-size):
         * the core is the ATmega328P's in every other respect (2 KB of SRAM, its I/O). */
        uint8_t *const flash = realloc(avr->flash, o->flashSize);
        if (flash == NULL) {
            LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "no memory for --flash-size %u", (unsigned)o->flashSize);
        }
        memset(flash + avr->flashend + 1u, 0xFF, o->flashSize - (avr->flashend + 1u));
        avr->flash = flash;
        avr->flashend = o->flashSize - 1u;
    }
    if (firmware.flashsize > 32768u) {
        fprintf(stderr, "laban-board: warning: %s holds %u bytes of program, more than the ATmega328P's 32768: "
                "it runs here only with --flash-size, never on an Uno\n", o->program, (unsigned)firmware.flashsize);
    }
    avr_load_firmware(avr, &firmware);
    if (firmware.flashsize == 0) {
        LabanBoardFail(LABAN_BOARD_EXIT_USAGE, "%s holds no program for the AVR", o->program);
    }
    board.lowestSp = avr->ramend;
    board.staticBytes = firmware.datasize + firmware.bsssize;
    board.coreResetChained = avr->reset;
    avr->reset = OnCoreReset;

    board.twi = LabanBoardTwiAttach(avr, strcmp(o->setup, "stuck") == 0, o->traceI2c);
    BuildSetup();
    board.uart = LabanBoardUartAttach(avr, OnSerial, NULL);
    board.eeprom = LabanBoardEepromAttach(avr, o->eepromPath);
    if (o->resetAfterWrites != 0) {
        LabanBoardEepromTripAfter(board.eeprom, o->resetAfterWrites, o->powerOffAfterWrites, OnEepromTrip, NULL);
    }
    avr->data[MCUSR] = PORF; /* it has just been powered on */

    board.durationEnd = o->duration >= 0.0 ? Cycles(o->duration) : NEVER;
    board.feedEnd = (board.hasFeed && !o->holdAtEnd) ? board.feed.endCycle : NEVER;
    board.stdinOpen = !o->control;
    signal(SIGINT, OnSignal);
    signal(SIGTERM, OnSignal);
    signal(SIGPIPE, SIG_IGN);

    if (o->control) {
        ControlLoop();
    }
    StartPacing();
    board.ended = Run(NEVER, false);
    LabanBoardUartFlush(board.uart);
    Finish(0);
    return 0;
}
