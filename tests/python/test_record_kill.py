"""`laban record` killed with SIGKILL: every complete line it received is in the log.

The recorder runs as its own process on the simulated board's port (a bridge that this
test owns, so that it knows every line the board sent). After some rows the board's
clock is stopped: no more lines come, and the recorder has received every line sent.
It must then write them all, the last sample too (whose ATT line it can no longer
expect), without being asked to stop; then it is killed with SIGKILL, mid-run, its
final counts never written. The log must hold every RAW line sent since raw mode, once
each and in order, and read cleanly."""

from __future__ import annotations

import signal
import time
from pathlib import Path

import numpy as np
import pytest

from firmware_sim import board, kill, laban_process
from laban import twin
from laban.firmware.bridge import SimBridge
from laban.logfile import read_log

pytestmark = pytest.mark.usefixtures("firmware_built")


def _rows(path: Path) -> list[int]:
    """The sample column of the complete rows written so far."""
    if not path.exists():
        return []
    body = path.read_bytes()
    body = body[: body.rfind(b"\n") + 1]
    _, _, rows = body.partition(b"\nt,")
    if not rows:
        return []
    names = (b"t," + rows.split(b"\n", 1)[0]).split(b",")
    column = names.index(b"sample")
    return [int(float(row.split(b",")[column])) for row in rows.split(b"\n")[1:] if row]


def test_sigkill_loses_no_line_received(tmp_path: Path) -> None:
    sent: list[int] = []

    def keep(line: bytes) -> bytes:
        if line.startswith(b"$LBRAW,"):
            sent.append(int(line.split(b",")[2]))
        return line

    sim = twin.simulate("tour", 40.0, rate=50.0, seed=6)
    simulated = board(simulation=sim, at_end="hold")
    path = tmp_path / "killed.csv"
    with SimBridge(simulated, mangle=keep, reset_on_open=True) as bridge:
        bridge.start()
        arguments = ["record", "--port", bridge.path, "--duration", "60", "-o", str(path)]
        with laban_process(arguments, tmp_path) as process:
            deadline = time.monotonic() + 30.0
            while len(_rows(path)) < 100 and time.monotonic() < deadline and process.poll() is None:
                time.sleep(0.1)
            assert process.poll() is None, (tmp_path / "stderr.txt").read_text()
            bridge.hold()  # no more lines: everything sent is received once the pty is drained
            assert bridge.held.wait(10.0)
            while not (bridge.drained() and len(_rows(path)) >= len(sent) - sent.index(_rows(path)[0])) and (
                time.monotonic() < deadline and process.poll() is None
            ):
                time.sleep(0.05)
            kill(process)
    assert process.returncode == -signal.SIGKILL
    log = read_log(path)  # no warning: no row was cut
    sample = log.extra["sample"].astype(np.int64).tolist()
    assert len(sample) >= 100
    assert sample == sent[sent.index(sample[0]) :], "every RAW line received is a row, once, in order"
    assert sent.index(sample[0]) <= 1, "from the first sample of raw mode on"
    assert "samples" not in log.meta and "corrupt_lines" not in log.meta  # the final counts never came
    assert log.meta["source"] == "laban record" and log.meta["firmware"]
