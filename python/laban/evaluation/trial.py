"""A recording with optical ground truth, ready to score: what every evaluation set
(BROAD, the tyrex smartphone benchmark) gives an estimator, so that one code path
scores any estimator on any of them."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .metrics import BoolArray, FloatArray


@dataclass(frozen=True, eq=False, kw_only=True)
class Trial:
    """One recording, its sensor data in SI units and its truth in Laban's frame.

    Timing: `sampling_rate` is the recording's rate (BROAD's constant one, or the
    median of an irregular recording's); `sample_periods`, when given, holds each
    sample's own period (s since the previous sample, the first one the median), for
    recordings whose samples are not evenly spaced. `dt` is what an estimator's dt
    takes: the per-sample periods when there are any, else the constant period.
    Estimators that need a constant period (VQF) take `sample_period`.
    """

    name: str  #: e.g. "01_undisturbed_slow_rotation_A", "Guillaume_Nexus5_NoDist_AR"
    gyroscope: FloatArray  #: (N, 3) angular rate in the sensor frame, rad/s
    accelerometer: FloatArray  #: (N, 3) specific force in the sensor frame, m/s² (+g up at rest)
    magnetometer: FloatArray  #: (N, 3) magnetic field in the sensor frame, µT; NaN rows: no new sample
    truth: FloatArray  #: (N, 4) optical truth (w, x, y, z), body → North-West-Up; NaN rows not seen
    movement: BoolArray  #: (N,) samples that count for errors
    sampling_rate: float  #: Hz
    sample_periods: FloatArray | None = None  #: (N,) s per sample when the spacing is irregular
    groups: list[str] = field(default_factory=list)  #: groups the trial belongs to, general first
    description: str = ""

    @property
    def sample_period(self) -> float:
        """Time between samples, s (the median one for an irregular recording)."""
        return 1.0 / self.sampling_rate

    @property
    def samples(self) -> int:
        """Number of samples N."""
        return int(self.gyroscope.shape[0])

    @property
    def dt(self) -> FloatArray | float:
        """What an estimator's dt takes: per-sample periods (s) if any, else the constant one."""
        return self.sample_periods if self.sample_periods is not None else self.sample_period

    def __post_init__(self) -> None:
        count = self.samples
        for name, value, width in (
            ("gyroscope", self.gyroscope, 3),
            ("accelerometer", self.accelerometer, 3),
            ("magnetometer", self.magnetometer, 3),
            ("truth", self.truth, 4),
        ):
            if np.shape(value) != (count, width):
                raise ValueError(f"trial {self.name}: {name} must have shape ({count}, {width}), got {np.shape(value)}")
        if np.shape(self.movement) != (count,):
            raise ValueError(f"trial {self.name}: movement must have shape ({count},), got {np.shape(self.movement)}")
        if self.sample_periods is not None and np.shape(self.sample_periods) != (count,):
            raise ValueError(
                f"trial {self.name}: sample_periods must have shape ({count},), got {np.shape(self.sample_periods)}"
            )
