/* LabanCommand: lines collected within the buffer (overlong ones dropped, never
 * overflowing), the `$LBCAL,` prefix handed over, commands and their arguments told
 * apart, checksums checked when present, modes by name. */
#include <string.h>

#include "LabanCommand.h"
#include "LabanConfig.h"
#include "LabanTest.h"

/** Feeds text; returns the last non-MORE result (MORE if none). */
static LabanCommandInput Feed(LabanCommandReader *const reader, const char *const text) {
    LabanCommandInput last = LABAN_COMMAND_MORE;
    for (const char *cursor = text; *cursor != '\0'; cursor++) {
        const LabanCommandInput input = LabanCommandPush(reader, *cursor);
        if (input != LABAN_COMMAND_MORE) {
            last = input;
        }
    }
    return last;
}

static LabanCommand Parse(const char *const text) {
    return LabanCommandParse(text, (uint8_t)strlen(text));
}

/** Whether a flash text equals a C string. */
static bool FlashEquals(const char *const flash, const char *const text) {
    return strcmp(flash, text) == 0; /* the host's flash is plain memory */
}

static void TestReader(void) {
    LabanCommandReader reader;
    LabanCommandReaderClear(&reader);
    CHECK(Feed(&reader, "$LBMODE,raw\r") == LABAN_COMMAND_MORE);
    CHECK(LabanCommandPush(&reader, '\n') == LABAN_COMMAND_LINE);
    CHECK(strcmp(reader.text, "$LBMODE,raw") == 0 && reader.length == 11);

    /* 63 characters fit; the 64th makes the line too long, dropped to its end. */
    char line[80];
    memset(line, 'a', 63);
    line[63] = '\n';
    line[64] = '\0';
    LabanCommandReaderClear(&reader);
    CHECK(Feed(&reader, line) == LABAN_COMMAND_LINE && reader.length == 63);
    memset(line, 'b', 70);
    line[70] = '\n';
    line[71] = '\0';
    LabanCommandReaderClear(&reader);
    CHECK(Feed(&reader, line) == LABAN_COMMAND_TOO_LONG);
    CHECK(reader.length == 0 && !reader.overlong);
    /* The next line is read normally. */
    LabanCommandReaderClear(&reader);
    CHECK(Feed(&reader, "$LBHELP\n") == LABAN_COMMAND_LINE && strcmp(reader.text, "$LBHELP") == 0);

    /* A thousand characters without a line end never write past the buffer (ASan). */
    LabanCommandReaderClear(&reader);
    for (int index = 0; index < 1000; index++) {
        CHECK(LabanCommandPush(&reader, 'x') == LABAN_COMMAND_MORE);
    }
    CHECK(LabanCommandPush(&reader, '\n') == LABAN_COMMAND_TOO_LONG);

    /* The calibration upload is handed over after its prefix, in either case. */
    LabanCommandReaderClear(&reader);
    CHECK(Feed(&reader, "$LBCAL,") == LABAN_COMMAND_CALIBRATION && reader.length == 7);
    LabanCommandReaderClear(&reader);
    CHECK(Feed(&reader, "$lbcal,") == LABAN_COMMAND_CALIBRATION);
    LabanCommandReaderClear(&reader);
    CHECK(Feed(&reader, "$LBCALX") == LABAN_COMMAND_MORE);
}

static void TestParse(void) {
    LabanCommand command = Parse("$LBMODE,raw");
    CHECK(command.name == LABAN_COMMAND_MODE && command.argumentLength == 3 &&
          strncmp(command.argument, "raw", 3) == 0);
    command = Parse("$lbrate,400");
    CHECK(command.name == LABAN_COMMAND_RATE && command.argumentLength == 3);
    command = Parse("rate 200"); /* typed in a serial monitor */
    CHECK(command.name == LABAN_COMMAND_RATE && command.argumentLength == 3 &&
          strncmp(command.argument, "200", 3) == 0);
    CHECK(Parse("$LBCONF").name == LABAN_COMMAND_CONF && Parse("$LBCONF").argumentLength == 0);
    CHECK(Parse("$LBUNCAL").name == LABAN_COMMAND_UNCAL);
    CHECK(Parse("  $LBHELP  ").name == LABAN_COMMAND_HELP);
    CHECK(Parse("$LBDECL,-1.74").name == LABAN_COMMAND_DECL);
    CHECK(Parse("$LBOUT,50").name == LABAN_COMMAND_OUT);
    CHECK(Parse("").name == LABAN_COMMAND_EMPTY && Parse("   ").name == LABAN_COMMAND_EMPTY);
    CHECK(Parse("$LBFLY,1").name == LABAN_COMMAND_UNKNOWN);
    CHECK(Parse("$XXMODE,raw").name == LABAN_COMMAND_UNKNOWN);
    CHECK(Parse("$LBMODEX,raw").name == LABAN_COMMAND_UNKNOWN);
    CHECK(Parse("$LB").name == LABAN_COMMAND_UNKNOWN);

    /* The checksum: XOR of the characters between $ and *, when present. */
    const char *const body = "LBMODE,att";
    uint8_t sum = 0;
    for (const char *cursor = body; *cursor != '\0'; cursor++) {
        sum ^= (uint8_t)*cursor;
    }
    char line[32];
    snprintf(line, sizeof line, "$%s*%02X", body, sum);
    command = Parse(line);
    CHECK(command.name == LABAN_COMMAND_MODE && command.argumentLength == 3);
    snprintf(line, sizeof line, "$%s*%02x", body, sum); /* lower-case hex too */
    CHECK(Parse(line).name == LABAN_COMMAND_MODE);
    snprintf(line, sizeof line, "$%s*%02X", body, (unsigned)(sum ^ 1));
    CHECK(Parse(line).name == LABAN_COMMAND_BAD_CHECKSUM);
    CHECK(Parse("$LBMODE,att*4").name == LABAN_COMMAND_BAD_CHECKSUM);
    CHECK(Parse("$LBMODE,att*ZZ").name == LABAN_COMMAND_BAD_CHECKSUM);
    CHECK(Parse("$LBMODE,att*").name == LABAN_COMMAND_BAD_CHECKSUM);
    snprintf(line, sizeof line, "$%s*%02XX", body, sum);
    CHECK(Parse(line).name == LABAN_COMMAND_BAD_CHECKSUM);
    CHECK(Parse("MODE,att*00").name == LABAN_COMMAND_BAD_CHECKSUM); /* a checksum needs the $ */
}

static void TestModes(void) {
    CHECK(LabanCommandMode("att", 3) == LABAN_MODE_ATTITUDE);
    CHECK(LabanCommandMode("RAW", 3) == LABAN_MODE_RAW);
    CHECK(LabanCommandMode("plot", 4) == LABAN_MODE_PLOT);
    CHECK(LabanCommandMode("motioncal", 9) == LABAN_MODE_MOTIONCAL);
    CHECK(LabanCommandMode("quiet", 5) == LABAN_MODE_QUIET);
    CHECK(LabanCommandMode("at", 2) == LABAN_MODE_COUNT);
    CHECK(LabanCommandMode("attx", 4) == LABAN_MODE_COUNT);
    CHECK(LabanCommandMode("", 0) == LABAN_MODE_COUNT);
    CHECK(FlashEquals(LabanCommandModeName(LABAN_MODE_MOTIONCAL), "motioncal"));
    CHECK(FlashEquals(LabanCommandModeName(LABAN_MODE_ATTITUDE), "att"));
    CHECK(FlashEquals(LabanCommandNameText(LABAN_COMMAND_RATE), "RATE"));
    CHECK(FlashEquals(LabanCommandNameText(LABAN_COMMAND_HELP), "HELP"));
}

int main(void) {
    TestReader();
    TestParse();
    TestModes();
    return LabanTestFinish("test_command");
}
