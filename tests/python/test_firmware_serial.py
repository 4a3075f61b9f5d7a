"""The two serial ports LabanBoard takes: the examples' own USART driver
(src/LabanAvrUart.h) and Arduino's Serial for a sketch that prints on it too. The
examples run on the first in every other firmware test; here a sketch on Serial builds,
boots on the simulated board and answers a command, the examples link none of
HardwareSerial's code, and a sketch with both fails to link with the message the
header names."""

from __future__ import annotations

import shutil
import subprocess
from collections.abc import Iterator
from pathlib import Path

import pytest

from firmware_sim import FIRMWARE, HARNESS, require_built
from laban.firmware.sim import SimBoard, flash_size_for

ROOT = Path(__file__).resolve().parents[2]

ON_SERIAL = """#include <Laban.h>

LabanBoard board(Serial);

void setup() {
    board.begin();
}

void loop() {
    board.poll();
    if (millis() > 3600000UL) {
        Serial.println(F("an hour"));  // the sketch's own use of Serial
    }
}
"""

BOTH = """#include <Laban.h>
#include <LabanAvrUart.h>

LabanBoard board(LabanAvrUartPort());

void setup() {
    board.begin();
    Serial.begin(9600);
}

void loop() {
    board.poll();
}
"""


def build(directory: Path, name: str, text: str) -> subprocess.CompletedProcess[str]:
    sketch = directory / name / f"{name}.ino"
    sketch.parent.mkdir(parents=True)
    sketch.write_text(text)
    return subprocess.run(
        [str(ROOT / "tools" / "firmware.sh"), "--allow-oversize", str(sketch)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
    )


def symbols(elf: Path) -> str:
    return subprocess.run(["avr-nm", "-C", str(elf)], capture_output=True, text=True, check=True).stdout


def test_a_sketch_on_arduino_serial_builds_boots_and_answers(tmp_path: Path) -> None:
    result = build(tmp_path, "LabanOnSerial", ON_SERIAL)
    assert result.returncode == 0, result.stdout + result.stderr
    elf = ROOT / "build" / "firmware" / "LabanOnSerial" / "LabanOnSerial.ino.elf"
    assert "HardwareSerial" in symbols(elf)
    with SimBoard(elf, "gy521+gy271", harness=HARNESS, flash_size=flash_size_for(elf)) as board:
        assert board.wait_line(b"$LBCAP").text.startswith(b"$LBCAP")
        board.command("$LBMODE,quiet", b"$LBOK")
        board.stop()


def test_the_examples_link_no_hardware_serial() -> None:
    require_built()
    assert "HardwareSerial" not in symbols(FIRMWARE)
    # not even HardwareSerial.cpp's serialEventRun (main's weak reference stays undefined):
    # nothing the examples link refers to Serial
    defined = subprocess.run(
        ["avr-nm", "-C", "--defined-only", str(FIRMWARE)], capture_output=True, text=True, check=True
    ).stdout
    assert "serialEventRun" not in defined


def test_the_own_port_and_serial_in_one_sketch_fail_to_link_as_the_header_says(tmp_path: Path) -> None:
    result = build(tmp_path, "LabanBothPorts", BOTH)
    assert result.returncode != 0
    assert "multiple definition of `__vector_18'" in result.stdout + result.stderr


@pytest.fixture(autouse=True)
def _clean() -> Iterator[None]:
    """The sketches' build folders go (they are not examples)."""
    yield
    for name in ("LabanOnSerial", "LabanBothPorts"):
        shutil.rmtree(ROOT / "build" / "firmware" / name, ignore_errors=True)
