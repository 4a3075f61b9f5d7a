"""Travel over the ground: a point that moves on the horizontal plane of North-West-Up
with a heading ψ(t) (rad, the yaw: counter-clockwise from north, so a left turn has
ψ' > 0) and a speed v(t) (m/s) along it, both ramped profiles (ramps.py):

    velocity      v (cos ψ, sin ψ, 0)
    acceleration  v' (cos ψ, sin ψ, 0) + v ψ' (-sin ψ, cos ψ, 0)      (|centripetal| = v ψ')

Velocity and acceleration are exact. The position is the velocity's integral by
8-point Gauss-Legendre quadrature over spans of at most 0.05 s that each lie inside
one piece of both profiles (where the integrand is analytic), so its error is at the
level of floating-point rounding (below a micrometre over an hour of travel).

A `Route` builds the two profiles together, leg by leg, and records the held turns
and accelerations as events. A lap of N identical legs, each ending in a turn of
360°/N, ends where it began with the heading it began with (the N leg displacements
are one vector turned by 360°/N each time, and sum to zero), so laps of any size
and sense chain without drifting away: the path stays bounded.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .jets import Jet
from .motion import Event, FloatArray
from .ramps import RampedRate

#: The longest quadrature span, s.
SPAN_S = 0.05
_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(8)


class PlanarPath:
    """The position, velocity and acceleration (NWU, m, m/s, m/s²) of a point travelling
    with a heading and a speed profile (see the module's formulas)."""

    def __init__(self, heading: RampedRate, speed: RampedRate, start_m: tuple[float, float] = (0.0, 0.0)) -> None:
        self.heading = heading  #: ψ (rad) with its rate ψ' (rad/s)
        self.speed = speed  #: v (m/s) with its rate v' (m/s²)
        self.start_m = start_m
        self.duration = max(heading.duration, speed.duration)
        knots = np.union1d(heading.knots, speed.knots)
        spans = np.maximum(1, np.ceil(np.diff(knots) / SPAN_S)).astype(int)
        self._knots = np.concatenate(
            [np.linspace(a, b, n, endpoint=False) for a, b, n in zip(knots[:-1], knots[1:], spans, strict=True)]
            + [knots[-1:]]
        )
        steps = self._integral(self._knots[:-1], np.diff(self._knots))
        self._positions = np.vstack([np.zeros((1, 2)), np.cumsum(steps, axis=0)]) + np.asarray(start_m)

    def _planar_velocity(self, t: FloatArray) -> FloatArray:
        heading = self.heading.value(t).value
        speed = self.speed.value(t).value
        return np.stack([speed * np.cos(heading), speed * np.sin(heading)], axis=-1)

    def _integral(self, start: FloatArray, seconds: FloatArray) -> FloatArray:
        """∫ velocity over [start, start + seconds] (each span inside one piece)."""
        nodes = start[:, None] + seconds[:, None] * (_NODES[None, :] + 1.0) / 2.0
        velocity = self._planar_velocity(nodes.ravel()).reshape(len(start), len(_NODES), 2)
        return np.asarray(np.einsum("n,mnc->mc", _WEIGHTS, velocity) * (seconds[:, None] / 2.0))

    def positions(self, t: FloatArray) -> FloatArray:
        """(M, 3) position, m, NWU (z = 0), at instants t (s) within [0, duration]."""
        t = np.asarray(t, dtype=float)
        index = np.clip(np.searchsorted(self._knots, t, side="right") - 1, 0, len(self._knots) - 1)
        planar = self._positions[index] + self._integral(self._knots[index], t - self._knots[index])
        return np.column_stack([planar, np.zeros(len(t))])

    def jet(self, t: FloatArray) -> Jet:
        """Position (m), velocity (m/s) and acceleration (m/s²) in NWU at instants t (s)."""
        heading = self.heading.value(t)
        speed = self.speed.value(t)
        zero = Jet.constant(0.0, len(heading))
        velocity = Jet.stack(speed * heading.cos(), speed * heading.sin(), zero)
        return Jet(self.positions(t), velocity.value, velocity.first)


class Route:
    """A heading and a speed profile built together, in step (both always end at the
    same instant), with the held turns and accelerations recorded as events."""

    def __init__(self, heading_rad: float) -> None:
        self.heading = RampedRate(heading_rad)  #: ψ (rad), its rate the yaw rate (rad/s)
        self.speed = RampedRate(0.0)  #: v (m/s), its rate the acceleration (m/s²)
        self.events: list[Event] = []

    @property
    def duration(self) -> float:
        """s, the end of the route so far."""
        return self.heading.duration

    def go_straight(self, seconds: float) -> Route:
        """Keeps the heading and the speed for `seconds` (s); at speed 0 this is a stop."""
        self.heading.hold(seconds)
        self.speed.hold(seconds)
        return self

    def change_speed(self, speed_ms: float, acceleration_ms2: float, ramp_seconds: float) -> Route:
        """Goes straight to `speed_ms` (m/s) with an acceleration of magnitude
        `acceleration_ms2` (m/s²) held between ramps of `ramp_seconds` (s); a change too
        small to reach that acceleration uses a lower one."""
        change = speed_ms - self.speed.value_at_end
        if change == 0.0:
            return self
        held = max(abs(change) / acceleration_ms2 - ramp_seconds, 0.0)
        acceleration = change / (ramp_seconds + held)
        start = self.duration
        self.speed.ramp_to(acceleration, ramp_seconds)
        if held > 0.0:
            self.speed.hold(held)
        self.speed.ramp_to(0.0, ramp_seconds)
        self.heading.hold(self.speed.duration - start)
        if held > 0.0:
            kind = "accelerate" if acceleration > 0 else "brake"
            detail: dict[str, object] = {"acceleration_ms2": acceleration, "to_speed_ms": speed_ms}
            self.events.append(Event(kind, start + ramp_seconds, start + ramp_seconds + held, detail))
        return self

    def turn(self, degrees: float, yaw_rate_dps: float, ramp_seconds: float) -> Route:
        """Turns by `degrees` (positive: left, counter-clockwise seen from above) at the
        current speed, the yaw rate (°/s, its sign ignored) held between ramps of
        `ramp_seconds` (s); the held part is an event "turn"."""
        rate = float(np.copysign(np.radians(abs(yaw_rate_dps)), degrees))
        held = float(np.radians(abs(degrees)) / abs(rate)) - ramp_seconds
        if held < 0.0:
            raise ValueError(f"a {degrees}° turn at {yaw_rate_dps} °/s is shorter than its ramps")
        start = self.duration
        self.heading.ramp_to(rate, ramp_seconds).hold(held).ramp_to(0.0, ramp_seconds)
        self.speed.hold(self.heading.duration - start)
        speed = self.speed.value_at_end
        detail: dict[str, object] = {
            "yaw_rate_dps": float(np.degrees(rate)),
            "speed_ms": speed,
            "centripetal_ms2": float(abs(rate) * speed),
            "degrees": degrees,
        }
        self.events.append(Event("turn", start + ramp_seconds, start + ramp_seconds + held, detail))
        return self

    def lap(self, legs: int, leg: Callable[[Route, float], object]) -> Route:
        """`legs` (2 or more) identical legs, `leg(route, turn_degrees)` each, every one
        ending in its turn of ±360°/legs: the lap closes on itself."""
        if legs < 2:
            raise ValueError("a closed lap needs two legs or more")
        for _ in range(legs):
            leg(self, 360.0 / legs)
        return self

    def path(self, start_m: tuple[float, float] = (0.0, 0.0)) -> PlanarPath:
        """The route as a path from `start_m` (north, west; m)."""
        return PlanarPath(self.heading, self.speed, start_m)
