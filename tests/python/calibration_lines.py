"""Helpers of the calibration-line and EEPROM tests: plausible random calibrations, the
parser's result as the line's 35 numbers, and an independent fingerprint of a line."""

from __future__ import annotations

import binascii
import struct

import numpy as np

from laban import _core
from laban.calibration import Calibration

PARTS = ("gyro_bias", "gyro_matrix", "accel", "mag", "declination", "field")


def random_calibration(rng: np.random.Generator, parts: tuple[str, ...] = PARTS) -> Calibration:
    """A plausible calibration (values in the ranges real ones take), with `parts`."""

    def matrix(scale: float, symmetric: bool = False) -> np.ndarray:
        m = np.eye(3) + rng.normal(0.0, scale, (3, 3)) * rng.choice([1.0, 1e-4], (3, 3))
        return (m + m.T) / 2 if symmetric else m

    return Calibration(
        gyro_bias=rng.uniform(-0.3, 0.3, 3) * rng.choice([1.0, 1e-3, 1e-5], 3) if "gyro_bias" in parts else None,
        gyro_matrix=matrix(0.02) if "gyro_matrix" in parts else None,
        accel_offset=rng.uniform(-1.5, 1.5, 3) if "accel" in parts else None,
        accel_matrix=matrix(0.02, symmetric=True) if "accel" in parts else None,
        hard_iron=rng.uniform(-300.0, 300.0, 3) if "mag" in parts else None,
        soft_iron=matrix(0.1, symmetric=True) if "mag" in parts else None,
        declination_deg=float(rng.uniform(-180.0, 180.0)) if "declination" in parts else None,
        field_ut=float(rng.uniform(22.0, 67.0)) if "field" in parts else None,
    )


def line_numbers(line: str) -> list[str]:
    """The 35 number fields of a version 2 line, as text."""
    body = line[1:].partition("*")[0]
    return body.split(",")[3:]


def parsed_numbers(data: dict[str, object]) -> np.ndarray:
    """The parser's dict as the line's 35 numbers, in the line's order."""
    soft = np.asarray(data["soft_iron"], dtype=np.float64)
    return np.concatenate(
        [
            np.ravel(data["gyro_bias"]),
            np.ravel(data["gyro_matrix"]),
            np.ravel(data["accel_offset"]),
            np.ravel(data["accel_matrix"]),
            np.ravel(data["hard_iron"]),
            [soft[i, j] for i, j in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))],
            [data["declination_deg"], data["field_ut"]],
        ]
    ).astype(np.float64)


def reference_fingerprint(line: str) -> int:
    """The board's fingerprint of `line` computed independently of the C store: the
    CRC-16/CCITT-FALSE (binascii) of the flags byte and the 38 float32 (struct,
    little-endian) of the set the firmware's parser reads from the line."""
    data = _core.parse_calibration_line(line)
    names = ("gyro_bias", "gyro_matrix", "accel_offset", "accel_matrix", "hard_iron", "soft_iron")
    floats = [float(x) for name in names for x in np.ravel(np.asarray(data[name], dtype=np.float64))]
    floats += [float(np.float64(data[name])) for name in ("declination_deg", "field_ut")]  # type: ignore[arg-type]
    assert len(floats) == 38
    flags = data["flags"]
    assert isinstance(flags, int)
    return binascii.crc_hqx(struct.pack("<B38f", flags, *floats), 0xFFFF)
