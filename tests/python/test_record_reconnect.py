"""`laban record` when the cable is pulled and plugged in again: the simulated board's
bridge closes its pty and takes its path away (the program's reads fail, as a USB
serial port's do when it disappears), then opens a new pty under the same path with
the board powered on again. The recorder waits for the port and the banner, starts raw
mode again and goes on in the same log: every RAW line sent before the cable was
pulled is a row, none twice, and the gap is counted and told."""

from __future__ import annotations

import threading
from pathlib import Path

import numpy as np
import pytest

from firmware_sim import sim_port
from laban.firmware.recorder import DEFAULT_RATE, Port, RecordSummary, record
from laban.logfile import read_log

SECONDS = 3.0


pytestmark = pytest.mark.usefixtures("firmware_built")


def _run(path: Path, replug_after: float | None, reconnect: float = 10.0) -> tuple[RecordSummary, list[int], list[int]]:
    """Records, pulling the cable after 50 rows and plugging it in `replug_after` wall
    seconds later (None: never); returns the summary and the RAW sample indices the
    board sent before the cable was pulled and after it was plugged in again."""
    before: list[int] = []
    after: list[int] = []
    told: list[str] = []

    def sent(line: bytes) -> bytes:  # the bridge's hook, in its thread, on every line sent
        if line.startswith(b"$LBRAW,"):
            (after if port.bridge.pulls else before).append(int(line.split(b",")[2]))
        return line

    bridge_state = {"pulled": False}

    def progress(summary: RecordSummary) -> None:
        if summary.rows >= 50 and not bridge_state["pulled"]:
            bridge_state["pulled"] = True
            port.bridge.unplug()
            if replug_after is not None:
                threading.Timer(replug_after, port.bridge.replug).start()

    port: Port
    with sim_port(duration=SECONDS + 4.0, seed=3, mangle=sent) as port:
        summary = record(port, path, SECONDS, progress=progress, reconnect=reconnect, say=told.append)
    assert told == summary.events
    return summary, before, after


def test_a_pulled_cable_plugged_in_again_loses_no_row_and_repeats_none(tmp_path: Path) -> None:
    path = tmp_path / "replug.csv"
    summary, before, after = _run(path, replug_after=0.5)
    assert summary.error is None, summary.error
    assert summary.reconnects == 1 and summary.resets == 1 and len(summary.gaps) == 1
    assert "waiting up to 10 s for it to come back" in summary.events[0]
    assert "the board is back after" in summary.events[1] and "(reset: power)" in summary.events[1]
    log = read_log(path)
    assert log.meta["reconnects"] == 1 and log.meta["board_resets"] == 1
    assert str(log.meta["gaps"]).startswith("after t=")
    sample = log.extra["sample"].astype(np.int64).tolist()
    cut = next(k for k in range(1, len(sample)) if sample[k] != sample[k - 1] + 1)
    first, second = sample[:cut], sample[cut:]
    # Every RAW line sent before the cable was pulled is a row, in order; none twice.
    assert first == before[before.index(first[0]) :], "a row lost or repeated before the cable was pulled"
    assert len(first) >= 50
    # After it: the new board's samples from raw mode on, consecutive.
    assert second == after[after.index(second[0]) : after.index(second[0]) + len(second)]
    assert second[0] < first[-1], "the board was powered on again: its sample index started again"
    assert len(log) == summary.rows and summary.seconds >= SECONDS
    assert np.all(np.diff(log.t) > 0), "t goes on across the gap"
    assert log.truth is not None and not np.isnan(log.truth[cut:]).any(), "the truth tied to the new samples"


def test_a_port_that_does_not_come_back_ends_the_recording_with_its_rows(tmp_path: Path) -> None:
    path = tmp_path / "gone.csv"
    summary, before, _ = _run(path, replug_after=None, reconnect=1.0)
    assert summary.error is not None and "did not come back within 1 s" in summary.error
    assert str(path) in summary.error
    log = read_log(path)
    sample = log.extra["sample"].astype(np.int64).tolist()
    assert sample == before[before.index(sample[0]) :], "every row sent before the cable was pulled"
    assert log.meta["reconnects"] == 0 and log.meta["samples"] == len(sample) >= 50


def test_reconnect_zero_stops_at_once(tmp_path: Path) -> None:
    path = tmp_path / "stop.csv"
    summary, _, _ = _run(path, replug_after=None, reconnect=0.0)
    assert summary.error is not None and summary.error.startswith("lost ") and str(path) in summary.error
    assert summary.events == []
    assert len(read_log(path)) == summary.rows >= 50 and summary.rows < SECONDS * DEFAULT_RATE
