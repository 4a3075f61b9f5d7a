"""Gyroscope scale and cross-axis errors (a 3×3 matrix) from the turns between still holds.

The MPU6050's gyroscope scale may be off by ±3 % and each axis may see ±2 % of the
others (datasheet tolerances): turning 180° then reads up to 5° wrong, which the
heading correction has to chase for tens of seconds. A calibration tumble holds
the board still in a dozen orientations with turns between them. At each hold the
calibrated accelerometer and magnetometer give the orientation (roll, pitch and the
tilt-compensated heading, by the C core); between two holds the gyroscope,
corrected as G (ω − bias), must turn the board from one to the next. G is the
least-squares fit (scipy) of that agreement over every turn; each trial G is
integrated by the C core (LabanQuaternionIntegrateMany).

Model and units: ω_true = G (ω_measured − bias), rad/s, body frame.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

from .. import _core
from ..attitude import heading, roll_pitch
from ..geometry import apply_calibration, quaternion_from_euler
from ..stillness import StillnessSettings, runs, still_mask
from .errors import CalibrationError

FloatArray = NDArray[np.float64]

#: Shortest still period used as a hold, s (the orientation is averaged over it).
MINIMUM_HOLD_SECONDS = 0.4
#: Fewest turns between holds for a fit (each gives three equations for nine unknowns).
MINIMUM_TURNS = 4
#: Smallest turn that counts, degrees: a shorter one says little about scale.
MINIMUM_TURN_DEG = 20.0
#: Largest condition number of the fit: beyond it some axes were hardly turned about.
MAXIMUM_CONDITION = 200.0
#: Largest departure of G from the identity, per entry: the datasheet allows 3 % scale and
#: 2 % cross-axis; more means the holds or the turns were not what they seemed.
MAXIMUM_ERROR = 0.08
#: Step in each entry of G for the fit's finite differences (absolute, dimensionless): the
#: C core integrates in float32, whose rounding (~1e-7 rad) a smaller step would not rise
#: above. scipy's own steps are relative to each entry, so near-zero off-diagonal entries
#: would get steps of 1e-11 and a Jacobian of rounding noise.
JACOBIAN_STEP = 1e-4


@dataclass(frozen=True)
class GyroMatrixQuality:
    turns: int  #: turns between holds used
    residual_before_deg: float  #: RMS disagreement of gyro and holds per turn, identity matrix
    residual_after_deg: float  #: with the fitted matrix
    condition: float  #: condition number of the fit (large: some axis hardly turned about)
    scale_percent: list[float]  #: G's diagonal minus 1, %
    cross_axis_percent: float  #: largest off-diagonal entry, %
    warnings: list[str] = field(default_factory=list)

    def as_dict(self) -> dict[str, object]:
        return dict(self.__dict__)


@dataclass(frozen=True)
class GyroMatrixCalibration:
    matrix: FloatArray  #: (3, 3): ω_true = matrix (ω − bias)
    quality: GyroMatrixQuality


@dataclass(frozen=True)
class _Turn:
    readings: FloatArray  #: (n, 3) gyroscope readings, rad/s
    bias: FloatArray  #: (3,) rad/s, the bias during the turn
    dt: NDArray[np.float32]  #: (n,) s
    measured: Rotation  #: the holds' relative rotation, body frame: hold_i⁻¹ · hold_j


def _hold_orientations(acc: FloatArray, mag: FloatArray, periods: list[tuple[int, int]]) -> list[Rotation]:
    """Body → NWU orientation of each hold from its mean accelerometer and field (C core)."""
    orientations = []
    for start, end in periods:
        mean_acc = np.nanmean(acc[start:end], axis=0)
        mean_mag = np.nanmean(mag[start:end], axis=0)
        roll, pitch = roll_pitch(mean_acc)
        yaw = heading(mean_acc, mean_mag)
        w, x, y, z = quaternion_from_euler(float(roll), float(pitch), float(yaw))
        orientations.append(Rotation.from_quat([x, y, z, w]))
    return orientations


def _integrate(turn: _Turn, matrix: FloatArray) -> Rotation:
    """The turn's readings corrected as matrix (ω − bias) and integrated, both by the C core."""
    rates = np.ascontiguousarray(apply_calibration(turn.bias, matrix, turn.readings), dtype=np.float32)
    w, x, y, z = _core.integrate_rates((1.0, 0.0, 0.0, 0.0), rates, turn.dt)
    return Rotation.from_quat([x, y, z, w])


def _residuals(parameters: FloatArray, turns: list[_Turn]) -> FloatArray:
    matrix = parameters.reshape(3, 3)
    return np.concatenate([(turn.measured.inv() * _integrate(turn, matrix)).as_rotvec() for turn in turns])


def _jacobian(parameters: FloatArray, turns: list[_Turn]) -> FloatArray:
    """d residuals / d G, forward differences of JACOBIAN_STEP in each of G's nine entries."""
    base = _residuals(parameters, turns)
    steps = JACOBIAN_STEP * np.eye(parameters.size)
    return np.column_stack([(_residuals(parameters + step, turns) - base) / JACOBIAN_STEP for step in steps])


def _rms_turn_deg(residuals: FloatArray) -> float:
    """RMS of the residual rotation angle per turn, degrees (rotation vectors, 3 per turn)."""
    return float(np.degrees(np.sqrt(np.mean(np.sum(residuals.reshape(-1, 3) ** 2, axis=1)))))


def calibrate_gyro_matrix(
    t: FloatArray,
    gyr: FloatArray,
    acc: FloatArray,
    mag: FloatArray,
    bias: FloatArray,
    settings: StillnessSettings | None = None,
) -> GyroMatrixCalibration:
    """The gyroscope's scale and cross-axis matrix from a tumble with still holds.

    Args:
        t: (N,) s; gyr (N, 3) rad/s; acc (N, 3) m/s² and mag (N, 3) µT, both already
            calibrated (their errors would read as gyro errors); bias (3,) rad/s, used for
            turns next to a hold too short to average.

    Raises:
        CalibrationError: too few holds or turns, turns about too few axes, or a fit
            beyond the chip's tolerances; each names the fix.
    """
    t = np.asarray(t, dtype=float)
    gyr = np.asarray(gyr, dtype=float)
    periods = [(s, e) for s, e in runs(still_mask(t, gyr, acc, settings)) if t[e - 1] - t[s] >= MINIMUM_HOLD_SECONDS]
    if len(periods) < MINIMUM_TURNS + 1:
        raise CalibrationError(
            f"the gyroscope's scale needs {MINIMUM_TURNS + 1} still holds of {MINIMUM_HOLD_SECONDS:g} s with turns "
            f"between them; found {len(periods)}: hold the board still for 2 s in each of a dozen orientations"
        )
    holds = _hold_orientations(np.asarray(acc, dtype=float), np.asarray(mag, dtype=float), periods)
    steps = np.diff(t, prepend=t[0])
    turns = []
    # The bias drifts with the die's temperature: each turn uses the mean of the readings
    # in the holds on either side (the board is still there), `bias` where a hold is short.
    hold_bias = [gyr[start:end].mean(axis=0) if end - start >= 20 else np.asarray(bias) for start, end in periods]
    for index, ((_, end), (start, _)) in enumerate(itertools.pairwise(periods)):
        measured = holds[index].inv() * holds[index + 1]
        if np.degrees(measured.magnitude()) < MINIMUM_TURN_DEG:
            continue
        local_bias = 0.5 * (hold_bias[index] + hold_bias[index + 1])
        period = np.ascontiguousarray(steps[end:start], dtype=np.float32)
        turns.append(_Turn(gyr[end:start], local_bias, period, measured))
    if len(turns) < MINIMUM_TURNS:
        raise CalibrationError(
            f"the gyroscope's scale needs {MINIMUM_TURNS} turns of {MINIMUM_TURN_DEG:g}° or more between still holds; "
            f"found {len(turns)}: turn the board to a new orientation between holds"
        )
    identity = np.eye(3).ravel()
    before = _residuals(identity, turns)
    fit = least_squares(_residuals, identity, jac=_jacobian, args=(turns,), method="lm")
    singular = np.linalg.svd(fit.jac, compute_uv=False)
    condition = float(singular[0] / singular[-1]) if singular[-1] > 0 else float("inf")
    if condition > MAXIMUM_CONDITION:
        raise CalibrationError(
            f"the turns between holds went about too few axes (condition {condition:.0f}): turn the board about "
            "each of its axes (face up, on each side, nose up and down) between holds"
        )
    matrix = fit.x.reshape(3, 3)
    error = matrix - np.eye(3)
    if np.abs(error).max() > MAXIMUM_ERROR:
        raise CalibrationError(
            f"the gyroscope matrix departs {100 * np.abs(error).max():.1f} % from the identity, beyond the MPU6050's "
            "tolerances: was the board moving during the holds, or the magnetometer uncalibrated?"
        )
    off_diagonal = error - np.diag(np.diag(error))
    quality = GyroMatrixQuality(
        turns=len(turns),
        residual_before_deg=_rms_turn_deg(before),
        residual_after_deg=_rms_turn_deg(np.asarray(fit.fun)),
        condition=condition,
        scale_percent=[float(v) for v in 100 * np.diag(error)],
        cross_axis_percent=float(100 * np.abs(off_diagonal).max()),
    )
    return GyroMatrixCalibration(matrix, quality)
