"""Ground-truth motion: orientation, angular rate, linear acceleration and magnetic
disturbance as exact functions of time.

Orientation is built from keyframes. Between two keyframes the sensor turns about
one body axis n by an angle θ with a smooth profile s(τ) = 6τ⁵ - 15τ⁴ + 10τ³
(zero rate and zero angular acceleration at both ends):

    q(t) = q_k ⊗ exp(n θ s(τ))        ω_body(t) = n θ s'(τ) / T,   τ = (t - t_k) / T

so orientation and rate are known in closed form at any instant (the twin's
magnetometer samples on its own clock). Quaternions are body → North-West-Up;
rotations use scipy (independent of the C core that is being tested).

Scenarios of strong translation with rotation are rigid bodies given by their
geometry instead (rigid_body.py); both are a `Motion`, what the simulated chips sample.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

FloatArray = NDArray[np.float64]
#: A function of time (s, shape (M,)) returning (M, 3) values.
VectorFunction = Callable[[FloatArray], FloatArray]


def _zero(t: FloatArray) -> FloatArray:
    return np.zeros((len(t), 3))


def smootherstep(tau: FloatArray) -> tuple[FloatArray, FloatArray]:
    """s(τ) and ds/dτ of the quintic smooth step on [0, 1]."""
    tau = np.clip(tau, 0.0, 1.0)
    value = tau**3 * (10.0 - 15.0 * tau + 6.0 * tau**2)
    slope = 30.0 * tau**2 * (1.0 - tau) ** 2
    return value, slope


@dataclass(frozen=True)
class Event:
    """A named interval of a scenario (a disturbance, a burst), for evaluation."""

    kind: str
    start_s: float
    end_s: float
    detail: dict[str, object] = field(default_factory=dict)


@dataclass(frozen=True)
class MotionSamples:
    """Motion sampled at given instants."""

    t: FloatArray  #: (M,) s
    orientation: Rotation  #: body → NWU, M rotations
    angular_rate: FloatArray  #: (M, 3) rad/s, body frame
    linear_acceleration: FloatArray  #: (M, 3) m/s², Earth frame (NWU)
    disturbance: FloatArray  #: (M, 3) µT added to the Earth field, Earth frame (NWU)


class Motion(Protocol):
    """What the simulated board needs of a scenario."""

    @property
    def duration(self) -> float:
        """s, how long the scenario was built for."""
        ...

    @property
    def events(self) -> list[Event]:
        """Named intervals (turns, bursts, disturbances) for scoring them separately."""
        ...

    @property
    def parameters(self) -> dict[str, object]:
        """The scenario's drawn figures, for the truth sidecar (empty: nothing to add)."""
        ...

    def sample(self, t: FloatArray) -> MotionSamples:
        """The motion at instants t (s)."""
        ...


class Trajectory:
    """Keyframed orientation plus linear acceleration and field disturbance."""

    def __init__(self, start: Rotation) -> None:
        self._start_times: list[float] = []
        self._durations: list[float] = []
        self._starts: list[Rotation] = []
        self._rotvecs: list[FloatArray] = []
        self._current = start
        self.duration = 0.0
        self.linear_acceleration: VectorFunction = _zero
        self.disturbance: VectorFunction = _zero
        self.events: list[Event] = []
        self.parameters: dict[str, object] = {}

    @property
    def current(self) -> Rotation:
        """The orientation at the end of the keyframes so far."""
        return self._current

    def _segment(self, seconds: float, rotvec_body: FloatArray) -> Trajectory:
        if seconds <= 0:
            raise ValueError("a keyframe segment needs a positive duration")
        self._start_times.append(self.duration)
        self._durations.append(seconds)
        self._starts.append(self._current)
        self._rotvecs.append(np.asarray(rotvec_body, dtype=float))
        self._current = self._current * Rotation.from_rotvec(rotvec_body)
        self.duration += seconds
        return self

    def hold(self, seconds: float) -> Trajectory:
        """Stays still for `seconds`."""
        return self._segment(seconds, np.zeros(3))

    def turn_by(self, axis_body: FloatArray, degrees: float, seconds: float) -> Trajectory:
        """Turns about a body-frame axis by an angle in degrees."""
        axis = np.asarray(axis_body, dtype=float)
        axis = axis / np.linalg.norm(axis)
        return self._segment(seconds, axis * np.radians(degrees))

    def turn_to(self, target: Rotation, seconds: float) -> Trajectory:
        """Turns to an orientation (body → NWU) along the shortest rotation."""
        return self._segment(seconds, (self._current.inv() * target).as_rotvec())

    def sample(self, t: FloatArray) -> MotionSamples:
        """The motion at instants t (s); after the last keyframe the sensor stays still."""
        t = np.asarray(t, dtype=float)
        if not self._start_times:
            raise ValueError("a trajectory needs at least one keyframe segment")
        starts = np.asarray(self._start_times)
        index = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(starts) - 1)
        durations = np.asarray(self._durations)[index]
        rotvecs = np.asarray(self._rotvecs)[index]
        value, slope = smootherstep((t - starts[index]) / durations)
        base = Rotation.concatenate(self._starts)[index]
        orientation = base * Rotation.from_rotvec(rotvecs * value[:, None])
        rate = rotvecs * (slope / durations)[:, None]
        rate[t > self.duration] = 0.0
        return MotionSamples(t, orientation, rate, self.linear_acceleration(t), self.disturbance(t))
