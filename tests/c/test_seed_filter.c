/* The seed's estimator (LabanSeedFilter): its kalman2 use against a matrix-form Kalman
 * filter in double (ReferenceKalman.h), heading wrap-around, frames, and bad samples. */
#include <string.h>

#include "LabanAttitude.h"
#include "LabanSeedFilter.h"
#include "LabanTest.h"
#include "ReferenceKalman.h"

#define DT 0.005
#define PI 3.14159265358979

static double Gaussian(LabanTestRandom *const random) {
    double sum = 0;
    for (int i = 0; i < 12; i++) sum += LabanTestUniform(random, 0, 1);
    return sum - 6.0;
}

/* A swing about body X only (pitch 0, no rate about Y or Z): the Euler-rate mapping is
 * the identity for roll, so the roll filter must be exactly the matrix-form filter fed
 * u = Δωx/Δt and z = atan2(ay, az), with noisy sensors and the magnetometer at 75 Hz. */
static void TestRollAgainstMatrixForm(void) {
    LabanTestRandom random = {31};
    LabanSeedFilter filter;
    LabanSeedFilterInitialise(&filter, &LabanSeedFilterDefaultSettings);
    const LabanSeedFilterNoise *const n = &LabanSeedFilterDefaultSettings.tilt;
    ReferenceKalman reference = {{0, 0}, {{0, 0}, {0, 0}}};
    double previousRate = 0, worstAngle = 0, worstRate = 0, worstP = 0;
    for (int k = 0; k < 4000; k++) {
        const double t = k * DT;
        const double truth = 40 * sin(0.8 * t) * PI / 180; /* rad */
        const double rate = 40 * 0.8 * cos(0.8 * t) * PI / 180 + 0.002 * Gaussian(&random);
        const double ay = 9.81 * sin(truth) + 0.1 * Gaussian(&random), az = 9.81 * cos(truth) + 0.1 * Gaussian(&random);
        const LabanVector3 gyro = LabanVector3Make((float)rate, 0, 0);
        const LabanVector3 accel = LabanVector3Make(0, (float)ay, (float)az);
        const LabanVector3 mag = LabanVector3Make(20, (float)(-40 * sin(truth)), (float)(-40 * cos(truth)));
        LabanSeedFilterUpdate(&filter, &gyro, &accel, &mag, (float)DT);
        /* The reference sees what the filter saw: the float32 readings. */
        const double z = atan2((double)accel.y, (double)accel.z) * 180 / PI;
        const double rateDeg = (double)gyro.x * 180 / PI;
        if (k == 0) {
            reference.x[0] = z;
            reference.x[1] = rateDeg;
            reference.p[0][0] = n->r;
            reference.p[1][1] = 100;
        } else {
            const double u = (rateDeg - previousRate) / DT;
            ReferenceKalmanPredict(&reference, (double)n->angleNoise * n->angleNoise * DT,
                                   (double)n->rateNoise * n->rateNoise * DT, u, DT);
            /* The innovation wrapped into ±180°, as a textbook filter on an angle does. */
            ReferenceKalmanUpdate(&reference, n->r, reference.x[0] + LabanTestAngleDifference(z, reference.x[0]));
        }
        previousRate = rateDeg;
        worstAngle = fmax(worstAngle, fabs(filter.roll.x[0] - reference.x[0]));
        worstRate = fmax(worstRate, fabs(filter.roll.x[1] - reference.x[1]));
        worstP = fmax(worstP, fabs(filter.roll.p[0][0] - reference.p[0][0]) / reference.p[0][0]);
    }
    /* float32 state against double: rounding only. */
    CHECK_NEAR(worstAngle, 0, 2e-3);
    CHECK_NEAR(worstRate, 0, 2e-2);
    CHECK_NEAR(worstP, 0, 1e-4);
    CHECK_NEAR(filter.pitch.x[0], 0, 1e-6); /* nothing leaks into pitch */
}

/* A level turn about body Z at -30 °/s (heading grows through 360 -> 0 four times): the
 * heading filter is the matrix-form filter with the innovation wrapped into ±180°, and
 * the estimate stays within 1° of the truth across the wrap. */
static void TestHeadingWrap(void) {
    LabanSeedFilter filter;
    LabanSeedFilterInitialise(&filter, &LabanSeedFilterDefaultSettings);
    const LabanSeedFilterNoise *const n = &LabanSeedFilterDefaultSettings.heading;
    ReferenceKalman reference = {{0, 0}, {{0, 0}, {0, 0}}};
    double previousRate = 0, worstState = 0, worstTruth = 0;
    for (int k = 0; k < 10000; k++) {
        const double heading = fmod(10 + 30 * k * DT, 360.0); /* degrees, clockwise */
        const double h = heading * PI / 180;
        const LabanVector3 gyro = LabanVector3Make(0, 0, (float)(-30 * PI / 180));
        /* Field of a level sensor heading h: north seen at -h about Up. */
        const LabanVector3 mag = LabanVector3Make((float)(20 * cos(h)), (float)(20 * sin(h)), -40);
        const LabanVector3 level = LabanVector3Make(0, 0, 9.81f);
        const int hasMag = k % 3 == 0;
        LabanSeedFilterUpdate(&filter, &gyro, &level, hasMag ? &mag : NULL, (float)DT);
        const double z = hasMag ? fmod(atan2((double)mag.y, (double)mag.x) * 180 / PI + 360, 360) : NAN;
        const double rate = (double)(-gyro.z) * 180 / PI;
        if (k == 0) {
            reference.x[0] = z;
            reference.x[1] = rate;
            reference.p[0][0] = n->r;
            reference.p[1][1] = 100;
        } else {
            ReferenceKalmanPredict(&reference, (double)n->angleNoise * n->angleNoise * DT,
                                   (double)n->rateNoise * n->rateNoise * DT, (rate - previousRate) / DT, DT);
            if (!isnan(z)) {
                ReferenceKalmanUpdate(&reference, n->r, reference.x[0] + LabanTestAngleDifference(z, reference.x[0]));
            }
        }
        previousRate = rate;
        const double estimate = LabanSeedFilterGetEuler(&filter).heading;
        CHECK(estimate >= 0 && estimate < 360);
        worstState = fmax(worstState, fabs(LabanTestAngleDifference(estimate, reference.x[0])));
        worstTruth = fmax(worstTruth, fabs(LabanTestAngleDifference(estimate, heading)));
    }
    CHECK_NEAR(worstState, 0, 2e-3);
    CHECK_NEAR(worstTruth, 0, 0.01);
}

/* Frames: about body X only roll changes, about body Y only pitch; the quaternion says
 * the same as the angles. */
static void TestFrames(void) {
    for (int axis = 0; axis < 2; axis++) {
        LabanSeedFilter filter;
        LabanSeedFilterInitialise(&filter, &LabanSeedFilterDefaultSettings);
        double worst = 0, other = 0;
        for (int k = 0; k < 2000; k++) {
            const double angle = 30 * sin(0.5 * k * DT) * PI / 180, rate = 30 * 0.5 * cos(0.5 * k * DT) * PI / 180;
            LabanVector3 gyro = LabanVector3Make(0, 0, 0), accel;
            if (axis == 0) {
                gyro.x = (float)rate;
                accel = LabanVector3Make(0, (float)(9.81 * sin(angle)), (float)(9.81 * cos(angle)));
            } else {
                gyro.y = (float)rate;
                accel = LabanVector3Make((float)(-9.81 * sin(angle)), 0, (float)(9.81 * cos(angle)));
            }
            const LabanVector3 none = LabanVector3Make(NAN, NAN, NAN);
            LabanSeedFilterUpdate(&filter, &gyro, &accel, &none, (float)DT);
            const LabanEuler e = LabanSeedFilterGetEuler(&filter);
            const LabanEuler fromQuaternion = LabanQuaternionToEuler(LabanSeedFilterGetQuaternion(&filter));
            worst = fmax(worst, fabs((axis == 0 ? e.roll : e.pitch) - angle * 180 / PI));
            other = fmax(other, fabs(axis == 0 ? e.pitch : e.roll));
            CHECK_NEAR(fromQuaternion.roll, e.roll, 1e-3);
            CHECK_NEAR(fromQuaternion.pitch, e.pitch, 1e-3);
        }
        CHECK_NEAR(worst, 0, 0.05);
        CHECK_NEAR(other, 0, 1e-4);
    }
}

/* Tilted (roll and pitch in every quadrant of the Euler-rate mapping's sines and
 * cosines) and turning about the vertical at 20 °/s with no field after the first: the
 * mapping must give heading' = -20 °/s and roll' = pitch' = 0 (the body rate is the
 * vertical's, (-sin θ, sin φ cos θ, cos φ cos θ)·Ω), so the heading is the integral of
 * the gyroscope and roll and pitch stay where the accelerometer puts them. */
static void TestTurnWhileTilted(void) {
    const double cases[][2] = {{30, -20}, {150, 60}, {-100, 35}, {-170, -75}, {5, 85}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const double roll = cases[i][0] * PI / 180, pitch = cases[i][1] * PI / 180, turn = 20 * PI / 180;
        const double sr = sin(roll), cr = cos(roll), sp = sin(pitch), cp = cos(pitch);
        const LabanVector3 gyro = LabanVector3Make((float)(-sp * turn), (float)(sr * cp * turn), (float)(cr * cp * turn));
        const LabanVector3 accel = LabanVector3Make((float)(-sp * 9.81), (float)(sr * cp * 9.81), (float)(cr * cp * 9.81));
        /* The field (20, 0, -40) µT in NWU at heading 0, seen in the body: Rx(φ)ᵀ Ry(θ)ᵀ. */
        const double nx = 20 * cp + 40 * sp, nz = 20 * sp - 40 * cp;
        const LabanVector3 field = LabanVector3Make((float)nx, (float)(sr * nz), (float)(cr * nz));
        LabanSeedFilter filter;
        LabanSeedFilterInitialise(&filter, &LabanSeedFilterDefaultSettings);
        double worstRoll = 0, worstPitch = 0, worstHeading = 0;
        for (int k = 0; k < 400; k++) {
            LabanSeedFilterUpdate(&filter, &gyro, &accel, k == 0 ? &field : NULL, (float)DT);
            const LabanEuler e = LabanSeedFilterGetEuler(&filter);
            worstRoll = fmax(worstRoll, fabs(LabanTestAngleDifference(e.roll, cases[i][0])));
            worstPitch = fmax(worstPitch, fabs(e.pitch - cases[i][1]));
            worstHeading = fmax(worstHeading, fabs(LabanTestAngleDifference(e.heading, -20 * k * DT)));
        }
        /* float32 rounding only: the heading adds 0.1° per step to a state near 360°
         * (ulp 3e-5°), 400 times; the roll state's ulp at 150° (1.5e-5°) reaches the
         * rate through the gain K2 ~ 1/s. */
        CHECK_NEAR(worstRoll, 0, 1e-4);
        CHECK_NEAR(worstPitch, 0, 1e-4);
        CHECK_NEAR(worstHeading, 0, 5e-3);
        CHECK_NEAR(filter.heading.x[1], -20, 1e-4);
        CHECK_NEAR(filter.roll.x[1], 0, 5e-3);
        CHECK_NEAR(filter.pitch.x[1], 0, 1e-4);
    }
}

/* NaN rows and a bad dt leave the state as it was; a zero accelerometer or a field
 * along gravity is a prediction-only step. */
static void TestBadSamples(void) {
    LabanSeedFilter filter;
    LabanSeedFilterInitialise(&filter, &LabanSeedFilterDefaultSettings);
    const LabanVector3 gyro = LabanVector3Make(0.01f, 0, 0);
    const LabanVector3 accel = LabanVector3Make(0, 1, 9.7f);
    const LabanVector3 mag = LabanVector3Make(20, 0, -40);
    for (int k = 0; k < 400; k++) LabanSeedFilterUpdate(&filter, &gyro, &accel, &mag, (float)DT);
    const LabanSeedFilter saved = filter;
    const LabanVector3 nanGyro = LabanVector3Make(NAN, 0, 0), infiniteAccel = LabanVector3Make(0, INFINITY, 0);
    LabanSeedFilterUpdate(&filter, &nanGyro, &accel, &mag, (float)DT);
    LabanSeedFilterUpdate(&filter, &gyro, &infiniteAccel, &mag, (float)DT);
    LabanSeedFilterUpdate(&filter, &gyro, &accel, &mag, -1.0f);
    LabanSeedFilterUpdate(&filter, &gyro, &accel, &mag, NAN);
    CHECK(filter.roll.x[0] == saved.roll.x[0] && filter.heading.x[0] == saved.heading.x[0] &&
          filter.roll.p[0][0] == saved.roll.p[0][0]);
    const LabanVector3 zero = LabanVector3Make(0, 0, 0), vertical = LabanVector3Make(0, 0, -40);
    LabanSeedFilterUpdate(&filter, &gyro, &zero, &vertical, (float)DT);
    const LabanEuler e = LabanSeedFilterGetEuler(&filter);
    CHECK(isfinite(e.roll) && isfinite(e.pitch) && isfinite(e.heading));
    CHECK(filter.roll.p[0][0] > saved.roll.p[0][0]); /* predicted, not updated */
    CHECK_NEAR(e.roll, atan2(1, 9.7) * 180 / PI + 0.01 * DT * 180 / PI, 0.02);
}

/* Roll and pitch share one covariance (computed for roll, copied to pitch) while both
 * are predicted; a prediction refused for one of them alone (an absurd but finite rate,
 * whose change per dt overflows) parts them, and pitch then runs as a filter of its own. */
static void TestSharedTiltCovariance(void) {
    LabanSeedFilter filter;
    LabanSeedFilterInitialise(&filter, &LabanSeedFilterDefaultSettings);
    const LabanVector3 gyro = LabanVector3Make(0.01f, 0.002f, 0), accel = LabanVector3Make(0, 1, 9.7f);
    for (int k = 0; k < 200; k++) LabanSeedFilterUpdate(&filter, &gyro, &accel, NULL, (float)DT);
    CHECK(filter.tiltShared && memcmp(filter.pitch.p, filter.roll.p, sizeof filter.roll.p) == 0);
    /* Pitch as a kalman2 filter of its own on what this sample gives it. */
    LabanKalman2 pitch = filter.pitch;
    const LabanVector3 spin = LabanVector3Make(1e36f, 0, 0);
    LabanRollPitch tilt;
    CHECK(LabanAttitudeRollPitch(accel, &tilt) == LABAN_ATTITUDE_OK);
    const float pitchRate = 0.0f; /* pitch' = cos φ ωy - sin φ ωz of `spin`, °/s */
    CHECK(LabanKalman2Predict(&pitch, (pitchRate - filter.rates[1]) / (float)DT, (float)DT));
    (void)LabanKalman2Update(&pitch, tilt.pitch);
    const float roll[2][2] = {{filter.roll.p[0][0], filter.roll.p[0][1]}, {filter.roll.p[1][0], filter.roll.p[1][1]}};
    LabanSeedFilterUpdate(&filter, &spin, &accel, NULL, (float)DT);
    CHECK(!filter.tiltShared);
    CHECK_NEAR(filter.pitch.x[0], pitch.x[0], 1e-6);
    CHECK_NEAR(filter.pitch.p[0][0], pitch.p[0][0], 1e-9);
    CHECK(filter.roll.p[0][0] < roll[0][0]); /* roll: updated, not predicted */
    CHECK(filter.pitch.p[0][0] != filter.roll.p[0][0]);
}

int main(void) {
    TestRollAgainstMatrixForm();
    TestHeadingWrap();
    TestFrames();
    TestTurnWhileTilted();
    TestSharedTiltCovariance();
    TestBadSamples();
    return LabanTestFinish("test_seed_filter");
}
