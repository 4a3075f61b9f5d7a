"""`laban flash` (laban.firmware.flash): the exact avrdude command of --dry-run, the
refusal of a build over the Uno's flash, and the real avrdude against the simulated
board's port, where the firmware is running and no bootloader answers (the simulated
ATmega328P has none): avrdude reads the sketch's own output, and the flasher says that
the board answers as the Laban firmware while its bootloader does not."""

from __future__ import annotations

import os
import subprocess
import tty
from collections.abc import Iterator
from pathlib import Path

import pytest
from click.testing import CliRunner

from firmware_sim import FIRMWARE, ROOT, board, require_built
from laban import twin
from laban.cli import main
from laban.firmware.bridge import SimBridge
from laban.firmware.flash import FlashError, flash, hex_size, plan_flash, read_back
from laban.firmware.sim import UNO_FLASH, program_size


def _avr_program(folder: Path, flash_bytes: int) -> Path:
    """An ATmega328P program whose flash holds a table of `flash_bytes` bytes, and its .hex."""
    source = folder / "image.c"
    source.write_text(
        "#include <avr/pgmspace.h>\n"
        f"const unsigned char table[{flash_bytes}] PROGMEM = {{1}};\n"
        "int main(void) { return pgm_read_byte(&table[1]); }\n"
    )
    elf = folder / "image.elf"
    subprocess.run(
        ["avr-gcc", "-mmcu=atmega328p", "-Os", "-Wl,--defsym=__TEXT_REGION_LENGTH__=128K", "-o", str(elf), str(source)],
        check=True,
    )
    subprocess.run(["avr-objcopy", "-O", "ihex", "-R", ".eeprom", str(elf), str(elf.with_suffix(".hex"))], check=True)
    return elf


@pytest.fixture(scope="module")
def small(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return _avr_program(tmp_path_factory.mktemp("small"), 1000)


@pytest.fixture(scope="module")
def oversize(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return _avr_program(tmp_path_factory.mktemp("big"), UNO_FLASH + 500)


def test_dry_run_prints_the_exact_avrdude_commands(small: Path) -> None:
    image = small.with_suffix(".hex")
    result = CliRunner().invoke(main, ["flash", "--port", "/dev/ttyACM0", "--dry-run", "--firmware", str(small)])
    assert result.exit_code == 0, result.output
    assert result.output.splitlines() == [
        f"avrdude -c arduino -p atmega328p -P /dev/ttyACM0 -b {baud} -U flash:w:{image}:i" for baud in (115200, 57600)
    ]
    result = CliRunner().invoke(
        main, ["flash", "--port", "COM3", "--dry-run", "--baud", "57600", "--firmware", str(image)]
    )
    assert result.output == f"avrdude -c arduino -p atmega328p -P COM3 -b 57600 -U flash:w:{image}:i\n"


def test_a_build_over_the_unos_flash_is_refused_in_one_line(oversize: Path) -> None:
    size = program_size(oversize)[0]
    assert size > UNO_FLASH
    result = CliRunner().invoke(main, ["flash", "--port", "/dev/ttyACM0", "--firmware", str(oversize)])
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert f"image.elf is {size} B, over the Uno's {UNO_FLASH} B of flash" in result.output
    assert hex_size(oversize.with_suffix(".hex")) == size  # the .hex holds what the ELF's flash does
    result = CliRunner().invoke(
        main, ["flash", "--port", "/dev/ttyACM0", "--firmware", str(oversize.with_suffix(".hex"))]
    )
    assert result.exit_code == 1 and f"holds {size} B, over the Uno's" in result.output
    # --dry-run still prints the command, with a warning.
    result = CliRunner().invoke(main, ["flash", "--port", "/dev/ttyACM0", "--dry-run", "--firmware", str(oversize)])
    assert result.exit_code == 0 and "-U flash:w:" in result.output and "over the Uno's" in result.output


def test_an_image_that_is_not_one_is_refused(tmp_path: Path) -> None:
    bad = tmp_path / "notes.hex"
    bad.write_text("hello\n")
    with pytest.raises(FlashError, match=r"notes\.hex:1: not an Intel HEX record"):
        plan_flash("/dev/ttyACM0", bad)
    with pytest.raises(FlashError, match=r"give the firmware as an \.elf"):
        plan_flash("/dev/ttyACM0", tmp_path / "x.bin")


@pytest.fixture
def board_port() -> Iterator[SimBridge]:
    """The real firmware in the simulated board, reset whenever a program opens its port (DTR)."""
    require_built()
    sim = twin.simulate("static", 40.0, rate=50.0, seed=1)
    simulated = board(simulation=sim, at_end="hold")
    with SimBridge(simulated, reset_on_open=True) as bridge:
        bridge.start()
        yield bridge


def test_the_banner_is_read_back_after_the_reset_an_open_makes(board_port: SimBridge) -> None:
    banner = read_back(board_port.path)
    assert board_port.opens >= 1 and banner.reset_cause == "external"
    assert banner.firmware == banner.capability.firmware and banner.chips() == "MPU6050@68, HMC5883L@1E"
    assert banner.describe() == f"Laban firmware {banner.firmware} (reset: external), MPU6050@68, HMC5883L@1E"


def test_avrdude_reading_the_firmware_instead_of_a_bootloader_is_named(board_port: SimBridge, small: Path) -> None:
    plan = plan_flash(board_port.path, small, attempts=2)
    with pytest.raises(FlashError) as caught:
        flash(plan)
    message = str(caught.value)
    assert message.startswith(f"the board on {board_port.path} answers as Laban firmware ")
    assert "MPU6050@68, HMC5883L@1E; its bootloader did not (at 115200 and 57600 baud" in message
    assert "avrdude read the sketch's own output, '$' (0x24) as a Laban line starts" in message
    assert "not in sync: resp=0x24" in message  # avrdude's own words
    assert board_port.opens >= 3, "avrdude's two opens and the banner check's each reset the board"


def test_a_port_where_nothing_answers(small: Path) -> None:
    master, slave = os.openpty()
    try:
        tty.setraw(slave)
        name = os.ttyname(slave)
        plan = plan_flash(name, small, baud=115200, attempts=1)
        with pytest.raises(FlashError, match=f"no bootloader answered on {name} at 115200 baud"):
            flash(plan, banner_timeout=0.5)
    finally:
        os.close(master)
        os.close(slave)


def test_avrdude_missing_is_one_clear_line(small: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    plan = plan_flash("/dev/ttyACM0", small)
    monkeypatch.setenv("PATH", "")
    with pytest.raises(FlashError, match="avrdude is not installed: apt-get install avrdude"):
        flash(plan)
    with pytest.raises(FlashError, match="avr-size is not installed"):
        plan_flash("/dev/ttyACM0", small)


def test_flash_builds_the_main_sketch(monkeypatch: pytest.MonkeyPatch) -> None:
    """Without --firmware it builds LabanFirmware (tools/firmware.sh, as make firmware)
    at the repository's root; over the Uno's flash it refuses, and --dry-run warns."""
    require_built()
    monkeypatch.chdir(ROOT)
    hex_file = ROOT / "build" / "firmware" / "LabanFirmware" / "LabanFirmware.ino.hex"
    result = CliRunner().invoke(main, ["flash", "--port", "/dev/ttyACM0", "--dry-run"])
    assert result.exit_code == 0, result.output
    assert result.stdout.splitlines() == [
        f"avrdude -c arduino -p atmega328p -P /dev/ttyACM0 -b {baud} -U flash:w:{hex_file}:i"
        for baud in (115200, 57600)
    ]
    size = program_size(FIRMWARE)[0]
    result = CliRunner().invoke(main, ["flash", "--port", "/dev/laban-no-such-port"])
    assert result.exit_code == 1 and "Traceback" not in result.output
    if size > UNO_FLASH:
        assert f"LabanFirmware.ino.elf is {size} B, over the Uno's {UNO_FLASH} B of flash" in result.output
    else:
        assert "no serial port /dev/laban-no-such-port: is the board plugged in?" in result.output
    monkeypatch.chdir(ROOT / "docs")
    result = CliRunner().invoke(main, ["flash", "--port", "/dev/ttyACM0", "--dry-run"])
    assert (
        result.exit_code == 1 and "run it at the repository's root, or give the image with --firmware" in result.output
    )
