/**
 * @file LabanKalman2.c
 * @brief The seed's two-state Kalman filter, element by element.
 */
#include "LabanKalman2.h"

#include <float.h>
#include <math.h>

const LabanKalman2Settings LabanKalman2DefaultSettings = {
    .q1 = 0.001f,
    .q2 = 0.003f,
    .r = 0.03f,
};

void LabanKalman2Initialise(LabanKalman2 *const filter, const LabanKalman2Settings *const settings,
                            const float position, const float velocity, const float covariance[2][2]) {
    filter->settings = *settings;
    filter->x[0] = position;
    filter->x[1] = velocity;
    for (unsigned row = 0; row < 2; row++) {
        for (unsigned column = 0; column < 2; column++) {
            filter->p[row][column] = covariance[row][column];
        }
    }
}

void LabanKalman2SetSettings(LabanKalman2 *const filter, const LabanKalman2Settings *const settings) {
    filter->settings = *settings;
}

bool LabanKalman2StepMake(LabanKalman2Step *const step, const float dt) {
    if (!isfinite(dt) || dt < 0.0f) {
        return false;
    }
    step->dt = dt;
    step->dt2 = dt * dt;
    step->halfDt2 = 0.5f * step->dt2;
    return true;
}

bool LabanKalman2PredictState(float state[2], const float u, const LabanKalman2Step *const step) {
    if (!isfinite(u)) {
        return false;
    }
    const float dt = step->dt;
    state[0] = state[0] + dt * state[1] + step->halfDt2 * u;
    state[1] = state[1] + dt * u;
    return true;
}

bool LabanKalman2PredictStep(LabanKalman2 *const filter, const float u, const LabanKalman2Step *const step) {
    if (!LabanKalman2PredictState(filter->x, u, step)) {
        return false;
    }
    const float dt = step->dt;
    const float p11 = filter->p[0][0];
    const float p12 = filter->p[0][1];
    const float p21 = filter->p[1][0];
    const float p22 = filter->p[1][1];
    const float dtP22 = dt * p22;
    filter->p[0][0] = p11 + dt * (p12 + p21) + step->dt2 * p22 + filter->settings.q1;
    filter->p[0][1] = p12 + dtP22;
    filter->p[1][0] = p21 + dtP22;
    filter->p[1][1] = p22 + filter->settings.q2;
    return true;
}

bool LabanKalman2Predict(LabanKalman2 *const filter, const float u, const float dt) {
    LabanKalman2Step step;
    return LabanKalman2StepMake(&step, dt) && LabanKalman2PredictStep(filter, u, &step);
}

LabanKalman2Diagnostics LabanKalman2Update(LabanKalman2 *const filter, const float z) {
    LabanKalman2Diagnostics diagnostics = {false, {0.0f, 0.0f}, 0.0f, 0.0f};
    const float p11 = filter->p[0][0];
    const float p12 = filter->p[0][1];
    const float p21 = filter->p[1][0];
    const float p22 = filter->p[1][1];
    const float r = filter->settings.r;
    diagnostics.innovationVariance = p11 + r;
    if (!isfinite(z)) {
        return diagnostics;
    }
    diagnostics.updated = true;
    /* P11 + R = 0 only when both the prediction and the measurement claim certainty;
     * the gain is then left at 0 (keep the prediction). So is a sum below FLT_MIN,
     * whose reciprocal would overflow (the AVR has no such numbers: there it is 0). */
    float oneMinusK1 = 1.0f;
    if (diagnostics.innovationVariance >= FLT_MIN) {
        /* The seed's (1 - K1) = 1 - P11/(P11 + R) is computed as R/(P11 + R): the same
         * number without the cancellation that costs float32 its digits when R << P11.
         * Likewise P21 - K2·P11 = P21·(1 - K1). */
        const float inverse = 1.0f / diagnostics.innovationVariance;
        diagnostics.gain[0] = p11 * inverse;
        diagnostics.gain[1] = p21 * inverse;
        oneMinusK1 = r * inverse;
    }
    const float k2 = diagnostics.gain[1];
    diagnostics.innovation = LabanKalman2UpdateState(filter->x, z, diagnostics.gain);
    filter->p[0][0] = oneMinusK1 * p11;
    filter->p[0][1] = oneMinusK1 * p12;
    filter->p[1][0] = oneMinusK1 * p21;
    filter->p[1][1] = p22 - k2 * p12;
    return diagnostics;
}

float LabanKalman2UpdateState(float state[2], const float z, const float gain[2]) {
    if (!isfinite(z)) {
        return 0.0f;
    }
    const float innovation = z - state[0];
    state[0] += gain[0] * innovation;
    state[1] += gain[1] * innovation;
    return innovation;
}

void LabanKalman2GetState(const LabanKalman2 *const filter, float state[2]) {
    state[0] = filter->x[0];
    state[1] = filter->x[1];
}

void LabanKalman2GetCovariance(const LabanKalman2 *const filter, float covariance[2][2]) {
    for (unsigned row = 0; row < 2; row++) {
        for (unsigned column = 0; column < 2; column++) {
            covariance[row][column] = filter->p[row][column];
        }
    }
}

size_t LabanKalman2Run(LabanKalman2 *const filter, const float *const z, const float *const u,
                       const float *const dt, const size_t dtStride, const size_t count, float *const state,
                       float *const covariance) {
    size_t refused = 0;
    for (size_t index = 0; index < count; index++) {
        if (!LabanKalman2Predict(filter, u[index], dt[index * dtStride])) {
            refused++;
        }
        (void)LabanKalman2Update(filter, z[index]);
        if (state != NULL) {
            state[2 * index + 0] = filter->x[0];
            state[2 * index + 1] = filter->x[1];
        }
        if (covariance != NULL) {
            covariance[4 * index + 0] = filter->p[0][0];
            covariance[4 * index + 1] = filter->p[0][1];
            covariance[4 * index + 2] = filter->p[1][0];
            covariance[4 * index + 3] = filter->p[1][1];
        }
    }
    return refused;
}
