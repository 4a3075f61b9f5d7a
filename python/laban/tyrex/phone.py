"""One phone recording of the benchmark (a trial or a calibration recording),
Android or iOS, on one time base, in Laban's units and signs.

Android (the authors' loadAndroidDataset.m; the recorder SensLogs for Android):

- ``gyroscope.txt``: t, x y z rad/s uncalibrated (Android's GYROSCOPE_UNCALIBRATED),
  then the phone's own bias estimate x y z rad/s;
- ``accelerometer.txt``: t, x y z m/s² (specific force, +g up at rest), raw;
- ``magnetometer.txt``: t, x y z µT uncalibrated, then the phone's own hard-iron
  estimate x y z µT;
- ``record.properties``: [Device] Manufacturer, Model, OSVersion; [Time] StartTime
  (Unix seconds). The time stamps are s from the recording's start.

The phone's calibrated files (``gyroscope-calibrated.txt``,
``magnetometer-calibrated.txt``) hold the uncalibrated readings minus the phone's
estimate, sample for sample: the estimate columns give the same values on the
uncalibrated files' own time stamps, so they are what "the phone's calibration"
means here.

iOS (the authors' loadiOSDataset.m, written for the recorders gtr4sl and SensLogs):

- ``gyroscope.txt``: t, x y z rad/s (CMGyroData: raw, the bias not removed); iOS
  records no bias estimate;
- ``accelerometer.txt``: t, x y z in g, with Apple's sign (CMAccelerometerData reads
  -1 g on z lying face up: the negative of the specific force); the reader takes
  -9.80665 × the file's values (STANDARD_GRAVITY), as loadiOSDataset.m does, so that
  the accelerometer reads +g upward at rest as on Android;
- ``magnetometer.txt``: t, x y z µT (CMMagnetometerData: raw, hard iron included);
- ``magnetometer-calibrated.txt`` (optional): t, x y z µT calibrated by iOS
  (CMDeviceMotion's field, on the device-motion time stamps), then its calibration
  accuracy (0 low, 1 medium, 2 high; -1, uncalibrated, is dropped): the phone's own
  calibration of the magnetometer;
- ``description.txt``: [Time] BootTime, s: the time stamps are s since the phone's
  boot and BootTime the same clock's reading when the recording started;
  loadiOSDataset.m subtracts it from every time stamp (offsetTimeAllData(-bootTime)),
  and so does this reader: t is then s from the recording's start, as on Android,
  and timeAlignment.txt applies to it the same way.

``attitude.txt`` (iOS) and ``rotation-vector.txt`` (Android), the phone's own
orientation, are not read. The three sensors share the phone's axes on both
platforms (x right, y up the screen, z out of it), so no axis is permuted: the
importer checks on every trial that the accelerometer reads +g upward in the frame
the gyroscope and the magnetometer share (laban.tyrex.checks).

Time base: the gyroscope's own samples. The estimators integrate the gyroscope, so
its readings are kept exactly as measured, each row with its real, irregular time
(the estimators take one dt per sample). The accelerometer, which shares the
gyroscope's clock, is interpolated linearly onto those times (rows outside its span
are dropped); each magnetometer sample goes on the first row at or after its time
stamp, and rows without a new sample have none (NaN), as in every Laban log.
"""

from __future__ import annotations

import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ..logfile import Log, LogError, LogWarning
from .textfiles import SensorFile, find_property, read_properties, read_sensor_file

FloatArray = NDArray[np.float64]

ANDROID = "android"
IOS = "ios"
PLATFORMS = (ANDROID, IOS)

GYROSCOPE = "gyroscope.txt"
ACCELEROMETER = "accelerometer.txt"
MAGNETOMETER = "magnetometer.txt"
MAGNETOMETER_CALIBRATED = "magnetometer-calibrated.txt"
PROPERTIES = "record.properties"  #: Android
DESCRIPTION = "description.txt"  #: iOS
PROPERTIES_WHAT = "the Android recorder's device and start-time file"
DESCRIPTION_WHAT = "the iOS recorder's file, [Time] BootTime = s since boot at the recording's start"
#: Standard gravity, m/s² per g: loadiOSDataset.m's Constants.STANDARD_GRAVITY.
STANDARD_GRAVITY = 9.80665
_LAYOUTS = {
    ANDROID: {
        GYROSCOPE: (7, "t s, x y z rad/s uncalibrated, the phone's bias estimate x y z rad/s"),
        ACCELEROMETER: (4, "t s, x y z m/s²"),
        MAGNETOMETER: (7, "t s, x y z µT uncalibrated, the phone's hard-iron estimate x y z µT"),
    },
    IOS: {
        GYROSCOPE: (4, "t s since boot, x y z rad/s uncalibrated (iOS's CMGyroData)"),
        ACCELEROMETER: (4, "t s since boot, x y z g with Apple's sign, -1 g on z face up (iOS's CMAccelerometerData)"),
        MAGNETOMETER: (4, "t s since boot, x y z µT uncalibrated (iOS's CMMagnetometerData)"),
    },
}
_IOS_CALIBRATED_LAYOUT = (5, "t s since boot, x y z µT calibrated by iOS, calibration accuracy -1 0 1 2")
#: iOS's CMMagneticFieldCalibrationAccuracy: uncalibrated, low, medium, high.
_IOS_ACCURACIES = (-1, 0, 1, 2)
#: A step between gyroscope samples longer than this many median periods is reported as a gap.
GAP_PERIODS = 5.0
#: Accelerometer readings within this much of the largest magnitude in the file (m/s²) sit at the
#: range's limit when at least SATURATED_MINIMUM of them do and the limit is beyond 1.5 g.
SATURATION_MARGIN = 0.1
SATURATED_MINIMUM = 10
_IPHONE = re.compile(r"iphone", re.IGNORECASE)
_ANDROID_PHONE = re.compile(r"nexus", re.IGNORECASE)


def _named_platform(folder: Path) -> str | None:
    """The platform the folder's name or place says, if it says one."""
    if _IPHONE.search(folder.name) or folder.parent.name.lower() == IOS:
        return IOS
    if _ANDROID_PHONE.search(folder.name) or folder.parent.name.lower() == ANDROID:
        return ANDROID
    return None


def recording_platform(folder: Path) -> str:
    """ANDROID or IOS, from the recorder's own file (record.properties or description.txt).

    Raises:
        LogError: both files, or a folder whose name or place (ios/, an iPhone's name)
            says the other platform; with neither file, the one its name expects is
            reported missing.
    """
    android = (folder / PROPERTIES).is_file()
    ios = (folder / DESCRIPTION).is_file()
    named = _named_platform(folder)
    if android and ios:
        raise LogError(
            f"{folder}: both {PROPERTIES} (the Android recorder's) and {DESCRIPTION} (the iOS recorder's): "
            "not one recording of the benchmark; delete the one that does not belong"
        )
    if not android and not ios:
        if named == IOS:
            raise LogError(f"{folder / DESCRIPTION}: no such file ({DESCRIPTION_WHAT})")
        raise LogError(f"{folder / PROPERTIES}: no such file ({PROPERTIES_WHAT}; an iOS recording has {DESCRIPTION})")
    platform = IOS if ios else ANDROID
    if named is not None and named != platform:
        found = DESCRIPTION if ios else PROPERTIES
        raise LogError(
            f"{folder}: its name or folder says an {'iOS' if named == IOS else 'Android'} recording, but it holds "
            f"{found}, the {'iOS' if ios else 'Android'} recorder's file: the files of one platform were put under "
            "the other's name"
        )
    return platform


def _boot_time(properties: dict[str, str], path: Path) -> float:
    value = find_property(properties, "Time.BootTime")
    if value is None:
        raise LogError(f"{path}: no BootTime in a [Time] section ({DESCRIPTION_WHAT})")
    try:
        boot = float(value)
    except ValueError:
        raise LogError(f"{path}: BootTime {value!r} is not a number of seconds ({DESCRIPTION_WHAT})") from None
    if not np.isfinite(boot):
        raise LogError(f"{path}: BootTime {value!r} is not a finite number of seconds")
    return boot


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
    """A phone recording on the gyroscope's time base (see the module docstring)."""

    folder: Path
    platform: str  #: ANDROID or IOS
    t: FloatArray  #: (N,) s from the recording's start, phone clock: the gyroscope's time stamps
    gyroscope: FloatArray  #: (N, 3) rad/s, uncalibrated
    gyroscope_phone_bias: FloatArray | None  #: (N, 3) rad/s, the phone's own bias estimate (Android; None on iOS)
    accelerometer: FloatArray  #: (N, 3) m/s², specific force (+g up at rest), interpolated onto t
    magnetometer_t: FloatArray  #: (M,) s, phone clock
    magnetometer: FloatArray  #: (M, 3) µT, uncalibrated
    phone_magnetometer_t: FloatArray | None  #: (K,) s: the phone's own calibrated field's times
    phone_magnetometer: FloatArray | None  #: (K, 3) µT: Android raw - its hard-iron estimate; iOS its calibrated file
    properties: dict[str, str]  #: record.properties or description.txt as "Section.Key" → value
    dropped: dict[str, int]  #: file name → samples dropped (time stamp repeated or backwards)
    rows_outside_accelerometer: int  #: gyroscope samples dropped outside the accelerometer's span
    gaps: Gaps
    accelerometer_limit: float | None  #: m/s², the range's limit where readings saturate (None: none do)
    accelerometer_saturated: int  #: rows with an axis at that limit
    boot_time_s: float | None = None  #: iOS: description.txt's BootTime, subtracted from every time stamp
    phone_magnetometer_note: str = ""  #: where the phone's calibrated field comes from, or why there is none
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
    def model(self) -> str:
        """The phone's model as the benchmark's folder names spell it ("Nexus5", "iPhone4S"), if known."""
        if self.platform == ANDROID:
            return self.properties.get("Device.Model", "").replace(" ", "")
        match = re.search(r"iPhone\w*?(?=_|$)", self.folder.name, re.IGNORECASE)
        return match[0] if match else ""

    @property
    def device(self) -> str:
        """e.g. "LGE Nexus 5, Android API 23" or "Apple iPhone5 (from the folder's name), iOS"."""
        if self.platform == IOS:
            return f"Apple {self.model or 'iPhone'} (from the folder's name), iOS"
        maker = self.properties.get("Device.Manufacturer", "")
        model = self.properties.get("Device.Model", "unknown phone")
        api = self.properties.get("Device.OSVersion")
        return f"{maker} {model}".strip() + (f", Android API {api}" if api else "")

    @property
    def start_unix_s(self) -> float | None:
        """record.properties' StartTime (Unix seconds), if readable (iOS records no date)."""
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


def _ios_phone_magnetometer(folder: Path, boot: float) -> tuple[SensorFile | None, FloatArray | None, str]:
    """iOS's calibrated field (magnetometer-calibrated.txt), its times from the
    recording's start, and a note; (None, None, why) when the file is absent or empty."""
    path = folder / MAGNETOMETER_CALIBRATED
    if not path.is_file():
        return None, None, f"none: no {MAGNETOMETER_CALIBRATED}"
    if not path.read_bytes().strip():
        return None, None, f"none: {MAGNETOMETER_CALIBRATED} is empty (iOS never calibrated its magnetometer)"
    columns, layout = _IOS_CALIBRATED_LAYOUT
    table = read_sensor_file(path, columns, layout)
    accuracy = table.values[:, 3]
    known = np.isin(accuracy, _IOS_ACCURACIES)
    if not known.all():
        row = int(np.flatnonzero(~known)[0])
        raise LogError(
            f"{path}: the calibration accuracy {accuracy[row]:g} at t = {table.t[row]:.4f} s is not one of "
            f"{', '.join(map(str, _IOS_ACCURACIES))} ({layout})"
        )
    calibrated = accuracy >= 0
    note = f"{MAGNETOMETER_CALIBRATED} (iOS's calibrated field)"
    uncalibrated = int(np.count_nonzero(~calibrated))
    if uncalibrated:
        note += f", {uncalibrated} uncalibrated sample{'s' if uncalibrated > 1 else ''} (accuracy -1) left out"
    if calibrated.sum() < 2:
        return None, None, f"none: {MAGNETOMETER_CALIBRATED} has fewer than two calibrated samples"
    kept = SensorFile(path, table.t[calibrated] - boot, table.values[calibrated, 0:3], table.dropped)
    return kept, kept.t, note


def read_phone(folder: Path) -> PhoneRecording:
    """Reads an Android or iOS recording folder of the benchmark onto the gyroscope's time base.

    Raises:
        LogError: a missing folder or file, a damaged line (file and line named).
    """
    if not folder.is_dir():
        raise LogError(f"{folder}: not a folder (expected a trial folder such as android/Guillaume_Nexus5_NoDist_AR)")
    platform = recording_platform(folder)
    if platform == ANDROID:
        properties = read_properties(folder / PROPERTIES, PROPERTIES_WHAT)
        boot = None
    else:
        properties = read_properties(folder / DESCRIPTION, DESCRIPTION_WHAT)
        boot = _boot_time(properties, folder / DESCRIPTION)
    read: dict[str, SensorFile] = {}
    for name, (columns, layout) in _LAYOUTS[platform].items():
        read[name] = read_sensor_file(folder / name, columns, layout)
    for table in read.values():
        if len(table) < 2:
            raise LogError(f"{table.path}: {len(table)} sample; a recording needs at least two")
    zero = boot or 0.0
    gyro, accel, mag = read[GYROSCOPE], read[ACCELEROMETER], read[MAGNETOMETER]
    gyro_t, accel_t, mag_t = gyro.t - zero, accel.t - zero, mag.t - zero
    # iOS: g with Apple's sign (the negative of the specific force) → m/s², specific force.
    accel_values = accel.values if platform == ANDROID else -STANDARD_GRAVITY * accel.values
    inside = (gyro_t >= accel_t[0]) & (gyro_t <= accel_t[-1])
    if inside.sum() < 2:
        raise LogError(
            f"{folder}: the gyroscope ({gyro_t[0]:.3f}-{gyro_t[-1]:.3f} s) and accelerometer "
            f"({accel_t[0]:.3f}-{accel_t[-1]:.3f} s) do not overlap in time"
        )
    t = gyro_t[inside]
    acc = np.column_stack([np.interp(t, accel_t, accel_values[:, k]) for k in range(3)])
    limit, saturated = _saturation(accel_values)
    if limit is not None:
        saturated_rows = np.interp(t, accel_t, saturated.astype(float)) > 0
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
    files = [folder / (PROPERTIES if platform == ANDROID else DESCRIPTION), *(folder / name for name in read)]
    if platform == ANDROID:
        gyro_bias: FloatArray | None = gyro.values[inside, 3:6]
        phone_t: FloatArray | None = mag_t
        phone_field: FloatArray | None = mag.values[:, 0:3] - mag.values[:, 3:6]
        note = "the hard-iron estimate columns of magnetometer.txt (what magnetometer-calibrated.txt holds)"
    else:
        gyro_bias = None
        calibrated, phone_t, note = _ios_phone_magnetometer(folder, zero)
        phone_field = calibrated.values if calibrated is not None else None
        if calibrated is not None:
            read[MAGNETOMETER_CALIBRATED] = calibrated
            files.append(folder / MAGNETOMETER_CALIBRATED)
    return PhoneRecording(
        folder=folder,
        platform=platform,
        t=t,
        gyroscope=gyro.values[inside, 0:3],
        gyroscope_phone_bias=gyro_bias,
        accelerometer=acc,
        magnetometer_t=mag_t,
        magnetometer=mag.values[:, 0:3],
        phone_magnetometer_t=phone_t,
        phone_magnetometer=phone_field,
        properties=properties,
        dropped={name: table.dropped for name, table in read.items()},
        rows_outside_accelerometer=int(np.count_nonzero(~inside)),
        gaps=gaps,
        accelerometer_limit=limit,
        accelerometer_saturated=int(np.count_nonzero(saturated_rows)),
        boot_time_s=boot,
        phone_magnetometer_note=note,
        files=files,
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
