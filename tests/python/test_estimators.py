"""The estimators (seed, laban, smooth) through the Python API: against the digital
twin's truth, online against batch, state saved and restored, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from laban import twin
from laban.estimators import (
    FILTERS,
    LabanFilter,
    LabanFilterSettings,
    SeedFilter,
    SeedFilterSettings,
    SmoothFilterSettings,
    estimate,
    settings_for,
)
from laban.evaluation.logs import log_errors
from laban.replay import sample_periods

RATE = 200.0


def ideal(scenario: str, duration: float, seed: int = 1) -> twin.Simulation:
    """A board with the datasheets' noise but no offsets, scale or iron errors."""
    return twin.simulate(
        scenario,
        duration,
        RATE,
        seed,
        imu_errors=twin.ImuErrors.ideal(),
        magnetometer_errors=twin.MagnetometerErrors.ideal(),
    )


def run(sim: twin.Simulation, name: str) -> np.ndarray:
    log = sim.log
    settings = settings_for(name, float(log.meta["declination_deg"]))
    return estimate(log.gyr, log.acc, log.mag, sample_periods(log.t), filter=name, settings=settings).quaternions


def errors(sim: twin.Simulation, quaternions: np.ndarray) -> tuple[float, float, np.ndarray, np.ndarray]:
    """RMS inclination and heading error, and both per sample (NaN in the first second)."""
    series, summary = log_errors(sim.log, quaternions)
    counted = series.counted
    return (
        summary.inclination,
        summary.heading,
        np.where(counted, series.inclination, np.nan),
        np.where(counted, series.heading, np.nan),
    )


# Tolerances, degrees RMS, on an ideal board (noise only). The sensors' own noise sets
# the floor: the HMC5883L's 0.2 µT over a 35 µT horizontal field is 0.3° per sample
# (averaged down by every estimator), the accelerometer's 400 µg/√Hz is 0.35° per
# sample at the seed's bandwidth; the rest is each design's response to motion.
LIMITS = {
    # scenario: {estimator: (inclination RMS, heading RMS)}
    "static": {"seed": (0.3, 0.6), "laban": (0.2, 0.3), "smooth": (0.2, 0.3)},
    "tour": {"seed": (0.3, 0.8), "laban": (0.2, 0.4), "smooth": (0.2, 0.3)},
    "rotations": {"seed": (3.0, 6.0), "laban": (0.6, 0.8), "smooth": (0.6, 0.8)},
    "accel-bursts": {"seed": (12.0, 8.0), "laban": (1.5, 1.0), "smooth": (1.5, 1.0)},
    "vibration": {"seed": (6.0, 6.0), "laban": (1.0, 1.0), "smooth": (1.0, 1.0)},
}


@pytest.mark.parametrize("scenario", sorted(LIMITS))
def test_each_estimator_tracks_the_truth(scenario):
    sim = ideal(scenario, 40.0)
    for name in FILTERS:
        inclination, heading, _, _ = errors(sim, run(sim, name))
        limit_inclination, limit_heading = LIMITS[scenario][name]
        assert inclination < limit_inclination, (scenario, name, inclination)
        assert heading < limit_heading, (scenario, name, heading)


def test_linear_acceleration_does_not_tilt_laban():
    """1 s pushes of 3-8 m/s²: the seed's tilt follows the accelerometer (tens of degrees),
    laban's stays within 2° throughout."""
    sim = ideal("accel-bursts", 60.0)
    _, _, seed_inclination, _ = errors(sim, run(sim, "seed"))
    _, _, laban_inclination, _ = errors(sim, run(sim, "laban"))
    assert np.nanmax(laban_inclination) < 2.0
    assert np.nanmax(seed_inclination) > 5 * np.nanmax(laban_inclination)


def _earth_frame_floor(sim: twin.Simulation, time_constant: float) -> float:
    """RMS tilt of the accelerometer turned into the Earth frame by the *true* orientation
    (scipy) and low-passed by two first-order stages of time_constant/2 each: what a
    filter that averages gravity in an inertial frame over that time can do at best when
    the acceleration does not average out (turns, a held curve). Degrees, after 5 s."""
    log = sim.log
    earth = Rotation.from_quat(log.truth[:, [1, 2, 3, 0]]).apply(log.acc)
    dt = np.diff(log.t, prepend=log.t[0])
    stage1 = earth[0].copy()
    stage2 = earth[0].copy()
    tilt = np.empty(len(earth))
    for k, (value, step) in enumerate(zip(earth, dt, strict=True)):
        gain = min(1.0, 2.0 * step / time_constant)
        stage1 += gain * (value - stage1)
        stage2 += gain * (stage1 - stage2)
        tilt[k] = np.degrees(np.arctan2(np.hypot(stage2[0], stage2[1]), stage2[2]))
    return float(np.sqrt(np.mean(tilt[log.t > 5.0] ** 2)))


@pytest.mark.parametrize("scenario", ["shaking", "walking", "running", "swing", "vehicle"])
def test_translation_with_rotation_costs_laban_no_more_than_physics(scenario):
    """The twin's strong translation with rotation (issue 8: held-back recordings where the
    previous estimator lost 2-5°): laban's inclination comes within 25 % (and 0.3° of
    noise) of the floor that low-pass filtering gravity in the true Earth frame with the
    same time constant sets, and its heading stays within 1.5° RMS."""
    sim = ideal(scenario, 60.0)
    inclination, heading, _, _ = errors(sim, run(sim, "laban"))
    floor = _earth_frame_floor(sim, LabanFilterSettings().accel_time_constant)
    assert inclination < 1.25 * floor + 0.3, (scenario, inclination, floor)
    assert heading < 1.5, (scenario, heading)


def test_magnetic_disturbance_heading_holds_and_recovers():
    """Ferrous objects pass by (15-40 µT): laban keeps heading within 3° throughout, and
    5 s after each pass (the twin's event list) it is back within 1°."""
    sim = ideal("magnetic-disturbance", 60.0)
    _, _, _, heading = errors(sim, run(sim, "laban"))
    assert np.nanmax(heading) < 3.0
    t = sim.log.t
    events = [e for e in sim.truth["events"] if e["kind"] == "magnetic-disturbance" and e["end_s"] + 6 < t[-1]]
    assert events
    for event in events:
        after = (t > event["end_s"] + 5.0) & (t < event["end_s"] + 6.0)
        assert np.nanmax(heading[after]) < 1.0, event


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_gyro_offset_is_learned_at_rest(seed):
    """A fresh board, its gyro uncalibrated: offsets as the twin draws them (N(0, 5 °/s)
    per axis, the MPU6050's zero-rate spread; here 3-10 °/s), held still. The rest is
    detected within 2.5 s and its first block's mean is the bias, as the Kalman gain
    P/(P + σ²/n) says when the bias is uncertain: within 0.05 °/s 1.5 s after the rest is
    declared (a gain fixed at restBiasTimeConstant's, 2 s, had 37 % of it left), and
    the uncertainty laban reports covers the error left; the tilt the offset caused before
    the rest is levelled within the hold."""
    rng = np.random.default_rng(100 + seed)
    offset = np.radians(np.clip(rng.normal(0.0, 5.0, 3), -20.0, 20.0))
    errors_ = twin.ImuErrors.ideal()
    board = twin.ImuErrors(**{**errors_.__dict__, "gyro_bias": offset})
    sim = twin.simulate(
        "static", 30.0, RATE, seed, imu_errors=board, magnetometer_errors=twin.MagnetometerErrors.ideal()
    )
    f = LabanFilter(LabanFilterSettings(declination=float(sim.log.meta["declination_deg"])))
    hold = slice(0, int(4.0 * RATE))
    f.run(sim.log.gyr[hold], sim.log.acc[hold], sim.log.mag[hold], 1 / RATE)
    assert f.diagnostics.still
    error = np.abs(np.degrees(f.diagnostics.gyro_bias) - np.degrees(offset))
    assert np.max(error) < 0.05, (np.degrees(offset), error)
    assert np.max(error) < 3.0 * f.diagnostics.bias_uncertainty + 0.005
    # The tilt the offset caused before the rest was found is levelled at rest with
    # REST_ACCEL_TIME_CONSTANT (1 s; with accelTimeConstant's 4 s it was 1-4° at 8 s).
    rest = slice(hold.stop, int(7.9 * RATE))
    q = f.run(sim.log.gyr[rest], sim.log.acc[rest], sim.log.mag[rest], 1 / RATE)[-1]
    truth = sim.log.truth[rest.stop - 1]
    up = [Rotation.from_quat([p[1], p[2], p[3], p[0]]).inv().apply([0.0, 0.0, 1.0]) for p in (q, truth)]
    tilt = np.degrees(np.arccos(np.clip(np.dot(up[0], up[1]), -1.0, 1.0)))
    assert tilt < 0.2, tilt


def test_wrong_start_converges():
    """The first accelerometer reading knocked 4 g sideways (76° of tilt): averaged away as
    1/n at start, within 0.8° after 5 s (as the C test checks)."""
    sim = ideal("tour", 10.0)
    acc = sim.log.acc.copy()
    acc[0] += [4 * 9.81, 0, 0]
    q = LabanFilter(LabanFilterSettings(declination=float(sim.log.meta["declination_deg"]))).run(
        sim.log.gyr, acc, sim.log.mag, 1 / RATE
    )
    _, _, inclination, _ = errors(sim, q)
    assert np.nanmax(inclination[int(5 * RATE) :]) < 0.8


def test_rotation_about_body_x_is_roll():
    """Independent of the twin: turning about body X at 30 °/s from level, with gravity
    and field turned accordingly (scipy), shows up as roll only, for every estimator."""
    count = 600
    angles = np.radians(30.0) * np.arange(count) / RATE
    body = Rotation.from_rotvec(np.column_stack([angles, np.zeros(count), np.zeros(count)]))
    gyr = np.tile([np.radians(30.0), 0.0, 0.0], (count, 1))
    acc = body.inv().apply([0.0, 0.0, 9.81])
    mag = body.inv().apply([25.0, 0.0, -40.0])
    for name in FILTERS:
        euler = estimate(gyr, acc, mag, 1 / RATE, filter=name).euler
        np.testing.assert_allclose(euler[-1, 0], 30.0 * (count - 1) / RATE, atol=0.5, err_msg=name)
        assert abs(euler[-1, 1]) < 0.5, name
        assert min(euler[-1, 2], 360 - euler[-1, 2]) < 0.5, name


def test_fast_turn_at_a_low_rate_is_integrated_to_its_angle():
    """A turn about the vertical at up to 460 °/s (inside the MPU6050's ±500 °/s) sampled
    at 50 Hz, with no field to correct the heading: about a fixed axis the samples'
    turns add, so the truth between two samples is Σ ω·dt (no coning). A first-order
    strapdown step (1, ω·dt/2) falls short by (ω·dt)³/12 a sample, 0.58° in these 2 s."""
    rate, count = 50.0, 200
    t = np.arange(count) / rate
    w = np.radians(460.0) * (0.6 + 0.4 * np.sin(2 * np.pi * 0.7 * t))
    gyr = np.column_stack([np.zeros(count), np.zeros(count), w])
    acc = np.tile([0.0, 0.0, 9.81], (count, 1))
    mag = np.full((count, 3), np.nan)
    first, last = 50, 150
    expected = Rotation.from_rotvec([0.0, 0.0, w[first + 1 : last + 1].sum() / rate])
    for name in ("laban", "smooth"):
        q = estimate(gyr, acc, mag, 1 / rate, filter=name).quaternions
        body = Rotation.from_quat(q[:, [1, 2, 3, 0]])
        turned = body[first].inv() * body[last]
        assert np.degrees((turned * expected.inv()).magnitude()) < 0.02, name


def test_split_blocks_and_single_samples_equal_one_batch():
    sim = ideal("random", 8.0)
    log = sim.log
    whole = LabanFilter().run(log.gyr, log.acc, log.mag, 1 / RATE)
    first = LabanFilter()
    a = first.run(log.gyr[:777], log.acc[:777], log.mag[:777], 1 / RATE)
    saved = first.copy()
    first.run(log.gyr[777:900], log.acc[777:900], log.mag[777:900], 1 / RATE)  # goes on: saved is apart
    b = saved.run(log.gyr[777:], log.acc[777:], log.mag[777:], 1 / RATE)
    np.testing.assert_array_equal(np.vstack([a, b]), whole)
    single = LabanFilter()
    steps = np.array([single.update(log.gyr[k], log.acc[k], log.mag[k], 1 / RATE) for k in range(300)])
    np.testing.assert_array_equal(steps, whole[:300])
    seed = SeedFilter()
    np.testing.assert_array_equal(
        np.vstack(
            [
                seed.run(log.gyr[:500], log.acc[:500], log.mag[:500], 1 / RATE),
                seed.copy().run(log.gyr[500:], log.acc[500:], log.mag[500:], 1 / RATE),
            ]
        ),
        SeedFilter().run(log.gyr, log.acc, log.mag, 1 / RATE),
    )


def test_missing_nan_and_zero_magnetometer_samples():
    sim = ideal("tour", 20.0)
    mag = sim.log.mag.copy()
    mag[::7] = 0.0
    mag[3::11] = np.nan
    mag[5::13] = np.inf
    for name in FILTERS:
        q = run_with(sim, mag, name)
        assert np.all(np.isfinite(q)), name
        _, heading, _, _ = errors(sim, q)
        assert heading < 1.0, name
    for name in FILTERS:
        result = estimate(sim.log.gyr, sim.log.acc, None, 1 / RATE, filter=name)
        assert np.all(np.isfinite(result.quaternions)), name


def run_with(sim: twin.Simulation, mag: np.ndarray, name: str) -> np.ndarray:
    settings = settings_for(name, float(sim.log.meta["declination_deg"]))
    return estimate(sim.log.gyr, sim.log.acc, mag, 1 / RATE, filter=name, settings=settings).quaternions


def test_bad_input_is_named():
    gyr, acc = np.zeros((5, 3)), np.tile([0, 0, 9.8], (5, 1))
    with pytest.raises(ValueError, match="acc has 4 rows but gyr has 5"):
        estimate(gyr, acc[:4], None, 0.01)
    with pytest.raises(ValueError, match=r"gyr must have shape \(N, 3\)"):
        estimate(np.zeros((5, 2)), acc, None, 0.01)
    with pytest.raises(ValueError, match="mag has 3 rows"):
        estimate(gyr, acc, np.zeros((3, 3)), 0.01)
    with pytest.raises(ValueError, match="dt must be finite and not negative"):
        estimate(gyr, acc, None, [0.01, 0.01, -0.01, 0.01, 0.01])
    with pytest.raises(ValueError, match="unknown filter 'kalman'"):
        estimate(gyr, acc, None, 0.01, filter="kalman")
    with pytest.raises(TypeError, match="smooth filter takes SmoothFilterSettings"):
        estimate(gyr, acc, None, 0.01, filter="smooth", settings=LabanFilterSettings())
    assert isinstance(settings_for("smooth"), SmoothFilterSettings)
    assert isinstance(settings_for("seed"), SeedFilterSettings)


def _header_defaults(header: str, macro: str) -> dict[str, float]:
    """The `.field = value` pairs of a defaults macro in a C header (values in user units)."""
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "src/core" / header).read_text(encoding="utf-8")
    body = text[text.index(f"#define {macro}") :].split("\n\n", 1)[0]
    return {name: float(value) for name, value in re.findall(r"\.(\w+) = (-?[0-9.]+)f", body)}


def _snake(name: str) -> str:
    return "".join("_" + c.lower() if c.isupper() else c for c in name)


def test_settings_defaults_come_from_the_core():
    """The Python defaults are the C headers' documented ones (read from the compiled
    core, checked here against the headers' text), in the same user units."""
    laban = LabanFilterSettings()
    written = _header_defaults("LabanFilter.h", "LABAN_FILTER_DEFAULTS")
    assert len(written) >= 15
    for name, value in written.items():
        assert getattr(laban, _snake(name)) == pytest.approx(value), name
    rest = _header_defaults("LabanStillness.h", "LABAN_STILLNESS_DEFAULTS")
    assert len(rest) == 6
    for name, value in rest.items():
        assert getattr(laban.rest, _snake(name)) == pytest.approx(value), name
    assert repr(laban.bias_instability) == "0.01"  # the decimal written, not float32's digits
    assert SeedFilterSettings().tilt.r == pytest.approx(0.12)
