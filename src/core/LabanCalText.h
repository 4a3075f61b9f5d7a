/**
 * @file LabanCalText.h
 * @brief The `$LBCAL` calibration upload line, parsed one character at a time.
 *
 * The line (docs/calibration.md, "The upload line"; written by
 * python/laban/calibration/calfile.py, Calibration.upload_line):
 *
 *   $LBCAL,2,<flags>,gx,gy,gz,g00..g22,ox,oy,oz,m00..m22,bx,by,bz,a00,a01,a02,a11,a12,a22,decl,field*HH
 *
 * 35 decimal numbers after the flags: gyroscope bias (rad/s) and matrix (rows),
 * accelerometer offset (m/s²) and matrix (rows), hard iron (µT), the soft iron's upper
 * triangle (it is symmetric), declination (degrees east), field (µT); HH the XOR of
 * every character between `$` and `*`, two hexadecimal digits. Version 1, the line of
 * the first calibration files (before the gyroscope matrix), has 26 numbers: the same
 * without g00..g22 (the matrix is then I) and flags of at most 15.
 *
 * A board receives the line (about 400 characters) through a 64-byte buffer, so this
 * parser keeps no copy of it: only the field being read (16 characters at most) and
 * the result. Feed it every character from the `$` on; a caller that has already
 * consumed the `$` may start with the `L` (the `$` is then counted as taken all the
 * same). `\r` is ignored (and counted); `\n` ends the line. Fields are checked as they
 * complete (so a bad one is reported at once, and the sender can stop); the checksum
 * and then the values (ranges, matrices) at the end. After ERROR the parser swallows
 * every further character and stays in ERROR until LabanCalTextBegin (the caller reads
 * on to the line's '\n' and starts again there); after DONE likewise.
 *
 * Fields are numbered from 0: 0 the "LBCAL" tag, 1 the version, 2 the flags, 3..37
 * the 35 numbers (3..28 in version 1), then the checksum (38; 29 in version 1).
 *
 * Values refused at the end (LABAN_CALTEXT_ERROR_RANGE, MATRIX; the field named is
 * the value's, or the matrix's first element's):
 *   - an offset beyond its sensor's largest full scale, which it could not have been
 *     measured with: gyroscope bias 2000 °/s (34.9 rad/s), accelerometer 16 g
 *     (156.9 m/s²), hard iron 8.1 Ga (810 µT, the HMC5883L's widest range);
 *   - declination outside [-180, 180] degrees, field outside [0, 1000] µT;
 *   - a matrix with a diagonal element outside [0.5, 2], an element off the diagonal
 *     beyond ±0.5, or a determinant outside [1/8, 8]. The MPU6050's sensitivities are
 *     within 3 % of nominal and its axes within 2 % of each other, the HMC5883L's gain
 *     within 5 %, and soft iron near a board rarely changes the field by more than a
 *     factor of two in any direction: a factor of 2 per axis (8 in volume) is already
 *     a sensor that cannot give a heading. A matrix beyond that is a unit or axis
 *     mistake; a negative determinant is a mirror (an axis sign, which belongs in the
 *     axis map); a near-zero one would amplify noise without bound.
 */
#ifndef LABAN_CAL_TEXT_H
#define LABAN_CAL_TEXT_H

#include <stdint.h>

#include "LabanConfig.h"
#include "LabanCalibration.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Characters a field may have (the longest number Laban writes has 15). */
#define LABAN_CALTEXT_FIELD_MAX 16

/** What LabanCalTextPush says after each character. */
typedef enum LABAN_ENUM {
    LABAN_CALTEXT_MORE = 0, /**< the line goes on */
    LABAN_CALTEXT_DONE,     /**< the line ended and is right: LabanCalTextGetSet has the result */
    LABAN_CALTEXT_ERROR,    /**< refused: LabanCalTextGetError says why, ..GetErrorField where */
} LabanCalTextStatus;

/** Why a line was refused. */
typedef enum LABAN_ENUM {
    LABAN_CALTEXT_ERROR_NONE = 0,
    LABAN_CALTEXT_ERROR_START,          /**< not "$LBCAL," (an empty line, another command) */
    LABAN_CALTEXT_ERROR_VERSION,        /**< the version is not 1 or 2 */
    LABAN_CALTEXT_ERROR_FLAGS,          /**< the flags are not a decimal number of the version's bits */
    LABAN_CALTEXT_ERROR_NUMBER,         /**< a field is not a decimal number */
    LABAN_CALTEXT_ERROR_NOT_FINITE,     /**< a number is nan, inf, or beyond the float32 range */
    LABAN_CALTEXT_ERROR_FIELD_TOO_LONG, /**< a field of more than LABAN_CALTEXT_FIELD_MAX characters */
    LABAN_CALTEXT_ERROR_TOO_FEW_FIELDS, /**< the '*' or the end of the line came before the last number */
    LABAN_CALTEXT_ERROR_TOO_MANY_FIELDS, /**< a ',' after the last number */
    LABAN_CALTEXT_ERROR_CHARACTER,      /**< a control character, '$' or a byte above 0x7E in the line */
    LABAN_CALTEXT_ERROR_NO_CHECKSUM,    /**< the line does not end in '*' and two hexadecimal digits */
    LABAN_CALTEXT_ERROR_CHECKSUM,       /**< HH is not the XOR of the characters between '$' and '*' */
    LABAN_CALTEXT_ERROR_RANGE,          /**< a value outside its range (see above) */
    LABAN_CALTEXT_ERROR_MATRIX,         /**< a matrix that cannot be a calibration (see above) */
} LabanCalTextError;

/** Parser state and result; plain data (about 180 bytes), all members private. */
typedef struct {
    /* the small members first: the AVR reaches the first 64 bytes of a struct in one
     * instruction */
    uint16_t taken;                       /* characters taken, saturating at 65535 */
    uint8_t phase;                        /* where in the line */
    uint8_t field;                        /* index of the field being read */
    uint8_t length;                       /* characters in text */
    uint8_t sum;                          /* XOR of the characters after '$' so far */
    uint8_t checksum;                     /* the HH received so far */
    uint8_t version;                      /* 0 until field 1 is read */
    uint8_t error;                        /* LabanCalTextError */
    char text[LABAN_CALTEXT_FIELD_MAX];   /* the field being read */
    LabanCalibrationSet set;              /* the numbers so far; the result after DONE */
} LabanCalText;

/** Starts a line: forgets everything, the set to LabanCalibrationSetDefaults. */
void LabanCalTextBegin(LabanCalText *parser);

/** Takes the next character of the line. */
LabanCalTextStatus LabanCalTextPush(LabanCalText *parser, char character);

/** MORE, DONE or ERROR, as the last Push returned (MORE after Begin). */
LabanCalTextStatus LabanCalTextGetStatus(const LabanCalText *parser);

/** Characters taken since Begin, the '$' included (a board acknowledges every 32); it
 *  stops at the '\n' that gave DONE or at the character that gave ERROR, so that after
 *  an error it says where the fault was found. */
uint16_t LabanCalTextGetTaken(const LabanCalText *parser);

/** Why the line was refused; LABAN_CALTEXT_ERROR_NONE unless ERROR. */
LabanCalTextError LabanCalTextGetError(const LabanCalText *parser);

/** The field at fault (numbered as above); 0 unless ERROR. */
uint8_t LabanCalTextGetErrorField(const LabanCalText *parser);

/** The line's format version (1 or 2); 0 until it has been read. */
uint8_t LabanCalTextGetVersion(const LabanCalText *parser);

/** The calibration the line holds after DONE (units of LabanCalibrationSet), NULL before. */
const LabanCalibrationSet *LabanCalTextGetSet(const LabanCalText *parser);

#ifdef __cplusplus
}
#endif

#endif
