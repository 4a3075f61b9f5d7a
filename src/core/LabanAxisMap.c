/**
 * @file LabanAxisMap.c
 * @brief Signed axis permutations.
 */
#include "LabanAxisMap.h"

const LabanAxisMap LabanAxisMapIdentity = LABAN_AXIS_MAP_IDENTITY;

bool LabanAxisMapIsValid(const LabanAxisMap *const map) {
    unsigned used = 0;
    for (uint8_t i = 0; i < 3; i++) {
        const int value = map->axis[i] < 0 ? -map->axis[i] : map->axis[i];
        if (value < 1 || value > 3) {
            return false;
        }
        used |= 1u << (unsigned)value;
    }
    return used == 0x0Eu;
}

static float Component(const LabanVector3 v, const unsigned index) {
    return index == 0 ? v.x : (index == 1 ? v.y : v.z);
}

static void SetComponent(LabanVector3 *const v, const unsigned index, const float value) {
    if (index == 0) {
        v->x = value;
    } else if (index == 1) {
        v->y = value;
    } else {
        v->z = value;
    }
}

/* One row, by pointer (see LabanCalibration.c); in and out may be the same row. */
static void ToBodyRow(const LabanAxisMap *const map, const float *const sensor, float *const body) {
    float result[3];
    for (uint8_t i = 0; i < 3; i++) {
        const int8_t a = map->axis[i];
        const float value = sensor[(unsigned)(a < 0 ? -a : a) - 1u];
        result[i] = a < 0 ? -value : value;
    }
    for (uint8_t i = 0; i < 3; i++) {
        body[i] = result[i];
    }
}

LabanVector3 LabanAxisMapToBody(const LabanAxisMap *const map, const LabanVector3 sensor) {
    LabanVector3 body;
    ToBodyRow(map, &sensor.x, &body.x);
    return body;
}

LabanVector3 LabanAxisMapToSensor(const LabanAxisMap *const map, const LabanVector3 body) {
    LabanVector3 sensor = {0.0f, 0.0f, 0.0f};
    for (uint8_t i = 0; i < 3; i++) {
        const int8_t a = map->axis[i];
        const float value = Component(body, i);
        SetComponent(&sensor, (unsigned)(a < 0 ? -a : a) - 1u, a < 0 ? -value : value);
    }
    return sensor;
}

void LabanAxisMapToBodyMany(const LabanAxisMap *const map, const float *const sensor, const size_t count,
                            float *const body) {
    for (size_t index = 0; index < count; index++) {
        ToBodyRow(map, &sensor[3 * index], &body[3 * index]);
    }
}

void LabanAxisMapToSensorMany(const LabanAxisMap *const map, const float *const body, const size_t count,
                              float *const sensor) {
    for (size_t index = 0; index < count; index++) {
        LabanVector3ToRow(sensor, index, LabanAxisMapToSensor(map, LabanVector3FromRow(body, index)));
    }
}

void LabanAxisMapScaleCounts(const LabanAxisMap *const map, const int16_t *const counts, const float scale,
                             float *const body) {
    for (uint8_t i = 0; i < 3; i++) {
        body[i] = (float)counts[i] * scale;
    }
    if (map != NULL) {
        ToBodyRow(map, body, body); /* a negated product is the product of the negated count */
    }
}
