"""One Android recording of the benchmark (a trial or a calibration recording) on one
time base.

Files (whitespace-separated, time stamp in s on the phone's clock first):

- ``gyroscope.txt``: t, x y z rad/s uncalibrated (Android's GYROSCOPE_UNCALIBRATED),
  then the phone's own bias estimate x y z rad/s;
- ``accelerometer.txt``: t, x y z m/s² (specific force, +g up at rest), raw;
- ``magnetometer.txt``: t, x y z µT uncalibrated, then the phone's own hard-iron
  estimate x y z µT;
- ``record.properties``: [Device] Manufacturer, Model, OSVersion; [Time] StartTime
  (Unix seconds).

The phone's calibrated files (``gyroscope-calibrated.txt``,
``magnetometer-calibrated.txt``) hold the uncalibrated readings minus the phone's
estimate, sample for sample: the estimate columns give the same values on the
uncalibrated files' own time stamps, so they are what "the phone's calibration"
means here.

Time base: the gyroscope's own samples. The estimators integrate the gyroscope, so
its readings are kept exactly as measured, each row with its real, irregular time
(the estimators take one dt per sample). The accelerometer, which shares the
gyroscope's clock and rate on this phone, is interpolated linearly onto those times
(rows outside its span are dropped); each magnetometer sample (about 50 Hz) goes on
the first row at or after its time stamp, and rows without a new sample have none
(NaN), as in every Laban log.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ..logfile import Log, LogError, LogWarning
from .textfiles import SensorFile, read_properties, read_sensor_file

FloatArray = NDArray[np.float64]

GYROSCOPE = "gyroscope.txt"
ACCELEROMETER = "accelerometer.txt"
MAGNETOMETER = "magnetometer.txt"
PROPERTIES = "record.properties"
_LAYOUTS = {
    GYROSCOPE: (7, "t s, x y z rad/s uncalibrated, the phone's bias estimate x y z rad/s"),
    ACCELEROMETER: (4, "t s, x y z m/s²"),
    MAGNETOMETER: (7, "t s, x y z µT uncalibrated, the phone's hard-iron estimate x y z µT"),
}
#: A step between gyroscope samples longer than this many median periods is reported as a gap.
GAP_PERIODS = 5.0
#: Accelerometer readings within this much of the largest magnitude in the file (m/s²) sit at the
#: range's limit when at least SATURATED_MINIMUM of them do and the limit is beyond 1.5 g.
SATURATION_MARGIN = 0.1
SATURATED_MINIMUM = 10


class UnsupportedTrialError(LogError):
    """A folder of the benchmark that this importer does not read (an iOS trial)."""


def refuse_ios(folder: Path) -> None:
    """Raises UnsupportedTrialError when `folder` is one of the benchmark's iOS recordings."""
    reasons = []
    if (folder / "description.txt").is_file() and not (folder / PROPERTIES).is_file():
        reasons.append("it has description.txt, the iOS recorder's file, and no record.properties")
    if "iphone" in folder.name.lower():
        reasons.append(f"its name {folder.name!r} names an iPhone")
    if folder.parent.name.lower() == "ios":
        reasons.append("it lies in the benchmark's ios/ folder")
    if reasons:
        raise UnsupportedTrialError(
            f"{folder}: an iOS recording of the benchmark ({'; '.join(reasons)}): `laban import tyrex` reads "
            "the Android trials only (iOS stores the accelerometer in g with the opposite sign and its time "
            "from boot in description.txt, a layout this importer was not checked against)"
        )


@dataclass(frozen=True)
class Gaps:
    """Steps between gyroscope samples longer than GAP_PERIODS median periods."""

    count: int
    longest_s: float
    longest_at_s: float  #: phone time of the sample after the longest gap
    total_s: float

    def text(self) -> str:
        if not self.count:
            return "none"
        plural = "s" if self.count > 1 else ""
        return (
            f"{self.count} gap{plural} longer than {GAP_PERIODS:g} periods, {self.total_s:.2f} s in all "
            f"(longest {self.longest_s:.2f} s, before t = {self.longest_at_s:.2f} s)"
        )


@dataclass(frozen=True, eq=False)
class PhoneRecording:
    """An Android recording on the gyroscope's time base (see the module docstring)."""

    folder: Path
    t: FloatArray  #: (N,) s, phone clock: the gyroscope's time stamps
    gyroscope: FloatArray  #: (N, 3) rad/s, uncalibrated
    gyroscope_phone_bias: FloatArray  #: (N, 3) rad/s, the phone's own bias estimate
    accelerometer: FloatArray  #: (N, 3) m/s², interpolated onto t
    magnetometer_t: FloatArray  #: (M,) s, phone clock
    magnetometer: FloatArray  #: (M, 3) µT, uncalibrated
    magnetometer_phone_hard_iron: FloatArray  #: (M, 3) µT, the phone's own estimate
    properties: dict[str, str]  #: record.properties as "Section.Key" → value
    dropped: dict[str, int]  #: file name → samples dropped (time stamp repeated or backwards)
    rows_outside_accelerometer: int  #: gyroscope samples dropped outside the accelerometer's span
    gaps: Gaps
    accelerometer_limit: float | None  #: m/s², the range's limit where readings saturate (None: none do)
    accelerometer_saturated: int  #: rows with an axis at that limit
    files: list[Path] = field(default_factory=list)  #: every file read

    @property
    def samples(self) -> int:
        return len(self.t)

    @property
    def rate_hz(self) -> float:
        """The median rate of the rows."""
        return float(1.0 / np.median(np.diff(self.t)))

    @property
    def magnetometer_rate_hz(self) -> float:
        return float(1.0 / np.median(np.diff(self.magnetometer_t)))

    @property
    def device(self) -> str:
        """e.g. "LGE Nexus 5, Android API 23"."""
        maker = self.properties.get("Device.Manufacturer", "")
        model = self.properties.get("Device.Model", "unknown phone")
        api = self.properties.get("Device.OSVersion")
        return f"{maker} {model}".strip() + (f", Android API {api}" if api else "")

    @property
    def start_unix_s(self) -> float | None:
        """record.properties' StartTime (Unix seconds), if readable."""
        try:
            return float(self.properties["Time.StartTime"])
        except (KeyError, ValueError):
            return None


@dataclass(frozen=True)
class Placement:
    """Magnetometer samples put on rows."""

    rows: FloatArray  #: (N, 3), NaN on rows without a new sample
    placed: int  #: samples that landed on a row (and were not superseded)
    superseded: int  #: samples overwritten by a later one before the same row
    outside: int  #: samples before the first or after the last row

    def text(self, total: int) -> str:
        return f"{self.placed} of {total} on rows ({self.superseded} superseded, {self.outside} outside the rows)"


def place_on_rows(t_rows: FloatArray, t_samples: FloatArray, values: FloatArray) -> Placement:
    """Puts each sample on the first row at or after its time stamp; when several land
    on one row the latest wins (as a register would hold it)."""
    rows = np.full((len(t_rows), values.shape[1]), np.nan)
    index = np.searchsorted(t_rows, t_samples, side="left")
    inside = (index < len(t_rows)) & (t_samples >= t_rows[0] - (t_rows[1] - t_rows[0] if len(t_rows) > 1 else 0.0))
    chosen = np.flatnonzero(inside)
    rows[index[chosen]] = values[chosen]  # later samples overwrite earlier ones on the same row
    placed = len(np.unique(index[chosen]))
    return Placement(rows, placed, len(chosen) - placed, int(np.count_nonzero(~inside)))


def _gaps(t: FloatArray) -> Gaps:
    steps = np.diff(t)
    if not steps.size:
        return Gaps(0, 0.0, 0.0, 0.0)
    long = steps > GAP_PERIODS * np.median(steps)
    if not long.any():
        return Gaps(0, 0.0, 0.0, 0.0)
    worst = int(np.argmax(np.where(long, steps, 0.0)))
    return Gaps(int(long.sum()), float(steps[worst]), float(t[worst + 1]), float(steps[long].sum()))


def _saturation(values: FloatArray) -> tuple[float | None, FloatArray]:
    """The accelerometer's range limit, if readings pile up at it, and the mask of those."""
    magnitude = np.abs(values)
    limit = float(magnitude.max())
    at_limit = magnitude >= limit - SATURATION_MARGIN
    if limit < 1.5 * 9.80665 or np.count_nonzero(at_limit) < SATURATED_MINIMUM:
        return None, np.zeros(len(values), dtype=bool)
    return limit, np.any(at_limit, axis=1)


def read_phone(folder: Path) -> PhoneRecording:
    """Reads an Android recording folder of the benchmark onto the gyroscope's time base.

    Raises:
        UnsupportedTrialError: an iOS recording.
        LogError: a missing folder or file, a damaged line (file and line named).
    """
    if not folder.is_dir():
        raise LogError(f"{folder}: not a folder (expected a trial folder such as android/Guillaume_Nexus5_NoDist_AR)")
    refuse_ios(folder)
    properties = read_properties(folder / PROPERTIES)
    read: dict[str, SensorFile] = {}
    for name, (columns, layout) in _LAYOUTS.items():
        read[name] = read_sensor_file(folder / name, columns, layout)
    gyro, accel, mag = read[GYROSCOPE], read[ACCELEROMETER], read[MAGNETOMETER]
    for table in read.values():
        if len(table) < 2:
            raise LogError(f"{table.path}: {len(table)} sample; a recording needs at least two")
    inside = (gyro.t >= accel.t[0]) & (gyro.t <= accel.t[-1])
    if inside.sum() < 2:
        raise LogError(
            f"{folder}: the gyroscope ({gyro.t[0]:.3f}-{gyro.t[-1]:.3f} s) and accelerometer "
            f"({accel.t[0]:.3f}-{accel.t[-1]:.3f} s) do not overlap in time"
        )
    t = gyro.t[inside]
    acc = np.column_stack([np.interp(t, accel.t, accel.values[:, k]) for k in range(3)])
    limit, saturated = _saturation(accel.values)
    if limit is not None:
        saturated_rows = np.interp(t, accel.t, saturated.astype(float)) > 0
        warnings.warn(
            f"{folder / ACCELEROMETER}: {int(saturated.sum())} samples at the range's limit (±{limit:.2f} m/s²): "
            "the accelerometer saturated there; they are kept as measured",
            LogWarning,
            stacklevel=2,
        )
    else:
        saturated_rows = np.zeros(len(t), dtype=bool)
    gaps = _gaps(t)
    if gaps.count:
        warnings.warn(
            f"{folder / GYROSCOPE}: {gaps.text()}: the row after each has that long a dt",
            LogWarning,
            stacklevel=2,
        )
    return PhoneRecording(
        folder=folder,
        t=t,
        gyroscope=gyro.values[inside, 0:3],
        gyroscope_phone_bias=gyro.values[inside, 3:6],
        accelerometer=acc,
        magnetometer_t=mag.t,
        magnetometer=mag.values[:, 0:3],
        magnetometer_phone_hard_iron=mag.values[:, 3:6],
        properties=properties,
        dropped={name: table.dropped for name, table in read.items()},
        rows_outside_accelerometer=int(np.count_nonzero(~inside)),
        gaps=gaps,
        accelerometer_limit=limit,
        accelerometer_saturated=int(np.count_nonzero(saturated_rows)),
        files=[folder / PROPERTIES, *(folder / name for name in _LAYOUTS)],
    )


def recording_log(recording: PhoneRecording, gyroscope: FloatArray, magnetometer: FloatArray) -> Log:
    """The recording as a Laban log (gyroscope and magnetometer as given, e.g. calibrated;
    the accelerometer raw), for Laban's calibration code and the importer."""
    placement = place_on_rows(recording.t, recording.magnetometer_t, magnetometer)
    return Log(
        t=recording.t,
        acc=recording.accelerometer,
        gyr=gyroscope,
        mag=placement.rows,
        meta={"rate_hz": round(recording.rate_hz, 3), "source": str(recording.folder.name)},
    )
