/* The offline estimator (LabanSmoothFilter) against the causal one on synthetic motion with
 * known truth: more accurate in inclination and heading, no lag on a drifting gyro,
 * the declination applied, no magnetometer and bad rows handled. */
#include <stdlib.h>

#include "LabanQuaternion.h"
#include "LabanSmoothFilter.h"
#include "LabanTest.h"

#define DT 0.005f
#define COUNT 24000 /* 120 s */
#define PI 3.14159265358979

static float gyr[3 * COUNT], acc[3 * COUNT], mag[3 * COUNT];
static float smooth[4 * COUNT], causal[4 * COUNT], work[7 * COUNT];
static LabanQuaternion truth[COUNT];

static double Gaussian(LabanTestRandom *const random) {
    double sum = 0;
    for (int i = 0; i < 12; i++) sum += LabanTestUniform(random, 0, 1);
    return sum - 6.0;
}

/* Tumbling with pushes of linear acceleration, gyro noise 0.1 °/s and a residual offset
 * of (0.02, -0.03, 0.05) °/s, accelerometer noise 0.03 m/s², field (25, 0, -43.3) µT
 * with 0.5 µT of noise at 67 Hz (NaN between samples). */
static void Make(const LabanVector3 offset) {
    LabanTestRandom random = {77};
    const LabanVector3 field = LabanVector3Make(25.0f, 0.0f, -43.3f);
    for (int k = 0; k < COUNT; k++) {
        const double t = k * (double)DT;
        const LabanEuler e0 = {(float)(40 * sin(0.7 * t)), (float)(30 * sin(0.45 * t + 1)), (float)(200 * sin(0.05 * t))};
        const double tb = (k - 1) * (double)DT;
        const LabanEuler e1 = {(float)(40 * sin(0.7 * tb)), (float)(30 * sin(0.45 * tb + 1)), (float)(200 * sin(0.05 * tb))};
        truth[k] = LabanQuaternionFromEuler(e0);
        LabanQuaternion delta = LabanQuaternionMultiply(LabanQuaternionConjugate(LabanQuaternionFromEuler(e1)), truth[k]);
        const float scale = (delta.w < 0 ? -2.0f : 2.0f) / DT;
        const LabanVector3 rate = LabanVector3Make(delta.x * scale, delta.y * scale, delta.z * scale);
        const double phase = fmod(t, 6.0);
        const float push = phase < 0.5 ? 3.0f : (phase < 1.0 ? -3.0f : 0.0f); /* m/s² along north */
        const LabanVector3 a = LabanQuaternionRotateInverse(truth[k], LabanVector3Make(push, 0, 9.81f));
        const LabanVector3 m = LabanQuaternionRotateInverse(truth[k], field);
        for (int i = 0; i < 3; i++) {
            const float noise = (float)Gaussian(&random);
            gyr[3 * k + i] = (&rate.x)[i] + (&offset.x)[i] + 0.0017f * noise;
            acc[3 * k + i] = (&a.x)[i] + 0.03f * (float)Gaussian(&random);
            mag[3 * k + i] = k % 3 == 0 ? (&m.x)[i] + 0.5f * (float)Gaussian(&random) : NAN;
        }
    }
}

typedef struct {
    double inclination, heading; /* RMS, degrees */
    double signedHeading;        /* mean heading error, degrees (east positive): a lag shows here */
} Rms;

static Rms Score(const float *const quaternions, const int from) {
    double sumI = 0, sumH = 0, sumSigned = 0;
    for (int k = from; k < COUNT; k++) {
        const LabanQuaternion q = {quaternions[4 * k], quaternions[4 * k + 1], quaternions[4 * k + 2],
                                   quaternions[4 * k + 3]};
        const LabanQuaternion e = LabanQuaternionMultiply(q, LabanQuaternionConjugate(truth[k]));
        const double n = sqrt((double)e.w * e.w + (double)e.x * e.x + (double)e.y * e.y + (double)e.z * e.z);
        const double w = e.w / n, z = e.z / n, level = sqrt(w * w + z * z);
        const double heading = 2 * atan(fabs(z / w)) * 180 / PI;
        const double inclination = 2 * acos(level > 1 ? 1 : level) * 180 / PI;
        sumI += inclination * inclination;
        sumH += heading * heading;
        sumSigned += -2 * atan(z / w) * 180 / PI;
    }
    const Rms r = {sqrt(sumI / (COUNT - from)), sqrt(sumH / (COUNT - from)), sumSigned / (COUNT - from)};
    return r;
}

/* On the same data the smoother is at least as accurate as the causal estimator: here
 * the errors come from the pushes (which a zero-phase filter spreads symmetrically
 * rather than removes) and from the sensors' noise. */
static void TestAsAccurateAsCausal(void) {
    Make(LabanVector3Make(0.02f * (float)(PI / 180), -0.03f * (float)(PI / 180), 0.05f * (float)(PI / 180)));
    const float dt = DT;
    LabanFilter filter;
    LabanFilterInitialise(&filter, &LabanSmoothFilterDefaultSettings.estimator);
    LabanFilterRun(&filter, gyr, acc, mag, &dt, 0, COUNT, causal);
    CHECK(LabanSmoothFilterWorkspaceSize(COUNT) == 7 * COUNT);
    LabanSmoothFilterRun(&LabanSmoothFilterDefaultSettings, gyr, acc, mag, &dt, 0, COUNT, smooth, work);
    const Rms c = Score(causal, 200), s = Score(smooth, 200);
    printf("causal inclination %.3f heading %.3f; smooth %.3f %.3f (RMS degrees)\n", c.inclination, c.heading,
           s.inclination, s.heading);
    CHECK(s.inclination < 1.05 * c.inclination);
    CHECK(s.heading < 1.1 * c.heading);
    CHECK(s.inclination < 0.5 && s.heading < 0.7);
    for (int k = 0; k < 4 * COUNT; k++) CHECK(isfinite(smooth[k]));
}

/* A gyro offset the causal pass is still learning (0.2 °/s about Z, no rest): the
 * causal heading lags behind the drift (a mean error of the drift's sign), the
 * two-sided window does not. */
static void TestNoLagOnDrift(void) {
    Make(LabanVector3Make(0, 0, 0.2f * (float)(PI / 180)));
    const float dt = DT;
    LabanFilter filter;
    LabanFilterInitialise(&filter, &LabanSmoothFilterDefaultSettings.estimator);
    LabanFilterRun(&filter, gyr, acc, mag, &dt, 0, COUNT, causal);
    LabanSmoothFilterRun(&LabanSmoothFilterDefaultSettings, gyr, acc, mag, &dt, 0, COUNT, smooth, work);
    const Rms c = Score(causal, 2000), s = Score(smooth, 2000);
    printf("drift: mean heading error causal %.3f smooth %.3f; RMS %.3f %.3f\n", c.signedHeading, s.signedHeading,
           c.heading, s.heading);
    CHECK(fabs(s.signedHeading) < 0.3 * fabs(c.signedHeading));
    CHECK(s.heading < c.heading);
}

/* Declination east turns the heading east and nothing else; without a magnetometer the
 * output is finite and level (inclination as good as with one). */
static void TestDeclinationAndNoMagnetometer(void) {
    Make(LabanVector3Make(0, 0, 0));
    const float dt = DT;
    LabanSmoothFilterSettings east = LabanSmoothFilterDefaultSettings;
    east.estimator.declination = 10.0f;
    LabanSmoothFilterRun(&LabanSmoothFilterDefaultSettings, gyr, acc, mag, &dt, 0, COUNT, smooth, work);
    LabanSmoothFilterRun(&east, gyr, acc, mag, &dt, 0, COUNT, causal, work);
    for (int k = 0; k < COUNT; k += 997) {
        const LabanEuler a = LabanQuaternionToEuler((LabanQuaternion){smooth[4 * k], smooth[4 * k + 1],
                                                                       smooth[4 * k + 2], smooth[4 * k + 3]});
        const LabanEuler b = LabanQuaternionToEuler((LabanQuaternion){causal[4 * k], causal[4 * k + 1],
                                                                       causal[4 * k + 2], causal[4 * k + 3]});
        CHECK_NEAR(LabanTestAngleDifference(b.heading, a.heading), 10.0, 1e-3);
        CHECK_NEAR(b.roll, a.roll, 1e-3);
    }
    const Rms withField = Score(smooth, 200);
    LabanSmoothFilterRun(&LabanSmoothFilterDefaultSettings, gyr, acc, NULL, &dt, 0, COUNT, smooth, work);
    const Rms without = Score(smooth, 200);
    CHECK_NEAR(without.inclination, withField.inclination, 0.05);
    for (int k = 0; k < 4 * COUNT; k++) CHECK(isfinite(smooth[k]));
}

/* NaN rows of every sensor, and a one-sample recording, never give a NaN. */
static void TestBadRows(void) {
    Make(LabanVector3Make(0, 0, 0));
    for (int k = 500; k < COUNT; k += 701) {
        gyr[3 * k] = NAN;
        acc[3 * k + 1] = NAN;
        mag[3 * k + 2] = INFINITY;
    }
    const float dt = DT;
    LabanSmoothFilterRun(&LabanSmoothFilterDefaultSettings, gyr, acc, mag, &dt, 0, COUNT, smooth, work);
    for (int k = 0; k < 4 * COUNT; k++) CHECK(isfinite(smooth[k]));
    const Rms r = Score(smooth, 200);
    CHECK(r.inclination < 1.0 && r.heading < 1.5);
    LabanSmoothFilterRun(&LabanSmoothFilterDefaultSettings, gyr, acc, mag, &dt, 0, 1, smooth, work);
    CHECK(isfinite(smooth[0]) && fabs(smooth[0] * smooth[0] + smooth[1] * smooth[1] + smooth[2] * smooth[2] +
                                      smooth[3] * smooth[3] - 1) < 1e-5);
    LabanSmoothFilterRun(&LabanSmoothFilterDefaultSettings, gyr, acc, mag, &dt, 0, 0, smooth, work); /* nothing to do */
}

int main(void) {
    TestAsAccurateAsCausal();
    TestNoLagOnDrift();
    TestDeclinationAndNoMagnetometer();
    TestBadRows();
    return LabanTestFinish("test_smooth");
}
