/* Roll, pitch and heading against an independent double-precision reference:
 * a synthetic Earth field and gravity turned by known ZYX angles over a grid of
 * all four quadrants, |roll| and |pitch| up to 80°, inclinations -70..70°. */
#include "LabanAttitude.h"
#include "LabanTest.h"

static const double kPi = 3.14159265358979323846;

typedef struct {
    double m[3][3];
} Matrix;

static Matrix Multiply(const Matrix a, const Matrix b) {
    Matrix c;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            c.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
        }
    }
    return c;
}

/* Elementary rotations by an angle in degrees. */
static Matrix Rotation(const int axis, const double degrees) {
    const double c = cos(degrees * kPi / 180.0), s = sin(degrees * kPi / 180.0);
    Matrix r = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    const int i = (axis + 1) % 3, j = (axis + 2) % 3;
    r.m[i][i] = c;
    r.m[i][j] = -s;
    r.m[j][i] = s;
    r.m[j][j] = c;
    return r;
}

/* Body -> Earth (NWU) for ZYX angles with yaw = -heading. */
static Matrix BodyToEarth(const double roll, const double pitch, const double heading) {
    return Multiply(Multiply(Rotation(2, -heading), Rotation(1, pitch)), Rotation(0, roll));
}

/* Rᵀ v: an Earth-frame vector seen in the body frame. */
static LabanVector3 ToBody(const Matrix r, const double v[3]) {
    double b[3];
    for (int j = 0; j < 3; j++) {
        b[j] = r.m[0][j] * v[0] + r.m[1][j] * v[1] + r.m[2][j] * v[2];
    }
    return LabanVector3Make((float)b[0], (float)b[1], (float)b[2]);
}

static void TestGrid(void) {
    const double up[3] = {0, 0, 9.80665};
    double worstHeading = 0, worstRoll = 0, worstPitch = 0;
    for (int inclination = -70; inclination <= 70; inclination += 35) {
        const double dip = inclination * kPi / 180.0;
        const double field[3] = {48.0 * cos(dip), 0.0, -48.0 * sin(dip)};
        for (int roll = -80; roll <= 80; roll += 20) {
            for (int pitch = -80; pitch <= 80; pitch += 20) {
                for (int h = 0; h < 36; h++) {
                    const double heading = h * 10.0 + 0.37; /* off the grid lines */
                    const Matrix r = BodyToEarth(roll, pitch, heading);
                    const LabanVector3 acc = ToBody(r, up);
                    const LabanVector3 mag = ToBody(r, field);
                    float result = -1.0f;
                    CHECK(LabanAttitudeHeading(acc, mag, 0.0f, &result) == LABAN_ATTITUDE_OK);
                    CHECK(result >= 0.0f && result < 360.0f);
                    const double e = fabs(LabanTestAngleDifference(result, heading));
                    worstHeading = e > worstHeading ? e : worstHeading;
                    LabanRollPitch angles;
                    CHECK(LabanAttitudeRollPitch(acc, &angles) == LABAN_ATTITUDE_OK);
                    const double er = fabs(LabanTestAngleDifference(angles.roll, roll));
                    const double ep = fabs(angles.pitch - pitch);
                    worstRoll = er > worstRoll ? er : worstRoll;
                    worstPitch = ep > worstPitch ? ep : worstPitch;
                }
            }
        }
    }
    printf("grid: worst heading error %.2e deg, roll %.2e deg, pitch %.2e deg\n", worstHeading, worstRoll,
           worstPitch);
    /* float32 inputs (a relative rounding of 6e-8) seen through up to 80° of tilt: 1e-5°
     * for the heading, a few 1e-6° for roll and pitch. */
    CHECK(worstHeading < 5e-5);
    CHECK(worstRoll < 1e-5);
    CHECK(worstPitch < 1e-5);
}

static void TestFullRangeRoll(void) {
    const double up[3] = {0, 0, 9.80665};
    for (int roll = -170; roll <= 180; roll += 10) {
        LabanRollPitch angles;
        CHECK(LabanAttitudeRollPitch(ToBody(BodyToEarth(roll, 30, 0), up), &angles) == LABAN_ATTITUDE_OK);
        CHECK_NEAR(LabanTestAngleDifference(angles.roll, roll), 0, 1e-3);
        CHECK(angles.roll >= -180.0f && angles.roll < 180.0f);
        CHECK_NEAR(angles.pitch, 30, 1e-3);
    }
}

static void TestSeedFormulas(void) {
    const double up[3] = {0, 0, 9.80665};
    for (int roll = -85; roll <= 85; roll += 5) {
        for (int pitch = -85; pitch <= 85; pitch += 5) {
            const LabanVector3 a = ToBody(BodyToEarth(roll, pitch, 123.0), up);
            const double seedPitch = atan(-a.x / sqrt(a.y * a.y + a.z * a.z)) * 180.0 / kPi;
            LabanRollPitch angles;
            CHECK(LabanAttitudeRollPitch(a, &angles) == LABAN_ATTITUDE_OK);
            CHECK_NEAR(angles.pitch, seedPitch, 1e-3); /* the seed's pitch, everywhere */
        }
        /* About X alone, the seed's roll formula is the ZYX roll within ±90°. */
        const LabanVector3 a = ToBody(BodyToEarth(roll, 0, 0), up);
        const double seedRoll = atan(a.y / sqrt(a.x * a.x + a.z * a.z)) * 180.0 / kPi;
        LabanRollPitch angles;
        CHECK(LabanAttitudeRollPitch(a, &angles) == LABAN_ATTITUDE_OK);
        CHECK_NEAR(angles.roll, seedRoll, 1e-3);
    }
}

static void TestLevelHeadingAndWrap(void) {
    for (int h = 0; h < 360; h += 15) {
        const double dip = 35 * kPi / 180.0;
        const double field[3] = {40.0 * cos(dip), 0.0, -40.0 * sin(dip)};
        const LabanVector3 mag = ToBody(BodyToEarth(0, 0, h), field);
        float level = -1, tilt = -1;
        CHECK(LabanAttitudeLevelHeading(mag, 0.0f, &level) == LABAN_ATTITUDE_OK);
        CHECK(LabanAttitudeHeading(LabanVector3Make(0, 0, 9.8f), mag, 0.0f, &tilt) == LABAN_ATTITUDE_OK);
        const double seed = atan2(mag.y, mag.x) * 180.0 / kPi;
        CHECK_NEAR(LabanTestAngleDifference(level, seed), 0, 1e-3);
        CHECK_NEAR(LabanTestAngleDifference(level, h), 0, 1e-3);
        CHECK_NEAR(LabanTestAngleDifference(tilt, h), 0, 1e-3);
    }
    /* Wrap-around at 0/360: just west of north is 359.x, never negative or 360. */
    float result = -1;
    CHECK(LabanAttitudeLevelHeading(LabanVector3Make(30.0f, -1e-3f, -20.0f), 0.0f, &result) == LABAN_ATTITUDE_OK);
    CHECK(result > 359.99f && result < 360.0f);
    CHECK(LabanAttitudeLevelHeading(LabanVector3Make(30.0f, 0.0f, -20.0f), 720.0f, &result) == LABAN_ATTITUDE_OK);
    CHECK(result == 0.0f);
    CHECK(LabanAttitudeLevelHeading(LabanVector3Make(30.0f, -1e-3f, -20.0f), 0.01f, &result) == LABAN_ATTITUDE_OK);
    CHECK(result >= 0.0f && result < 0.01f);
    CHECK(LabanWrap360(-1e-8f) == 0.0f);
    CHECK(LabanWrap360(-360.0f) == 0.0f);
    CHECK_NEAR(LabanWrap360(-90.0f), 270.0, 0);
    CHECK_NEAR(LabanWrap360(719.5f), 359.5, 0);
    CHECK_NEAR(LabanWrap360(-359.5f), 0.5, 0);
    CHECK_NEAR(LabanWrap360(1000.0f), 280.0, 1e-4);   /* beyond one turn: fmodf path */
    CHECK_NEAR(LabanWrap360(-1000.0f), 80.0, 1e-4);
    CHECK_NEAR(LabanWrap180(190.0f), -170.0, 1e-5);
    CHECK_NEAR(LabanWrap180(-180.0f), -180.0, 0);
    CHECK_NEAR(LabanWrap180(180.0f), -180.0, 0);
    CHECK_NEAR(LabanWrap180(-190.0f), 170.0, 1e-5);
}

static void TestDeclinationSign(void) {
    /* Magnetic north 10° east of true north: a sensor aimed at true north reads 350°
     * magnetic, and 0° true once the +10° (east) declination is added. */
    const double declination = 10.0 * kPi / 180.0, dip = 40 * kPi / 180.0;
    const double field[3] = {45 * cos(dip) * cos(declination), -45 * cos(dip) * sin(declination), -45 * sin(dip)};
    const LabanVector3 mag = ToBody(BodyToEarth(15, -20, 0), field);
    const double up[3] = {0, 0, 9.8};
    const LabanVector3 acc = ToBody(BodyToEarth(15, -20, 0), up);
    float magnetic = -1, trueHeading = -1;
    CHECK(LabanAttitudeHeading(acc, mag, 0.0f, &magnetic) == LABAN_ATTITUDE_OK);
    CHECK(LabanAttitudeHeading(acc, mag, 10.0f, &trueHeading) == LABAN_ATTITUDE_OK);
    CHECK_NEAR(magnetic, 350.0, 1e-3);
    CHECK_NEAR(LabanTestAngleDifference(trueHeading, 0.0), 0, 1e-3);
}

static void TestDegenerateInput(void) {
    const LabanVector3 acc = LabanVector3Make(0, 0, 9.8f);
    const LabanVector3 mag = LabanVector3Make(20, 5, -30);
    const float nan = NAN, inf = INFINITY;
    float heading = 123.0f;
    LabanRollPitch angles = {11.0f, 22.0f};
    CHECK(LabanAttitudeRollPitch(LabanVector3Make(0, 0, 0), &angles) == LABAN_ATTITUDE_INVALID_ACCELEROMETER);
    CHECK(LabanAttitudeRollPitch(LabanVector3Make(nan, 0, 1), &angles) == LABAN_ATTITUDE_INVALID_ACCELEROMETER);
    CHECK(angles.roll == 11.0f && angles.pitch == 22.0f);
    CHECK(LabanAttitudeHeading(LabanVector3Make(0, 0, 0), mag, 0, &heading) == LABAN_ATTITUDE_INVALID_ACCELEROMETER);
    CHECK(LabanAttitudeHeading(acc, LabanVector3Make(0, 0, 0), 0, &heading) == LABAN_ATTITUDE_INVALID_MAGNETOMETER);
    CHECK(LabanAttitudeHeading(acc, LabanVector3Make(inf, 0, 0), 0, &heading) == LABAN_ATTITUDE_INVALID_MAGNETOMETER);
    CHECK(LabanAttitudeHeading(acc, LabanVector3Make(0, nan, 1), 0, &heading) == LABAN_ATTITUDE_INVALID_MAGNETOMETER);
    CHECK(LabanAttitudeHeading(acc, mag, nan, &heading) == LABAN_ATTITUDE_INVALID_DECLINATION);
    /* Field parallel (and antiparallel) to gravity. */
    CHECK(LabanAttitudeHeading(acc, LabanVector3Make(0, 0, -40), 0, &heading) == LABAN_ATTITUDE_FIELD_ALONG_GRAVITY);
    CHECK(LabanAttitudeHeading(LabanVector3Make(1, 2, 3), LabanVector3Make(2, 4, 6), 0, &heading) ==
          LABAN_ATTITUDE_FIELD_ALONG_GRAVITY);
    CHECK(LabanAttitudeLevelHeading(LabanVector3Make(0, 0, 50), 0, &heading) == LABAN_ATTITUDE_FIELD_ALONG_GRAVITY);
    CHECK(LabanAttitudeLevelHeading(LabanVector3Make(0, 0, 0), 0, &heading) == LABAN_ATTITUDE_INVALID_MAGNETOMETER);
    CHECK(heading == 123.0f);
    /* Tiny and huge but valid vectors give the same heading (only direction matters). */
    float normal = -1.0f;
    CHECK(LabanAttitudeHeading(acc, mag, 0, &normal) == LABAN_ATTITUDE_OK);
    CHECK(LabanAttitudeHeading(LabanVector3Scale(acc, 1e-20f), LabanVector3Scale(mag, 1e-20f), 0, &heading) ==
          LABAN_ATTITUDE_OK);
    CHECK_NEAR(heading, normal, 1e-4);
    CHECK(LabanAttitudeHeading(LabanVector3Scale(acc, 1e15f), LabanVector3Scale(mag, 1e15f), 0, &heading) ==
          LABAN_ATTITUDE_OK);
    CHECK_NEAR(heading, normal, 1e-4);
    CHECK(LabanAttitudeRollPitch(LabanVector3Scale(LabanVector3Make(1, 2, 9), 1e18f), &angles) == LABAN_ATTITUDE_OK);
    CHECK_NEAR(angles.pitch, atan2(-1, sqrt(85)) * 180 / kPi, 1e-5);

    /* Batch: invalid rows are 0 with their status; valid rows match the single call. */
    const float accRows[6] = {0, 0, 9.8f, 0, 0, 0};
    const float magRows[6] = {20, 5, -30, 20, 5, -30};
    float out[2];
    uint8_t status[2];
    LabanAttitudeHeadingMany(accRows, magRows, 2, 0.0f, out, status);
    float single;
    LabanAttitudeHeading(acc, mag, 0.0f, &single);
    CHECK(status[0] == LABAN_ATTITUDE_OK && out[0] == single);
    CHECK(status[1] == LABAN_ATTITUDE_INVALID_ACCELEROMETER && out[1] == 0.0f);
    float rp[4];
    LabanAttitudeRollPitchMany(accRows, 2, rp, NULL);
    CHECK(rp[2] == 0.0f && rp[3] == 0.0f);
}

int main(void) {
    TestGrid();
    TestFullRangeRoll();
    TestSeedFormulas();
    TestLevelHeadingAndWrap();
    TestDeclinationSign();
    TestDegenerateInput();
    return LabanTestFinish("test_attitude");
}
