"""Magnetometer calibration: hard iron b and symmetric soft iron A with
m_c = A (m - b) (the seed's equation), fitted to the local field strength, with the
figures that say whether to trust it."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..earth import STANDARD_GRAVITY
from ..geometry import apply_calibration
from .coverage import FACES, Coverage, coverage
from .ellipsoid import FIT_STAGES, EllipsoidFit, FitError, geometric_fit
from .errors import CalibrationError

FloatArray = NDArray[np.float64]

#: Refused below this many magnetometer readings.
MINIMUM_SAMPLES = 200
#: Refused when fewer equal-area directions are covered (a ring of level turns covers ~12 %).
MINIMUM_COVERAGE_PERCENT = 25.0
#: Refused when the unknowns are this collinear (one plane of data gives 10⁴ and more).
MAXIMUM_CONDITION = 100.0
#: Refused when the predicted 1σ error of b (in % of the field) or of A (in %) is larger:
#: readings turned about one axis leave the fit undetermined across it.
MAXIMUM_UNCERTAINTY_PERCENT = 1.0
#: Warned above this predicted error (0.5 % of the field moves a heading by about 0.3°).
GOOD_UNCERTAINTY_PERCENT = 0.5
#: Warned below this coverage or above this condition: the fit holds but is weaker.
GOOD_COVERAGE_PERCENT = 60.0
GOOD_CONDITION = 20.0
#: Warned when the dip angle from the data and the WMM inclination differ by more (degrees),
#: and by more than the dip's own scatter over the quiet samples (a hand-held sensor that
#: moves while "quiet" scatters by ±20° and more; an axis-map mistake shifts the dip by
#: tens of degrees).
DIP_TOLERANCE_DEG = 3.0


@dataclass(frozen=True)
class MagnetometerQuality:
    """The figures printed with every magnetometer fit."""

    samples: int  #: readings used (after dropping empty rows)
    dropped_overflow: int  #: readings dropped because a channel overflowed (-4096)
    dropped_invalid: int  #: readings dropped as not finite
    outliers: int  #: readings rejected by the fit (disturbances, glitches)
    field_ut: float  #: the magnitude corrected readings are scaled to
    spread_ut: float  #: standard deviation of |m_c| over the inliers
    spread_percent: float  #: the same, in % of the field
    raw_spread_percent: float  #: |m| spread before calibration, in % of its mean
    coverage_percent: float  #: equal-area directions covered by the corrected readings
    missing_faces: list[str]  #: sides of the board whose directions are missing
    condition: float  #: of the fit (≈1: well determined; > 100: refused)
    uncertainty_percent: float  #: predicted 1σ error of b (% of field) or A (%), the larger
    dip_deg: float | None = None  #: inclination measured from gravity and the corrected field
    dip_spread_deg: float | None = None
    expected_dip_deg: float | None = None  #: the WMM inclination, when known
    warnings: list[str] = field(default_factory=list)

    def as_dict(self) -> dict[str, object]:
        return {k: v for k, v in self.__dict__.items()}


@dataclass(frozen=True)
class MagnetometerCalibration:
    hard_iron: FloatArray  #: (3,) µT, body frame
    soft_iron: FloatArray  #: (3, 3), symmetric
    quality: MagnetometerQuality

    def apply(self, mag: FloatArray) -> FloatArray:
        """m_c = A (m - b) for (N, 3) readings, by the C core."""
        return apply_calibration(self.hard_iron, self.soft_iron, mag)


def advice_for_faces(faces: list[str], inclination_deg: float | None) -> str:
    if len(faces) == len(FACES):
        return "turn the sensor slowly through every orientation, each side toward the ground and the sky in turn"
    dip = abs(inclination_deg) if inclination_deg is not None else 60.0
    where = "below" if inclination_deg is None or inclination_deg >= 0 else "above"
    sides = ", ".join(faces)
    return (
        f"turn the sensor so that its {sides} point{'s' if len(faces) == 1 else ''} along the field "
        f"(toward magnetic north, tilted about {dip:.0f}° {where} the horizon)"
    )


def _dip(corrected: FloatArray, accel: FloatArray, gravity: float) -> tuple[float, float] | None:
    """Inclination from the angle between the corrected field and up, on readings
    where the accelerometer sees only gravity (within 2 %)."""
    both = np.all(np.isfinite(accel), axis=1) & np.all(np.isfinite(corrected), axis=1)
    norms = np.linalg.norm(accel, axis=1)
    quiet = both & (np.abs(norms - gravity) < 0.02 * gravity)
    if quiet.sum() < 20:
        return None
    up = accel[quiet] / norms[quiet, None]
    unit = corrected[quiet] / np.linalg.norm(corrected[quiet], axis=1, keepdims=True)
    dips = np.degrees(np.arcsin(np.clip(-np.sum(up * unit, axis=1), -1.0, 1.0)))
    return float(np.mean(dips)), float(np.std(dips))


def calibrate_magnetometer(
    mag: FloatArray,
    field_ut: float,
    accel: FloatArray | None = None,
    inclination_deg: float | None = None,
    gravity: float = STANDARD_GRAVITY,
    overflow: int = 0,
    progress: bool = False,
) -> MagnetometerCalibration:
    """Fits hard and soft iron to (N, 3) magnetometer readings in µT (NaN rows: no sample).

    Args:
        mag: readings in the body frame; rows of NaN are skipped.
        field_ut: the local field strength the corrected readings should have (the
            WMM total intensity at the place and date).
        accel: accelerometer rows of the same samples (m/s²), for the dip check.
        inclination_deg: the WMM inclination, compared with the measured dip.
        gravity: local gravity (m/s²) for picking quiet accelerometer rows.
        overflow: readings the caller already dropped as overflow, to report.
        progress: show the fit's stages as a progress bar on stderr.

    Raises:
        CalibrationError: too few readings, too little coverage, an ill-conditioned fit.
    """
    mag = np.asarray(mag, dtype=float)
    if mag.ndim != 2 or mag.shape[1] != 3:
        raise CalibrationError(f"magnetometer readings must have shape (N, 3), got {mag.shape}")
    if not field_ut > 0:
        raise CalibrationError(f"the field strength must be positive, got {field_ut} µT")
    rows = ~np.all(np.isnan(mag), axis=1)
    finite = rows & np.all(np.isfinite(mag), axis=1)
    invalid = int((rows & ~finite).sum())
    points = mag[finite]
    if len(points) < MINIMUM_SAMPLES:
        raise CalibrationError(
            f"only {len(points)} magnetometer readings (at least {MINIMUM_SAMPLES} needed): record at least 30 s "
            "while turning the sensor slowly through every orientation"
        )
    from tqdm import tqdm

    try:
        with tqdm(
            total=FIT_STAGES, desc="magnetometer fit", unit="stage", disable=None if progress else True, leave=False
        ) as bar:
            fit: EllipsoidFit = geometric_fit(points, field_ut, step=bar.update)
    except FitError as error:
        raise CalibrationError(
            f"the magnetometer fit failed: {error}; turn the sensor through every orientation, not about one axis"
        ) from error
    corrected = apply_calibration(fit.centre, fit.matrix, points)
    cover: Coverage = coverage(corrected[fit.inliers])
    advice = advice_for_faces(cover.missing_faces, inclination_deg) if cover.missing_faces else ""
    uncertainty = fit.uncertainty_percent()
    if (
        cover.percent < MINIMUM_COVERAGE_PERCENT
        or fit.condition > MAXIMUM_CONDITION
        or uncertainty > MAXIMUM_UNCERTAINTY_PERCENT
    ):
        raise CalibrationError(
            f"the readings cover {cover.percent:.0f} % of the directions (at least {MINIMUM_COVERAGE_PERCENT:.0f} % "
            f"needed), leaving the fit uncertain by {uncertainty:.2g} % (at most {MAXIMUM_UNCERTAINTY_PERCENT:g} %; "
            f"condition {fit.condition:.3g}): {advice or 'turn the sensor through every orientation'}, "
            "then calibrate again"
        )
    warnings = []
    if cover.percent < GOOD_COVERAGE_PERCENT:
        warnings.append(f"coverage is only {cover.percent:.0f} %: {advice}")
    if fit.condition > GOOD_CONDITION or uncertainty > GOOD_UNCERTAINTY_PERCENT:
        warnings.append(
            f"the fit is weakly determined: predicted error {uncertainty:.2g} % of the field (good below "
            f"{GOOD_UNCERTAINTY_PERCENT:g} %, refused above {MAXIMUM_UNCERTAINTY_PERCENT:g} %), condition "
            f"{fit.condition:.3g} (good below {GOOD_CONDITION:g}); headings may be off by up to about "
            f"{np.degrees(uncertainty / 100.0):.1f}°: add orientations the recording missed and calibrate again"
        )
    dip = None
    if accel is not None:
        accel_rows = np.asarray(accel, dtype=float)[finite]
        dip = _dip(np.where(fit.inliers[:, None], corrected, np.nan), accel_rows, gravity)
    if (
        dip is not None
        and inclination_deg is not None
        and abs(dip[0] - inclination_deg) > max(DIP_TOLERANCE_DEG, dip[1])
    ):
        warnings.append(
            f"the dip measured from gravity and the corrected field, {dip[0]:.1f}° ± {dip[1]:.1f}° over the "
            f"quiet samples, differs from the WMM inclination {inclination_deg:.1f}° by "
            f"{abs(dip[0] - inclination_deg):.1f}° (more than {DIP_TOLERANCE_DEG:g}° and than its scatter): check "
            "the magnetometer's axis map (mag_axes) against the accelerometer's axes, and calibrate the "
            "accelerometer"
        )
    raw_norms = np.linalg.norm(points, axis=1)
    quality = MagnetometerQuality(
        samples=len(points),
        dropped_overflow=overflow,
        dropped_invalid=invalid,
        outliers=fit.outliers,
        field_ut=field_ut,
        spread_ut=fit.spread(),
        spread_percent=100.0 * fit.spread() / field_ut,
        raw_spread_percent=100.0 * float(np.std(raw_norms) / np.mean(raw_norms)),
        coverage_percent=cover.percent,
        missing_faces=cover.missing_faces,
        condition=fit.condition,
        uncertainty_percent=uncertainty,
        dip_deg=None if dip is None else dip[0],
        dip_spread_deg=None if dip is None else dip[1],
        expected_dip_deg=inclination_deg,
        warnings=warnings,
    )
    return MagnetometerCalibration(fit.centre, fit.matrix, quality)
