"""Accelerometer offset and scale (and misalignment) from readings held still in many
orientations: an ellipsoid fit to local gravity, or the six-position method."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..geometry import apply_calibration
from ..stillness import StillnessSettings, runs, still_mask
from .coverage import FACES
from .ellipsoid import FitError, geometric_fit
from .errors import CalibrationError

FloatArray = NDArray[np.float64]

#: An ellipsoid fit (9 unknowns) needs this many distinct orientations.
MINIMUM_ORIENTATIONS = 9
#: Two still periods are distinct orientations when their gravity directions differ by more, degrees.
DISTINCT_DEG = 15.0
MAXIMUM_CONDITION = 100.0
#: Refused when the predicted 1σ error of the offset (in % of gravity) or matrix (%) is larger.
MAXIMUM_UNCERTAINTY_PERCENT = 0.5
#: In the six-position method a face is down when gravity lies within this of an axis, degrees.
FACE_TOLERANCE_DEG = 20.0


@dataclass(frozen=True)
class AccelerometerQuality:
    method: str  #: "ellipsoid" or "six-position"
    still_samples: int
    orientations: int  #: distinct still orientations used
    spread_ms2: float  #: standard deviation of |f_c| over the still samples
    spread_percent: float  #: in % of gravity
    condition: float | None = None
    faces_up: list[str] = field(default_factory=list)  #: faces found pointing up (six-position)
    outliers: int = 0
    warnings: list[str] = field(default_factory=list)

    def as_dict(self) -> dict[str, object]:
        return dict(self.__dict__)


@dataclass(frozen=True)
class AccelerometerCalibration:
    offset: FloatArray  #: (3,) m/s²
    matrix: FloatArray  #: (3, 3): f_c = matrix (f - offset)
    quality: AccelerometerQuality

    def apply(self, acc: FloatArray) -> FloatArray:
        return apply_calibration(self.offset, self.matrix, acc)


def _orientations(t: FloatArray, acc: FloatArray, mask: NDArray[np.bool_]) -> list[FloatArray]:
    """Mean gravity direction of each still period, merging periods that point alike."""
    means: list[FloatArray] = []
    for start, end in runs(mask):
        mean = acc[start:end].mean(axis=0)
        direction = mean / np.linalg.norm(mean)
        if all(np.degrees(np.arccos(np.clip(direction @ other, -1, 1))) > DISTINCT_DEG for other in means):
            means.append(direction)
    return means


def calibrate_accelerometer(
    t: FloatArray,
    acc: FloatArray,
    gyr: FloatArray,
    gravity: float,
    method: str = "ellipsoid",
    settings: StillnessSettings | None = None,
) -> AccelerometerCalibration:
    """Offset and scale of the accelerometer from still readings.

    Args:
        t, acc, gyr: the log's time (s), accelerometer (m/s²) and gyroscope (rad/s).
        gravity: local gravity, m/s² (laban.earth.gravity at the place).
        method: "ellipsoid" (offset, scale and misalignment from 9 or more
            orientations) or "six-position" (offset and scale per axis from each face
            held up in turn).

    Raises:
        CalibrationError: too few orientations, missing faces, an ill-conditioned fit.
    """
    t = np.asarray(t, dtype=float)
    acc = np.asarray(acc, dtype=float)
    mask = still_mask(t, gyr, acc, settings)
    directions = _orientations(t, acc, mask) if mask.any() else []
    if method == "six-position":
        return _six_position(acc, mask, gravity, len(directions))
    if method != "ellipsoid":
        raise CalibrationError(f"unknown accelerometer method {method!r}: choose ellipsoid or six-position")
    if len(directions) < MINIMUM_ORIENTATIONS:
        raise CalibrationError(
            f"the sensor was held still in {len(directions)} distinct "
            f"orientation{'' if len(directions) == 1 else 's'}; the ellipsoid fit needs at "
            f"least {MINIMUM_ORIENTATIONS}: hold it still for 2 s in each of a dozen orientations (every face up, "
            "then tilted in between), or use --method six-position with each face up in turn"
        )
    points = acc[mask]
    try:
        fit = geometric_fit(points, gravity)
    except FitError as error:
        raise CalibrationError(f"the accelerometer fit failed: {error}; add more orientations") from error
    if fit.condition > MAXIMUM_CONDITION or fit.uncertainty_percent() > MAXIMUM_UNCERTAINTY_PERCENT:
        raise CalibrationError(
            f"the accelerometer fit is ill-conditioned (condition {fit.condition:.3g}, uncertainty "
            f"{fit.uncertainty_percent():.2g} %): the orientations are too alike; hold the sensor still with each "
            "face up in turn, and tilted in between"
        )
    corrected = apply_calibration(fit.centre, fit.matrix, points[fit.inliers])
    spread = float(np.std(np.linalg.norm(corrected, axis=1)))
    quality = AccelerometerQuality(
        method="ellipsoid",
        still_samples=int(mask.sum()),
        orientations=len(directions),
        spread_ms2=spread,
        spread_percent=100.0 * spread / gravity,
        condition=fit.condition,
        outliers=fit.outliers,
    )
    return AccelerometerCalibration(fit.centre, fit.matrix, quality)


def _six_position(
    acc: FloatArray, mask: NDArray[np.bool_], gravity: float, orientations: int
) -> AccelerometerCalibration:
    up: dict[int, FloatArray] = {}
    longest: dict[int, int] = {}
    limit = np.cos(np.radians(FACE_TOLERANCE_DEG))
    for start, end in runs(mask):
        mean = acc[start:end].mean(axis=0)
        unit = mean / np.linalg.norm(mean)
        for index, (_, axis) in enumerate(FACES):
            if unit @ axis > limit and end - start > longest.get(index, 0):
                up[index], longest[index] = mean, end - start
    missing = [FACES[i][0] for i in range(6) if i not in up]
    if missing:
        raise CalibrationError(
            f"the six-position method needs each face up once, held still for 2 s; missing: {', '.join(missing)} "
            "(hold the sensor with that side facing the ceiling)"
        )
    offset = np.array([(up[2 * i][i] + up[2 * i + 1][i]) / 2.0 for i in range(3)])
    scale = np.array([(up[2 * i][i] - up[2 * i + 1][i]) / (2.0 * gravity) for i in range(3)])
    matrix = np.diag(1.0 / scale)
    corrected = apply_calibration(offset, matrix, acc[mask])
    spread = float(np.std(np.linalg.norm(corrected, axis=1)))
    quality = AccelerometerQuality(
        method="six-position",
        still_samples=int(mask.sum()),
        orientations=orientations,
        spread_ms2=spread,
        spread_percent=100.0 * spread / gravity,
        faces_up=[FACES[i][0] for i in sorted(up)],
    )
    return AccelerometerCalibration(offset, matrix, quality)
