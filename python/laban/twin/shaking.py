"""A hand shaking the board vigorously, in bursts of several seconds with rests between.

During burst k (frequency f_k, 1-4 Hz) the sensor moves about its rest point p₀ along
a direction that drifts through the burst, with a smaller motion across it:

    p(t) = p₀ + e(t) [D₁ sin(2π f t + φ₁) d₁(t) + D₂ sin(2π f t + φ₂) d₂(t)]
    d₁ = (sin β cos α, sin β sin α, cos β),   d₂ = (-sin α, cos α, 0)

with α(t), β(t) (azimuth, and tilt from the vertical) drifting linearly, and e(t) an
envelope with septic ramps of one period 1/f in and out. The wrist turns with the
shake about a body axis u and, a quarter period later, a perpendicular w:

    R(t) = R_k(t) exp(u e Θ sin(2π f t + φ_r)) exp(w 0.3 e Θ cos(2π f t + φ_r))

so the body rate peaks near ρ = 2π f Θ. R_k(t) is the rest orientation, held during
the burst and turned to the next one (a septic step about one axis) in the rest. D₁
(D₂ = 0.3 D₁) is set, per burst, so that the specific force's norm |p'' + g·up| varies
by the burst's drawn RMS over its full-amplitude part (rotation leaves the norm alone).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from ..earth import STANDARD_GRAVITY
from .jets import Jet, envelope, sine_wave, smooth_step
from .motion import Event, FloatArray
from .rigid_body import AxisTurn, Pose, RigidBodyMotion, RotationChain

#: Where the hand holds the board at rest, NWU, m.
REST_POINT_M = np.array([0.0, 0.0, 1.0])
#: The peak rate of the turns to a new rest orientation, rad/s (the septic step peaks
#: at 35/16 of its mean rate).
TURN_RATE_RADS = 2.0


@dataclass(frozen=True)
class Burst:
    """One burst of shaking; times in s, angles in rad, rates in rad/s."""

    start_s: float  #: the full-amplitude part begins (the ramp in, one period, is before)
    end_s: float  #: the full-amplitude part ends (the ramp out, one period, is after)
    frequency_hz: float
    norm_rms_ms2: float  #: the specific force norm's RMS variation it is scaled to, m/s²
    peak_rate_rads: float  #: ρ = 2π f Θ
    displacement_m: float  #: D₁ (D₂ = 0.3 D₁)
    phases: tuple[float, float, float]  #: φ₁, φ₂, φ_r
    azimuth: tuple[float, float]  #: α at the burst's middle, and its drift rate (rad/s)
    tilt: tuple[float, float]  #: β at the burst's middle, and its drift rate (rad/s)
    wrist_axis: tuple[float, float, float]  #: u, body frame
    cross_axis: tuple[float, float, float]  #: w ⟂ u
    rest_rotvec: tuple[float, float, float]  #: R_k, body → NWU, as a rotation vector
    turn_rotvec: tuple[float, float, float]  #: R_k⁻¹ R_k+1, turned in the rest after the burst
    turn_start_s: float
    turn_s: float


def _as_tuple(vector: FloatArray) -> tuple[float, float, float]:
    return float(vector[0]), float(vector[1]), float(vector[2])


def _displacement(t: FloatArray, bursts: list[Burst], index: NDArray[np.intp]) -> Jet:
    """p - p₀ (m) at instants t, each in its burst's piece `index`."""

    def column(name: str, item: int | None = None) -> FloatArray:
        values = [getattr(b, name) if item is None else getattr(b, name)[item] for b in bursts]
        return np.asarray(np.asarray(values, dtype=float)[index], dtype=float)

    middle = (column("start_s") + column("end_s")) / 2.0
    elapsed = Jet.time(t) - middle
    azimuth = elapsed * column("azimuth", 1) + column("azimuth", 0)
    tilt = elapsed * column("tilt", 1) + column("tilt", 0)
    along = Jet.stack(tilt.sin() * azimuth.cos(), tilt.sin() * azimuth.sin(), tilt.cos())
    across = Jet.stack(-azimuth.sin(), azimuth.cos(), Jet.constant(0.0, len(t)))
    frequency, size = column("frequency_hz"), column("displacement_m")
    gate = envelope(t, column("start_s"), column("end_s"), 1.0 / frequency)
    first = sine_wave(t, size, frequency, column("phases", 0)) * gate
    second = sine_wave(t, 0.3 * size, frequency, column("phases", 1)) * gate
    return along * first + across * second


def _norm_rms(burst: Burst) -> float:
    """RMS variation of |p'' + g·up| over the burst's full-amplitude part (1 kHz)."""
    t = np.arange(burst.start_s, burst.end_s, 1e-3)
    acceleration = _displacement(t, [burst], np.zeros(len(t), dtype=np.intp)).second
    return float(np.linalg.norm(acceleration + [0.0, 0.0, STANDARD_GRAVITY], axis=1).std())


def _draw_burst(rng: np.random.Generator, after_rest: float, rest: Rotation, after: Rotation) -> Burst:
    """A burst whose ramp in starts at `after_rest` (s), held at `rest` and followed by a
    turn to `after` in the rest that follows it."""
    seconds = float(rng.uniform(4.0, 8.0))
    frequency = float(rng.uniform(1.0, 4.0))
    start = after_rest + 1.0 / frequency
    wrist = rng.normal(size=3)
    wrist /= np.linalg.norm(wrist)
    cross = np.cross(wrist, rng.normal(size=3))
    cross /= np.linalg.norm(cross)
    end = start + seconds
    burst = Burst(
        start_s=start,
        end_s=end,
        frequency_hz=frequency,
        norm_rms_ms2=float(rng.uniform(4.5, 6.5)),
        peak_rate_rads=float(rng.uniform(3.0, 4.2)),
        displacement_m=6.0 / (2.0 * np.pi * frequency) ** 2,
        phases=(float(rng.uniform(0, 2 * np.pi)), float(rng.uniform(0, 2 * np.pi)), float(rng.uniform(0, 2 * np.pi))),
        azimuth=(float(rng.uniform(0.0, 2.0 * np.pi)), float(np.radians(rng.uniform(-30.0, 30.0)))),
        tilt=(float(np.radians(rng.uniform(0.0, 45.0))), float(np.radians(rng.uniform(-8.0, 8.0)))),
        wrist_axis=_as_tuple(wrist),
        cross_axis=_as_tuple(cross),
        rest_rotvec=_as_tuple(rest.as_rotvec()),
        turn_rotvec=_as_tuple((rest.inv() * after).as_rotvec()),
        turn_start_s=end + 1.0 / frequency + float(rng.uniform(0.5, 1.5)),
        turn_s=max(1.0, float((rest.inv() * after).magnitude()) * 35.0 / 16.0 / TURN_RATE_RADS),
    )
    # The norm's variation is nearly proportional to the amplitude: a few fixed-point steps.
    for _ in range(4):
        scale = burst.norm_rms_ms2 / _norm_rms(burst)
        burst = Burst(**{**asdict(burst), "displacement_m": burst.displacement_m * scale})
    return burst


def _rest_orientation(rng: np.random.Generator) -> Rotation:
    roll, pitch = rng.uniform(-45.0, 45.0, 2)
    return Rotation.from_euler("ZYX", [float(rng.uniform(0.0, 360.0)), pitch, roll], degrees=True)


def shaking(duration: float, rng: np.random.Generator) -> RigidBodyMotion:
    """Bursts of 4-8 s of vigorous shaking and rests of 2.5-6 s (in each a turn, at up
    to 2 rad/s, to a new orientation, 0.5-1.5 s after the shaking has stopped), from a
    2 s rest, until `duration` (s) is covered."""
    bursts: list[Burst] = []
    after_rest, rest = 2.0, _rest_orientation(rng)
    while not bursts or bursts[-1].end_s < duration:
        after = _rest_orientation(rng)
        bursts.append(_draw_burst(rng, after_rest, rest, after))
        after_rest = bursts[-1].turn_start_s + bursts[-1].turn_s + float(rng.uniform(0.5, 1.5))
        rest = after
    starts = np.array([b.start_s - 1.0 / b.frequency_hz for b in bursts])
    rests = Rotation.from_rotvec([b.rest_rotvec for b in bursts])
    turns = np.array([b.turn_rotvec for b in bursts])
    turn_starts = np.array([b.turn_start_s for b in bursts])
    turn_seconds = np.array([b.turn_s for b in bursts])
    axes = np.array([b.wrist_axis for b in bursts]), np.array([b.cross_axis for b in bursts])
    angles = np.array([b.peak_rate_rads / (2.0 * np.pi * b.frequency_hz) for b in bursts])
    frequencies = np.array([b.frequency_hz for b in bursts])
    wrist_phases = np.array([b.phases[2] for b in bursts])
    full = [(b.start_s, b.end_s) for b in bursts]

    def pose(t: FloatArray) -> Pose:
        index = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(bursts) - 1)
        gate = envelope(t, np.array(full)[index, 0], np.array(full)[index, 1], 1.0 / frequencies[index])
        turn_angle = np.linalg.norm(turns[index], axis=1)
        turn_axis = turns[index] / np.maximum(turn_angle, 1e-300)[:, None]
        wrist = sine_wave(t, angles[index], frequencies[index], wrist_phases[index]) * gate
        cross = sine_wave(t, 0.3 * angles[index], frequencies[index], wrist_phases[index] + np.pi / 2) * gate
        attitude = RotationChain(
            [
                rests[index],
                AxisTurn(turn_axis, smooth_step(t, turn_starts[index], turn_seconds[index]) * turn_angle),
                AxisTurn(axes[0][index], wrist),
                AxisTurn(axes[1][index], cross),
            ],
            len(t),
        )
        return Pose(attitude, _displacement(t, bursts, index) + REST_POINT_M)

    events = [
        Event(
            "shaking",
            b.start_s,
            b.end_s,
            {"frequency_hz": b.frequency_hz, "norm_rms_ms2": b.norm_rms_ms2, "peak_rate_rads": b.peak_rate_rads},
        )
        for b in bursts
    ]
    return RigidBodyMotion(
        pose, duration, events, {"rest_point_m": REST_POINT_M.tolist(), "bursts": [asdict(b) for b in bursts]}
    )
