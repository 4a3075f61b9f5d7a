"""`laban replay` and `laban evaluate`: the estimate columns, the accuracy tables and
JSON, BROAD, and the errors a user meets."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from laban import twin
from laban.cli import main
from laban.evaluation.broad import load_broad
from laban.evaluation.broad_run import evaluate_estimators, laban_estimator
from laban.geometry import euler_from_quaternion
from laban.logfile import read_log, write_log
from laban.replay import declination_for, replay


def run(*args: str) -> object:
    return CliRunner().invoke(main, list(args), catch_exceptions=False)


@pytest.fixture(scope="module")
def tour(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("logs") / "tour.csv"
    sim = twin.simulate(
        "tour", 20.0, 200.0, 4, imu_errors=twin.ImuErrors.ideal(), magnetometer_errors=twin.MagnetometerErrors.ideal()
    )
    sim.write(path)
    return path


def test_replay_writes_the_estimate_columns(tour: Path, tmp_path: Path):
    out = tmp_path / "out.csv"
    result = run("replay", str(tour), "-o", str(out), "--filter", "smooth")
    assert result.exit_code == 0, result.output
    assert "recorded in the log" in result.output  # the simulator's declination
    original, replayed = read_log(tour), read_log(out)
    assert len(replayed) == len(original)
    np.testing.assert_allclose(replayed.acc, original.acc, rtol=1e-6)  # the columns pass through
    assert replayed.quaternion is not None and replayed.euler is not None
    np.testing.assert_allclose(np.linalg.norm(replayed.quaternion, axis=1), 1.0, atol=1e-5)
    # The roll/pitch/heading columns are the quaternions' ZYX angles (the truth's too).
    np.testing.assert_allclose(replayed.euler[:, :2], euler_from_quaternion(replayed.quaternion)[:, :2], atol=1e-3)
    assert replayed.meta["estimator"] == "smooth"
    true_heading = euler_from_quaternion(original.truth)[:, 2]
    difference = (replayed.euler[200:, 2] - true_heading[200:] + 180.0) % 360.0 - 180.0
    assert np.sqrt(np.mean(difference**2)) < 0.5


def test_declination_sources(tour: Path):
    log = read_log(tour)
    assert declination_for(log, 5.0).degrees == 5.0
    wmm = declination_for(log, latitude=52.5, longitude=13.4, date="2026-06-01")
    assert 4.0 < wmm.degrees < 6.5 and "WMM" in wmm.source  # Berlin: about 5° east
    with pytest.raises(ValueError, match="not both"):
        declination_for(log, 3.0, latitude=1.0, longitude=2.0)
    bare = type(log)(t=log.t, acc=log.acc, gyr=log.gyr, mag=log.mag)
    assert declination_for(bare).degrees == 0.0 and "magnetic" in declination_for(bare).source


def test_evaluate_a_log_prints_each_estimator_and_writes_json_and_plot(tour: Path, tmp_path: Path):
    report, plot = tmp_path / "e.json", tmp_path / "e.png"
    result = run("evaluate", str(tour), "-o", str(report), "--plot", str(plot))
    assert result.exit_code == 0, result.output
    for name in ("seed", "laban", "smooth"):
        assert name in result.output
    figures = json.loads(report.read_text())["filters"]
    assert figures["laban"]["heading_deg"] < 0.5 and figures["smooth"]["inclination_deg"] < 0.2
    assert plot.stat().st_size > 10_000


def test_evaluate_errors_name_the_cause(tour: Path, tmp_path: Path):
    usage = CliRunner().invoke(main, ["evaluate"])
    assert usage.exit_code != 0 and "either LOG_FILE or --broad" in usage.output
    log = read_log(tour)
    bare = tmp_path / "no_truth.csv"
    write_log(bare, type(log)(t=log.t, acc=log.acc, gyr=log.gyr, mag=log.mag, meta=dict(log.meta)))
    missing = CliRunner().invoke(main, ["evaluate", str(bare)])
    assert missing.exit_code == 1 and "no truth columns" in missing.output and "laban replay" in missing.output


def test_replay_without_magnetometer_warns_and_keeps_tilt(tour: Path):
    log = read_log(tour)
    bare = type(log)(t=log.t, acc=log.acc, gyr=log.gyr, truth=log.truth, meta=dict(log.meta))
    with pytest.warns(UserWarning) as caught:
        result = replay(bare, "laban")
    messages = " | ".join(str(w.message) for w in caught)
    assert "no magnetometer" in messages and "not calibrated" in messages
    assert result.euler is not None and np.all(np.isfinite(result.euler))


def test_broad_evaluation_meets_the_targets(shared_data: Path):
    """BROAD's 20 trials: laban's mean total RMSE at most 2.3° (vqf 9D: 2.57°), no trial
    worse than vqf's worst (7.67°); smooth at most 1.8° (vqf offline: 2.21°)."""
    trials = load_broad(shared_data / "broad")
    report = evaluate_estimators({"laban": laban_estimator("laban"), "smooth": laban_estimator("smooth")}, trials)
    overall = report.groups["all_trials"]
    assert overall["laban"].total <= 2.3
    assert report.worst("laban")[1].total < 7.67
    assert overall["smooth"].total <= 1.8
    assert "trial" in report.text() and "all_trials" in json.dumps(report.as_json())
