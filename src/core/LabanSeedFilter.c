/**
 * @file LabanSeedFilter.c
 * @brief Three LabanKalman2 filters on roll, pitch and heading.
 */
#include "LabanSeedFilter.h"

#include "LabanAttitude.h"
#include "LabanConfig.h"

const LabanSeedFilterSettings LabanSeedFilterDefaultSettings = {
    .tilt = {.angleNoise = 0.005f, .rateNoise = 0.1f, .r = 0.12f},
    .heading = {.angleNoise = 0.005f, .rateNoise = 0.1f, .r = 0.6f},
    .declination = 0.0f,
};

/** Smallest |cos pitch| used in the Euler-rate mapping (pitch within 89.4° of ±90°). */
#define MINIMUM_COS_PITCH 0.01f

void LabanSeedFilterInitialise(LabanSeedFilter *const filter, const LabanSeedFilterSettings *const settings) {
    const float zero[2][2] = {{0.0f, 0.0f}, {0.0f, 0.0f}};
    const LabanKalman2Settings tilt = {0.0f, 0.0f, settings->tilt.r};
    const LabanKalman2Settings heading = {0.0f, 0.0f, settings->heading.r};
    filter->settings = *settings;
    LabanKalman2Initialise(&filter->roll, &tilt, 0.0f, 0.0f, zero);
    LabanKalman2Initialise(&filter->pitch, &tilt, 0.0f, 0.0f, zero);
    LabanKalman2Initialise(&filter->heading, &heading, 0.0f, 0.0f, zero);
    filter->coefficients.step.dt = NAN; /* no dt yet: the first update derives the rest */
    filter->coefficients.step.dt2 = 0.0f;
    filter->coefficients.step.halfDt2 = 0.0f;
    filter->coefficients.perDt = 0.0f;
    filter->rates = LabanVector3Make(0.0f, 0.0f, 0.0f);
    filter->initialised = false;
    filter->headingStarted = false;
}

/* Body rate (rad/s) -> roll', pitch', heading' (°/s) at the given roll and pitch (degrees). */
static LabanVector3 EulerRates(const LabanVector3 *const rate, const float roll, const float pitch) {
    const float phi = LabanRadiansFromDegrees(roll);
    const float theta = LabanRadiansFromDegrees(pitch);
    const float sinPhi = sinf(phi);
    const float cosPhi = cosf(phi);
    const float sinTheta = sinf(theta);
    float cosTheta = cosf(theta);
    if (LabanAbsolute(cosTheta) < MINIMUM_COS_PITCH) {
        cosTheta = cosTheta < 0.0f ? -MINIMUM_COS_PITCH : MINIMUM_COS_PITCH;
    }
    const float vertical = sinPhi * rate->y + cosPhi * rate->z; /* (sin φ ωy + cos φ ωz) */
    const LabanVector3 euler = {rate->x + vertical * sinTheta / cosTheta, cosPhi * rate->y - sinPhi * rate->z,
                                -vertical / cosTheta};
    return LabanVector3Scale(euler, LABAN_DEGREES_PER_RADIAN);
}

/* A measurement moved by whole turns to within ±180° of the estimate. */
static float Near(const float measurement, const float estimate) {
    return estimate + LabanWrap180(measurement - estimate);
}

/* One angle's process noise for dt (s) from its densities: q1 = angleNoise²·dt,
 * q2 = rateNoise²·dt; r as set. */
static void SetNoise(LabanKalman2 *const filter, const LabanSeedFilterNoise *const noise, const float dt) {
    const LabanKalman2Settings settings = {noise->angleNoise * noise->angleNoise * dt,
                                           noise->rateNoise * noise->rateNoise * dt, noise->r};
    LabanKalman2SetSettings(filter, &settings);
}

/* Starts one angle's filter at a measurement, rate as given, with the measurement's
 * variance and a rate variance of (10 °/s)², keeping its noise settings. */
static void Start(LabanKalman2 *const filter, const float angle, const float rate) {
    const LabanKalman2Settings settings = filter->settings;
    const float covariance[2][2] = {{settings.r, 0.0f}, {0.0f, 100.0f}};
    LabanKalman2Initialise(filter, &settings, angle, rate, covariance);
}

void LabanSeedFilterUpdate(LabanSeedFilter *const filter, const LabanVector3 *const gyroscope,
                           const LabanVector3 *const accelerometer, const LabanVector3 *const magnetometer,
                           const float dt) {
    if (!LabanVector3IsFinite(*gyroscope) || !LabanVector3IsFinite(*accelerometer) || !isfinite(dt) || dt < 0.0f) {
        return;
    }
    const LabanSeedFilterSettings *const s = &filter->settings;
    LabanSeedFilterCoefficients *const c = &filter->coefficients;
    if (!(dt == c->step.dt)) {
        /* A new dt (the first, or a change of rate): what follows from it, once. */
        (void)LabanKalman2StepMake(&c->step, dt);
        c->perDt = dt > 0.0f ? 1.0f / dt : 0.0f;
        SetNoise(&filter->roll, &s->tilt, dt);
        SetNoise(&filter->pitch, &s->tilt, dt);
        SetNoise(&filter->heading, &s->heading, dt);
    }
    const float missing = NAN; /* no measurement: a prediction only */
    /* The estimates before this sample's prediction: the measurements are moved to within
     * ±180° of these. */
    const float roll = filter->roll.x[0];
    const float heading = filter->heading.x[0];
    LabanRollPitch tilt;
    bool hasTilt;
    if (!filter->initialised) {
        LABAN_STAGE(LABAN_STAGE_ACCELEROMETER);
        hasTilt = LabanAttitudeRollPitch(*accelerometer, &tilt) == LABAN_ATTITUDE_OK;
        if (!hasTilt) {
            return;
        }
        filter->rates = EulerRates(gyroscope, tilt.roll, tilt.pitch);
        Start(&filter->roll, tilt.roll, filter->rates.x);
        Start(&filter->pitch, tilt.pitch, filter->rates.y);
        filter->initialised = true;
    } else {
        /* The gyroscope: the Euler rates at the estimate, their change as the control,
         * and every filter's prediction. */
        LABAN_STAGE(LABAN_STAGE_STRAPDOWN);
        const LabanVector3 rates = EulerRates(gyroscope, roll, filter->pitch.x[0]);
        const LabanVector3 u = LabanVector3Scale(LabanVector3Subtract(rates, filter->rates), c->perDt);
        filter->rates = rates;
        (void)LabanKalman2PredictStep(&filter->roll, u.x, &c->step);
        (void)LabanKalman2PredictStep(&filter->pitch, u.y, &c->step);
        if (filter->headingStarted) {
            (void)LabanKalman2PredictStep(&filter->heading, u.z, &c->step);
        }
        /* The accelerometer: roll and pitch measured, their filters updated. */
        LABAN_STAGE(LABAN_STAGE_ACCELEROMETER);
        hasTilt = LabanAttitudeRollPitch(*accelerometer, &tilt) == LABAN_ATTITUDE_OK;
        (void)LabanKalman2Update(&filter->roll, hasTilt ? Near(tilt.roll, roll) : missing);
        (void)LabanKalman2Update(&filter->pitch, hasTilt ? tilt.pitch : missing);
        filter->roll.x[0] = LabanWrap180(filter->roll.x[0]);
    }
    /* The magnetometer: the heading measured, its filter updated (or started). */
    LABAN_STAGE(LABAN_STAGE_MAGNETOMETER);
    float measured = NAN;
    const bool hasHeading = magnetometer != NULL && LabanVector3IsFinite(*magnetometer) &&
                            LabanAttitudeHeading(*accelerometer, *magnetometer, s->declination, &measured) ==
                                LABAN_ATTITUDE_OK;
    if (filter->headingStarted) {
        (void)LabanKalman2Update(&filter->heading, hasHeading ? Near(measured, heading) : missing);
        filter->heading.x[0] = LabanWrap360(filter->heading.x[0]);
    } else if (hasHeading) {
        Start(&filter->heading, measured, filter->rates.z);
        filter->headingStarted = true;
    }
    LABAN_STAGE(LABAN_STAGE_UPDATE);
}

LabanEuler LabanSeedFilterGetEuler(const LabanSeedFilter *const filter) {
    LabanEuler euler;
    euler.roll = filter->roll.x[0];
    euler.pitch = filter->pitch.x[0];
    euler.heading = filter->heading.x[0];
    return euler;
}

LabanQuaternion LabanSeedFilterGetQuaternion(const LabanSeedFilter *const filter) {
    return LabanQuaternionFromEuler(LabanSeedFilterGetEuler(filter));
}

void LabanSeedFilterRun(LabanSeedFilter *const filter, const float *const gyroscope, const float *const accelerometer,
                        const float *const magnetometer, const float *const dt, const size_t dtStride,
                        const size_t count, float *const quaternions) {
    const LabanVector3 none = LabanVector3Make(NAN, NAN, NAN);
    for (size_t index = 0; index < count; index++) {
        const LabanVector3 gyro = LabanVector3FromRow(gyroscope, index);
        const LabanVector3 accel = LabanVector3FromRow(accelerometer, index);
        const LabanVector3 field = magnetometer != NULL ? LabanVector3FromRow(magnetometer, index) : none;
        LabanSeedFilterUpdate(filter, &gyro, &accel, &field, dt[index * dtStride]);
        const LabanQuaternion q = LabanSeedFilterGetQuaternion(filter);
        quaternions[4 * index + 0] = q.w;
        quaternions[4 * index + 1] = q.x;
        quaternions[4 * index + 2] = q.y;
        quaternions[4 * index + 3] = q.z;
    }
}
