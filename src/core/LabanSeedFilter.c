/**
 * @file LabanSeedFilter.c
 * @brief Three LabanKalman2 filters on roll, pitch and heading.
 */
#include "LabanSeedFilter.h"

#include <string.h>

#include "LabanAngle.h"
#include "LabanAttitude.h"
#include "LabanConfig.h"

const LabanSeedFilterSettings LabanSeedFilterDefaultSettings = {
    .tilt = {.angleNoise = 0.005f, .rateNoise = 0.1f, .r = 0.12f},
    .heading = {.angleNoise = 0.005f, .rateNoise = 0.1f, .r = 0.6f},
    .declination = 0.0f,
};

/** Smallest |cos pitch| used in the Euler-rate mapping (pitch within 89.4° of ±90°). */
#define MINIMUM_COS_PITCH 0.01f

/* One angle's process noise for dt (s) from its densities: q1 = angleNoise²·dt,
 * q2 = rateNoise²·dt; r as set. */
static void SetNoise(LabanKalman2 *const filter, const LabanSeedFilterNoise *const noise, const float dt) {
    const LabanKalman2Settings settings = {noise->angleNoise * noise->angleNoise * dt,
                                           noise->rateNoise * noise->rateNoise * dt, noise->r};
    LabanKalman2SetSettings(filter, &settings);
}

void LabanSeedFilterInitialise(LabanSeedFilter *const filter, const LabanSeedFilterSettings *const settings) {
    memset(filter, 0, sizeof *filter);
    filter->settings = *settings;
    SetNoise(&filter->roll, &settings->tilt, 0.0f);
    SetNoise(&filter->pitch, &settings->tilt, 0.0f);
    SetNoise(&filter->heading, &settings->heading, 0.0f);
    filter->coefficients.step.dt = NAN; /* no dt yet: the first update derives the rest */
    filter->tiltShared = true;
}

/* Body rate (rad/s) -> roll', pitch', heading' (°/s) at the given roll and pitch
 * (degrees), into rates[3]. */
static void EulerRates(float *const rates, const LabanVector3 *const rate, const float roll, const float pitch) {
    float sinPhi;
    float cosPhi;
    float sinTheta;
    float cosTheta;
    LabanAngleSinCos(roll, &sinPhi, &cosPhi);
    LabanAngleSinCos(pitch, &sinTheta, &cosTheta);
    const float cosMagnitude = fabsf(cosTheta);
    if (cosMagnitude < MINIMUM_COS_PITCH) {
        cosTheta = signbit(cosTheta) ? -MINIMUM_COS_PITCH : MINIMUM_COS_PITCH;
    }
    /* (sin φ ωy + cos φ ωz) / cos θ, one division for roll' and heading'. */
    const float vertical = (sinPhi * rate->y + cosPhi * rate->z) / cosTheta;
    rates[0] = (rate->x + vertical * sinTheta) * LABAN_DEGREES_PER_RADIAN;
    rates[1] = (cosPhi * rate->y - sinPhi * rate->z) * LABAN_DEGREES_PER_RADIAN;
    rates[2] = -vertical * LABAN_DEGREES_PER_RADIAN;
}

/* True when the three components are finite. */
static bool Finite(const LabanVector3 *const v) { return isfinite(v->x) && isfinite(v->y) && isfinite(v->z); }

/* A measurement moved by whole turns to within ±180° of the estimate. */
static float Near(const float measurement, const float estimate) {
    return estimate + LabanAngleIntoTurn(measurement - estimate, -180.0f);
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
    if (!Finite(gyroscope) || !Finite(accelerometer) || !isfinite(dt) || dt < 0.0f) {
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
    LABAN_STAGE(LABAN_STAGE_ACCELEROMETER);
    LabanRollPitch tilt;
    const LabanVector3 accel = *accelerometer;
    const bool hasTilt = LabanAttitudeRollPitch(accel, &tilt) == LABAN_ATTITUDE_OK;
    const bool started = filter->initialised;
    if (!started && !hasTilt) {
        return;
    }
    /* The gyroscope: the Euler rates at the estimate (at the first sample, at the
     * measurement), their change as the control, and every filter's prediction. */
    LABAN_STAGE(LABAN_STAGE_STRAPDOWN);
    float u[3]; /* the Euler rates, then (kept in filter->rates) their change per dt */
    EulerRates(u, gyroscope, started ? roll : tilt.roll, started ? filter->pitch.x[0] : tilt.pitch);
    for (size_t i = 0; i < 3; i++) {
        const float rate = u[i];
        u[i] = (rate - filter->rates[i]) * c->perDt;
        filter->rates[i] = rate;
    }
    if (!started) {
        Start(&filter->roll, tilt.roll, filter->rates[0]);
        Start(&filter->pitch, tilt.pitch, filter->rates[1]);
        filter->tiltShared = true; /* the same covariance */
        filter->initialised = true;
    } else {
        /* Roll and pitch share their covariance (LabanKalman2.h) while both are predicted:
         * the roll filter carries it, the pitch state moves with its step and gain. */
        if (isfinite(u[0]) != isfinite(u[1])) {
            filter->tiltShared = false; /* one refused prediction: their covariances part */
        }
        (void)LabanKalman2PredictStep(&filter->roll, u[0], &c->step);
        if (filter->tiltShared) {
            (void)LabanKalman2PredictState(filter->pitch.x, u[1], &c->step);
        } else {
            (void)LabanKalman2PredictStep(&filter->pitch, u[1], &c->step);
        }
        if (filter->headingStarted) {
            (void)LabanKalman2PredictStep(&filter->heading, u[2], &c->step);
        }
        /* The accelerometer's roll and pitch update their filters. */
        LABAN_STAGE(LABAN_STAGE_ACCELEROMETER);
        const LabanKalman2Diagnostics rollUpdate =
            LabanKalman2Update(&filter->roll, hasTilt ? Near(tilt.roll, roll) : missing);
        const float pitch = hasTilt ? tilt.pitch : missing;
        if (filter->tiltShared) {
            (void)LabanKalman2UpdateState(filter->pitch.x, pitch, rollUpdate.gain);
            memcpy(filter->pitch.p, filter->roll.p, sizeof filter->pitch.p);
        } else {
            (void)LabanKalman2Update(&filter->pitch, pitch);
        }
        filter->roll.x[0] = LabanAngleIntoTurn(filter->roll.x[0], -180.0f);
    }
    /* The magnetometer: the heading measured, its filter updated (or started). */
    LABAN_STAGE(LABAN_STAGE_MAGNETOMETER);
    float measured = NAN;
    const bool hasHeading = magnetometer != NULL && Finite(magnetometer) &&
                            LabanAttitudeHeading(accel, *magnetometer, s->declination, &measured) ==
                                LABAN_ATTITUDE_OK;
    if (filter->headingStarted) {
        (void)LabanKalman2Update(&filter->heading, hasHeading ? Near(measured, heading) : missing);
        filter->heading.x[0] = LabanAngleIntoTurn(filter->heading.x[0], 0.0f);
    } else if (hasHeading) {
        Start(&filter->heading, measured, filter->rates[2]);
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
