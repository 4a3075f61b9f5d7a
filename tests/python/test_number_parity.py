"""LabanNumber gives the same bits on the host and on the ATmega328P (simavr): the probe
sim/avr/probes/LabanNumberParity.c reads 3000 seeded random decimal texts (1 to 12
digits, exponents -60..45, most of them calibration-sized) and writes 3000 floats with
0..9 decimals, and prints a CRC-32 of every result; both builds must print the same."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PROBE = ROOT / "sim" / "avr" / "probes" / "LabanNumberParity.c"
SOURCES = [str(PROBE), str(ROOT / "src" / "core" / "LabanNumber.c")]
FLAGS = ["-std=c99", "-Wall", "-Wextra", "-Werror", f"-I{ROOT / 'src' / 'core'}"]


def _crcs(output: str) -> dict[str, int]:
    return {name: int(value) for name, value in re.findall(r"(read|fixed) (\d+)", output)}


@pytest.mark.skipif(shutil.which("avr-gcc") is None or shutil.which("simavr") is None, reason="no AVR toolchain")
def test_number_gives_the_same_bits_on_the_host_and_the_avr(tmp_path: Path) -> None:
    host = tmp_path / "parity"
    subprocess.run(["gcc", "-O2", *FLAGS, *SOURCES, "-o", str(host)], check=True)
    expected = _crcs(subprocess.run([str(host)], capture_output=True, text=True, check=True).stdout)
    assert set(expected) == {"read", "fixed"}

    elf = tmp_path / "parity.elf"
    avr = ["avr-gcc", "-mmcu=atmega328p", "-Os", "-ffunction-sections", "-fdata-sections", "-Wl,--gc-sections"]
    subprocess.run([*avr, *FLAGS, *SOURCES, "-o", str(elf)], check=True)
    run = subprocess.run(
        ["simavr", "-m", "atmega328p", "-f", "16000000", str(elf)],
        capture_output=True,
        timeout=300,
        check=False,
    )
    assert _crcs(run.stdout.decode("latin-1") + run.stderr.decode("latin-1")) == expected
