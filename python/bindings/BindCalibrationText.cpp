// The $LBCAL upload line through the firmware's own parser (LabanCalText.h), and the
// number conversions it uses (LabanNumber.h). The messages live here, not in the core:
// the board writes its own from flash.
#include <nanobind/stl/string.h>

#include "Bindings.h"

extern "C" {
#include "LabanCalText.h"
#include "LabanNumber.h"
}

namespace laban_bindings {

namespace {

// Field names of a line of `version` (LabanCalText.h numbers the fields).
std::string FieldName(const int version, const int field) {
    static const char *const numbers[LABAN_CALIBRATION_NUMBERS] = {
        "gx",  "gy",  "gz",  "g00", "g01", "g02", "g10", "g11", "g12", "g20", "g21", "g22",
        "ox",  "oy",  "oz",  "m00", "m01", "m02", "m10", "m11", "m12", "m20", "m21", "m22",
        "bx",  "by",  "bz",  "a00", "a01", "a02", "a11", "a12", "a22", "decl", "field"};
    const int count = version == 1 ? LABAN_CALIBRATION_NUMBERS - 9 : LABAN_CALIBRATION_NUMBERS;
    if (field == 0) {
        return "LBCAL";
    }
    if (field == 1) {
        return "version";
    }
    if (field == 2) {
        return "flags";
    }
    const int number = field - 3;
    if (number >= count) {
        return number == count ? "checksum" : "an extra field";
    }
    return numbers[version == 1 && number >= 3 ? number + 9 : number];
}

std::string Where(const int version, const int field) {
    return "field " + std::to_string(field) + " (" + FieldName(version, field) + ")";
}

}  // namespace

// What the parser's error means, naming the field and what to do.
std::string CalTextMessage(const LabanCalText &parser) {
    const int version = LabanCalTextGetVersion(&parser);
    const int field = LabanCalTextGetErrorField(&parser);
    const int numbers = version == 1 ? LABAN_CALIBRATION_NUMBERS - 9 : LABAN_CALIBRATION_NUMBERS;
    std::string reason;
    switch (LabanCalTextGetError(&parser)) {
    case LABAN_CALTEXT_ERROR_NONE:
        return "";
    case LABAN_CALTEXT_ERROR_START:
        reason = "not a calibration line: it must start with \"$LBCAL,\"";
        break;
    case LABAN_CALTEXT_ERROR_VERSION:
        reason = "the format version (field 1) is not 1 or 2: written by a newer laban? update the firmware";
        break;
    case LABAN_CALTEXT_ERROR_FLAGS:
        reason = "the flags (field 2) are not a decimal number of the parts 1, 2, 4, 8" +
                 std::string(version == 1 ? " (version 1)" : ", 16");
        break;
    case LABAN_CALTEXT_ERROR_NUMBER:
        reason = Where(version, field) + " is not a decimal number";
        break;
    case LABAN_CALTEXT_ERROR_NOT_FINITE:
        reason = Where(version, field) + " is not finite (nan, inf, or beyond ±3.4e38)";
        break;
    case LABAN_CALTEXT_ERROR_FIELD_TOO_LONG:
        reason = Where(version, field) + " has more than " + std::to_string(LABAN_CALTEXT_FIELD_MAX) + " characters";
        break;
    case LABAN_CALTEXT_ERROR_TOO_FEW_FIELDS:
        reason = "the line ends at " + Where(version, field) + ": it needs " + std::to_string(numbers) +
                 " numbers (cut short?)";
        break;
    case LABAN_CALTEXT_ERROR_TOO_MANY_FIELDS:
        reason = "more than " + std::to_string(numbers) + " numbers: field " + std::to_string(field) + " is one too many";
        break;
    case LABAN_CALTEXT_ERROR_CHARACTER:
        reason = Where(version, field) + " holds a control character, '$' or a non-ASCII byte";
        break;
    case LABAN_CALTEXT_ERROR_NO_CHECKSUM:
        reason = "the line does not end in '*' and two hexadecimal digits (the checksum)";
        break;
    case LABAN_CALTEXT_ERROR_CHECKSUM:
        reason = "the checksum does not match: the line was damaged on the way; send it again";
        break;
    case LABAN_CALTEXT_ERROR_RANGE:
        reason = Where(version, field) + " is out of range (gyroscope bias within ±34.9 rad/s, accelerometer offset " +
                 "±156.9 m/s², hard iron ±810 µT, declination -180..180°, field 0..1000 µT): a unit mistake?";
        break;
    case LABAN_CALTEXT_ERROR_MATRIX:
        reason = "the matrix from " + Where(version, field) +
                 " cannot be a calibration (diagonal within 0.5..2, the rest within ±0.5, determinant 1/8..8): a unit "
                 "or axis mistake?";
        break;
    }
    return reason + " (character " + std::to_string(LabanCalTextGetTaken(&parser)) + ")";
}

namespace {

nb::list Vector(const LabanVector3 &v) {
    nb::list list;
    list.append(v.x);
    list.append(v.y);
    list.append(v.z);
    return list;
}

nb::list Rows(const LabanMatrix3 &m) {
    nb::list rows;
    for (const auto &row : m.m) {
        nb::list list;
        for (const float value : row) {
            list.append(value);
        }
        rows.append(list);
    }
    return rows;
}

nb::dict SetToDict(const LabanCalibrationSet &set, const int version) {
    nb::dict result;
    result["version"] = version;
    result["flags"] = set.flags;
    result["gyro_bias"] = Vector(set.gyroscope.offset);
    result["gyro_matrix"] = Rows(set.gyroscope.matrix);
    result["accel_offset"] = Vector(set.accelerometer.offset);
    result["accel_matrix"] = Rows(set.accelerometer.matrix);
    result["hard_iron"] = Vector(set.magnetometer.offset);
    result["soft_iron"] = Rows(set.magnetometer.matrix);
    result["declination_deg"] = set.declinationDeg;
    result["field_ut"] = set.fieldUt;
    return result;
}

// Feeds bytes; returns the status after the last one.
LabanCalTextStatus Push(LabanCalText &parser, const std::string &text) {
    LabanCalTextStatus status = LabanCalTextGetStatus(&parser);
    for (const char c : text) {
        status = LabanCalTextPush(&parser, c);
    }
    return status;
}

}  // namespace

void BindCalibrationText(nb::module_ &module) {
    module.attr("CALIBRATION_NUMBERS") = LABAN_CALIBRATION_NUMBERS;
    module.attr("CALTEXT_FIELD_MAX") = LABAN_CALTEXT_FIELD_MAX;
    nb::enum_<LabanCalTextStatus>(module, "CalTextStatus")
        .value("MORE", LABAN_CALTEXT_MORE)
        .value("DONE", LABAN_CALTEXT_DONE)
        .value("ERROR", LABAN_CALTEXT_ERROR);
    nb::enum_<LabanCalTextError>(module, "CalTextError")
        .value("NONE", LABAN_CALTEXT_ERROR_NONE)
        .value("START", LABAN_CALTEXT_ERROR_START)
        .value("VERSION", LABAN_CALTEXT_ERROR_VERSION)
        .value("FLAGS", LABAN_CALTEXT_ERROR_FLAGS)
        .value("NUMBER", LABAN_CALTEXT_ERROR_NUMBER)
        .value("NOT_FINITE", LABAN_CALTEXT_ERROR_NOT_FINITE)
        .value("FIELD_TOO_LONG", LABAN_CALTEXT_ERROR_FIELD_TOO_LONG)
        .value("TOO_FEW_FIELDS", LABAN_CALTEXT_ERROR_TOO_FEW_FIELDS)
        .value("TOO_MANY_FIELDS", LABAN_CALTEXT_ERROR_TOO_MANY_FIELDS)
        .value("CHARACTER", LABAN_CALTEXT_ERROR_CHARACTER)
        .value("NO_CHECKSUM", LABAN_CALTEXT_ERROR_NO_CHECKSUM)
        .value("CHECKSUM", LABAN_CALTEXT_ERROR_CHECKSUM)
        .value("RANGE", LABAN_CALTEXT_ERROR_RANGE)
        .value("MATRIX", LABAN_CALTEXT_ERROR_MATRIX);

    nb::class_<LabanCalText>(module, "CalTextParser",
                             "The firmware's $LBCAL parser (LabanCalText.h), fed as the board is: piece by piece.")
        .def(
            "__init__", [](LabanCalText *parser) { LabanCalTextBegin(new (parser) LabanCalText()); },
            "A parser at the start of a line.")
        .def(
            "push", [](LabanCalText &parser, nb::bytes data) { return Push(parser, std::string(data.c_str(), data.size())); },
            nb::arg("data"), "Feeds the bytes of data one at a time; the status after the last.")
        .def_prop_ro("status", [](const LabanCalText &parser) { return LabanCalTextGetStatus(&parser); })
        .def_prop_ro("taken", [](const LabanCalText &parser) { return LabanCalTextGetTaken(&parser); },
                     "Characters taken since the start, the '$' included.")
        .def_prop_ro("error", [](const LabanCalText &parser) { return LabanCalTextGetError(&parser); })
        .def_prop_ro("error_field", [](const LabanCalText &parser) { return LabanCalTextGetErrorField(&parser); },
                     "The field at fault: 0 LBCAL, 1 version, 2 flags, 3.. the numbers, then the checksum.")
        .def_prop_ro("version", [](const LabanCalText &parser) { return LabanCalTextGetVersion(&parser); })
        .def_prop_ro("message", [](const LabanCalText &parser) { return CalTextMessage(parser); },
                     "What the error means, naming the field; '' when there is none.")
        .def(
            "result",
            [](const LabanCalText &parser) -> std::optional<nb::dict> {
                const LabanCalibrationSet *const set = LabanCalTextGetSet(&parser);
                if (set == nullptr) {
                    return std::nullopt;
                }
                return SetToDict(*set, LabanCalTextGetVersion(&parser));
            },
            nb::sig("def result(self) -> dict[str, object] | None"),
            "The calibration after DONE (as parse_calibration_line returns it), else None.");

    module.def(
        "parse_calibration_line",
        [](const std::string &line) {
            // One line, its ending optional.
            std::string text = line;
            if (text.empty() || text.back() != '\n') {
                text += '\n';
            }
            if (text.find('\n') != text.size() - 1) {
                throw nb::value_error("$LBCAL line refused: the text holds more than one line");
            }
            LabanCalText parser;
            LabanCalTextBegin(&parser);
            if (Push(parser, text) != LABAN_CALTEXT_DONE) {
                throw nb::value_error(("$LBCAL line refused: " + CalTextMessage(parser)).c_str());
            }
            return SetToDict(*LabanCalTextGetSet(&parser), LabanCalTextGetVersion(&parser));
        },
        nb::arg("line"), nb::sig("def parse_calibration_line(line: str) -> dict[str, object]"),
        "The calibration a $LBCAL line holds, read by the firmware's parser: a dict with version, flags, gyro_bias "
        "(rad/s), gyro_matrix (rows), accel_offset (m/s²), accel_matrix, hard_iron (µT), soft_iron, "
        "declination_deg, field_ut (µT), every number the float32 the board keeps. Raises ValueError with the "
        "parser's reason.");

    module.def(
        "number_read",
        [](const std::string &text) {
            float value = 0.0f;
            switch (LabanNumberRead(text.data(), text.size(), &value)) {
            case LABAN_NUMBER_OK:
                return value;
            case LABAN_NUMBER_NOT_FINITE:
                throw nb::value_error(("not finite: " + text).c_str());
            case LABAN_NUMBER_SYNTAX:
            default:
                throw nb::value_error(("not a decimal number: " + text).c_str());
            }
        },
        nb::arg("text"), "LabanNumberRead: the float32 nearest the decimal text; ValueError for junk and non-finite.");
    module.def(
        "number_format_fixed",
        [](const float value, const uint8_t decimals) {
            char text[LABAN_NUMBER_FIXED_MAX + 1];
            LabanNumberFormatFixed(value, decimals, text, sizeof text);
            return std::string(text);
        },
        nb::arg("value"), nb::arg("decimals"),
        "LabanNumberFormatFixed: value with `decimals` digits after the point, ties to even (Python's format); '' when it "
        "cannot be written.");
}

}  // namespace laban_bindings
