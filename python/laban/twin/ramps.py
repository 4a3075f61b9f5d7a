"""A quantity whose rate of change holds or ramps between set values: a heading (rad)
and its yaw rate (rad/s), a speed (m/s) and its acceleration (m/s²).

The rate r(t) is built from t = 0 as a sequence of pieces; over a piece of T seconds
it moves from r_k to r_k+1 by the septic smooth step s(τ), τ = (t - t_k)/T:

    r(t) = r_k + (r_k+1 - r_k) s(τ)
    x(t) = x_k + r_k (t - t_k) + (r_k+1 - r_k) T ∫s(τ)      x_k+1 = x_k + T (r_k + r_k+1)/2

(a hold is a piece with r_k+1 = r_k). Both are polynomials of t on each piece, with
derivatives in closed form; before t = 0 and after the last piece the rate holds.
"""

from __future__ import annotations

import numpy as np

from .jets import Jet, septic_step
from .motion import FloatArray


class RampedRate:
    """x(t) and its rate r(t) = dx/dt, appended piece by piece (see the module's formulas)."""

    def __init__(self, start_value: float = 0.0, start_rate: float = 0.0) -> None:
        self._starts: list[float] = []
        self._seconds: list[float] = []
        self._from_rates: list[float] = []
        self._to_rates: list[float] = []
        self._start_values: list[float] = []
        self.duration = 0.0  #: s, the end of the last piece
        self.value_at_end = float(start_value)  #: x at `duration`
        self.rate_at_end = float(start_rate)  #: r at `duration`

    def ramp_to(self, rate: float, seconds: float) -> RampedRate:
        """Moves the rate to `rate` (the value's unit per second) over `seconds` (s)."""
        if not seconds > 0:
            raise ValueError(f"a ramp needs a positive duration, got {seconds} s")
        self._starts.append(self.duration)
        self._seconds.append(float(seconds))
        self._from_rates.append(self.rate_at_end)
        self._to_rates.append(float(rate))
        self._start_values.append(self.value_at_end)
        self.value_at_end += seconds * (self.rate_at_end + rate) / 2.0
        self.rate_at_end = float(rate)
        self.duration += seconds
        return self

    def hold(self, seconds: float) -> RampedRate:
        """Keeps the rate for `seconds` (s)."""
        return self.ramp_to(self.rate_at_end, seconds)

    @property
    def knots(self) -> FloatArray:
        """The pieces' boundaries (s), from 0 to `duration`: x is a polynomial between two."""
        return np.array([*self._starts, self.duration])

    def _pieces(self, t: FloatArray) -> tuple[FloatArray, ...]:
        if not self._starts:
            raise ValueError("a ramped rate needs at least one piece")
        t = np.asarray(t, dtype=float)
        starts = np.asarray(self._starts)
        index = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(starts) - 1)
        seconds = np.asarray(self._seconds)[index]
        elapsed = t - starts[index]
        change = (np.asarray(self._to_rates) - np.asarray(self._from_rates))[index]
        return elapsed, seconds, np.asarray(self._from_rates)[index], change, np.asarray(self._start_values)[index]

    def value(self, t: FloatArray) -> Jet:
        """x, r and dr/dt at instants t (s)."""
        elapsed, seconds, start_rate, change, start_value = self._pieces(t)
        integral, step, slope, _ = septic_step(elapsed / seconds)
        return Jet(
            start_value + start_rate * elapsed + change * seconds * integral,
            start_rate + change * step,
            change * slope / seconds,
        )

    def rate(self, t: FloatArray) -> Jet:
        """r, dr/dt and d²r/dt² at instants t (s)."""
        elapsed, seconds, start_rate, change, _ = self._pieces(t)
        _, step, slope, curvature = septic_step(elapsed / seconds)
        return Jet(start_rate + change * step, change * slope / seconds, change * curvature / seconds**2)
