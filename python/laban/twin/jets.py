"""Functions of time carried with their first two time derivatives ("jets").

A jet holds x(t), dx/dt and d²x/dt² at M instants and propagates them exactly through
sums, products, sines and rotations by the product and chain rules:

    (f g)'' = f'' g + 2 f' g' + f g''        sin(f)'' = cos(f) f'' - sin(f) f'²

so a position built from angles, lever arms and oscillations has its acceleration in
closed form (no numerical differentiation). A scalar jet's arrays are (M,), a vector
jet's (M, 3); the units are the quantity's, per second and per second squared
(m, m/s, m/s²; rad, rad/s, rad/s²).

The smooth step used for ramps and envelopes is the septic one,
s(τ) = 35τ⁴ - 84τ⁵ + 70τ⁶ - 20τ⁷ on [0, 1]: its first three derivatives vanish at both
ends, so a rate that ramps with it has a continuous second derivative and an angle
proportional to that rate (a car's roll in a turn) a continuous angular acceleration.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.spatial.transform import Rotation

from .motion import FloatArray


def _array(value: ArrayLike) -> FloatArray:
    return np.asarray(value, dtype=float)


def _widen(a: FloatArray, b: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Lets a scalar series (M,) multiply a vector series (M, 3)."""
    if a.ndim == 1 and b.ndim == 2:
        return a[:, None], b
    if a.ndim == 2 and b.ndim == 1:
        return a, b[:, None]
    return a, b


@dataclass(frozen=True)
class Jet:
    """x, dx/dt and d²x/dt² at M instants: (M,) for a scalar, (M, 3) for a vector."""

    value: FloatArray
    first: FloatArray  #: dx/dt, the value's unit per second
    second: FloatArray  #: d²x/dt², the value's unit per second squared

    @classmethod
    def time(cls, t: ArrayLike) -> Jet:
        """The time itself (s): value t, rate 1, no curvature."""
        t = _array(t)
        return cls(t, np.ones_like(t), np.zeros_like(t))

    @classmethod
    def constant(cls, value: ArrayLike, count: int) -> Jet:
        """A constant scalar (shape ()) or vector (shape (3,)) repeated at `count` instants."""
        value = np.broadcast_to(_array(value), (count, *np.shape(value))).copy()
        return cls(value, np.zeros_like(value), np.zeros_like(value))

    @classmethod
    def stack(cls, x: Jet, y: Jet, z: Jet) -> Jet:
        """A vector jet from three scalar jets."""
        return cls(
            np.column_stack([x.value, y.value, z.value]),
            np.column_stack([x.first, y.first, z.first]),
            np.column_stack([x.second, y.second, z.second]),
        )

    def __len__(self) -> int:
        return len(self.value)

    def component(self, axis: int) -> Jet:
        """One coordinate of a vector jet."""
        return Jet(self.value[:, axis], self.first[:, axis], self.second[:, axis])

    def _linear(self, operate: Callable[[FloatArray], FloatArray]) -> Jet:
        return Jet(operate(self.value), operate(self.first), operate(self.second))

    def __add__(self, other: Jet | float | FloatArray) -> Jet:
        if isinstance(other, Jet):
            return Jet(self.value + other.value, self.first + other.first, self.second + other.second)
        return Jet(self.value + _array(other), self.first, self.second)

    __radd__ = __add__

    def __neg__(self) -> Jet:
        return Jet(-self.value, -self.first, -self.second)

    def __sub__(self, other: Jet | float | FloatArray) -> Jet:
        return self + (-other)

    def __rsub__(self, other: Jet | float | FloatArray) -> Jet:
        return (-self) + other

    def __mul__(self, other: Jet | float | FloatArray) -> Jet:
        """Product with a jet (product rule) or with a constant: a number, or one number per
        instant (M,) that scales a scalar or a vector jet."""
        if not isinstance(other, Jet):
            factor = _array(other)
            if factor.ndim == 1 and self.value.ndim == 2:
                factor = factor[:, None]
            return self._linear(lambda values: values * factor)
        a, b = _widen(self.value, other.value)
        a1, b1 = _widen(self.first, other.first)
        a2, b2 = _widen(self.second, other.second)
        return Jet(a * b, a1 * b + a * b1, a2 * b + 2.0 * a1 * b1 + a * b2)

    __rmul__ = __mul__

    def sin(self) -> Jet:
        """sin of a scalar jet (radians)."""
        sine, cosine = np.sin(self.value), np.cos(self.value)
        return Jet(sine, cosine * self.first, cosine * self.second - sine * self.first**2)

    def cos(self) -> Jet:
        """cos of a scalar jet (radians)."""
        sine, cosine = np.sin(self.value), np.cos(self.value)
        return Jet(cosine, -sine * self.first, -sine * self.second - cosine * self.first**2)

    def along(self, direction: ArrayLike) -> Jet:
        """A scalar jet times a constant direction (3,) or per-instant directions (M, 3)."""
        direction = _array(direction)
        return Jet(self.value[:, None] * direction, self.first[:, None] * direction, self.second[:, None] * direction)

    def rotated(self, rotation: Rotation) -> Jet:
        """A vector jet turned by a constant rotation (one, or one per instant)."""
        return self._linear(rotation.apply)

    def turned(self, axis: ArrayLike, angle: Jet) -> Jet:
        """A vector jet turned about a constant unit axis (3,) or (M, 3) by an angle jet
        (rad), by Rodrigues' formula v cos α + (n × v) sin α + n (n·v)(1 - cos α)."""
        axis = _array(axis)
        across = self._linear(lambda values: np.cross(axis, values))
        parallel = self._linear(lambda values: axis * np.sum(axis * values, axis=-1, keepdims=True))
        cosine = angle.cos()
        return self * cosine + across * angle.sin() + parallel * (1.0 - cosine)


def sine_wave(t: FloatArray, amplitude: ArrayLike, frequency_hz: ArrayLike, phase: ArrayLike) -> Jet:
    """A sin(2π f t + φ) as a scalar jet; amplitude, f (Hz) and φ (rad) constant or per instant."""
    return (Jet.time(t) * (2.0 * np.pi * _array(frequency_hz)) + _array(phase)).sin() * _array(amplitude)


def septic_step(tau: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """∫s, s, ds/dτ and d²s/dτ² of the septic smooth step at τ (clipped to [0, 1]; ∫s
    continues with slope 1 beyond τ = 1, where ∫s = τ - 1/2)."""
    u = np.clip(tau, 0.0, 1.0)
    integral = u**5 * (7.0 - 14.0 * u + 10.0 * u**2 - 2.5 * u**3) + np.maximum(tau - 1.0, 0.0)
    value = u**4 * (35.0 - 84.0 * u + 70.0 * u**2 - 20.0 * u**3)
    slope = 140.0 * u**3 * (1.0 - u) ** 3
    curvature = 420.0 * u**2 * (1.0 - u) ** 2 * (1.0 - 2.0 * u)
    return integral, value, slope, curvature


def smooth_step(t: FloatArray, start: ArrayLike, seconds: ArrayLike) -> Jet:
    """0 before `start`, 1 after `start + seconds`, the septic step between (scalar jet)."""
    seconds = _array(seconds)
    _, value, slope, curvature = septic_step((_array(t) - _array(start)) / seconds)
    return Jet(value, slope / seconds, curvature / seconds**2)


def envelope(t: FloatArray, start: ArrayLike, end: ArrayLike, ramp_seconds: ArrayLike) -> Jet:
    """1 on [start, end], 0 outside [start - ramp, end + ramp], septic ramps between (s)."""
    ramp = _array(ramp_seconds)
    return smooth_step(t, _array(start) - ramp, ramp) - smooth_step(t, end, ramp)
