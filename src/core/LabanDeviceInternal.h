/**
 * @file LabanDeviceInternal.h
 * @brief What the firmware's two source files share (LabanDevice.c: boot, sampling,
 *        output; LabanDeviceInput.c: commands and the calibration upload). Not public.
 */
#ifndef LABAN_DEVICE_INTERNAL_H
#define LABAN_DEVICE_INTERNAL_H

#include "LabanConfig.h"
#include "LabanDevice.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A whole line (LabanLinePrint on the device's line). */
#define LABAN_DEVICE_PRINT(device, type, ...) LabanLinePrint(&(device)->line, (type), __VA_ARGS__)

/** A whole line of fixed text (LabanLinePrintText on the device's line: no directives). */
#define LABAN_DEVICE_SAY(device, type, textFlash) LabanLinePrintText(&(device)->line, (type), (textFlash))

/** A whole line whose format takes up to three `unsigned` (%u, %X; those it does not
 *  take are ignored): the arguments in registers, the argument list built once here. */
void LabanDevicePrintUnsigned(LabanDevice *device, LabanLineType type, const char *formatFlash, unsigned first,
                              unsigned second, unsigned third);

/** A whole line whose format takes a flash text (%S) and then, if it says so, an
 *  `unsigned` (%u): in registers, as LabanDevicePrintUnsigned. */
void LabanDevicePrintText(LabanDevice *device, LabanLineType type, const char *formatFlash, const char *textFlash,
                          unsigned number);

/** A whole line whose format takes one number (%.Nf): in registers. */
void LabanDevicePrintFloat(LabanDevice *device, LabanLineType type, const char *formatFlash, float value);

/** The port's clock, µs. */
uint32_t LabanDeviceNow(const LabanDevice *device);

/** Fusion rate from the MPU6050 settings, Hz. */
float LabanDeviceSampleRate(const LabanDevice *device);

/** Lines per second the output divider gives, Hz (0: none). */
float LabanDeviceOutputRate(const LabanDevice *device);


/** The estimator takes the calibration's declination (state kept). */
void LabanDeviceUpdateDeclination(LabanDevice *device);

/** Finds the shapes of the calibration's matrices after it changed (LabanCalibrationShape). */
void LabanDeviceFindShapes(LabanDevice *device);
/** Recomputes the count scales, dt and the output divider (for settings.outputRate)
 *  after a settings change. */
void LabanDeviceComputeScales(LabanDevice *device);

/** The CAP line. */
void LabanDeviceCapabilityLine(LabanDevice *device);

/** The CAL line: the calibration in use in the upload's own form. */
void LabanDeviceCalibrationLine(LabanDevice *device);

/** An ERR (or WARN) line for a failed bus transfer: a timeout is a stuck bus. */
void LabanDeviceBusMessage(LabanDevice *device, LabanLineType type);

/** Serves the serial input (commands, the calibration upload) and the EEPROM writer. */
void LabanDeviceServeInput(LabanDevice *device);

/** Serves the EEPROM writer (LabanDeviceServeSave), then takes what the serial port has
 *  received into the command reader (a `$LBCAL` line into its parser) without carrying
 *  out a command: between samples, so that the 64-byte receive buffer never overflows
 *  while a poll is busy. A complete command line stops it (lineReady) until
 *  LabanDeviceServeInput carries it out. (The writer's one caller: it is inlined.) */
void LabanDeviceCollectInput(LabanDevice *device);

/** The EEPROM writer alone: at most one byte, when the EEPROM is ready (between samples
 *  too: a byte takes 3.4 ms, longer than a busy poll leaves between polls). */
void LabanDeviceServeSave(LabanDevice *device);

#ifdef __cplusplus
}
#endif

#endif
