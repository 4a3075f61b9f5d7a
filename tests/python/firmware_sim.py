"""Helpers of the firmware-in-the-loop tests (test_firmware_*.py): the real firmware ELF
(`make firmware`'s main sketch, built for the Uno) in the simulated board, its lines
checked against the protocol (docs/protocol.md) as they come."""

from __future__ import annotations

import functools
import os
import signal
import subprocess
import sys
import warnings
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest

from laban.firmware import Line, SimBoard
from laban.firmware.protocol import Line as ProtocolLine
from laban.firmware.protocol import SequenceCheck, parse_line, upload_chunks
from laban.firmware.recorder import Port, open_port
from laban.firmware.sim import UNO_FLASH, flash_size_for, program_size

ROOT = Path(__file__).resolve().parents[2]
HARNESS = ROOT / "build" / "sim" / "laban-board"
FIRMWARE = ROOT / "build" / "firmware" / "LabanFirmware" / "LabanFirmware.ino.elf"


def require_built() -> None:
    for path, target in ((HARNESS, "make sim"), (FIRMWARE, "make firmware")):
        if not path.is_file():
            pytest.fail(f"{path} is missing: run {target} (make test builds both)")


@functools.cache
def flash_size() -> int | None:
    """None (the ATmega328P's 32 KB) when the firmware fits the Uno; otherwise the
    simulated part gets 128 KB of program memory so that the firmware's behaviour is
    still tested, and every run says that this build cannot run on an Uno."""
    chosen = flash_size_for(FIRMWARE)
    if chosen is None:
        return None
    size = program_size(FIRMWARE)[0]
    OVERSIZE_NOTES.append(
        f"{FIRMWARE.name} is {size} B, over the Uno's {UNO_FLASH} B: the firmware tests ran it on a simulated "
        "ATmega328P given 128 KB of flash (2 KB of SRAM as on the Uno); make firmware reports the overshoot"
    )
    return chosen


#: What the run must tell at its end (conftest.py prints it in the summary).
OVERSIZE_NOTES: list[str] = []


@contextmanager
def oversize_allowed() -> Iterator[None]:
    """Runs the firmware build even when it is over the Uno's flash: the host tools'
    warning about it (bridge.flash_size_warned) is silenced here, and the run's summary
    says it once instead (flash_size)."""
    flash_size()
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*over the Uno's.*")
        yield


@contextmanager
def sim_port(**options: Any) -> Iterator[Port]:
    """open_port("sim", **options) on the firmware build under test (oversize_allowed)."""
    with oversize_allowed(), open_port("sim", firmware=FIRMWARE, **options) as port:
        yield port


@contextmanager
def laban_process(
    arguments: list[str], folder: Path, env: dict[str, str] | None = None
) -> Iterator[subprocess.Popen[bytes]]:
    """`laban ARGUMENTS` in a process of its own session, its stderr in
    folder/stderr.txt; killed (SIGKILL, with its children) if still running at the end."""
    command = [sys.executable, "-c", "from laban.cli import main; main()", *arguments]
    with (folder / "stderr.txt").open("wb") as errors:
        process = subprocess.Popen(
            command, cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=errors, start_new_session=True
        )
        try:
            yield process
        finally:
            kill(process)


def kill(process: subprocess.Popen[bytes]) -> None:
    """SIGKILL to a process started by laban_process and its children, as a crash would."""
    if process.poll() is None:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()


def board(setup: str = "gy521+gy271", **options: object) -> SimBoard:
    """The firmware on the simulated board (a context manager)."""
    options.setdefault("flash_size", flash_size())
    return SimBoard(FIRMWARE, setup, harness=HARNESS, **options)  # type: ignore[arg-type]


def checked(lines: Iterable[Line]) -> list[ProtocolLine]:
    """Every line parsed (a bad checksum or a cut line fails the test) and its sequence
    number one more than the line before (a HELLO at 0 starts again). A line that a
    reset cut short is glued to the banner after it: the banner is taken from its `$`
    on, as a receiver does (a field holds no `$`)."""
    texts = [line.text.decode("latin-1") for line in lines]
    parsed = [parse_line(text[text.rfind("$LBHELLO,") :] if is_hello(text.encode()) else text) for text in texts]
    sequence = SequenceCheck()
    for line in parsed:
        assert line.sequence is not None, f"an unframed line in a Laban mode: {line.text!r}"
        sequence.feed(line)
    assert sequence.lost == 0, f"sequence gaps {sequence.gaps}"
    return parsed


def of_kind(lines: Iterable[ProtocolLine], kind: str) -> list[ProtocolLine]:
    return [line for line in lines if line.kind == kind]


def upload(b: SimBoard, text: str, timeout: float = 2.0) -> Line:
    """Sends a `$LBCAL` line in the pieces the board acknowledges, each after the ACK of
    the one before; returns the answer that ends it (OK or ERR, or the HELLO of a reset
    meanwhile)."""
    chunks = upload_chunks(text)
    for index, chunk in enumerate(chunks):
        b.send(chunk)
        last = index == len(chunks) - 1
        got = b.wait_line(_final if last else _ack_or_final, timeout)
        if not got.text.startswith(b"$LBACK"):
            if not last and got.text.startswith(b"$LBERR"):
                b.send("\n")  # refused midway: the board swallows the rest up to a line end
            return got
    raise AssertionError("unreachable")


def _final(line: bytes) -> bool:
    return line.startswith((b"$LBOK", b"$LBERR")) or is_hello(line)


def is_hello(line: bytes) -> bool:
    """A banner, also one glued to the line a reset cut short."""
    return b"$LBHELLO," in line


def _ack_or_final(line: bytes) -> bool:
    return line.startswith(b"$LBACK") or _final(line)
