/*
 * libFuzzer harness: the firmware's command reader and parser (LabanCommand), fed
 * the bytes a serial port could deliver. Every line the reader completes is held
 * against an independent reading of docs/protocol.md written here (the lines as
 * received, the 63-character limit, the `$LBCAL,` hand-over, trimming, the optional
 * `*HH` checked with the textbook XOR, the names and modes in any case), and so is the
 * parser on the raw input itself. ASan and UBSan watch every access.
 *
 * Input: one byte of options (bit 0: write the right checksums into the lines first,
 * so that the fuzzer reaches the names and arguments behind them), then the bytes.
 */
#include <string.h>

#include "LabanCommand.h"
#include "LabanFuzz.h"

static char Lower(const char c) { return (c >= 'A' && c <= 'Z') ? (char)(c - 'A' + 'a') : c; }

static bool SameIgnoringCase(const char *const a, const size_t length, const char *const word) {
    if (strlen(word) != length) {
        return false;
    }
    for (size_t i = 0; i < length; i++) {
        if (Lower(a[i]) != Lower(word[i])) {
            return false;
        }
    }
    return true;
}

static int Hex(const char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

/* What docs/protocol.md says a line is: its name and argument (or the reason it is none). */
typedef struct {
    LabanCommandName name;
    const char *argument;
    size_t argumentLength;
} Expected;

static Expected Reference(const char *text, size_t length) {
    static const char *const names[] = {"MODE", "RATE", "OUT", "DECL", "CONF", "UNCAL", "HELP"};
    Expected expected = {LABAN_COMMAND_EMPTY, NULL, 0};
    while (length > 0 && (text[length - 1] == ' ' || text[length - 1] == '\t')) length--;
    while (length > 0 && (text[0] == ' ' || text[0] == '\t')) text++, length--;
    if (length == 0) return expected;
    const char *const star = memchr(text, '*', length);
    const size_t body = star != NULL ? (size_t)(star - text) : length;
    if (star != NULL) {
        unsigned sum = 0; /* every byte between '$' and '*' (a '\r' too: the reader has dropped those) */
        for (size_t i = 1; i < body; i++) sum ^= (uint8_t)text[i];
        const bool right = text[0] == '$' && body + 3 == length && Hex(star[1]) >= 0 && Hex(star[2]) >= 0 &&
                           (unsigned)(Hex(star[1]) * 16 + Hex(star[2])) == sum;
        if (!right) {
            expected.name = LABAN_COMMAND_BAD_CHECKSUM;
            return expected;
        }
    }
    size_t start = 0;
    if (text[0] == '$') {
        if (body < 3 || Lower(text[1]) != 'l' || Lower(text[2]) != 'b') {
            expected.name = LABAN_COMMAND_UNKNOWN;
            return expected;
        }
        start = 3;
    }
    size_t stop = start;
    while (stop < body && text[stop] != ',' && text[stop] != ' ') stop++;
    expected.name = LABAN_COMMAND_UNKNOWN;
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        if (SameIgnoringCase(text + start, stop - start, names[i])) {
            expected.name = (LabanCommandName)(LABAN_COMMAND_MODE + i);
        }
    }
    if (stop < body) {
        expected.argument = text + stop + 1;
        expected.argumentLength = body - stop - 1;
    }
    return expected;
}

/* The parser on text[0..length) against the reference. */
static void CheckParse(const char *const text, const uint8_t length) {
    static const char *const modes[] = {"att", "raw", "plot", "motioncal", "quiet"};
    const LabanCommand command = LabanCommandParse(text, length);
    const Expected expected = Reference(text, length);
    FUZZ_CHECK(command.name == expected.name);
    if (expected.argument != NULL) {
        FUZZ_CHECK(command.argument == expected.argument && command.argumentLength == expected.argumentLength);
    } else {
        FUZZ_CHECK(command.argumentLength == 0);
    }
    FUZZ_CHECK(command.argument >= text && command.argument + command.argumentLength <= text + length);
    if (command.name >= LABAN_COMMAND_MODE && command.name <= LABAN_COMMAND_HELP) {
        const char *const name = LabanCommandNameText(command.name);
        FUZZ_CHECK(name != NULL && name[0] != '\0');
    }
    if (command.name == LABAN_COMMAND_MODE) {
        const LabanMode mode = LabanCommandMode(command.argument, command.argumentLength);
        LabanMode want = LABAN_MODE_COUNT;
        for (size_t i = 0; i < LABAN_MODE_COUNT; i++) {
            if (SameIgnoringCase(command.argument, command.argumentLength, modes[i])) {
                want = (LabanMode)i;
            }
        }
        FUZZ_CHECK(mode == want);
        if (mode != LABAN_MODE_COUNT) {
            FUZZ_CHECK(strcmp(LabanCommandModeName(mode), modes[mode]) == 0);
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *const data, const size_t size) {
    if (size == 0) {
        return 0;
    }
    static char input[1 << 16];
    const size_t length = size - 1 < sizeof input ? size - 1 : sizeof input;
    memcpy(input, data + 1, length);
    if (data[0] & 1u) {
        LabanFuzzFixChecksums(input, length);
    }

    /* The parser on the bytes as they came (it takes up to 255). */
    CheckParse(input, (uint8_t)(length < 255 ? length : 255));

    /* The reader: each line, as received without its '\r's, kept here too. */
    LabanCommandReader reader;
    LabanCommandReaderClear(&reader);
    char line[LABAN_COMMAND_LENGTH + 1];
    size_t count = 0; /* characters of the current line, '\r' not counted */
    for (size_t index = 0; index < length; index++) {
        const char c = input[index];
        const LabanCommandInput result = LabanCommandPush(&reader, c);
        FUZZ_CHECK(reader.length <= LABAN_COMMAND_LENGTH);
        if (c == '\r') {
            FUZZ_CHECK(result == LABAN_COMMAND_MORE);
        } else if (c == '\n') {
            if (count > LABAN_COMMAND_LENGTH) {
                FUZZ_CHECK(result == LABAN_COMMAND_TOO_LONG && reader.length == 0);
            } else {
                FUZZ_CHECK(result == LABAN_COMMAND_LINE);
                FUZZ_CHECK(reader.length == count && memcmp(reader.text, line, count) == 0);
                FUZZ_CHECK(reader.text[reader.length] == '\0');
                CheckParse(reader.text, reader.length);
            }
            LabanCommandReaderClear(&reader);
            count = 0;
        } else {
            if (count < LABAN_COMMAND_LENGTH) {
                line[count] = c;
            }
            count++;
            const bool calibration = count == 7 && SameIgnoringCase(line, 7, "$LBCAL,");
            FUZZ_CHECK(result == (calibration ? LABAN_COMMAND_CALIBRATION : LABAN_COMMAND_MORE));
        }
    }
    return 0;
}
