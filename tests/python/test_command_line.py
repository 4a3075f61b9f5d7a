"""The `laban` command through click's test runner and as the installed console
script: every subcommand's contract (MISSION.md) and its error messages."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import laban
from laban import demo
from laban.cli import main
from laban.logfile import read_log


def run(*args: str) -> object:
    return CliRunner().invoke(main, list(args), catch_exceptions=False)


def test_version_and_help():
    version = run("--version")
    assert version.exit_code == 0 and laban.__version__ in version.output
    helptext = run("--help")
    assert helptext.exit_code == 0
    for command in ("demo", "simulate", "declination", "import", "plot", "calibrate", "apply"):
        assert command in helptext.output


def test_console_script_is_installed():
    # Installed beside the interpreter that runs the tests (the .venv).
    executable = Path(sys.executable).parent / "laban"
    assert executable.exists(), f"no laban console script at {executable}"
    result = subprocess.run([str(executable), "--version"], capture_output=True, text=True, check=True)
    assert laban.__version__ in result.stdout


def test_demo_errors_against_truth(tmp_path):
    result = demo.run(duration=40.0, seed=3, output=tmp_path)
    best = result.row("formulas, tilt-compensated heading, WMM declination")
    assert best.rms()[2] < 1.0
    assert result.row("formulas, level heading (the seed's), WMM declination").rms()[2] > 3 * best.rms()[2]
    uncalibrated = result.row("formulas, tilt-compensated heading, WMM declination, uncalibrated")
    assert uncalibrated.rms()[2] > 3 * best.rms()[2]
    assert result.calibration.mag is not None and result.calibration.mag.quality.spread_percent < 1.0
    # Without the declination the heading is off by about the declination (-1.7° at Hanoi).
    declination = float(result.tour.log.meta["declination_deg"])
    no_declination = result.row("formulas, tilt-compensated heading, no declination")
    assert np.nanmean(no_declination.heading) == pytest.approx(-declination, abs=0.5)
    laban, smooth = result.row("estimator laban"), result.row("estimator smooth")
    assert np.all(laban.rms() < 1.0) and np.all(smooth.rms() < 1.0)
    assert smooth.rms()[2] < laban.rms()[2]
    assert {path.name for path in result.figures} == {"calibration.png", "tour-laban.png", "tour-errors.png"}
    assert all(path.stat().st_size > 20_000 for path in result.figures)


def test_demo_command_prints_the_report(tmp_path):
    output = run("demo", "--twin-only", "--duration", "20", "--seed", "2", "--out", str(tmp_path))
    assert output.exit_code == 0
    for words in ("tilt-compensated heading, WMM declination", "estimator laban", "estimator smooth", "Plots:"):
        assert words in output.output
    assert (tmp_path / "tour-errors.png").exists()


def test_simulate_writes_log_and_truth_sidecar(tmp_path):
    log_path = tmp_path / "cal.csv"
    output = run(
        "simulate", "calibration", "--duration", "12", "--rate", "100", "--seed", "5",
        "--lat", "-33.9", "--lon", "18.4", "--date", "2026-03-01", "-o", str(log_path),
        "--registers", str(tmp_path / "cal.npz"),
    )  # fmt: skip
    assert output.exit_code == 0, output.output
    log = read_log(log_path)
    assert len(log) == 1200 and log.truth is not None
    truth = json.loads((tmp_path / "cal.csv.truth.json").read_text())
    assert truth["place"]["latitude_deg"] == -33.9 and truth["date"] == "2026-03-01"
    assert truth["earth"]["field"]["inclination_deg"] < 0  # southern hemisphere
    with np.load(tmp_path / "cal.npz") as registers:
        assert registers["mpu6050_bursts"].shape == (1200, 14)


def test_simulate_refuses_bad_arguments(tmp_path):
    output = CliRunner().invoke(
        main,
        [
            "simulate",
            "tour",
            "--duration",
            "5",
            "--rate",
            "300",
            "--seed",
            "1",
            "-o",
            str(tmp_path / "x.csv"),
        ],
    )
    assert output.exit_code == 1 and "300 Hz is not a rate the MPU6050 makes" in output.output
    output = CliRunner().invoke(main, ["simulate", "spin", "--duration", "5", "--rate", "200", "--seed", "1"])
    assert output.exit_code == 2 and "spin" in output.output


def test_declination_text_and_json():
    text = run("declination", "--lat", "21.0285", "--lon", "105.8542", "--date", "2026-12-14")
    assert text.exit_code == 0 and "declination" in text.output and "west" in text.output
    output = run("declination", "--lat", "80", "--lon", "0", "--date", "2025.0", "--json")
    values = json.loads(output.output)
    assert values["declination_deg"] == pytest.approx(1.28, abs=0.006)
    assert values["inclination_deg"] == pytest.approx(83.21, abs=0.006)
    assert values["total_ut"] == pytest.approx(np.linalg.norm([6521.6, 145.9, 54791.5]) / 1000, abs=1e-3)


def test_declination_warns_outside_the_model():
    output = CliRunner().invoke(main, ["declination", "--lat", "0", "--lon", "0", "--date", "2035-01-01"])
    assert output.exit_code == 0 and "warning:" in output.output and "outside WMM-2025's validity" in output.output


def test_import_and_plot(tmp_path, test_data):
    broad = test_data / "broad" / "24_disturbed_tapping_A.mat"
    log_path = tmp_path / "tapping.csv"
    output = run("import", "broad", str(broad), "-o", str(log_path))
    assert output.exit_code == 0 and "truth" in output.output
    plot = run("plot", str(log_path), "-o", str(tmp_path / "tapping.png"))
    assert plot.exit_code == 0 and (tmp_path / "tapping.png").stat().st_size > 10_000
    sunsided = test_data / "mpu6050-hmc5883l" / "set-1" / "tilt-sphere"
    output = run("import", "sunsided", str(sunsided), "-o", str(tmp_path / "sphere.csv"))
    assert output.exit_code == 0
    mag = run("plot", str(tmp_path / "sphere.csv"), "--mag", "-o", str(tmp_path / "sphere.png"))
    assert mag.exit_code == 0 and (tmp_path / "sphere.png").exists()
    fusion = test_data / "fusion-example" / "sensor_data.csv"
    assert run("import", "fusion-csv", str(fusion), "-o", str(tmp_path / "fusion.csv")).exit_code == 0


def test_a_damaged_log_gives_one_clear_line(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("# laban log\n# format: 1\nt,ax,ay,az,gx,gy,gz\n0,1,2,3,4,5,6\n0.01,1,x,3,4,5,6\n")
    output = CliRunner().invoke(main, ["plot", str(bad), "-o", str(tmp_path / "bad.png")])
    assert output.exit_code == 1
    assert "bad.csv:5: column ay: 'x' is not a number" in output.output
    assert "Traceback" not in output.output
