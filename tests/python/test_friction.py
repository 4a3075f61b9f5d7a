"""Issue 11, "friction": the twin's board as its own option, warnings said once, help
that shows only what applies, consistent options, partial calibrations kept, and
messages that say what was measured."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from cli_runs import run
from laban import twin
from laban.calibration import CalibrationError, calibrate_accelerometer, calibrate_log
from laban.calibration.coverage import FACES, sparse_sides
from laban.cli import main
from laban.logfile import read_log, write_log


def test_the_board_is_its_own_option_apart_from_the_seed():
    def errors(simulation: twin.Simulation) -> dict[str, object]:
        imu, mag = simulation.truth["mpu6050"], simulation.truth["magnetometer"]
        assert isinstance(imu, dict) and isinstance(mag, dict)
        return {
            **{key: imu[key] for key in ("gyro_bias", "gyro_matrix", "accel_bias", "accel_matrix")},
            **{key: mag[key] for key in ("hard_iron_ut", "soft_iron")},
        }

    one, other = (twin.simulate("tour", 2.0, 100.0, seed, board=5) for seed in (1, 2))
    assert errors(one) == errors(other)
    assert one.truth["board"] == 5
    assert not np.allclose(one.log.gyr, other.log.gyr)  # the motion and the noise still follow the seed
    # without --board each seed is still its own board, as before
    assert (
        twin.simulate("tour", 2.0, 100.0, 1).truth["mpu6050"] != twin.simulate("tour", 2.0, 100.0, 2).truth["mpu6050"]
    )
    assert twin.simulate("tour", 2.0, 100.0, 1).truth["mpu6050"] != one.truth["mpu6050"]


def test_simulate_board_option_is_recorded(tmp_path: Path):
    out = tmp_path / "t.csv"
    result = run("simulate", "tour", "--duration", "2", "--rate", "100", "--seed", "3", "--board", "7", "-o", str(out))
    assert result.exit_code == 0, result.output
    truth = json.loads((tmp_path / "t.csv.truth.json").read_text())
    assert truth["board"] == 7 and truth["seed"] == 3
    assert "--board 7" in str(read_log(out).meta["source"])
    assert "--ideal" in run("simulate", "tour", "--duration", "2", "--rate", "100", "--seed", "3", "--board", "7",
                            "--ideal", "-o", str(out)).output  # fmt: skip


def test_each_calibrate_command_shows_only_its_options():
    def options(name: str) -> str:
        return run("calibrate", name, "--help").output

    gyro, accel, mag, everything = (options(name) for name in ("gyro", "accel", "mag", "all"))
    for absent in ("--field-ut", "--plot", "--method", "--lat"):
        assert absent not in gyro, gyro
    assert "--method" in accel and "--plot" not in accel and "--field-ut" not in accel
    assert "--field-ut" in mag and "--plot" in mag and "--method" not in mag
    assert all(option in everything for option in ("--field-ut", "--plot", "--method", "--lat", "-o, --output"))
    assert "default: the log's place" in " ".join(mag.split())


def test_lat_help_says_what_happens():
    text = " ".join(run("simulate", "--help").output.split())
    assert "default: Hanoi, 21.0285° N 105.8542° E" in text
    assert "(default Hanoi)" not in " ".join(run("calibrate", "mag", "--help").output.split())


def test_evaluate_warns_once_and_json_is_a_flag_as_for_declination(tmp_path: Path):
    log = tmp_path / "tour.csv"
    twin.simulate("tour", 4.0, 100.0, 2).write(log)
    result = CliRunner().invoke(main, ["evaluate", str(log), "--filter", "seed", "--filter", "laban"])
    assert result.exit_code == 0, result.output
    assert result.output.count("the log is not calibrated") == 1, result.output
    assert "RMSE, degrees" in result.output and "scored " in result.output
    printed = CliRunner().invoke(main, ["evaluate", str(log), "--filter", "laban", "--json"])
    assert printed.exit_code == 0, printed.output
    start = printed.stdout.index("{")
    assert set(json.loads(printed.stdout[start:])["filters"]) == {"laban"}


def test_an_imported_broad_trial_is_marked_calibrated(tmp_path: Path):
    import scipy.io

    from laban.importers import import_broad

    count = 30
    path = tmp_path / "01_trial.mat"
    arrays = {
        "imu_acc": np.tile([0.0, 0.0, 9.81], (count, 1)),
        "imu_gyr": np.zeros((count, 3)),
        "imu_mag": np.tile([20.0, 0, -40], (count, 1)),
        "opt_quat": np.tile([1.0, 0, 0, 0], (count, 1)),
        "sampling_rate": 100.0,
    }
    scipy.io.savemat(path, arrays)
    assert import_broad(path).meta["calibrated"] == "gyro,accel,mag"


def test_coverage_and_orientation_wording():
    every = [name for name, _ in FACES]
    assert sparse_sides(every).startswith("sparse on every side")
    assert sparse_sides(every[:2]) == f"sparse toward the {every[0]}, {every[1]}"
    rate = 100.0
    t = np.arange(0, 10, 1 / rate)
    acc = np.tile([0.0, 0.0, 9.81], (len(t), 1)) + np.random.default_rng(1).normal(0, 0.01, (len(t), 3))
    with pytest.raises(CalibrationError, match=r"still in 1 distinct orientation;"):
        calibrate_accelerometer(t, acc, np.zeros((len(t), 3)), 9.81)


@pytest.fixture(scope="module")
def calibration_without_magnetometer(tmp_path_factory: pytest.TempPathFactory) -> Path:
    simulation = twin.simulate("calibration", 60.0, 100.0, 7)
    log = simulation.log
    assert log.mag is not None
    log.mag[:] = np.nan
    path = tmp_path_factory.mktemp("cal") / "cal.csv"
    write_log(path, log)
    return path


def test_calibrate_all_keeps_the_parts_that_work(calibration_without_magnetometer: Path, tmp_path: Path):
    log = read_log(calibration_without_magnetometer)
    result = calibrate_log(log, ("gyro", "accel", "mag"), keep_going=True)
    assert set(result.refused) == {"mag"} and result.gyro is not None and result.accel is not None
    with pytest.raises(CalibrationError):
        calibrate_log(log, ("gyro", "accel", "mag"))
    out = tmp_path / "cal.json"
    cli = run("calibrate", "all", str(calibration_without_magnetometer), "-o", str(out))
    assert cli.exit_code == 1, cli.output
    assert "mag not calibrated" in cli.output and "gyro, accel written" in cli.output
    assert "laban calibrate mag" in cli.output
    written = json.loads(out.read_text())
    assert written["gyro_bias"] is not None and written["accel_matrix"] is not None and written["hard_iron"] is None
