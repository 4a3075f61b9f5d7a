"""Orientation estimators over the C core: ``seed`` (the seed's three kalman2 filters),
``laban`` (the default, causal, quaternion-based) and ``smooth`` (offline, whole
recordings).

Inputs are body-frame arrays: gyroscope rad/s, accelerometer m/s², magnetometer µT
(NaN rows where the magnetometer has no new sample); outputs are body → Earth (NWU)
quaternions (w, x, y, z) and roll, pitch, heading in degrees.

Each estimator has one name everywhere: ``laban`` on the command line, ``LabanFilter``
and ``LabanFilterSettings`` here, ``LabanFilter`` in the C core; ``seed``: ``SeedFilter``,
``LabanSeedFilter``; ``smooth``: ``SmoothFilterSettings``, ``LabanSmoothFilter``.
Arrays come in one order everywhere: gyroscope, accelerometer, magnetometer, dt.

Online use (per sample or per block, state kept between calls)::

    f = LabanFilter(LabanFilterSettings(declination=-1.7))
    q = f.update(gyr, acc, mag, dt)

Batch use over whole arrays::

    result = estimate(gyr, acc, mag, dt, filter="smooth")
"""

from .batch import FILTERS, Estimate, estimate
from .online import Diagnostics, LabanFilter, SeedFilter
from .settings import LabanFilterSettings, SeedFilterSettings, SeedNoise, SmoothFilterSettings, settings_for

__all__ = [
    "FILTERS",
    "Diagnostics",
    "Estimate",
    "LabanFilter",
    "LabanFilterSettings",
    "SeedFilter",
    "SeedFilterSettings",
    "SeedNoise",
    "SmoothFilterSettings",
    "estimate",
    "settings_for",
]
