"""A car driving laps of a road circuit, the board mounted in it at a fixed tilt.

The car's reference point c(t) (on the ground, below the middle of the rear axle)
follows a Route (paths.py) of closed laps: each lap is 2-4 identical legs of
accelerate, cruise, brake, a long turn at constant speed (yaw rate Ω held for
10-40 s, the centripetal acceleration v Ω held with it) and a stop at a junction.
The body rolls toward the outside of the turn and pitches as it accelerates and
brakes (its suspension), and shakes on the road:

    roll  = k_roll · v ψ' + vibration        pitch = -k_pitch · v' + vibration
    R_car = R_z(ψ) R_y(pitch) R_x(roll)       (a left turn, ψ' > 0, lifts the left side)

The road's vibration is vertical (a few tones of 1-16 Hz) and in roll and pitch (the
body's modes, 1-2 Hz), all growing with the speed (∝ v / 20 m/s). The board sits at
a lever arm r from the reference point, mounted at a fixed orientation M in the car:

    p(t) = c(t) + z_road(t) up + R_car(t) r         R(t) = R_car(t) M

so it feels the car's tangential and centripetal accelerations and those of its arm
as the body rolls, pitches and turns.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from functools import partial

import numpy as np
from scipy.spatial.transform import Rotation

from .jets import Jet, sine_wave
from .motion import FloatArray
from .paths import Route
from .rigid_body import X_AXIS, Y_AXIS, Z_AXIS, AxisTurn, Pose, RigidBodyMotion, RotationChain

#: The speed at which the road vibration has its drawn amplitudes, m/s.
VIBRATION_SPEED_MS = 20.0


@dataclass(frozen=True)
class Car:
    """The car, its road and the board's mounting."""

    roll_deg_per_ms2: float  #: body roll per m/s² of lateral acceleration, toward the outside
    pitch_deg_per_ms2: float  #: body pitch per m/s² of deceleration (nose down when braking)
    vertical_tones: tuple[tuple[float, float, float], ...]  #: (Hz, m/s² amplitude, phase rad) of z_road''
    roll_tone: tuple[float, float, float]  #: (Hz, degrees, phase rad) of the body's roll vibration
    pitch_tone: tuple[float, float, float]  #: (Hz, degrees, phase rad) of the body's pitch vibration
    lever_arm_m: tuple[float, float, float]  #: r, car frame (x forward, y left, z up)
    mount_deg: tuple[float, float, float]  #: M as roll, pitch, yaw in the car (ZYX), degrees


def draw_car(rng: np.random.Generator) -> Car:
    def tone(low: float, high: float, size: tuple[float, float]) -> tuple[float, float, float]:
        return float(rng.uniform(low, high)), float(rng.uniform(*size)), float(rng.uniform(0.0, 2.0 * np.pi))

    return Car(
        roll_deg_per_ms2=float(rng.uniform(0.4, 0.8)),
        pitch_deg_per_ms2=float(rng.uniform(0.3, 0.6)),
        vertical_tones=(tone(1.0, 1.6, (0.2, 0.4)), tone(8.0, 12.0, (0.2, 0.4)), tone(12.0, 16.0, (0.15, 0.3))),
        roll_tone=tone(1.2, 2.0, (0.1, 0.3)),
        pitch_tone=tone(1.2, 2.0, (0.1, 0.3)),
        lever_arm_m=(float(rng.uniform(0.5, 2.0)), float(rng.uniform(-0.6, 0.6)), float(rng.uniform(0.4, 1.0))),
        mount_deg=(float(rng.uniform(-25.0, 25.0)), float(rng.uniform(-25.0, 25.0)), float(rng.uniform(0.0, 360.0))),
    )


def _draw_lap(rng: np.random.Generator) -> dict[str, float]:
    """One lap's figures: legs, side, held yaw rate (°/s) and speed (m/s) of the turns
    (centripetal 1-5 m/s², turns held 10-40 s), cruising speed, accelerations (m/s²)."""
    legs = int(rng.integers(2, 5))
    degrees = 360.0 / legs
    ramp = 2.0
    # Held 10-40 s: Ω (T_ramp + T_held) = the turn's angle, within 5-20 °/s.
    low, high = max(5.0, degrees / (40.0 + ramp)), min(20.0, degrees / (10.0 + ramp))
    rate = float(rng.uniform(low, high))
    omega = np.radians(rate)
    centripetal = float(rng.uniform(max(1.0, 8.0 * omega), min(5.0, 20.0 * omega)))
    turn_speed = centripetal / omega
    return {
        "legs": legs,
        "side": float(rng.choice([-1.0, 1.0])),
        "yaw_rate_dps": rate,
        "turn_speed_ms": turn_speed,
        "turn_ramp_s": ramp,
        "cruise_speed_ms": turn_speed + float(rng.uniform(3.0, 8.0)),
        "cruise_s": float(rng.uniform(4.0, 12.0)),
        "acceleration_ms2": float(rng.uniform(2.0, 3.0)),
        "braking_ms2": float(rng.uniform(2.0, 3.0)),
        "stop_s": float(rng.uniform(2.0, 4.0)),
    }


def _leg(route: Route, degrees: float, lap: dict[str, float]) -> None:
    route.change_speed(lap["cruise_speed_ms"], lap["acceleration_ms2"], 1.0).go_straight(lap["cruise_s"])
    route.change_speed(lap["turn_speed_ms"], lap["braking_ms2"], 1.0)
    route.turn(lap["side"] * degrees, lap["yaw_rate_dps"], lap["turn_ramp_s"])
    route.change_speed(0.0, lap["braking_ms2"], 1.0).go_straight(lap["stop_s"])


def vehicle(duration: float, rng: np.random.Generator) -> RigidBodyMotion:
    """Parked 3 s, then laps of the circuit until `duration` (s) is covered."""
    car = draw_car(rng)
    start_heading = float(rng.uniform(0.0, 360.0))
    route = Route(np.radians(start_heading)).go_straight(3.0)
    laps: list[dict[str, float]] = []
    while route.duration < duration + 2.0:
        lap = _draw_lap(rng)
        route.lap(int(lap["legs"]), partial(_leg, lap=lap))
        laps.append(lap)
    path = route.path()
    roll_gain = np.radians(car.roll_deg_per_ms2)
    pitch_gain = np.radians(car.pitch_deg_per_ms2)
    mount = Rotation.from_euler("ZYX", np.array(car.mount_deg)[::-1], degrees=True)

    def pose(t: FloatArray) -> Pose:
        count = len(t)
        speed, heading = path.speed.value(t), path.heading.value(t)
        shaking = speed * (1.0 / VIBRATION_SPEED_MS)
        road = Jet.constant(0.0, count)
        for hz, amplitude, phase in car.vertical_tones:
            road = road + sine_wave(t, amplitude / (2 * np.pi * hz) ** 2, hz, phase + np.pi)
        hz, degrees, phase = car.roll_tone
        roll = speed * path.heading.rate(t) * roll_gain + shaking * sine_wave(t, np.radians(degrees), hz, phase)
        hz, degrees, phase = car.pitch_tone
        pitch = path.speed.rate(t) * (-pitch_gain) + shaking * sine_wave(t, np.radians(degrees), hz, phase)
        body = RotationChain([AxisTurn(Z_AXIS, heading), AxisTurn(Y_AXIS, pitch), AxisTurn(X_AXIS, roll)], count)
        arm = body.apply(Jet.constant(np.array(car.lever_arm_m), count))
        position = path.jet(t) + (shaking * road).along(Z_AXIS) + arm
        return Pose(RotationChain([*body.factors, mount], count), position)

    parameters: dict[str, object] = {"car": asdict(car), "start_heading_deg": start_heading, "laps": laps}
    return RigidBodyMotion(pose, duration, route.events, parameters)
