/**
 * @file LabanBoardLog.c
 * @brief Errors, warnings (each given once) and JSON strings.
 */
#include "LabanBoardLog.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#define WARNINGS_MAX 64
#define WARNING_SIZE 320

static char warnings[WARNINGS_MAX][WARNING_SIZE];
static size_t warningCount;

void LabanBoardFail(const int code, const char *format, ...) {
    va_list arguments;
    va_start(arguments, format);
    fflush(stdout);
    fputs("laban-board: error: ", stderr);
    vfprintf(stderr, format, arguments);
    fputc('\n', stderr);
    va_end(arguments);
    exit(code);
}

void LabanBoardWarn(const char *format, ...) {
    char message[WARNING_SIZE];
    va_list arguments;
    va_start(arguments, format);
    vsnprintf(message, sizeof message, format, arguments);
    va_end(arguments);
    for (size_t i = 0; i < warningCount; ++i) {
        if (strcmp(warnings[i], message) == 0) {
            return;
        }
    }
    fprintf(stderr, "laban-board: warning: %s\n", message);
    if (warningCount < WARNINGS_MAX) {
        memcpy(warnings[warningCount++], message, sizeof message);
    }
}

size_t LabanBoardWarningCount(void) {
    return warningCount;
}

const char *LabanBoardWarning(const size_t index) {
    return index < warningCount ? warnings[index] : "";
}

void LabanBoardJsonString(FILE *out, const char *text) {
    fputc('"', out);
    for (const unsigned char *c = (const unsigned char *)text; *c != '\0'; ++c) {
        if (*c == '"' || *c == '\\') {
            fprintf(out, "\\%c", *c);
        } else if (*c < 0x20) {
            fprintf(out, "\\u%04x", *c);
        } else {
            fputc(*c, out);
        }
    }
    fputc('"', out);
}
