"""Issue 11, "data lost" and "tracebacks": no command writes over one of its inputs, a
device or a half-written file; every failure to write is one line naming the file and
the fix, found before the work starts."""

from __future__ import annotations

import errno
import os
from pathlib import Path

import click
import numpy as np
import pytest
from click.testing import CliRunner

from cli_runs import one_line_error, run
from laban import twin
from laban.calibration import Calibration
from laban.cli import main
from laban.cli.common import friendly_errors
from laban.importers import FUSION_COLUMNS
from laban.logfile import read_log, write_log
from laban.outputs import OutputError, atomic_write, check_output


@pytest.fixture(scope="module")
def tour(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("logs") / "tour.csv"
    twin.simulate("tour", 3.0, 100.0, 2).write(path)
    return path


@pytest.fixture
def calibration_file(tmp_path: Path) -> Path:
    return Calibration(gyro_bias=np.array([0.01, -0.02, 0.005])).write(tmp_path / "cal.json")


def fusion_csv(path: Path, rows: int = 50, *, end: str = "\n") -> Path:
    t = np.arange(rows) / 100.0
    lines = [",".join(FUSION_COLUMNS)]
    lines += [f"{x:.2f},0.1,-0.2,0.3,0.01,0.02,1.0,20.0,-5.0,-40.0" for x in t]
    path.write_text("\n".join(lines) + end)
    return path


def snapshot(*paths: Path) -> dict[Path, bytes]:
    return {path: path.read_bytes() for path in paths}


def test_import_default_output_in_the_inputs_folder_is_refused(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    source = fusion_csv(tmp_path / "sensor_data.csv")
    before = snapshot(source)
    monkeypatch.chdir(tmp_path)
    message = one_line_error(run("import", "fusion-csv", "sensor_data.csv"))
    assert "is the input" in message and "-o" in message
    assert snapshot(source) == before


@pytest.mark.parametrize("spelling", ["same", "dotted", "link"])
def test_import_output_that_is_the_source_is_refused(tmp_path: Path, spelling: str):
    source = fusion_csv(tmp_path / "f.csv")
    before = snapshot(source)
    target = {"same": source, "dotted": tmp_path / "sub" / ".." / "f.csv", "link": tmp_path / "link.csv"}[spelling]
    (tmp_path / "sub").mkdir()
    (tmp_path / "link.csv").symlink_to(source)
    message = one_line_error(run("import", "fusion-csv", str(source), "-o", str(target)))
    assert "is the input" in message
    assert snapshot(source) == before


def test_apply_refuses_to_write_over_the_log_or_the_calibration(tour: Path, calibration_file: Path, tmp_path: Path):
    log = tmp_path / "a.csv"
    log.write_bytes(tour.read_bytes())
    before = snapshot(log, calibration_file)
    for target in (log, calibration_file):
        message = one_line_error(run("apply", str(calibration_file), str(log), "-o", str(target)))
        assert f"is the input {target}" in message and "choose another output name" in message
    assert snapshot(log, calibration_file) == before


def test_replay_plot_and_evaluate_refuse_an_input_as_output(tour: Path, tmp_path: Path):
    log = tmp_path / "a.csv"
    log.write_bytes(tour.read_bytes())
    before = snapshot(log)
    assert "is the input" in one_line_error(run("replay", str(log), "-o", str(log)))
    assert "is the input" in one_line_error(run("plot", str(log), "-o", str(log)))
    assert "is the input" in one_line_error(run("evaluate", str(log), "-o", str(log)))
    assert "is the input" in one_line_error(run("calibrate", "gyro", str(log), "-o", str(log)))
    assert snapshot(log) == before


def test_calibrate_into_dev_full_is_refused_before_reading_it(tour: Path):
    # It used to read /dev/full as the calibration to merge into, until the kernel killed it.
    message = one_line_error(run("calibrate", "gyro", str(tour), "-o", "/dev/full"))
    assert "/dev/full" in message and "not a regular file" in message


def test_a_device_is_not_read_as_a_log_or_a_calibration(tour: Path, tmp_path: Path):
    assert "not a regular file" in one_line_error(run("replay", "/dev/zero", "-o", str(tmp_path / "o.csv")))
    message = one_line_error(run("replay", str(tour), "--cal", "/dev/zero", "-o", str(tmp_path / "o.csv")))
    assert "/dev/zero" in message and "not a regular file" in message


def test_a_missing_output_folder_is_reported_before_the_work(tmp_path: Path):
    broken = tmp_path / "broken.csv"
    broken.write_text("not a log\n")  # read first, this would be the error
    message = one_line_error(run("replay", str(broken), "-o", str(tmp_path / "missing" / "out.csv")))
    assert "does not exist" in message and "mkdir -p" in message


def test_a_file_name_too_long_is_one_line(tour: Path, tmp_path: Path):
    message = one_line_error(run("replay", str(tour), "-o", str(tmp_path / ("x" * 300 + ".csv"))))
    assert "300" not in message or "bytes" in message
    assert "choose a shorter name" in message


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tour: Path, tmp_path: Path,
                                                              monkeypatch: pytest.MonkeyPatch):  # fmt: skip
    target = tmp_path / "out.csv"
    target.write_text("the old contents\n")
    log = read_log(tour)

    def disk_full(*args: object, **kwargs: object) -> None:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr("pandas.DataFrame.to_csv", disk_full)
    with pytest.raises(OutputError, match=r"No space left on device.*nothing was changed"):
        write_log(target, log)
    assert target.read_text() == "the old contents\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv"]


def test_atomic_write_replaces_only_on_success(tmp_path: Path):
    target = tmp_path / "x.txt"
    target.write_text("old\n")
    with pytest.raises(RuntimeError), atomic_write(target) as handle:
        handle.write("half")
        raise RuntimeError("stopped midway")
    assert target.read_text() == "old\n"
    with atomic_write(target) as handle:
        handle.write("new\n")
    assert target.read_text() == "new\n"
    assert oct(target.stat().st_mode & 0o777) == oct(0o666 & ~_umask())
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.txt"]


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def test_check_output_refuses_a_folder_as_output(tmp_path: Path):
    with pytest.raises(OutputError, match="not a regular file"):
        check_output(tmp_path)


def test_simulate_checks_the_log_and_its_sidecar(tmp_path: Path):
    message = one_line_error(
        run("simulate", "tour", "--duration", "1", "--rate", "100", "--seed", "1", "-o", str(tmp_path / "no" / "t.csv"))
    )
    assert "does not exist" in message


def test_os_errors_become_one_line_and_debug_shows_the_traceback(tmp_path: Path):
    @click.command()
    @friendly_errors
    def denied() -> None:
        raise PermissionError(errno.EACCES, "Permission denied", str(tmp_path / "out.csv"))

    result = CliRunner().invoke(denied, [])
    assert result.exit_code == 1
    assert "out.csv: Permission denied; check the path, its permissions" in result.output
    assert "Traceback" not in result.output
    broken = tmp_path / "broken.csv"
    broken.write_text("not a log\n")
    plain = CliRunner().invoke(main, ["replay", str(broken), "-o", str(tmp_path / "o.csv")])
    assert plain.exit_code == 1 and "not a Laban log" in plain.output
    debug = CliRunner().invoke(main, ["--debug", "replay", str(broken), "-o", str(tmp_path / "o.csv")])
    assert isinstance(debug.exception, ValueError) and "not a Laban log" in str(debug.exception)


def test_permission_error_on_output_is_one_line(tour: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    # As root the folder's mode does not stop a write, so the refusal is simulated at os.access.
    monkeypatch.setattr(os, "access", lambda path, mode, **kwargs: not mode & os.W_OK)
    message = one_line_error(run("replay", str(tour), "-o", str(tmp_path / "out.csv")))
    assert "permission denied" in message and "choose another" in message


def test_png_as_calibration_file_names_the_file(tour: Path, tmp_path: Path):
    png = tmp_path / "picture.png"
    png.write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(range(256)))
    message = one_line_error(run("replay", str(tour), "--cal", str(png), "-o", str(tmp_path / "o.csv")))
    assert "picture.png" in message and "not a calibration file" in message and "CAL.json" in message


def test_simulate_rate_zero_is_one_line(tmp_path: Path):
    message = one_line_error(
        run("simulate", "tour", "--duration", "1", "--rate", "0", "--seed", "1", "-o", str(tmp_path / "t.csv"))
    )
    assert "--rate" in message
    with pytest.raises(ValueError, match="not a sample rate"):
        twin.simulate("tour", 1.0, 0.0, 1)


def test_empty_broad_file_is_one_line(tmp_path: Path):
    empty = tmp_path / "empty.csv"
    empty.write_bytes(b"")
    message = one_line_error(run("import", "broad", str(empty), "-o", str(tmp_path / "o.csv")))
    assert "empty.csv" in message and "not a readable MATLAB" in message


def test_old_output_spellings_still_work(tmp_path: Path):
    help_text = run("demo", "--help").output
    assert "-o, --output" in help_text and "--out " not in help_text
    assert run("demo", "--out", str(tmp_path), "--help").exit_code == 0  # hidden, but still accepted
    assert run("demo", "--nonsense", "--help").exit_code == 2
