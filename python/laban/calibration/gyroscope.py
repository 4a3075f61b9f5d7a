"""Gyroscope bias from a still period: found, not assumed."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..stillness import StillnessSettings, runs, still_mask
from .errors import CalibrationError

FloatArray = NDArray[np.float64]

#: A bias is averaged over at least this long a still period, s.
MINIMUM_STILL_SECONDS = 2.0
#: The MPU6050's largest initial offset (datasheet ZRO tolerance ±20 °/s), with margin.
MAXIMUM_BIAS_DPS = 25.0
#: A still period whose magnetometer direction turns by more than this was a slow turn, degrees.
MAXIMUM_FIELD_TURN_DEG = 1.0


@dataclass(frozen=True)
class GyroscopeQuality:
    still_seconds: float  #: length of the period averaged
    start_s: float  #: when it started
    samples: int
    noise_dps: float  #: standard deviation of the readings in it, °/s (norm over axes)
    still_periods: int  #: still periods found in the log
    field_turn_deg: float | None = None  #: how far the magnetometer direction turned during it
    warnings: list[str] = field(default_factory=list)

    def as_dict(self) -> dict[str, object]:
        return dict(self.__dict__)


@dataclass(frozen=True)
class GyroscopeCalibration:
    bias: FloatArray  #: (3,) rad/s, body frame; subtract from readings
    temperature_c: float | None  #: die temperature while it was measured
    quality: GyroscopeQuality


def _field_turn(mag: FloatArray) -> float | None:
    present = mag[np.all(np.isfinite(mag), axis=1)]
    if len(present) < 20:
        return None
    tenth = max(len(present) // 10, 5)
    first = present[:tenth].mean(axis=0)
    last = present[-tenth:].mean(axis=0)
    cosine = np.dot(first, last) / (np.linalg.norm(first) * np.linalg.norm(last))
    return float(np.degrees(np.arccos(np.clip(cosine, -1.0, 1.0))))


def calibrate_gyroscope(
    t: FloatArray,
    gyr: FloatArray,
    acc: FloatArray,
    mag: FloatArray | None = None,
    temperature: FloatArray | None = None,
    settings: StillnessSettings | None = None,
) -> GyroscopeCalibration:
    """The gyro bias: the mean reading over the longest still period.

    Raises:
        CalibrationError: no still period of MINIMUM_STILL_SECONDS, a slow turn seen by
            the magnetometer, or a bias beyond the chip's tolerance.
    """
    t = np.asarray(t, dtype=float)
    mask = still_mask(t, gyr, acc, settings)
    periods = runs(mask)
    lengths = [t[end - 1] - t[start] for start, end in periods]
    if not periods or max(lengths) < MINIMUM_STILL_SECONDS:
        longest = max(lengths, default=0.0)
        raise CalibrationError(
            f"the sensor moved: no still period of {MINIMUM_STILL_SECONDS:g} s was found (the longest was "
            f"{longest:.1f} s); put it down on a steady surface and keep it still for 5 s, then record again"
        )
    best = int(np.argmax(lengths))
    start, end = periods[best]
    readings = np.asarray(gyr, dtype=float)[start:end]
    bias = readings.mean(axis=0)
    warnings: list[str] = []
    turn = _field_turn(np.asarray(mag, dtype=float)[start:end]) if mag is not None else None
    if turn is not None and turn > MAXIMUM_FIELD_TURN_DEG:
        raise CalibrationError(
            f"the gyro looked still from t = {t[start]:.1f} s to {t[end - 1]:.1f} s but the magnetometer turned "
            f"{turn:.1f}° meanwhile (a slow steady turn): keep the sensor still, then record again"
        )
    if np.degrees(np.abs(bias)).max() > MAXIMUM_BIAS_DPS:
        raise CalibrationError(
            f"the bias {np.round(np.degrees(bias), 2)} °/s is beyond the MPU6050's ±20 °/s: was the sensor turning? "
            "(or the gyro range in the log's metadata is wrong)"
        )
    temperature_c = None
    if temperature is not None:
        temperature_c = float(np.nanmean(np.asarray(temperature, dtype=float)[start:end]))
    quality = GyroscopeQuality(
        still_seconds=float(lengths[best]),
        start_s=float(t[start]),
        samples=end - start,
        noise_dps=float(np.degrees(np.linalg.norm(readings.std(axis=0)))),
        still_periods=len(periods),
        field_turn_deg=turn,
        warnings=warnings,
    )
    return GyroscopeCalibration(bias, temperature_c, quality)
