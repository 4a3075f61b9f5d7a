"""Motion of a rigid body given by its geometry: the sensor's position p(t) in
North-West-Up (m) as a jet, so that the linear acceleration is exactly p''(t), and
its orientation as a chain of rotations

    R(t) = F_1 F_2 ... F_n        (body → NWU)

where each factor F_i is either constant or a turn exp(n_i α_i(t)) about a constant
axis n_i by an angle jet α_i(t). The body-frame angular rate is then exact:

    ω_body = Σ_i S_iᵀ n_i α_i'(t),    S_i = F_i+1 ... F_n

(Rᵀ Ṙ = Σ S_iᵀ [n_i α_i']× S_i). The same chain turns a lever arm with its
derivatives (Jet.turned), so a sensor away from the point a body turns about feels
the tangential and centripetal accelerations of that arm.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from .jets import Jet
from .motion import Event, FloatArray, MotionSamples

X_AXIS = np.array([1.0, 0.0, 0.0])
Y_AXIS = np.array([0.0, 1.0, 0.0])
Z_AXIS = np.array([0.0, 0.0, 1.0])

#: Instants evaluated at once by RigidBodyMotion.sample (bounds the memory of long runs).
CHUNK = 50_000


@dataclass(frozen=True)
class AxisTurn:
    """exp(n α(t)): a turn by an angle jet α (rad) about a unit axis n, constant (3,) or
    constant on each instant's piece of the motion (M, 3)."""

    axis: FloatArray
    angle: Jet

    def rotation(self) -> Rotation:
        return Rotation.from_rotvec(self.angle.value[:, None] * self.axis)


class RotationChain:
    """R(t) = F_1 ... F_n at M instants, each factor a Rotation (one, or one per
    instant, constant in time) or an AxisTurn."""

    def __init__(self, factors: Sequence[Rotation | AxisTurn], count: int) -> None:
        self.factors = list(factors)
        self.count = count

    def evaluate(self) -> tuple[Rotation, FloatArray]:
        """The orientation (body → NWU) and the body-frame angular rate (M, 3), rad/s."""
        product = Rotation.identity(self.count)
        rate = np.zeros((self.count, 3))
        for factor in reversed(self.factors):
            if isinstance(factor, AxisTurn):
                rate += product.inv().apply(factor.axis * factor.angle.first[:, None])
                factor = factor.rotation()
            product = factor * product
        return product, rate

    def apply(self, vector: Jet) -> Jet:
        """R(t) v(t) with its first two time derivatives, for a vector jet v given in the
        frame the chain turns (e.g. a lever arm in the body frame)."""
        for factor in reversed(self.factors):
            if isinstance(factor, AxisTurn):
                vector = vector.turned(factor.axis, factor.angle)
            else:
                vector = vector.rotated(factor)
        return vector


@dataclass(frozen=True)
class Pose:
    """Where the sensor is and how it is turned, at M instants."""

    attitude: RotationChain  #: body → NWU
    position: Jet  #: (M, 3) m, NWU, with velocity (m/s) and acceleration (m/s²)


@dataclass
class RigidBodyMotion:
    """A scenario's motion from a pose function of time (s): what the simulated chips
    sample (orientation, body rate, p'' as the linear acceleration; no field
    disturbance), plus the position and velocity for checking it."""

    pose: Callable[[FloatArray], Pose]
    duration: float  #: s, the motion is defined (and bounded) up to here
    events: list[Event] = field(default_factory=list)
    parameters: dict[str, object] = field(default_factory=dict)  #: every drawn figure, for the truth sidecar

    def sample(self, t: FloatArray) -> MotionSamples:
        """The motion at instants t (s)."""
        t = np.asarray(t, dtype=float)
        orientations, rates, accelerations = [], [], []
        for start in range(0, max(len(t), 1), CHUNK):
            pose = self.pose(t[start : start + CHUNK])
            orientation, rate = pose.attitude.evaluate()
            orientations.append(orientation)
            rates.append(rate)
            accelerations.append(pose.position.second)
        rate = np.concatenate(rates)
        return MotionSamples(
            t, Rotation.concatenate(orientations), rate, np.concatenate(accelerations), np.zeros_like(rate)
        )

    def kinematics(self, t: FloatArray) -> Jet:
        """Position (m), velocity (m/s) and acceleration (m/s²) of the sensor, NWU."""
        return self.pose(np.asarray(t, dtype=float)).position
