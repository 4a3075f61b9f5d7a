"""Settings of the estimators, with the C core's documented defaults.

The defaults are read from the compiled core, so they cannot drift from the C
headers where each one's meaning is written (src/core/LabanFilter.h,
LabanSmoothFilter.h, LabanSeedFilter.h, LabanStillness.h); docs/estimators.md says
how each was chosen. Every setting is in user units: s, degrees, °/s, %, m/s².
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from .. import _core
from ..stillness import StillnessSettings


def _decimal(value: float) -> float:
    """A float32 default as the decimal it was written as (0.01, not 0.009999999776)."""
    return float(f"{value:.7g}")


_LABAN = {name: _decimal(value) for name, value in _core.laban_filter_default_settings().items()}
_SMOOTH = {name: _decimal(value) for name, value in _core.smooth_filter_default_settings().items()}
_SEED = _core.seed_filter_default_settings()
#: The rest detector's settings are one nested dataclass; the core's binding keys them "rest_*".
_REST_PREFIX = "rest_"
_REST_NAMES = tuple(f.name for f in dataclasses.fields(StillnessSettings))
#: The smoother's own settings (the rest are its causal pass's).
_SMOOTH_ONLY = tuple(name for name in _SMOOTH if name not in _LABAN)


@dataclass(frozen=True)
class LabanFilterSettings:
    """Settings of the ``laban`` estimator (LabanFilterSettings in src/core/LabanFilter.h,
    where each one's meaning and default is written), in user units."""

    accel_time_constant: float = _LABAN["accel_time_constant"]  #: s, accelerometer low-pass in the inertial frame
    mag_time_constant: float = _LABAN["mag_time_constant"]  #: s, heading correction in motion
    rest_mag_time_constant: float = _LABAN["rest_mag_time_constant"]  #: s, heading correction at rest
    heading_error_limit: float = _LABAN["heading_error_limit"]  #: degrees, largest heading error a field pulls with
    mag_tolerance: float = _LABAN["mag_tolerance"]  #: %, change of the levelled field that is no disturbance
    first_field_time: float = _LABAN["first_field_time"]  #: s a steady field needs to become the first reference
    new_field_time: float = _LABAN["new_field_time"]  #: s a steady disturbed field needs to replace it
    field_proof_turn: float = _LABAN["field_proof_turn"]  #: degrees the body must turn meanwhile
    bias_uncertainty: float = _LABAN["bias_uncertainty"]  #: °/s, gyro bias uncertainty before any rest
    bias_instability: float = _LABAN["bias_instability"]  #: °/s/√s, bias random walk
    bias_measurement_noise: float = _LABAN["bias_measurement_noise"]  #: °/s·√s, noise of the corrections' drift
    bias_innovation_limit: float = _LABAN["bias_innovation_limit"]  #: °/s, largest bias error one block reports
    bias_push_scale: float = _LABAN["bias_push_scale"]  #: m/s², push at which the accelerometer's word counts half
    rest_bias_time_constant: float = _LABAN["rest_bias_time_constant"]  #: s, bias followed at rest
    correction_interval: float = _LABAN["correction_interval"]  #: s between corrections
    declination: float = _LABAN["declination"]  #: degrees east; heading is then true
    rest: StillnessSettings = field(default_factory=StillnessSettings)  #: rest detection

    def as_dict(self) -> dict[str, float]:
        """The settings keyed as the C core's binding expects them (rest ones prefixed "rest_")."""
        values = {f.name: float(getattr(self, f.name)) for f in dataclasses.fields(self) if f.name != "rest"}
        values.update({_REST_PREFIX + name: float(getattr(self.rest, name)) for name in _REST_NAMES})
        return values


@dataclass(frozen=True)
class SmoothFilterSettings:
    """Settings of the ``smooth`` estimator (LabanSmoothFilterSettings in src/core/LabanSmoothFilter.h)."""

    estimator: LabanFilterSettings = field(default_factory=LabanFilterSettings)  #: the causal pass
    heading_time_constant: float = _SMOOTH["heading_time_constant"]  #: s, each side of the heading window
    scatter_time_constant: float = _SMOOTH["scatter_time_constant"]  #: s, heading scatter for the weights
    heading_floor: float = _SMOOTH["heading_floor"]  #: degrees, heading error no averaging removes
    level_time_constant: float = _SMOOTH["level_time_constant"]  #: s, the zero-phase accelerometer filter
    gyro_scale_uncertainty: float = _SMOOTH["gyro_scale_uncertainty"]  #: relative, prior of the gyro scale error
    gyro_bias_uncertainty: float = _SMOOTH["gyro_bias_uncertainty"]  #: °/s, prior of the residual gyro bias
    mag_latency_uncertainty: float = _SMOOTH["mag_latency_uncertainty"]  #: s, prior of the magnetometer's latency
    residual_correlation_time: float = _SMOOTH["residual_correlation_time"]  #: s, heading residuals' correlation
    rate_error_time: float = _SMOOTH["rate_error_time"]  #: s, heading error per rotation rate

    @property
    def declination(self) -> float:
        """Degrees east (the causal pass's)."""
        return self.estimator.declination

    def as_dict(self) -> dict[str, float]:
        values = self.estimator.as_dict()
        for name in _SMOOTH_ONLY:
            values[name] = float(getattr(self, name))
        return values


@dataclass(frozen=True)
class SeedNoise:
    """Noise of one angle's kalman2 filter: q1 = angle_noise²·dt, q2 = rate_noise²·dt."""

    angle_noise: float  #: °/√s
    rate_noise: float  #: °/s/√s
    r: float  #: deg², the measurement's variance

    def as_tuple(self) -> tuple[float, float, float]:
        return (float(self.angle_noise), float(self.rate_noise), float(self.r))


@dataclass(frozen=True)
class SeedFilterSettings:
    """Settings of the ``seed`` estimator (LabanSeedFilterSettings)."""

    tilt: SeedNoise = field(default_factory=lambda: SeedNoise(*_SEED[0]))  #: roll and pitch
    heading: SeedNoise = field(default_factory=lambda: SeedNoise(*_SEED[1]))  #: heading
    declination: float = _SEED[2]  #: degrees east


EstimatorSettings = LabanFilterSettings | SmoothFilterSettings | SeedFilterSettings


def settings_for(filter_name: str, declination: float = 0.0) -> EstimatorSettings:
    """The default settings of an estimator (``seed``, ``laban`` or ``smooth``) with a declination."""
    if filter_name == "laban":
        return LabanFilterSettings(declination=declination)
    if filter_name == "smooth":
        return SmoothFilterSettings(estimator=LabanFilterSettings(declination=declination))
    if filter_name == "seed":
        return SeedFilterSettings(declination=declination)
    raise ValueError(f"unknown filter {filter_name!r}: choose seed, laban or smooth")
