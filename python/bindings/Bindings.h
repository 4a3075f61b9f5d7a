// Shared declarations of the nanobind module laban._core: one Bind* function per
// core concept, array type aliases, and the shape checks every binding uses.
// The bindings only move arrays in and out; every formula is in src/core.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

namespace laban_bindings {

namespace nb = nanobind;

// Read-only input arrays (C-contiguous, on the CPU).
using FloatRows3In = nb::ndarray<const float, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;
using FloatIn = nb::ndarray<const float, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using BytesIn = nb::ndarray<const uint8_t, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using ByteIn = nb::ndarray<const uint8_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

// Output arrays allocated by the Python layer and filled here.
using FloatRows3Out = nb::ndarray<float, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;
using FloatRows2Out = nb::ndarray<float, nb::shape<-1, 2>, nb::c_contig, nb::device::cpu>;
using FloatRows4Out = nb::ndarray<float, nb::shape<-1, 4>, nb::c_contig, nb::device::cpu>;
using FloatOut = nb::ndarray<float, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using ByteOut = nb::ndarray<uint8_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

// Raises ValueError unless an array has `expected` rows.
template <typename Array>
void RequireRows(const Array &array, const std::size_t expected, const char *name) {
    if (array.shape(0) != expected) {
        throw nb::value_error((std::string(name) + " has " + std::to_string(array.shape(0)) +
                               " rows, expected " + std::to_string(expected))
                                  .c_str());
    }
}

// Raises ValueError unless a byte matrix has `columns` columns.
inline void RequireColumns(const BytesIn &array, const std::size_t columns, const char *name) {
    if (array.shape(1) != columns) {
        throw nb::value_error((std::string(name) + " has " + std::to_string(array.shape(1)) +
                               " columns, expected " + std::to_string(columns))
                                  .c_str());
    }
}

// The sensor rows of an estimator's batch, their row counts checked against the
// gyroscope's: magnetometer nullptr when absent, dtStride 0 when one dt is given.
struct SensorRows {
    const float *gyroscope;
    const float *accelerometer;
    const float *magnetometer;
    const float *dt;
    std::size_t dtStride;
    std::size_t count;
};

inline SensorRows CheckSensorRows(const FloatRows3In &gyroscope, const FloatRows3In &accelerometer,
                                  const std::optional<FloatRows3In> &magnetometer, const FloatIn &dt,
                                  const FloatRows4Out &quaternions) {
    const std::size_t count = gyroscope.shape(0);
    RequireRows(accelerometer, count, "accelerometer");
    RequireRows(quaternions, count, "quaternions");
    if (magnetometer) {
        RequireRows(*magnetometer, count, "magnetometer");
    }
    if (dt.shape(0) != 1) {
        RequireRows(dt, count, "dt");
    }
    return {gyroscope.data(), accelerometer.data(), magnetometer ? magnetometer->data() : nullptr, dt.data(),
            dt.shape(0) == 1 ? std::size_t{0} : std::size_t{1}, count};
}

// A configuration sequence as (register, value) pairs (a Python list of tuples).
using RegisterWrites = std::vector<std::pair<uint8_t, uint8_t>>;

template <typename Write>
RegisterWrites WritesToPairs(const Write *writes, const std::size_t count) {
    RegisterWrites pairs;
    for (std::size_t index = 0; index < count; index++) {
        pairs.emplace_back(writes[index].reg, writes[index].value);
    }
    return pairs;
}

void BindMpu6050(nb::module_ &module);
void BindHmc5883l(nb::module_ &module);
void BindQmc5883l(nb::module_ &module);
void BindAttitude(nb::module_ &module);
void BindKalman2(nb::module_ &module);
void BindGeometry(nb::module_ &module);
void BindStillness(nb::module_ &module);
void BindFilter(nb::module_ &module);
void BindSeedFilter(nb::module_ &module);
void BindCalibrationText(nb::module_ &module);
void BindCalibrationStore(nb::module_ &module);

}  // namespace laban_bindings
