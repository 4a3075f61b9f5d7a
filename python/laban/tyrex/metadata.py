"""What an imported trial's log records about its making: one ``# key: value`` line
per fact (docs/datasets.md lists them)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .alignment import MOVING_RATE, WINDOW_S, HeadingFit, RotationFit, TimeCheck
from .calibrate import SensorCalibration
from .catalogue import SCORED_WINDOW_S, CatalogueEntry, TrialName
from .checks import FrameCheck
from .mocap import MotionCapture
from .phone import ANDROID, STANDARD_GRAVITY, PhoneRecording, Placement

DATASET = (
    "tyrex benchmarks-attitude-smartphones: T. Michel, P. Genevès, H. Fourati, N. Layaïda, On Attitude "
    "Estimation with Smartphones, PerCom 2017 (hal-01376745)"
)


def _vector(values: NDArray[np.float64]) -> str:
    return "[" + ", ".join(f"{v:.3f}" for v in np.asarray(values, dtype=float)) + "]"


def _excluded(entry: CatalogueEntry | None) -> str:
    if entry is None:
        return "unknown (not in AttitudeBenchmarks.m)"
    return ", ".join(f"{a:g}-{b:g}" for a, b in entry.excluded_s) or "none"


def _phone(recording: PhoneRecording, placement: Placement) -> dict[str, object]:
    limit = recording.accelerometer_limit
    dropped = ", ".join(f"{name} {count}" for name, count in recording.dropped.items())
    if recording.platform == ANDROID:
        units = "accelerometer.txt m/s² (specific force), gyroscope.txt rad/s, magnetometer.txt µT, as written"
        clock = "s from the recording's start (the files' time stamps)"
    else:
        units = (
            f"accelerometer.txt g with Apple's sign, taken as -{STANDARD_GRAVITY} × the file (specific force, m/s²); "
            "gyroscope.txt rad/s, magnetometer.txt µT, as written"
        )
        clock = (
            "s from the recording's start: the files' time stamps (s since boot) minus description.txt's BootTime "
            f"{recording.boot_time_s:.4f} s"
        )
    return {
        "device": recording.device,
        "platform": recording.platform,
        "phone_units": units,
        "phone_clock": clock,
        "mag_axes": "+x+y+z (the phone's axes: x right, y up the screen, z out of it)",
        "rows": "the gyroscope's samples at their phone times; accelerometer interpolated onto them; each "
        "magnetometer sample on the first row at or after it",
        "mag_samples": placement.text(placement.placed + placement.superseded + placement.outside),
        "dropped_samples": f"{dropped} (time stamp repeated or backwards); {recording.rows_outside_accelerometer} "
        "gyroscope samples outside the accelerometer's span",
        "gyro_gaps": recording.gaps.text(),
        "accel_saturated": "none"
        if limit is None
        else f"{recording.accelerometer_saturated} rows with an axis at ±{limit:.2f} m/s², kept as measured",
        "phone_start_unix_s": recording.start_unix_s if recording.start_unix_s is not None else "unknown",
        "phone_mag_calibration": recording.phone_magnetometer_note,
    }


def _rotations(body: RotationFit, tilt: RotationFit, heading: HeadingFit) -> dict[str, object]:
    room_to_nwu = heading.rotation * tilt.rotation
    windows = f"windows of {WINDOW_S:g} s"
    return {
        "phone_to_body_deg": round(body.angle_deg, 4),
        "phone_to_body_rotvec_deg": body.rotvec_text(),
        "phone_to_body_fit": f"Wahba fit of the body rates over {body.samples} frame intervals turning faster than "
        f"{MOVING_RATE:g} rad/s, residual {body.residual:.3f} rad/s RMS, predicted error {body.uncertainty_deg:.3f}°, "
        f"scatter {body.scatter_deg:.3f}° over {body.windows} {windows}",
        "room_tilt_deg": round(tilt.angle_deg, 4),
        "room_tilt_rotvec_deg": tilt.rotvec_text(),
        "room_tilt_fit": f"mean specific force over {tilt.samples} rows, {tilt.residual:+.3f} m/s² short of gravity; "
        f"scatter {tilt.scatter_deg:.3f}° over {tilt.windows} {windows}",
        "room_x_heading_deg": round(heading.room_x_heading_deg, 3),
        "room_heading_fit": f"robust circular mean of {heading.trusted} of {heading.candidates} field samples "
        f"({heading.trusted_percent:.0f} %: {heading.rule}; the references are the trial's medians); spread "
        f"{heading.spread_deg:.2f}°, scatter {heading.scatter_deg:.2f}° over {windows}; a plain mean of all "
        f"samples would be {heading.plain_bias_deg:+.2f}° off",
        "room_to_nwu_rotvec_deg": _vector(room_to_nwu.as_rotvec(degrees=True)),
    }


def log_metadata(
    *,
    folder: Path,
    recording: PhoneRecording,
    placement: Placement,
    calibration: SensorCalibration,
    capture: MotionCapture,
    entry: CatalogueEntry | None,
    trial_name: TrialName | None,
    offset: float,
    offset_source: str,
    check: TimeCheck,
    body: RotationFit,
    tilt: RotationFit,
    heading: HeadingFit,
    frames: FrameCheck,
) -> dict[str, object]:
    """The metadata lines of an imported trial's log."""
    start, end = SCORED_WINDOW_S
    meta: dict[str, object] = {
        "rate_hz": round(recording.rate_hz, 3),
        "mag_rate_hz": round(recording.magnetometer_rate_hz, 3),
        "source": f"tyrex trial {folder.name} ({folder.parent.name})",
        "dataset": DATASET,
        "licence": "CeCILL 2.1",
        "trial": folder.name,
    }
    if trial_name is not None:
        meta["person"] = trial_name.person
        meta["motion"] = trial_name.motion
        meta["disturbances"] = "Dist" if trial_name.disturbed else "NoDist"
    meta.update(_phone(recording, placement))
    meta.update(calibration.meta())
    meta.update(
        {
            "declination_deg": 0.0,
            "truth": f"QTM rigid body {capture.body}, {capture.rate_hz:g} Hz, slerp onto the rows at t + "
            "time_offset_s; q = E_room→NWU · R_body→room · C_phone→body; magnetic north; empty where the body was "
            "not tracked at either neighbouring frame and outside the capture",
            "time_offset_s": offset,
            "time_offset_source": offset_source,
            "time_check": check.text(),
            "time_check_offset_s": round(check.best_offset_s, 5),
            **_rotations(body, tilt, heading),
            "frame_check": frames.text(),
            "excluded_intervals_s": _excluded(entry),
            "movement": f"1 on the rows the authors score: motion-capture time in [{start:g}, {end:g}] s, outside "
            "the excluded intervals, truth present",
        }
    )
    return meta
