"""Issue 11, "silently wrong": values no sensor gives, calibrating twice, degenerate
calibration matrices, half a place and options that were ignored are refused with the
file, line and column (or the option) and the fix; what is dropped is counted."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pytest
import scipy.io

from cli_runs import one_line_error, run
from laban import twin
from laban.calibration import Calibration, CalibrationError
from laban.importers import FUSION_COLUMNS, import_broad, import_fusion_csv
from laban.kalman import kalman2
from laban.logfile import Log, LogError, LogWarning, read_log, write_log
from laban.replay import run_estimator


@pytest.fixture(scope="module")
def tour(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("logs") / "tour.csv"
    twin.simulate("tour", 3.0, 100.0, 2).write(path)
    return path


def with_cell(source: Path, target: Path, row: int, column: str, text: str) -> tuple[Path, int]:
    """A copy of a log with one cell replaced; returns it and the cell's line number."""
    lines = source.read_text().split("\n")
    header = next(i for i, line in enumerate(lines) if not line.startswith("#"))
    index = lines[header].split(",").index(column)
    cells = lines[header + 1 + row].split(",")
    cells[index] = text
    lines[header + 1 + row] = ",".join(cells)
    target.write_text("\n".join(lines))
    return target, header + 2 + row


@pytest.mark.parametrize(
    ("column", "text", "reason"),
    [
        ("gy", "1e30", "beyond"),
        ("ax", "1e30", "beyond"),
        ("gx", "inf", "not a finite number"),
        ("az", "-Infinity", "not a finite number"),
        ("gz", "nan", "not a finite number"),
        ("mx", "nan", "not a finite number"),
        ("mz", "1e30", "beyond"),
    ],
)
def test_non_finite_and_absurd_cells_are_refused_by_line_and_column(tour: Path, tmp_path: Path, column: str,
                                                                     text: str, reason: str):  # fmt: skip
    bad, line = with_cell(tour, tmp_path / "bad.csv", 40, column, text)
    with pytest.raises(LogError) as refused:
        read_log(bad)
    message = str(refused.value)
    assert message.startswith(f"{bad}:{line}: column {column}"), message
    assert reason in message and ("fix or delete" in message or "leave the cell empty" in message)
    # and every command says so in one line (replay used to exit 0 with NaN estimates)
    assert f":{line}: column {column}" in one_line_error(run("replay", str(bad), "-o", str(tmp_path / "o.csv")))


def test_an_empty_magnetometer_cell_is_still_no_sample(tour: Path, tmp_path: Path):
    empty, _ = with_cell(tour, tmp_path / "gap.csv", 40, "mx", "")
    lines = empty.read_text().split("\n")
    header = next(i for i, line in enumerate(lines) if not line.startswith("#"))
    cells = lines[header + 41].split(",")
    names = lines[header].split(",")
    for name in ("my", "mz"):
        cells[names.index(name)] = ""
    lines[header + 41] = ",".join(cells)
    empty.write_text("\n".join(lines))
    log = read_log(empty)
    assert log.mag is not None and np.all(np.isnan(log.mag[40]))


def test_the_writer_refuses_what_the_reader_would(tour: Path, tmp_path: Path):
    log = read_log(tour)
    log.gyr[7, 1] = 1e30
    target = tmp_path / "out.csv"
    with pytest.raises(LogError, match=r"not written: sample 7 .*column gy is 1e\+30, beyond"):
        write_log(target, log)
    assert not target.exists()


def test_calibrating_twice_is_refused_unless_forced(tour: Path, tmp_path: Path):
    cal = Calibration(gyro_bias=np.array([0.01, 0.0, 0.0])).write(tmp_path / "cal.json")
    once = tmp_path / "once.csv"
    assert run("apply", str(cal), str(tour), "-o", str(once)).exit_code == 0
    message = one_line_error(run("apply", str(cal), str(once), "-o", str(tmp_path / "twice.csv")))
    assert "already calibrated (gyro by cal.json)" in message and "--force" in message and "raw log" in message
    message = one_line_error(run("replay", str(once), "--cal", str(cal), "-o", str(tmp_path / "r.csv")))
    assert "already calibrated" in message
    forced = run("apply", str(cal), str(once), "-o", str(tmp_path / "twice.csv"), "--force")
    assert forced.exit_code == 0, forced.output
    np.testing.assert_allclose(read_log(tmp_path / "twice.csv").gyr[:, 0], read_log(tour).gyr[:, 0] - 0.02, atol=1e-6)


@pytest.mark.parametrize(
    ("soft_iron", "why"),
    [
        (np.zeros((3, 3)), "a00"),
        (-np.eye(3), "a00"),
        (np.eye(3) * 1e30, "a00"),
        (np.array([[1.0, 0.3, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]), "not symmetric"),
    ],
)
def test_degenerate_soft_iron_is_refused_at_read_and_at_apply(tour: Path, tmp_path: Path, soft_iron: np.ndarray,
                                                               why: str):  # fmt: skip
    calibration = Calibration(hard_iron=np.zeros(3), soft_iron=soft_iron)
    with pytest.raises(CalibrationError, match=why):
        calibration.apply(read_log(tour))
    path = tmp_path / "cal.json"
    data = calibration.to_dict()
    path.write_text(json.dumps(data))
    with pytest.raises(CalibrationError, match=f"{path}: .*{why}.*recalibrate"):
        Calibration.read(path)
    message = one_line_error(run("apply", str(path), str(tour), "-o", str(tmp_path / "out.csv")))
    assert str(path) in message and "recalibrate" in message
    assert not (tmp_path / "out.csv").exists()


def test_all_empty_magnetometer_columns_warn_like_missing_ones(tour: Path):
    log = read_log(tour)
    assert log.mag is not None
    log.mag[:] = np.nan
    log.meta["calibrated"] = "gyro,accel,mag"
    with pytest.warns(LogWarning, match="magnetometer columns are all empty: heading runs on the gyroscope alone"):
        run_estimator(log, "laban")


def test_replay_refuses_a_nan_declination_and_a_garbage_date(tour: Path, tmp_path: Path):
    out = str(tmp_path / "o.csv")
    assert "--declination" in one_line_error(run("replay", str(tour), "--declination", "nan", "-o", out))
    message = one_line_error(run("replay", str(tour), "--date", "garbage", "-o", out))
    assert "--date" in message and "YYYY-MM-DD" in message
    assert not Path(out).exists()


def test_evaluate_broad_refuses_cal(tmp_path: Path):
    cal = Calibration(gyro_bias=np.zeros(3)).write(tmp_path / "cal.json")
    message = one_line_error(run("evaluate", "--broad", str(tmp_path), "--cal", str(cal)))
    assert "--cal cannot be used with --broad" in message


@pytest.mark.parametrize("given", [("--lat", "59"), ("--lon", "10")])
def test_half_a_place_is_refused(tmp_path: Path, given: tuple[str, str]):
    message = one_line_error(
        run(
            "simulate", "tour", "--duration", "1", "--rate", "100", "--seed", "1", *given, "-o", str(tmp_path / "t.csv")
        )
    )
    assert f"{given[0]} was given without" in message and "give both" in message


def write_fusion(path: Path, rows: list[str], end: str = "\n") -> Path:
    path.write_text("\n".join([",".join(FUSION_COLUMNS), *rows]) + end)
    return path


def fusion_row(t: float) -> str:
    return f"{t:.2f},0.1,-0.2,0.3,0.01,0.02,1.0,20.0,-5.0,-40.0"


def test_fusion_import_refuses_a_short_row(tmp_path: Path):
    rows = [fusion_row(i / 100) for i in range(10)]
    rows[4] = "0.04,0.1,-0.2,0.3"
    with pytest.raises(LogError, match=r"f.csv:6: a field is missing"):
        import_fusion_csv(write_fusion(tmp_path / "f.csv", rows))


def test_fusion_import_drops_a_cut_off_last_line_and_out_of_order_rows_with_a_warning(tmp_path: Path):
    rows = [fusion_row(i / 100) for i in range(10)]
    rows[5] = fusion_row(0.02)  # back in time
    rows[-1] = "0.09,0.1,-0.2"  # cut off mid-write, no end of line
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        log = import_fusion_csv(write_fusion(tmp_path / "f.csv", rows, end=""))
    messages = [str(w.message) for w in caught]
    assert any("f.csv:11: the last line is cut off" in m for m in messages), messages
    assert any("1 of 9 samples dropped because their time does not increase" in m for m in messages), messages
    assert len(log) == 8


def test_broad_import_refuses_nan_samples(tmp_path: Path):
    count = 20
    acc = np.tile([0.0, 0.0, 9.81], (count, 1))
    gyr = np.zeros((count, 3))
    gyr[3, 1] = np.nan
    path = tmp_path / "01_trial.mat"
    scipy.io.savemat(path, {"imu_acc": acc, "imu_gyr": gyr, "imu_mag": np.tile([20.0, 0, -40], (count, 1)),
                            "opt_quat": np.tile([1.0, 0, 0, 0], (count, 1)), "sampling_rate": 100.0})  # fmt: skip
    with pytest.raises(LogError, match=r"01_trial.mat: not imported: sample 3 .*column gy is empty or NaN"):
        import_broad(path)


def test_kalman2_refuses_a_negative_covariance_and_float32_overflow():
    z = np.zeros(10)
    with pytest.raises(ValueError, match=r"p0 must be .*positive"):
        kalman2(z, z, 0.01, p0=((-1.0, 0.0), (0.0, -1.0)))
    with pytest.raises(ValueError, match="q1"):
        kalman2(z, z, 0.01, q1=1e39)


def test_an_importer_never_builds_a_log_the_writer_refuses(tmp_path: Path):
    log = Log(t=np.arange(3.0), gyr=np.zeros((3, 3)), acc=np.full((3, 3), np.inf))
    with pytest.raises(LogError, match="column ax is inf"):
        write_log(tmp_path / "x.csv", log)


def test_evaluate_warns_when_it_scores_few_samples_or_misses_estimates():
    from laban.evaluation.logs import FEW_SAMPLES, log_errors

    simulation = twin.simulate("tour", 1.5, 100.0, 2)
    log = simulation.log
    assert log.truth is not None
    estimate = log.truth.copy()
    estimate[120:] = np.nan  # the estimate went missing after 1.2 s
    with pytest.warns(LogWarning) as caught:
        _, summary = log_errors(log, estimate)
    messages = " ".join(str(w.message) for w in caught)
    assert f"only {summary.samples} samples scored (fewer than {FEW_SAMPLES})" in messages
    assert "the estimate is missing (not finite) on 30 of the 50 samples with truth" in messages
