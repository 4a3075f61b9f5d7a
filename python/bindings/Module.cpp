// The compiled module laban._core: the C core exposed to Python.
#include "Bindings.h"

extern "C" {
#include "LabanCore.h"
}

NB_MODULE(_core, module) {
    module.doc() = "Laban's C core (private: use the laban package).";
    module.attr("VERSION") = LABAN_VERSION;
    module.attr("STANDARD_GRAVITY") = LABAN_STANDARD_GRAVITY;
    module.attr("MICROTESLA_PER_GAUSS") = LABAN_MICROTESLA_PER_GAUSS;
    laban_bindings::BindMpu6050(module);
    laban_bindings::BindHmc5883l(module);
    laban_bindings::BindQmc5883l(module);
    laban_bindings::BindAttitude(module);
    laban_bindings::BindKalman2(module);
    laban_bindings::BindGeometry(module);
    laban_bindings::BindStillness(module);
    laban_bindings::BindFilter(module);
    laban_bindings::BindSeedFilter(module);
    laban_bindings::BindCalibrationText(module);
    laban_bindings::BindCalibrationStore(module);
}
