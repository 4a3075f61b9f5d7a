"""The simulated board: the real firmware ELF on an ATmega328P in simavr (laban-board,
sim/board/), its I2C chips fed from the digital twin, its serial port here.

    with SimBoard("build/firmware/LabanFirmware.ino.elf", setup="gy87", simulation=sim) as board:
        hello = board.wait_line(b"$LBHELLO")
        board.send_line("$LBCONF")
        board.wait_line(lambda text: text.startswith(b"$LBOK"), timeout=0.5)
        board.reset()
        summary = board.stop()

The simulation runs only while this driver asks it to (run, wait_line), so a test is
deterministic: the same firmware, feed and calls give the same lines at the same
simulated times and the same cycle counts, on any machine. Time is simulated time
(seconds since the harness started, running on across resets) unless a name says
"wall". Every call that waits also has a wall-clock limit, so that a hung harness
fails a test instead of hanging it. docs/sim.md describes the harness.
"""

from __future__ import annotations

import json
import os
import re
import select
import shutil
import struct
import subprocess
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any, Literal

from ..twin.board import Simulation
from .feed import DEFAULT_FREQUENCY_HZ, write_feed

__all__ = [
    "LARGE_FLASH",
    "SETUPS",
    "UNO_FLASH",
    "Line",
    "SimBoard",
    "SimBoardEndedError",
    "SimBoardError",
    "SimBoardTimeoutError",
    "find_harness",
    "flash_size_for",
    "program_size",
]

#: The Uno's flash for a sketch (boards.txt uno.upload.maximum_size).
UNO_FLASH = 32256
#: Program memory given to the simulated part for a build that does not fit the Uno
#: (laban-board --flash-size; its 2 KB of SRAM stay the ATmega328P's).
LARGE_FLASH = 131072


def program_size(elf: str | Path) -> tuple[int, int]:
    """(flash, static SRAM) of an AVR ELF in bytes: .text + .data, .data + .bss (avr-size)."""
    output = subprocess.run(["avr-size", str(elf)], check=True, capture_output=True, text=True).stdout
    text, data, bss = (int(value) for value in output.split("\n")[1].split()[:3])
    return text + data, data + bss


def flash_size_for(elf: str | Path) -> int | None:
    """SimBoard's flash_size for an ELF: None (the ATmega328P's 32 KB) when it fits the
    Uno, else LARGE_FLASH, so that a development build still runs (never on an Uno)."""
    return None if program_size(elf)[0] <= UNO_FLASH else LARGE_FLASH


#: The sensor set-ups laban-board knows (its --setup).
SETUPS = ("gy521+gy271", "gy87", "qmc", "nomag", "nompu", "stuck", "da5883", "qmc5883p")

#: Why a run ended for good: the --duration passed, the feed ended (at_end="stop"), or
#: the program stopped (sleep with interrupts off).
_ENDINGS = ("duration", "feed", "program", "interrupted")
_HEADER = struct.Struct("<cQI")

LineMatch = Callable[[bytes], bool] | bytes | str | re.Pattern[bytes]


class SimBoardError(RuntimeError):
    """The harness failed (bad options, a crash, a broken pipe): its message, exit code
    and what it wrote on stderr."""

    def __init__(self, message: str, exit_code: int | None = None, log: str = "") -> None:
        super().__init__(message)
        self.exit_code = exit_code
        self.log = log


class SimBoardTimeoutError(SimBoardError, TimeoutError):
    """A wait ran out of simulated or wall time."""


class SimBoardEndedError(SimBoardError):
    """The run has ended (duration, feed, or the program stopped) before what was awaited."""


@dataclass(frozen=True)
class Line:
    """A line the board sent."""

    text: bytes  #: without its line end ("\\r\\n" or "\\n")
    t: float  #: s, simulated: when its "\\n" had left the TX pin
    cycle: int  #: the same, in CPU cycles

    def __str__(self) -> str:
        return self.text.decode("latin-1")


def find_harness() -> Path:
    """laban-board: $LABAN_BOARD, else build/sim/laban-board under the working
    directory, else on PATH."""
    candidates = []
    if os.environ.get("LABAN_BOARD"):
        candidates.append(Path(os.environ["LABAN_BOARD"]))
    candidates.append(Path.cwd() / "build" / "sim" / "laban-board")
    found = shutil.which("laban-board")
    if found:
        candidates.append(Path(found))
    for candidate in candidates:
        if candidate.is_file() and os.access(candidate, os.X_OK):
            return candidate
    raise SimBoardError(
        "laban-board not found: build it (make sim builds build/sim/laban-board) and run from the repository, "
        "or set LABAN_BOARD to its path"
    )


def _predicate(match: LineMatch) -> tuple[Callable[[bytes], bool], str]:
    if isinstance(match, str):
        match = match.encode()
    if isinstance(match, bytes):
        prefix = match
        return (lambda text: text.startswith(prefix)), f"a line starting {prefix!r}"
    if isinstance(match, re.Pattern):
        pattern = match
        return (lambda text: pattern.search(text) is not None), f"a line matching {pattern.pattern!r}"
    return match, "a line the predicate accepts"


class SimBoard:
    """The firmware in laban-board, as a context manager.

    Args:
        firmware: the sketch's ELF (an ATmega328P build, as `make firmware` prints).
        setup: the sensors on the bus, one of SETUPS.
        simulation: a twin recording whose register bytes the chips serve (written to a
            feed file for the run); or
        feed: a feed file written by write_feed. Neither: the data registers read 0.
        eeprom: a file holding the EEPROM (1024 bytes): read at start (erased if it does
            not exist), written when the board stops. None: an erased EEPROM, not kept.
        at_end: when the feed ends, "stop" the run (waits then raise SimBoardEndedError) or
            "hold" its last sample.
        mpu_address, mpu_id: the MPU6050's address (0x68, 0x69) and WHO_AM_I.
        reset_after_eeprom_writes: reset the AVR right after its k-th EEPROM byte write
            (counted from the start) has started; that byte is written, later ones not.
        power_off_after_eeprom_writes: power the board off and on there instead; that
            byte is left erased (0xFF).
        reset_at: simulated times (s, increasing) at which to reset the AVR (its reset
            pin), wherever the firmware is then.
        realtime: keep simulated time to the wall clock (a live board).
        trace_i2c: every I2C event on the harness's stderr (the `log`).
        harness: laban-board's path (default: find_harness()).
        frequency_hz: the AVR's clock.
        flash_size: program memory in bytes (32768, the ATmega328P's, when None; up to
            131072 for a development build that does not fit the Uno yet).
        wall_timeout: the longest any one call may wait for the harness, wall seconds.
    """

    def __init__(
        self,
        firmware: str | Path,
        setup: str = "gy521+gy271",
        *,
        simulation: Simulation | None = None,
        feed: str | Path | None = None,
        eeprom: str | Path | None = None,
        at_end: Literal["stop", "hold"] = "stop",
        mpu_address: int = 0x68,
        mpu_id: int = 0x68,
        reset_after_eeprom_writes: int | None = None,
        power_off_after_eeprom_writes: int | None = None,
        reset_at: Sequence[float] = (),
        realtime: bool = False,
        trace_i2c: bool = False,
        harness: str | Path | None = None,
        frequency_hz: int = DEFAULT_FREQUENCY_HZ,
        flash_size: int | None = None,
        wall_timeout: float = 300.0,
    ) -> None:
        if setup not in SETUPS:
            raise ValueError(f"unknown setup {setup!r}: one of {', '.join(SETUPS)}")
        if simulation is not None and feed is not None:
            raise ValueError("give a simulation or a feed file, not both")
        if at_end not in ("stop", "hold"):
            raise ValueError(f"at_end is 'stop' or 'hold', not {at_end!r}")
        if reset_after_eeprom_writes is not None and power_off_after_eeprom_writes is not None:
            raise ValueError("give reset_after_eeprom_writes or power_off_after_eeprom_writes, not both")
        self.firmware = Path(firmware)
        self.setup = setup
        self.frequency_hz = frequency_hz
        self.wall_timeout = wall_timeout
        self._simulation = simulation
        self._feed = Path(feed) if feed is not None else None
        self._eeprom = Path(eeprom) if eeprom is not None else None
        self._harness = Path(harness) if harness is not None else None
        self._options: list[str] = ["--setup", setup, "--at-end", at_end, "--frequency", str(frequency_hz)]
        self._options += ["--mpu-address", hex(mpu_address), "--mpu-id", hex(mpu_id)]
        if reset_after_eeprom_writes is not None:
            self._options += ["--reset-after-eeprom-writes", str(int(reset_after_eeprom_writes))]
        if power_off_after_eeprom_writes is not None:
            self._options += ["--power-off-after-eeprom-writes", str(int(power_off_after_eeprom_writes))]
        for t in reset_at:
            self._options += ["--reset-at", repr(float(t))]
        if flash_size is not None:
            self._options += ["--flash-size", str(int(flash_size))]
        if realtime:
            self._options.append("--realtime")
        if trace_i2c:
            self._options.append("--trace-i2c")
        self._process: subprocess.Popen[bytes] | None = None
        self._stderr: IO[bytes] | None = None
        self._directory: tempfile.TemporaryDirectory[str] | None = None
        self._buffer = bytearray()
        self._partial = bytearray()
        self._cursor = 0
        #: Every complete line received, in order.
        self.lines: list[Line] = []
        #: Every reset: (simulated time, cause).
        self.resets: list[tuple[float, str]] = []
        #: The simulation's CPU cycle.
        self.cycle = 0
        #: Why the run ended for good (duration, feed, program), or None while it can run.
        self.ended: str | None = None
        #: The harness's summary, once stopped.
        self.summary: dict[str, Any] | None = None
        self._eeprom_image: bytes | None = None

    # --- life cycle ------------------------------------------------------------------

    def start(self) -> SimBoard:
        """Starts the harness (the AVR is powered on at cycle 0, nothing runs yet)."""
        if self._process is not None:
            raise SimBoardError("the board is already running")
        harness = self._harness if self._harness is not None else find_harness()
        arguments = [str(harness), "--control", *self._options]
        feed = self._feed
        if self._simulation is not None:
            self._directory = tempfile.TemporaryDirectory(prefix="laban-board-")
            feed = write_feed(self._simulation, Path(self._directory.name) / "twin.feed", self.frequency_hz)
        if feed is not None:
            arguments += ["--feed", str(feed)]
        if self._eeprom is not None:
            arguments += ["--eeprom", str(self._eeprom)]
        arguments.append(str(self.firmware))
        self._stderr = tempfile.TemporaryFile()  # noqa: SIM115 (open while the board runs; close() closes it)
        self._process = subprocess.Popen(
            arguments, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self._stderr, bufsize=0
        )
        return self

    def __enter__(self) -> SimBoard:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        if self._process is not None and self._process.poll() is None and exc[0] is None:
            self.stop()
        self.close()

    def stop(self) -> dict[str, Any]:
        """Ends the run: the EEPROM file is written; returns the harness's summary
        (cycles, simulated and wall seconds, per-device I2C transactions and bytes,
        EEPROM writes, serial bytes each way, resets, warnings)."""
        process = self._require()
        self._command("quit")
        deadline = time.monotonic() + self.wall_timeout
        while self.summary is None:
            self._event(deadline)
        try:
            code = process.wait(timeout=max(0.1, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
            raise SimBoardError("laban-board did not exit after its summary", log=self.log) from None
        if code != 0:
            raise SimBoardError(f"laban-board exited with code {code}: {self._last_error()}", code, self.log)
        self.close()
        return self.summary

    def close(self) -> None:
        """Kills the harness if it still runs and removes its files (no summary, the
        EEPROM file is not written: use stop() for that)."""
        process, self._process = self._process, None
        if process is not None:
            if process.poll() is None:
                process.kill()
            process.wait()
            for stream in (process.stdin, process.stdout):
                if stream is not None:
                    stream.close()
        if self._stderr is not None:
            self._log_text = self._read_log()
            self._stderr.close()
            self._stderr = None
        if self._directory is not None:
            self._directory.cleanup()
            self._directory = None

    @property
    def log(self) -> str:
        """What the harness wrote on stderr (warnings, the I2C trace, errors)."""
        if self._stderr is not None:
            return self._read_log()
        return getattr(self, "_log_text", "")

    @property
    def time(self) -> float:
        """Simulated seconds since the harness started."""
        return self.cycle / self.frequency_hz

    # --- the serial port ---------------------------------------------------------------

    def send(self, data: bytes | str) -> None:
        """Queues bytes for the board's serial input: they arrive one frame time apart
        (115200 baud: 86.8 µs), starting now, as the board's receiver takes them."""
        if isinstance(data, str):
            data = data.encode()
        if data:
            self._command("send " + data.hex())

    def send_line(self, text: bytes | str) -> None:
        """send(text + "\\n")."""
        self.send((text.encode() if isinstance(text, str) else text) + b"\n")

    def run(self, seconds: float) -> list[Line]:
        """Runs `seconds` of simulated time (less if the run ends); returns the lines
        that came meanwhile and that no wait_line had taken."""
        self._run(round(seconds * self.frequency_hz), line=False)
        return self.take_lines()

    def take_lines(self) -> list[Line]:
        """The lines received and not yet taken (by this, run or wait_line)."""
        lines = self.lines[self._cursor :]
        self._cursor = len(self.lines)
        return lines

    def wait_line(self, match: LineMatch, timeout: float = 1.0, *, wall_timeout: float | None = None) -> Line:
        """Runs until a line matches and returns it; the lines before it are taken.

        Args:
            match: a predicate on the line's bytes (no line end), a prefix (bytes or str)
                or a compiled bytes regex (searched).
            timeout: simulated seconds from now.
            wall_timeout: wall seconds (default: the board's wall_timeout).
        Raises SimBoardTimeoutError when the time is up, SimBoardEndedError when the run ends first.
        """
        accept, description = _predicate(match)
        end = self.cycle + round(timeout * self.frequency_hz)
        deadline = time.monotonic() + (wall_timeout if wall_timeout is not None else self.wall_timeout)
        while True:
            while self._cursor < len(self.lines):
                line = self.lines[self._cursor]
                self._cursor += 1
                if accept(line.text):
                    return line
            if self.ended is not None:
                message = f"the run ended ({self.ended}) before {description}{self._recent()}"
                raise SimBoardEndedError(message, log=self.log)
            if self.cycle >= end:
                message = f"no {description} within {timeout:g} s of simulated time{self._recent()}"
                raise SimBoardTimeoutError(message, log=self.log)
            if time.monotonic() >= deadline:
                message = f"no {description} within the wall-clock limit{self._recent()}"
                raise SimBoardTimeoutError(message, log=self.log)
            self._run(end - self.cycle, line=True, deadline=deadline)

    def command(self, text: bytes | str, match: LineMatch, timeout: float = 1.0) -> Line:
        """send_line(text), then wait_line(match, timeout)."""
        self.send_line(text)
        return self.wait_line(match, timeout)

    # --- the board ---------------------------------------------------------------------

    def reset(self, kind: Literal["external", "power"] = "external") -> None:
        """Resets the AVR now: "external" as its reset pin does (the chips keep their
        state, MCUSR gets EXTRF), "power" as a power cycle (the chips too, PORF)."""
        self._command(f"reset {kind}")
        count = len(self.resets)
        deadline = time.monotonic() + self.wall_timeout
        while len(self.resets) == count:
            self._event(deadline)

    def reset_after_eeprom_writes(self, count: int, *, power: bool = False) -> None:
        """Arms a reset just after the `count`-th EEPROM byte write from now has started
        (that byte is written, later ones not; with `power`, the board loses power
        there: that byte is left erased and the chips reset too). It happens during a
        later run or wait; `resets` records it."""
        if count < 1:
            raise ValueError(f"count is 1 or more (the next byte written), not {count}")
        self._command(f"trip {int(count)} {'power' if power else 'external'}")

    def eeprom(self) -> bytes:
        """The EEPROM's 1024 bytes now."""
        self._command("eeprom")
        self._eeprom_image = None
        deadline = time.monotonic() + self.wall_timeout
        while self._eeprom_image is None:
            self._event(deadline)
        return self._eeprom_image

    # --- the protocol ------------------------------------------------------------------

    def _require(self) -> subprocess.Popen[bytes]:
        if self._process is None:
            raise SimBoardError("the board is not running: use it as a context manager, or start() it")
        return self._process

    def _command(self, text: str) -> None:
        process = self._require()
        assert process.stdin is not None
        try:
            process.stdin.write(text.encode() + b"\n")
            process.stdin.flush()
        except BrokenPipeError:
            self._died()

    def _run(self, cycles: int, *, line: bool, deadline: float | None = None) -> str:
        self._command(f"{'line' if line else 'run'} {max(0, cycles)}")
        deadline = deadline if deadline is not None else time.monotonic() + self.wall_timeout
        while True:
            kind, payload = self._event(deadline)
            if kind == b"S":
                reason = payload.decode()
                if reason in _ENDINGS:
                    self.ended = reason
                return reason

    def _event(self, deadline: float) -> tuple[bytes, bytes]:
        while len(self._buffer) < _HEADER.size:
            self._fill(deadline)
        kind, cycle, length = _HEADER.unpack_from(self._buffer)
        while len(self._buffer) < _HEADER.size + length:
            self._fill(deadline)
        payload = bytes(self._buffer[_HEADER.size : _HEADER.size + length])
        del self._buffer[: _HEADER.size + length]
        if kind == b"U":
            self._serial(payload, cycle)
        elif kind == b"S":
            self.cycle = cycle
        elif kind == b"R":
            self.cycle = cycle
            self.resets.append((cycle / self.frequency_hz, payload.decode()))
        elif kind == b"E":
            self._eeprom_image = payload
        elif kind == b"J":
            self.cycle = cycle
            self.summary = json.loads(payload)
        elif kind == b"X":
            process = self._require()
            try:
                code = process.wait(timeout=10.0)
            except subprocess.TimeoutExpired:
                code = None
            raise SimBoardError(f"laban-board: {payload.decode(errors='replace')}", code, self.log)
        return kind, payload

    def _serial(self, payload: bytes, cycle: int) -> None:
        self._partial += payload
        while True:
            end = self._partial.find(b"\n")
            if end < 0:
                break
            text = bytes(self._partial[:end])
            del self._partial[: end + 1]
            self.lines.append(Line(text[:-1] if text.endswith(b"\r") else text, cycle / self.frequency_hz, cycle))

    def _fill(self, deadline: float) -> None:
        process = self._require()
        assert process.stdout is not None
        remaining = deadline - time.monotonic()
        ready = select.select([process.stdout], [], [], remaining)[0] if remaining > 0 else []
        if not ready:
            message = f"laban-board did not answer within the wall-clock limit ({self.wall_timeout:g} s)"
            raise SimBoardTimeoutError(message, log=self.log)
        chunk = os.read(process.stdout.fileno(), 1 << 16)
        if not chunk:
            self._died()
        self._buffer += chunk

    def _died(self) -> None:
        process = self._require()
        try:
            code = process.wait(timeout=10.0)
        except subprocess.TimeoutExpired:
            code = None
        raise SimBoardError(f"laban-board exited (code {code}): {self._last_error()}", code, self.log)

    def _read_log(self) -> str:
        assert self._stderr is not None
        self._stderr.flush()
        self._stderr.seek(0)
        text = self._stderr.read().decode(errors="replace")
        self._stderr.seek(0, os.SEEK_END)
        return text

    def _last_error(self) -> str:
        errors = [line for line in self.log.splitlines() if "error" in line]
        return errors[-1] if errors else (self.log.strip().splitlines() or ["no message"])[-1]

    def _recent(self) -> str:
        recent = [str(line) for line in self.lines[-3:]]
        return f"; the last lines: {recent}" if recent else "; no line received yet"
