"""`laban record` (laban.firmware.recorder): the real firmware in the simulated board
behind a pseudo-terminal, opened with pyserial as a real port is; the log's raw columns
are the twin's register counts decoded, its truth the twin's, no line lost; corrupt
lines counted and not written; a killed recording readable with every row so far;
clear errors for a missing port, a busy one and a silent one."""

from __future__ import annotations

import os
import time
import tty
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from firmware_sim import FIRMWARE, kill, laban_process, sim_port
from laban import mpu6050, twin
from laban.cli import main
from laban.firmware.recorder import DEFAULT_RATE, Port, RecordError, RecordSummary, open_port, record
from laban.logfile import read_log

SECONDS = 3.0


pytestmark = pytest.mark.usefixtures("firmware_built")


def _record(path: Path, **options: object) -> RecordSummary:
    with sim_port(duration=SECONDS, seed=3, **options) as port:
        return record(port, path, SECONDS)


def test_a_sim_recording_holds_the_twins_counts_and_truth(tmp_path: Path) -> None:
    path = tmp_path / "sim.csv"
    summary = _record(path)
    assert summary.corrupt == 0 and summary.lost == 0 and summary.skipped_samples == 0 and summary.resets == 0
    log = read_log(path)
    assert log.meta["sequence_gaps"] == 0 and log.meta["corrupt_lines"] == 0
    assert log.meta["firmware"] and log.meta["accel_range"] == "8g" and log.meta["calibration"] == "defaults"
    assert len(log) == summary.rows >= SECONDS * DEFAULT_RATE
    sample = log.extra["sample"].astype(np.int64)
    np.testing.assert_array_equal(np.diff(sample), 1)

    # The twin the bridge ran (deterministic: the same scenario, length, rate and seed).
    sim = twin.simulate("tour", SECONDS + 6.0, rate=DEFAULT_RATE, seed=3)
    decoded = mpu6050.decode(sim.imu.bursts, mpu6050.Mpu6050AccelRange.RANGE_8G, mpu6050.Mpu6050GyroRange.RANGE_500DPS)
    acc = np.asarray(decoded.accelerometer, np.float32)
    match = np.flatnonzero((acc == log.acc[0].astype(np.float32)).all(axis=1))
    assert len(match) == 1, "the first row is one of the twin's samples"
    rows = sample - sample[0] + int(match[0])
    np.testing.assert_array_equal(log.acc.astype(np.float32), acc[rows])
    np.testing.assert_array_equal(log.gyr.astype(np.float32), np.asarray(decoded.gyroscope, np.float32)[rows])
    assert log.truth is not None and not np.isnan(log.truth).any()
    assert sim.log.truth is not None
    np.testing.assert_array_equal(log.truth.astype(np.float32), sim.log.truth[rows].astype(np.float32))
    # The board's estimates: on the rows of its ATT lines (every other sample).
    assert log.euler is not None
    assert 0.45 < np.mean(~np.isnan(log.euler[:, 0])) < 0.55


def test_corrupt_lines_are_counted_and_not_written(tmp_path: Path) -> None:
    mangled: list[int] = []
    count = 0

    def flip(line: bytes) -> bytes:
        """Every 25th RAW line a bit flipped, every 40th cut short (its end kept)."""
        nonlocal count
        if not line.startswith(b"$LBRAW,"):
            return line
        count += 1
        if count % 25 and count % 40:
            return line
        mangled.append(int(line.split(b",")[2]))
        if count % 25:
            return line[:30] + b"\r\n"
        return line[:8] + bytes([line[8] ^ 0x01]) + line[9:]

    path = tmp_path / "corrupt.csv"
    summary = _record(path, mangle=flip)
    log = read_log(path)
    sample = log.extra["sample"].astype(np.int64)
    inside = [s for s in mangled if sample[0] < s < sample[-1]]
    assert len(inside) >= 5
    assert not set(inside) & set(sample.tolist()), "a corrupt line was written as data"
    assert summary.corrupt == len(inside) == log.meta["corrupt_lines"]
    assert summary.lost == summary.corrupt, "each dropped line is a gap in the sequence numbers"
    assert len(log) + len(inside) == sample[-1] - sample[0] + 1


def test_a_killed_recording_keeps_every_row_so_far(tmp_path: Path) -> None:
    path = tmp_path / "killed.csv"
    arguments = ["record", "--port", "sim", "--duration", "60", "-o", str(path)]
    environment = {**os.environ, "LABAN_FIRMWARE": str(FIRMWARE)}
    with laban_process(arguments, tmp_path, environment) as process:
        deadline = time.monotonic() + 30.0
        rows = 0
        while rows < 150 and time.monotonic() < deadline and process.poll() is None:
            time.sleep(0.2)
            rows = path.read_bytes().count(b"\n") - 30 if path.exists() else 0
        assert process.poll() is None, (tmp_path / "stderr.txt").read_text()
        seen = path.read_bytes().count(b"\n")
        kill(process)
    log = read_log(path)  # no LogWarning (an error here): each batch of rows is one write(), never cut
    assert path.read_bytes().count(b"\n") >= seen
    header = path.read_bytes().split(b"\nt,", 1)[0].count(b"\n") + 1
    assert len(log) >= seen - header - 1
    assert "corrupt_lines" not in log.meta  # the final counts never came
    np.testing.assert_array_equal(np.diff(log.extra["sample"]), 1)


def test_a_board_reset_is_taken_up_and_the_recording_goes_on(tmp_path: Path) -> None:
    path = tmp_path / "reset.csv"
    rows = 0

    def progress(summary: RecordSummary) -> None:
        nonlocal rows
        if rows < 50 <= summary.rows:
            port.bridge.reset()
        rows = summary.rows

    port: Port
    with sim_port(duration=SECONDS, seed=3) as port:
        summary = record(port, path, SECONDS, progress=progress)
    assert summary.error is None and summary.resets == 1 and summary.reconnects == 0
    assert any("the board reset (external)" in event for event in summary.events)
    log = read_log(path)
    assert log.meta["board_resets"] == 1 and "gaps" in log.meta
    assert len(log) == summary.rows >= SECONDS * DEFAULT_RATE
    sample = log.extra["sample"].astype(np.int64)
    restart = np.flatnonzero(np.diff(sample) != 1)
    assert len(restart) == 1 and sample[restart[0] + 1] < sample[restart[0]], "one restart of the sample index"
    assert restart[0] + 1 >= 50
    assert np.all(np.diff(log.t) > 0), "t goes on across the reset"


def test_a_missing_port_is_one_clear_line() -> None:
    result = CliRunner().invoke(main, ["record", "--port", "/dev/laban-no-such-port", "-o", "x.csv"])
    assert result.exit_code == 1
    assert "no serial port /dev/laban-no-such-port: is the board plugged in?" in result.output
    assert "Traceback" not in result.output


def test_a_busy_port_and_a_silent_one() -> None:
    master, slave = os.openpty()
    try:
        tty.setraw(slave)
        name = os.ttyname(slave)
        with open_port(name) as port:
            with pytest.raises(RecordError, match=f"{name} is busy"), open_port(name):
                pass
            with pytest.raises(RecordError, match=f"no Laban banner on {name} within 0.5 s: is the Laban firmware"):
                record(port, Path(os.devnull), 1.0, banner_timeout=0.5)
    finally:
        os.close(master)
        os.close(slave)
