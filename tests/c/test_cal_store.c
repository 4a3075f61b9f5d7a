/* LabanCalStore on a fake EEPROM in RAM: the documented layout and CRC; a save of B
 * over A cut after every possible number of byte writes (and with that byte torn)
 * loads exactly A, or exactly B once complete; damage falls back to the other slot;
 * both damaged is CORRUPT; sequence numbers wrap; an unknown format is reported and
 * kept; erase, also cut short; the EEPROM is touched only when ready, one byte a step;
 * the set's defaults and its numbers at their members. */
#include <string.h>

#include "LabanCalStore.h"
#include "LabanTest.h"

#define EEPROM_SIZE 1024
#define BASE 100

typedef struct {
    uint8_t bytes[EEPROM_SIZE];
    long writes;    /* writes done */
    long budget;    /* writes before the power fails; -1: never */
    bool torn;      /* the write the power fails in leaves a random byte */
    int busyAfter;  /* ready() is false this many times after each write */
    int busy;
    long violations; /* reads or writes while not ready, outside the store's range */
    LabanTestRandom random;
} Fake;

static uint8_t FakeRead(void *const context, const uint16_t address) {
    Fake *const fake = context;
    fake->violations += fake->busy > 0 || address < BASE || address >= BASE + LABAN_CALSTORE_SIZE;
    return address < EEPROM_SIZE ? fake->bytes[address] : 0;
}

static void FakeWrite(void *const context, const uint16_t address, const uint8_t value) {
    Fake *const fake = context;
    fake->violations += fake->busy > 0 || address < BASE || address >= BASE + LABAN_CALSTORE_SIZE;
    if (fake->budget >= 0 && fake->writes >= fake->budget) {
        if (fake->torn && fake->writes == fake->budget) {
            fake->bytes[address] = (uint8_t)LabanTestUniform(&fake->random, 0, 256);
        }
        fake->writes++;
        return; /* the power is gone */
    }
    fake->bytes[address] = value;
    fake->writes++;
    fake->busy = fake->busyAfter;
}

static bool FakeReady(void *const context) {
    Fake *const fake = context;
    if (fake->busy > 0) {
        fake->busy--;
        return false;
    }
    return true;
}

static void FakeBlank(Fake *const fake) {
    memset(fake, 0, sizeof *fake);
    memset(fake->bytes, 0xFF, sizeof fake->bytes);
    fake->budget = -1;
    fake->random.state = 77;
}

static LabanCalStore Store(Fake *const fake) {
    const LabanEeprom eeprom = {FakeRead, FakeWrite, FakeReady, fake};
    LabanCalStore store;
    LabanCalStoreInitialise(&store, &eeprom, BASE);
    return store;
}

static LabanCalibrationSet RandomSet(LabanTestRandom *const random) {
    LabanCalibrationSet set;
    LabanCalibrationSetDefaults(&set);
    set.flags = (uint8_t)LabanTestUniform(random, 0, 32);
    for (uint8_t i = 0; i < LABAN_CALIBRATION_NUMBERS; i++) {
        LabanCalibrationSetSetNumber(&set, i, (float)LabanTestUniform(random, -2.0, 2.0));
    }
    return set;
}

static bool SameSet(const LabanCalibrationSet *const a, const LabanCalibrationSet *const b) {
    return a->flags == b->flags && memcmp(&a->gyroscope, &b->gyroscope, sizeof a->gyroscope) == 0 &&
           memcmp(&a->accelerometer, &b->accelerometer, sizeof a->accelerometer) == 0 &&
           memcmp(&a->magnetometer, &b->magnetometer, sizeof a->magnetometer) == 0 &&
           memcmp(&a->declinationDeg, &b->declinationDeg, sizeof(float)) == 0 &&
           memcmp(&a->fieldUt, &b->fieldUt, sizeof(float)) == 0;
}

static LabanCalStoreReport LoadFresh(Fake *const fake, LabanCalibrationSet *const set) {
    LabanCalStore store = Store(fake);
    return LabanCalStoreLoad(&store, set);
}

static void Save(Fake *const fake, const LabanCalibrationSet *const set) {
    LabanCalStore store = Store(fake);
    LabanCalibrationSet loaded;
    LabanCalStoreLoad(&store, &loaded);
    LabanCalStoreSave(&store, set);
}

/* The slot's CRC made right again after the test changed a byte of it. */
static void FixCrc(Fake *const fake, const int slot) {
    uint8_t *const bytes = fake->bytes + BASE + slot * LABAN_CALSTORE_SLOT_SIZE;
    uint16_t crc = 0xFFFF;
    for (unsigned i = 1; i < LABAN_CALSTORE_SLOT_SIZE - 2; i++) {
        crc = LabanCalStoreCrc16(crc, bytes[i]);
    }
    bytes[LABAN_CALSTORE_SLOT_SIZE - 2] = (uint8_t)crc;
    bytes[LABAN_CALSTORE_SLOT_SIZE - 1] = (uint8_t)(crc >> 8);
}

/* LabanCalibrationSetDefaults, and each number of the $LBCAL order at its member (the
 * soft iron's off-diagonal numbers at both halves), nothing else touched. */
static void TestNumbers(void) {
    LabanCalibrationSet defaults;
    memset(&defaults, 0xA5, sizeof defaults);
    LabanCalibrationSetDefaults(&defaults);
    CHECK(memcmp(&defaults.gyroscope, &LabanSensorCalibrationIdentity, sizeof defaults.gyroscope) == 0);
    CHECK(memcmp(&defaults.accelerometer, &LabanSensorCalibrationIdentity, sizeof defaults.accelerometer) == 0);
    CHECK(memcmp(&defaults.magnetometer, &LabanSensorCalibrationIdentity, sizeof defaults.magnetometer) == 0);
    CHECK(defaults.declinationDeg == 0.0f && defaults.fieldUt == 0.0f && defaults.flags == 0);
    for (int index = 0; index < LABAN_CALIBRATION_NUMBERS + 2; index++) {
        LabanCalibrationSet set = defaults;
        LabanCalibrationSet expected = defaults;
        const float value = 100.0f + (float)index;
        LabanCalibrationSetSetNumber(&set, (uint8_t)index, value);
        float *where[2] = {NULL, NULL};
        LabanSensorCalibration *const sensors[3] = {&expected.gyroscope, &expected.accelerometer,
                                                    &expected.magnetometer};
        if (index < 24) {
            LabanSensorCalibration *const sensor = sensors[index / 12];
            const int i = index % 12;
            where[0] = i < 3 ? (i == 0 ? &sensor->offset.x : i == 1 ? &sensor->offset.y : &sensor->offset.z)
                             : &sensor->matrix.m[(i - 3) / 3][(i - 3) % 3];
        } else if (index < 27) {
            LabanVector3 *const b = &expected.magnetometer.offset;
            where[0] = index == 24 ? &b->x : index == 25 ? &b->y : &b->z;
        } else if (index < 33) {
            static const int rows[6] = {0, 0, 0, 1, 1, 2};
            static const int columns[6] = {0, 1, 2, 1, 2, 2};
            const int row = rows[index - 27];
            const int column = columns[index - 27];
            where[0] = &expected.magnetometer.matrix.m[row][column];
            where[1] = &expected.magnetometer.matrix.m[column][row];
        } else if (index < 35) {
            where[0] = index == 33 ? &expected.declinationDeg : &expected.fieldUt;
        }
        for (int k = 0; k < 2; k++) {
            if (where[k] != NULL) {
                *where[k] = value;
            }
        }
        CHECK(SameSet(&set, &expected));
        CHECK(LabanCalibrationSetGetNumber(&set, (uint8_t)index) == (index < 35 ? value : 0.0f));
    }
    CHECK(LabanCalibrationSetGetNumber(&defaults, 255) == 0.0f);
}

static void TestCrc(void) {
    uint16_t crc = 0xFFFF;
    for (const char *c = "123456789"; *c != '\0'; c++) {
        crc = LabanCalStoreCrc16(crc, (uint8_t)*c);
    }
    CHECK(crc == 0x29B1); /* the CRC-16/CCITT-FALSE check value */
}

static void TestLayout(void) {
    CHECK(LABAN_CALSTORE_SLOT_SIZE == 159 && LABAN_CALSTORE_SIZE == 318);
    Fake fake;
    FakeBlank(&fake);
    LabanCalibrationSet set;
    LabanCalStoreReport report = LoadFresh(&fake, &set);
    CHECK(report.status == LABAN_CALSTORE_EMPTY);
    LabanCalibrationSet defaults;
    LabanCalibrationSetDefaults(&defaults);
    CHECK(SameSet(&set, &defaults));

    LabanTestRandom random = {5};
    const LabanCalibrationSet a = RandomSet(&random);
    Save(&fake, &a);
    const uint8_t *const slot = fake.bytes + BASE;
    CHECK(slot[0] == 0x4C && slot[1] == 1 && slot[2] == 0 && slot[3] == 0 && slot[4] == a.flags);
    /* the 38 floats in the set's order, little-endian, the soft iron in full */
    const float floats[LABAN_CALIBRATION_FLOATS] = {
        a.gyroscope.offset.x, a.gyroscope.offset.y, a.gyroscope.offset.z, a.gyroscope.matrix.m[0][0],
        a.gyroscope.matrix.m[0][1], a.gyroscope.matrix.m[0][2], a.gyroscope.matrix.m[1][0], a.gyroscope.matrix.m[1][1],
        a.gyroscope.matrix.m[1][2], a.gyroscope.matrix.m[2][0], a.gyroscope.matrix.m[2][1], a.gyroscope.matrix.m[2][2],
        a.accelerometer.offset.x, a.accelerometer.offset.y, a.accelerometer.offset.z, a.accelerometer.matrix.m[0][0],
        a.accelerometer.matrix.m[0][1], a.accelerometer.matrix.m[0][2], a.accelerometer.matrix.m[1][0],
        a.accelerometer.matrix.m[1][1], a.accelerometer.matrix.m[1][2], a.accelerometer.matrix.m[2][0],
        a.accelerometer.matrix.m[2][1], a.accelerometer.matrix.m[2][2], a.magnetometer.offset.x,
        a.magnetometer.offset.y, a.magnetometer.offset.z, a.magnetometer.matrix.m[0][0], a.magnetometer.matrix.m[0][1],
        a.magnetometer.matrix.m[0][2], a.magnetometer.matrix.m[1][0], a.magnetometer.matrix.m[1][1],
        a.magnetometer.matrix.m[1][2], a.magnetometer.matrix.m[2][0], a.magnetometer.matrix.m[2][1],
        a.magnetometer.matrix.m[2][2], a.declinationDeg, a.fieldUt};
    for (int i = 0; i < LABAN_CALIBRATION_FLOATS; i++) {
        uint32_t bits;
        memcpy(&bits, &floats[i], sizeof bits);
        for (int k = 0; k < 4; k++) {
            CHECK(slot[5 + 4 * i + k] == (uint8_t)(bits >> (8 * k))); /* little-endian */
        }
    }
    uint16_t crc = 0xFFFF;
    for (int i = 1; i < 157; i++) {
        crc = LabanCalStoreCrc16(crc, slot[i]);
    }
    CHECK(slot[157] == (uint8_t)crc && slot[158] == (uint8_t)(crc >> 8));
    for (int i = 0; i < EEPROM_SIZE; i++) {
        if (i < BASE || i >= BASE + (int)LABAN_CALSTORE_SLOT_SIZE) {
            CHECK(fake.bytes[i] == 0xFF); /* nothing else touched */
        }
    }
    CHECK(fake.violations == 0);
    report = LoadFresh(&fake, &set);
    CHECK(report.status == LABAN_CALSTORE_LOADED && report.slot == 0 && report.sequence == 0);
    CHECK(SameSet(&set, &a));
    /* the next saves alternate, one more each time */
    for (int n = 1; n < 6; n++) {
        const LabanCalibrationSet next = RandomSet(&random);
        Save(&fake, &next);
        report = LoadFresh(&fake, &set);
        CHECK(report.status == LABAN_CALSTORE_LOADED && report.slot == n % 2 && report.sequence == n);
        CHECK(SameSet(&set, &next));
    }
}

/* Saves `b` over the image in `before`, the power failing after `budget` writes
 * (-1: never); returns the writes asked for. */
static long SaveCut(const Fake *const before, const LabanCalibrationSet *const b, const long budget, const bool torn,
                    Fake *const after) {
    *after = *before;
    after->writes = 0;
    after->budget = budget;
    after->torn = torn;
    after->random.state = (uint64_t)budget * 31u + 7u;
    LabanCalStore store = Store(after);
    LabanCalibrationSet loaded;
    LabanCalStoreLoad(&store, &loaded);
    LabanCalStoreBeginSave(&store, b);
    while (!LabanCalStoreStep(&store) && (budget < 0 || after->writes <= budget)) {
    }
    after->budget = -1;
    return after->writes;
}

static void CheckCuts(const Fake *const before, const LabanCalibrationSet *const a, const uint16_t sequenceA,
                      const LabanCalibrationSet *const b, const char *const label) {
    Fake after;
    const long writes = SaveCut(before, b, -1, false, &after);
    CHECK(writes > 0);
    for (long k = 0; k <= writes; k++) {
        for (int torn = 0; torn < 2; torn++) {
            if (torn && k == writes) {
                continue;
            }
            SaveCut(before, b, k, torn != 0, &after);
            LabanCalibrationSet set;
            const LabanCalStoreReport report = LoadFresh(&after, &set);
            const bool complete = k == writes;
            CHECK(report.status == LABAN_CALSTORE_LOADED);
            CHECK(SameSet(&set, complete ? b : a));
            CHECK(report.sequence == (complete ? (uint16_t)(sequenceA + 1u) : sequenceA));
            if (!SameSet(&set, complete ? b : a)) {
                fprintf(stderr, "%s: cut after %ld of %ld writes (torn %d): not the %s record\n", label, k, writes,
                        torn, complete ? "new" : "old");
            }
        }
    }
    printf("%s: a save of %ld writes cut after each of them, with and without a torn byte\n", label, writes);
}

static void TestInterruptedSaves(void) {
    LabanTestRandom random = {11};
    const LabanCalibrationSet z = RandomSet(&random);
    const LabanCalibrationSet a = RandomSet(&random);
    LabanCalibrationSet b = a;
    b.declinationDeg = -1.5f;
    const LabanCalibrationSet c = RandomSet(&random);
    Fake image;
    FakeBlank(&image);
    Save(&image, &a); /* A in slot 0; slot 1 blank */
    CheckCuts(&image, &a, 0, &c, "B over A, other slot blank");
    Save(&image, &z); /* Z in slot 1 (sequence 1) */
    Save(&image, &a); /* A in slot 0 (sequence 2), Z the older record in slot 1 */
    CheckCuts(&image, &a, 2, &c, "B over A, an older record in the slot written");
    Save(&image, &b); /* B in slot 1 (3); slot 0 holds A, saved again below */
    CheckCuts(&image, &b, 3, &a, "the slot written already holding the new set");
}

static void TestSkipsBytesThatHoldTheirValue(void) {
    LabanTestRandom random = {12};
    const LabanCalibrationSet a = RandomSet(&random);
    Fake fake;
    FakeBlank(&fake);
    Save(&fake, &a);
    Save(&fake, &a);
    const long before = fake.writes;
    Save(&fake, &a); /* over the same set two saves ago: marker, sequence, CRC, marker */
    CHECK(fake.writes - before <= 6);
    printf("saving an unchanged set wrote %ld bytes\n", fake.writes - before);
}

static void TestDamage(void) {
    LabanTestRandom random = {13};
    const LabanCalibrationSet a = RandomSet(&random);
    const LabanCalibrationSet b = RandomSet(&random);
    Fake image;
    FakeBlank(&image);
    Save(&image, &a); /* slot 0, sequence 0 */
    Save(&image, &b); /* slot 1, sequence 1 */
    for (int slot = 0; slot < 2; slot++) {
        for (unsigned offset = 0; offset < LABAN_CALSTORE_SLOT_SIZE; offset++) {
            Fake damaged = image;
            damaged.bytes[BASE + slot * LABAN_CALSTORE_SLOT_SIZE + offset] ^=
                (uint8_t)LabanTestUniform(&random, 1, 256);
            LabanCalibrationSet set;
            const LabanCalStoreReport report = LoadFresh(&damaged, &set);
            /* the newer record damaged: the older one; the older damaged: the newer still */
            CHECK(report.status == LABAN_CALSTORE_LOADED && report.slot == 1 - slot);
            CHECK(SameSet(&set, slot == 1 ? &a : &b));
        }
    }
    /* both damaged: CORRUPT and the defaults */
    Fake both = image;
    both.bytes[BASE + 40] ^= 0x10;
    both.bytes[BASE + LABAN_CALSTORE_SLOT_SIZE + 77] ^= 0x01;
    LabanCalibrationSet set;
    LabanCalibrationSet defaults;
    LabanCalibrationSetDefaults(&defaults);
    LabanCalStoreReport report = LoadFresh(&both, &set);
    CHECK(report.status == LABAN_CALSTORE_CORRUPT && SameSet(&set, &defaults));
    /* another sketch's data: CORRUPT; a save then works */
    Fake other;
    FakeBlank(&other);
    for (int i = 0; i < EEPROM_SIZE; i++) {
        other.bytes[i] = (uint8_t)(i * 7);
    }
    CHECK(LoadFresh(&other, &set).status == LABAN_CALSTORE_CORRUPT);
    Save(&other, &a);
    report = LoadFresh(&other, &set);
    CHECK(report.status == LABAN_CALSTORE_LOADED && SameSet(&set, &a));
}

static void TestSequenceWraps(void) {
    LabanTestRandom random = {14};
    const LabanCalibrationSet a = RandomSet(&random);
    const LabanCalibrationSet b = RandomSet(&random);
    Fake fake;
    FakeBlank(&fake);
    Save(&fake, &a);
    fake.bytes[BASE + 2] = 0xFF; /* sequence 65535 */
    fake.bytes[BASE + 3] = 0xFF;
    FixCrc(&fake, 0);
    LabanCalibrationSet set;
    LabanCalStoreReport report = LoadFresh(&fake, &set);
    CHECK(report.status == LABAN_CALSTORE_LOADED && report.sequence == 65535);
    Save(&fake, &b); /* slot 1, sequence 0: newer than 65535 */
    report = LoadFresh(&fake, &set);
    CHECK(report.status == LABAN_CALSTORE_LOADED && report.slot == 1 && report.sequence == 0 && SameSet(&set, &b));
    /* the same with the slots the other way round */
    Fake swapped = fake;
    memcpy(swapped.bytes + BASE, fake.bytes + BASE + LABAN_CALSTORE_SLOT_SIZE, LABAN_CALSTORE_SLOT_SIZE);
    memcpy(swapped.bytes + BASE + LABAN_CALSTORE_SLOT_SIZE, fake.bytes + BASE, LABAN_CALSTORE_SLOT_SIZE);
    report = LoadFresh(&swapped, &set);
    CHECK(report.status == LABAN_CALSTORE_LOADED && report.slot == 0 && report.sequence == 0 && SameSet(&set, &b));
    /* 0x7FFF ahead is newer, 0x8001 ahead older (the nearer way round the circle wins) */
    const uint16_t pairs[3][2] = {{0, 0x7FFF}, {0, 0x8001}, {0x1234, 0x1235}};
    const int newer[3] = {1, 0, 1};
    for (int i = 0; i < 3; i++) {
        for (int slot = 0; slot < 2; slot++) {
            fake.bytes[BASE + slot * LABAN_CALSTORE_SLOT_SIZE + 2] = (uint8_t)pairs[i][slot];
            fake.bytes[BASE + slot * LABAN_CALSTORE_SLOT_SIZE + 3] = (uint8_t)(pairs[i][slot] >> 8);
            FixCrc(&fake, slot);
        }
        report = LoadFresh(&fake, &set);
        CHECK(report.slot == newer[i] && report.sequence == pairs[i][newer[i]]);
    }
}

static void TestUnknownFormat(void) {
    LabanTestRandom random = {15};
    const LabanCalibrationSet a = RandomSet(&random);
    const LabanCalibrationSet b = RandomSet(&random);
    Fake fake;
    FakeBlank(&fake);
    Save(&fake, &a); /* slot 0 (0) */
    Save(&fake, &b); /* slot 1 (1) */
    fake.bytes[BASE + LABAN_CALSTORE_SLOT_SIZE + 1] = 2; /* a newer firmware's format */
    FixCrc(&fake, 1);
    LabanCalibrationSet set;
    LabanCalibrationSet defaults;
    LabanCalibrationSetDefaults(&defaults);
    LabanCalStoreReport report = LoadFresh(&fake, &set);
    CHECK(report.status == LABAN_CALSTORE_VERSION_UNKNOWN && report.slot == 1 && report.sequence == 1);
    CHECK(SameSet(&set, &defaults)); /* not the older record: it may be stale */
    Save(&fake, &a); /* over the older record, not the unknown one */
    report = LoadFresh(&fake, &set);
    CHECK(report.status == LABAN_CALSTORE_LOADED && report.slot == 0 && report.sequence == 2 && SameSet(&set, &a));
    CHECK(fake.bytes[BASE + LABAN_CALSTORE_SLOT_SIZE + 1] == 2);
}

static void TestErase(void) {
    LabanTestRandom random = {16};
    const LabanCalibrationSet a = RandomSet(&random);
    const LabanCalibrationSet b = RandomSet(&random);
    Fake image;
    FakeBlank(&image);
    Save(&image, &a);
    Save(&image, &b); /* b in use, slot 1 */
    LabanCalibrationSet set;
    for (long budget = 0; budget <= 2; budget++) {
        Fake fake = image;
        fake.writes = 0;
        fake.budget = budget;
        LabanCalStore store = Store(&fake);
        LabanCalStoreLoad(&store, &set);
        LabanCalStoreBeginErase(&store);
        while (!LabanCalStoreStep(&store) && fake.writes <= budget) {
        }
        fake.budget = -1;
        const LabanCalStoreReport report = LoadFresh(&fake, &set);
        /* cut short: the record in use is still b (the older a went first) */
        CHECK(report.status == (budget < 2 ? LABAN_CALSTORE_LOADED : LABAN_CALSTORE_EMPTY));
        CHECK(budget == 2 || SameSet(&set, &b));
        if (budget == 2) {
            CHECK(fake.writes == 2);
            Save(&fake, &a); /* and the store works on */
            CHECK(LoadFresh(&fake, &set).status == LABAN_CALSTORE_LOADED && SameSet(&set, &a));
        }
    }
    /* blocking, twice (the second writes nothing) */
    Fake fake = image;
    LabanCalStore store = Store(&fake);
    LabanCalStoreErase(&store);
    const long writes = fake.writes;
    LabanCalStoreErase(&store);
    CHECK(fake.writes == writes && LoadFresh(&fake, &set).status == LABAN_CALSTORE_EMPTY);
}

static void TestStepsWaitForTheEeprom(void) {
    LabanTestRandom random = {17};
    const LabanCalibrationSet a = RandomSet(&random);
    Fake fake;
    FakeBlank(&fake);
    fake.busyAfter = 3; /* like the AVR: busy for a while after each write */
    LabanCalStore store = Store(&fake);
    LabanCalibrationSet set;
    LabanCalStoreLoad(&store, &set);
    CHECK(!LabanCalStoreIsBusy(&store) && LabanCalStoreStep(&store));
    LabanCalStoreBeginSave(&store, &a);
    CHECK(LabanCalStoreIsBusy(&store));
    long steps = 0;
    long writes = 0;
    bool done = false;
    while (!done) {
        const long before = fake.writes;
        done = LabanCalStoreStep(&store);
        CHECK(fake.writes - before <= 1);
        writes += fake.writes - before;
        steps++;
    }
    CHECK(!LabanCalStoreIsBusy(&store));
    CHECK(fake.violations == 0);
    CHECK(writes <= (long)LABAN_CALSTORE_SLOT_SIZE - 1 && writes > 130); /* a blank slot: its bytes not 0xFF already */
    CHECK(steps >= writes * 4);
    printf("a save into a blank slot: %ld writes in %ld steps\n", writes, steps);
    /* a save started again part-way (the set changed): the same slot, the same number */
    const LabanCalibrationSet b = RandomSet(&random);
    LabanCalStoreBeginSave(&store, &b);
    for (int i = 0; i < 40; i++) {
        LabanCalStoreStep(&store);
    }
    LabanCalibrationSet changed = b;
    changed.fieldUt = 50.0f;
    LabanCalStoreBeginSave(&store, &changed);
    while (!LabanCalStoreStep(&store)) {
    }
    const LabanCalStoreReport report = LoadFresh(&fake, &set);
    CHECK(report.status == LABAN_CALSTORE_LOADED && report.slot == 1 && report.sequence == 1);
    CHECK(SameSet(&set, &changed));
    CHECK(fake.violations == 0);
}

static void TestSize(void) {
    printf("sizeof(LabanCalStore) = %u bytes on this host\n", (unsigned)sizeof(LabanCalStore));
}

int main(void) {
    TestCrc();
    TestNumbers();
    TestLayout();
    TestInterruptedSaves();
    TestSkipsBytesThatHoldTheirValue();
    TestDamage();
    TestSequenceWraps();
    TestUnknownFormat();
    TestErase();
    TestStepsWaitForTheEeprom();
    TestSize();
    return LabanTestFinish("test_cal_store");
}
