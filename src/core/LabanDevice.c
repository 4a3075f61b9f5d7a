/**
 * @file LabanDevice.c
 * @brief The firmware: boot, sampling, output (see LabanDevice.h; the protocol:
 *        docs/protocol.md). Commands and the calibration upload: LabanDeviceInput.c.
 *
 * Text is in flash (LABAN_TEXT): on the Uno, RAM is 2 KB and every constant string
 * elsewhere would be copied into it. Messages hold no commas after their code (the
 * field separator).
 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "LabanDeviceInternal.h"
#include "LabanText.h"
#include "LabanMath.h"
#include "LabanQuaternion.h"
#include "LabanRegister.h"
#include "LabanVersion.h"

#define MICROS_PER_SECOND 1000000UL
/** Without an MPU6050 the boot is tried again this often, µs. */
#define RETRY_MICROS 2000000UL
/** FIFO packets read per poll at most (two per transfer: the Wire buffer holds 32 bytes). */
#define PACKETS_PER_POLL 4
/** A RAW line starts only with this much room to send, an attitude, plotter or MotionCal
 *  line (42 to 46 characters) with SHORT_LINE_ROOM: the rest of it then waits for the
 *  port, 2 ms at most at 115200 baud, which happens only after a STAT line or a
 *  command's answer (a stream alone leaves the 64-byte buffer empty between lines). */
#define LINE_ROOM 40
#define SHORT_LINE_ROOM 24
/** How late a STAT line goes at the latest (µs after it was due; ServeStat). */
#define STAT_LATEST_MICROS 250000UL
/** The magnetometer's periods, µs, and how early it is asked before its next reading. */
#define HMC_PERIOD_MICROS 13333UL
#define QMC_PERIOD_MICROS 10000UL
#define MAG_EARLY_MICROS 1500UL
/** ATT flag: the gyroscope bias is still uncertain by more than this, °/s. */
#define BIAS_SETTLED_DPS 0.1f

static const LabanFilterSettings filterDefaults LABAN_FLASH = LABAN_FILTER_DEFAULTS;

/* In flash, as the filter's: the drivers' LabanMpu6050DefaultSettings and the others are
 * constants the AVR copies into SRAM (18 bytes) when they are used. */
static const LabanDeviceSettings deviceDefaults LABAN_FLASH = {
    .imu = LABAN_MPU6050_DEFAULTS,
    .hmc = LABAN_HMC5883L_DEFAULTS,
    .qmc = LABAN_QMC5883L_DEFAULTS,
    .magAxes = LABAN_AXIS_MAP_IDENTITY,
    .mode = LABAN_MODE_ATTITUDE,
    .outputRate = 100,
    .baud = LABAN_DEVICE_DEFAULT_BAUD,
    .eepromBase = 0,
};

/** Copies `size` bytes of a LABAN_FLASH table. */
static void FlashCopy(void *const destination, const void *const source, const size_t size) {
#if defined(__AVR__)
    memcpy_P(destination, source, size);
#else
    memcpy(destination, source, size);
#endif
}

/* --- small helpers --------------------------------------------------------------- */

LABAN_NOINLINE uint32_t LabanDeviceNow(const LabanDevice *const device) {
    return device->io->micros(device->io->context);
}

/** A failed transfer while running, counted for the STAT line. */
LABAN_NOINLINE static void BusError(LabanDevice *const device) {
    device->counters.busErrors++;
}

/** Waits `milliseconds` (boot only). Out of line: the call through the port's function
 *  pointer is 24 bytes of AVR code at each place. */
LABAN_NOINLINE static void Wait(const LabanDevice *const device, const uint16_t milliseconds) {
    device->io->delay(device->io->context, milliseconds);
}

/** *counter += amount. Out of line: on the AVR a 32-bit field at a constant address
 *  takes 40 bytes to update in place, a call 10. */
LABAN_NOINLINE static void Add32(uint32_t *const counter, const uint32_t amount) {
    *counter += amount;
}

/** Whether `now` has reached `due` (wrap-around safe for spans under 35 minutes). */
static bool Reached(const uint32_t now, const uint32_t due) {
    return (int32_t)(now - due) >= 0;
}

float LabanDeviceSampleRate(const LabanDevice *const device) {
    return LabanMpu6050SampleRate(device->settings.imu.dlpf, device->settings.imu.sampleRateDivider);
}

LABAN_NOINLINE float LabanDeviceOutputRate(const LabanDevice *const device) {
    return device->outDivider == 0 ? 0.0f : LabanDeviceSampleRate(device) / (float)device->outDivider;
}

void LabanDeviceComputeScales(LabanDevice *const device) {
    device->accelScale = LabanMpu6050AccelScale(device->settings.imu.accelRange);
    device->gyroScale = LabanMpu6050GyroScale(device->settings.imu.gyroRange);
    device->magScale = LabanSensorsMagnetometerScale(&device->setup, &device->settings.hmc, &device->settings.qmc);
    const float rate = LabanDeviceSampleRate(device);
    device->dt = 1.0f / rate;
    /* lines every outDivider samples for outputRate lines per second (0: none) */
    const uint16_t out = device->settings.outputRate;
    const float samples = out == 0 ? 0.0f : rate / (float)out;
    device->outDivider = out == 0 ? 0 : samples < 1.5f ? 1 : samples > 255.0f ? 255 : (uint8_t)(samples + 0.5f);
}

void LabanDeviceFindShapes(LabanDevice *const device) {
    device->gyroShape = LabanCalibrationShape(&device->calibration.gyroscope);
    device->accelShape = LabanCalibrationShape(&device->calibration.accelerometer);
}

LABAN_NOINLINE void LabanDevicePrintUnsigned(LabanDevice *const device, const LabanLineType type,
                                            const char *const formatFlash, const unsigned first, const unsigned second,
                                            const unsigned third) {
    LABAN_DEVICE_PRINT(device, type, formatFlash, first, second, third);
}

LABAN_NOINLINE void LabanDevicePrintText(LabanDevice *const device, const LabanLineType type,
                                        const char *const formatFlash, const char *const textFlash,
                                        const unsigned number) {
    LABAN_DEVICE_PRINT(device, type, formatFlash, textFlash, number);
}

LABAN_NOINLINE void LabanDevicePrintFloat(LabanDevice *const device, const LabanLineType type,
                                         const char *const formatFlash, const float value) {
    LABAN_DEVICE_PRINT(device, type, formatFlash, (double)value);
}

/* --- estimator -------------------------------------------------------------------- */

/** The estimator's settings: the defaults (from flash) with the calibration's declination. */
LABAN_NOINLINE static void FilterSettings(const LabanDevice *const device, LabanFilterSettings *const settings) {
    FlashCopy(settings, &filterDefaults, sizeof *settings);
    settings->declination = device->calibration.declinationDeg;
}

static void StartFilter(LabanDevice *const device) {
    LabanFilterSettings settings;
    FilterSettings(device, &settings);
    LabanFilterInitialise(&device->filter, &settings);
}

void LabanDeviceUpdateDeclination(LabanDevice *const device) {
    LabanFilterSettings settings;
    FilterSettings(device, &settings);
    LabanFilterSetSettings(&device->filter, &settings);
}

/* --- the capability and calibration lines ------------------------------------------- */

void LabanDeviceCapabilityLine(LabanDevice *const device) {
    const LabanDeviceSettings *const settings = &device->settings;
    const LabanSensorSetup *const setup = &device->setup;
    const LabanMagChip chip = setup->magChip;
    LabanLine *const line = &device->line;
    LabanLineBegin(line, LABAN_LINE_CAP);
    LabanLinePutFlash(line, LABAN_TEXT(",fw=" LABAN_VERSION ",imu="));
    if (device->imuReady) {
        LabanLinePutFlash(line, LABAN_TEXT(LABAN_PHRASE_MPU6050 "@"));
        LabanLinePutHex(line, setup->imuAddress);
    } else {
        LabanLinePutFlash(line, LABAN_TEXT(LABAN_PHRASE_NONE)); /* not found (yet: the boot is tried again) */
    }
    LabanLinePutFlash(line, LABAN_TEXT(",mag="));
    LabanLinePutFlash(line, LabanTextListItem(LABAN_TEXT(LABAN_PHRASE_NONE "\0" LABAN_PHRASE_HMC5883L
                                                         "\0" LABAN_PHRASE_HMC5883L "-nordy\0QMC5883L"),
                                              (uint8_t)chip));
    if (chip != LABAN_MAG_NONE) {
        LabanLinePutFlash(line, LABAN_TEXT("@"));
        LabanLinePutHex(line, setup->magAddress);
        if (setup->magBypass) {
            LabanLinePutFlash(line, LABAN_TEXT("-bypass"));
        }
    }
    LabanLinePutFlash(line, LABAN_TEXT(",magaxes="));
    for (uint8_t axis = 0; axis < 3; axis++) {
        const int8_t value = settings->magAxes.axis[axis]; /* ±1..3: ±x..z */
        LabanLinePutFlash(line, LabanTextListItem(LABAN_TEXT("-z\0-y\0-x\0\0+x\0+y\0+z"), (uint8_t)(value + 3)));
    }
    LabanLineAppend(line, LABAN_TEXT(",acc=%ug,gyr=%udps,dlpf=%u,rate="), 2u << (unsigned)settings->imu.accelRange,
                    250u << (unsigned)settings->imu.gyroRange, (unsigned)settings->imu.dlpf);
    LabanLinePutFixed(line, LabanDeviceSampleRate(device), 1);
    LabanLinePutFlash(line, LABAN_TEXT(",out="));
    LabanLinePutFixed(line, LabanDeviceOutputRate(device), 1);
    LabanLineAppend(line, LABAN_TEXT(",magrate=%u,mode=%S,est=laban,cal=%S,calflags=%u,decl="),
                    chip == LABAN_MAG_NONE ? 0u : chip == LABAN_MAG_QMC5883L ? 100u : 75u,
                    LabanCommandModeName(device->mode),
                    device->calibration.flags != 0 ? LABAN_TEXT(LABAN_PHRASE_EEPROM) : LABAN_TEXT("defaults"),
                    (unsigned)device->calibration.flags);
    LabanLinePutFixed(line, device->calibration.declinationDeg, 2);
    LabanLinePutFlash(line, LABAN_TEXT("," LABAN_PHRASE_FIELD "="));
    LabanLinePutFixed(line, device->calibration.fieldUt, 1);
    LabanLinePutFlash(line, LABAN_TEXT(",baud="));
    LabanLinePutUnsigned(line, settings->baud);
    LabanLineEnd(line);
}

void LabanDeviceCalibrationLine(LabanDevice *const device) {
    const LabanCalibrationSet *const set = &device->calibration;
    const uint16_t fingerprint = LabanCalStoreFingerprint(set);
    LabanLine *const line = &device->line;
    LabanLineBegin(line, LABAN_LINE_CAL);
    LabanLinePutFlash(line, LABAN_TEXT(",2,")); /* the upload line's version 2 */
    LabanLinePutUnsigned(line, set->flags);
    for (uint8_t index = 0; index < LABAN_CALIBRATION_NUMBERS; index++) {
        LabanLineField(line);
        LabanLinePutFixed(line, LabanCalibrationSetGetNumber(set, index), 6);
    }
    /* Six decimals to read; the fingerprint to check the bits (LabanCalStoreFingerprint). */
    LabanLinePutFlash(line, LABAN_TEXT(",crc="));
    LabanLinePutHex(line, (uint8_t)(fingerprint >> 8));
    LabanLinePutHex(line, (uint8_t)fingerprint);
    LabanLineEnd(line);
}

/* --- boot ------------------------------------------------------------------------- */

void LabanDeviceBusMessage(LabanDevice *const device, const LabanLineType type) {
    LABAN_DEVICE_SAY(device, type,
                     device->setup.lastResult == LABAN_I2C_TIMEOUT
                         ? LABAN_TEXT("bus,I2C bus stuck (timeout): SDA" LABAN_PHRASE_OR "SCL held low; "
                                      LABAN_PHRASE_CHECK " for shorts" LABAN_PHRASE_AND "pull-ups; power-cycle")
                         : LABAN_TEXT("bus,I2C transfer failed: " LABAN_PHRASE_CHECK " wires" LABAN_PHRASE_AND
                                      "pull-ups"));
}

/** `badid,chip at 0x<address> has WHO_AM_I=0x<id>: <what then>`: the chip at the IMU's address. */
LABAN_NOINLINE static void ImuBadId(LabanDevice *const device, const LabanLineType type, const char *const thenFlash) {
    LABAN_DEVICE_PRINT(device, type, LABAN_TEXT("badid,chip" LABAN_PHRASE_AT_0X "%X has WHO_AM_I=0x%X: %S"),
                       (unsigned)device->setup.imuAddress, (unsigned)device->setup.whoAmI, thenFlash);
}

static void ImuFailed(LabanDevice *const device, const LabanSensorsStatus status) {
    const LabanSensorSetup *const setup = &device->setup;
    if (status == LABAN_SENSORS_MISSING) {
        LABAN_DEVICE_SAY(device, LABAN_LINE_ERR,
                         LABAN_TEXT("nompu," LABAN_PHRASE_MPU6050 " " LABAN_PHRASE_NOT "answering" LABAN_PHRASE_AT_0X
                                    "68" LABAN_PHRASE_OR "0x69: " LABAN_PHRASE_CHECK " SDA=A4 SCL=A5 VCC GND"
                                    LABAN_PHRASE_AND "AD0 low" LABAN_PHRASE_RETRY));
    } else if (status == LABAN_SENSORS_UNSUPPORTED) {
        ImuBadId(device, LABAN_LINE_ERR,
                 LABAN_TEXT(LABAN_PHRASE_NOT "an " LABAN_PHRASE_MPU6050 " (fit a GY-521)" LABAN_PHRASE_RETRY));
    } else if (status == LABAN_SENSORS_VERIFY) {
        LabanDevicePrintUnsigned(device, LABAN_LINE_ERR,
                                 LABAN_TEXT("verify," LABAN_PHRASE_MPU6050 LABAN_PHRASE_REGISTER " 0x%X reads 0x%X "
                                            "(written 0x%X): " LABAN_PHRASE_CHECK " wiring" LABAN_PHRASE_AND "power"
                                            LABAN_PHRASE_RETRY),
                                 (unsigned)setup->verifyRegister, (unsigned)setup->verifyRead,
                                 (unsigned)setup->verifyWritten);
    } else {
        LabanDeviceBusMessage(device, LABAN_LINE_ERR);
    }
}

/** Finds and sets up the magnetometer, and checks its data-ready bit works. */
static void StartMagnetometer(LabanDevice *const device) {
    const LabanDeviceIo *const io = device->io;
    LabanSensorSetup *const setup = &device->setup;
    LabanSensorsStatus status = LabanSensorsFindMagnetometer(&io->i2c, setup);
    if (status == LABAN_SENSORS_OK) {
        status = LabanSensorsConfigureMagnetometer(&io->i2c, setup, &device->settings.hmc, &device->settings.qmc);
    }
    if (status == LABAN_SENSORS_OK && setup->magChip == LABAN_MAG_HMC5883L) {
        /* Continuous at 75 Hz: a reading within three periods, or its RDY bit is broken.
         * RDY is also low for the 250 us before each new reading: a second look 1 ms
         * later, so that a status read in that window does not condemn a good part. */
        bool fresh = false;
        for (uint8_t wait = 50; wait != 0 && status == LABAN_SENSORS_OK && !fresh; wait = wait == 50 ? 1 : 0) {
            Wait(device, wait);
            status = LabanSensorsReadMagnetometer(&io->i2c, setup, device->magCounts, &fresh, &device->magValid);
        }
        if (status == LABAN_SENSORS_OK && !fresh) {
            setup->magChip = LABAN_MAG_HMC5883L_NO_RDY;
            LABAN_DEVICE_SAY(device, LABAN_LINE_WARN,
                             LABAN_TEXT("mag," LABAN_PHRASE_HMC5883L " look-alike" LABAN_PHRASE_AT_0X
                                        "1E (DA5883?) without data-ready: read on a 75 Hz timer"));
        }
    }
    if (status == LABAN_SENSORS_OK) {
        return;
    }
    if (setup->lookAlike == LABAN_LOOKALIKE_QMC5883P) {
        LABAN_DEVICE_SAY(device, LABAN_LINE_WARN,
                         LABAN_TEXT("mag,QMC5883P" LABAN_PHRASE_AT_0X "2C (other" LABAN_PHRASE_REGISTER
                                    "s) " LABAN_PHRASE_NOT "supported" LABAN_PHRASE_ROLL_PITCH));
    } else if (setup->lookAlike == LABAN_LOOKALIKE_UNKNOWN_1E) {
        LabanDevicePrintUnsigned(device, LABAN_LINE_WARN,
                                 LABAN_TEXT("badid,chip" LABAN_PHRASE_AT_0X "1E has ID 0x%X%X%X ("
                                            LABAN_PHRASE_NOT "an " LABAN_PHRASE_HMC5883L "'s H43)"
                                            LABAN_PHRASE_ROLL_PITCH),
                                 (unsigned)setup->magId[0], (unsigned)setup->magId[1], (unsigned)setup->magId[2]);
    } else if (status == LABAN_SENSORS_MISSING) {
        LABAN_DEVICE_SAY(device, LABAN_LINE_WARN,
                         LABAN_TEXT("nomag,no magnetometer" LABAN_PHRASE_AT_0X "1E" LABAN_PHRASE_OR
                                    "0x0D nor behind a GY-87's "
                                    LABAN_PHRASE_MPU6050 LABAN_PHRASE_ROLL_PITCH "; " LABAN_PHRASE_CHECK " its SDA SCL"
                                    LABAN_PHRASE_AND "VCC"));
    } else {
        LabanDeviceBusMessage(device, LABAN_LINE_WARN);
    }
    setup->magChip = LABAN_MAG_NONE;
}

/** Finds and sets up the sensors; false (and an ERR line) without a usable MPU6050. */
static bool StartSensors(LabanDevice *const device) {
    const LabanDeviceIo *const io = device->io;
    LabanSensorSetup *const setup = &device->setup;
    LabanSensorsClear(setup);
    LabanSensorsStatus status = LabanSensorsFindImu(&io->i2c, setup);
    if (status == LABAN_SENSORS_OK) {
        Wait(device, 100); /* the MPU6050's reset takes up to 100 ms */
        status = LabanSensorsConfigureImu(&io->i2c, setup, &device->settings.imu);
    }
    if (status != LABAN_SENSORS_OK) {
        ImuFailed(device, status);
        device->due.retryDue = LabanDeviceNow(device) + RETRY_MICROS;
        return false;
    }
    if (LabanMpu6050GetSupport(setup->imuChip) != LABAN_MPU6050_SUPPORT_FULL) {
        ImuBadId(device, LABAN_LINE_WARN,
                 LABAN_TEXT("used as an " LABAN_PHRASE_MPU6050 " (same" LABAN_PHRASE_REGISTER "s)"));
    }
    StartMagnetometer(device);
    LabanDeviceComputeScales(device);
    StartFilter(device);
    LabanSensorsResetFifo(&io->i2c, setup);
    const uint32_t now = LabanDeviceNow(device);
    device->lastDrain = now;
    device->due.magDue = now;
    device->statDue = now + MICROS_PER_SECOND;
    return true;
}

static void LoadCalibration(LabanDevice *const device) {
    LabanCalStoreInitialise(&device->store, &device->io->eeprom, device->settings.eepromBase);
    device->storeStatus = LabanCalStoreLoad(&device->store, &device->calibration).status;
    LabanDeviceFindShapes(device);
    switch (device->storeStatus) {
    case LABAN_CALSTORE_LOADED:
        LABAN_DEVICE_SAY(device, LABAN_LINE_INFO,
                         LABAN_TEXT(LABAN_PHRASE_EEPROM "," LABAN_PHRASE_CALIBRAT "ion loaded"));
        break;
    case LABAN_CALSTORE_EMPTY:
        LABAN_DEVICE_SAY(device, LABAN_LINE_WARN,
                         LABAN_TEXT(LABAN_PHRASE_EEPROM ",no " LABAN_PHRASE_CALIBRAT "ion stored: un"
                                    LABAN_PHRASE_CALIBRAT "ed (laban " LABAN_PHRASE_CALIBRAT "e)"));
        break;
    default:
        LABAN_DEVICE_SAY(device, LABAN_LINE_WARN,
                         LABAN_TEXT(LABAN_PHRASE_EEPROM ",stored " LABAN_PHRASE_CALIBRAT "ion damaged" LABAN_PHRASE_OR
                                    "old: un" LABAN_PHRASE_CALIBRAT "ed; upload it again"));
        break;
    }
}

void LabanDeviceDefaults(LabanDeviceSettings *const settings) {
    FlashCopy(settings, &deviceDefaults, sizeof *settings);
}

void LabanDeviceBegin(LabanDevice *const device, const LabanDeviceIo *const io,
                      const LabanDeviceSettings *const settings, const LabanResetCause cause) {
    /* The settings first (they may be the device's own), then everything else cleared. */
    if (settings == NULL) {
        LabanDeviceDefaults(&device->settings);
    } else if (settings != &device->settings) {
        device->settings = *settings;
    }
    const size_t before = offsetof(LabanDevice, settings);
    const size_t after = before + sizeof device->settings;
    memset(device, 0, before);
    memset((uint8_t *)device + after, 0, sizeof *device - after);
    device->io = io;
    device->mode = device->settings.mode;
    LabanLineInitialise(&device->line, io->write, io->context);
    LabanCommandReaderClear(&device->input.command);
    LabanDevicePrintText(device, LABAN_LINE_HELLO, LABAN_TEXT("Laban," LABAN_VERSION ",%S"),
                         LabanTextListItem(LABAN_TEXT("unknown\0power\0external\0watchdog\0brownout"), (uint8_t)cause),
                         0);
    LoadCalibration(device);
    device->imuReady = StartSensors(device);
    LabanDeviceCapabilityLine(device);
}

/* --- sampling --------------------------------------------------------------------- */

/** The last magnetometer reading in the body frame, µT, uncalibrated, into field[3]
 *  (by pointer: a LabanVector3 returned costs its copy on the AVR). Out of line: the
 *  MotionCal line and the calibration share it (10 B less). */
LABAN_NOINLINE static void FieldInBody(const LabanDevice *const device, float *const field) {
    LabanAxisMapScaleCounts(&device->settings.magAxes, device->magCounts, device->magScale, field);
}

/** Whether the transmit buffer has `room` for a streamed line to start now; counts it late otherwise. */
LABAN_NOINLINE static bool StreamRoom(LabanDevice *const device, const uint8_t room) {
    if (device->io->writable(device->io->context) >= room) {
        return true;
    }
    device->counters.late++;
    return false;
}

/** A streamed line begun: `$LB<type>,<seq>,<sample>`, or nothing for a plain line. */
LABAN_NOINLINE static void BeginSampleLine(LabanDevice *const device, const LabanLineType type) {
    LabanLine *const line = &device->line;
    LabanLineBegin(line, type);
    if (type != LABAN_LINE_PLAIN) {
        LabanLineField(line);
        LabanLinePutUnsigned(line, device->sample);
    }
}

LABAN_NOINLINE static void RawLine(LabanDevice *const device, const uint8_t *const packet, const bool withField) {
    /* One field at a time, not one LabanLineAppend of ten numbers: raw mode's stack is the
     * deepest of the loop and on the Uno it ran into the statics (Wire's vtable). */
    LabanLine *const line = &device->line;
    BeginSampleLine(device, LABAN_LINE_RAW);
    for (uint8_t index = 0; index < 10; index++) {
        LabanLineField(line);
        if (index < 7) {
            /* the packet's seven counts in the line's order: accelerometer, temperature, gyroscope */
            LabanLinePutInteger(line, LabanRegisterBigEndianInt16(&packet[2u * index]));
        } else if (withField) {
            LabanLinePutInteger(line, device->magCounts[index - 7]);
        }
    }
    LabanLineEnd(line);
}

LABAN_NOINLINE static void AttitudeLine(LabanDevice *const device) {
    const LabanEuler euler = LabanQuaternionToEuler(LabanFilterGetQuaternion(&device->filter));
    const float angles[3] = {euler.roll, euler.pitch, euler.heading};
    const bool hasMag = device->setup.magChip != LABAN_MAG_NONE;
    /* The plotter's `roll:R,pitch:P[,heading:H]`, or `$LBATT,seq,sample,R,P,[H],flags`:
     * one piece at a time, no argument list. */
    const bool plot = device->mode == LABAN_MODE_PLOT;
    LabanLine *const line = &device->line;
    BeginSampleLine(device, plot ? LABAN_LINE_PLAIN : LABAN_LINE_ATT);
    for (uint8_t index = 0; index < 3; index++) {
        const bool shown = index < 2 || hasMag;
        if (plot) {
            if (!shown) {
                break;
            }
            LabanLinePutFlash(line, LabanTextListItem(LABAN_TEXT("roll:\0,pitch:\0,heading:"), index));
        } else {
            LabanLineField(line);
        }
        if (shown) {
            LabanLinePutFixed(line, angles[index], 2);
        }
    }
    if (!plot) {
        LabanLineField(line);
        LabanLinePutUnsigned(line, LabanFilterGetStatus(&device->filter, BIAS_SETTLED_DPS));
    }
    LabanLineEnd(line);
}

/** PJRC MotionCal's `Raw:` line: 8192 per g, 16 per °/s, 10 per µT, uncalibrated, body frame. */
LABAN_NOINLINE static void MotionCalLine(LabanDevice *const device, const uint8_t *const packet) {
    const LabanMpu6050Raw raw = LabanMpu6050ParseBurst(packet);
    float values[9];
    LabanAxisMapScaleCounts(NULL, raw.accel, 8192.0f / LABAN_STANDARD_GRAVITY * device->accelScale, &values[0]);
    LabanAxisMapScaleCounts(NULL, raw.gyro, 16.0f / LABAN_RADIANS_PER_DEGREE * device->gyroScale, &values[3]);
    FieldInBody(device, &values[6]); /* zero without a magnetometer (scale 0) */
    LabanLine *const line = &device->line;
    LabanLineBegin(line, LABAN_LINE_PLAIN);
    LabanLinePutFlash(line, LABAN_TEXT("Raw:"));
    for (uint8_t index = 0; index < 9; index++) {
        if (index > 0) {
            LabanLineField(line);
        }
        LabanLinePutFixed(line, index < 6 ? values[index] : values[index] * 10.0f, 0);
    }
    LabanLineEnd(line);
}

/** A FIFO packet's gyroscope and accelerometer, and the magnetometer's reading when a
 *  new one is waiting, calibrated in the body frame into readings[3] (the field NaN
 *  without one); whether a new reading was waiting. Out of line, so that the packet's
 *  counts are off the stack under the estimator's deep frames. */
LABAN_NOINLINE static bool CalibratedReadings(LabanDevice *const device, const uint8_t *const packet,
                                              LabanVector3 *const readings) {
    const LabanCalibrationSet *const calibration = &device->calibration;
    const LabanMpu6050Raw raw = LabanMpu6050ParseBurst(packet);
    LabanAxisMapScaleCounts(NULL, raw.gyro, device->gyroScale, &readings[0].x);
    LabanCalibrationApplyShape(&calibration->gyroscope, device->gyroShape, &readings[0].x, &readings[0].x);
    LabanAxisMapScaleCounts(NULL, raw.accel, device->accelScale, &readings[1].x);
    LabanCalibrationApplyShape(&calibration->accelerometer, device->accelShape, &readings[1].x, &readings[1].x);
    const bool withField = device->magFresh;
    if (withField && device->magValid) {
        FieldInBody(device, &readings[2].x);
        LabanCalibrationApplyShape(&calibration->magnetometer, LABAN_CALIBRATION_SHAPE_FULL, &readings[2].x,
                                   &readings[2].x);
        device->counters.magUsed++;
    } else {
        readings[2].x = readings[2].y = readings[2].z = NAN;
    }
    device->magFresh = false;
    return withField;
}

/** The mode's lines after a sample: RAW, and every outDivider samples ATT, plotter or
 *  MotionCal, each only if the transmit buffer has room (late otherwise). */
static void SampleOutput(LabanDevice *const device, const uint8_t *const packet, const bool withField) {
    const LabanMode mode = device->mode;
    const bool rawSent = mode == LABAN_MODE_RAW && StreamRoom(device, LINE_ROOM);
    if (rawSent) {
        RawLine(device, packet, withField);
    }
    if (mode == LABAN_MODE_QUIET || device->outDivider == 0 || ++device->outCount < device->outDivider) {
        return;
    }
    device->outCount = 0;
    /* The RAW line has just filled the transmit buffer: its ATT line goes with it. */
    if (!rawSent && !StreamRoom(device, SHORT_LINE_ROOM)) {
        return;
    }
    if (mode == LABAN_MODE_MOTIONCAL) {
        MotionCalLine(device, packet);
    } else {
        AttitudeLine(device);
    }
}

/** One FIFO packet: decode, calibrate, fuse, and the mode's output. */
LABAN_NOINLINE static void ProcessSample(LabanDevice *const device, const uint8_t *const packet) {
    LabanVector3 readings[3];
    const bool withField = CalibratedReadings(device, packet, readings);
    LabanFilterUpdate(&device->filter, &readings[0], &readings[1], &readings[2], device->dt);
    Add32(&device->sample, 1);
    SampleOutput(device, packet, withField);
}

static void ServeMagnetometer(LabanDevice *const device, const uint32_t now) {
    const LabanMagChip chip = device->setup.magChip;
    if (chip == LABAN_MAG_NONE || device->magFresh || !Reached(now, device->due.magDue)) {
        return;
    }
    bool fresh = false;
    int16_t last[3];
    memcpy(last, device->magCounts, sizeof last);
    if (LabanSensorsReadMagnetometer(&device->io->i2c, &device->setup, device->magCounts, &fresh,
                                     &device->magValid) != LABAN_SENSORS_OK) {
        BusError(device);
        return;
    }
    /* The HMC5883L's RDY stays set after its data are read, until the next measurement
     * enters: asked early, it gives the last reading again. */
    if (!fresh || (chip == LABAN_MAG_HMC5883L && memcmp(last, device->magCounts, sizeof last) == 0)) {
        return; /* asked early: again at the next poll */
    }
    device->magFresh = true;
    const uint32_t period = chip == LABAN_MAG_QMC5883L ? QMC_PERIOD_MICROS : HMC_PERIOD_MICROS;
    device->due.magDue = now + (chip == LABAN_MAG_HMC5883L_NO_RDY ? period : period - MAG_EARLY_MICROS);
}

static void FifoOverflowed(LabanDevice *const device, const uint32_t now) {
    /* What the FIFO held and what came while it was full are lost: estimated from the
     * time since it was last read, on the sample clock. */
    const float elapsed = (float)(now - device->lastDrain) * 1e-6f;
    const uint32_t lost = (uint32_t)(elapsed / device->dt + 0.5f);
    device->counters.fifoOverflows++;
    Add32(&device->counters.lost, lost);
    Add32(&device->sample, lost);
    if (LabanSensorsResetFifo(&device->io->i2c, &device->setup) != LABAN_SENSORS_OK) {
        BusError(device);
    }
    device->lastDrain = now;
    LABAN_DEVICE_PRINT(device, LABAN_LINE_WARN,
                       LABAN_TEXT("fifo," LABAN_PHRASE_MPU6050
                                  " FIFO overflowed (loop too slow): about %U samples lost"),
                       lost);
}

/** The STAT line (attitude and raw modes) and the start of the next second's counts. */
static void StatLine(LabanDevice *const device) {
    const LabanDeviceCounters *const counters = &device->counters;
    const uint32_t load = device->busy / (MICROS_PER_SECOND / 100u);
    if (device->mode == LABAN_MODE_ATTITUDE || device->mode == LABAN_MODE_RAW) {
        LABAN_DEVICE_PRINT(device, LABAN_LINE_STAT, LABAN_TEXT("fifo=%u,lost=%U,late=%u,bus=%u,mag=%u,load=%u"),
                           counters->fifoOverflows, counters->lost, counters->late, counters->busErrors,
                           (unsigned)counters->magUsed, (unsigned)(load > 100u ? 100u : load));
    }
    device->counters.magUsed = 0;
    device->busy = 0;
    device->statPending = false;
}

/** What a poll's ServeFifo did. */
typedef enum { FIFO_IDLE = 0, FIFO_WORKED, FIFO_HALFWAY } FifoWork;

/** Reads and fuses what the FIFO holds (at most PACKETS_PER_POLL): whether there was
 *  work, and whether it ended on the sample halfway between two streamed lines. */
static FifoWork ServeFifo(LabanDevice *const device, const uint32_t now) {
    uint16_t count = 0;
    bool overflow = false;
    if (LabanSensorsFifoCount(&device->io->i2c, &device->setup, &count, &overflow) != LABAN_SENSORS_OK) {
        BusError(device);
        return FIFO_IDLE;
    }
    if (overflow) {
        FifoOverflowed(device, now);
        return FIFO_WORKED;
    }
    uint16_t packets = count / LABAN_SENSORS_PACKET_LENGTH;
    if (packets == 0) {
        return FIFO_IDLE;
    }
    const bool onTime = packets == 1; /* the loop keeps up: a sample per poll */
    if (packets > PACKETS_PER_POLL) {
        packets = PACKETS_PER_POLL;
    }
    device->lastDrain = now;
    while (packets > 0) {
        const uint8_t batch = packets >= 2 ? 2 : 1;
        uint8_t data[2 * LABAN_SENSORS_PACKET_LENGTH];
        if (LabanSensorsReadFifo(&device->io->i2c, &device->setup, data, batch) != LABAN_SENSORS_OK) {
            BusError(device);
            return FIFO_WORKED;
        }
        for (uint8_t index = 0; index < batch; index++) {
            ProcessSample(device, &data[index * LABAN_SENSORS_PACKET_LENGTH]);
            LabanDeviceCollectInput(device); /* an EEPROM byte, and the input: the 64-byte
                                                receive buffer fills in 5.6 ms at 115200
                                                baud, about one sample's work */
        }
        packets -= batch;
    }
    /* A STAT line waiting (ServeStat) goes after the sample halfway between two lines,
     * when the loop keeps up: behind, the next line's sample is already waiting. */
    return device->statPending && onTime && device->outCount == device->outDivider / 2u ? FIFO_HALFWAY
                                                                                         : FIFO_WORKED;
}

/** Whether a STAT line waits for the sample halfway between two streamed lines
 *  (ServeFifo says when it has fused it, ServeStat writes the line then); with a line
 *  every sample, or none, it goes when due. */
static bool StatWaits(const LabanDevice *const device) {
    return (device->mode == LABAN_MODE_ATTITUDE || device->mode == LABAN_MODE_RAW) && device->outDivider >= 2;
}

/** Once a second a STAT line: when due, or (StatWaits) after the sample halfway between
 *  two streamed lines, or a quarter of a second after it was due at the latest. Written
 *  as soon as it was due, a line of 60 characters could come just before an ATT line
 *  and leave it no room in the 64-byte transmit buffer (a late line each second at
 *  250 Hz); halfway, what is left of it when the next line is due leaves it room. */
static void ServeStat(LabanDevice *const device, const uint32_t now, const bool halfway) {
    if (!halfway) { /* halfway: the one waiting goes now (ServeFifo) */
        uint32_t due = device->statDue; /* the next one's (the pending one's a second before) */
        if (!device->statPending) {
            if (!Reached(now, due)) {
                return;
            }
            device->statPending = true;
            due += MICROS_PER_SECOND;
            if (Reached(now, due)) {
                due = now + MICROS_PER_SECOND; /* after a long stall: no catching up */
            }
            device->statDue = due;
        }
        if (StatWaits(device) && !Reached(now, due - (MICROS_PER_SECOND - STAT_LATEST_MICROS))) {
            return;
        }
    }
    StatLine(device); /* its one call, inlined (as this function and FifoOverflowed are:
                         * LabanDevicePoll's frame stays 29 B, its registers one fewer) */
}

LABAN_NOINLINE void LabanDevicePoll(LabanDevice *const device) {
    const uint32_t start = LabanDeviceNow(device);
    LabanDeviceServeInput(device);
    if (!device->imuReady) {
        if (Reached(start, device->due.retryDue)) {
            device->imuReady = StartSensors(device);
            if (device->imuReady) {
                LabanDeviceCapabilityLine(device);
            }
        }
        return;
    }
    ServeMagnetometer(device, start);
    const FifoWork work = ServeFifo(device, start);
    ServeStat(device, start, work == FIFO_HALFWAY);
    if (work != FIFO_IDLE) {
        Add32(&device->busy, LabanDeviceNow(device) - start);
    }
}
