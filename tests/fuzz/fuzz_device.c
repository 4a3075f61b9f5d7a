/*
 * libFuzzer harness: the firmware's whole input path (LabanDevice: the command reader,
 * the dispatch, the `$LBCAL` upload, the EEPROM writes they start) as it runs on the
 * board, with its I/O stubbed on the host: an MPU6050 that answers on the I2C bus
 * with a still, level sample every second poll (no magnetometer), an EEPROM in RAM
 * (a new board's 0xFF), a serial port whose received bytes are the fuzzer's input and
 * whose sent lines are all checked. Checked on every input:
 *   - every line sent is a protocol line (docs/protocol.md): `$LB<TYPE>,<seq>,...*HH\r\n`
 *     with a known type, the sequence numbers one after the other from 0, the
 *     textbook XOR as HH, printable characters only and no `$` or `*` in a field (or
 *     a plain plotter or MotionCal line);
 *   - every ERR line gives a code (a lower-case word) and a message;
 *   - every command line the input ends is answered by exactly one OK or ERR (a blank
 *     line by none), counted here from the input's bytes: no line is lost or ignored,
 *     a line too long or an upload refused included;
 *   - the input is taken and every EEPROM write finished within a bounded number of
 *     polls (no hang);
 *   - the calibration in use changes only with an OK for `$LBCAL`, `$LBDECL` or
 *     `$LBUNCAL`, stays finite, and is what a board booting from the EEPROM would load.
 *
 * Input: one byte of options (bit 0: write the right checksums into the lines first,
 * so that the fuzzer reaches the commands' arguments and the upload's values), then
 * the bytes received.
 */
#include <math.h>
#include <string.h>

#include "LabanDevice.h"
#include "LabanFuzz.h"

#define INPUT_MAX 4096
#define EEPROM_SIZE 1024
#define LINE_MAX 1024
#define MICROS_PER_POLL 2500u

typedef struct {
    /* serial port */
    const char *input;
    size_t inputLength;
    size_t inputAt;
    char line[LINE_MAX]; /* the line being sent */
    size_t lineLength;
    uint32_t sequence; /* of the next framed line */
    unsigned answers;  /* OK and ERR lines */
    unsigned calibrationChanges; /* OK,cal / OK,decl / OK,uncal */
    /* clock, MPU6050, EEPROM */
    uint32_t micros;
    uint8_t mpu[128];
    unsigned fifoPackets;
    unsigned fifoByte;
    uint8_t eeprom[EEPROM_SIZE];
} Board;

static bool Printable(const char c) { return c >= 0x20 && c <= 0x7E; }

/* One whole line the board sent, without its "\r\n". */
static void CheckLine(Board *const board, const char *const text, const size_t length) {
    static const char *const types[] = {"HELLO", "CAP", "INFO", "WARN", "ERR", "OK",
                                        "ACK",   "ATT", "RAW",  "CAL",  "STAT"};
    for (size_t i = 0; i < length; i++) {
        FUZZ_CHECK(Printable(text[i]));
    }
    if (length == 0 || text[0] != '$') { /* the plotter's and MotionCal's lines */
        FUZZ_CHECK(length > 0 && memchr(text, '$', length) == NULL && memchr(text, '*', length) == NULL);
        return;
    }
    FUZZ_CHECK(length > 6 && text[length - 3] == '*' && memcmp(text, "$LB", 3) == 0);
    const size_t body = length - 3;
    FUZZ_CHECK(memchr(text + 1, '$', body - 1) == NULL && memchr(text, '*', body) == NULL);
    char hex[3];
    snprintf(hex, sizeof hex, "%02X", (unsigned)LabanFuzzXor(text + 1, body - 1));
    FUZZ_CHECK(text[length - 2] == hex[0] && text[length - 1] == hex[1]);
    /* the fields: type, sequence number, then the line's own */
    char fields[LINE_MAX];
    memcpy(fields, text + 3, body - 3);
    fields[body - 3] = '\0';
    const char *field[64];
    size_t count = 0;
    for (char *cursor = fields; count < 64;) {
        field[count++] = cursor;
        char *const comma = strchr(cursor, ',');
        if (comma == NULL) {
            break;
        }
        *comma = '\0';
        cursor = comma + 1;
    }
    size_t type = 0;
    while (type < sizeof types / sizeof types[0] && strcmp(field[0], types[type]) != 0) {
        type++;
    }
    FUZZ_CHECK(type < sizeof types / sizeof types[0]);
    FUZZ_CHECK(count >= 2 && field[1][0] != '\0' && strspn(field[1], "0123456789") == strlen(field[1]));
    FUZZ_CHECK(strtoul(field[1], NULL, 10) == board->sequence % 65536u);
    board->sequence++;
    const bool ok = strcmp(field[0], "OK") == 0;
    const bool err = strcmp(field[0], "ERR") == 0;
    if (ok || err) {
        board->answers++;
        FUZZ_CHECK(count >= 3 && field[2][0] != '\0'); /* the command, or the error's code */
    }
    if (err) {
        FUZZ_CHECK(strspn(field[2], "abcdefghijklmnopqrstuvwxyz") == strlen(field[2]));
        FUZZ_CHECK(count >= 4 && field[3][0] != '\0'); /* the message */
    }
    if (ok && (strcmp(field[2], "cal") == 0 || strcmp(field[2], "decl") == 0 || strcmp(field[2], "uncal") == 0)) {
        board->calibrationChanges++;
    }
}

static void Write(void *const context, const char character) {
    Board *const board = (Board *)context;
    FUZZ_CHECK(board->lineLength < LINE_MAX);
    board->line[board->lineLength++] = character;
    if (character == '\n') {
        FUZZ_CHECK(board->lineLength >= 2 && board->line[board->lineLength - 2] == '\r');
        CheckLine(board, board->line, board->lineLength - 2);
        board->lineLength = 0;
    }
}

static uint8_t Writable(void *const context) {
    (void)context;
    return 63;
}

static int16_t Read(void *const context) {
    Board *const board = (Board *)context;
    return board->inputAt < board->inputLength ? (int16_t)(uint8_t)board->input[board->inputAt++] : -1;
}

static uint32_t Micros(void *const context) { return ((Board *)context)->micros; }

static void Delay(void *const context, const uint16_t milliseconds) {
    ((Board *)context)->micros += 1000u * milliseconds;
}

/* A still, level MPU6050 at 0x68 (±8 g: 4096 counts per g on Z), nothing else on the bus. */
static LabanI2cResult I2cRead(void *const context, const uint8_t address, const uint8_t reg, uint8_t *const data,
                              const uint8_t length) {
    Board *const board = (Board *)context;
    static const uint8_t packet[LABAN_SENSORS_PACKET_LENGTH] = {0, 12, 0xFF, 0xF0, 0x10, 0x05, 0xF0, 0, 0, 3, 0xFF, 0xFD, 0, 1};
    if (address != LABAN_MPU6050_ADDRESS) {
        return LABAN_I2C_NACK_ADDRESS;
    }
    for (uint8_t index = 0; index < length; index++) {
        const uint8_t at = (uint8_t)((reg + index) & 0x7Fu);
        if (reg == LABAN_MPU6050_REGISTER_FIFO_R_W) {
            FUZZ_CHECK(board->fifoPackets > 0); /* never reads more than the count said */
            data[index] = packet[board->fifoByte++];
            if (board->fifoByte == LABAN_SENSORS_PACKET_LENGTH) {
                board->fifoByte = 0;
                board->fifoPackets--;
            }
        } else if (at == LABAN_MPU6050_REGISTER_FIFO_COUNT_H) {
            data[index] = (uint8_t)((board->fifoPackets * LABAN_SENSORS_PACKET_LENGTH) >> 8);
        } else if (at == LABAN_MPU6050_REGISTER_FIFO_COUNT_H + 1) {
            data[index] = (uint8_t)(board->fifoPackets * LABAN_SENSORS_PACKET_LENGTH);
        } else if (at == LABAN_MPU6050_REGISTER_INT_STATUS) {
            data[index] = 0;
        } else {
            data[index] = board->mpu[at];
        }
    }
    return LABAN_I2C_OK;
}

static LabanI2cResult I2cWrite(void *const context, const uint8_t address, const uint8_t reg, const uint8_t value) {
    Board *const board = (Board *)context;
    if (address != LABAN_MPU6050_ADDRESS) {
        return LABAN_I2C_NACK_ADDRESS;
    }
    if (reg == LABAN_MPU6050_REGISTER_USER_CTRL && (value & LABAN_MPU6050_USER_CTRL_FIFO_RESET)) {
        board->fifoPackets = 0;
        board->fifoByte = 0;
    }
    if (reg != LABAN_MPU6050_REGISTER_WHO_AM_I) {
        board->mpu[reg & 0x7Fu] = value;
    }
    return LABAN_I2C_OK;
}

static uint8_t EepromRead(void *const context, const uint16_t address) {
    FUZZ_CHECK(address < EEPROM_SIZE);
    return ((Board *)context)->eeprom[address];
}

static void EepromWrite(void *const context, const uint16_t address, const uint8_t value) {
    FUZZ_CHECK(address < EEPROM_SIZE);
    ((Board *)context)->eeprom[address] = value;
}

static bool EepromReady(void *const context) {
    (void)context;
    return true;
}

static bool SameCalibration(const LabanCalibrationSet *const a, const LabanCalibrationSet *const b) {
    return memcmp(a, b, LABAN_CALIBRATION_FLOATS * sizeof(float)) == 0 && a->flags == b->flags;
}

/* Answers the input's lines must get: one per line ended but blank ones, as
 * docs/protocol.md counts them; `open` says whether the unended last line may have
 * one already (an upload refused before its end). */
static unsigned ExpectedAnswers(const char *const input, const size_t length, bool *const open) {
    unsigned answers = 0;
    char head[8];
    size_t count = 0;
    bool blank = true;
    for (size_t index = 0; index < length; index++) {
        const char c = input[index];
        if (c == '\r') {
            continue;
        }
        if (c == '\n') {
            const bool upload = count >= 7 && head[0] == '$' && (head[1] | 0x20) == 'l' && (head[2] | 0x20) == 'b' &&
                                (head[3] | 0x20) == 'c' && (head[4] | 0x20) == 'a' && (head[5] | 0x20) == 'l' &&
                                head[6] == ',';
            answers += (upload || count > LABAN_COMMAND_LENGTH || !blank) ? 1u : 0u;
            count = 0;
            blank = true;
            continue;
        }
        if (count < sizeof head) {
            head[count] = c;
        }
        count++;
        blank = blank && (c == ' ' || c == '\t');
    }
    *open = count >= 7 && head[0] == '$' && (head[1] | 0x20) == 'l' && (head[2] | 0x20) == 'b' &&
            (head[3] | 0x20) == 'c' && (head[4] | 0x20) == 'a' && (head[5] | 0x20) == 'l' && head[6] == ',';
    return answers;
}

int LLVMFuzzerTestOneInput(const uint8_t *const data, const size_t size) {
    if (size == 0 || size > INPUT_MAX) {
        return 0;
    }
    static char input[INPUT_MAX];
    static Board board;
    static LabanDevice device;
    const size_t length = size - 1;
    memcpy(input, data + 1, length);
    if (data[0] & 1u) {
        LabanFuzzFixChecksums(input, length);
    }
    memset(&board, 0, sizeof board);
    board.input = input;
    board.inputLength = length;
    board.mpu[LABAN_MPU6050_REGISTER_WHO_AM_I] = 0x68;
    memset(board.eeprom, 0xFF, sizeof board.eeprom);
    const LabanDeviceIo io = {
        {I2cRead, I2cWrite, &board}, {EepromRead, EepromWrite, EepromReady, &board}, Write, Writable, Read, Micros,
        Delay, &board,
    };
    LabanDeviceSettings settings;
    LabanDeviceDefaults(&settings);
    LabanDeviceBegin(&device, &io, &settings, LABAN_RESET_POWER);
    FUZZ_CHECK(device.imuReady && board.sequence >= 2 && board.answers == 0);
    const LabanCalibrationSet booted = device.calibration;

    /* Polls until the input is taken and the EEPROM is written: a bounded number (each
     * takes up to 64 characters, a save one byte of its 159 per poll). */
    const unsigned limit = 1000u + (unsigned)length * 4u;
    unsigned polls = 0;
    while (board.inputAt < length || device.saving || device.lineReady) {
        FUZZ_CHECK(polls++ < limit);
        board.micros += MICROS_PER_POLL;
        if (polls % 2 == 0 && board.fifoPackets < 8) {
            board.fifoPackets++;
        }
        LabanDevicePoll(&device);
    }
    LabanDevicePoll(&device); /* one more: the last answer of a save is out */
    FUZZ_CHECK(board.lineLength == 0); /* every line sent whole */

    bool open = false;
    const unsigned expected = ExpectedAnswers(input, length, &open);
    FUZZ_CHECK(board.answers == expected || (open && board.answers == expected + 1));

    const float *const floats = (const float *)(const void *)&device.calibration;
    for (size_t i = 0; i < LABAN_CALIBRATION_FLOATS; i++) {
        FUZZ_CHECK(isfinite(floats[i]));
    }
    FUZZ_CHECK((device.calibration.flags & ~LABAN_CALIBRATION_ALL) == 0);
    if (board.calibrationChanges == 0) {
        FUZZ_CHECK(SameCalibration(&device.calibration, &booted));
    }
    /* What a board booting now would load: the calibration in use. */
    LabanCalStore store;
    LabanCalStoreInitialise(&store, &io.eeprom, settings.eepromBase);
    LabanCalibrationSet loaded;
    const LabanCalStoreStatus status = LabanCalStoreLoad(&store, &loaded).status;
    FUZZ_CHECK(status == LABAN_CALSTORE_LOADED || status == LABAN_CALSTORE_EMPTY);
    FUZZ_CHECK(SameCalibration(&loaded, &device.calibration));
    return 0;
}
