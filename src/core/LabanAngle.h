/**
 * @file LabanAngle.h
 * @brief atan2, sine and cosine in degrees, without libm: the ones every part of the
 *        core uses (attitude, the seed's filter, the laban filter's level and turns), so
 *        that the host and the ATmega328P compute them alike (avr-libc's and glibc's
 *        atan2f, sinf and cosf round differently) and the AVR links no libm routine.
 *
 * Angles in degrees. Every function takes and returns float32; none calls libm but
 * sqrtf (IEEE, exactly rounded on both).
 */
#ifndef LABAN_ANGLE_H
#define LABAN_ANGLE_H

#ifdef __cplusplus
extern "C" {
#endif

/**
 * atan2(y, x) in degrees, [-180, 180], in every quadrant and for signed zeros as C's
 * atan2 gives it, within 2.4 ulp.
 */
float LabanAngleAtan2(float y, float x);

/**
 * An angle in degrees moved by whole turns into [low, low + 360°), low -180° or 0°:
 * as LabanWrap180 and LabanWrap360, but an angle already there (the usual case) is
 * returned as it is, without the rounding of adding and taking away 180°.
 */
float LabanAngleIntoTurn(float degrees, float low);

/**
 * sin and cos of an angle in degrees, within 1.7 and 2.3 ulp for any angle below 2^24°
 * (beyond, where a float is a multiple of 2°, within the rounding of the whole turns
 * taken away); an infinity or NaN gives NaN.
 */
void LabanAngleSinCos(float degrees, float *sine, float *cosine);

#ifdef __cplusplus
}
#endif

#endif
