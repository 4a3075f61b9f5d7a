"""Still periods of a recording, found by the C core's stillness detector."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from . import _arrays, _core

FloatArray = NDArray[np.float64]

#: The core's defaults, as the decimals they were written as (float32 → 7 digits).
_DEFAULTS = tuple(float(f"{value:.7g}") for value in _core.stillness_default_settings())


@dataclass(frozen=True)
class StillnessSettings:
    """Rest detection (LabanStillness, src/core/LabanStillness.h): the calibration's still
    periods and the ``laban`` estimator's rests. User units, defaults from the core."""

    gyro_threshold: float = float(_DEFAULTS[0])  #: °/s, RMS deviation from the moving mean
    accel_threshold: float = float(_DEFAULTS[1])  #: m/s², RMS deviation from the moving mean
    maximum_tilt: float = float(_DEFAULTS[2])  #: degrees, drift of the gravity direction
    time_constant: float = float(_DEFAULTS[3])  #: s, of the moving means
    minimum_duration: float = float(_DEFAULTS[4])  #: s quiet before the sensor counts as still
    maximum_rate_change: float = float(_DEFAULTS[5])  #: °/s, drift of the gyroscope's mean


def still_mask(
    t: FloatArray, gyr: FloatArray, acc: FloatArray, settings: StillnessSettings | None = None
) -> NDArray[np.bool_]:
    """True on samples where the sensor is held still.

    The detector looks back over its time constant, so the last samples of a still
    period (where motion has started but the spread has not yet risen) are removed:
    each still run is shortened at its end by one time constant.
    """
    settings = settings or StillnessSettings()
    gyro, _ = _arrays.rows3("gyr", gyr, "rad/s")
    accel, _ = _arrays.rows3("acc", acc, "m/s²")
    dt = _arrays.vector("dt", np.diff(np.asarray(t, dtype=float), prepend=t[0]), "s")
    still = np.empty(len(gyro), dtype=np.uint8)
    _core.stillness_run(
        gyro,
        accel,
        dt,
        settings.gyro_threshold,
        settings.accel_threshold,
        settings.maximum_tilt,
        settings.time_constant,
        settings.minimum_duration,
        settings.maximum_rate_change,
        still,
    )
    mask = still.astype(bool)
    for start, end in runs(mask):
        cut = np.searchsorted(t, t[end - 1] - settings.time_constant, side="right")
        mask[max(start, cut) : end] = False
    return mask


def runs(mask: NDArray[np.bool_]) -> list[tuple[int, int]]:
    """(start, end) index pairs of the True runs in a mask (end exclusive)."""
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(edges == 1).tolist(), np.flatnonzero(edges == -1).tolist(), strict=True))
