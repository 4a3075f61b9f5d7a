// Stillness detection over numpy arrays (LabanStillness.h).
#include "Bindings.h"

extern "C" {
#include "LabanStillness.h"
}

namespace laban_bindings {

void BindStillness(nb::module_ &module) {
    module.def(
        "stillness_default_settings",
        []() {
            const LabanStillnessSettings &s = LabanStillnessDefaultSettings;
            return std::make_tuple(s.gyroThreshold, s.accelThreshold, s.maximumTilt, s.timeConstant,
                                   s.minimumDuration, s.maximumRateChange);
        },
        "(gyro threshold °/s, accel threshold m/s², maximum tilt degrees, time constant s, minimum duration s, "
        "maximum rate change °/s)");
    module.def(
        "stillness_run",
        [](FloatRows3In gyroscope, FloatRows3In accelerometer, FloatIn dt, float gyroThreshold, float accelThreshold,
           float maximumTilt, float timeConstant, float minimumDuration, float maximumRateChange, ByteOut still) {
            const std::size_t count = gyroscope.shape(0);
            RequireRows(accelerometer, count, "accelerometer");
            RequireRows(still, count, "still");
            if (dt.shape(0) != 1) {
                RequireRows(dt, count, "dt");
            }
            const LabanStillnessSettings settings = {gyroThreshold, accelThreshold, maximumTilt, timeConstant,
                                                     minimumDuration, maximumRateChange};
            LabanStillness detector;
            LabanStillnessInitialise(&detector, &settings);
            nb::gil_scoped_release release;
            return LabanStillnessRun(&detector, gyroscope.data(), accelerometer.data(), dt.data(),
                                     dt.shape(0) == 1 ? 0 : 1, count, still.data());
        },
        nb::arg("gyroscope"), nb::arg("accelerometer"), nb::arg("dt"), nb::arg("gyro_threshold"),
        nb::arg("accel_threshold"), nb::arg("maximum_tilt"), nb::arg("time_constant"), nb::arg("minimum_duration"),
        nb::arg("maximum_rate_change"),
        nb::arg("still").noconvert());
}

}  // namespace laban_bindings
