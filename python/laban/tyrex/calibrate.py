"""The calibration a trial is imported with, as the authors' own evaluation does it:
gyroscope bias from the day's still recording ``calib_gyr_<device>_<day>``,
magnetometer hard and soft iron from the day's tumble ``calib_mag_<device>_<day>``,
both fitted by Laban's own calibration code (laban.calibration, what ``laban
calibrate gyro`` and ``laban calibrate mag`` run), the accelerometer raw.

The recordings of a day lie beside the trial (android/ or ios/): the authors'
loadCalibration reads the iPhones' ``calib_gyr_iPhone4S_d2`` ... from ios/ with
loadiOSDataset.m, so they go through the same reader as the trial (laban.tyrex.phone).

When no calibration recording can be used, the phone's own estimates stand in, with
a warning that says so: on Android the bias and hard-iron columns of gyroscope.txt
and magnetometer.txt (which are what the phone's calibrated files hold); on iOS the
field of magnetometer-calibrated.txt and the gyroscope uncorrected (iOS records no
bias estimate: the authors' "osR" choice falls back to the raw gyroscope too).

The magnetometer is fitted to the field of the authors' place and date (Grenoble,
45.187778° N 5.726945° E, 200 m, 2016-05-31, their createContextFromLocationAndDate)
from the World Magnetic Model valid then (WMM2015v2).
"""

from __future__ import annotations

import datetime as dt
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .. import earth
from ..calibration import CalibrationError, Place, calibrate_log
from ..logfile import LogError, LogWarning
from .phone import ANDROID, PROPERTIES, PROPERTIES_WHAT, PhoneRecording, read_phone, recording_log
from .textfiles import read_properties

FloatArray = NDArray[np.float64]

#: The authors' place and date (AttitudeBenchmarks.m's constructor).
LATITUDE_DEG = 45.187778
LONGITUDE_DEG = 5.726945
ALTITUDE_KM = 0.2
DATE = "2016-05-31"
#: The World Magnetic Model valid in 2016 (shipped with pygeomag).
WMM_2016 = "wmm/WMM_2015v2.COF"


def benchmark_place() -> Place:
    """The field strength, inclination and gravity at the authors' place and date."""
    model = earth.magnetic_field(LATITUDE_DEG, LONGITUDE_DEG, ALTITUDE_KM, DATE, coefficients=WMM_2016)
    return Place(
        field_ut=model.total_ut,
        inclination_deg=model.inclination_deg,
        declination_deg=model.declination_deg,
        gravity_ms2=earth.gravity(LATITUDE_DEG, ALTITUDE_KM * 1000.0),
        description=f"{model.model} {model.total_ut:.2f} µT at Grenoble ({LATITUDE_DEG}°, {LONGITUDE_DEG}°), {DATE}",
        place={"latitude_deg": LATITUDE_DEG, "longitude_deg": LONGITUDE_DEG, "altitude_km": ALTITUDE_KM},
        date=model.date,
    )


def _vector(values: FloatArray, digits: int) -> str:
    return "[" + ", ".join(f"{v:.{digits}f}" for v in values) + "]"


@dataclass(frozen=True, eq=False)
class SensorCalibration:
    """What a trial's gyroscope and magnetometer are corrected with."""

    kind: str  #: "own" (the day's recordings, Laban's fit) or "phone" (the phone's own estimates)
    description: str  #: one line, e.g. "own: day d2, calib_gyr_Nexus5_d2 and calib_mag_Nexus5_d2"
    day: str | None = None  #: e.g. "d2"
    gyroscope_bias: FloatArray | None = None  #: (3,) rad/s, subtracted (own)
    hard_iron: FloatArray | None = None  #: (3,) µT (own)
    soft_iron: FloatArray | None = None  #: (3, 3) (own): m_c = soft_iron (m - hard_iron)
    field_ut: float | None = None  #: the field the magnetometer is scaled to (own)
    inclination_deg: float | None = None  #: the WMM's inclination there
    quality: dict[str, str] = field(default_factory=dict)  #: "gyro", "mag" → figures, one line each
    summary: str = ""  #: the short form for the import's one-line summary
    files: list[Path] = field(default_factory=list)  #: every file the calibration read

    def gyroscope(self, recording: PhoneRecording) -> FloatArray:
        """The recording's gyroscope rows, calibrated (rad/s); with the phone's
        calibration on iOS, which has no bias estimate, as measured."""
        if self.gyroscope_bias is not None:
            return recording.gyroscope - self.gyroscope_bias
        if recording.gyroscope_phone_bias is not None:
            return recording.gyroscope - recording.gyroscope_phone_bias
        return recording.gyroscope

    def magnetometer(self, recording: PhoneRecording) -> tuple[FloatArray, FloatArray]:
        """The recording's magnetometer samples, calibrated: their times (s) and values (µT).

        Raises:
            LogError: the phone's calibration of an iOS recording without
                magnetometer-calibrated.txt.
        """
        if self.hard_iron is not None and self.soft_iron is not None:
            return recording.magnetometer_t, (recording.magnetometer - self.hard_iron) @ self.soft_iron.T
        if recording.phone_magnetometer_t is None or recording.phone_magnetometer is None:
            raise LogError(
                f"{recording.folder}: no calibration of the magnetometer: the phone's own is "
                f"{recording.phone_magnetometer_note} and {self.description}"
            )
        return recording.phone_magnetometer_t, recording.phone_magnetometer

    def meta(self) -> dict[str, object]:
        """The log metadata that records this calibration."""
        out: dict[str, object] = {"calibration": self.description, "calibrated": "gyro,mag"}
        if self.day is not None:
            out["calibration_day"] = self.day
        if self.gyroscope_bias is not None:
            out["gyro_bias_rads"] = _vector(self.gyroscope_bias, 6)
        if self.hard_iron is not None and self.soft_iron is not None:
            out["mag_hard_iron_ut"] = _vector(self.hard_iron, 3)
            out["mag_soft_iron"] = "[" + ", ".join(_vector(row, 5) for row in self.soft_iron) + "]"
        if self.field_ut is not None:
            out["field_ut"] = round(self.field_ut, 3)
        if self.inclination_deg is not None:
            out["inclination_deg"] = round(self.inclination_deg, 3)
        for sensor, text in self.quality.items():
            out[f"{sensor}_calibration_quality"] = text
        return out


def calibration_folders(recordings: Path, device: str, day: str) -> tuple[Path, Path]:
    """The day's gyroscope and magnetometer calibration recordings in `recordings`
    (android/ or ios/; they may not exist)."""
    return recordings / f"calib_gyr_{device}_{day}", recordings / f"calib_mag_{device}_{day}"


def _start_date(folder: Path) -> dt.date | None:
    """The UTC date of an Android recording's record.properties StartTime, if readable."""
    try:
        stamp = float(read_properties(folder / PROPERTIES, PROPERTIES_WHAT)["Time.StartTime"])
        return dt.datetime.fromtimestamp(stamp, dt.timezone.utc).date()
    except (LogError, KeyError, ValueError, OverflowError, OSError):
        return None


def day_from_dates(recordings: Path, device: str, start_unix_s: float | None) -> str | None:
    """The calibration day whose two recordings were made on the trial's (UTC) date, if
    one day and only one matches (Android: an iOS recording has no date)."""
    if start_unix_s is None or not recordings.is_dir():
        return None
    date = dt.datetime.fromtimestamp(start_unix_s, dt.timezone.utc).date()
    days = set()
    for folder in recordings.glob(f"calib_gyr_{device}_d*"):
        day = folder.name.rsplit("_", 1)[-1]
        pair = calibration_folders(recordings, device, day)
        if all(_start_date(recording) == date for recording in pair):
            days.add(day)
    return days.pop() if len(days) == 1 else None


def own_calibration(recordings: Path, device: str, day: str, place: Place | None = None) -> SensorCalibration:
    """Gyroscope bias and magnetometer hard and soft iron from the day's recordings.

    Raises:
        LogError: a recording is missing or damaged.
        CalibrationError: Laban's fit refuses a recording (no still period, too little
            of the sphere covered, ...), with the reason.
    """
    place = place or benchmark_place()
    gyro_folder, mag_folder = calibration_folders(recordings, device, day)
    for folder in (gyro_folder, mag_folder):
        if not folder.is_dir():
            raise LogError(f"{folder}: no such folder (the {device}'s calibration recording of day {day})")
    with warnings.catch_warnings():
        # A repaired line in a calibration recording does not concern the trial's reader.
        warnings.simplefilter("ignore", LogWarning)
        still = read_phone(gyro_folder)
        tumble = read_phone(mag_folder)
    gyro = calibrate_log(recording_log(still, still.gyroscope, still.magnetometer), ("gyro",), place).gyro
    mag = calibrate_log(recording_log(tumble, tumble.gyroscope, tumble.magnetometer), ("mag",), place).mag
    assert gyro is not None and mag is not None
    g, m = gyro.quality, mag.quality
    gyro_text = (
        f"{gyro_folder.name}: bias {_vector(np.degrees(gyro.bias), 4)} °/s, mean of {g.still_seconds:.1f} s still "
        f"from t = {g.start_s:.1f} s ({g.samples} samples, noise {g.noise_dps:.3f} °/s)"
    )
    dip = f", dip {m.dip_deg:.1f}° ± {m.dip_spread_deg:.1f}° (WMM {m.expected_dip_deg:.1f}°)" if m.dip_deg else ""
    mag_text = (
        f"{mag_folder.name}: {m.samples} samples, spread {m.spread_percent:.2f} % of {m.field_ut:.2f} µT "
        f"(raw {m.raw_spread_percent:.1f} %), coverage {m.coverage_percent:.0f} %, condition {m.condition:.3g}, "
        f"predicted error {m.uncertainty_percent:.3f} %, {m.outliers} outliers{dip}"
    )
    for folder, found in ((gyro_folder, g.warnings), (mag_folder, m.warnings)):
        for warning in found:
            warnings.warn(f"{folder.name} (day {day}): {warning}", LogWarning, stacklevel=2)
    return SensorCalibration(
        kind="own",
        description=(
            f"own: day {day}, gyroscope bias from {gyro_folder.name}, magnetometer hard and soft iron from "
            f"{mag_folder.name} (laban.calibration); accelerometer raw"
        ),
        day=day,
        gyroscope_bias=gyro.bias,
        hard_iron=mag.hard_iron,
        soft_iron=mag.soft_iron,
        field_ut=place.field_ut,
        inclination_deg=place.inclination_deg,
        quality={"gyro": gyro_text, "mag": mag_text},
        summary=(
            f"own {day} (gyro still {g.still_seconds:.0f} s; mag spread {m.spread_percent:.1f} %, "
            f"coverage {m.coverage_percent:.0f} %)"
        ),
        files=[*still.files, *tumble.files],
    )


def phone_calibration(reason: str, platform: str = ANDROID) -> SensorCalibration:
    """The phone's own estimates, for when no calibration recording can be used."""
    if platform == ANDROID:
        what = (
            "the phone's own gyroscope bias and magnetometer hard-iron estimates (the columns 5-7 of gyroscope.txt "
            "and magnetometer.txt, as in its calibrated files)"
        )
    else:
        what = (
            "iOS's own calibrated field (magnetometer-calibrated.txt) and the gyroscope as measured (iOS records "
            "no bias estimate)"
        )
    return SensorCalibration(
        kind="phone",
        description=f"phone: {what}, because {reason}; accelerometer raw",
        summary="the phone's own",
    )


def resolve_calibration(
    recordings: Path,
    device: str,
    day: str | None,
    day_source: str,
    *,
    place: Place | None = None,
    platform: str = ANDROID,
) -> SensorCalibration:
    """The own calibration of `day`, or the phone's with a warning that says why not."""
    if day is None:
        reason = f"the calibration day is unknown ({day_source}; give --day)"
    else:
        try:
            return own_calibration(recordings, device, day, place)
        except (LogError, CalibrationError) as error:
            reason = f"the day {day} recordings cannot be used ({error})"
    warnings.warn(f"calibrating with the phone's own estimates: {reason}", LogWarning, stacklevel=2)
    return phone_calibration(reason, platform)
