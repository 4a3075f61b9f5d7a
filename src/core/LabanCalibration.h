/**
 * @file LabanCalibration.h
 * @brief Applying a sensor calibration: out = M · (in - offset).
 *
 * One model serves the three sensors, in the body frame:
 *   - gyroscope: offset = bias (rad/s), M = scale and misalignment (usually I);
 *   - accelerometer: offset (m/s²), M = scale and misalignment correction;
 *   - magnetometer: offset = hard iron b (µT), M = soft iron A (symmetric), the
 *     seed's m_c = A (m - b).
 * The fits that find these numbers run on the host (laban calibrate); the board
 * only applies them.
 */
#ifndef LABAN_CALIBRATION_H
#define LABAN_CALIBRATION_H

#include <stddef.h>
#include <stdint.h>

#include "LabanMath.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Calibration of one three-axis sensor. */
typedef struct {
    LabanVector3 offset; /**< subtracted first, in the sensor's unit (rad/s, m/s², µT) */
    LabanMatrix3 matrix; /**< then multiplied, dimensionless (rows) */
} LabanSensorCalibration;

/** Offset 0 and matrix I: leaves readings unchanged. */
extern const LabanSensorCalibration LabanSensorCalibrationIdentity;

/** Parts of a LabanCalibrationSet that were calibrated: its flags, as the `$LBCAL` line
 *  and the EEPROM record carry them (python/laban/calibration/calfile.py, flags()). */
#define LABAN_CALIBRATION_GYROSCOPE_BIAS 0x01u   /**< gyroscope.offset */
#define LABAN_CALIBRATION_ACCELEROMETER 0x02u    /**< accelerometer.offset and .matrix */
#define LABAN_CALIBRATION_MAGNETOMETER 0x04u     /**< magnetometer.offset and .matrix */
#define LABAN_CALIBRATION_DECLINATION 0x08u      /**< declinationDeg */
#define LABAN_CALIBRATION_GYROSCOPE_MATRIX 0x10u /**< gyroscope.matrix */
#define LABAN_CALIBRATION_ALL 0x1Fu

/** The numbers of a set, in the order of the `$LBCAL,2` line (docs/calibration.md):
 *   0..2 gyroscope bias, 3..11 gyroscope matrix (rows), 12..14 accelerometer offset,
 *   15..23 accelerometer matrix (rows), 24..26 hard iron, 27..32 soft iron's upper
 *   triangle (a00 a01 a02 a11 a12 a22), 33 declination, 34 field. */
#define LABAN_CALIBRATION_NUMBERS 35

/**
 * Everything the board keeps of a calibration, body frame. Parts not calibrated hold
 * their neutral values (offset 0, matrix I) and have no flag.
 */
typedef struct {
    LabanSensorCalibration gyroscope;     /**< offset: bias, rad/s; matrix: scale and cross-axis G */
    LabanSensorCalibration accelerometer; /**< offset, m/s²; matrix: scale and misalignment M */
    LabanSensorCalibration magnetometer;  /**< offset: hard iron b, µT; matrix: soft iron A, symmetric */
    float declinationDeg;                 /**< magnetic declination, degrees east of true north, [-180, 180] */
    float fieldUt;                        /**< total field intensity at the place, µT; 0 when unknown */
    uint8_t flags;                        /**< LABAN_CALIBRATION_* bits of the parts calibrated */
} LabanCalibrationSet;

/** The set's floats, one after the other from its start in this order: gyroscope
 *  offset (3) and matrix (9, rows), accelerometer offset and matrix, magnetometer
 *  offset and matrix (the soft iron in full), declination, field. The EEPROM record
 *  stores them so (LabanCalStore.h). */
#define LABAN_CALIBRATION_FLOATS 38

/* Every Laban target lays float members out without padding and little-endian; the
 * EEPROM record and the number access rely on it, and these fail to compile where it
 * is not so. */
#if defined(__BYTE_ORDER__) && defined(__ORDER_LITTLE_ENDIAN__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "LabanCalibrationSet: the EEPROM record (LabanCalStore.h) stores the floats little-endian"
#endif
typedef char LabanCalibrationSetLayoutCheck[(offsetof(LabanCalibrationSet, gyroscope) == 0 &&
                                             offsetof(LabanCalibrationSet, fieldUt) == 37 * sizeof(float) &&
                                             offsetof(LabanCalibrationSet, flags) == 38 * sizeof(float))
                                                ? 1
                                                : -1];

/** Every part neutral (offsets 0, matrices I), declination 0, field 0, flags 0. */
void LabanCalibrationSetDefaults(LabanCalibrationSet *set);

/** Number `index` (0..34, LABAN_CALIBRATION_NUMBERS' order) of a set, in its unit; 0 beyond. */
float LabanCalibrationSetGetNumber(const LabanCalibrationSet *set, uint8_t index);

/** Sets number `index` (0..34); a soft-iron element off the diagonal sets both halves
 *  of the symmetric matrix. Ignored beyond 34. */
void LabanCalibrationSetSetNumber(LabanCalibrationSet *set, uint8_t index, float value);

/** matrix · (reading - offset). */
LabanVector3 LabanCalibrationApply(const LabanSensorCalibration *calibration, LabanVector3 reading);

/**
 * Batch over count×3 rows; `out` may alias `in`. Rows of NaN (a magnetometer row
 * without a new sample) stay NaN.
 */
void LabanCalibrationApplyMany(const LabanSensorCalibration *calibration, const float *in, size_t count,
                               float *out);

/** What LabanCalibrationShape finds a calibration's matrix to be. */
#define LABAN_CALIBRATION_SHAPE_FULL 0u     /**< an element off the diagonal is not 0 */
#define LABAN_CALIBRATION_SHAPE_DIAGONAL 1u /**< zeros off the diagonal */
#define LABAN_CALIBRATION_SHAPE_IDENTITY 2u /**< I: the offset alone (a gyroscope's bias) */

/** The shape of a calibration's matrix (LABAN_CALIBRATION_SHAPE_*), for
 *  LabanCalibrationApplyShape: found once when the calibration changes. */
uint8_t LabanCalibrationShape(const LabanSensorCalibration *calibration);

/** One reading in the calibration's frame, out[3] = matrix · (in[3] - offset) (in the
 *  sensor's unit: rad/s, m/s², µT), for a matrix of the given shape
 *  (LabanCalibrationShape; LABAN_CALIBRATION_SHAPE_FULL for any matrix): the same numbers
 *  as LabanCalibrationApply (but for the sign of a zero), without the products a diagonal
 *  or identity matrix makes by 0 or 1 (on the AVR a product costs about 130 cycles, and a
 *  gyroscope calibrated for its bias alone needs none of the 9). `out` may be `in`. What
 *  the firmware does with each sample's three readings, after LabanAxisMapScaleCounts. */
void LabanCalibrationApplyShape(const LabanSensorCalibration *calibration, uint8_t shape, const float *in,
                                float *out);

#ifdef __cplusplus
}
#endif

#endif
