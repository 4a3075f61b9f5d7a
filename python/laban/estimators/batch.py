"""One call over whole arrays: any estimator, by name."""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from ..geometry import euler_from_quaternion
from .inputs import sensor_block
from .online import LabanFilter, SeedFilter
from .settings import EstimatorSettings, LabanFilterSettings, SeedFilterSettings, SmoothFilterSettings, settings_for

FloatArray = NDArray[np.float64]

#: The estimators, by the names the command line uses.
FILTERS: tuple[str, ...] = ("seed", "laban", "smooth")


@dataclass(frozen=True)
class Estimate:
    """An estimator's output over a recording."""

    filter: str  #: seed, laban or smooth
    quaternions: FloatArray  #: (N, 4) body → NWU (w, x, y, z)

    @functools.cached_property
    def euler(self) -> FloatArray:
        """(N, 3) roll, pitch, heading in degrees (heading true when a declination was set)."""
        return euler_from_quaternion(self.quaternions)


def estimate(
    gyr: ArrayLike,
    acc: ArrayLike,
    mag: ArrayLike | None,
    dt: ArrayLike | float,
    *,
    filter: str = "laban",
    settings: EstimatorSettings | None = None,
) -> Estimate:
    """Runs one estimator over whole arrays (units and frames as LabanFilter.run).

    Args:
        filter: ``seed``, ``laban`` (default) or ``smooth``.
        settings: that estimator's settings; None for its defaults.
    """
    chosen = settings if settings is not None else settings_for(filter)
    if filter == "smooth":
        if not isinstance(chosen, SmoothFilterSettings):
            raise TypeError(f"the smooth filter takes SmoothFilterSettings, got {type(chosen).__name__}")
        block = sensor_block(gyr, acc, mag, dt)
        out = np.empty((block.count, 4), dtype=np.float32)
        _core.smooth_filter_run(
            chosen.as_dict(), block.gyroscope, block.accelerometer, block.magnetometer, block.dt, out
        )
        quaternions = out.astype(np.float64)
    elif filter == "laban":
        if not isinstance(chosen, LabanFilterSettings):
            raise TypeError(f"the laban filter takes LabanFilterSettings, got {type(chosen).__name__}")
        quaternions = LabanFilter(chosen).run(gyr, acc, mag, dt)
    elif filter == "seed":
        if not isinstance(chosen, SeedFilterSettings):
            raise TypeError(f"the seed filter takes SeedFilterSettings, got {type(chosen).__name__}")
        quaternions = SeedFilter(chosen).run(gyr, acc, mag, dt)
    else:
        raise ValueError(f"unknown filter {filter!r}: choose one of {', '.join(FILTERS)}")
    return Estimate(filter, quaternions)
