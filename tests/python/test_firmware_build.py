"""The example sketches build as the Arduino IDE builds a library's examples (the
library found by its #include, compiled from src/, the IDE's options only), with
Debian's toolchain (arduino-builder, gcc-avr, arduino-core-avr): tools/firmware.sh --ide.
Their sizes are measured by make bench (docs/benchmarks.md), not asserted here, except
what the Uno cannot hold at all: the main sketch as make firmware builds it, and the raw
logger as the IDE builds it, must fit; the main sketch as the IDE builds it must leave
512 B of the Uno's flash free, and as make firmware builds it stay within the ceiling its
size work has reached (FLASH_CEILING, which only comes down)."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

from firmware_sim import FIRMWARE, require_built
from laban.firmware.sim import UNO_FLASH, flash_size_for, program_size

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = sorted(path.name for path in (ROOT / "examples").iterdir() if (path / f"{path.name}.ino").is_file())
#: The ATmega328P's SRAM (the Uno's flash: laban.firmware.sim.UNO_FLASH).
UNO_SRAM = 2048
#: The main sketch's flash as make firmware builds it: the ceiling it has reached, so that
#: it can only shrink (the budget, 75 % of 32 KB, is 24,576 B; docs/firmware.md).
FLASH_CEILING = 28_200
#: The main sketch's flash as the IDE builds it: within the Uno with 512 B to spare for a
#: user's additions.
IDE_FLASH_CEILING = UNO_FLASH - 512


@pytest.fixture(scope="module")
def ide_build() -> str:
    result = subprocess.run(
        [str(ROOT / "tools" / "firmware.sh"), "--ide", "--allow-oversize", *EXAMPLES],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    return result.stdout + result.stderr


def test_the_examples_are_the_four_sketches() -> None:
    assert EXAMPLES == ["CalibrationHelper", "LabanFirmware", "Plotter", "RawLogger"]


def test_every_example_builds_as_the_ide_builds_it_without_a_warning(ide_build: str) -> None:
    assert "warnings in Laban's sources" not in ide_build, ide_build
    for sketch in EXAMPLES:
        elf = ROOT / "build" / "firmware-ide" / sketch / f"{sketch}.ino.elf"
        assert elf.is_file(), f"{sketch}: no ELF\n{ide_build}"
        log = (elf.parent / "build.log").read_text()
        assert "-mcall-prologues" not in log, "the IDE's options only"


def test_the_sizes_are_reported_and_the_raw_logger_fits_the_uno(ide_build: str) -> None:
    sizes = {
        Path(elf).stem.removesuffix(".ino"): (int(flash), int(ram))
        for elf, flash, ram in re.findall(r"(\S+\.elf)\n\s+flash\s+(\d+) B.*\n\s+SRAM\s+(\d+) B", ide_build)
    }
    assert set(sizes) == set(EXAMPLES), ide_build
    flash, ram = sizes["RawLogger"]
    assert flash <= UNO_FLASH and ram <= UNO_SRAM, sizes


def test_the_main_sketch_as_the_ide_builds_it_leaves_room_on_the_uno(ide_build: str) -> None:
    flash, ram = re.findall(r"LabanFirmware\.ino\.elf\n\s+flash\s+(\d+) B.*\n\s+SRAM\s+(\d+) B", ide_build)[0]
    assert int(flash) <= IDE_FLASH_CEILING, (
        f"LabanFirmware as the IDE builds it: {flash} B of flash, more than the Uno's {UNO_FLASH} B less 512"
    )
    assert int(ram) <= UNO_SRAM, ram


def test_the_main_sketch_as_make_firmware_builds_it_fits_the_uno() -> None:
    """The tests' ELF (tools/firmware.sh, Laban's build): its .text + .data within the
    Uno's 32,256 B, so the firmware tests run it with the ATmega328P's own 32 KB."""
    require_built()
    flash, ram = program_size(FIRMWARE)
    assert flash <= UNO_FLASH, f"{FIRMWARE.name}: {flash} B of flash, the Uno holds {UNO_FLASH}"
    assert flash <= FLASH_CEILING, f"{FIRMWARE.name}: {flash} B of flash, above the ceiling reached, {FLASH_CEILING:,}"
    assert ram <= UNO_SRAM, f"{FIRMWARE.name}: {ram} B of static SRAM"
    assert flash_size_for(FIRMWARE) is None
