"""Estimators that keep their state between calls: per sample or per block of samples.

Each call hands its whole block to the C core (one call, not one per sample); a
block of one sample is the per-sample use. ``copy()`` saves the state (a plain C
struct); continuing from a copy gives exactly what one longer call would have.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from ..geometry import euler_from_quaternion
from .inputs import SensorBlock, sensor_block
from .settings import LabanFilterSettings, SeedFilterSettings

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Diagnostics:
    """What the ``laban`` estimator knows about its inputs after the last sample."""

    initialised: bool  #: the first accelerometer reading has been seen
    still: bool  #: at rest: the gyro bias follows the gyroscope
    magnetometer_disturbed: bool  #: the last field reading was rejected as disturbed
    field_proven: bool  #: a reference field has been proven by turning the body
    field_reference: float  #: µT, the field magnitude taken as undisturbed
    dip_reference: float  #: degrees, its dip
    gyro_bias: tuple[float, float, float]  #: rad/s, body frame (the gyroscope's unit)
    bias_uncertainty: float  #: °/s, one standard deviation


class _Filter(ABC):
    """Shared block handling: input checks, output arrays, Euler angles."""

    _core_filter: _core.LabanFilter | _core.SeedFilter

    def run(self, gyr: ArrayLike, acc: ArrayLike, mag: ArrayLike | None, dt: ArrayLike | float) -> FloatArray:
        """Runs over a block of samples; returns (N, 4) body → NWU quaternions (w, x, y, z).

        Args:
            gyr: (N, 3) gyroscope, rad/s, body frame, calibrated.
            acc: (N, 3) accelerometer, m/s², body frame, calibrated.
            mag: (N, 3) magnetometer, µT, body frame, calibrated, NaN rows where there is
                no new reading; None when there is no magnetometer.
            dt: s from the previous sample to each sample: one value or (N,).
        """
        block = sensor_block(gyr, acc, mag, dt)
        return self._run(block)

    def update(self, gyr: ArrayLike, acc: ArrayLike, mag: ArrayLike | None, dt: float) -> FloatArray:
        """One sample ((3,) arrays, dt in s); returns its (4,) quaternion."""
        field = None if mag is None else np.reshape(mag, (1, 3))
        quaternions = self.run(np.reshape(gyr, (1, 3)), np.reshape(acc, (1, 3)), field, dt)
        return np.asarray(quaternions[0], dtype=np.float64)

    def _run(self, block: SensorBlock) -> FloatArray:
        out = np.empty((block.count, 4), dtype=np.float32)
        self._core_filter.run(block.gyroscope, block.accelerometer, block.magnetometer, block.dt, out)
        return out.astype(np.float64)

    @property
    def euler(self) -> FloatArray:
        """(3,) roll, pitch, heading in degrees of the current state."""
        return euler_from_quaternion(self.quaternion)

    @property
    @abstractmethod
    def quaternion(self) -> FloatArray:
        """(4,) body → NWU quaternion of the current state."""


class LabanFilter(_Filter):
    """The ``laban`` estimator (LabanFilter in the C core), state kept between calls."""

    def __init__(self, settings: LabanFilterSettings | None = None) -> None:
        self.settings = settings or LabanFilterSettings()
        self._core_filter: _core.LabanFilter = _core.LabanFilter(self.settings.as_dict())

    def copy(self) -> LabanFilter:
        """An independent copy of the estimator and its state (save/restore)."""
        twin = LabanFilter.__new__(LabanFilter)
        twin.settings = self.settings
        twin._core_filter = self._core_filter.copy()
        return twin

    @property
    def quaternion(self) -> FloatArray:
        return np.array(self._core_filter.quaternion(), dtype=np.float64)

    @property
    def diagnostics(self) -> Diagnostics:
        return Diagnostics(*self._core_filter.diagnostics())


class SeedFilter(_Filter):
    """The ``seed`` estimator (LabanSeedFilter): kalman2 on roll, pitch and heading."""

    def __init__(self, settings: SeedFilterSettings | None = None) -> None:
        self.settings = settings or SeedFilterSettings()
        s = self.settings
        self._core_filter: _core.SeedFilter = _core.SeedFilter(
            s.tilt.as_tuple(), s.heading.as_tuple(), float(s.declination)
        )

    def copy(self) -> SeedFilter:
        """An independent copy of the estimator and its state (save/restore)."""
        twin = SeedFilter.__new__(SeedFilter)
        twin.settings = self.settings
        twin._core_filter = self._core_filter.copy()
        return twin

    @property
    def quaternion(self) -> FloatArray:
        roll, pitch, heading = self._core_filter.euler()
        return np.array(_core.quaternion_from_euler(roll, pitch, heading), dtype=np.float64)

    @property
    def euler(self) -> FloatArray:
        return np.array(self._core_filter.euler(), dtype=np.float64)
