"""`laban monitor` (laban.firmware.monitor) against the real firmware in the simulated
board, through the same pyserial code as a real port: the figures it shows are the
board's own lines (angles, CAP, STAT), its sample rate the board's, its counts of
dropped and corrupt lines the ones made on the way, and the angles follow the twin's
truth."""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from firmware_sim import FIRMWARE, sim_port
from laban import twin
from laban.cli import main
from laban.firmware.monitor import Monitor, MonitorState
from laban.firmware.protocol import Attitude, ProtocolError, parse_line
from laban.firmware.recorder import DEFAULT_RATE, Port

SECONDS = 5.0


pytestmark = pytest.mark.usefixtures("firmware_built")


@contextmanager
def _port(mangle: Callable[[bytes], bytes] | None = None, **options: object) -> Iterator[Port]:
    with sim_port(duration=SECONDS + 2.0, seed=4, mangle=mangle, **options) as port:
        yield port


def _sent(into: list[str]) -> Callable[[bytes], bytes]:
    def keep(line: bytes) -> bytes:
        into.append(line.decode("latin-1").rstrip("\r\n"))
        return line

    return keep


def test_the_shown_figures_are_the_boards_and_follow_the_truth() -> None:
    sim = twin.simulate(
        "tour",
        SECONDS + 8.0,
        DEFAULT_RATE,
        2,
        imu_errors=twin.ImuErrors.ideal(),
        magnetometer_errors=twin.MagnetometerErrors.ideal(),
    )
    declination = float(str(sim.log.meta["declination_deg"]))  # the twin's truth is true north, the board's magnetic
    sent: list[str] = []
    shown: list[tuple[int, float, float, float, tuple[float, float, float]]] = []

    def take(state: MonitorState) -> None:
        if state.truth is not None and state.attitude_sample is not None and state.heading is not None:
            assert state.roll is not None and state.pitch is not None
            shown.append((state.attitude_sample, state.roll, state.pitch, state.heading, state.truth))

    with _port(_sent(sent), simulation=sim) as port:
        monitor = Monitor(port)
        monitor.start()
        state = monitor.run(SECONDS, take)
    lines = [parse_line(text) for text in sent]
    # The shown angles are the board's ATT line for the shown sample.
    attitude = {a.sample: a for a in (Attitude.from_line(line) for line in lines if line.kind == "ATT")}
    last = attitude[state.attitude_sample]  # type: ignore[index]
    assert (state.roll, state.pitch, state.heading, state.flags) == (last.roll, last.pitch, last.heading, last.flags)
    # CAP facts and STAT counters as the board sent them.
    caps = [line.keys() for line in lines if line.kind == "CAP"]
    assert state.capability is not None and state.capability.keys == caps[-1]
    assert state.calibration == "defaults" and state.firmware == caps[-1]["fw"] and state.reset_cause == "power"
    stats = [line.keys() for line in lines if line.kind == "STAT"]
    assert state.stats >= SECONDS - 1 and state.stat in stats
    # The sample rate on the board's clock (the sample index over the STAT lines).
    assert state.sample_rate_hz is not None and abs(state.sample_rate_hz - DEFAULT_RATE) <= 1
    assert state.dropped == state.corrupt == state.skipped == state.resets == 0
    assert state.seconds >= SECONDS and state.rates_dps is not None and state.field_ut is not None
    # Against the twin's truth, from 2 s on (the gyroscope's bias learnt): degrees.
    settled = [row for row in shown if row[0] - state.first_sample >= 2 * DEFAULT_RATE]  # type: ignore[operator]
    assert len(settled) > 0.8 * (SECONDS - 2) * 25 / 4  # the display's updates: a few ATT lines each
    board = np.array([row[1:4] for row in settled])
    truth = np.array([row[4] for row in settled])
    assert state.truth_declination_deg == declination
    truth[:, 2] -= declination
    error = board - truth
    error[:, 2] = (error[:, 2] + 180.0) % 360.0 - 180.0
    assert np.max(np.abs(error[:, :2])) < 1.5, np.max(np.abs(error), axis=0)
    assert np.max(np.abs(error[:, 2])) < 2.0, np.max(np.abs(error), axis=0)
    assert np.ptp(truth[:, 2]) > 20.0, "the tour turns the board while it is watched"


def test_dropped_and_corrupt_lines_are_counted() -> None:
    damaged: dict[int, str] = {}
    count = 0

    def damage(line: bytes) -> bytes:
        """Every 20th RAW line dropped, every 33rd a bit flipped (its sequence number kept)."""
        nonlocal count
        if not line.startswith(b"$LBRAW,"):
            return line
        count += 1
        sequence = int(line.split(b",")[1])
        if count % 20 == 0:
            damaged[sequence] = "drop"
            return b""
        if count % 33 == 0:
            damaged[sequence] = "flip"
            return line[:12] + bytes([line[12] ^ 0x01]) + line[13:]
        return line

    with _port(damage) as port:
        monitor = Monitor(port)
        monitor.start()
        state = monitor.run(SECONDS)
        seen = port.sequence.last
    assert seen is not None
    dropped = sum(1 for seq, kind in damaged.items() if seq < seen and kind == "drop")
    flipped = sum(1 for seq, kind in damaged.items() if seq < seen and kind == "flip")
    assert dropped >= 5 and flipped >= 3
    assert state.corrupt == flipped
    assert state.dropped == dropped + flipped, "a corrupt line is a gap in the sequence numbers too"
    assert state.skipped == dropped + flipped, "each was a RAW line: a sample missing"
    with pytest.raises(ProtocolError):  # a flip is caught by the checksum
        parse_line("$LBRAW,1,2*00")


def test_a_board_reset_is_taken_up() -> None:
    with _port() as port:
        monitor = Monitor(port)
        monitor.start()
        pressed = []

        def press(state: MonitorState) -> None:
            if state.samples >= 60 and not pressed:
                pressed.append(state.samples)
                port.bridge.reset()

        state = monitor.run(None, press, stop=lambda s: s.resets == 1 and s.seconds >= 1.0)
    assert state.resets == 1 and state.reset_cause == "external"
    assert state.samples > pressed[0] and state.corrupt == 0


def test_the_command_prints_the_figures_without_a_terminal(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["monitor", "--port", "sim", "--once", "--firmware", str(FIRMWARE)])
    assert result.exit_code == 0, result.output
    text = result.output
    assert "board     Laban firmware" in text and "(reset: power)" in text
    assert "chips     MPU6050@68, HMC5883L@1E; ±8 g, ±500 °/s" in text
    assert "calib.    defaults" in text and "truth     roll" in text
    stat = re.search(r"STAT      fifo=0 lost=0 late=(\d+)", text)
    stream = re.search(r"\d+ samples at (\d+) Hz \(board clock\), dropped lines (\d+), corrupt lines 0", text)
    assert stat and stream, text
    # The rate is the sample index's advance over the STAT lines so far (up to ten), and the
    # board sends a STAT line up to 250 ms after its second (halfway between two streamed
    # lines: docs/protocol.md): over this short run's few STAT lines, within 10 %.
    assert 45 <= int(stream.group(1)) <= 55, text
    # A line the board skips while its port is busy with the answers to the monitor's own
    # commands is counted in STAT's late (docs/protocol.md): every dropped line is one of those.
    assert int(stream.group(2)) <= int(stat.group(1)), text


def test_a_missing_port_is_one_clear_line() -> None:
    result = CliRunner().invoke(main, ["monitor", "--port", "/dev/laban-no-such-port", "--once"])
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert "no serial port /dev/laban-no-such-port: is the board plugged in?" in result.output


def test_a_pulled_cable_is_waited_for_and_the_board_taken_up_again() -> None:
    import threading

    with _port() as port:
        monitor = Monitor(port)
        monitor.start()
        pulled = []

        def pull(state: MonitorState) -> None:
            if state.samples >= 60 and not pulled:
                pulled.append(state.samples)
                port.bridge.unplug()
                threading.Timer(0.3, port.bridge.replug).start()

        state = monitor.run(None, pull, stop=lambda s: s.reconnects == 1 and s.seconds >= 1.0, reconnect=10.0)
    assert state.reconnects == 1 and state.reset_cause == "power" and state.resets == 1
    assert any(message.startswith("lost sim") for message in state.messages)
    assert state.samples > pulled[0] + DEFAULT_RATE and state.corrupt == 0 and state.dropped == 0
