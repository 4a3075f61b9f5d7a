"""A person carrying the board while walking or running: held in front (walking,
running) or in the hand of an arm that swings (swing), built from geometry.

The walker's ground point c(t) follows a Route of closed laps (paths.py) with heading
ψ(t). In the walker's frame (x forward, y left, z up), turned by ψ and a trunk yaw
oscillation τ(t), the shoulder carries the gait and the arm hangs from it:

    p(t) = c(t) + R_z(ψ + τ) [ s + e(t) g(t) + R_y(θ(t)) a ]

with s the shoulder (m), g(t) the gait's displacements (vertical bounce at the step
rate f, forward surge at f, lateral sway at f/2), e(t) = v(t)/v the gait's envelope
(0 standing, 1 at walking speed), a the arm from shoulder to sensor (m) and θ(t) its
swing about the walker's lateral axis at f/2 (a pendulum about the shoulder: the
sensor feels the tangential |a| θ'' and centripetal |a| θ'² accelerations). The board
is held by the arm and wobbles in the wrist:

    R(t) = R_z(ψ + τ + yaw wobble) R_y(θ + hold pitch + pitch wobble) R_x(hold roll + roll wobble) R_z(grip)

The bounce is a train of von Mises pulses, one per step: its acceleration

    a_z(φ) = A (exp(κ (cos φ - 1)) - e^-κ I₀(κ)),    φ = 2π f t + φ₀

has zero mean and its positive peak P = A (1 - e^-κ I₀(κ)) at the heel strike; small κ
is nearly a sine, larger κ a sharper strike and a flatter trough. Its Fourier series
2 A e^-κ Σ I_k(κ) cos kφ integrates twice term by term into the displacement (16
harmonics: the rest is below 1e-9 of the peak for κ ≤ 6).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass
from functools import partial

import numpy as np
from scipy.spatial.transform import Rotation
from scipy.special import ive

from .jets import Jet, sine_wave
from .motion import FloatArray
from .paths import PlanarPath, Route
from .rigid_body import X_AXIS, Y_AXIS, Z_AXIS, AxisTurn, Pose, RigidBodyMotion, RotationChain

HARMONICS = 16


def pulse_train(t: FloatArray, peak_ms2: float, sharpness: float, frequency_hz: float, phase: float) -> Jet:
    """Vertical displacement (m) whose acceleration is the von Mises pulse train above:
    positive peak `peak_ms2` (m/s²) at φ = 0, sharpness κ > 0, `frequency_hz` pulses a second."""
    if not sharpness > 0:
        raise ValueError(f"the pulses' sharpness must be positive, got {sharpness}")
    amplitude = peak_ms2 / (1.0 - float(ive(0, sharpness)))
    total = Jet.constant(0.0, len(t))
    for k in range(1, HARMONICS + 1):
        acceleration = 2.0 * amplitude * float(ive(k, sharpness))
        angular = 2.0 * np.pi * frequency_hz * k
        # a_k cos(kφ) is the second derivative of -a_k/ω_k² cos(kφ) = a_k/ω_k² sin(kφ - π/2).
        total = total + sine_wave(t, acceleration / angular**2, k * frequency_hz, k * phase - np.pi / 2.0)
    return total


@dataclass(frozen=True)
class Carry:
    """How the board is carried: gait, arm and grip (walker frame: x forward, y left, z up)."""

    step_hz: float  #: steps per second (two per stride)
    speed_ms: float  #: walking speed, m/s
    bounce_peak_ms2: float  #: vertical acceleration's positive peak (the heel strike), m/s²
    bounce_sharpness: float  #: κ of the bounce
    strike_peak_ms2: float  #: a sharp pulse added at each strike (0: none), m/s²
    strike_sharpness: float  #: its κ
    surge_ms2: float  #: forward acceleration amplitude at the step rate (braking at the strike), m/s²
    sway_ms2: float  #: lateral acceleration amplitude at half the step rate, m/s²
    trunk_yaw_deg: float  #: the trunk's yaw oscillation at half the step rate, degrees
    wobble_deg: tuple[float, float, float]  #: the wrist's roll (f/2), pitch (f), yaw (f/2) amplitudes, degrees
    shoulder_m: tuple[float, float, float]  #: above the ground point, walker frame
    arm_m: tuple[float, float, float]  #: shoulder → sensor at θ = 0, walker frame
    swing_deg: float  #: the arm's swing amplitude about the lateral axis, at half the step rate
    hold_deg: tuple[float, float]  #: roll and pitch of the board in the hand, degrees
    grip_deg: float  #: the board's yaw in the hand, degrees
    phases: tuple[float, ...]  #: bounce, sway, trunk, roll, pitch, yaw wobble, swing; rad


def _phases(rng: np.random.Generator) -> tuple[float, ...]:
    return tuple(float(p) for p in rng.uniform(0.0, 2.0 * np.pi, 7))


def walking_carry(rng: np.random.Generator) -> Carry:
    """Held in front while walking (as a phone is read)."""
    return Carry(
        step_hz=float(rng.uniform(1.8, 2.0)),
        speed_ms=float(rng.uniform(1.2, 1.5)),
        bounce_peak_ms2=float(rng.uniform(2.2, 3.0)),
        bounce_sharpness=0.3,
        strike_peak_ms2=0.0,
        strike_sharpness=1.0,
        surge_ms2=float(rng.uniform(1.0, 1.5)),
        sway_ms2=float(rng.uniform(0.5, 0.9)),
        trunk_yaw_deg=float(rng.uniform(2.0, 4.0)),
        wobble_deg=(float(rng.uniform(2.0, 4.0)), float(rng.uniform(2.0, 4.0)), float(rng.uniform(1.5, 3.0))),
        shoulder_m=(0.0, -0.2, 1.45),
        arm_m=(0.3, 0.05, -0.35),
        swing_deg=0.0,
        hold_deg=(float(rng.uniform(-10.0, 10.0)), float(rng.uniform(-40.0, -15.0))),
        grip_deg=float(rng.uniform(-15.0, 15.0)),
        phases=_phases(rng),
    )


def running_carry(rng: np.random.Generator) -> Carry:
    """Held in front while running: sharp heel strikes, the arm pumping a little."""
    return Carry(
        step_hz=float(rng.uniform(2.7, 2.9)),
        speed_ms=float(rng.uniform(2.8, 3.5)),
        bounce_peak_ms2=float(rng.uniform(6.5, 8.0)),
        bounce_sharpness=float(rng.uniform(0.6, 0.9)),
        strike_peak_ms2=float(rng.uniform(2.0, 3.0)),
        strike_sharpness=5.0,
        surge_ms2=float(rng.uniform(2.5, 3.5)),
        sway_ms2=float(rng.uniform(0.8, 1.5)),
        trunk_yaw_deg=float(rng.uniform(4.0, 7.0)),
        wobble_deg=(float(rng.uniform(6.0, 10.0)), float(rng.uniform(5.0, 8.0)), float(rng.uniform(4.0, 7.0))),
        shoulder_m=(0.0, -0.2, 1.4),
        arm_m=(0.25, 0.1, -0.3),
        swing_deg=float(rng.uniform(5.0, 10.0)),
        hold_deg=(float(rng.uniform(-10.0, 10.0)), float(rng.uniform(-35.0, -10.0))),
        grip_deg=float(rng.uniform(-15.0, 15.0)),
        phases=_phases(rng),
    )


def swing_carry(rng: np.random.Generator) -> Carry:
    """In the hand of a straight arm swinging while walking, the board's face to the thigh."""
    walking = walking_carry(rng)
    side = float(rng.choice([-90.0, 90.0]))
    return Carry(
        **{
            **asdict(walking),
            "wobble_deg": (1.5, 1.5, 1.5),
            "arm_m": (0.0, 0.0, -float(rng.uniform(0.55, 0.65))),
            "swing_deg": float(rng.uniform(30.0, 45.0)),
            "hold_deg": (side + float(rng.uniform(-15.0, 15.0)), float(rng.uniform(-15.0, 15.0))),
            "grip_deg": float(rng.uniform(-20.0, 20.0)),
        }
    )


def carried_pose(carry: Carry, path: PlanarPath) -> Callable[[FloatArray], Pose]:
    """The sensor's pose at instants t (s) for a carry along a path (module formulas)."""
    f = carry.step_hz
    bounce, sway, trunk, roll, pitch, yaw, swing = carry.phases
    hold_roll, hold_pitch = np.radians(carry.hold_deg)
    wobble_roll, wobble_pitch, wobble_yaw = np.radians(carry.wobble_deg)
    grip = Rotation.from_euler("z", carry.grip_deg, degrees=True)

    def pose(t: FloatArray) -> Pose:
        count = len(t)
        envelope = path.speed.value(t) * (1.0 / carry.speed_ms)
        heading = path.heading.value(t) + envelope * sine_wave(t, np.radians(carry.trunk_yaw_deg), f / 2, trunk)
        vertical = pulse_train(t, carry.bounce_peak_ms2, carry.bounce_sharpness, f, bounce)
        if carry.strike_peak_ms2 > 0:
            vertical = vertical + pulse_train(t, carry.strike_peak_ms2, carry.strike_sharpness, f, bounce)
        # Braking at the strike: a_x = -S cos φ, the second derivative of S/ω² cos φ.
        surge = sine_wave(t, carry.surge_ms2 / (2 * np.pi * f) ** 2, f, bounce + np.pi / 2)
        lateral = sine_wave(t, carry.sway_ms2 / (np.pi * f) ** 2, f / 2, sway)
        gait = Jet.stack(surge, lateral, vertical) * envelope
        theta = envelope * sine_wave(t, np.radians(carry.swing_deg), f / 2, swing)
        arm = Jet.constant(np.array(carry.arm_m), count).turned(Y_AXIS, theta)
        local = gait + arm + np.array(carry.shoulder_m)
        position = path.jet(t) + local.turned(Z_AXIS, heading)
        attitude = RotationChain(
            [
                AxisTurn(Z_AXIS, heading + envelope * sine_wave(t, wobble_yaw, f / 2, yaw)),
                AxisTurn(Y_AXIS, theta + hold_pitch + envelope * sine_wave(t, wobble_pitch, f, pitch)),
                AxisTurn(X_AXIS, hold_roll + envelope * sine_wave(t, wobble_roll, f / 2, roll)),
                grip,
            ],
            count,
        )
        return Pose(attitude, position)

    return pose


def _walk_leg(route: Route, degrees: float, lap: dict[str, float], speed_ms: float) -> None:
    route.go_straight(lap["leg_m"] / speed_ms).turn(lap["side"] * degrees, lap["yaw_rate_dps"], 0.3)


def walk_route(
    carry: Carry, duration: float, rng: np.random.Generator, leg_m: tuple[float, float]
) -> tuple[Route, dict[str, object]]:
    """Standing 2 s, setting off, then closed laps through a room (2-4 legs of `leg_m`
    metres each, turning left or right at 60-100 °/s) until `duration` (s) is covered;
    the route and its drawn figures."""
    start_heading = float(rng.uniform(0.0, 360.0))
    route = Route(np.radians(start_heading)).go_straight(2.0)
    route.change_speed(carry.speed_ms, 1.0 if carry.speed_ms < 2.0 else 2.5, 0.4).go_straight(1.0)
    laps: list[dict[str, float]] = []
    while route.duration < duration + 2.0:
        lap = {
            "legs": int(rng.integers(2, 5)),
            "side": float(rng.choice([-1.0, 1.0])),
            "leg_m": float(rng.uniform(*leg_m)),
            "yaw_rate_dps": float(rng.uniform(60.0, 100.0)),
        }
        route.lap(int(lap["legs"]), partial(_walk_leg, lap=lap, speed_ms=carry.speed_ms))
        laps.append(lap)
    return route, {"start_heading_deg": start_heading, "laps": laps}


def _carried(carry: Carry, duration: float, rng: np.random.Generator, leg_m: tuple[float, float]) -> RigidBodyMotion:
    route, figures = walk_route(carry, duration, rng, leg_m)
    parameters: dict[str, object] = {"carry": asdict(carry), "route": figures}
    return RigidBodyMotion(carried_pose(carry, route.path()), duration, route.events, parameters)


def walking(duration: float, rng: np.random.Generator) -> RigidBodyMotion:
    """The board held in front while walking laps through a room."""
    return _carried(walking_carry(rng), duration, rng, (2.5, 5.5))


def running(duration: float, rng: np.random.Generator) -> RigidBodyMotion:
    """The board held in front while running laps through a hall."""
    return _carried(running_carry(rng), duration, rng, (6.0, 12.0))


def swing(duration: float, rng: np.random.Generator) -> RigidBodyMotion:
    """The board in the swinging hand while walking laps through a room."""
    return _carried(swing_carry(rng), duration, rng, (2.5, 5.5))
