"""The calibration file (JSON), the C header for a sketch, and the one-line form the
firmware's calibration upload command takes.

JSON (every number in the body frame):

    {
      "format": "laban-calibration", "version": 2,
      "gyro_bias": [3] rad/s, "gyro_matrix": [3][3]         ω_c = G (ω - bias)
      "accel_offset": [3] m/s², "accel_matrix": [3][3]      f_c = M (f - offset)
      "hard_iron": [3] µT, "soft_iron": [3][3] rows           m_c = A (m - b)
      "declination_deg", "inclination_deg", "field_ut", "gravity_ms2",
      "place": {...}, "date", "quality": {"gyro": ..., "accel": ..., "mag": ...},
      "created", "tool", "source"
    }

Upload line (NMEA-style: comma-separated fields, then * and the XOR of every
character between $ and * as two hex digits):

    $LBCAL,2,<flags>,gx,gy,gz,g00..g22,ox,oy,oz,m00..m22,bx,by,bz,a00,a01,a02,a11,a12,a22,decl,field*HH

flags: 1 gyro bias, 2 accel, 4 magnetometer, 8 declination, 16 gyro matrix; absent
parts hold their neutral values (0 and identity). Version 1 files (no gyro matrix)
are read as having none; version 1 lines (26 numbers: no g00..g22, flags up to 15)
are read too.

The line has one reader, the firmware's (src/core/LabanCalText.h): `from_upload_line`
reads it through the C core, so the host accepts and refuses exactly what the board
does, and gets the very float32 values the board keeps.
"""

from __future__ import annotations

import datetime as dt
import json
import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .. import __version__, _core
from ..geometry import apply_calibration
from ..logfile import Log
from .errors import CalibrationError

FloatArray = NDArray[np.float64]
FORMAT = "laban-calibration"
VERSION = 2
#: Versions this reader accepts (1: before the gyro matrix).
READABLE_VERSIONS = (1, 2)


def _numbers(value: object, name: str, path: str) -> FloatArray:
    try:
        return np.asarray(value, dtype=float)
    except (TypeError, ValueError, OverflowError) as error:
        raise CalibrationError(f"{path}: {name} must hold numbers, got {value!r}") from error


def _vector(value: object, name: str, path: str) -> FloatArray | None:
    if value is None:
        return None
    array = _numbers(value, name, path)
    if array.shape != (3,) or not np.all(np.isfinite(array)):
        raise CalibrationError(f"{path}: {name} must be 3 finite numbers, got {value!r}")
    return array


def _finite(value: float) -> bool:
    try:
        return math.isfinite(float(value))
    except OverflowError:
        return False


def _matrix(value: object, name: str, path: str) -> FloatArray | None:
    if value is None:
        return None
    array = _numbers(value, name, path)
    if array.shape != (3, 3) or not np.all(np.isfinite(array)):
        raise CalibrationError(f"{path}: {name} must be a 3×3 matrix of finite numbers (rows), got {value!r}")
    return array


@dataclass
class Calibration:
    """A board's calibration; parts not calibrated are None."""

    gyro_bias: FloatArray | None = None
    gyro_matrix: FloatArray | None = None
    accel_offset: FloatArray | None = None
    accel_matrix: FloatArray | None = None
    hard_iron: FloatArray | None = None
    soft_iron: FloatArray | None = None
    declination_deg: float | None = None
    inclination_deg: float | None = None
    field_ut: float | None = None
    gravity_ms2: float | None = None
    place: dict[str, object] = field(default_factory=dict)
    date: str | None = None
    quality: dict[str, object] = field(default_factory=dict)
    source: str | None = None
    created: str | None = None
    tool: str = f"laban {__version__}"

    # --- JSON --------------------------------------------------------------------
    def to_dict(self) -> dict[str, object]:
        def listed(value: FloatArray | None) -> object:
            return None if value is None else np.asarray(value).tolist()

        return {
            "format": FORMAT,
            "version": VERSION,
            "gyro_bias": listed(self.gyro_bias),
            "gyro_matrix": listed(self.gyro_matrix),
            "accel_offset": listed(self.accel_offset),
            "accel_matrix": listed(self.accel_matrix),
            "hard_iron": listed(self.hard_iron),
            "soft_iron": listed(self.soft_iron),
            "declination_deg": self.declination_deg,
            "inclination_deg": self.inclination_deg,
            "field_ut": self.field_ut,
            "gravity_ms2": self.gravity_ms2,
            "place": self.place,
            "date": self.date,
            "quality": self.quality,
            "source": self.source,
            "created": self.created,
            "tool": self.tool,
        }

    def write(self, path: str | Path) -> Path:
        """Writes the JSON file through a temporary file (`laban.outputs.atomic_write`)."""
        from ..outputs import write_text

        stamped = replace(self, created=dt.datetime.now(dt.timezone.utc).isoformat(timespec="seconds"))
        return write_text(path, json.dumps(stamped.to_dict(), indent=2, default=_json_default) + "\n")

    def check(self, where: str) -> None:
        """Refuses numbers that cannot be a calibration, by the firmware's own rules (the C
        core's `$LBCAL` parser, LabanCalText.h: offsets within the sensors' full scale,
        matrices with a diagonal in [0.5, 2], off-diagonal terms within ±0.5 and a
        determinant in [1/8, 8]: no zeros, no mirror such as −I, nothing huge), and a
        soft-iron matrix that is not symmetric.

        Raises:
            CalibrationError: names `where`, the value at fault and what to do.
        """
        if self.soft_iron is not None and not np.allclose(self.soft_iron, self.soft_iron.T, rtol=1e-6, atol=1e-9):
            raise CalibrationError(
                f"{where}: soft_iron is not symmetric ({self.soft_iron.tolist()}); "
                "recalibrate with `laban calibrate mag`"
            )
        try:
            Calibration.from_upload_line(self.upload_line())
        except CalibrationError as error:
            raise CalibrationError(
                f"{where}: these numbers cannot be a calibration: {error}; recalibrate with `laban calibrate`"
            ) from error

    @classmethod
    def read(cls, path: str | Path) -> Calibration:
        from ..logfile import LogError, read_input

        path = Path(path)
        try:
            data = json.loads(read_input(path, "calibration (CAL.json)").decode("utf-8"))
        except LogError as error:
            raise CalibrationError(str(error)) from error
        except UnicodeDecodeError as error:
            raise CalibrationError(
                f"{path}: not a calibration file (not text: an image or another binary file?); "
                "give the CAL.json that `laban calibrate` wrote"
            ) from error
        except json.JSONDecodeError as error:
            raise CalibrationError(f"{path}: not JSON ({error}); was it edited by hand?") from error
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            raise CalibrationError(f'{path}: not a Laban calibration file (no "format": "{FORMAT}")')
        if data.get("version") not in READABLE_VERSIONS:
            raise CalibrationError(
                f"{path}: calibration format version {data.get('version')!r}; this laban reads versions "
                f"{', '.join(map(str, READABLE_VERSIONS))}: update laban"
            )
        name = str(path)
        calibration = cls(
            gyro_bias=_vector(data.get("gyro_bias"), "gyro_bias", name),
            gyro_matrix=_matrix(data.get("gyro_matrix"), "gyro_matrix", name),
            accel_offset=_vector(data.get("accel_offset"), "accel_offset", name),
            accel_matrix=_matrix(data.get("accel_matrix"), "accel_matrix", name),
            hard_iron=_vector(data.get("hard_iron"), "hard_iron", name),
            soft_iron=_matrix(data.get("soft_iron"), "soft_iron", name),
            declination_deg=data.get("declination_deg"),
            inclination_deg=data.get("inclination_deg"),
            field_ut=data.get("field_ut"),
            gravity_ms2=data.get("gravity_ms2"),
            place=dict(data.get("place") or {}),
            date=data.get("date"),
            quality=dict(data.get("quality") or {}),
            source=data.get("source"),
            created=data.get("created"),
            tool=str(data.get("tool", "")),
        )
        if (calibration.accel_offset is None) != (calibration.accel_matrix is None):
            raise CalibrationError(f"{path}: accel_offset and accel_matrix come together")
        if (calibration.hard_iron is None) != (calibration.soft_iron is None):
            raise CalibrationError(f"{path}: hard_iron and soft_iron come together")
        for key in ("declination_deg", "inclination_deg", "field_ut", "gravity_ms2"):
            value = getattr(calibration, key)
            if value is not None and (isinstance(value, bool) or not isinstance(value, (int, float))
                                      or not _finite(value)):  # fmt: skip
                raise CalibrationError(f"{path}: {key} must be a finite number or null, got {value!r}")
        calibration.check(name)
        return calibration

    def merged(self, newer: Calibration) -> Calibration:
        """This calibration with every part that `newer` has replaced by newer's."""
        out = replace(self, quality={**self.quality, **newer.quality})
        for name in ("gyro_bias", "gyro_matrix", "accel_offset", "accel_matrix", "hard_iron", "soft_iron",
                     "declination_deg", "inclination_deg", "field_ut", "gravity_ms2", "date", "source"):  # fmt: skip
            value = getattr(newer, name)
            if value is not None:
                setattr(out, name, value)
        if newer.place:
            out.place = newer.place
        return out

    # --- applying ------------------------------------------------------------------
    def apply(self, log: Log, name: str = "calibration", *, force: bool = False) -> Log:
        """A copy of the log with every calibrated sensor corrected (by the C core).

        Raises:
            CalibrationError: the numbers cannot be a calibration (`check`), or the log's
                metadata says a sensor this calibration corrects is calibrated already
                (unless `force`): correcting twice gives wrong headings, silently.
        """
        self.check(name)
        done = {part.split("+")[0] for part in str(log.meta.get("calibrated", "")).split(",")} - {"", "none", "nothing"}
        parts = {
            "gyro": self.gyro_bias is not None or self.gyro_matrix is not None,
            "accel": self.accel_offset is not None,
            "mag": self.hard_iron is not None,
        }
        twice = sorted(done & {part for part, present in parts.items() if present})
        if twice and not force:
            by = log.meta.get("calibration")
            raise CalibrationError(
                f"the log is already calibrated ({', '.join(twice)}{f' by {by}' if by else ''}): applying {name} "
                "would correct it twice; use the raw log, or force it (--force) if the metadata is wrong"
            )
        applied = []
        gyr, acc, mag = log.gyr, log.acc, log.mag
        if self.gyro_bias is not None or self.gyro_matrix is not None:
            bias = self.gyro_bias if self.gyro_bias is not None else np.zeros(3)
            gyr = apply_calibration(bias, self.gyro_matrix if self.gyro_matrix is not None else np.eye(3), gyr)
            applied.append("gyro" if self.gyro_matrix is None else "gyro+matrix")
        if self.accel_offset is not None and self.accel_matrix is not None:
            acc = apply_calibration(self.accel_offset, self.accel_matrix, acc)
            applied.append("accel")
        if mag is not None and self.hard_iron is not None and self.soft_iron is not None:
            mag = apply_calibration(self.hard_iron, self.soft_iron, mag)
            applied.append("mag")
        meta = {**log.meta, "calibrated": ",".join(applied) or "nothing", "calibration": name}
        if self.declination_deg is not None and "declination_deg" not in meta:
            meta["declination_deg"] = self.declination_deg
        return replace(log, gyr=gyr, acc=acc, mag=mag, meta=meta)

    # --- for the board ----------------------------------------------------------------
    def flags(self) -> int:
        return (
            (1 if self.gyro_bias is not None else 0)
            | (2 if self.accel_offset is not None else 0)
            | (4 if self.hard_iron is not None else 0)
            | (8 if self.declination_deg is not None else 0)
            | (16 if self.gyro_matrix is not None else 0)
        )

    def _parts(self) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        zero, eye = np.zeros(3), np.eye(3)
        return (
            self.gyro_bias if self.gyro_bias is not None else zero,
            self.gyro_matrix if self.gyro_matrix is not None else eye,
            self.accel_offset if self.accel_offset is not None else zero,
            self.accel_matrix if self.accel_matrix is not None else eye,
            self.hard_iron if self.hard_iron is not None else zero,
            self.soft_iron if self.soft_iron is not None else eye,
        )

    def upload_line(self) -> str:
        """The one-line form of the firmware's calibration upload command."""
        gyro, gyro_matrix, offset, matrix, hard, soft = self._parts()
        symmetric = [soft[i, j] for i, j in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))]
        values = [
            *gyro,
            *gyro_matrix.ravel(),
            *offset,
            *matrix.ravel(),
            *hard,
            *symmetric,
            self.declination_deg or 0.0,
            self.field_ut or 0.0,
        ]
        body = f"LBCAL,{VERSION}," + str(self.flags()) + "," + ",".join(f"{v:.7g}" for v in values)
        return f"${body}*{checksum(body):02X}"

    def fingerprint(self) -> int:
        """The fingerprint a board reports once it holds this calibration (its OK after an
        upload, its CAL line's crc): the C store's CRC of the float32 set the firmware's
        parser reads from upload_line(), so equal means equal bit for bit.

        Raises:
            CalibrationError: the board would refuse the line.
        """
        try:
            return int(_core.calibration_fingerprint(self.upload_line()))
        except ValueError as error:
            raise CalibrationError(str(error)) from error

    @classmethod
    def from_upload_line(cls, line: str) -> Calibration:
        """The calibration a ``$LBCAL`` line holds, read by the firmware's own parser.

        Parts whose flag is not set are None (their numbers are the neutral 0 and
        identity); a field of 0 is None. Every number is the float32 the board keeps.

        Raises:
            CalibrationError: the board would refuse the line; the message names the
                field and the reason (checksum, a number, a range, a matrix, ...).
        """
        try:
            data = _core.parse_calibration_line(line)
        except ValueError as error:
            raise CalibrationError(str(error)) from error
        flags = data["flags"]
        assert isinstance(flags, int)

        def part(name: str, flag: int) -> FloatArray | None:
            return np.array(data[name], dtype=float) if flags & flag else None

        def number(name: str) -> float:
            value = data[name]
            assert isinstance(value, float)
            return value

        field_ut = number("field_ut")
        return cls(
            gyro_bias=part("gyro_bias", 1),
            gyro_matrix=part("gyro_matrix", 16),
            accel_offset=part("accel_offset", 2),
            accel_matrix=part("accel_matrix", 2),
            hard_iron=part("hard_iron", 4),
            soft_iron=part("soft_iron", 4),
            declination_deg=number("declination_deg") if flags & 8 else None,
            field_ut=field_ut if field_ut != 0.0 else None,
            source="$LBCAL line",
        )

    def c_header(self) -> str:
        """A C header with the constants, for users who want them in their own sketch."""
        gyro, gyro_matrix, offset, matrix, hard, soft = self._parts()

        def vector(v: FloatArray) -> str:
            return "{" + ", ".join(c_float(x) for x in v) + "}"

        def rows(m: FloatArray) -> str:
            return "{{" + ", ".join(vector(row) for row in m) + "}}"

        lines = [
            "/* Laban calibration, written by " + self.tool + (f" from {self.source}" if self.source else "") + ".",
            " * Body frame: gyro rad/s, accel m/s², magnetometer µT; out = matrix (in - offset).",
            " * Regenerate with `laban calibrate`; do not edit by hand. */",
            "#ifndef LABAN_CALIBRATION_CONSTANTS_H",
            "#define LABAN_CALIBRATION_CONSTANTS_H",
            "",
            '#include "LabanCalibration.h"',
            "",
            f"static const LabanSensorCalibration labanGyroCalibration = {{{vector(gyro)}, {rows(gyro_matrix)}}};",
            f"static const LabanSensorCalibration labanAccelCalibration = {{{vector(offset)}, {rows(matrix)}}};",
            f"static const LabanSensorCalibration labanMagCalibration = {{{vector(hard)}, {rows(soft)}}};",
            f"#define LABAN_DECLINATION_DEG ({c_float(self.declination_deg or 0.0)})",
            f"#define LABAN_FIELD_UT ({c_float(self.field_ut or 0.0)})",
            "",
            "#endif",
            "",
        ]
        return "\n".join(lines)


def calibration_files(output: str | Path) -> tuple[Path, Path, Path]:
    """CAL.json and, beside it, CAL.h (constants for a sketch) and CAL.txt (the upload line)."""
    output = Path(output)
    stem = output.name.removesuffix(".json")
    return output, output.with_name(stem + ".h"), output.with_name(stem + ".txt")


def save_calibration(calibration: Calibration, output: str | Path) -> tuple[Calibration, list[Path], bool]:
    """Writes CAL.json (merged into the file if it exists: the parts calibrated now
    replace the old ones), CAL.h and CAL.txt, as `laban calibrate` writes them, each
    atomically, after checking the result by the board's own rules (nothing written
    when it would refuse it). Returns the calibration written, the three paths, and
    whether an existing file was merged.

    Raises:
        CalibrationError: the board would refuse the calibration (nothing written).
    """
    from ..outputs import write_text

    output, header, line = calibration_files(output)
    merged = output.is_file()
    if merged:
        calibration = Calibration.read(output).merged(calibration)
    calibration.check(f"{output}: not written")  # the board's own rules, before anything is written
    calibration.write(output)
    write_text(header, calibration.c_header())
    write_text(line, calibration.upload_line() + "\n")
    return calibration, [output, header, line], merged


def c_float(value: float) -> str:
    """A float literal C accepts: 9 significant digits, a decimal point, suffix f."""
    text = f"{float(value):.9g}"
    if not any(c in text for c in ".e"):
        text += ".0"
    return text + "f"


def checksum(body: str) -> int:
    """XOR of the characters of an NMEA-style line body (between $ and *)."""
    value = 0
    for character in body.encode("ascii"):
        value ^= character
    return value


def _json_default(value: object) -> object:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"cannot write {type(value).__name__} to JSON")
