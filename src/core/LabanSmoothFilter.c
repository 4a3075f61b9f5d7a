/**
 * @file LabanSmoothFilter.c
 * @brief Zero-phase corrections of Laban's estimator over a whole recording, with the
 *        gyroscope's scale and bias and the magnetometer's latency estimated from it.
 *
 * Workspace per sample k (WORK floats at workspace[WORK·k]):
 *   [0..2] the accelerometer in I, then its smoothed value; later the forward
 *          heading window's sums [0] (cos) and [1] (sin);
 *   [3]    1 where the causal pass used the magnetometer sample (0: none or
 *          disturbed); then the weighted cosine of its heading error in the level
 *          frame (0 if none);
 *   [4]    the weighted sine;
 *   [5]    the heading correction of sample k, rad;
 *   [6]    1 (each sample's share of the level filter's gain), then
 *          the inverse variance of the heading error, 1/rad² (0: no usable sample).
 * The quaternion output holds the strapdown orientation, then the levelled one,
 * then the result.
 */
#include "LabanSmoothFilter.h"

#include "LabanLevel.h"
#include "LabanQuaternion.h"

#define WORK 7
/** Unknowns of the self-calibration: gyro scale, gyro bias x, y, z, magnetometer latency. */
#define UNKNOWNS 5

size_t LabanSmoothFilterWorkspaceSize(const size_t count) { return WORK * count; }

/** Residual sensor errors: ω_read = (1 + scale) ω + bias; m_read = m + latency (ω × m). */
typedef struct {
    float scale;
    LabanVector3 bias;
    float latency;
} Errors;

static LabanQuaternion QuaternionFromRow(const float *const rows, const size_t index) {
    const float *const row = &rows[4 * index];
    const LabanQuaternion q = {row[0], row[1], row[2], row[3]};
    return q;
}

static void QuaternionToRow(float *const rows, const size_t index, const LabanQuaternion q) {
    float *const row = &rows[4 * index];
    row[0] = q.w;
    row[1] = q.x;
    row[2] = q.y;
    row[3] = q.z;
}

/* The gyroscope with the errors removed, to first order (|scale| is a few %). */
static LabanVector3 CorrectGyro(const Errors *const e, const LabanVector3 g) {
    return LabanVector3Subtract(LabanVector3Scale(g, 1.0f - e->scale), e->bias);
}

/* The magnetometer row k brought to the gyroscope's time: m - latency (ω × m). */
static LabanVector3 FieldAt(const float *const magnetometer, const float *const gyroscope, const size_t k,
                            const Errors *const e) {
    const LabanVector3 m = LabanVector3FromRow(magnetometer, k);
    const LabanVector3 g = LabanVector3FromRow(gyroscope, k);
    if (e->latency == 0.0f || !LabanVector3IsFinite(g)) {
        return m;
    }
    return LabanVector3Subtract(m, LabanVector3Scale(LabanVector3Cross(g, m), e->latency));
}

/* Step 1: the causal estimator on the corrected readings; keeps its strapdown
 * orientation, the accelerometer in I and which magnetometer samples it accepted. */
static LabanVector3 Forward(const LabanFilterSettings *const settings, const Errors *const errors,
                            const float *const gyroscope, const float *const accelerometer,
                            const float *const magnetometer, const float *const dt, const size_t dtStride,
                            const size_t count, float *const quaternions, float *const work) {
    LabanVector3 biasSum = LabanVector3Make(0.0f, 0.0f, 0.0f);
    float biasCount = 0.0f;
    LabanFilter filter;
    LabanFilterInitialise(&filter, settings);
    const LabanVector3 none = LabanVector3Make(NAN, NAN, NAN);
    for (size_t k = 0; k < count; k++) {
        const LabanVector3 accel = LabanVector3FromRow(accelerometer, k);
        const LabanVector3 field = magnetometer != NULL ? FieldAt(magnetometer, gyroscope, k, errors) : none;
        const LabanVector3 gyro = CorrectGyro(errors, LabanVector3FromRow(gyroscope, k));
        LabanFilterUpdate(&filter, &gyro, &accel, &field, dt[k * dtStride]);
        const LabanQuaternion strapdown = LabanFilterGetStrapdown(&filter);
        const bool initialised = LabanFilterGetDiagnostics(&filter).initialised;
        QuaternionToRow(quaternions, k, strapdown);
        float *const w = &work[WORK * k];
        const LabanVector3 inertial =
            initialised && LabanVector3IsFinite(accel) ? LabanQuaternionRotate(strapdown, accel) : none;
        LabanVector3ToRow(w, 0, inertial);
        const bool hasField = LabanVector3IsFinite(field) && LabanVector3Dot(field, field) > 0.0f;
        w[3] = hasField && initialised && LabanFilterFieldUsed(&filter) ? 1.0f : 0.0f;
        w[4] = 0.0f;
        w[5] = 0.0f;
        w[6] = 1.0f;
        if (2 * k >= count) {
            biasSum = LabanVector3Add(biasSum, LabanFilterGetDiagnostics(&filter).bias);
            biasCount += 1.0f;
        }
    }
    return biasCount > 0.0f ? LabanVector3Scale(biasSum, 1.0f / biasCount) : biasSum;
}

/* Step 2: one low-pass stage forward and one backward over the accelerometer in I,
 * each sample's gain scaled by the causal pass's push weight (rows without a reading
 * hold the filter), then each sample levelled. */
static void Level(const LabanSmoothFilterSettings *const settings, const float *const dt, const size_t dtStride,
                  const size_t count, float *const quaternions, float *const work) {
    const float stageRate = 2.0f / settings->levelTimeConstant; /* each stage: levelTimeConstant/2 */
    LabanVector3 stage = LabanVector3Make(0.0f, 0.0f, 0.0f);
    float seen = 0.0f;
    for (size_t k = 0; k < count; k++) {
        float *const w = &work[WORK * k];
        const LabanVector3 input = LabanVector3FromRow(w, 0);
        if (LabanVector3IsFinite(input)) {
            const float gain = LabanLevelGain(dt[k * dtStride], stageRate, seen, NULL) * w[6];
            stage = LabanVector3Add(stage, LabanVector3Scale(LabanVector3Subtract(input, stage), gain));
            seen += 1.0f;
        }
        LabanVector3ToRow(w, 0, stage);
    }
    seen = 0.0f;
    for (size_t step = 0; step < count; step++) {
        const size_t k = count - 1 - step;
        float *const w = &work[WORK * k];
        const float back = k + 1 < count ? dt[(k + 1) * dtStride] : dt[k * dtStride];
        const float gain = LabanLevelGain(back, stageRate, seen, NULL) * w[6];
        stage = LabanVector3Add(stage, LabanVector3Scale(LabanVector3Subtract(LabanVector3FromRow(w, 0), stage), gain));
        seen += 1.0f;
        const LabanQuaternion level = LabanLevelUpright(stage, NULL);
        QuaternionToRow(quaternions, k, LabanQuaternionMultiply(level, QuaternionFromRow(quaternions, k)));
    }
}

/* dt/τ, at most 1: the weight a first-order filter gives a new sample. */
static float Fraction(const float dt, const float timeConstant) {
    return timeConstant > dt ? dt / timeConstant : 1.0f;
}

/* An angle difference (of two atan2 results, so within ±2π) into [-π, π]. */
static float Wrap(const float a) {
    if (a > LABAN_PI) return a - 2.0f * LABAN_PI;
    if (a < -LABAN_PI) return a + 2.0f * LABAN_PI;
    return a;
}

/* Step 3: the heading error of each accepted magnetometer sample in the level frame,
 * as a unit vector (cos, sin), weighted by the inverse of its expected variance (the
 * variance of those vectors about their running mean over scatterTimeConstant, plus
 * headingFloor², plus (rateErrorTime·|ω|)²), averaged in a two-sided exponential
 * window (a first-order filter forward and one backward, each sample counted once: a
 * circular mean, no unwrapping). Writes each sample's correction to w[5] and its
 * weight to w[6]; the quaternions stay levelled. */
static void Head(const LabanSmoothFilterSettings *const settings, const Errors *const errors,
                 const float *const magnetometer, const float *const gyroscope, const float *const dt,
                 const size_t dtStride, const size_t count, const float *const quaternions, float *const work) {
    const float tau = settings->headingTimeConstant;
    const float scatterRate = 1.0f / settings->scatterTimeConstant;
    const float floorAngle = LabanRadiansFromDegrees(settings->headingFloor);
    const float floor2 = floorAngle * floorAngle;
    LabanVector3 mean = LabanVector3Make(0.0f, 0.0f, 0.0f); /* running mean of (cos, sin, 0) */
    float scatter = 0.0f;
    float seen = 0.0f;
    float sumCos = 0.0f;
    float sumSin = 0.0f;
    for (size_t k = 0; k < count; k++) {
        float *const w = &work[WORK * k];
        const float kept = w[3]; /* the causal pass's weight of this field, 0 if it rejected it */
        const bool accepted = kept > 0.0f;
        w[3] = 0.0f;
        w[4] = 0.0f;
        w[6] = 0.0f;
        if (accepted) {
            const LabanVector3 field =
                LabanQuaternionRotate(QuaternionFromRow(quaternions, k), FieldAt(magnetometer, gyroscope, k, errors));
            const float horizontal = sqrtf(field.x * field.x + field.y * field.y);
            if (horizontal > 1e-3f * LabanVector3Norm(field)) {
                const LabanVector3 unit = LabanVector3Make(field.x / horizontal, field.y / horizontal, 0.0f);
                const float gain = LabanLevelGain(dt[k * dtStride], scatterRate, seen, NULL);
                const LabanVector3 deviation = LabanVector3Subtract(unit, mean);
                scatter += gain * (LabanVector3Dot(deviation, deviation) - scatter);
                mean = LabanVector3Add(mean, LabanVector3Scale(deviation, gain));
                seen += 1.0f;
                const LabanVector3 gyro = LabanVector3FromRow(gyroscope, k);
                const float rate = LabanVector3IsFinite(gyro) ? settings->rateErrorTime * LabanVector3Norm(gyro) : 0.0f;
                const float weight = kept / (floor2 + scatter + rate * rate);
                w[3] = weight * unit.x;
                w[4] = weight * unit.y;
                w[6] = weight;
            }
        }
        const float gain = Fraction(dt[k * dtStride], tau);
        sumCos += gain * (w[3] - sumCos);
        sumSin += gain * (w[4] - sumSin);
        w[0] = sumCos;
        w[1] = sumSin;
    }
    float correction = 0.0f;
    sumCos = 0.0f;
    sumSin = 0.0f;
    for (size_t step = 0; step < count; step++) {
        const size_t k = count - 1 - step;
        float *const w = &work[WORK * k];
        const float back = k + 1 < count ? dt[(k + 1) * dtStride] : dt[k * dtStride];
        const float gain = Fraction(back, tau);
        sumCos += gain * (w[3] - sumCos);
        sumSin += gain * (w[4] - sumSin);
        /* Both filters counted sample k with weight `gain`: count it once. */
        const float self = Fraction(dt[k * dtStride], tau);
        const float c = w[0] + sumCos - self * w[3];
        const float s = w[1] + sumSin - self * w[4];
        if (c * c + s * s > 0.0f) {
            correction = atan2f(s, c);
        }
        w[5] = correction;
    }
}

/* One pass of step 4 over the recording: the regressors of sample k (a[0..4]) and its
 * residual heading y (a[5]), each with its weight; pass 0 sums the weighted means
 * (the constant heading offset is removed by centring), pass 1 the normal equations of
 * the centred quantities (all in float: centring keeps them well scaled). */
typedef struct {
    float mean[UNKNOWNS + 1];
    float normal[UNKNOWNS][UNKNOWNS];
    float right[UNKNOWNS];
    float weight;
} Sums;

static void Accumulate(const LabanSmoothFilterSettings *const settings, const float *const gyroscope,
                       const float *const magnetometer, const float *const dt, const size_t dtStride,
                       const size_t count, const float *const quaternions, const float *const work, const int pass,
                       Sums *const sums) {
    const LabanVector3 up = LabanVector3Make(0.0f, 0.0f, 1.0f);
    const float correlation = settings->residualCorrelationTime;
    /* ∫ u·ω dt (rad) and ∫ u dt (s, 3 axes), summed with Kahan's compensation: over an
     * hour at 200 Hz a plain float sum would lose the increments' last digits. */
    float integral[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    float compensation[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    float unwrapped = 0.0f;
    float previous = 0.0f;
    bool started = false;
    for (size_t k = 0; k < count; k++) {
        const float step = dt[k * dtStride];
        const LabanVector3 gyro = LabanVector3FromRow(gyroscope, k);
        if (!LabanVector3IsFinite(gyro) || !isfinite(step) || step < 0.0f) {
            continue;
        }
        const LabanQuaternion level = QuaternionFromRow(quaternions, k);
        const LabanVector3 u = LabanQuaternionRotateInverse(level, up);
        const float increment[4] = {LabanVector3Dot(u, gyro) * step, u.x * step, u.y * step, u.z * step};
        for (int i = 0; i < 4; i++) {
            const float term = increment[i] - compensation[i];
            const float sum = integral[i] + term;
            compensation[i] = (sum - integral[i]) - term;
            integral[i] = sum;
        }
        const float *const w = &work[WORK * k];
        if (!(w[6] > 0.0f)) {
            continue;
        }
        const LabanVector3 m = LabanVector3FromRow(magnetometer, k);
        const LabanVector3 f = LabanQuaternionRotate(level, m);
        const float horizontal2 = f.x * f.x + f.y * f.y;
        if (!(horizontal2 > 0.0f)) {
            continue;
        }
        /* The level frame's heading: the correction (unwrapped along the recording)
         * plus this sample's departure from it. */
        const float c = w[5];
        unwrapped = started ? unwrapped + Wrap(c - previous) : c;
        started = true;
        previous = c;
        const LabanVector3 turned = LabanQuaternionRotate(level, LabanVector3Cross(gyro, m));
        float a[UNKNOWNS + 1];
        for (int i = 0; i < 4; i++) a[i] = integral[i];
        a[4] = (f.x * turned.y - f.y * turned.x) / horizontal2; /* heading change per s of latency */
        const float heading = atan2f(f.y, f.x); /* a float variable: on AVR atan2f is double */
        a[5] = unwrapped + Wrap(heading - c);
        const float weight = w[6] * Fraction(step, correlation);
        if (pass == 0) {
            for (int i = 0; i <= UNKNOWNS; i++) sums->mean[i] += weight * a[i];
            sums->weight += weight;
            continue;
        }
        for (int i = 0; i <= UNKNOWNS; i++) a[i] -= sums->mean[i];
        for (int i = 0; i < UNKNOWNS; i++) {
            sums->right[i] += weight * a[i] * a[UNKNOWNS];
            for (int j = 0; j <= i; j++) sums->normal[i][j] += weight * a[i] * a[j];
        }
    }
}

/* Step 4: the residual errors by weighted least squares with Gaussian priors (zero
 * mean; an unknown whose prior is 0 is held at 0). Returns false if nothing could be
 * estimated. */
static bool Calibrate(const LabanSmoothFilterSettings *const settings, const float *const gyroscope,
                      const float *const magnetometer, const float *const dt, const size_t dtStride,
                      const size_t count, const float *const quaternions, const float *const work,
                      Errors *const errors) {
    const float bias = LabanRadiansFromDegrees(settings->gyroBiasUncertainty);
    const float prior[UNKNOWNS] = {settings->gyroScaleUncertainty, bias, bias, bias, settings->magLatencyUncertainty};
    int index[UNKNOWNS];
    int n = 0;
    for (int i = 0; i < UNKNOWNS; i++) {
        if (prior[i] > 0.0f) index[n++] = i;
    }
    if (n == 0) {
        return false;
    }
    Sums sums = {{0.0f}, {{0.0f}}, {0.0f}, 0.0f};
    Accumulate(settings, gyroscope, magnetometer, dt, dtStride, count, quaternions, work, 0, &sums);
    if (!(sums.weight > 0.0f)) {
        return false;
    }
    for (int i = 0; i <= UNKNOWNS; i++) sums.mean[i] /= sums.weight;
    Accumulate(settings, gyroscope, magnetometer, dt, dtStride, count, quaternions, work, 1, &sums);
    /* Cholesky factor of the normal matrix plus the priors' information, on the
     * unknowns estimated. */
    float l[UNKNOWNS][UNKNOWNS];
    float y[UNKNOWNS];
    float x[UNKNOWNS] = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
    for (int p = 0; p < n; p++) {
        for (int q = 0; q <= p; q++) {
            float s = sums.normal[index[p]][index[q]];
            if (p == q) s += 1.0f / (prior[index[p]] * prior[index[p]]);
            for (int r = 0; r < q; r++) s -= l[p][r] * l[q][r];
            if (p == q) {
                if (!(s > 0.0f) || !isfinite(s)) return false;
                l[p][p] = sqrtf(s);
            } else {
                l[p][q] = s / l[q][q];
            }
        }
    }
    for (int p = 0; p < n; p++) {
        float s = sums.right[index[p]];
        for (int r = 0; r < p; r++) s -= l[p][r] * y[r];
        y[p] = s / l[p][p];
    }
    for (int p = n - 1; p >= 0; p--) {
        float s = y[p];
        for (int r = p + 1; r < n; r++) s -= l[r][p] * x[index[r]];
        x[index[p]] = s / l[p][p];
    }
    for (int i = 0; i < UNKNOWNS; i++) {
        if (!isfinite(x[i])) return false;
    }
    /* The residuals were those of readings already corrected by *errors: add. */
    errors->scale += x[0];
    errors->bias = LabanVector3Add(errors->bias, LabanVector3Make(x[1], x[2], x[3]));
    errors->latency += x[4];
    return true;
}

/* Step 5's last part: each sample turned by its heading correction (if any) and by
 * the declination. */
static void Turn(const LabanSmoothFilterSettings *const settings, const size_t count, float *const quaternions,
                 const float *const work, const bool corrected) {
    const LabanQuaternion declination = LabanLevelTurn(-LabanRadiansFromDegrees(settings->estimator.declination));
    for (size_t k = 0; k < count; k++) {
        LabanQuaternion q = QuaternionFromRow(quaternions, k);
        if (corrected) {
            q = LabanLevelTurnAboutUp(LabanLevelTurn(-work[WORK * k + 5]), q);
        }
        QuaternionToRow(quaternions, k, LabanLevelTurnAboutUp(declination, q));
    }
}

const LabanSmoothFilterSettings LabanSmoothFilterDefaultSettings = {
    .estimator = LABAN_FILTER_DEFAULTS,
    .headingTimeConstant = 40.0f,
    .scatterTimeConstant = 3.0f,
    .headingFloor = 3.0f,
    .levelTimeConstant = 6.0f,
    .gyroScaleUncertainty = 0.02f,
    .gyroBiasUncertainty = 0.06f,
    .magLatencyUncertainty = 0.02f,
    .residualCorrelationTime = 3.0f,
    .rateErrorTime = 0.01f,
};

void LabanSmoothFilterRun(const LabanSmoothFilterSettings *const settings, const float *const gyroscope,
                    const float *const accelerometer, const float *const magnetometer, const float *const dt,
                    const size_t dtStride, const size_t count, float *const quaternions, float *const workspace) {
    if (count == 0) {
        return;
    }
    Errors errors = {0.0f, {0.0f, 0.0f, 0.0f}, 0.0f};
    /* The causal pass learns the bias as it goes; offline, the bias it had learned over
     * the recording's second half is taken as constant, and the passes after run with
     * it and without learning it in motion (the strapdown frame then drifts only with
     * what is left, which step 4 estimates as constant too). */
    errors.bias = Forward(&settings->estimator, &errors, gyroscope, accelerometer, magnetometer, dt, dtStride, count,
                          quaternions, workspace);
    LabanFilterSettings fixed = settings->estimator;
    fixed.biasMeasurementNoise = (float)INFINITY;
    (void)Forward(&fixed, &errors, gyroscope, accelerometer, magnetometer, dt, dtStride, count, quaternions, workspace);
    Level(settings, dt, dtStride, count, quaternions, workspace);
    if (magnetometer == NULL) {
        Turn(settings, count, quaternions, workspace, false);
        return;
    }
    Head(settings, &errors, magnetometer, gyroscope, dt, dtStride, count, quaternions, workspace);
    if (Calibrate(settings, gyroscope, magnetometer, dt, dtStride, count, quaternions, workspace, &errors)) {
        (void)Forward(&fixed, &errors, gyroscope, accelerometer, magnetometer, dt, dtStride, count, quaternions,
                      workspace);
        Level(settings, dt, dtStride, count, quaternions, workspace);
        Head(settings, &errors, magnetometer, gyroscope, dt, dtStride, count, quaternions, workspace);
    }
    Turn(settings, count, quaternions, workspace, true);
}
