/**
 * @file LabanDeviceInput.c
 * @brief The firmware's serial input: commands, the calibration upload, and the
 *        EEPROM writes they start (docs/protocol.md).
 */
#include <stddef.h>
#include <string.h>

#include "LabanDeviceInternal.h"
#include "LabanText.h"
#include "LabanNumber.h"

/** The `$LBCAL` line is acknowledged every this many characters. */
#define ACK_CHARACTERS 32
/** Fusion rates $LBRATE accepts, Hz. */
#define RATE_MIN 4.0f
#define RATE_MAX 500.0f
/** Characters taken from the serial port per poll at most (the rest wait in its buffer). */
#define CHARACTERS_PER_POLL 64

/** Answer names of what an EEPROM save completes: `OK,<name>,...`. */
typedef enum { SAVED_CALIBRATION = 0, SAVED_DECLINATION, SAVED_ERASE } Saved;

static void Busy(LabanDevice *const device) {
    LABAN_DEVICE_SAY(device, LABAN_LINE_ERR, LABAN_TEXT("busy,writing the EEPROM: send again in a second"));
}

static void StartSave(LabanDevice *const device, const Saved saved) {
    LabanCalStoreBeginSave(&device->store, &device->calibration);
    device->saving = true;
    device->savedCommand = (uint8_t)saved;
}

/** One EEPROM byte per poll at most; the answer when the record is complete. */
void LabanDeviceServeSave(LabanDevice *const device) {
    if (!device->saving || !LabanCalStoreStep(&device->store)) {
        return;
    }
    device->saving = false;
    if (device->savedCommand == SAVED_ERASE) {
        device->storeStatus = LABAN_CALSTORE_EMPTY;
        LABAN_DEVICE_SAY(device, LABAN_LINE_OK, LABAN_TEXT("uncal"));
        return;
    }
    device->storeStatus = LABAN_CALSTORE_LOADED;
    if (device->savedCommand == SAVED_DECLINATION) {
        LabanDevicePrintFloat(device, LABAN_LINE_OK, LABAN_TEXT("decl,%.2f"), device->calibration.declinationDeg);
    } else {
        const uint16_t fingerprint = LabanCalStoreFingerprint(&device->calibration);
        LabanDevicePrintUnsigned(device, LABAN_LINE_OK, LABAN_TEXT("cal,%u,crc=%X%X"),
                                 (unsigned)device->calibration.flags,
                                 (unsigned)(fingerprint >> 8), (unsigned)(fingerprint & 0xFFu));
    }
}

/** The command's argument as a number within [low, high]; an ERR line naming the range otherwise. */
static bool Argument(LabanDevice *const device, const LabanCommand *const command, const float low, const float high,
                     float *const value) {
    if (command->argumentLength > 0 && LabanNumberParse(command->argument, command->argumentLength, value) &&
        *value >= low && *value <= high) {
        return true;
    }
    LABAN_DEVICE_PRINT(device, LABAN_LINE_ERR,
                       LABAN_TEXT("range,%S must be a " LABAN_PHRASE_NUMBER " from %.1f to %.1f"),
                       LabanCommandNameText(command->name), (double)low, (double)high);
    return false;
}

static void CommandMode(LabanDevice *const device, const LabanCommand *const command) {
    const LabanMode mode = LabanCommandMode(command->argument, command->argumentLength);
    if (mode == LABAN_MODE_COUNT) {
        LABAN_DEVICE_SAY(device, LABAN_LINE_ERR,
                         LABAN_TEXT("range,MODE must be att raw plot motioncal" LABAN_PHRASE_OR "quiet"));
        return;
    }
    device->mode = mode;
    device->outCount = 0;
    if (mode == LABAN_MODE_RAW && device->imuReady) {
        /* The sensors and the estimator start again (the boot's path, then a CAP line): the
         * estimator's first sample is the first RAW line, so a host replay of the RAW
         * lines gives the board's ATT lines. */
        device->imuReady = false;
        device->due.retryDue = LabanDeviceNow(device);
    }
    LabanDevicePrintText(device, LABAN_LINE_OK, LABAN_TEXT("mode,%S"), LabanCommandModeName(mode), 0);
}

static void CommandRate(LabanDevice *const device, const LabanCommand *const command) {
    float rate = 0.0f;
    if (!device->imuReady) {
        LABAN_DEVICE_SAY(device, LABAN_LINE_ERR,
                         LABAN_TEXT("nompu,no " LABAN_PHRASE_MPU6050 ": rate " LABAN_PHRASE_NOT "set"));
        return;
    }
    if (!Argument(device, command, RATE_MIN, RATE_MAX, &rate)) {
        return;
    }
    const uint8_t divider = LabanMpu6050SampleRateDivider(device->settings.imu.dlpf, rate);
    if (LabanSensorsSetDivider(&device->io->i2c, &device->setup, divider) != LABAN_SENSORS_OK) {
        LabanDeviceBusMessage(device, LABAN_LINE_ERR);
        return;
    }
    device->settings.imu.sampleRateDivider = divider;
    LabanDeviceComputeScales(device);
    device->lastDrain = LabanDeviceNow(device);
    LabanDevicePrintFloat(device, LABAN_LINE_OK, LABAN_TEXT("rate,%.1f"), LabanDeviceSampleRate(device));
}

static void CommandOut(LabanDevice *const device, const LabanCommand *const command) {
    float rate = 0.0f;
    if (!Argument(device, command, 0.0f, LabanDeviceSampleRate(device), &rate)) {
        return;
    }
    device->settings.outputRate = (uint16_t)(rate + 0.5f);
    LabanDeviceComputeScales(device); /* the output divider for it (the rest as it was) */
    device->outCount = 0;
    LabanDevicePrintFloat(device, LABAN_LINE_OK, LABAN_TEXT("out,%.1f"), LabanDeviceOutputRate(device));
}

static void CommandDeclination(LabanDevice *const device, const LabanCommand *const command) {
    float degrees = 0.0f;
    if (!Argument(device, command, -180.0f, 180.0f, &degrees)) {
        return;
    }
    device->calibration.declinationDeg = degrees;
    device->calibration.flags |= LABAN_CALIBRATION_DECLINATION;
    LabanDeviceUpdateDeclination(device);
    StartSave(device, SAVED_DECLINATION); /* answered when stored */
}

static void CommandHelp(LabanDevice *const device) {
    /* Without the `$LB`: a field holds no `$` (docs/protocol.md). */
    static const char lines[] LABAN_FLASH = "MODE att|raw|plot|motioncal|quiet\0"
                                            "RATE Hz (4 to 500)\0"
                                            "OUT Hz (0: " LABAN_PHRASE_NONE ")\0"
                                            "DECL degrees east\0"
                                            "CONF\0"
                                            "CAL 2 flags 35 " LABAN_PHRASE_NUMBER "s " LABAN_PHRASE_CHECK
                                            "sum (ACK each 32)\0"
                                            "UNCAL\0";
    for (uint8_t index = 0; index < 7; index++) {
        LabanDevicePrintText(device, LABAN_LINE_INFO, LABAN_TEXT("help,%S"), LabanTextListItem(lines, index), 0);
    }
    LABAN_DEVICE_SAY(device, LABAN_LINE_OK, LABAN_TEXT("help"));
}

static void Execute(LabanDevice *const device, const LabanCommand *const command) {
    if ((command->name == LABAN_COMMAND_DECL || command->name == LABAN_COMMAND_UNCAL) && device->saving) {
        Busy(device);
        return;
    }
    switch (command->name) {
    case LABAN_COMMAND_EMPTY:
        break;
    case LABAN_COMMAND_MODE:
        CommandMode(device, command);
        break;
    case LABAN_COMMAND_RATE:
        CommandRate(device, command);
        break;
    case LABAN_COMMAND_OUT:
        CommandOut(device, command);
        break;
    case LABAN_COMMAND_DECL:
        CommandDeclination(device, command);
        break;
    case LABAN_COMMAND_CONF:
        LabanDeviceCapabilityLine(device);
        LabanDeviceCalibrationLine(device);
        LABAN_DEVICE_SAY(device, LABAN_LINE_OK, LABAN_TEXT("conf"));
        break;
    case LABAN_COMMAND_UNCAL:
        LabanCalibrationSetDefaults(&device->calibration);
        LabanDeviceFindShapes(device);
        LabanDeviceUpdateDeclination(device);
        LabanCalStoreBeginErase(&device->store);
        device->saving = true;
        device->savedCommand = (uint8_t)SAVED_ERASE; /* answered when erased */
        break;
    case LABAN_COMMAND_HELP:
        CommandHelp(device);
        break;
    case LABAN_COMMAND_BAD_CHECKSUM:
        LABAN_DEVICE_SAY(device, LABAN_LINE_ERR,
                         LABAN_TEXT(LABAN_PHRASE_CHECK "sum," LABAN_PHRASE_CHECK "sum does " LABAN_PHRASE_NOT
                                    "match: ignored"));
        break;
    default:
        LABAN_DEVICE_SAY(device, LABAN_LINE_ERR, LABAN_TEXT("unknown,LBHELP lists them"));
        break;
    }
}

/** Names of LabanCalTextError, in its order, for the ERR line. */
static const char calTextErrors[] LABAN_FLASH =
    LABAN_PHRASE_NONE "\0start\0version\0flags\0" LABAN_PHRASE_NUMBER "\0" LABAN_PHRASE_NOT "finite\0"
    LABAN_PHRASE_FIELD " too long\0too few " LABAN_PHRASE_FIELD "s\0too many " LABAN_PHRASE_FIELD "s\0"
    "bad character\0no " LABAN_PHRASE_CHECK "sum\0" LABAN_PHRASE_CHECK "sum\0out of range\0impossible matrix\0";

/** Back to collecting commands. */
LABAN_NOINLINE static void EndCalibration(LabanDevice *const device) {
    device->inCalibration = false;
    LabanCommandReaderClear(&device->input.command);
}

static void CalibrationCharacter(LabanDevice *const device, const char character) {
    LabanCalText *const parser = &device->input.calibrationText;
    if (device->calibrationFailed) {
        if (character == '\n') {
            EndCalibration(device);
        }
        return;
    }
    const LabanCalTextStatus status = LabanCalTextPush(parser, character);
    if (status == LABAN_CALTEXT_MORE) {
        const uint16_t taken = LabanCalTextGetTaken(parser);
        if ((uint16_t)(taken - device->acked) >= ACK_CHARACTERS) {
            device->acked = taken;
            LabanDevicePrintUnsigned(device, LABAN_LINE_ACK, LABAN_TEXT("%u"), taken, 0, 0);
        }
        return;
    }
    if (status == LABAN_CALTEXT_DONE) {
        device->calibration = *LabanCalTextGetSet(parser);
        LabanDeviceFindShapes(device);
        LabanDeviceUpdateDeclination(device);
        EndCalibration(device);
        StartSave(device, SAVED_CALIBRATION); /* answered when stored */
        return;
    }
    LabanDevicePrintText(device, LABAN_LINE_ERR,
                         LABAN_TEXT("cal,refused (nothing changed): %S at " LABAN_PHRASE_FIELD " %u"),
                         LabanTextListItem(calTextErrors, (uint8_t)LabanCalTextGetError(parser)),
                         (unsigned)LabanCalTextGetErrorField(parser));
    device->calibrationFailed = true;
    if (character == '\n') {
        EndCalibration(device);
    }
}

/** A `$LBCAL,` line began: the rest goes to the parser as it arrives. Whether the
 *  parser takes it from its start (the prefix given again): not while a save runs. */
static bool BeginCalibration(LabanDevice *const device) {
    device->inCalibration = true;
    device->acked = 0;
    device->calibrationFailed = device->saving; /* then the rest of the line is swallowed */
    if (device->saving) {
        Busy(device);
        return false;
    }
    return true;
}

void LabanDeviceCollectInput(LabanDevice *const device) {
    const LabanDeviceIo *const io = device->io;
    LabanDeviceServeSave(device);
    /* A `$LBCAL,` just read, given to the parser again as if received (the reader and
     * the parser share their memory): so CalibrationCharacter has this one caller and
     * is inlined here (36 B less than the replay by a second call). */
    char prefix[LABAN_COMMAND_CALIBRATION_PREFIX];
    uint8_t replayed = sizeof prefix; /* none waiting */
    for (uint8_t budget = CHARACTERS_PER_POLL; (budget > 0 || replayed < sizeof prefix) && !device->lineReady;) {
        char character;
        if (replayed < sizeof prefix) {
            character = prefix[replayed++];
        } else {
            const int16_t received = io->read(io->context);
            if (received < 0) {
                break;
            }
            character = (char)received;
            budget--;
        }
        if (device->inCalibration) {
            CalibrationCharacter(device, character);
            continue;
        }
        const LabanCommandInput input = LabanCommandPush(&device->input.command, character);
        if (input == LABAN_COMMAND_LINE) {
            device->lineReady = true; /* carried out by LabanDeviceServeInput */
        } else if (input == LABAN_COMMAND_TOO_LONG) {
            LABAN_DEVICE_SAY(device, LABAN_LINE_ERR, LABAN_TEXT("toolong,over 63 characters: ignored"));
            LabanCommandReaderClear(&device->input.command);
        } else if (input == LABAN_COMMAND_CALIBRATION && BeginCalibration(device)) {
            memcpy(prefix, device->input.command.text, sizeof prefix);
            LabanCalTextBegin(&device->input.calibrationText);
            replayed = 0;
        }
    }
}

void LabanDeviceServeInput(LabanDevice *const device) {
    for (uint8_t lines = 0; lines < 4; lines++) {
        if (!device->lineReady) {
            LabanDeviceCollectInput(device);
            if (!device->lineReady) {
                break;
            }
        }
        LabanCommandReader *const reader = &device->input.command;
        const LabanCommand command = LabanCommandParse(reader->text, reader->length);
        Execute(device, &command);
        LabanCommandReaderClear(reader);
        device->lineReady = false;
    }
}
