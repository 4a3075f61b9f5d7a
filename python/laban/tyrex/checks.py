"""The frame check every imported trial must pass: the accelerometer reads +g upward
in the frame that the gyroscope and the magnetometer share, in m/s², and the truth
is built in that frame.

A reading of a phone's files (units, signs, which column is which) can be wrong in
ways no line-by-line check sees: iOS's accelerometer in g and with Apple's sign (the
negative of the specific force), a recorder that writes another layout. Each is
physically checkable on the trial itself, and a trial that fails is refused
(FrameCheckError), never imported with a truth in the wrong frame:

- gravity: on the rows at rest (the gyroscope under REST_RATE) the accelerometer's
  median magnitude is gravity's (GRAVITY_TOLERANCE): not g, not 9.81² ...;
- up, against the field, without the motion capture: on the rows at rest whose
  specific force is within REST_FORCE of gravity and that have a field sample, the
  field dips below the plane across the specific force as the Earth's field dips
  below the horizontal at the benchmark's place (61° down at Grenoble; within
  DIP_TOLERANCE_DEG). A specific force pointing down (the wrong sign) gives -61°;
- up, against the motion capture: the mean specific force turned into the room by
  the truth (the phone's axes as the gyroscope fitted them to the rigid body) lies
  within MAXIMUM_ROOM_TILT_DEG of the room's z axis. It is one room for every phone
  (the authors' loadQualisysDataset.m reads the same capture for all), and its
  vertical is within 0.5° of gravity's on every Android trial;
- the field against the motion capture: turned into the levelled room by the truth,
  the field dips down as the place's does (within DIP_TOLERANCE_DEG): the
  magnetometer shares the gyroscope's axes and sign;
- the gyroscope against the motion capture: a rotation maps its rates onto the
  rigid body's, leaving at most MAXIMUM_GYRO_RESIDUAL of their RMS (a mirrored or
  sign-flipped gyroscope leaves about all of it).

On the 14 Android trials in ../shared: gravity at rest 9.3-10.2 m/s², the dip at rest
56-62°, the room's tilt 0.1-0.5°, the field in the levelled room 56.5-61°, the
gyroscope's residual 0.09-0.29 of the rates (docs/datasets.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ..logfile import LogError
from .alignment import HeadingFit, RotationFit
from .phone import ACCELEROMETER, ANDROID, GYROSCOPE, MAGNETOMETER

FloatArray = NDArray[np.float64]

#: Rows at rest: the gyroscope reads less than this, rad/s.
REST_RATE = 0.5
#: For the dip at rest, the specific force within this of gravity, m/s².
REST_FORCE = 1.0
#: The gravity check needs this many rows at rest, the dip check this many with a field sample.
MINIMUM_REST_ROWS = 50
MINIMUM_DIP_ROWS = 10
#: The accelerometer's median magnitude at rest is gravity's to this fraction.
GRAVITY_TOLERANCE = 0.2
#: The field's dip (at rest across the specific force; in the levelled room) is the place's to this, degrees.
DIP_TOLERANCE_DEG = 20.0
#: The mean specific force in the room lies this close to the room's z axis, degrees.
MAXIMUM_ROOM_TILT_DEG = 10.0
#: The gyroscope's fit to the rigid body's rates leaves at most this fraction of their RMS.
MAXIMUM_GYRO_RESIDUAL = 0.6


class FrameCheckError(LogError):
    """A trial whose accelerometer, gyroscope and magnetometer do not read as the
    importer takes them (units, sign, shared axes): refused."""


@dataclass(frozen=True)
class FrameCheck:
    """The figures of the frame check and what failed or could not be checked."""

    rest_rows: int  #: rows turning slower than REST_RATE
    gravity_at_rest_ms2: float  #: the accelerometer's median magnitude there (NaN: too few rows)
    dip_rows: int  #: rows at rest with a field sample and the specific force near gravity
    dip_at_rest_deg: float  #: the field's median dip below the plane across the specific force there
    room_tilt_deg: float  #: the mean specific force in the room from the room's z axis
    room_dip_deg: float  #: the field's median dip in the levelled room
    gyro_residual: float  #: the gyroscope's fit residual over the body rates' RMS (NaN: no fit)
    gravity_ms2: float  #: gravity at the place
    inclination_deg: float  #: the place's field inclination (WMM; NaN: unknown, the dips not checked)
    failures: list[str] = field(default_factory=list)  #: one clause per failed check, naming its files
    unchecked: list[str] = field(default_factory=list)  #: checks that could not be made, and why

    @property
    def passed(self) -> bool:
        return not self.failures

    def text(self) -> str:
        """One line for the log's metadata."""

        def figure(value: float, unit: str, digits: int = 1) -> str:
            return f"{value:.{digits}f}{unit}" if np.isfinite(value) else "not checked"

        verdict = "passed" if self.passed else "FAILED: " + "; ".join(self.failures)
        if self.unchecked:
            verdict += " (not checked: " + "; ".join(self.unchecked) + ")"
        return (
            f"at rest ({self.rest_rows} rows under {REST_RATE:g} rad/s) |f| "
            f"{figure(self.gravity_at_rest_ms2, ' m/s²', 2)} "
            f"(gravity {self.gravity_ms2:.2f}), field dip across f {figure(self.dip_at_rest_deg, '°')} over "
            f"{self.dip_rows} rows (WMM {self.inclination_deg:.1f}°); mean f {figure(self.room_tilt_deg, '°', 2)} from "
            f"the room's z; field dip in the levelled room {figure(self.room_dip_deg, '°')}; gyroscope fit residual "
            f"{figure(self.gyro_residual, '', 3)} of the body rates: {verdict}"
        )


def _dips_deg(force: FloatArray, magnetic: FloatArray) -> FloatArray:
    """The field's dip below the plane across the specific force, degrees (positive: down)."""
    cosine = np.einsum("ij,ij->i", force, magnetic) / (np.linalg.norm(force, axis=1) * np.linalg.norm(magnetic, axis=1))
    return np.asarray(np.degrees(np.arcsin(np.clip(-cosine, -1.0, 1.0))), dtype=float)


def check_frames(
    *,
    accelerometer: FloatArray,
    gyroscope: FloatArray,
    magnetometer_rows: FloatArray,
    gyro_residual: float,
    tilt: RotationFit,
    heading: HeadingFit,
    gravity_ms2: float,
    inclination_deg: float | None,
) -> FrameCheck:
    """The frame check of one trial's rows (accelerometer m/s², gyroscope rad/s
    calibrated, magnetometer µT calibrated with NaN rows), the gyroscope's rate fit
    residual (laban.tyrex.alignment.rate_fit_residual) and the room's fits."""
    failures: list[str] = []
    unchecked: list[str] = []
    magnitude = np.linalg.norm(accelerometer, axis=1)
    rest = np.linalg.norm(gyroscope, axis=1) < REST_RATE
    gravity_at_rest = float(np.median(magnitude[rest])) if rest.sum() >= MINIMUM_REST_ROWS else float("nan")
    if not np.isfinite(gravity_at_rest):
        unchecked.append(f"gravity at rest: {int(rest.sum())} rows at rest, fewer than {MINIMUM_REST_ROWS}")
    elif abs(gravity_at_rest - gravity_ms2) > GRAVITY_TOLERANCE * gravity_ms2:
        failures.append(
            f"{ACCELEROMETER}: at rest ({int(rest.sum())} rows turning slower than {REST_RATE:g} rad/s) it reads "
            f"{gravity_at_rest:.2f} m/s², not gravity's {gravity_ms2:.2f} m/s² (±{100 * GRAVITY_TOLERANCE:.0f} %): "
            "not m/s² of specific force"
        )
    has_field = np.all(np.isfinite(magnetometer_rows), axis=1)
    still = rest & (np.abs(magnitude - gravity_ms2) < REST_FORCE) & has_field
    dip_at_rest = float("nan")
    if inclination_deg is None:
        unchecked.append("the field's dips: the place's inclination is unknown")
    elif still.sum() >= MINIMUM_DIP_ROWS:
        dip_at_rest = float(np.median(_dips_deg(accelerometer[still], magnetometer_rows[still])))
        if abs(dip_at_rest - inclination_deg) > DIP_TOLERANCE_DEG:
            failures.append(
                f"{ACCELEROMETER} against {MAGNETOMETER}: at rest the field dips {dip_at_rest:.1f}° below the plane "
                f"across the specific force, where the Earth's field at the benchmark's place dips "
                f"{inclination_deg:.1f}° (±{DIP_TOLERANCE_DEG:g}°) below the horizontal: the accelerometer does not "
                "read +g upward in the magnetometer's axes"
            )
    else:
        unchecked.append(
            f"the field's dip at rest: {int(still.sum())} rows at rest with a field sample, fewer than "
            f"{MINIMUM_DIP_ROWS}"
        )
    if tilt.angle_deg > MAXIMUM_ROOM_TILT_DEG:
        failures.append(
            f"{ACCELEROMETER} against the motion capture: the mean specific force, turned into the room by the "
            f"truth (the gyroscope's axes fitted to the rigid body), is {tilt.angle_deg:.1f}° from the room's z axis "
            f"(at most {MAXIMUM_ROOM_TILT_DEG:g}°: the capture's vertical is within 0.5° of gravity's on every "
            "Android trial)"
        )
    room_dip = heading.reference_dip_deg
    if inclination_deg is not None and abs(room_dip - inclination_deg) > DIP_TOLERANCE_DEG:
        failures.append(
            f"{MAGNETOMETER} against the motion capture: the field, turned into the levelled room by the truth, "
            f"dips {room_dip:.1f}° where the place's dips {inclination_deg:.1f}° (±{DIP_TOLERANCE_DEG:g}°): the "
            "magnetometer does not share the gyroscope's and the accelerometer's axes"
        )
    if not np.isfinite(gyro_residual):
        unchecked.append("the gyroscope against the rigid body's rates: fewer than 100 intervals turning")
    elif gyro_residual > MAXIMUM_GYRO_RESIDUAL:
        failures.append(
            f"{GYROSCOPE} against the motion capture: the best rotation of its rates onto the rigid body's leaves "
            f"{gyro_residual:.2f} of their RMS (at most {MAXIMUM_GYRO_RESIDUAL:g}): an axis is mirrored, its sign "
            "flipped or its unit not rad/s"
        )
    return FrameCheck(
        rest_rows=int(rest.sum()),
        gravity_at_rest_ms2=gravity_at_rest,
        dip_rows=int(still.sum()),
        dip_at_rest_deg=dip_at_rest,
        room_tilt_deg=tilt.angle_deg,
        room_dip_deg=room_dip,
        gyro_residual=gyro_residual,
        gravity_ms2=gravity_ms2,
        inclination_deg=float("nan") if inclination_deg is None else inclination_deg,
        failures=failures,
        unchecked=unchecked,
    )


def refuse_failed(check: FrameCheck, folder: Path, platform: str) -> None:
    """Raises FrameCheckError, one line naming the files and each cause, when `check` failed."""
    if check.passed:
        return
    if platform == ANDROID:
        reading = f"{ACCELEROMETER} as m/s² of specific force"
    else:
        reading = (
            f"iOS's {ACCELEROMETER} as g with Apple's sign (the specific force is -9.80665 × the file's values, as "
            "loadiOSDataset.m takes it)"
        )
    raise FrameCheckError(
        f"{folder}: the trial is refused, its sensors do not read as the importer takes them: "
        + "; ".join(check.failures)
        + f". The importer reads {reading}, {GYROSCOPE} as rad/s and {MAGNETOMETER} as µT, all in the phone's axes "
        "(x right, y up the screen, z out of it): a recording that does not fit this reading is not in the "
        "benchmark's format"
    )
