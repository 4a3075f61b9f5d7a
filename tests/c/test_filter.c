/* The laban estimator (LabanFilter) on synthetic motion with known truth: frames, a split
 * batch equal to one batch, convergence from a wrong start, gyro bias recovery, linear
 * acceleration, magnetic disturbance and a new field, the magnetometer's slower rate,
 * and bad samples that must not corrupt the state. */
#include <string.h>

#include "LabanAngle.h"
#include "LabanFilter.h"
#include "LabanLevel.h"
#include "LabanQuaternion.h"
#include "LabanTest.h"

#define DT 0.005f
#define GRAVITY 9.81f

/* One sample, by value (the filter takes pointers). */
static void Update(LabanFilter *const filter, const LabanVector3 gyroscope, const LabanVector3 accelerometer,
                   const LabanVector3 magnetometer, const float dt) {
    LabanFilterUpdate(filter, &gyroscope, &accelerometer, &magnetometer, dt);
}

/* An Earth field (NWU, µT) with 60° dip, heading reference north. */
static LabanVector3 Field(void) { return LabanVector3Make(25.0f, 0.0f, -43.3f); }

static double Gaussian(LabanTestRandom *const random) {
    double sum = 0;
    for (int i = 0; i < 12; i++) sum += LabanTestUniform(random, 0, 1);
    return sum - 6.0;
}

static LabanVector3 Noisy(LabanTestRandom *const random, const LabanVector3 v, const double sigma) {
    if (random == NULL) return v;
    return LabanVector3Make((float)(v.x + sigma * Gaussian(random)), (float)(v.y + sigma * Gaussian(random)),
                            (float)(v.z + sigma * Gaussian(random)));
}

/* A truth trajectory: orientation (body -> NWU) from Euler angles in degrees at time t. */
typedef LabanEuler (*Trajectory)(double t);

typedef struct {
    LabanVector3 gyroscope, accelerometer, magnetometer; /* rad/s, m/s², µT, body frame */
    LabanQuaternion truth;
} Sample;

/* Sensors at step k of a trajectory: the body rate from the rotation between the
 * neighbouring half steps (exact for a rate constant over the step), gravity and field
 * seen from the body. */
static Sample Sense(const Trajectory trajectory, const int k) {
    Sample s;
    s.truth = LabanQuaternionFromEuler(trajectory(k * (double)DT));
    const LabanQuaternion before = LabanQuaternionFromEuler(trajectory((k - 1) * (double)DT));
    LabanQuaternion delta = LabanQuaternionMultiply(LabanQuaternionConjugate(before), s.truth);
    if (delta.w < 0) delta = (LabanQuaternion){-delta.w, -delta.x, -delta.y, -delta.z};
    const float scale = 2.0f / DT;
    s.gyroscope = LabanVector3Make(delta.x * scale, delta.y * scale, delta.z * scale);
    s.accelerometer = LabanQuaternionRotateInverse(s.truth, LabanVector3Make(0, 0, GRAVITY));
    s.magnetometer = LabanQuaternionRotateInverse(s.truth, Field());
    return s;
}

/* Error angles of an estimate against the truth, degrees: total, inclination, heading. */
typedef struct {
    double total, inclination, heading;
} Errors;

static Errors Compare(const LabanQuaternion estimate, const LabanQuaternion truth) {
    const LabanQuaternion e = LabanQuaternionMultiply(estimate, LabanQuaternionConjugate(truth));
    /* In double and normalised: float rounding of the norm (1e-7) would read as 0.03°. */
    const double norm = sqrt((double)e.w * e.w + (double)e.x * e.x + (double)e.y * e.y + (double)e.z * e.z);
    const double ew = e.w / norm, ez = e.z / norm;
    const double w = fabs(ew);
    Errors errors;
    errors.total = 2.0 * acos(w > 1.0 ? 1.0 : w) * 180.0 / 3.14159265358979;
    errors.heading = 2.0 * atan(fabs(ez / ew)) * 180.0 / 3.14159265358979;
    const double level = sqrt(ew * ew + ez * ez);
    errors.inclination = 2.0 * acos(level > 1.0 ? 1.0 : level) * 180.0 / 3.14159265358979;
    return errors;
}

static LabanEuler Euler(const double roll, const double pitch, const double heading) {
    LabanEuler e = {(float)roll, (float)pitch, (float)heading};
    return e;
}

static LabanEuler RollSwing(const double t) { return Euler(60.0 * sin(0.5 * t), 0, 30); }
static LabanEuler PitchSwing(const double t) { return Euler(0, 50.0 * sin(0.5 * t), 30); }
static LabanEuler HeadingTurn(const double t) { return Euler(0, 0, 30.0 + 20.0 * t); }

/* A rotation about body X changes only roll, about body Y only pitch, about Z only heading. */
static void TestFrames(void) {
    const Trajectory trajectories[3] = {RollSwing, PitchSwing, HeadingTurn};
    for (int axis = 0; axis < 3; axis++) {
        LabanFilter filter;
        LabanFilterInitialise(&filter, &LabanFilterDefaultSettings);
        double worst[3] = {0, 0, 0};
        for (int k = 0; k < 4000; k++) { /* 20 s */
            const Sample s = Sense(trajectories[axis], k);
            Update(&filter, s.gyroscope, s.accelerometer, s.magnetometer, DT);
            const LabanEuler estimate = LabanQuaternionToEuler(LabanFilterGetQuaternion(&filter));
            const LabanEuler truth = trajectories[axis](k * (double)DT);
            const double d[3] = {LabanTestAngleDifference(estimate.roll, truth.roll),
                                 LabanTestAngleDifference(estimate.pitch, truth.pitch),
                                 LabanTestAngleDifference(estimate.heading, truth.heading)};
            for (int i = 0; i < 3; i++) worst[i] = fmax(worst[i], fabs(d[i]));
        }
        /* Exact sensors: the only errors are the integration's and float rounding. */
        CHECK_NEAR(worst[0], 0, 0.05);
        CHECK_NEAR(worst[1], 0, 0.05);
        CHECK_NEAR(worst[2], 0, 0.05);
    }
    /* The direction, without LabanQuaternionFromEuler: turning at +0.5 rad/s about body X
     * from level, gravity seen from the body is (0, g sin φ, g cos φ) and roll = +φ. */
    LabanFilter filter;
    LabanFilterInitialise(&filter, &LabanFilterDefaultSettings);
    for (int k = 0; k <= 400; k++) {
        const float phi = 0.5f * DT * (float)k;
        const LabanVector3 up = LabanVector3Make(0, sinf(phi), cosf(phi));
        const LabanVector3 field = LabanVector3Make(25.0f, -43.3f * up.y, -43.3f * up.z);
        Update(&filter, LabanVector3Make(0.5f, 0, 0), LabanVector3Scale(up, GRAVITY), field, DT);
    }
    const LabanEuler rolled = LabanQuaternionToEuler(LabanFilterGetQuaternion(&filter));
    CHECK_NEAR(rolled.roll, 0.5 * DT * 400 * 180 / 3.14159265358979, 0.05);
    CHECK_NEAR(rolled.pitch, 0, 0.05);
    CHECK_NEAR(LabanTestAngleDifference(rolled.heading, 0), 0, 0.05);
}

static LabanEuler Tumble(const double t) {
    return Euler(40.0 * sin(0.7 * t), 30.0 * sin(0.45 * t + 1.0), 360.0 * sin(0.1 * t));
}

/* Fills count samples of a noisy tumble with a gyro offset and a magnetometer every
 * magEvery samples (NaN between). */
static void MakeTumble(const int count, const LabanVector3 gyroOffset, const int magEvery, float *gyr, float *acc,
                       float *mag, LabanQuaternion *truth) {
    LabanTestRandom random = {2024};
    for (int k = 0; k < count; k++) {
        const Sample s = Sense(Tumble, k);
        LabanVector3ToRow(gyr, (size_t)k, LabanVector3Add(Noisy(&random, s.gyroscope, 0.002), gyroOffset));
        LabanVector3ToRow(acc, (size_t)k, Noisy(&random, s.accelerometer, 0.03));
        const LabanVector3 m = k % magEvery == 0 ? Noisy(&random, s.magnetometer, 0.5) : LabanVector3Make(NAN, NAN, NAN);
        LabanVector3ToRow(mag, (size_t)k, m);
        truth[k] = s.truth;
    }
}

#define TUMBLE_COUNT 12000 /* 60 s */
static float gyr[3 * TUMBLE_COUNT], acc[3 * TUMBLE_COUNT], mag[3 * TUMBLE_COUNT];
static float whole[4 * TUMBLE_COUNT], split[4 * TUMBLE_COUNT];
static LabanQuaternion truth[TUMBLE_COUNT];

/* Saving the state (a struct copy) in the middle of a batch and going on from the copy
 * gives the same output, bit for bit, as one batch. */
static void TestSplitBatch(void) {
    /* A residual gyro offset after calibration (0.02-0.03 °/s). */
    MakeTumble(TUMBLE_COUNT, LabanVector3Make(0.0004f, -0.0003f, 0.0005f), 3, gyr, acc, mag, truth);
    const float dt = DT;
    LabanFilter filter;
    LabanFilterInitialise(&filter, &LabanFilterDefaultSettings);
    LabanFilterRun(&filter, gyr, acc, mag, &dt, 0, TUMBLE_COUNT, whole);
    LabanFilter first;
    LabanFilterInitialise(&first, &LabanFilterDefaultSettings);
    const size_t half = 7001;
    LabanFilterRun(&first, gyr, acc, mag, &dt, 0, half, split);
    LabanFilter saved;
    memcpy(&saved, &first, sizeof saved);
    LabanFilterInitialise(&first, &LabanFilterDefaultSettings); /* the original is gone */
    LabanFilterRun(&saved, &gyr[3 * half], &acc[3 * half], &mag[3 * half], &dt, 0, TUMBLE_COUNT - half,
                 &split[4 * half]);
    CHECK(memcmp(whole, split, sizeof whole) == 0);
    /* And the tumble is tracked: noise of 0.1 °/s and 0.03 m/s², 60 s of turns at up to
     * 36 °/s; a residual offset b drifts the heading by about b·magTimeConstant (0.6°). */
    double worst = 0;
    for (int k = 100; k < TUMBLE_COUNT; k++) {
        const LabanQuaternion q = {whole[4 * k], whole[4 * k + 1], whole[4 * k + 2], whole[4 * k + 3]};
        CHECK_NEAR(sqrt((double)q.w * q.w + (double)q.x * q.x + (double)q.y * q.y + (double)q.z * q.z), 1, 1e-6);
        worst = fmax(worst, Compare(q, truth[k]).total);
    }
    CHECK_NEAR(worst, 0, 1.0);
}

/* Start-up takes the first readings as they come and then averages (gains 1/n); a
 * first reading thrown off by a knock (4 g sideways: 76° of tilt) and a first field
 * 90° off are forgotten as 1/n: the knock's weight is 4 g against n samples of 1 g. */
static void TestWrongStart(void) {
    LabanFilter filter;
    LabanFilterInitialise(&filter, &LabanFilterDefaultSettings);
    const Sample first = Sense(Tumble, 0);
    const LabanVector3 knock = LabanVector3Add(first.accelerometer, LabanVector3Make(4 * GRAVITY, 0, 0));
    const LabanVector3 wrongField = LabanVector3Make(first.magnetometer.y, -first.magnetometer.x, first.magnetometer.z);
    Update(&filter, first.gyroscope, knock, wrongField, DT);
    double inclinationAt1s = 0, totalAt5s = 0;
    for (int k = 1; k <= 1000; k++) {
        const Sample s = Sense(Tumble, k);
        Update(&filter, s.gyroscope, s.accelerometer, s.magnetometer, DT);
        const Errors e = Compare(LabanFilterGetQuaternion(&filter), s.truth);
        if (k == 200) inclinationAt1s = e.inclination;
        if (k == 1000) totalAt5s = e.total;
    }
    CHECK_NEAR(inclinationAt1s, 0, 2.5);
    /* Averaging ends after accelTimeConstant/2 with about 4.1 g·sin 76°/300 = 0.8° left,
     * which the filter then removes with its time constant. */
    CHECK_NEAR(totalAt5s, 0, 0.8);
}

static LabanEuler Still(const double t) {
    (void)t;
    return Euler(10, -5, 120);
}

/* A gyro offset of 0.5 °/s per axis is learned at rest within seconds: 15 s after the
 * rest is found, to e^(-15 s / restBiasTimeConstant) = 0.06 % and the noise of the
 * block means averaged over restBiasTimeConstant (0.004 °/s; checked to 0.01 °/s), and
 * the drift it caused before is corrected with
 * magTimeConstant. Without any rest, in motion, it is learned from the corrections'
 * drift, more slowly. */
static void TestBiasRecovery(void) {
    const float offset = 0.5f * LABAN_RADIANS_PER_DEGREE;
    const LabanVector3 bias = LabanVector3Make(offset, -offset, offset);
    LabanTestRandom random = {7};
    LabanFilter filter;
    LabanFilterInitialise(&filter, &LabanFilterDefaultSettings);
    int restStart = -1;
    for (int k = 0; k < 12000; k++) { /* 60 s still */
        const Sample s = Sense(Still, k);
        Update(&filter, Noisy(&random, LabanVector3Add(s.gyroscope, bias), 0.002), Noisy(&random, s.accelerometer, 0.03),
               Noisy(&random, s.magnetometer, 0.5), DT);
        if (restStart < 0 && LabanFilterGetDiagnostics(&filter).still) restStart = k;
        if (restStart > 0 && k == restStart + 3000) {
            const LabanFilterDiagnostics d = LabanFilterGetDiagnostics(&filter);
            const double perDegree = 1.0 / LABAN_RADIANS_PER_DEGREE;
            CHECK_NEAR(d.bias.x * perDegree, 0.5, 0.01);
            CHECK_NEAR(d.bias.y * perDegree, -0.5, 0.01);
            CHECK_NEAR(d.bias.z * perDegree, 0.5, 0.01);
        }
    }
    /* Rest needs 1 s of quiet gyroscope and accelerometer, and 1 s of steady field after
     * the field's mean has settled (0.5 s). */
    CHECK(restStart > 0 && restStart * DT < 2.5);
    /* The drift before the bias was learned, about 0.5 °/s·(2 s + restBiasTimeConstant),
     * is corrected with magTimeConstant: e^(-56/20) of 2° left after 60 s. */
    const Errors atRest = Compare(LabanFilterGetQuaternion(&filter), Sense(Still, 12000).truth);
    CHECK_NEAR(atRest.inclination, 0, 0.1);
    CHECK_NEAR(atRest.heading, 0, 0.25);

    LabanFilterInitialise(&filter, &LabanFilterDefaultSettings);
    double worstLate = 0;
    for (int k = 0; k < 80000; k++) { /* 400 s of tumbling, never still */
        const Sample s = Sense(Tumble, k);
        Update(&filter, Noisy(&random, LabanVector3Add(s.gyroscope, bias), 0.002), Noisy(&random, s.accelerometer, 0.03),
               Noisy(&random, s.magnetometer, 0.5), DT);
        CHECK(!LabanFilterGetDiagnostics(&filter).still);
        if (k == 60000) {
            /* After 300 s the offset is at least half learned on every axis. */
            const LabanFilterDiagnostics d = LabanFilterGetDiagnostics(&filter);
            CHECK_NEAR(d.bias.x, bias.x, 0.5 * offset);
            CHECK_NEAR(d.bias.y, bias.y, 0.5 * offset);
            CHECK_NEAR(d.bias.z, bias.z, 0.5 * offset);
        }
        if (k > 70000) worstLate = fmax(worstLate, Compare(LabanFilterGetQuaternion(&filter), s.truth).total);
    }
    CHECK_NEAR(worstLate, 0, 1.5);
}

static void TestLinearAcceleration(void) {
    LabanFilter filter;
    LabanFilterInitialise(&filter, &LabanFilterDefaultSettings);
    double worst = 0;
    for (int k = 0; k < 8000; k++) {
        const Sample s = Sense(PitchSwing, k);
        const double t = k * (double)DT;
        const double phase = fmod(t, 4.0);
        /* Out and back: +5 m/s² then -5 m/s² along North, the body ends where it started. */
        const float push = t > 5.0 && phase < 1.0 ? (phase < 0.5f ? 5.0f : -5.0f) : 0.0f;
        const LabanVector3 a = LabanQuaternionRotateInverse(s.truth, LabanVector3Make(push, 0, GRAVITY));
        Update(&filter, s.gyroscope, a, s.magnetometer, DT);
        worst = fmax(worst, Compare(LabanFilterGetQuaternion(&filter), s.truth).inclination);
    }
    const double deltaV = 2.5, tau = LabanFilterDefaultSettings.accelTimeConstant;
    CHECK_NEAR(worst, 0, atan(2 * deltaV / (exp(1.0) * tau) / GRAVITY) * 180 / 3.14159265358979);
}

/* A magnet brought near for 10 s (field 60 % stronger and turned 40°): flagged, heading
 * held on the gyroscope within 1°, and roll and pitch untouched. */
static void TestMagneticDisturbance(void) {
    LabanFilter filter;
    LabanFilterInitialise(&filter, &LabanFilterDefaultSettings);
    double worstHeading = 0, worstInclination = 0;
    int flagged = 0;
    for (int k = 0; k < 12000; k++) {
        const Sample s = Sense(HeadingTurn, k);
        LabanVector3 m = s.magnetometer;
        const bool magnet = k >= 6000 && k < 8000;
        if (magnet) {
            const LabanQuaternion turn = LabanQuaternionFromEuler(Euler(0, 0, 40));
            m = LabanQuaternionRotateInverse(s.truth, LabanVector3Scale(LabanQuaternionRotate(turn, Field()), 1.6f));
        }
        Update(&filter, s.gyroscope, s.accelerometer, m, DT);
        const Errors e = Compare(LabanFilterGetQuaternion(&filter), s.truth);
        worstHeading = fmax(worstHeading, e.heading);
        worstInclination = fmax(worstInclination, e.inclination);
        flagged += magnet && LabanFilterGetDiagnostics(&filter).magDisturbed;
    }
    CHECK(flagged > 1900);
    CHECK(!LabanFilterGetDiagnostics(&filter).magDisturbed);
    CHECK_NEAR(worstHeading, 0, 1.0);
    CHECK_NEAR(worstInclination, 0, 0.05);
}

/* The magnetometer corrects heading only: two estimators fed the same gyroscope and
 * accelerometer, one with a field turned 30° and dipping 20° more, agree on roll and
 * pitch exactly when the bias is not learned in motion; with it, the field reaches the
 * tilt only through the gyro bias, and by a little. */
static void TestMagnetometerNeverTilts(void) {
    LabanFilterSettings fixedBias = LabanFilterDefaultSettings;
    fixedBias.biasMeasurementNoise = 1e30f;
    const LabanFilterSettings *const settings[2] = {&fixedBias, &LabanFilterDefaultSettings};
    const double tolerance[2] = {1e-3, 0.2};
    const LabanQuaternion skew = LabanQuaternionFromEuler(Euler(20, 0, 30));
    for (int i = 0; i < 2; i++) {
        LabanFilter a, b;
        LabanFilterInitialise(&a, settings[i]);
        LabanFilterInitialise(&b, settings[i]);
        double worst = 0;
        for (int k = 0; k < 6000; k++) {
            const Sample s = Sense(Tumble, k);
            Update(&a, s.gyroscope, s.accelerometer, s.magnetometer, DT);
            const LabanVector3 skewed = LabanQuaternionRotateInverse(s.truth, LabanQuaternionRotate(skew, Field()));
            Update(&b, s.gyroscope, s.accelerometer, skewed, DT);
            worst = fmax(worst, Compare(LabanFilterGetQuaternion(&a), LabanFilterGetQuaternion(&b)).inclination);
        }
        CHECK_NEAR(worst, 0, tolerance[i]);
    }
}

/* NaN, infinite and zero magnetometer samples, NaN gyroscope or accelerometer rows and a
 * negative dt are skipped: the state stays finite and the estimate tracks. Missing
 * magnetometer samples (every 4th present, as at 50 Hz) still give the heading. */
static void TestBadSamples(void) {
    LabanFilter filter;
    LabanFilterInitialise(&filter, &LabanFilterDefaultSettings);
    double worst = 0;
    for (int k = 0; k < 8000; k++) {
        const Sample s = Sense(Tumble, k);
        LabanVector3 g = s.gyroscope, a = s.accelerometer, m = s.magnetometer;
        float dt = DT;
        switch (k % 4) {
        case 1: m = LabanVector3Make(NAN, NAN, NAN); break;
        case 2: m = LabanVector3Make(0, 0, 0); break;
        case 3: m = LabanVector3Make(INFINITY, 0, 0); break;
        default: break;
        }
        if (k % 97 == 50) {
            /* A bad row in place of a sample: its time is lost too. */
            Update(&filter, LabanVector3Make(NAN, 0, 0), a, m, dt);
            Update(&filter, g, LabanVector3Make(0, NAN, 0), m, dt);
            Update(&filter, g, a, m, -1.0f);
            Update(&filter, g, a, m, NAN);
        }
        Update(&filter, g, a, m, dt);
        const LabanQuaternion q = LabanFilterGetQuaternion(&filter);
        CHECK(isfinite(q.w) && isfinite(q.x) && isfinite(q.y) && isfinite(q.z));
        if (k > 200) worst = fmax(worst, Compare(q, s.truth).total);
    }
    CHECK_NEAR(worst, 0, 0.1);
    const LabanFilterDiagnostics d = LabanFilterGetDiagnostics(&filter);
    CHECK(isfinite(d.bias.x) && isfinite(d.bias.y) && isfinite(d.bias.z) && isfinite(d.magNormReference));
    CHECK_NEAR(d.magNormReference, LabanVector3Norm(Field()), 0.05);
    CHECK_NEAR(d.magDipReference, 60.0, 0.1);
    /* Without any magnetometer the state is still finite and roll/pitch are right. */
    LabanFilterInitialise(&filter, &LabanFilterDefaultSettings);
    for (int k = 0; k < 2000; k++) {
        const Sample s = Sense(Tumble, k);
        Update(&filter, s.gyroscope, s.accelerometer, LabanVector3Make(NAN, NAN, NAN), DT);
        if (k > 10) worst = fmax(worst, Compare(LabanFilterGetQuaternion(&filter), s.truth).inclination);
    }
    CHECK_NEAR(worst, 0, 0.1);
}

/* The declination setting turns the output heading east by that much, nothing else. */
static void TestDeclination(void) {
    LabanFilterSettings settings = LabanFilterDefaultSettings;
    settings.declination = -12.5f;
    LabanFilter magnetic, geographic;
    LabanFilterInitialise(&magnetic, &LabanFilterDefaultSettings);
    LabanFilterInitialise(&geographic, &settings);
    for (int k = 0; k < 400; k++) {
        const Sample s = Sense(Still, k);
        Update(&magnetic, s.gyroscope, s.accelerometer, s.magnetometer, DT);
        Update(&geographic, s.gyroscope, s.accelerometer, s.magnetometer, DT);
    }
    const LabanEuler m = LabanQuaternionToEuler(LabanFilterGetQuaternion(&magnetic));
    const LabanEuler g = LabanQuaternionToEuler(LabanFilterGetQuaternion(&geographic));
    CHECK_NEAR(LabanTestAngleDifference(g.heading, m.heading), -12.5, 1e-3);
    CHECK_NEAR(g.roll, m.roll, 1e-3);
    CHECK_NEAR(g.pitch, m.pitch, 1e-3);
}

/* LabanAngleSinCos out of ±180° (a declination of any size reaches it): whole turns away,
 * the same answer as within the turn, an infinity NaN. */
static void TestSinCosOutOfRange(void) {
    const double kPi = 3.14159265358979323846;
    const float angles[] = {180.0f, -180.0f, 180.5f, -181.0f, 359.75f, 540.0f, 750.25f, -1000.5f, 123456.25f,
                            -7654321.0f, 16777000.0f};
    double worst = 0;
    for (size_t i = 0; i < sizeof angles / sizeof angles[0]; i++) {
        const double exact = fmod((double)angles[i], 360.0) * kPi / 180.0;
        float s, c;
        LabanAngleSinCos(angles[i], &s, &c);
        worst = fmax(worst, fmax(fabs(s - sin(exact)), fabs(c - cos(exact))));
    }
    printf("sin/cos out of the turn: worst %.2e\n", worst);
    CHECK(worst < 1e-6);
    /* Huge angles (2^24° and beyond: the float's spacing there is 2° or more) still give a unit (cos, sin). */
    const float huge[] = {3.0e9f, -1.0e20f, 3.4e38f};
    for (size_t i = 0; i < sizeof huge / sizeof huge[0]; i++) {
        float s, c;
        LabanAngleSinCos(huge[i], &s, &c);
        CHECK_NEAR(s * s + c * c, 1.0, 1e-6);
    }
    float s, c;
    LabanAngleSinCos((float)INFINITY, &s, &c);
    CHECK(isnan(s) && isnan(c));
    LabanAngleSinCos(NAN, &s, &c);
    CHECK(isnan(s) && isnan(c));
}

/* LabanLevelTurnTo (the declination's turn, smooth's heading turns) without a
 * trigonometric function: the half angle's cosine and sine against libm's in double,
 * within 2^k·6e-8 for k halvings to 1/16 rad (4e-6 at π); an infinity gives NaN. */
static void TestTurnTo(void) {
    const double angles[] = {0.0, 1e-6, -0.003, 0.0625, 0.07, -0.5, 1.0, 2.0, -3.0, 3.14159265, -3.14159265, 6.0, -20.0};
    double worst = 0, worstPi = 0;
    for (size_t i = 0; i < sizeof angles / sizeof angles[0]; i++) {
        float turn[2];
        LabanLevelTurnTo(turn, (float)angles[i]);
        const double half = 0.5 * (double)(float)angles[i];
        const double error = fmax(fabs(turn[0] - cos(half)), fabs(turn[1] - sin(half)));
        if (fabs(angles[i]) <= 3.2) worstPi = fmax(worstPi, error);
        worst = fmax(worst, error);
    }
    printf("LabanLevelTurnTo: worst %.2e within ±π, %.2e to 20 rad\n", worstPi, worst);
    CHECK(worstPi < 4e-6);
    CHECK(worst < 2e-5);
    float turn[2];
    LabanLevelTurnTo(turn, (float)INFINITY);
    CHECK(isnan(turn[0]) && isnan(turn[1]));
}

int main(void) {
    TestFrames();
    TestSplitBatch();
    TestWrongStart();
    TestBiasRecovery();
    TestLinearAcceleration();
    TestMagneticDisturbance();
    TestMagnetometerNeverTilts();
    TestBadSamples();
    TestDeclination();
    TestSinCosOutOfRange();
    TestTurnTo();
    return LabanTestFinish("test_filter");
}
