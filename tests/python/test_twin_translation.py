"""The twin's scenarios of strong translation with rotation (shaking, walking, running,
swing, vehicle) against exact references: the body rate against finite differences of
the truth quaternions, the linear acceleration integrated twice (trapezoid) against
the position the scenario defines, and the character each claims, measured on the
simulated chips' output."""

from __future__ import annotations

import functools
import json

import numpy as np
import pytest
from click.testing import CliRunner
from scipy.integrate import cumulative_trapezoid
from scipy.signal import welch
from scipy.spatial.transform import Rotation
from scipy.stats import skew

from laban import twin
from laban.cli import main
from laban.logfile import read_log
from laban.twin import scenarios

TRANSLATION = ("shaking", "walking", "running", "swing", "vehicle")
STEP_S = 1e-3  #: the truth is checked at 1 kHz, the chips' internal rate


@functools.cache
def truth(name: str, seed: int = 5, seconds: float = 60.0):
    motion = scenarios.build(name, seconds, np.random.default_rng(seed))
    t = np.arange(0.0, seconds, STEP_S)
    return motion, t, motion.sample(t), motion.kinematics(t)


@pytest.mark.parametrize("name", TRANSLATION)
def test_body_rate_is_the_derivative_of_the_orientation(name):
    motion, t, samples, _ = truth(name)
    # (R(t)⁻¹ R(t + h)) / h is the rate at t + h/2 to O(h²): ω''h²/24 and (ω × ω')h²/12,
    # below 1e-4 rad/s for rates of 4 rad/s at 4 Hz.
    measured = (samples.orientation[:-1].inv() * samples.orientation[1:]).as_rotvec() / STEP_S
    middle = motion.sample(t[:-1] + STEP_S / 2).angular_rate
    np.testing.assert_allclose(measured, middle, atol=3e-4)
    assert np.linalg.norm(middle, axis=1).max() > 0.1  # it does turn


@pytest.mark.parametrize("name", TRANSLATION)
def test_acceleration_integrates_back_to_the_position(name):
    _, t, samples, kinematics = truth(name)
    np.testing.assert_array_equal(samples.linear_acceleration, kinematics.second)
    velocity = kinematics.first[0] + cumulative_trapezoid(samples.linear_acceleration, t, axis=0, initial=0.0)
    position = kinematics.value[0] + cumulative_trapezoid(velocity, t, axis=0, initial=0.0)
    # Trapezoid errors over 60 s at 1 ms steps (h²/12 · a'), for accelerations to 20 m/s²
    # at up to 20 Hz harmonics: the velocity does not drift.
    np.testing.assert_allclose(velocity, kinematics.first, atol=1e-4)
    np.testing.assert_allclose(position, kinematics.value, atol=2e-5)
    # Central differences of the position: error h²/12 · p'''' (below 1e-3 m/s² here).
    curvature = (kinematics.value[2:] - 2 * kinematics.value[1:-1] + kinematics.value[:-2]) / STEP_S**2
    np.testing.assert_allclose(curvature, kinematics.second[1:-1], atol=2e-3)
    assert np.abs(kinematics.second).max() > 1.0  # it does translate


#: How far the sensor may go from where it starts in ten minutes, m (north, west, up).
EXTENT_M = {
    "shaking": (0.5, 0.5, 0.5),
    "walking": (15.0, 15.0, 0.1),
    "running": (35.0, 35.0, 0.2),
    "swing": (15.0, 15.0, 0.4),
    "vehicle": (1000.0, 1000.0, 0.2),
}


@pytest.mark.parametrize("name", TRANSLATION)
def test_the_position_stays_bounded_for_ten_minutes(name):
    motion = scenarios.build(name, 600.0, np.random.default_rng(2))
    t = np.arange(0.0, 600.0, 0.05)
    kinematics = motion.kinematics(t)
    extent = np.abs(kinematics.value - kinematics.value[0]).max(axis=0)
    assert np.all(extent < EXTENT_M[name]), extent
    assert np.linalg.norm(kinematics.first[:20], axis=1).max() == 0.0  # it starts at rest


@functools.cache
def simulated(name: str, seed: int) -> twin.Simulation:
    """60 s at 200 Hz on a board with the datasheets' noise and no other error."""
    perfect = {"imu_errors": twin.ImuErrors.ideal(), "magnetometer_errors": twin.MagnetometerErrors.ideal()}
    return twin.simulate(name, 60.0, 200.0, seed, **perfect)


def earth_frame(simulation: twin.Simulation, values: np.ndarray) -> np.ndarray:
    return Rotation.from_quat(simulation.log.truth, scalar_first=True).apply(values)


def dominant_hz(values: np.ndarray, rate: float, low: float, high: float, seconds: float = 20.0) -> float:
    frequencies, power = welch(values - values.mean(axis=0), fs=rate, nperseg=int(seconds * rate), axis=0)
    if power.ndim == 2:
        power = power.sum(axis=1)
    band = (frequencies > low) & (frequencies < high)
    return float(frequencies[band][np.argmax(power[band])])


SEEDS = (1, 2, 3)


@pytest.mark.parametrize("seed", SEEDS)
def test_shaking_has_the_real_datas_norm_variation_and_rates(seed):
    simulation = simulated("shaking", seed)
    log, g = simulation.log, simulation.truth["earth"]["gravity_ms2"]
    norm = np.linalg.norm(log.acc, axis=1)
    bursts = [e for e in simulation.truth["events"] if e["kind"] == "shaking"]
    assert len([b for b in bursts if b["end_s"] < log.t[-1]]) >= 4
    shaken = np.zeros(len(log), dtype=bool)
    for burst in bursts:
        ramp = 1.0 / burst["frequency_hz"]
        shaken |= (log.t > burst["start_s"] - ramp) & (log.t < burst["end_s"] + ramp)
        if burst["end_s"] > log.t[-1]:
            continue
        inside = (log.t >= burst["start_s"]) & (log.t < burst["end_s"])
        assert 4.0 < norm[inside].std() < 7.0
        assert 1.0 <= burst["frequency_hz"] <= 4.0
        found = dominant_hz(norm[inside], 200.0, 0.5, 6.0, seconds=float(burst["end_s"] - burst["start_s"]))
        assert found == pytest.approx(burst["frequency_hz"], abs=0.3)
    # At rest, turning or not, the accelerometer feels gravity alone (noise 0.06 m/s² RMS).
    assert np.abs(norm[~shaken] - g).max() < 0.35
    rate = np.linalg.norm(log.gyr, axis=1)
    assert 3.0 < rate.max() < 4.6


@pytest.mark.parametrize(("name", "low", "high"), [("walking", 1.8, 2.0), ("running", 2.7, 2.9)])
@pytest.mark.parametrize("seed", SEEDS)
def test_walking_and_running_step_at_their_cadence(name, low, high, seed):
    simulation = simulated(name, seed)
    log, g = simulation.log, simulation.truth["earth"]["gravity_ms2"]
    moving = log.t > 4.0
    step = dominant_hz(np.linalg.norm(log.acc[moving], axis=1), 200.0, 0.5, 6.0)
    assert low - 0.05 <= step <= high + 0.05
    assert step == pytest.approx(simulation.truth["motion"]["carry"]["step_hz"], abs=0.06)
    # The sway at half the step rate: a peak of the body-frame acceleration's spectrum there.
    frequencies, power = welch(log.acc[moving], fs=200.0, nperseg=4000, axis=0)
    power = power.sum(axis=1)
    near_half = np.abs(frequencies - step / 2) < 0.06
    assert power[near_half].max() > 10 * np.median(power[(frequencies > 0.3) & (frequencies < 5.0)])
    vertical = earth_frame(simulation, log.acc)[moving, 2] - g
    top, bottom = np.percentile(vertical, [99.9, 0.1])
    if name == "walking":
        assert 2.0 < top < 3.3 and -3.3 < bottom < -1.7
        assert abs(skew(vertical)) < 0.5
    else:
        assert 8.0 < top < 13.5 and -11.0 < bottom < -5.0
        assert skew(vertical) > 0.3  # the heel strike is sharp: not a sine
    assert any(e["kind"] == "turn" for e in simulation.truth["events"])


@pytest.mark.parametrize("seed", SEEDS)
def test_swing_is_a_pendulum_at_half_the_step_rate(seed):
    simulation = simulated("swing", seed)
    log, carry = simulation.log, simulation.truth["motion"]["carry"]
    moving = log.t > 5.0
    swing_hz = dominant_hz(log.gyr[moving], 200.0, 0.3, 6.0)
    assert 0.9 - 0.05 <= swing_hz <= 1.0 + 0.05
    assert swing_hz == pytest.approx(carry["step_hz"] / 2, abs=0.06)
    # The rate about the swing axis (the gyro's principal axis) is θ₀ 2π f cos: its RMS
    # gives the swing's amplitude.
    gyr = log.gyr[moving]
    axis = np.linalg.svd(gyr - gyr.mean(axis=0), full_matrices=False)[2][0]
    amplitude = np.degrees(np.sqrt(2) * np.std(gyr @ axis) / (2 * np.pi * swing_hz))
    assert 27.0 < amplitude < 50.0
    assert amplitude == pytest.approx(carry["swing_deg"], rel=0.1)
    assert 0.55 <= -carry["arm_m"][2] <= 0.65
    norm = np.linalg.norm(log.acc[moving], axis=1)
    assert norm.std() > 2.0 and np.linalg.norm(log.gyr, axis=1).max() > 3.0


@pytest.mark.parametrize("seed", SEEDS)
def test_vehicle_turns_hold_their_centripetal_acceleration(seed):
    simulation = simulated("vehicle", seed)
    log, g = simulation.log, simulation.truth["earth"]["gravity_ms2"]
    events = [e for e in simulation.truth["events"] if e["end_s"] < log.t[-1]]
    turns = [e for e in events if e["kind"] == "turn"]
    assert turns
    for turn in turns:
        inside = (log.t >= turn["start_s"]) & (log.t < turn["end_s"])
        assert 10.0 <= turn["end_s"] - turn["start_s"] <= 40.0
        assert 5.0 <= abs(turn["yaw_rate_dps"]) <= 20.0 and 8.0 <= turn["speed_ms"] <= 20.0
        expected = turn["speed_ms"] * np.radians(abs(turn["yaw_rate_dps"]))
        assert 1.0 <= expected <= 5.0
        # Held turn: gravity and the centripetal part are fixed in the car, so in the body
        # frame; |mean f|² = g² + (v ω)². The sensor's lever arm adds ω² r ≤ 0.04 m/s².
        horizontal = np.sqrt(np.linalg.norm(log.acc[inside].mean(axis=0)) ** 2 - g**2)
        assert horizontal == pytest.approx(expected, abs=0.05)
        yaw_rate = np.degrees(earth_frame(simulation, log.gyr)[inside, 2].mean())
        assert yaw_rate == pytest.approx(turn["yaw_rate_dps"], abs=0.05)
    pushes = [e for e in events if e["kind"] in ("accelerate", "brake") and e["end_s"] - e["start_s"] > 3.0]
    assert pushes
    for push in pushes:
        inside = (log.t >= push["start_s"]) & (log.t < push["end_s"])
        assert 2.0 <= abs(push["acceleration_ms2"]) <= 3.0
        horizontal = np.sqrt(np.linalg.norm(log.acc[inside].mean(axis=0)) ** 2 - g**2)
        assert horizontal == pytest.approx(abs(push["acceleration_ms2"]), abs=0.06)


@pytest.mark.parametrize("name", TRANSLATION)
def test_simulate_writes_each_scenario_with_its_figures(name, tmp_path):
    path = tmp_path / f"{name}.csv"
    result = CliRunner().invoke(
        main, ["simulate", name, "--duration", "20", "--rate", "200", "--seed", "3", "-o", str(path)]
    )
    assert result.exit_code == 0, result.output
    log = read_log(path)
    assert len(log) == 4000 and log.truth is not None and np.isfinite(log.acc).all()
    sidecar = json.loads(path.with_name(path.name + ".truth.json").read_text())
    assert sidecar["scenario"] == name and sidecar["events"]
    figures = sidecar["motion"]
    assert figures == json.loads(json.dumps(twin.simulate(name, 20.0, 200.0, 3).truth["motion"]))
    expected = {"shaking": "bursts", "walking": "carry", "running": "carry", "swing": "carry", "vehicle": "car"}
    assert expected[name] in figures
    assert "motion" not in twin.simulate("tour", 5.0, 200.0, 3).truth  # keyframed scenarios add nothing


def test_simulate_help_lists_every_scenario():
    helptext = CliRunner().invoke(main, ["simulate", "--help"]).output
    listed = {line.split()[0] for line in helptext.splitlines() if line.startswith("  ") and line.split()}
    assert set(twin.SCENARIOS) <= listed
