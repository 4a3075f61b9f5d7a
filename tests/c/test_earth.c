/* Normal gravity against the WGS 84 values of NIMA TR8350.2, the field vector
 * against its definition, axis maps and calibration application. */
#include <string.h>

#include "LabanAxisMap.h"
#include "LabanCalibration.h"
#include "LabanEarth.h"
#include "LabanTest.h"

static void TestGravity(void) {
    /* TR8350.2 table 3.4: equatorial 9.7803253359, polar 9.8321849378 m/s². */
    CHECK_NEAR(LabanEarthGravity(0.0f, 0.0f), 9.7803253359, 2e-6);
    CHECK_NEAR(LabanEarthGravity(90.0f, 0.0f), 9.8321849378, 2e-6);
    CHECK_NEAR(LabanEarthGravity(-90.0f, 0.0f), 9.8321849378, 2e-6);
    /* 45°: 9.806199 m/s² (Somigliana). */
    CHECK_NEAR(LabanEarthGravity(45.0f, 0.0f), 9.8061994, 5e-6);
    /* Free-air gradient about 3.086e-6 s⁻² per metre near the surface. */
    const double drop = LabanEarthGravity(21.0f, 0.0f) - LabanEarthGravity(21.0f, 1000.0f);
    CHECK_NEAR(drop, 3.086e-3, 2e-5);
}

static void TestFieldVector(void) {
    const LabanVector3 v = LabanEarthFieldVector(10.0f, 60.0f, 50.0f);
    const double h = 50.0 * cos(60.0 * 3.14159265358979 / 180);
    CHECK_NEAR(v.x, h * cos(10.0 * 3.14159265358979 / 180), 1e-4);
    CHECK_NEAR(v.y, -h * sin(10.0 * 3.14159265358979 / 180), 1e-4); /* east declination: negative West */
    CHECK_NEAR(v.z, -50.0 * sin(60.0 * 3.14159265358979 / 180), 1e-4); /* pointing down */
    CHECK_NEAR(LabanVector3Norm(v), 50.0, 1e-4);
    const LabanVector3 south = LabanEarthFieldVector(0.0f, -40.0f, 30.0f);
    CHECK(south.z > 0.0f); /* southern hemisphere: the field points up */
}

static void TestAxisMap(void) {
    CHECK(LabanAxisMapIsValid(&LabanAxisMapIdentity));
    const LabanAxisMap swap = {{2, -1, 3}};
    const LabanAxisMap twice = {{1, 1, 3}};
    const LabanAxisMap zero = {{0, 2, 3}};
    const LabanAxisMap large = {{4, 2, 3}};
    CHECK(LabanAxisMapIsValid(&swap));
    CHECK(!LabanAxisMapIsValid(&twice) && !LabanAxisMapIsValid(&zero) && !LabanAxisMapIsValid(&large));
    const LabanVector3 body = LabanAxisMapToBody(&swap, LabanVector3Make(1, 2, 3));
    CHECK(body.x == 2 && body.y == -1 && body.z == 3);
    const LabanVector3 back = LabanAxisMapToSensor(&swap, body);
    CHECK(back.x == 1 && back.y == 2 && back.z == 3);
    const LabanAxisMap flip = {{-3, 1, -2}};
    float rows[6] = {1, 2, 3, -4, 5, 6};
    LabanAxisMapToBodyMany(&flip, rows, 2, rows);
    CHECK(rows[0] == -3 && rows[1] == 1 && rows[2] == -2 && rows[3] == -6 && rows[4] == -4 && rows[5] == -5);
    LabanAxisMapToSensorMany(&flip, rows, 2, rows);
    CHECK(rows[0] == 1 && rows[4] == 5 && rows[5] == 6);
    /* LabanAxisMapScaleCounts: LabanAxisMapToBody of the scaled counts, bit for bit, for
     * every signed permutation, the counts' extremes included; without a map as they are */
    const int16_t counts[3] = {-32768, 32767, -1234};
    const float scale = 0.0917431f;
    int tried = 0;
    for (int p = 0; p < 6; p++) {
        static const int8_t orders[6][3] = {{1, 2, 3}, {1, 3, 2}, {2, 1, 3}, {2, 3, 1}, {3, 1, 2}, {3, 2, 1}};
        for (int signs = 0; signs < 8; signs++) {
            LabanAxisMap map;
            for (int i = 0; i < 3; i++) {
                map.axis[i] = (int8_t)((signs >> i) & 1 ? -orders[p][i] : orders[p][i]);
            }
            const LabanVector3 expected = LabanAxisMapToBody(
                &map, LabanVector3Make((float)counts[0] * scale, (float)counts[1] * scale, (float)counts[2] * scale));
            float got[3];
            LabanAxisMapScaleCounts(&map, counts, scale, got);
            CHECK(memcmp(got, &expected.x, sizeof got) == 0);
            tried++;
        }
    }
    CHECK(tried == 48);
    float plain[3];
    LabanAxisMapScaleCounts(NULL, counts, scale, plain);
    CHECK(plain[0] == (float)counts[0] * scale && plain[1] == (float)counts[1] * scale &&
          plain[2] == (float)counts[2] * scale);
}

static void TestCalibration(void) {
    const LabanVector3 reading = LabanVector3Make(10, -20, 30);
    const LabanVector3 same = LabanCalibrationApply(&LabanSensorCalibrationIdentity, reading);
    CHECK(same.x == 10 && same.y == -20 && same.z == 30);
    /* The seed's hard and soft iron: m_c = A (m - b). */
    const LabanSensorCalibration seed = {
        {16.914333f, -56.111788f, -13.237758f},
        {{{0.141144f, 0.011396f, -0.000020f}, {0.011396f, 0.146821f, 0.006380f}, {-0.000020f, 0.006380f, 0.169585f}}}};
    const double m[3] = {100, 50, -25}, b[3] = {16.914333, -56.111788, -13.237758};
    const double a[3][3] = {{0.141144, 0.011396, -0.000020}, {0.011396, 0.146821, 0.006380},
                            {-0.000020, 0.006380, 0.169585}};
    const LabanVector3 c = LabanCalibrationApply(&seed, LabanVector3Make(100, 50, -25));
    const float got[3] = {c.x, c.y, c.z};
    for (int i = 0; i < 3; i++) {
        const double expected = a[i][0] * (m[0] - b[0]) + a[i][1] * (m[1] - b[1]) + a[i][2] * (m[2] - b[2]);
        CHECK_NEAR(got[i], expected, 1e-5);
    }
    float rows[6] = {100, 50, -25, NAN, NAN, NAN};
    LabanCalibrationApplyMany(&seed, rows, 2, rows);
    CHECK_NEAR(rows[0], got[0], 0);
    CHECK(isnan(rows[3]) && isnan(rows[5]));
}

/* LabanCalibrationApplyShape of scaled counts: the shape found, and the numbers of the full
 * product (LabanCalibrationApply of the scaled counts: the same floats) for every shape, over
 * random counts and calibrations (a fixed seed). */
static void TestCalibrationCounts(void) {
    unsigned state = 12345u;
    for (int trial = 0; trial < 300; trial++) {
        LabanSensorCalibration calibration = LabanSensorCalibrationIdentity;
        const int shape = trial % 3; /* 0 identity, 1 diagonal, 2 full */
        float *const offset = &calibration.offset.x;
        for (int i = 0; i < 3; i++) {
            state = state * 1103515245u + 12345u;
            offset[i] = (float)((int)(state >> 16) % 2001 - 1000) * 0.0137f;
            for (int j = 0; j < 3; j++) {
                state = state * 1103515245u + 12345u;
                const float random = (float)((int)(state >> 16) % 1001 - 500) * 1e-4f;
                if (i == j && shape >= 1) {
                    calibration.matrix.m[i][j] = 1.0f + random;
                } else if (i != j && shape == 2) {
                    calibration.matrix.m[i][j] = random == 0.0f ? 1e-3f : random;
                }
            }
        }
        const uint8_t expected[3] = {LABAN_CALIBRATION_SHAPE_IDENTITY, LABAN_CALIBRATION_SHAPE_DIAGONAL,
                                     LABAN_CALIBRATION_SHAPE_FULL};
        const uint8_t found = LabanCalibrationShape(&calibration);
        CHECK(found == expected[shape]);
        int16_t counts[3];
        for (int i = 0; i < 3; i++) {
            state = state * 1103515245u + 12345u;
            counts[i] = (int16_t)((int)(state >> 8) % 65536 - 32768);
        }
        const float scale = 0.000266316f;
        const LabanVector3 full = LabanCalibrationApply(
            &calibration, LabanVector3Make((float)counts[0] * scale, (float)counts[1] * scale, (float)counts[2] * scale));
        /* the counts scaled, then LabanCalibrationApplyShape in place, as the firmware calls
         * them: the full product's floats, for the shape found and for the full shape */
        float out[3];
        LabanAxisMapScaleCounts(NULL, counts, scale, out);
        LabanCalibrationApplyShape(&calibration, found, out, out);
        CHECK(out[0] == full.x && out[1] == full.y && out[2] == full.z);
        LabanAxisMapScaleCounts(NULL, counts, scale, out);
        LabanCalibrationApplyShape(&calibration, LABAN_CALIBRATION_SHAPE_FULL, out, out);
        CHECK(out[0] == full.x && out[1] == full.y && out[2] == full.z);
    }
    /* a single element off the diagonal makes the matrix full; one diagonal element not 1, diagonal */
    LabanSensorCalibration one = LabanSensorCalibrationIdentity;
    one.matrix.m[2][0] = -1e-6f;
    CHECK(LabanCalibrationShape(&one) == LABAN_CALIBRATION_SHAPE_FULL);
    one.matrix.m[2][0] = 0.0f;
    one.matrix.m[1][1] = 0.999f;
    CHECK(LabanCalibrationShape(&one) == LABAN_CALIBRATION_SHAPE_DIAGONAL);
    /* as float comparisons judge (the shape is found from the bits): -0 is 0, NaN neither 0 nor 1 */
    one.matrix.m[1][1] = 1.0f;
    one.matrix.m[0][2] = -0.0f;
    CHECK(LabanCalibrationShape(&one) == LABAN_CALIBRATION_SHAPE_IDENTITY);
    one.matrix.m[2][2] = -1.0f;
    CHECK(LabanCalibrationShape(&one) == LABAN_CALIBRATION_SHAPE_DIAGONAL);
    one.matrix.m[2][2] = NAN;
    CHECK(LabanCalibrationShape(&one) == LABAN_CALIBRATION_SHAPE_DIAGONAL);
    one.matrix.m[1][0] = NAN;
    CHECK(LabanCalibrationShape(&one) == LABAN_CALIBRATION_SHAPE_FULL);
}

int main(void) {
    TestGravity();
    TestFieldVector();
    TestAxisMap();
    TestCalibration();
    TestCalibrationCounts();
    return LabanTestFinish("test_earth");
}
