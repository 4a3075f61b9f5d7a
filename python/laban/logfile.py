"""Laban's log file: one reader and one writer for every tool.

A log is CSV text: ``#`` metadata lines, one header row, then one row per sample.

    # laban log
    # format: 1
    # rate_hz: 200
    # units: t=s ax,ay,az=m/s2 gx,gy,gz=rad/s mx,my,mz=uT true_q*,q*=1 roll,pitch,heading=deg
    # latitude_deg: 21.0285
    # ...
    t,ax,ay,az,gx,gy,gz,mx,my,mz,true_qw,true_qx,true_qy,true_qz
    0.0,0.012,-0.03,9.79,...

Columns (MISSION.md): ``t`` (s), ``ax ay az`` (m/s²), ``gx gy gz`` (rad/s),
``mx my mz`` (µT, body frame; empty on rows without a new magnetometer sample),
optional truth ``true_qw true_qx true_qy true_qz`` (body → NWU), optional estimates
``qw qx qy qz`` and ``roll pitch heading`` (degrees), and any extra numeric columns
(``temp`` in °C, ``movement``). Reading checks everything and names file, line and
column of the first problem; a truncated last line is reported and dropped, and
every complete row before it is kept.

Values: every cell is a finite number or empty (empty only where a column may lack a
value: magnetometer, truth, estimates, extra columns). ``nan``, ``inf`` and a sensor
value beyond `SAMPLE_LIMITS` (twice the widest full scale of the chips Laban reads: no
sensor measured it) are refused, by file, line and column, in every command. The
writer checks the same rules first, so no tool writes a log the reader refuses.
"""

from __future__ import annotations

import io
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import NDArray

FORMAT_VERSION = 1
MAGIC = "laban log"

TIME = "t"
ACCEL = ("ax", "ay", "az")
GYRO = ("gx", "gy", "gz")
MAG = ("mx", "my", "mz")
TRUTH = ("true_qw", "true_qx", "true_qy", "true_qz")
QUATERNION = ("qw", "qx", "qy", "qz")
EULER = ("roll", "pitch", "heading")

#: The unit of every known column, as written in the ``# units:`` line.
UNITS: dict[str, str] = {
    TIME: "s",
    **dict.fromkeys(ACCEL, "m/s2"),
    **dict.fromkeys(GYRO, "rad/s"),
    **dict.fromkeys(MAG, "uT"),
    **dict.fromkeys(TRUTH + QUATERNION, "1"),
    **dict.fromkeys(EULER, "deg"),
    "temp": "C",
}
#: Spellings accepted for the same unit.
_UNIT_ALIASES = {
    "m/s²": "m/s2",
    "m/s^2": "m/s2",
    "µt": "ut",
    "μt": "ut",
    "°": "deg",
    "degrees": "deg",
    "°c": "c",
}

FloatArray = NDArray[np.float64]

#: Largest magnitude a sample may have, by column group: twice the widest full scale
#: of the chips Laban reads (MPU6050 ±16 g and ±2000 °/s; phone magnetometers
#: ±4900 µT, the HMC5883L ±810 µT). A value beyond it was not measured by any sensor:
#: a unit mistake or a damaged file.
SAMPLE_LIMITS: dict[tuple[str, ...], tuple[float, str]] = {
    ACCEL: (2 * 16 * 9.80665, "m/s² (32 g)"),
    GYRO: (2 * np.radians(2000.0), "rad/s (4000 °/s)"),
    MAG: (5000.0, "µT"),
}


class LogError(ValueError):
    """A log that cannot be read: the message names file, line, column and the fix."""


class LogWarning(UserWarning):
    """Something in a log was repaired (e.g. a truncated last line dropped)."""


@dataclass(kw_only=True)
class Log:
    """A recording in memory. Arrays have one row per sample. Built by keyword only, the
    sensors in the order every estimator takes them: gyr, acc, mag (a swap of two
    (N, 3) arrays would otherwise pass silently)."""

    t: FloatArray  #: (N,) s, strictly increasing
    gyr: FloatArray  #: (N, 3) rad/s, body frame
    acc: FloatArray  #: (N, 3) m/s², body frame
    mag: FloatArray | None = None  #: (N, 3) µT, body frame; NaN rows: no new sample
    truth: FloatArray | None = None  #: (N, 4) true body → NWU quaternions (w, x, y, z)
    quaternion: FloatArray | None = None  #: (N, 4) estimated body → NWU quaternions
    euler: FloatArray | None = None  #: (N, 3) estimated roll, pitch, heading, degrees
    extra: dict[str, FloatArray] = field(default_factory=dict)  #: other columns, (N,) each
    meta: dict[str, object] = field(default_factory=dict)  #: metadata lines (key: value)
    notes: list[str] = field(default_factory=list)  #: free ``# note:`` lines

    def __post_init__(self) -> None:
        count = len(self.t)
        for name, value, width in (
            ("acc", self.acc, 3),
            ("gyr", self.gyr, 3),
            ("mag", self.mag, 3),
            ("truth", self.truth, 4),
            ("quaternion", self.quaternion, 4),
            ("euler", self.euler, 3),
        ):
            if value is not None and np.shape(value) != (count, width):
                raise ValueError(f"log {name} must have shape ({count}, {width}), got {np.shape(value)}")
        for name, column in self.extra.items():
            if np.shape(column) != (count,):
                raise ValueError(f"log column {name} must have {count} values, got shape {np.shape(column)}")

    def __len__(self) -> int:
        return len(self.t)

    @property
    def rate_hz(self) -> float:
        """The sample rate: the metadata's, else the median spacing of t."""
        value = self.meta.get("rate_hz")
        if isinstance(value, (int, float)) and value > 0:
            return float(value)
        return float(1.0 / np.median(np.diff(self.t))) if len(self.t) > 1 else 0.0

    def columns(self) -> dict[str, NDArray[np.floating]]:
        """Every column by name, in the order they are written."""
        out: dict[str, NDArray[np.floating]] = {TIME: self.t}
        for names, block in (
            (ACCEL, self.acc),
            (GYRO, self.gyr),
            (MAG, self.mag),
            (TRUTH, self.truth),
            (QUATERNION, self.quaternion),
            (EULER, self.euler),
        ):
            if block is not None:
                out.update({name: block[:, i] for i, name in enumerate(names)})
        out.update(self.extra)
        return out


def _format_value(value: object) -> str:
    text = str(value)
    if "\n" in text:
        raise ValueError(f"metadata value {text!r} must be one line")
    return text


def _parse_value(text: str) -> object:
    text = text.strip()
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def _limit(column: str) -> tuple[float, str] | None:
    for group, limit in SAMPLE_LIMITS.items():
        if column in group:
            return limit
    return None


def _first_bad_value(columns: dict[str, NDArray[np.floating]]) -> tuple[int, str] | None:
    """The first row with a value the format refuses, and what is wrong with it.

    t, ax..az and gx..gz must be finite; other columns finite or NaN (no value);
    sensor values within `SAMPLE_LIMITS`."""
    first: tuple[int, str] | None = None
    for column, raw in columns.items():
        values = np.asarray(raw, dtype=np.float64)
        limit = _limit(column)
        bad = np.isinf(values)
        if column in (TIME, *ACCEL, *GYRO):
            bad |= np.isnan(values)
        if limit is not None:
            bad |= np.abs(values) > limit[0]
        if not bad.any():
            continue
        row = int(np.flatnonzero(bad)[0])
        if first is not None and row >= first[0]:
            continue
        value = float(values[row])
        if np.isnan(value):
            reason = f"column {column} is empty or NaN; every row needs t, ax..az and gx..gz"
        elif np.isinf(value):
            reason = f"column {column} is {value}, not a finite number; fix or delete that row"
        else:
            assert limit is not None
            reason = (
                f"column {column} is {value:g}, beyond ±{limit[0]:.4g} {limit[1]} that no sensor measures "
                "(a unit mistake or a damaged row); fix or delete that row"
            )
        first = (row, reason)
    return first


def increasing(t: NDArray[np.float64]) -> NDArray[np.bool_]:
    """The samples to keep of time stamps `t` (s): each later than every one before it
    (a repeated or backward stamp dropped, as the importers do, with a warning)."""
    keep = np.ones(len(t), dtype=bool)
    keep[1:] = t[1:] > np.maximum.accumulate(t)[:-1]
    return keep


def check_log(log: Log, where: str) -> None:
    """Refuses a log with a value the reader would refuse (see the module docstring).

    Args:
        log: the log to check.
        where: what to name in the message (the file it came from or goes to).

    Raises:
        LogError: names the sample (index and time, s), the column and the fix.
    """
    problem = _first_bad_value(log.columns())
    if problem is not None:
        row, reason = problem
        raise LogError(f"{where}: sample {row} (t = {float(log.t[row]):g} s): {reason}")


def write_log(path: str | Path, log: Log) -> None:
    """Writes a log. Sensor and estimate columns are written with float32 precision
    (the C core's), time with float64; empty cells for NaN in optional columns.

    The values are checked first (`check_log`) and the file is written through a
    temporary file (`laban.outputs.atomic_write`): a log the reader would refuse is
    never written, and a failure leaves an existing file as it was."""
    from .outputs import atomic_write

    path = Path(path)
    check_log(log, f"{path}: not written")
    columns = log.columns()
    units = " ".join(f"{name}={UNITS[name]}" for name in columns if name in UNITS)
    lines = [f"# {MAGIC}", f"# format: {FORMAT_VERSION}", f"# units: {units}"]
    for key, value in log.meta.items():
        if key in {"format", "units"}:
            continue
        if not re.fullmatch(r"[A-Za-z0-9_]+", key):
            raise ValueError(f"metadata key {key!r} must be letters, digits and underscores")
        lines.append(f"# {key}: {_format_value(value)}")
    lines += [f"# note: {_format_value(note)}" for note in log.notes]
    frame = pd.DataFrame(
        {
            name: (np.asarray(v, np.float64) if name == TIME else np.asarray(v, np.float32))
            for name, v in columns.items()
        }
    )
    with atomic_write(path) as handle:
        handle.write("\n".join(lines) + "\n")
        frame.to_csv(handle, index=False, na_rep="", lineterminator="\n")


@dataclass
class _Header:
    meta: dict[str, object]
    notes: list[str]
    units: dict[str, str]
    columns: list[str]
    header_line: int  #: 1-based line number of the header row
    body_offset: int  #: byte offset of the first data row


def _normalise_unit(unit: str) -> str:
    lowered = unit.strip().lower()
    return _UNIT_ALIASES.get(lowered, lowered)


def _read_header(name: str, data: bytes) -> _Header:
    meta: dict[str, object] = {}
    notes: list[str] = []
    units: dict[str, str] = {}
    offset = 0
    line_number = 0
    while offset < len(data):
        end = data.find(b"\n", offset)
        end = len(data) if end < 0 else end
        line_number += 1
        line = data[offset:end].decode("utf-8", errors="replace").rstrip("\r")
        next_offset = end + 1
        if line.startswith("#"):
            text = line[1:].strip()
            key, sep, value = text.partition(":")
            if line_number == 1 and text != MAGIC:
                raise LogError(
                    f"{name}:1: not a Laban log (the first line must be '# {MAGIC}'); "
                    "convert other recordings with `laban import`"
                )
            if sep and key.strip() == "note":
                notes.append(value.strip())
            elif sep and key.strip() == "units":
                for term in value.split():
                    names, _, unit = term.partition("=")
                    for column in names.split(","):
                        units[column.strip()] = unit
            elif sep:
                meta[key.strip()] = _parse_value(value)
            offset = next_offset
            continue
        if line_number == 1:
            raise LogError(
                f"{name}:1: not a Laban log (the first line must be '# {MAGIC}'); "
                "convert other recordings with `laban import`"
            )
        columns = [c.strip() for c in line.split(",")]
        version = meta.get("format")
        if version != FORMAT_VERSION:
            raise LogError(
                f"{name}: format {version!r} is not {FORMAT_VERSION}, the format this Laban reads; "
                "update Laban or re-export the log"
            )
        return _Header(meta, notes, units, columns, line_number, next_offset)
    raise LogError(f"{name}: no header row (t,ax,ay,az,...) after the metadata: the file is empty or truncated")


def _check_columns(name: str, header: _Header) -> None:
    columns = header.columns
    seen: set[str] = set()
    for column in columns:
        if not column:
            raise LogError(f"{name}:{header.header_line}: an empty column name in the header row")
        if column in seen:
            raise LogError(f"{name}:{header.header_line}: column {column} appears twice in the header row")
        seen.add(column)
    for required in (TIME, *ACCEL, *GYRO):
        if required not in seen:
            raise LogError(
                f"{name}:{header.header_line}: missing column {required}; a Laban log needs "
                f"{', '.join((TIME, *ACCEL, *GYRO))}"
            )
    for group in (MAG, TRUTH, QUATERNION, EULER):
        present = [c for c in group if c in seen]
        if present and len(present) != len(group):
            missing = [c for c in group if c not in seen]
            raise LogError(
                f"{name}:{header.header_line}: columns {', '.join(present)} come without "
                f"{', '.join(missing)}; write all of {', '.join(group)} or none"
            )
    for column, unit in header.units.items():
        expected = UNITS.get(column)
        if expected is not None and column in seen and _normalise_unit(unit) != _normalise_unit(expected):
            raise LogError(
                f"{name}: column {column} is in {unit!r}; Laban logs use {expected} "
                f"(convert the recording, or import it with `laban import`)"
            )


def _line_starts(body: bytes) -> NDArray[np.int64]:
    raw = np.frombuffer(body, dtype=np.uint8)
    newlines = np.flatnonzero(raw == ord("\n"))
    return np.concatenate([[0], newlines + 1]).astype(np.int64)


def _first_bad_cell(name: str, body: bytes, first_line: int, columns: list[str]) -> str:
    """Slow path, only after a parse error: find the first non-numeric cell."""
    for index, line in enumerate(body.decode("utf-8", errors="replace").split("\n")):
        for column, cell in zip(columns, line.rstrip("\r").split(","), strict=False):
            text = cell.strip()
            if text == "":
                continue
            try:
                value = float(text)
            except ValueError:
                return f"{name}:{first_line + index}: column {column}: {text!r} is not a number; fix or delete that row"
            if not np.isfinite(value):
                return (
                    f"{name}:{first_line + index}: column {column}: {text!r} is not a finite number; leave the "
                    "cell empty where there is no value (magnetometer, truth), else fix or delete that row"
                )
    return f"{name}: a cell could not be read as a number"


def read_input(path: Path, kind: str) -> bytes:
    """The bytes of an input file; refuses a missing file, a folder, a device or a pipe
    (reading /dev/zero would never end) and one that cannot be read, naming it."""
    if not path.exists():
        raise LogError(f"{path}: no such file (expected a {kind})")
    if not path.is_file():
        raise LogError(f"{path}: not a regular file (a folder, a device or a pipe); give a {kind} file")
    try:
        return path.read_bytes()
    except OSError as error:
        raise LogError(f"{path}: cannot be read ({error.strerror}); check its permissions") from error


def read_log(path: str | Path) -> Log:
    """Reads and checks a Laban log (see the module docstring)."""
    path = Path(path)
    name = str(path)
    data = read_input(path, "log")
    header = _read_header(name, data)
    _check_columns(name, header)
    columns = header.columns
    body = data[header.body_offset :]
    first_line = header.header_line + 1

    # A last line without its newline was cut off mid-write: drop it, keep the rest.
    if body and not body.endswith(b"\n"):
        cut = body.rfind(b"\n") + 1
        kept = body[:cut].count(b"\n")
        warnings.warn(
            f"{name}:{first_line + kept}: the last line is truncated (no end of line); it was dropped and "
            f"the {kept} complete rows before it were kept",
            LogWarning,
            stacklevel=2,
        )
        body = body[:cut]
    if not body.strip():
        raise LogError(f"{name}: no data rows after the header")

    # Every row must have as many fields as the header (vectorised count of commas).
    starts = _line_starts(body)
    commas = np.flatnonzero(np.frombuffer(body, dtype=np.uint8) == ord(","))
    per_line = np.diff(np.searchsorted(commas, starts))
    blank = starts[1:] - 1 == starts[:-1]
    wrong = np.flatnonzero((per_line != len(columns) - 1) & ~blank)
    if wrong.size:
        line = int(wrong[0])
        raise LogError(
            f"{name}:{first_line + line}: {per_line[line] + 1} fields where the header has "
            f"{len(columns)}; the row is damaged: fix or delete it"
        )

    try:
        frame = pd.read_csv(
            io.BytesIO(body),
            names=columns,
            header=None,
            dtype=np.float64,
            na_values=[""],
            keep_default_na=False,
            skip_blank_lines=True,
            engine="c",
        )
    except ValueError as error:
        raise LogError(_first_bad_cell(name, body, first_line, columns)) from error

    row_lines = first_line + np.flatnonzero(~blank)
    problem = _first_bad_value({column: frame[column].to_numpy() for column in columns})
    if problem is not None:
        row, reason = problem
        raise LogError(f"{name}:{row_lines[row]}: {reason}")
    t = frame[TIME].to_numpy()
    steps = np.diff(t)
    if steps.size and not np.all(steps > 0):
        row = int(np.flatnonzero(~(steps > 0))[0]) + 1
        raise LogError(
            f"{name}:{row_lines[row]}: column t goes from {t[row - 1]} to {t[row]} s; time must "
            "increase from row to row (samples out of order or duplicated)"
        )

    def block(names: tuple[str, ...]) -> FloatArray | None:
        return frame[list(names)].to_numpy() if names[0] in frame else None

    known = {TIME, *ACCEL, *GYRO, *MAG, *TRUTH, *QUATERNION, *EULER}
    return Log(
        t=t,
        acc=frame[list(ACCEL)].to_numpy(),
        gyr=frame[list(GYRO)].to_numpy(),
        mag=block(MAG),
        truth=block(TRUTH),
        quaternion=block(QUATERNION),
        euler=block(EULER),
        extra={c: frame[c].to_numpy() for c in columns if c not in known},
        meta={k: v for k, v in header.meta.items() if k != "format"},
        notes=header.notes,
    )
