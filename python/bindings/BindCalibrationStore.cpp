// The EEPROM record (LabanCalStore.h) over an EEPROM image held in Python bytes: what
// the board writes and reads, for tests and for reading a board's EEPROM dump.
#include <nanobind/stl/string.h>

#include "Bindings.h"

extern "C" {
#include "LabanCalStore.h"
#include "LabanCalText.h"
}

namespace laban_bindings {

std::string CalTextMessage(const LabanCalText &parser);

namespace {

struct Image {
    std::string bytes;
};

uint8_t ImageRead(void *context, uint16_t address) {
    const Image &image = *static_cast<Image *>(context);
    return address < image.bytes.size() ? static_cast<uint8_t>(image.bytes[address]) : 0xFF;
}

void ImageWrite(void *context, uint16_t address, uint8_t value) {
    Image &image = *static_cast<Image *>(context);
    if (address < image.bytes.size()) {
        image.bytes[address] = static_cast<char>(value);
    }
}

bool ImageReady(void *) { return true; }

LabanCalStore OpenStore(Image &image, const unsigned base) {
    if (base + LABAN_CALSTORE_SIZE > image.bytes.size() || base > 0xFFFF - LABAN_CALSTORE_SIZE) {
        throw nb::value_error(("the store takes " + std::to_string(LABAN_CALSTORE_SIZE) + " bytes from base " +
                               std::to_string(base) + ": the image has " + std::to_string(image.bytes.size()))
                                  .c_str());
    }
    const LabanEeprom eeprom = {ImageRead, ImageWrite, ImageReady, &image};
    LabanCalStore store;
    LabanCalStoreInitialise(&store, &eeprom, static_cast<uint16_t>(base));
    return store;
}

const char *StatusName(const LabanCalStoreStatus status) {
    switch (status) {
    case LABAN_CALSTORE_LOADED:
        return "loaded";
    case LABAN_CALSTORE_EMPTY:
        return "empty";
    case LABAN_CALSTORE_CORRUPT:
        return "corrupt";
    case LABAN_CALSTORE_VERSION_UNKNOWN:
    default:
        return "version unknown";
    }
}

}  // namespace

void BindCalibrationStore(nb::module_ &module) {
    module.attr("CALSTORE_SLOT_SIZE") = LABAN_CALSTORE_SLOT_SIZE;
    module.attr("CALSTORE_SIZE") = LABAN_CALSTORE_SIZE;
    module.attr("CALSTORE_FORMAT") = LABAN_CALSTORE_FORMAT;
    module.attr("CALSTORE_MARKER") = LABAN_CALSTORE_MARKER;

    module.def(
        "crc16_ccitt",
        [](nb::bytes data, uint16_t crc) {
            for (std::size_t i = 0; i < data.size(); i++) {
                crc = LabanCalStoreCrc16(crc, static_cast<uint8_t>(data.c_str()[i]));
            }
            return crc;
        },
        nb::arg("data"), nb::arg("crc") = 0xFFFF, "CRC-16/CCITT-FALSE of data, from crc (LabanCalStoreCrc16).");

    module.def(
        "calibration_fingerprint",
        [](const std::string &line) {
            LabanCalText parser;
            LabanCalTextBegin(&parser);
            for (const char c : line + "\n") {
                LabanCalTextPush(&parser, c);
            }
            const LabanCalibrationSet *const set = LabanCalTextGetSet(&parser);
            if (set == nullptr) {
                throw nb::value_error(("$LBCAL line refused: " + CalTextMessage(parser)).c_str());
            }
            return LabanCalStoreFingerprint(set);
        },
        nb::arg("line"),
        "The fingerprint the board reports for the calibration of a $LBCAL line (LabanCalStoreFingerprint of the "
        "set the firmware's parser reads from it: CRC-16/CCITT-FALSE of its flags and 38 float32). Raises "
        "ValueError with the parser's reason.");

    module.def(
        "eeprom_save_line",
        [](nb::bytes image, const unsigned base, const std::string &line) {
            LabanCalText parser;
            LabanCalTextBegin(&parser);
            for (const char c : line + "\n") {
                LabanCalTextPush(&parser, c);
            }
            if (LabanCalTextGetSet(&parser) == nullptr) {
                throw nb::value_error(("$LBCAL line refused: " + CalTextMessage(parser)).c_str());
            }
            Image copy{std::string(image.c_str(), image.size())};
            LabanCalStore store = OpenStore(copy, base);
            LabanCalibrationSet loaded;
            LabanCalStoreLoad(&store, &loaded);
            LabanCalStoreSave(&store, LabanCalTextGetSet(&parser));
            return nb::bytes(copy.bytes.data(), copy.bytes.size());
        },
        nb::arg("image"), nb::arg("base"), nb::arg("line"),
        "The EEPROM image after the board has taken the $LBCAL line and saved it (LabanCalStoreSave) into the "
        "store at `base`.");

    module.def(
        "eeprom_load",
        [](nb::bytes image, const unsigned base) {
            Image copy{std::string(image.c_str(), image.size())};
            LabanCalStore store = OpenStore(copy, base);
            LabanCalibrationSet set;
            const LabanCalStoreReport report = LabanCalStoreLoad(&store, &set);
            nb::list numbers;
            for (uint8_t i = 0; i < LABAN_CALIBRATION_NUMBERS; i++) {
                numbers.append(LabanCalibrationSetGetNumber(&set, i));
            }
            return nb::make_tuple(StatusName(report.status), report.slot, report.sequence, set.flags, numbers);
        },
        nb::arg("image"), nb::arg("base"),
        nb::sig("def eeprom_load(image: bytes, base: int) -> tuple[str, int, int, int, list[float]]"),
        "What the board loads from an EEPROM image (LabanCalStoreLoad): (status: loaded, empty, corrupt or "
        "version unknown; slot; sequence; flags; the 35 numbers in the $LBCAL line's order).");
}

}  // namespace laban_bindings
