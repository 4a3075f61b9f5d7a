"""One trial of the benchmark, Android or iOS, as a Laban log with truth: the
library side of ``laban import tyrex``.

The log's rows are the gyroscope's samples with their real phone times (`t`, s;
motion-capture time is t + time_offset_s); the gyroscope and magnetometer
calibrated (laban.tyrex.calibrate), the accelerometer raw, the magnetometer on the
rows that got a new sample; the truth body (phone axes) → North-West-Up, magnetic
north, from the motion capture by slerp, with the two constant rotations estimated
from the trial applied (laban.tyrex.alignment), empty where the rigid body was not
tracked at either neighbouring frame and outside the capture; ``movement`` is 1 on
the rows the authors score (motion-capture time in [0, 120] s, outside the
intervals AttitudeBenchmarks.m excludes for that trial, truth present).

Every trial passes the frame check (laban.tyrex.checks) or is refused: the
accelerometer reads +g upward in m/s² in the frame the gyroscope and the
magnetometer share, and the truth is built in that frame.
"""

from __future__ import annotations

import warnings
from collections.abc import MutableMapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from ..logfile import Log, LogError, LogWarning
from .alignment import (
    GyroscopeIntegral,
    HeadingFit,
    RotationFit,
    TimeCheck,
    check_time,
    phone_to_body,
    rate_fit_residual,
    room_heading,
    room_vertical,
)
from .calibrate import SensorCalibration, benchmark_place, day_from_dates, phone_calibration, resolve_calibration
from .catalogue import BENCHMARK_CODE, SCORED_WINDOW_S, CatalogueEntry, TrialName, read_catalogue
from .checks import FrameCheck, check_frames, refuse_failed
from .metadata import log_metadata
from .mocap import MotionCapture, read_motion_capture
from .phone import PhoneRecording, Placement, place_on_rows, read_phone
from .textfiles import read_number

FloatArray = NDArray[np.float64]

TIME_ALIGNMENT = "timeAlignment.txt"
#: What `time_offset` may name besides a number of seconds.
TIME_OFFSETS = ("file", "gyro")
#: At least this fraction of the phone's rows must fall inside the motion capture at the file's offset.
MINIMUM_OVERLAP = 0.2


@dataclass(frozen=True, eq=False)
class TyrexImport:
    """A trial imported: the log, and what the import found."""

    log: Log
    name: str  #: the trial folder's name
    trial_name: TrialName | None  #: person, device, Dist/NoDist, motion from the name
    entry: CatalogueEntry | None  #: its loadTest line, when AttitudeBenchmarks.m lists it
    calibration: SensorCalibration
    time_offset_s: float  #: s added to phone time to get motion-capture time, as applied
    time_check: TimeCheck
    phone_to_body: RotationFit  #: C
    room_tilt: RotationFit  #: T, room → levelled room
    room_heading: HeadingFit  #: levelled room → NWU
    frame_check: FrameCheck  #: the accelerometer +g upward in the gyroscope's and magnetometer's frame
    inputs: list[Path] = field(default_factory=list)  #: every file read

    @property
    def motion(self) -> str | None:
        return self.trial_name.motion if self.trial_name else (self.entry.motion if self.entry else None)

    @property
    def disturbed(self) -> bool | None:
        return self.trial_name.disturbed if self.trial_name else (self.entry.disturbed if self.entry else None)

    def summary(self) -> str:
        """One line: samples, rate, calibration, the rotations, the time check."""
        log = self.log
        truth = np.all(np.isfinite(log.truth), axis=1) if log.truth is not None else np.zeros(len(log), bool)
        scored = log.extra["movement"] > 0
        c, tilt, heading, check = self.phone_to_body, self.room_tilt, self.room_heading, self.time_check
        return (
            f"{self.name}: {len(log)} samples at {log.rate_hz:.1f} Hz, truth on {100 * truth.mean():.0f} %, "
            f"{100 * scored.mean():.0f} % scored; calibration {self.calibration.summary}; phone→body "
            f"{c.angle_deg:.2f}° (±{c.scatter_deg:.2f}°); room tilt {tilt.angle_deg:.2f}° (±{tilt.scatter_deg:.2f}°), "
            f"room x at magnetic heading {heading.room_x_heading_deg:.1f}° (±{heading.scatter_deg:.1f}°, "
            f"{heading.trusted_percent:.0f} % of field samples trusted); time check: gyroscope "
            f"{check.disagreement_ms:+.0f} ms from timeAlignment.txt's {check.file_offset_s:+.3f} s "
            f"(r {check.correlation_best:.3f} vs {check.correlation_file:.3f})"
        )


def _device_folder_name(recording: PhoneRecording, trial_name: TrialName | None, entry: CatalogueEntry | None) -> str:
    if entry is not None:
        return entry.calibration_device
    if trial_name is not None:
        return trial_name.device
    return recording.model


def _catalogue_entry(name: str, code: Path) -> CatalogueEntry | None:
    if not code.is_file():
        warnings.warn(
            f"{code}: no such file: the intervals the authors exclude for {name} are unknown (all of [0, 120] s is "
            "scored) and the calibration day comes from --day or the recordings' dates",
            LogWarning,
            stacklevel=3,
        )
        return None
    entry = read_catalogue(code).get(name)
    if entry is None:
        warnings.warn(
            f"{code} does not list {name}: no excluded intervals known (all of [0, 120] s is scored)",
            LogWarning,
            stacklevel=3,
        )
    return entry


def _calibration_day(
    day: str | None, entry: CatalogueEntry | None, recordings: Path, device: str, recording: PhoneRecording, code: Path
) -> tuple[str | None, str]:
    if day is not None:
        return day, "--day"
    if entry is not None:
        return entry.day, f"{code.name}:{entry.line} ({entry.calibration})"
    inferred = day_from_dates(recordings, device, recording.start_unix_s)
    if inferred is not None:
        warnings.warn(
            f"calibration day {inferred} taken from the recordings' dates (the {device}'s calibration recordings "
            "made the same day as the trial); give --day to choose",
            LogWarning,
            stacklevel=3,
        )
        return inferred, "the recordings' dates"
    if recording.start_unix_s is None:
        return None, "not in AttitudeBenchmarks.m, and the recording has no date to match the calibration recordings'"
    return None, "not in AttitudeBenchmarks.m, and no calibration recording of the same date"


def _excluded_frames(capture: MotionCapture, entry: CatalogueEntry | None) -> NDArray[np.bool_]:
    times = capture.times
    bad = np.zeros(capture.frames, dtype=bool)
    for start, end in entry.excluded_s if entry else ():
        bad |= (times >= start) & (times <= end)
    return bad


def _quaternions(rotations: Rotation, valid: NDArray[np.bool_]) -> FloatArray:
    q = np.asarray(rotations.as_quat(scalar_first=True), dtype=float)
    q *= np.where(q[:, :1] < 0, -1.0, 1.0)
    q[~valid] = np.nan
    return q


def _field_reference(field_levelled: FloatArray) -> tuple[float, float]:
    """The undisturbed field's magnitude (µT) and dip (degrees) in the room: the trial's
    medians. Not the place's model field: the room's field is weaker and shallower than
    the WMM's (about 42 µT and 58° on the NoDist trials against 47.1 µT and 61°), and
    the perturbations of the Dist trials touch a minority of the samples."""
    norms = np.linalg.norm(field_levelled, axis=1)
    dips = np.degrees(np.arcsin(np.clip(-field_levelled[:, 2] / norms, -1.0, 1.0)))
    return float(np.median(norms)), float(np.median(dips))


def _chosen_offset(time_offset: str | float, file_offset: float, check: TimeCheck) -> tuple[float, str]:
    """The offset the truth is written with, and where it comes from."""
    if not isinstance(time_offset, str):
        return float(time_offset), "given"
    if time_offset not in TIME_OFFSETS:
        raise ValueError(f"time_offset {time_offset!r} must be 'file', 'gyro' or a number of seconds")
    if time_offset == "gyro":
        return check.best_offset_s, "the time check (the gyroscope against the body rates)"
    return file_offset, TIME_ALIGNMENT


def _check_overlap(recording: PhoneRecording, capture: MotionCapture, offset: float, source: Path) -> None:
    """Refuses a trial whose rows, at the file's offset, mostly miss the motion capture:
    a wrong time base (iOS: the time stamps minus description.txt's BootTime)."""
    mocap = recording.t + offset
    inside = float(np.mean((mocap >= 0.0) & (mocap <= (capture.frames - 1) / capture.rate_hz)))
    if inside < MINIMUM_OVERLAP:
        boot = (
            f", the time stamps minus description.txt's BootTime {recording.boot_time_s:.4f} s"
            if recording.boot_time_s is not None
            else ""
        )
        raise LogError(
            f"{recording.folder}: at {source.name}'s offset {offset:+.3f} s only {100 * inside:.0f} % of the phone's "
            f"rows (t = {recording.t[0]:.2f}-{recording.t[-1]:.2f} s{boot}) fall inside the motion capture's "
            f"0-{(capture.frames - 1) / capture.rate_hz:.1f} s (at least {100 * MINIMUM_OVERLAP:.0f} %): the phone's "
            "time base is not the one timeAlignment.txt was found on"
        )


def _fit_rotations(
    name: str,
    recording: PhoneRecording,
    placement: Placement,
    capture: MotionCapture,
    integral: GyroscopeIntegral,
    check: TimeCheck,
    bad: NDArray[np.bool_],
    gravity: float,
) -> tuple[RotationFit, RotationFit, HeadingFit]:
    """C, the room's tilt and its heading. They are fitted where the gyroscope and the
    motion capture agree best in time (a mounting does not depend on the offset the
    truth is written with), over the rows outside the authors' excluded intervals."""
    try:
        body = phone_to_body(capture, integral, check.best_offset_s, bad)
    except ValueError as error:
        warnings.warn(f"{name}: the phone's axes are taken as the rigid body's: {error}", LogWarning, stacklevel=3)
        body = RotationFit(Rotation.identity(), float("nan"), 0, 0, float("nan"))
    fit_time = recording.t + check.best_offset_s
    rotations, rows = capture.at(fit_time, bad)
    room_from_phone = rotations[rows] * body.rotation
    tilt = room_vertical(room_from_phone.apply(recording.accelerometer[rows]), fit_time[rows], gravity)
    has_field = np.all(np.isfinite(placement.rows[rows]), axis=1)
    field_levelled = (tilt.rotation * room_from_phone[has_field]).apply(placement.rows[rows][has_field])
    field_times = fit_time[rows][has_field]
    reference = _field_reference(field_levelled)
    try:
        heading = room_heading(field_levelled, field_times, *reference)
    except ValueError as error:
        warnings.warn(f"{name}: {error}; every sample is used instead", LogWarning, stacklevel=3)
        heading = room_heading(
            field_levelled, field_times, *reference, field_tolerance=np.inf, dip_tolerance_deg=np.inf
        )
    return body, tilt, heading


def import_tyrex(
    trial: str | Path,
    *,
    qualisys: str | Path | None = None,
    day: str | None = None,
    benchmark_code: str | Path | None = None,
    phone_calibration_only: bool = False,
    time_offset: str | float = "file",
    calibrations: MutableMapping[tuple[str, str], SensorCalibration] | None = None,
) -> TyrexImport:
    """One trial folder of the benchmark, Android or iOS, as a Laban log with aligned truth.

    Args:
        trial: the trial folder, e.g. .../tyrex/android/Guillaume_Nexus5_NoDist_AR or
            .../tyrex/ios/Guillaume_iPhone5_NoDist_AR (the platform is the recorder's
            file: record.properties or description.txt).
        qualisys: its motion capture (default: <root>/qualisys/<trial>.mat).
        day: the calibration day ("d2"); default: the trial's loadTest line, else the
            calibration recordings made the same date.
        benchmark_code: AttitudeBenchmarks.m (default: <root>/src/Benchmark/AttitudeBenchmarks.m).
        phone_calibration_only: use the phone's own gyroscope bias and hard-iron estimates
            (iOS: its calibrated field, and the gyroscope as measured).
        time_offset: "file" (timeAlignment.txt, the default), "gyro" (the offset at
            which the gyroscope's rates match the motion capture's best) or seconds.
        calibrations: (device, day) → the own calibration of that day: fitted calibrations
            are kept there and reused (one fit per day when importing many trials).

    Raises:
        FrameCheckError: the accelerometer does not read +g upward in m/s² in the frame
            the gyroscope and the magnetometer share (laban.tyrex.checks).
        LogError: a missing or damaged input (file, line and cause named), phone times
            that mostly miss the motion capture.
        ValueError: a trial whose motion cannot determine the rotations.
    """
    folder = Path(trial)
    if not folder.is_dir():
        raise LogError(f"{folder}: not a folder (expected a trial folder such as android/Guillaume_Nexus5_NoDist_AR)")
    name = folder.name
    recordings = folder.resolve().parent
    root = recordings.parent
    recording = read_phone(folder)
    trial_name = TrialName.parse(name)
    code = Path(benchmark_code) if benchmark_code is not None else root / BENCHMARK_CODE
    entry = _catalogue_entry(name, code)
    device = _device_folder_name(recording, trial_name, entry)
    place = benchmark_place()
    if phone_calibration_only:
        calibration = phone_calibration("--phone-calibration was given", recording.platform)
    else:
        chosen_day, day_source = _calibration_day(day, entry, recordings, device, recording, code)
        known = calibrations.get((device, chosen_day)) if calibrations is not None and chosen_day else None
        calibration = known or resolve_calibration(
            recordings, device, chosen_day, day_source, place=place, platform=recording.platform
        )
        if calibrations is not None and chosen_day and calibration.kind == "own":
            calibrations[(device, chosen_day)] = calibration

    gyroscope = calibration.gyroscope(recording)
    magnetometer_t, magnetometer = calibration.magnetometer(recording)
    placement = place_on_rows(recording.t, magnetometer_t, magnetometer)
    file_offset = read_number(folder / TIME_ALIGNMENT, "s added to phone time to get motion-capture time")
    capture = read_motion_capture(Path(qualisys) if qualisys is not None else root / "qualisys" / f"{name}.mat")
    _check_overlap(recording, capture, file_offset, folder / TIME_ALIGNMENT)
    bad = _excluded_frames(capture, entry)
    integral = GyroscopeIntegral.of(recording.t, gyroscope)
    check = check_time(capture, integral, file_offset, bad)
    offset, offset_source = _chosen_offset(time_offset, file_offset, check)
    if check.at_search_edge or not check.correlation_best > 0.5:
        warnings.warn(f"{name}: the time check is inconclusive: {check.text()}", LogWarning, stacklevel=2)
    elif abs(check.disagreement_ms) > 50.0:
        warnings.warn(
            f"{name}: timeAlignment.txt disagrees with the gyroscope: {check.text()}", LogWarning, stacklevel=2
        )
    body, tilt, heading = _fit_rotations(name, recording, placement, capture, integral, check, bad, place.gravity_ms2)
    frames = check_frames(
        accelerometer=recording.accelerometer,
        gyroscope=gyroscope,
        magnetometer_rows=placement.rows,
        gyro_residual=rate_fit_residual(capture, integral, check.best_offset_s, bad)[0],
        tilt=tilt,
        heading=heading,
        gravity_ms2=place.gravity_ms2,
        inclination_deg=place.inclination_deg,
    )
    refuse_failed(frames, folder, recording.platform)
    if frames.unchecked:
        warnings.warn(
            f"{name}: the frame check could not check {'; '.join(frames.unchecked)}", LogWarning, stacklevel=2
        )
    room_to_nwu = heading.rotation * tilt.rotation

    mocap_time = recording.t + offset
    room_from_body, valid = capture.at(mocap_time)
    _, trusted = capture.at(mocap_time, bad)
    truth = _quaternions(room_to_nwu * room_from_body * body.rotation, valid)
    start, end = SCORED_WINDOW_S
    movement = trusted & (mocap_time >= start) & (mocap_time <= end)

    meta = log_metadata(
        folder=folder,
        recording=recording,
        placement=placement,
        calibration=calibration,
        capture=capture,
        entry=entry,
        trial_name=trial_name,
        offset=offset,
        offset_source=offset_source,
        check=check,
        body=body,
        tilt=tilt,
        heading=heading,
        frames=frames,
    )
    log = Log(
        t=recording.t,
        acc=recording.accelerometer,
        gyr=gyroscope,
        mag=placement.rows,
        truth=truth,
        extra={"movement": movement.astype(np.float64)},
        meta=meta,
    )
    inputs = [*recording.files, folder / TIME_ALIGNMENT, capture.path, *calibration.files]
    if code.is_file():
        inputs.append(code)
    return TyrexImport(log, name, trial_name, entry, calibration, offset, check, body, tilt, heading, frames, inputs)
