"""Calibration against the twin's truth over many seeds and distortions, against an
independent Li-Griffiths fit and the magcal package on a real MPU6050 + HMC5883L
recording, and bad input refused with its cause."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from scipy.spatial.transform import Rotation

from laban import importers, twin
from laban.attitude import heading
from laban.calibration import (
    Calibration,
    CalibrationError,
    calibrate_accelerometer,
    calibrate_gyroscope,
    calibrate_log,
    calibrate_magnetometer,
    report,
)
from laban.calibration.calfile import checksum
from laban.calibration.gyro_matrix import calibrate_gyro_matrix
from laban.cli import main
from laban.geometry import apply_calibration, euler_from_quaternion
from laban.logfile import Log, read_log
from laban.stillness import runs
from laban.twin import scenarios
from laban.twin.imu import ImuErrors
from laban.twin.magnetometer import MagnetometerErrors
from laban.twin.motion import Trajectory

ROOT = Path(__file__).resolve().parents[2]

# (seed, latitude, longitude, soft-iron scale, hard-iron scale): places from Hanoi to
# Cape Town and Tromsø, distortions from mild to twice the twin's usual.
CASES = [
    (1, 21.03, 105.85, 1.0, 1.0),
    (2, -33.92, 18.42, 1.0, 1.0),
    (3, 69.65, 18.96, 1.0, 1.0),
    (4, 52.52, 13.40, 2.0, 1.0),
    (5, 21.03, 105.85, 1.0, 2.5),
    (6, -12.0, -77.0, 2.0, 2.0),
    (7, 40.0, -100.0, 0.5, 0.5),
    (8, 1.35, 103.82, 1.5, 1.5),
]


def board(seed: int, soft: float, hard: float) -> MagnetometerErrors:
    drawn = MagnetometerErrors.draw(np.random.default_rng(1000 + seed))
    distortion = np.eye(3) + soft * (drawn.distortion - np.eye(3))
    return MagnetometerErrors(hard * drawn.hard_iron, distortion, clock_error=drawn.clock_error)


@pytest.mark.parametrize(("seed", "latitude", "longitude", "soft", "hard"), CASES)
def test_recovers_the_true_hard_and_soft_iron(seed, latitude, longitude, soft, hard):
    errors = board(seed, soft, hard)
    simulation = twin.simulate(
        "calibration", 110.0, 200.0, seed, latitude, longitude, 0.0, "2026-06-01", magnetometer_errors=errors
    )
    truth = simulation.truth
    field = truth["earth"]["field"]["total_ut"]
    result = calibrate_log(simulation.log, ("accel", "mag"))
    mag = result.mag
    assert mag is not None
    hard_error = np.linalg.norm(mag.hard_iron - errors.hard_iron)
    soft_error = np.linalg.norm(mag.soft_iron - errors.soft_iron) / np.linalg.norm(errors.soft_iron)
    assert hard_error < 0.005 * field, f"hard iron off by {hard_error:.3f} µT"
    assert soft_error < 0.005, f"soft iron off by {100 * soft_error:.3f} %"
    assert mag.quality.spread_ut < 1.2 * errors.noise
    # No worse than the board's true calibration on the same readings (strong soft iron
    # magnifies the noise itself: A's eigenvalues reach 1.28 in case 8).
    readings = simulation.log.mag[np.all(np.isfinite(simulation.log.mag), axis=1)]
    true_spread = np.linalg.norm(apply_calibration(errors.hard_iron, errors.soft_iron, readings), axis=1).std()
    assert mag.quality.spread_ut < 1.01 * true_spread
    # The independent check: dip from gravity and field against the WMM inclination.
    assert mag.quality.dip_deg == pytest.approx(truth["earth"]["field"]["inclination_deg"], abs=0.5)
    assert not mag.quality.warnings


@pytest.mark.parametrize("seed", [11, 12, 13, 14])
def test_heading_on_a_tour_after_calibration(seed):
    """Calibrate from a tumble, then check the same board's compass tour (same seed:
    same board). Each still hold's mean tilt-compensated heading lies within 0.5° RMS
    of the truth; single samples add the sensors' noise (0.41° RMS with the board's
    true calibration), so they are held to 0.7°."""
    calibration = calibrate_log(twin.simulate("calibration", 110.0, 200.0, seed).log).calibration
    tour = twin.simulate("tour", 120.0, 200.0, seed)
    corrected = calibration.apply(tour.log)
    present = np.all(np.isfinite(corrected.mag), axis=1)
    held = np.concatenate([[False], np.linalg.norm(np.diff(tour.log.truth, axis=0), axis=1) < 1e-9])
    estimate = np.full(len(tour.log), np.nan)
    estimate[present] = heading(corrected.acc[present], corrected.mag[present], calibration.declination_deg)
    error = (estimate - euler_from_quaternion(tour.log.truth)[:, 2] + 180.0) % 360.0 - 180.0
    holds = [np.nanmean(error[start:end]) for start, end in runs(held) if np.isfinite(error[start:end]).sum() > 10]
    assert len(holds) > 50
    hold_rms = float(np.sqrt(np.mean(np.square(holds))))
    sample_rms = float(np.sqrt(np.nanmean(error[held] ** 2)))
    assert hold_rms < 0.5, f"heading RMS over holds {hold_rms:.3f}°"
    assert sample_rms < 0.7, f"heading RMS over samples {sample_rms:.3f}°"
    # Uncalibrated, the same readings are degrees off.
    raw = heading(tour.log.acc[held & present], tour.log.mag[held & present], calibration.declination_deg)
    truth = euler_from_quaternion(tour.log.truth[held & present])[:, 2]
    assert np.sqrt(np.mean(((raw - truth + 180) % 360 - 180) ** 2)) > 5 * sample_rms


def test_gyro_bias_and_temperature():
    simulation = twin.simulate("calibration", 30.0, 200.0, seed=21)
    result = calibrate_gyroscope(simulation.log.t, simulation.log.gyr, simulation.log.acc, simulation.log.mag,
                                 simulation.log.extra["temp"])  # fmt: skip
    true_bias = np.array(simulation.truth["mpu6050"]["gyro_bias"])
    assert np.degrees(np.abs(result.bias - true_bias)).max() < 0.02
    assert result.temperature_c == pytest.approx(25.0, abs=0.5)
    assert result.quality.still_seconds > 4.0


def test_accelerometer_ellipsoid_and_six_position():
    simulation = twin.simulate("calibration", 110.0, 200.0, seed=22)
    truth = simulation.truth["mpu6050"]
    gravity = simulation.truth["earth"]["gravity_ms2"]
    log = simulation.log
    fit = calibrate_accelerometer(log.t, log.acc, log.gyr, gravity)
    # 27 orientations of ~150 samples, 0.063 m/s² noise each: about 0.3 mg (1σ) per axis.
    assert np.abs(fit.offset - truth["accel_bias"]).max() < 0.0098  # 1 mg
    corrected = fit.apply(log.acc)
    held = np.concatenate([[False], np.linalg.norm(np.diff(log.truth, axis=0), axis=1) < 1e-9])
    norms = np.linalg.norm(corrected[held], axis=1)
    assert norms.mean() == pytest.approx(gravity, abs=0.003)
    assert abs(np.linalg.norm(log.acc[held], axis=1).mean() - gravity) > 5 * abs(norms.mean() - gravity)
    six = twin.simulate("six-position", 40.0, 200.0, seed=22)
    by_faces = calibrate_accelerometer(six.log.t, six.log.acc, six.log.gyr, gravity, method="six-position")
    assert len(by_faces.quality.faces_up) == 6
    assert np.abs(by_faces.offset - six.truth["mpu6050"]["accel_bias"]).max() < 0.01
    scale = np.diag(np.linalg.inv(six.truth["mpu6050"]["accel_matrix"]))
    np.testing.assert_allclose(np.diag(by_faces.matrix), scale, rtol=1e-3)


def li_griffiths(points: np.ndarray, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """A plain Li & Griffiths / Magneto fit, written here independently of Laban."""
    x, y, z = points.T
    d = np.array([x * x, y * y, z * z, 2 * y * z, 2 * x * z, 2 * x * y, 2 * x, 2 * y, 2 * z, np.ones_like(x)])
    s = d @ d.T
    c = np.zeros((6, 6))
    c[:3, :3] = [[-1, 1, 1], [1, -1, 1], [1, 1, -1]]
    c[3:, 3:] = -4 * np.eye(3)
    s22inv = np.linalg.inv(s[6:, 6:])
    eigenvalues, eigenvectors = np.linalg.eig(np.linalg.inv(c) @ (s[:6, :6] - s[:6, 6:] @ s22inv @ s[6:, :6]))
    v1 = eigenvectors[:, np.argmax(eigenvalues.real)].real
    v2 = -s22inv @ s[6:, :6] @ v1
    a, b, cc, f, g, h = v1
    q = np.array([[a, h, g], [h, b, f], [g, f, cc]])
    u = v2[:3]
    centre = -np.linalg.solve(q, u)
    m = q / (centre @ q @ centre - v2[3])
    w, v = np.linalg.eigh(m)
    return centre, radius * (v * np.sqrt(w)) @ v.T


def relative_spread(corrected: np.ndarray) -> float:
    norms = np.linalg.norm(corrected, axis=1)
    return float(np.std(norms) / np.mean(norms))


def test_real_recording_beats_li_griffiths_and_magcal(test_data):
    log = importers.import_sunsided(test_data / "mpu6050-hmc5883l" / "set-1" / "tilt-sphere")
    points = log.mag[np.all(np.isfinite(log.mag), axis=1)]
    field = 50.0  # the set's place is unknown; any scale, the same for every method
    laban_fit = calibrate_magnetometer(log.mag, field)
    laban_spread = relative_spread(laban_fit.apply(points))
    centre, matrix = li_griffiths(points, field)
    algebraic_spread = relative_spread((points - centre) @ matrix)
    from magcal import MagnetometerCalibrator

    calibrator = MagnetometerCalibrator()
    calibrator.raw_data = points.tolist()
    parameters = calibrator.ellipsoid_fit(points)
    magcal_spread = relative_spread((points - parameters["center"]) @ parameters["transform_matrix"].T)
    raw_spread = relative_spread(points - points.mean(axis=0))
    print(f"spread of |m_c|: laban {100 * laban_spread:.3f} %, Li-Griffiths {100 * algebraic_spread:.3f} %, "
          f"magcal {100 * magcal_spread:.3f} %, raw {100 * raw_spread:.2f} %")  # fmt: skip
    assert laban_spread <= algebraic_spread
    assert laban_spread <= magcal_spread
    assert laban_spread < 0.1 * raw_spread


def test_too_few_samples_one_plane_nan_and_overflow():
    rng = np.random.default_rng(3)
    field = np.array([38.8, -1.2, -24.2])
    with pytest.raises(CalibrationError, match="only 50 magnetometer readings"):
        calibrate_magnetometer(rng.normal(size=(50, 3)) * 40, 45.7)
    # Turning about the vertical only: a ring of readings.
    angles = np.radians(np.linspace(0, 720, 2000))
    ring = np.column_stack(
        [field[0] * np.cos(angles) + 10, -field[0] * np.sin(angles) - 5, np.full_like(angles, field[2])]
    ) + rng.normal(0, 0.2, (2000, 3))
    with pytest.raises(CalibrationError, match=r"cover \d+ % of the directions.*turn the sensor"):
        calibrate_magnetometer(ring, 45.7)
    # NaN rows are skipped (no sample), non-finite readings dropped and counted.
    simulation = twin.simulate("calibration", 90.0, 200.0, seed=31)
    mag = simulation.log.mag.copy()
    rows = np.flatnonzero(np.all(np.isfinite(mag), axis=1))
    mag[rows[:7], 1] = np.inf
    result = calibrate_magnetometer(mag, simulation.truth["earth"]["field"]["total_ut"])
    assert result.quality.dropped_invalid == 7
    assert result.quality.samples == len(rows) - 7


def test_overflow_samples_are_dropped_and_counted():
    errors = MagnetometerErrors(np.array([150.0, 0.0, 0.0]), np.eye(3))
    simulation = twin.simulate("calibration", 110.0, 200.0, seed=32, magnetometer_errors=errors)
    assert simulation.magnetometer.overflows > 0
    result = calibrate_log(simulation.log, ("mag",))
    assert result.mag is not None
    assert result.mag.quality.dropped_overflow == simulation.magnetometer.overflows
    assert np.linalg.norm(result.mag.hard_iron - errors.hard_iron) < 0.5


def test_log_without_magnetometer_and_unknown_place():
    simulation = twin.simulate("calibration", 30.0, 200.0, seed=33)
    no_mag = Log(t=simulation.log.t, acc=simulation.log.acc, gyr=simulation.log.gyr)
    with pytest.raises(CalibrationError, match="no magnetometer columns"):
        calibrate_log(no_mag, ("mag",))
    no_place = Log(t=simulation.log.t, acc=simulation.log.acc, gyr=simulation.log.gyr, mag=simulation.log.mag)
    with pytest.raises(CalibrationError, match=r"field strength is unknown.*--field-ut"):
        calibrate_log(no_place, ("mag",))


def test_moving_during_gyro_calibration_is_refused():
    moving = twin.simulate("random", 20.0, 200.0, seed=34)
    with pytest.raises(CalibrationError, match="the sensor moved: no still period of 2 s"):
        calibrate_gyroscope(moving.log.t, moving.log.gyr, moving.log.acc)
    # A slow steady turn about the vertical fools the gyro and accelerometer, not the magnetometer.
    from laban.twin.motion import Trajectory
    from laban.twin.scenarios import Z_AXIS, orientation

    trajectory = Trajectory(orientation(0, 0, 0)).turn_by(Z_AXIS, 40.0, 20.0)
    sample = trajectory.sample(np.arange(0, 20, 0.005))
    rate = np.full_like(sample.angular_rate, 0.0)
    rate[:, 2] = np.radians(2.0)
    gyr = rate + np.random.default_rng(1).normal(0, 0.0014, rate.shape)
    acc = np.tile([0.0, 0.0, 9.8], (len(rate), 1)) + np.random.default_rng(2).normal(0, 0.04, rate.shape)
    mag = np.asarray(sample.orientation.inv().apply([38.0, 0.0, -24.0]))
    with pytest.raises(CalibrationError, match="magnetometer turned"):
        calibrate_gyroscope(sample.t, gyr, acc, mag)


def test_too_few_orientations_for_the_accelerometer():
    simulation = twin.simulate("static", 25.0, 200.0, seed=35, imu_errors=ImuErrors.ideal())
    log = simulation.log
    with pytest.raises(CalibrationError, match=r"still in \d distinct orientations.*at least 9"):
        calibrate_accelerometer(log.t, log.acc, log.gyr, 9.79)
    with pytest.raises(CalibrationError, match=r"missing: .*facing the ceiling"):
        calibrate_accelerometer(log.t, log.acc, log.gyr, 9.79, method="six-position")


def test_calibration_file_round_trip_merge_and_upload_line(tmp_path):
    simulation = twin.simulate("calibration", 110.0, 200.0, seed=36)
    calibration = calibrate_log(simulation.log).calibration
    path = calibration.write(tmp_path / "cal.json")
    back = Calibration.read(path)
    np.testing.assert_array_equal(back.soft_iron, calibration.soft_iron)
    np.testing.assert_array_equal(back.gyro_bias, calibration.gyro_bias)
    assert back.declination_deg == pytest.approx(simulation.log.meta["declination_deg"], abs=1e-3)
    gyro_only = Calibration(gyro_bias=np.array([0.1, 0.2, 0.3]))
    merged = back.merged(gyro_only)
    np.testing.assert_array_equal(merged.gyro_bias, [0.1, 0.2, 0.3])
    np.testing.assert_array_equal(merged.hard_iron, back.hard_iron)
    line = calibration.upload_line()
    body, _, check = line[1:].partition("*")
    value = 0
    for character in body:
        value ^= ord(character)
    assert check == f"{value:02X}" == f"{checksum(body):02X}"
    fields = body.split(",")
    assert fields[:3] == ["LBCAL", "2", "31"] and len(fields) == 3 + 35
    np.testing.assert_allclose(np.array(fields[6:15], float).reshape(3, 3), calibration.gyro_matrix, rtol=1e-6)
    # the board's parser (the C core) takes it, every number the float32 of its text
    read = Calibration.from_upload_line(line)
    np.testing.assert_array_equal(read.hard_iron, np.array(fields[27:30], np.float32))
    np.testing.assert_allclose(read.soft_iron, calibration.soft_iron, rtol=1e-6)
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "laban-calibration", "version": 1, "hard_iron": [1, 2]}')
    with pytest.raises(CalibrationError, match="hard_iron must be 3 finite numbers"):
        Calibration.read(bad)


def test_c_header_compiles_and_corrects_as_python_does(tmp_path):
    simulation = twin.simulate("calibration", 110.0, 200.0, seed=37)
    calibration = calibrate_log(simulation.log).calibration
    (tmp_path / "cal.h").write_text(calibration.c_header())
    program = tmp_path / "main.c"
    program.write_text(
        '#include <stdio.h>\n#include "cal.h"\n'
        "int main(void) {\n"
        "  LabanVector3 m = LabanCalibrationApply(&labanMagCalibration, LabanVector3Make(30.0f, -20.0f, 10.0f));\n"
        "  LabanVector3 a = LabanCalibrationApply(&labanAccelCalibration, LabanVector3Make(0.1f, 0.2f, 9.7f));\n"
        "  LabanVector3 g = LabanCalibrationApply(&labanGyroCalibration, LabanVector3Make(0.5f, -0.3f, 0.2f));\n"
        '  printf("%.6f %.6f %.6f %.6f %.6f %.6f %.4f %.6f %.6f %.6f\\n", m.x, m.y, m.z, a.x, a.y, a.z,\n'
        "         LABAN_DECLINATION_DEG, g.x, g.y, g.z);\n"
        "  return 0;\n}\n"
    )
    binary = tmp_path / "main"
    core = ROOT / "src" / "core"
    subprocess.run(
        ["gcc", "-std=c99", "-Wall", "-Wextra", "-Werror", f"-I{core}", f"-I{tmp_path}", str(program),
         str(core / "LabanCalibration.c"), str(core / "LabanVector.c"), "-lm", "-o", str(binary)],
        check=True,
    )  # fmt: skip
    values = np.array(subprocess.run([str(binary)], capture_output=True, text=True, check=True).stdout.split(), float)
    np.testing.assert_allclose(values[:3], calibration.apply(_one_row(30.0, -20.0, 10.0)).mag[0], rtol=1e-5)
    np.testing.assert_allclose(values[3:6], calibration.apply(_one_row(0.1, 0.2, 9.7, acc=True)).acc[0], rtol=1e-5)
    assert values[6] == pytest.approx(calibration.declination_deg, abs=1e-3)
    gyro = Log(t=np.zeros(1), acc=np.zeros((1, 3)), gyr=np.array([[0.5, -0.3, 0.2]]))
    np.testing.assert_allclose(values[7:10], calibration.apply(gyro).gyr[0], rtol=1e-5)


def _one_row(x: float, y: float, z: float, acc: bool = False) -> Log:
    vector = np.array([[x, y, z]])
    return Log(t=np.zeros(1), acc=vector if acc else np.zeros((1, 3)), gyr=np.zeros((1, 3)), mag=vector)


def test_command_line_calibrate_apply_and_plot(tmp_path):
    log_path = tmp_path / "tumble.csv"
    twin.simulate("calibration", 110.0, 200.0, seed=38).write(log_path)
    runner = CliRunner()
    result = runner.invoke(main, ["calibrate", "all", str(log_path), "-o", str(tmp_path / "cal.json"),
                                  "--plot", str(tmp_path / "fit.png")])  # fmt: skip
    assert result.exit_code == 0, result.output
    for words in ("gyroscope:", "accelerometer (ellipsoid):", "hard iron", "coverage", "dip check"):
        assert words in result.output
    assert (tmp_path / "cal.h").exists() and (tmp_path / "cal.txt").read_text().startswith("$LBCAL,2,31,")
    assert (tmp_path / "fit.png").stat().st_size > 20_000
    again = runner.invoke(main, ["calibrate", "gyro", str(log_path), "-o", str(tmp_path / "cal.json")])
    assert again.exit_code == 0 and "updated gyro" in again.output
    assert Calibration.read(tmp_path / "cal.json").hard_iron is not None  # merged, not replaced
    out = tmp_path / "calibrated.csv"
    applied = runner.invoke(main, ["apply", str(tmp_path / "cal.json"), str(log_path), "-o", str(out)])
    assert applied.exit_code == 0 and "gyro+matrix,accel,mag calibrated" in applied.output
    calibrated = read_log(out)
    present = np.all(np.isfinite(calibrated.mag), axis=1)
    field = calibrated.meta["field_ut"]
    assert np.linalg.norm(calibrated.mag[present], axis=1).std() < 0.01 * field
    refused = runner.invoke(main, ["calibrate", "mag", str(log_path), "--field-ut", "0.5"])
    assert refused.exit_code == 2  # out of range for a field strength
    moving = tmp_path / "moving.csv"
    twin.simulate("random", 10.0, 200.0, seed=39).write(moving)
    failed = runner.invoke(main, ["calibrate", "gyro", str(moving)])
    assert failed.exit_code == 1 and "the sensor moved" in failed.output


@pytest.mark.parametrize("seed", [41, 42])
def test_gyroscope_matrix_from_the_tumble(seed):
    """The tumble's turns between holds give G with ω_true = G (ω − bias). The twin's chip
    reads ω_m = M ω + bias: G·M must be the identity up to a small rotation (the frame the
    calibrated accelerometer defines, whose antisymmetric cross-axis gravity cannot see),
    and the turns must agree with the holds far better than without G."""
    simulation = twin.simulate("calibration", 110.0, 200.0, seed=seed)
    result = calibrate_log(simulation.log)
    assert result.gyro_matrix is not None, result.gyro_matrix_skipped
    true_matrix = np.array(simulation.truth["mpu6050"]["gyro_matrix"])
    product = result.gyro_matrix.matrix @ true_matrix
    rotation = Rotation.from_matrix(product)  # the nearest rotation
    assert np.abs(product - rotation.as_matrix()).max() < 0.004  # scale and skew recovered to 0.4 %
    assert np.degrees(rotation.magnitude()) < 1.5
    quality = result.gyro_matrix.quality
    assert quality.residual_after_deg < 0.35 * quality.residual_before_deg
    assert result.calibration.gyro_matrix is not None and "gyro_matrix" in result.calibration.quality
    assert "between still holds agree" in report(result)


def _yaw_turns(duration: float, rng: np.random.Generator) -> Trajectory:
    """Level holds of 2.5 s with turns of 40-80° about the vertical between them."""
    heading_deg = 0.0
    trajectory = Trajectory(scenarios.orientation(0.0, 0.0, heading_deg)).hold(3.0)
    while trajectory.duration < duration:
        heading_deg += float(rng.uniform(40.0, 80.0))
        trajectory.turn_to(scenarios.orientation(0.0, 0.0, heading_deg), 1.5).hold(2.5)
    return trajectory


def test_gyroscope_matrix_needs_turns_about_every_axis(monkeypatch):
    """Holds and turns about the vertical only leave six of G's nine entries unseen: the fit
    is refused as turned about too few axes. A compass tour, whose 1 s stops are too short
    to average, is refused for its holds."""
    monkeypatch.setitem(scenarios.SCENARIOS, "yaw-turns", _yaw_turns)
    log = twin.simulate("yaw-turns", 40.0, 200.0, seed=43, imu_errors=ImuErrors.ideal()).log
    with pytest.raises(CalibrationError, match=r"too few axes \(condition (inf|\d+)\)"):
        calibrate_gyro_matrix(log.t, log.gyr, log.acc, log.mag, np.zeros(3))
    tour = twin.simulate("tour", 60.0, 200.0, seed=43, imu_errors=ImuErrors.ideal()).log
    with pytest.raises(CalibrationError, match=r"needs 5 still holds of 0.4 s .* found 1"):
        calibrate_gyro_matrix(tour.t, tour.gyr, tour.acc, tour.mag, np.zeros(3))


def _tumble(dip_deg: float, tilt_scatter_deg: float, seed: int = 5) -> tuple[np.ndarray, np.ndarray]:
    """Readings of a perfect magnetometer (45 µT at `dip_deg`) and accelerometer in random
    orientations, the accelerometer's direction scattered as a moving hand scatters it."""
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(seed)
    body = Rotation.random(3000, random_state=rng)
    dip = np.radians(dip_deg)
    field = body.inv().apply(45.0 * np.array([np.cos(dip), 0.0, -np.sin(dip)]))
    wobble = Rotation.from_rotvec(rng.normal(0.0, np.radians(tilt_scatter_deg), (3000, 3)))
    accel = (wobble * body.inv()).apply([0.0, 0.0, 9.81])
    return field, accel


@pytest.mark.parametrize(
    ("measured", "scatter", "warned"),
    [(60.0, 0.5, False), (45.0, 0.5, True), (52.0, 23.0, False)],
)
def test_dip_warning_only_beyond_its_scatter_and_says_what_it_measured(measured, scatter, warned):
    mag, accel = _tumble(measured, scatter)
    fit = calibrate_magnetometer(mag, 45.0, accel, inclination_deg=60.0, gravity=9.81)
    dip_warnings = [w for w in fit.quality.warnings if "dip" in w]
    assert bool(dip_warnings) == warned, fit.quality.warnings
    if warned:
        assert "WMM inclination 60.0°" in dip_warnings[0] and "quiet samples" in dip_warnings[0]
        assert "mag_axes" in dip_warnings[0]
