"""Recording a board over its serial port into a Laban log (`laban record`).

    with open_port("/dev/ttyUSB0") as port:
        summary = record(port, "walk.csv", duration=30.0)

The recorder waits for the board's banner (opening an Uno's port resets it), reads its
capability and calibration ($LBCONF), switches it to raw mode at a rate that fits the
port, and writes every RAW sample, decoded by the C core (record.raw_to_log), as a log
row as soon as it is complete: the board's own estimate (its ATT line for that sample)
in the estimate columns, and, from the simulated board, the twin's truth. Rows are
flushed to the file as they come, so a crash or a kill loses nothing that arrived but
the one sample still waiting for its ATT line. Corrupt lines and sequence gaps are
counted, never written as data; at the end they go into the log's metadata.

`open_port("sim", ...)` runs the real firmware in the simulated board behind a
pseudo-terminal (bridge.SimBridge) and opens that with pyserial: the same code path.
"""

from __future__ import annotations

import contextlib
import errno
import os
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd
import serial
from numpy.typing import NDArray

from ..logfile import ACCEL, EULER, FORMAT_VERSION, GYRO, MAG, MAGIC, TRUTH, UNITS
from .connect import BANNER_TIMEOUT, Banner, BoardError, wait_banner
from .protocol import Attitude, Line, ProtocolError, RawSample, SequenceCheck, command, parse_line
from .record import Capability, raw_to_log

if TYPE_CHECKING:
    from ..twin.board import Simulation

__all__ = ["RecordError", "RecordSummary", "Recorder", "open_port", "record"]

#: Wall seconds `record` waits for a port that went away (a cable pulled) to come back.
RECONNECT_TIMEOUT = 30.0
#: Raw mode at 115200 baud: a RAW line (about 75 characters) per sample at 50 Hz and ATT
#: at 25 Hz, about 40 % of the port, lose nothing. At 100 Hz (65 % of the port) the
#: simulated board skipped a RAW line every few seconds (STAT's `late`: a line starts
#: only with 40 bytes free in the Uno's 64-byte transmit buffer); docs/benchmarks.md's
#: throughput table has raw mode at 200 Hz far from sustained.
DEFAULT_RATE = 50.0
DEFAULT_OUT = 25.0
#: Simulated seconds added to a twin's motion for the board's boot (banner, checks).
SIM_BOOT_MARGIN_S = 6.0

TruthSource = Callable[[list[RawSample]], NDArray[np.float64]]


#: A recording could not start or went wrong: one line naming the cause and the fix.
RecordError = BoardError


@dataclass
class RecordSummary:
    """What a recording got."""

    path: Path
    rows: int = 0
    corrupt: int = 0  #: lines that failed their checksum or were cut short
    lost: int = 0  #: lines missing from the sequence numbers
    resets: int = 0  #: banners after the first (the board restarted)
    skipped_samples: int = 0  #: jumps in the RAW sample index
    seconds: float = 0.0  #: the samples' time span
    wall_s: float = 0.0
    messages: list[str] = field(default_factory=list)  #: WARN and ERR lines
    error: str | None = None  #: why the recording ended early (the port went away)
    reconnects: int = 0  #: times the port went away and came back
    gaps: list[tuple[float, float]] = field(default_factory=list)  #: (t of the last row before, wall s without samples)
    gap_s: float = 0.0  #: wall seconds without samples across all gaps
    events: list[str] = field(default_factory=list)  #: what was told about lost ports and resets

    def report(self) -> str:
        rate = self.rows / self.seconds if self.seconds > 0 else 0.0
        return (
            f"wrote {self.path}: {self.rows} samples over {self.seconds:.2f} s ({rate:.1f} Hz); "
            f"corrupt lines {self.corrupt}, sequence gaps {self.lost} lines, samples skipped "
            f"{self.skipped_samples}, board resets {self.resets}, reconnects {self.reconnects}"
            + (
                f" ({len(self.gaps)} gap{'s' * (len(self.gaps) > 1)}, {self.gap_s:.2f} s without samples)"
                if self.gaps
                else ""
            )
        )


@contextmanager
def open_port(
    port: str,
    baud: int = 115200,
    *,
    scenario: str = "tour",
    seed: int = 1,
    duration: float = 30.0,
    setup: str = "gy521+gy271",
    rate: float = DEFAULT_RATE,
    firmware: str | Path | None = None,
    mangle: Callable[[bytes], bytes] | None = None,
    simulation: Simulation | None = None,
    realtime: bool = False,
    eeprom: str | Path | None = None,
) -> Iterator[Port]:
    """The board's serial port, opened with pyserial. "sim": the real firmware in the
    simulated board (its twin doing `scenario` for `duration` s and a margin for the
    boot, at `rate`, the fusion rate the recorder asks for: one burst per sample, or the
    twin `simulation` made by the caller) behind a pty; `mangle` is the bridge's test
    hook on each line it sends; `realtime` keeps simulated time to the wall clock (a
    live view) instead of running as fast as the program reads; `eeprom` the simulated
    board's EEPROM file (read at power-on, written at the end)."""
    bridge = None
    truth: TruthSource | None = None
    path = port
    if port == "sim":
        from .bridge import SimBridge, SimTruth, find_firmware, flash_size_warned
        from .sim import SimBoard

        elf = Path(firmware) if firmware is not None else find_firmware()
        if simulation is None:
            simulation = sim_twin(scenario, duration, rate, seed)
        flash = flash_size_warned(elf)
        board = SimBoard(
            elf, setup, simulation=simulation, at_end="hold", flash_size=flash, realtime=realtime, eeprom=eeprom
        )
        bridge = SimBridge(board, mangle=mangle)
        truth = SimTruth(simulation)
        path = bridge.path
    try:
        try:
            handle = serial.Serial(path, baud, timeout=0.1, exclusive=True)
        except serial.SerialException as error:
            raise RecordError(_open_error(port, error)) from None
        opened = Port(port, handle, truth, path=path)
        try:
            if bridge is not None:
                bridge.start()  # the board powers on now, as opening an Uno's port resets it
            opened.bridge = bridge
            if bridge is not None:
                sim_bridge = bridge
                opened.failure = lambda: (
                    sim_bridge.error
                    or (f"the simulated board stopped ({sim_bridge.board.ended})" if sim_bridge.board.ended else None)
                )
            yield opened
        finally:
            opened.close()
    finally:
        if bridge is not None:
            bridge.close()


def sim_twin(scenario: str, duration: float, rate: float = DEFAULT_RATE, seed: int = 1) -> Simulation:
    """The twin that open_port("sim") runs when given none: `scenario` for `duration`
    seconds and a margin for the board's boot, at `rate` Hz (one burst per sample)."""
    from .. import twin

    return twin.simulate(scenario, duration + SIM_BOOT_MARGIN_S, rate=rate, seed=seed)


def _open_error(port: str, error: serial.SerialException) -> str:
    code = error.errno
    text = str(error)
    if code == errno.ENOENT or "No such file" in text:
        return f"no serial port {port}: is the board plugged in? (Linux: ls /dev/ttyUSB* /dev/ttyACM*)"
    if code in (errno.EBUSY, errno.EAGAIN) or "lock" in text.lower() or "busy" in text.lower():
        return f"{port} is busy: another program (a serial monitor, the Arduino IDE, laban monitor) has it open"
    if code == errno.EACCES or "Permission denied" in text:
        return f"no permission to open {port}: add yourself to the dialout group (sudo usermod -aG dialout $USER)"
    return f"cannot open {port}: {text}"


class Port:
    """An open serial port and the lines that come from it, with the counts every reader keeps."""

    def __init__(
        self, name: str, handle: serial.Serial, truth: TruthSource | None = None, *, path: str | None = None
    ) -> None:
        self.name = name
        self.handle = handle
        self.truth = truth
        #: The device to open again after it went away (a symlink for the simulated board).
        self.path = path if path is not None else name
        self.sequence = SequenceCheck()
        self.corrupt = 0
        self.banners = 0
        #: A banner has come since the port was (re)opened: from then on a bad line is corrupt.
        self.synced = False
        self._buffer = bytearray()
        self._pushback: list[Line] = []
        #: The last read timed out with nothing at all.
        self.idle = False
        #: The simulated board's bridge (port "sim"), for tests.
        self.bridge: Any = None
        #: Called with every line parsed (a transcript, a live display).
        self.listeners: list[Callable[[Line], None]] = []
        #: Why the other end is gone for good (the simulated board), or None.
        self.failure: Callable[[], str | None] = lambda: None

    def send(self, text: str) -> None:
        self.handle.write(text.encode() + b"\n")
        self.handle.flush()

    def close(self) -> None:
        with contextlib.suppress(serial.SerialException, OSError):
            self.handle.close()

    def reopen(self, timeout: float = RECONNECT_TIMEOUT, *, poll: float = 0.2) -> float:
        """Closes the port and opens it again as soon as it is back (a USB cable pulled
        and plugged in again: the device goes away and comes back, maybe after a while);
        returns the wall seconds it took. The board resets on the open: wait_banner()
        next. Raises RecordError when it is not back within `timeout` wall seconds."""
        started = time.monotonic()
        self.close()
        self._buffer.clear()
        self._pushback.clear()
        self.synced = False
        self.sequence.last = None  # what was lost while away is the gap, not sequence gaps
        last_error = "it did not come back"
        while True:
            if os.name == "nt" or os.path.exists(self.path):  # COM ports are not files
                try:
                    self.handle = serial.Serial(self.path, self.handle.baudrate, timeout=0.1, exclusive=True)
                    return time.monotonic() - started
                except serial.SerialException as error:  # back but not ready yet (udev, permissions)
                    last_error = _open_error(self.name, error)
            if time.monotonic() - started > timeout:
                raise RecordError(f"{self.name} did not come back within {timeout:g} s ({last_error})")
            time.sleep(poll)

    def lines(self) -> list[Line]:
        """The complete lines that have arrived (waits up to the port's timeout for some)."""
        if self._pushback:
            out, self._pushback = self._pushback, []
            return out
        data = self.handle.read(max(1, self.handle.in_waiting))
        self.idle = not data
        if not data:
            return []
        self._buffer += data
        got: list[Line] = []
        while True:
            end = self._buffer.find(b"\n")
            if end < 0:
                break
            raw = bytes(self._buffer[:end])
            del self._buffer[: end + 1]
            text = raw.decode("latin-1").rstrip("\r")
            # A banner glued to a line a reset cut short: take it from its "$" on.
            start = text.rfind("$LBHELLO,")
            if start > 0:
                text = text[start:]
                if self.synced:
                    self.corrupt += 1
            if not text:
                continue
            try:
                line = parse_line(text)
            except ProtocolError:
                if self.synced:  # before the banner: half lines from before the open
                    self.corrupt += 1
                continue
            if line.kind == "HELLO":
                self.banners += 1
                self.synced = True
            self.sequence.feed(line)
            for listener in self.listeners:
                listener(line)
            got.append(line)
        if len(self._buffer) > 4096:  # no line end in 4 kB: not the Laban protocol
            self._buffer.clear()
            self.corrupt += self.synced
        return got

    def push_back(self, lines: list[Line]) -> None:
        """Lines taken from lines() but not used: the next lines() gives them first."""
        self._pushback = lines + self._pushback

    def wait(
        self,
        accept: Callable[[Line], bool],
        timeout: float,
        what: str,
        *,
        on_line: Callable[[Line], None] | None = None,
    ) -> tuple[Line, list[Line]]:
        """The first line accepted within `timeout` wall seconds, and the lines before it
        (each also handed to `on_line` as it arrives: a live display keeps moving).
        Raises RecordError at the timeout, or as soon as the other end is gone for good."""
        deadline = time.monotonic() + timeout
        before: list[Line] = []
        while time.monotonic() < deadline:
            for index, line in enumerate(pending := self.lines()):
                if accept(line):
                    self._pushback = pending[index + 1 :]
                    return line, before
                before.append(line)
                if on_line is not None:
                    on_line(line)
            if self.idle and (failure := self.failure()):
                raise RecordError(f"no {what} from {self.name}: {failure}")
        raise RecordError(f"no {what} from {self.name} within {timeout:g} s")


@dataclass
class _Setup:
    capability: Capability
    hello: Line
    calibration: Line | None
    warnings: list[Line]


def start_raw_mode(
    port: Port, rate: float, out: float, banner_timeout: float = BANNER_TIMEOUT, *, banner: Line | None = None
) -> _Setup:
    """Waits for the board's banner (connect.wait_banner; `banner`: one already read),
    reads its calibration ($LBCONF) and switches it to raw mode at `rate` Hz with ATT
    lines at `out` Hz (recorder, monitor)."""
    booted: Banner = wait_banner(port, banner_timeout, after=banner)

    def answer(name: str) -> Callable[[Line], bool]:
        return lambda line: line.kind in ("OK", "ERR") and bool(line.fields) and line.fields[0] == name

    def ask(text: str, name: str) -> tuple[Line, list[Line]]:
        port.send(text)
        got, before = port.wait(answer(name), 3.0, f"answer to {text}")
        if got.kind == "ERR":
            raise RecordError(f"the board refused {text}: {','.join(got.fields)}")
        return got, before

    seen = list(booted.boot)
    _, before = ask(command("CONF"), "conf")
    seen += before
    calibration = next((line for line in reversed(before) if line.kind == "CAL"), None)
    seen += ask(command("RATE", f"{rate:g}"), "rate")[1]
    seen += ask(command("OUT", f"{out:g}"), "out")[1]
    seen += ask(command("MODE", "raw"), "mode")[1]
    cap, before = port.wait(lambda line: line.kind == "CAP", 3.0, "capability line (CAP) of raw mode")
    seen += before
    capability = Capability.from_line(cap)
    warnings = {line.fields: line for line in seen if line.kind in ("WARN", "ERR")}  # once each
    return _Setup(capability, booted.hello, calibration, list(warnings.values()))


def _message(line: Line) -> str:
    """A WARN or ERR line for people: "warn eeprom: no calibration in EEPROM: ..."."""
    code, *rest = line.fields or ("?",)
    return f"{line.kind.lower()} {code}: {','.join(rest)}"


class Recorder:
    """Writes the log as rows come: the header first, then each batch of rows in one
    write() (a kill never leaves half a row), flushed to the disk.

    `t_offset` (s) is added to each row's t (sample index / rate): after a reconnect
    the board's index starts again and t goes on from where it was."""

    def __init__(self, path: Path, setup: _Setup, with_truth: bool, meta: dict[str, object]) -> None:
        self.path = path
        self.setup = setup
        self.with_truth = with_truth
        self.columns = ["t", *ACCEL, *GYRO, *MAG, *(TRUTH if with_truth else ()), *EULER, "sample", "temp", "flags"]
        self.meta = meta
        self.t_offset = 0.0
        self.last_t: float | None = None
        self._fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o666)
        self._header_lines = self._header().count("\n")
        self._write(self._header().encode())

    def _write(self, data: bytes) -> None:
        view = memoryview(data)
        while view:
            view = view[os.write(self._fd, view) :]

    def _header(self) -> str:
        units = " ".join(f"{name}={UNITS[name]}" for name in self.columns if name in UNITS)
        lines = [f"# {MAGIC}", f"# format: {FORMAT_VERSION}", f"# units: {units}"]
        lines += [f"# {key}: {value}" for key, value in self.meta.items()]
        return "\n".join(lines) + "\n" + ",".join(self.columns) + "\n"

    def write(
        self, samples: list[RawSample], attitude: list[Attitude | None], truth: NDArray[np.float64] | None
    ) -> None:
        if not samples:
            return
        log = raw_to_log(samples, self.setup.capability)
        euler = np.array(
            [(a.roll, a.pitch, np.nan if a.heading is None else a.heading) if a else (np.nan,) * 3 for a in attitude]
        )
        flags = np.array([np.nan if a is None else a.flags for a in attitude])
        data: dict[str, Any] = {"t": log.t + self.t_offset}
        self.last_t = float(log.t[-1] + self.t_offset)
        blocks: list[tuple[tuple[str, ...], NDArray[np.float64] | None]] = [
            (ACCEL, log.acc),
            (GYRO, log.gyr),
            (MAG, log.mag),
        ]
        if self.with_truth:
            blocks.append((TRUTH, truth if truth is not None else np.full((len(samples), 4), np.nan)))
        blocks.append((EULER, euler))
        for names, block in blocks:
            assert block is not None
            data.update({name: np.asarray(block[:, i], np.float32) for i, name in enumerate(names)})
        data["sample"] = np.asarray(log.extra["sample"], np.float64)
        data["temp"] = np.asarray(log.extra["temp"], np.float32)
        data["flags"] = flags.astype(np.float32)
        text = pd.DataFrame(data, columns=self.columns).to_csv(
            index=False, header=False, na_rep="", lineterminator="\n"
        )
        self._write(text.encode())
        os.fsync(self._fd)

    def finish(self, final: dict[str, object]) -> None:
        """Closes the file and puts the final counts into its metadata (the rows stay)."""
        os.close(self._fd)
        self.meta.update(final)
        body = self.path.read_bytes()
        rows = body.split(b"\n", self._header_lines)[-1]
        temporary = self.path.with_name(self.path.name + ".tmp")
        temporary.write_bytes(self._header().encode() + rows)
        os.replace(temporary, self.path)


def record(
    port: Port,
    output: str | Path,
    duration: float = 30.0,
    *,
    rate: float = DEFAULT_RATE,
    out: float = DEFAULT_OUT,
    banner_timeout: float = BANNER_TIMEOUT,
    progress: Callable[[RecordSummary], None] | None = None,
    until: Callable[[], bool] | None = None,
    reconnect: float = RECONNECT_TIMEOUT,
    say: Callable[[str], None] | None = None,
) -> RecordSummary:
    """Records `duration` seconds of samples (their own clock: sample index / rate) from
    an open port into the log `output`, or until `until()` is true (asked after each
    batch); returns the counts. Rows are flushed as they come.

    When the port goes away (a cable pulled) the recorder waits up to `reconnect` wall
    seconds for it to come back (0: it stops there), waits for the banner of the board
    that reset, starts raw mode again and goes on appending to the same log; a board
    that resets with the port open (its reset button) is taken up the same way. Each
    gap is counted, told through `say` and kept in the log's metadata; no row is written
    twice. t goes on across a gap by the wall-clock time it took."""
    started = time.monotonic()
    setup = start_raw_mode(port, rate, out, banner_timeout)
    capability = setup.capability
    keys = capability.keys
    meta: dict[str, object] = {
        "rate_hz": capability.rate_hz,
        "source": "laban record",
        "port": port.name,
        "firmware": capability.firmware,
        "reset_cause": setup.hello.fields[2] if len(setup.hello.fields) > 2 else "unknown",
        "imu": keys.get("imu", "MPU6050"),
        "mag_chip": capability.magnetometer,
        "mag_axes": str(capability.mag_axes),
        "accel_range": f"{capability.accel_range_g}g",
        "gyro_range": f"{capability.gyro_range_dps}dps",
        "dlpf": keys.get("dlpf", ""),
        "estimator": keys.get("est", ""),
        "out_hz": keys.get("out", ""),
        "declination_deg": keys.get("decl", ""),
        "calibration": keys.get("cal", ""),
        "calibration_flags": keys.get("calflags", ""),
    }
    if setup.calibration is not None:
        fields = setup.calibration.fields
        meta["calibration_crc"] = next((f.split("=", 1)[1] for f in fields if f.startswith("crc=")), "")
        meta["calibration_values"] = " ".join(f for f in fields if not f.startswith("crc="))
    meta["estimate"] = "the board's ATT lines (roll, pitch, heading) on the rows of their samples"
    output = Path(output)
    writer = Recorder(output, setup, port.truth is not None, meta)
    summary = RecordSummary(output)
    summary.messages += [_message(line) for line in setup.warnings]
    base = (port.corrupt, port.sequence.lost, port.banners)
    pending: RawSample | None = None
    pending_att: Attitude | None = None
    first: int | None = None  # the sample index of this segment's first sample
    last_index: int | None = None
    before = 0.0  # seconds of samples in the segments before this one
    last_sample_wall = time.monotonic()
    gap_wall: float | None = None  # the wall clock when the samples stopped, until they start again
    wall_limit = started + duration * 3.0 + 30.0

    def tell(text: str) -> None:
        summary.events.append(text)
        if say is not None:
            say(text)

    def flush(batch: list[RawSample], atts: list[Attitude | None]) -> None:
        truth = port.truth(batch) if port.truth is not None and batch else None
        writer.write(batch, atts, truth)
        summary.rows += len(batch)

    def resume(why: str, banner: Line | None) -> None:
        """Takes the board up again after it went away (banner None) or reset."""
        nonlocal setup, first, last_index, before, gap_wall, wall_limit
        lost_at = time.monotonic()
        at = f"{writer.last_t:.2f} s" if writer.last_t is not None else "the start"
        if banner is None:
            if reconnect <= 0:
                raise RecordError(f"{why}: the rows received so far are in {output}")
            tell(f"{why} at t={at}: waiting up to {reconnect:g} s for it to come back")
            deadline = lost_at + reconnect
            gone = f"{port.name} did not come back within {reconnect:g} s: the rows received so far are in {output}"
            while True:
                try:
                    port.reopen(max(deadline - time.monotonic(), 0.0))
                except RecordError:
                    raise RecordError(gone) from None
                try:
                    setup = start_raw_mode(port, rate, out, banner_timeout)
                    break
                except (serial.SerialException, OSError):  # gone again while starting
                    if time.monotonic() > deadline:
                        raise RecordError(gone) from None
            summary.reconnects += 1
        else:
            tell(f"{why} at t={at}: starting raw mode again")
            setup = start_raw_mode(port, rate, out, banner_timeout, banner=banner)
        old, new = capability, setup.capability
        if (old.rate_hz, old.accel_range_g, old.gyro_range_dps, old.magnetometer) != (
            new.rate_hz,
            new.accel_range_g,
            new.gyro_range_dps,
            new.magnetometer,
        ):
            raise RecordError(
                f"the board came back with other settings ({new.keys}) than at the start ({old.keys}): stopped, "
                f"the rows so far are in {output}"
            )
        if first is not None and last_index is not None:
            before += (last_index - first + 1) / capability.rate_hz
        first = last_index = None
        gap_wall = last_sample_wall
        wall_limit += time.monotonic() - lost_at
        if hasattr(port.truth, "restart"):
            port.truth.restart()  # type: ignore[union-attr]
        tell(
            f"{port.name}: the board is back after {time.monotonic() - lost_at:.1f} s (reset: "
            f"{_reset_cause(setup.hello)}); recording goes on in {output}"
        )

    try:
        done = False
        while not done:
            if time.monotonic() > wall_limit:
                summary.messages.append(f"stopped: no {duration:g} s of samples within the wall-clock limit")
                break
            try:
                lines = port.lines()
            except (serial.SerialException, OSError) as error:
                if pending is not None:
                    flush([pending], [pending_att])
                    pending = None
                try:
                    resume(f"lost {port.name} ({error})", None)
                except RecordError as stop:
                    summary.error = str(stop)
                    break
                continue
            if port.idle and (failure := port.failure()):
                summary.error = f"{failure}: the rows received so far are in {output}"
                break
            batch: list[RawSample] = []
            atts: list[Attitude | None] = []
            for position, line in enumerate(lines):
                if line.kind == "RAW":
                    try:
                        sample = RawSample.from_line(line)
                    except ProtocolError:
                        port.corrupt += 1
                        continue
                    if pending is not None:
                        batch.append(pending)
                        atts.append(pending_att)
                    pending, pending_att = sample, None
                    if last_index is not None and sample.sample != last_index + 1:
                        summary.skipped_samples += (sample.sample - last_index - 1) % 2**32
                    last_index = sample.sample
                    last_sample_wall = time.monotonic()
                    if first is None:
                        first = sample.sample
                        if gap_wall is not None and writer.last_t is not None:
                            gap = last_sample_wall - gap_wall
                            summary.gaps.append((writer.last_t, gap))
                            summary.gap_s += gap
                            start_t = writer.last_t + max(gap, 1.0 / capability.rate_hz)
                            writer.t_offset = start_t - sample.sample / capability.rate_hz
                            gap_wall = None
                    if before + (sample.sample - first) / capability.rate_hz >= duration:
                        done = True
                        break
                elif line.kind == "ATT":
                    try:
                        attitude = Attitude.from_line(line)
                    except ProtocolError:
                        port.corrupt += 1
                        continue
                    if pending is not None and attitude.sample == pending.sample:
                        pending_att = attitude
                        batch.append(pending)
                        atts.append(pending_att)
                        pending = None
                elif line.kind in ("WARN", "ERR"):
                    summary.messages.append(_message(line))
                elif line.kind == "HELLO":  # the board reset: its sample index starts again
                    if pending is not None:
                        batch.append(pending)
                        atts.append(pending_att)
                        pending = None
                    flush(batch, atts)
                    batch, atts = [], []
                    port.push_back(lines[position + 1 :])
                    try:
                        resume(f"the board reset ({_reset_cause(line)})", line)
                    except RecordError as stop:
                        summary.error = str(stop)
                        done = True
                    break
            if port.idle and pending is not None:  # the port is quiet: no ATT is coming for it
                batch.append(pending)
                atts.append(pending_att)
                pending = None
            flush(batch, atts)
            summary.corrupt = port.corrupt - base[0]
            summary.lost = port.sequence.lost - base[1]
            summary.resets = port.banners - base[2]
            if first is not None and last_index is not None:
                summary.seconds = before + (last_index - first + 1) / capability.rate_hz
            summary.wall_s = time.monotonic() - started
            if progress is not None:
                progress(summary)
            if until is not None and until():
                done = True
        if pending is not None:
            flush([pending], [pending_att])
    finally:
        with contextlib.suppress(serial.SerialException, OSError):
            port.send(command("MODE", "att"))
        summary.wall_s = time.monotonic() - started
        final: dict[str, object] = {
            "samples": summary.rows,
            "corrupt_lines": summary.corrupt,
            "sequence_gaps": summary.lost,
            "samples_skipped": summary.skipped_samples,
            "board_resets": summary.resets,
            "reconnects": summary.reconnects,
        }
        if summary.gaps:
            final["gaps"] = "; ".join(f"after t={t:.3f} s for {gap:.3f} s" for t, gap in summary.gaps)
        writer.finish(final)
    return summary


def _reset_cause(hello: Line) -> str:
    return hello.fields[2] if len(hello.fields) > 2 else "unknown"
