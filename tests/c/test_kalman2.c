/* kalman2 against an independent general matrix-form Kalman filter in double
 * precision (x = A x + B u, P = A P Aᵀ + Q, K = P Hᵀ (H P Hᵀ + R)⁻¹, x += K (z - H x),
 * P = (I - K H) P) on seeded random sequences, and the seed's notes on R and Q. */
#include <string.h>

#include "LabanKalman2.h"
#include "LabanTest.h"
#include "ReferenceKalman.h"

/* Largest |value| of column `column` of an N×width table (the component's scale). */
static double ColumnScale(const double *const table, const int rows, const int width, const int column) {
    double scale = 0;
    for (int k = 0; k < rows; k++) {
        scale = fmax(scale, fabs(table[k * width + column]));
    }
    return scale;
}

/* Ranges: q1, q2 in [1e-4, 0.1], r in [0.01, 10], dt in [1 ms, 100 ms] per step, 10 %
 * of the measurements missing. Agreement is 1e-5 relative to each component's scale
 * over the sequence: the float32 state carries a rounding of eps·|x| that the gain
 * K2 ~ 1/dt amplifies into the velocity, so element-wise relative error near a zero
 * crossing says nothing about the filter. */
static void TestAgainstMatrixForm(void) {
    LabanTestRandom random = {0x5EED2024ull};
    double worst = 0;
    for (int trial = 0; trial < 100; trial++) {
        const double q1 = pow(10, LabanTestUniform(&random, -4, -1));
        const double q2 = pow(10, LabanTestUniform(&random, -4, -1));
        const double r = pow(10, LabanTestUniform(&random, -2, 1));
        const LabanKalman2Settings settings = {(float)q1, (float)q2, (float)r};
        const float p0[2][2] = {{1, 0}, {0, 1}};
        LabanKalman2 filter;
        LabanKalman2Initialise(&filter, &settings, 0.5f, -0.25f, p0);
        ReferenceKalman ref = {{0.5, -0.25}, {{1, 0}, {0, 1}}};
        double truth = 0, rate = 0;
        enum { N = 400 };
        double laban[N][6], expected[N][6];
        for (int k = 0; k < N; k++) {
            const float dt = (float)LabanTestUniform(&random, 1e-3, 0.1);
            const float u = (float)LabanTestUniform(&random, -5, 5);
            rate += u * dt;
            truth += rate * dt;
            const int measured = LabanTestUniform(&random, 0, 1) > 0.1;
            const float z = measured ? (float)(truth + LabanTestUniform(&random, -1, 1) * sqrt(r)) : NAN;
            CHECK(LabanKalman2Predict(&filter, u, dt));
            const LabanKalman2Diagnostics d = LabanKalman2Update(&filter, z);
            CHECK(d.updated == (measured != 0));
            ReferenceKalmanPredict(&ref, settings.q1, settings.q2, u, dt);
            if (measured) ReferenceKalmanUpdate(&ref, settings.r, z);
            const double mine[6] = {filter.x[0], filter.x[1], filter.p[0][0], filter.p[0][1], filter.p[1][0],
                                    filter.p[1][1]};
            const double theirs[6] = {ref.x[0], ref.x[1], ref.p[0][0], ref.p[0][1], ref.p[1][0], ref.p[1][1]};
            for (int i = 0; i < 6; i++) {
                laban[k][i] = mine[i];
                expected[k][i] = theirs[i];
            }
        }
        for (int i = 0; i < 6; i++) {
            const double scale = ColumnScale(&expected[0][0], N, 6, i);
            for (int k = 0; k < N; k++) {
                worst = fmax(worst, fabs(laban[k][i] - expected[k][i]) / scale);
                CHECK_NEAR(laban[k][i], expected[k][i], 1e-5 * scale);
            }
        }
    }
    printf("matrix form: worst difference %.2e of the component's scale\n", worst);
}

static void TestSeedNotes(void) {
    const float p0[2][2] = {{1, 0}, {0, 1}};
    LabanKalman2 filter;
    /* R -> 0: K1 -> 1, the update takes the measurement. */
    const LabanKalman2Settings small = {0.01f, 0.01f, 1e-9f};
    LabanKalman2Initialise(&filter, &small, 0, 0, p0);
    LabanKalman2Predict(&filter, 0, 0.01f);
    LabanKalman2Diagnostics d = LabanKalman2Update(&filter, 5.0f);
    CHECK(d.gain[0] > 0.999999f);
    CHECK_NEAR(filter.x[0], 5.0, 1e-5);
    /* Large R: K1 -> 0, the update keeps the prediction. */
    const LabanKalman2Settings large = {0.01f, 0.01f, 1e9f};
    LabanKalman2Initialise(&filter, &large, 1.0f, 0, p0);
    LabanKalman2Predict(&filter, 0, 0.01f);
    d = LabanKalman2Update(&filter, 100.0f);
    CHECK(d.gain[0] < 1e-8f);
    CHECK_NEAR(filter.x[0], 1.0, 1e-5);
    /* Q = 0 and P = 0: zero gain, measurements are ignored for ever. */
    const LabanKalman2Settings none = {0.0f, 0.0f, 0.5f};
    const float zero[2][2] = {{0, 0}, {0, 0}};
    LabanKalman2Initialise(&filter, &none, 2.0f, 0.0f, zero);
    for (int k = 0; k < 100; k++) {
        LabanKalman2Predict(&filter, 0, 0.01f);
        d = LabanKalman2Update(&filter, 50.0f);
        CHECK(d.gain[0] == 0.0f && d.gain[1] == 0.0f);
    }
    CHECK(filter.x[0] == 2.0f);
    /* With Q != 0 the same filter does learn from the measurements. */
    const LabanKalman2Settings some = {0.01f, 0.01f, 0.5f};
    LabanKalman2SetSettings(&filter, &some);
    for (int k = 0; k < 1000; k++) {
        LabanKalman2Predict(&filter, 0, 0.01f);
        LabanKalman2Update(&filter, 50.0f);
    }
    CHECK_NEAR(filter.x[0], 50.0, 0.1);
    /* P = 0 and R = 0: both certain; the gain stays 0 instead of 0/0. */
    const LabanKalman2Settings certain = {0, 0, 0};
    LabanKalman2Initialise(&filter, &certain, 1.0f, 0.0f, zero);
    d = LabanKalman2Update(&filter, 3.0f);
    CHECK(d.gain[0] == 0.0f && filter.x[0] == 1.0f && isfinite(filter.p[0][0]));
}

static void TestPredictionAndBadInput(void) {
    const float p0[2][2] = {{1, 0}, {0, 1}};
    LabanKalman2 filter;
    LabanKalman2Initialise(&filter, &LabanKalman2DefaultSettings, 1.0f, 2.0f, p0);
    CHECK(LabanKalman2Predict(&filter, 4.0f, 0.5f));
    CHECK_NEAR(filter.x[0], 1.0 + 2.0 * 0.5 + 0.5 * 0.25 * 4.0, 1e-6); /* x + v dt + dt²/2 a */
    CHECK_NEAR(filter.x[1], 2.0 + 0.5 * 4.0, 1e-6);
    CHECK_NEAR(filter.p[0][0], 1 + 0.25 + LabanKalman2DefaultSettings.q1, 1e-6);
    CHECK_NEAR(filter.p[0][1], 0.5, 1e-6);
    const LabanKalman2 saved = filter;
    CHECK(!LabanKalman2Predict(&filter, NAN, 0.01f));
    CHECK(!LabanKalman2Predict(&filter, 1.0f, -0.01f));
    CHECK(!LabanKalman2Predict(&filter, 1.0f, INFINITY));
    CHECK(!LabanKalman2Update(&filter, NAN).updated);
    CHECK(filter.x[0] == saved.x[0] && filter.p[0][0] == saved.p[0][0] && filter.p[1][1] == saved.p[1][1]);
    /* A step made once predicts as Predict does, and refuses what Predict refuses. */
    LabanKalman2Step step = {0, 0, 0};
    CHECK(!LabanKalman2StepMake(&step, -0.01f) && !LabanKalman2StepMake(&step, NAN) && step.dt == 0.0f);
    CHECK(LabanKalman2StepMake(&step, 0.01f) && step.dt == 0.01f && step.halfDt2 == 0.5f * step.dt2);
    LabanKalman2 stepped = filter;
    CHECK(!LabanKalman2PredictStep(&stepped, INFINITY, &step));
    CHECK(stepped.x[0] == filter.x[0] && stepped.p[0][0] == filter.p[0][0]);
    CHECK(LabanKalman2PredictStep(&stepped, 3.0f, &step) && LabanKalman2Predict(&filter, 3.0f, 0.01f));
    CHECK(stepped.x[0] == filter.x[0] && stepped.x[1] == filter.x[1]);
    CHECK(stepped.p[0][0] == filter.p[0][0] && stepped.p[0][1] == filter.p[0][1] &&
          stepped.p[1][0] == filter.p[1][0] && stepped.p[1][1] == filter.p[1][1]);
    float state[2], covariance[2][2];
    LabanKalman2GetState(&filter, state);
    LabanKalman2GetCovariance(&filter, covariance);
    CHECK(state[1] == filter.x[1] && covariance[1][0] == filter.p[1][0]);
}

static void TestRunMatchesStepsAndSplits(void) {
    enum { N = 64 };
    float z[N], u[N], dt[N];
    LabanTestRandom random = {42};
    for (int k = 0; k < N; k++) {
        z[k] = (float)LabanTestUniform(&random, -3, 3);
        u[k] = (float)LabanTestUniform(&random, -1, 1);
        dt[k] = (float)LabanTestUniform(&random, 0.005, 0.02);
    }
    z[10] = NAN;
    const float p0[2][2] = {{2, 0.1f}, {0.1f, 3}};
    LabanKalman2 whole, first, stepwise;
    LabanKalman2Initialise(&whole, &LabanKalman2DefaultSettings, 0, 0, p0);
    first = whole;
    stepwise = whole;
    float stateWhole[2 * N], covWhole[4 * N];
    CHECK(LabanKalman2Run(&whole, z, u, dt, 1, N, stateWhole, covWhole) == 0);
    /* Split in two with the state carried over: identical. */
    float stateSplit[2 * N];
    LabanKalman2Run(&first, z, u, dt, 1, 20, stateSplit, NULL);
    LabanKalman2 restored = first; /* save / restore is a copy */
    LabanKalman2Run(&restored, z + 20, u + 20, dt + 20, 1, N - 20, stateSplit + 40, NULL);
    for (int i = 0; i < 2 * N; i++) {
        CHECK(stateSplit[i] == stateWhole[i]);
    }
    for (int k = 0; k < N; k++) {
        LabanKalman2Predict(&stepwise, u[k], dt[k]);
        LabanKalman2Update(&stepwise, z[k]);
        CHECK(stepwise.x[0] == stateWhole[2 * k] && stepwise.p[1][1] == covWhole[4 * k + 3]);
    }
    /* Scalar dt (stride 0) and refused predictions are counted. */
    LabanKalman2 scalar;
    LabanKalman2Initialise(&scalar, &LabanKalman2DefaultSettings, 0, 0, p0);
    const float step = 0.01f;
    u[3] = NAN;
    CHECK(LabanKalman2Run(&scalar, z, u, &step, 0, N, NULL, NULL) == 1);
}

/* States that share a covariance: a state moved with another filter's step and gain is
 * the state of a full filter of its own with the same settings and covariance, to the
 * bit, on random controls, measurements (some missing) and steps. */
static void TestSharedCovariance(void) {
    LabanTestRandom random = {77};
    const float p0[2][2] = {{2, 0.1f}, {0.1f, 3}};
    LabanKalman2 carrier, own;
    LabanKalman2Initialise(&carrier, &LabanKalman2DefaultSettings, 1.0f, -2.0f, p0);
    LabanKalman2Initialise(&own, &LabanKalman2DefaultSettings, -3.0f, 0.5f, p0);
    float state[2] = {-3.0f, 0.5f};
    for (int k = 0; k < 500; k++) {
        LabanKalman2Step step;
        CHECK(LabanKalman2StepMake(&step, (float)LabanTestUniform(&random, 1e-3, 0.05)));
        const float u[2] = {(float)LabanTestUniform(&random, -5, 5), (float)LabanTestUniform(&random, -5, 5)};
        const int measured = LabanTestUniform(&random, 0, 1) > 0.2;
        const float z[2] = {measured ? (float)LabanTestUniform(&random, -3, 3) : NAN,
                            measured ? (float)LabanTestUniform(&random, -3, 3) : NAN};
        CHECK(LabanKalman2PredictStep(&carrier, u[0], &step));
        CHECK(LabanKalman2PredictState(state, u[1], &step));
        CHECK(LabanKalman2PredictStep(&own, u[1], &step));
        const LabanKalman2Diagnostics d = LabanKalman2Update(&carrier, z[0]);
        const LabanKalman2Diagnostics mine = LabanKalman2Update(&own, z[1]);
        const float innovation = LabanKalman2UpdateState(state, z[1], d.gain);
        CHECK(state[0] == own.x[0] && state[1] == own.x[1]);
        CHECK(!measured || innovation == mine.innovation);
        CHECK(memcmp(carrier.p, own.p, sizeof own.p) == 0 && d.gain[1] == mine.gain[1]);
    }
    /* A refused prediction or a missing measurement leaves the state alone. */
    const float saved[2] = {state[0], state[1]};
    LabanKalman2Step step;
    CHECK(LabanKalman2StepMake(&step, 0.01f));
    const float gain[2] = {0.5f, 0.5f};
    CHECK(!LabanKalman2PredictState(state, NAN, &step));
    (void)LabanKalman2UpdateState(state, NAN, gain);
    CHECK(state[0] == saved[0] && state[1] == saved[1]);
}

int main(void) {
    TestAgainstMatrixForm();
    TestSeedNotes();
    TestPredictionAndBadInput();
    TestRunMatchesStepsAndSplits();
    TestSharedCovariance();
    return LabanTestFinish("test_kalman2");
}
