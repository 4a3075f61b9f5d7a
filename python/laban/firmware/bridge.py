"""The simulated board behind a pseudo-terminal: the real firmware in laban-board
(SimBoard), its serial port on the slave side of a pty, so that a program opens it with
pyserial exactly as it opens a board's USB serial port (`laban record --port sim`).

A thread pumps the bytes: what the program writes to the slave goes to the board's
serial input, the board's lines come out of the slave. Simulated time runs as fast as
the program reads (a full pty buffer holds the simulation back), or with the wall
clock (realtime=True). Opening a real Uno's port resets it (DTR): the bridge's board
is powered on by start(), which the opener calls once the port is open, so that the
banner comes after the open as it does on the hardware.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import select
import struct
import subprocess
import tempfile
import termios
import threading
import time
import tty
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from ..twin.board import Simulation
from .protocol import RawSample
from .sim import LARGE_FLASH, UNO_FLASH, SimBoard, SimBoardEndedError, SimBoardError, flash_size_for, program_size

__all__ = ["SimBridge", "SimTruth", "find_firmware", "flash_size_warned"]

#: Wall seconds after the last write before the bytes count as landed: a pty hands the
#: bytes written to its master to the slave a moment later.
UNPLUG_SETTLE_S = 0.05
#: Wall seconds from a reset made by an open (DTR) to the sketch's start: the time an
#: Uno's bootloader listens first, shortened (optiboot waits about 1 s), so that the
#: banner comes after the program has opened the port and emptied its input.
BOOTLOADER_S = 0.25


def find_firmware() -> Path:
    """The main sketch's ELF: $LABAN_FIRMWARE, else make firmware's under the working directory."""
    candidates = []
    if os.environ.get("LABAN_FIRMWARE"):
        candidates.append(Path(os.environ["LABAN_FIRMWARE"]))
    candidates.append(Path.cwd() / "build" / "firmware" / "LabanFirmware" / "LabanFirmware.ino.elf")
    for candidate in candidates:
        if candidate.is_file():
            return candidate
    raise FileNotFoundError(
        "the firmware ELF was not found: build it (make firmware) and run from the repository, "
        "or set LABAN_FIRMWARE to its path"
    )


def flash_size_warned(elf: Path) -> int | None:
    """sim.flash_size_for, with a warning when the build does not fit the Uno (a
    recording from it comes from a board that cannot exist), and room for any build
    where avr-size is missing."""
    try:
        chosen = flash_size_for(elf)
    except (OSError, subprocess.CalledProcessError, ValueError, IndexError):
        return LARGE_FLASH  # not measurable here: room for any build
    if chosen is not None:
        warnings.warn(
            f"{elf.name} is {program_size(elf)[0]} B, over the Uno's {UNO_FLASH} B: simulated with 128 KB of flash "
            "(it does not run on an Uno)",
            UserWarning,
            stacklevel=2,
        )
    return chosen


class SimTruth:
    """The twin's true orientation for RAW samples: the first sample's counts are found
    among the twin's MPU6050 bursts (one per sample: the twin made at the fusion rate),
    which ties the board's sample index to the twin's rows."""

    def __init__(self, simulation: Simulation) -> None:
        self.bursts = np.frombuffer(simulation.imu.bursts.tobytes(), dtype=">i2").reshape(-1, 7).astype(np.int64)
        truth = simulation.log.truth
        if truth is None:
            raise ValueError("the simulation has no truth")
        self.truth = truth
        #: The declination at the twin's place and date, degrees east (its truth is true north).
        self.declination_deg = float(str(simulation.log.meta.get("declination_deg", 0.0)))
        self.offset: int | None = None

    def restart(self) -> None:
        """The board reset: its sample index starts again, to be tied anew."""
        self.offset = None

    def __call__(self, samples: list[RawSample]) -> NDArray[np.float64]:
        out = np.full((len(samples), 4), np.nan)
        for row, sample in enumerate(samples):
            if self.offset is None:
                counts = [*sample.accel, sample.temperature, *sample.gyro]
                match = np.flatnonzero((self.bursts == counts).all(axis=1))
                if len(match) != 1:
                    continue
                self.offset = int(match[0]) - sample.sample
            index = sample.sample + self.offset
            if 0 <= index < len(self.truth):
                out[row] = self.truth[index]
        return out


class SimBridge:
    """SimBoard on a pty: `path` is a symlink to the slave, for serial.Serial(path), that
    stays the same when the board is unplugged and plugged in again (as a udev
    /dev/serial/by-id/ name does).

    Args:
        board: the SimBoard (not started: start() starts it).
        step: simulated seconds run between looks at the program's input.
        mangle: a test hook: each line (with its "\\r\\n") goes through it on its way out.
        reset_on_open: reset the board each time a program opens the port, as DTR
            resets an Uno (the bridge sees the program set the port's speed); else the
            board runs from start() on.
    """

    def __init__(
        self,
        board: SimBoard,
        *,
        step: float = 0.02,
        mangle: Callable[[bytes], bytes] | None = None,
        reset_on_open: bool = False,
    ) -> None:
        self.board = board
        self.step = step
        self.mangle = mangle
        self.reset_on_open = reset_on_open
        #: Resets made because a program opened the port.
        self.opens = 0
        self._folder = tempfile.mkdtemp(prefix="laban-sim-")
        self.path = os.path.join(self._folder, "port")
        self._master, self._slave = -1, -1
        self._plug()
        self._stop = threading.Event()
        self._reset = threading.Event()
        self._unplug = threading.Event()
        self._hold = threading.Event()
        self._replug = threading.Event()
        #: Set by the pump once the cable is out (the pty closed and gone).
        self.unplugged = threading.Event()
        #: How many times the cable was pulled.
        self.pulls = 0
        #: Set by the pump once hold() has stopped the board: no line is sent after it.
        self.held = threading.Event()
        self._waiting_open = False
        self._boot: tuple[Literal["external", "power"], float] | None = None
        self._last_write = 0.0
        self._thread: threading.Thread | None = None
        #: Why the pump ended (an exception's text), or None.
        self.error: str | None = None

    def _plug(self) -> None:
        self._master, self._slave = os.openpty()
        tty.setraw(self._slave)  # no echo, no line editing before the program opens it
        # A speed no program asks for: when it changes, a program has opened the port.
        attributes = termios.tcgetattr(self._slave)
        attributes[4] = attributes[5] = termios.B50
        termios.tcsetattr(self._slave, termios.TCSANOW, attributes)
        os.set_blocking(self._master, False)
        with contextlib.suppress(FileNotFoundError):
            os.unlink(self.path)
        os.symlink(os.ttyname(self._slave), self.path)

    def _pull(self) -> None:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(self.path)
        for fd in (self._master, self._slave):
            with contextlib.suppress(OSError):
                os.close(fd)
        self._master, self._slave = -1, -1

    def unplug(self) -> None:
        """Pulls the cable (at the pump's next step, once the program has read all that
        was sent: no line is in flight): the pty closes and its path goes away, the
        program's reads fail, and the board is off (its simulated time stands still)."""
        self._unplug.set()

    def replug(self) -> None:
        """Plugs it in again: a new pty under the same path; the board is powered on
        when a program opens it (pyserial's open empties the input, and opening an
        Uno's port resets it: the banner comes after the open)."""
        self._replug.set()

    def _opened(self) -> bool:
        """A program has opened the slave since the last look: it set the port's speed
        (see _plug; the speed is set back, a pty has no baud rate of its own)."""
        attributes = termios.tcgetattr(self._slave)
        if attributes[4] == termios.B50:
            return False
        attributes[4] = attributes[5] = termios.B50
        termios.tcsetattr(self._slave, termios.TCSANOW, attributes)
        return True

    def hold(self, on: bool = True) -> None:
        """Stops the board's clock (no more lines; the program's input still goes in), or
        lets it run again; `held` is set once the pump has stopped it."""
        if on:
            self._hold.set()
        else:
            self._hold.clear()
            self.held.clear()

    def drained(self) -> bool:
        """Every byte written has reached the program (the pty hands the bytes written
        to its master on a moment later: they must have landed, and been read)."""
        return time.monotonic() - self._last_write > UNPLUG_SETTLE_S and self.unread() == 0

    def unread(self) -> int:
        """Bytes sent that the program has not read yet."""
        if self._slave < 0:
            return 0
        return int(struct.unpack("i", fcntl.ioctl(self._slave, termios.FIONREAD, b"\0\0\0\0"))[0])

    def start(self) -> None:
        """Powers the board on and starts pumping."""
        self.board.start()
        self._thread = threading.Thread(target=self._pump, name="laban-sim-bridge", daemon=True)
        self._thread.start()

    def reset(self) -> None:
        """Presses the board's reset button (in the pump's thread, at its next step)."""
        self._reset.set()

    def close(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=10.0)
        if self.board.ended is None and self.error is None:  # unplugged: its EEPROM file is written
            with contextlib.suppress(SimBoardError, OSError):
                self.board.stop()
        self.board.close()
        self._pull()
        with contextlib.suppress(OSError):
            os.rmdir(self._folder)

    def __enter__(self) -> SimBridge:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _pump(self) -> None:
        try:
            while not self._stop.is_set():
                if self._unplug.is_set():
                    # The program reads what was sent first.
                    if not self.drained() and not self._replug.is_set():
                        time.sleep(0.005)
                        continue
                    self._unplug.clear()
                    self._pull()
                    self.pulls += 1
                    self.unplugged.set()
                if self._master < 0:
                    if not self._replug.wait(0.01):
                        continue
                    self._replug.clear()
                    self._plug()
                    self._waiting_open = True
                if self._waiting_open:
                    if not self._opened():
                        time.sleep(0.01)
                        continue
                    self._waiting_open = False
                    self.unplugged.clear()
                    self._boot = ("power", time.monotonic() + BOOTLOADER_S)
                if self._reset.is_set():
                    self._reset.clear()
                    self.board.reset()
                if self.reset_on_open and self._opened():
                    self.opens += 1
                    self._boot = ("external", time.monotonic() + BOOTLOADER_S)
                if self._boot is not None:  # in the bootloader: the sketch starts a moment later
                    if time.monotonic() < self._boot[1]:
                        time.sleep(0.005)
                        continue
                    self.board.reset(self._boot[0])
                    self._boot = None
                readable, _, _ = select.select([self._master], [], [], 0)
                if readable:
                    try:
                        data = os.read(self._master, 4096)
                    except BlockingIOError:
                        data = b""
                    if data:
                        self.board.send(data)
                if self._hold.is_set():
                    self.held.set()
                    time.sleep(0.005)
                    continue
                for line in self.board.run(self.step):
                    out = line.text + b"\r\n"
                    self._write(self.mangle(out) if self.mangle is not None else out)
                if self.board.ended is not None:
                    return
        except SimBoardEndedError:
            return
        except Exception as error:  # the program sees the port go quiet; the reason is kept
            self.error = f"{type(error).__name__}: {error}"

    def _write(self, data: bytes) -> None:
        self._last_write = time.monotonic()
        view = memoryview(data)
        while view and not self._stop.is_set():
            _, writable, _ = select.select([], [self._master], [], 0.1)
            if writable:
                with contextlib.suppress(BlockingIOError):
                    view = view[os.write(self._master, view) :]
