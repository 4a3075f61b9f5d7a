"""The board's EEPROM record (src/core/LabanCalStore.h), checked from Python against its
documentation: the slot packed by hand with struct and its CRC by binascii.crc_hqx
(CRC-16/CCITT-FALSE), the slots alternating, damage falling back to the other slot."""

from __future__ import annotations

import binascii
import struct

import numpy as np

from calibration_lines import parsed_numbers, random_calibration
from laban import _core
from laban.calibration import Calibration


def test_crc_is_crc16_ccitt_false_as_binascii_computes_it() -> None:
    rng = np.random.default_rng(0)
    assert _core.crc16_ccitt(b"123456789") == 0x29B1
    for length in (0, 1, 2, 7, 144, 1000):
        data = rng.integers(0, 256, length, dtype=np.uint8).tobytes()
        assert _core.crc16_ccitt(data) == binascii.crc_hqx(data, 0xFFFF)
        assert _core.crc16_ccitt(data, 0x1D0F) == binascii.crc_hqx(data, 0x1D0F)


def expected_slot(line: str, sequence: int) -> bytes:
    """A slot as docs/protocol.md ("Storage") lays it out: the set's 38 floats, the soft
    iron in full."""
    data = _core.parse_calibration_line(line)
    flags = data["flags"]
    assert isinstance(flags, int)
    floats = np.concatenate(
        [np.ravel(data[name]) for name in ("gyro_bias", "gyro_matrix", "accel_offset", "accel_matrix", "hard_iron")]
        + [np.ravel(data["soft_iron"]), [data["declination_deg"], data["field_ut"]]]
    )
    body = struct.pack("<BHB38f", _core.CALSTORE_FORMAT, sequence, flags, *floats)
    return bytes([0x4C]) + body + struct.pack("<H", binascii.crc_hqx(body, 0xFFFF))


def test_the_slots_are_laid_out_as_documented_and_alternate() -> None:
    rng = np.random.default_rng(1)
    base = 64
    image = bytes([0xFF]) * 1024
    assert _core.eeprom_load(image, base)[0] == "empty"
    lines = [random_calibration(rng).upload_line() for _ in range(5)]
    slot_size = _core.CALSTORE_SLOT_SIZE
    assert slot_size == 159 and _core.CALSTORE_SIZE == 318
    for sequence, line in enumerate(lines):
        image = _core.eeprom_save_line(image, base, line)
        slot = sequence % 2
        start = base + slot * slot_size
        assert image[start : start + slot_size] == expected_slot(line, sequence)
        end = base + 2 * slot_size
        assert image[:base] == bytes([0xFF]) * base and image[end:] == bytes([0xFF]) * (1024 - end)
        status, loaded_slot, loaded_sequence, flags, numbers = _core.eeprom_load(image, base)
        assert (status, loaded_slot, loaded_sequence) == ("loaded", slot, sequence)
        assert flags == Calibration.from_upload_line(line).flags()
        np.testing.assert_array_equal(numbers, parsed_numbers(_core.parse_calibration_line(line)))


def test_a_damaged_record_falls_back_to_the_other_slot() -> None:
    rng = np.random.default_rng(2)
    first, second = (random_calibration(rng).upload_line() for _ in range(2))
    image = _core.eeprom_save_line(_core.eeprom_save_line(bytes([0xFF]) * 512, 0, first), 0, second)
    for offset in rng.choice(_core.CALSTORE_SLOT_SIZE, 20, replace=False):
        damaged = bytearray(image)
        damaged[_core.CALSTORE_SLOT_SIZE + int(offset)] ^= 0x20
        status, slot, sequence, _, numbers = _core.eeprom_load(bytes(damaged), 0)
        assert (status, slot, sequence) == ("loaded", 0, 0)
        np.testing.assert_array_equal(numbers, parsed_numbers(_core.parse_calibration_line(first)))
    damaged = bytearray(image)
    damaged[10] ^= 1
    damaged[_core.CALSTORE_SLOT_SIZE + 10] ^= 1
    assert _core.eeprom_load(bytes(damaged), 0)[0] == "corrupt"
