"""The real firmware's calibration upload and EEPROM (docs/protocol.md, docs/calibration.md):
a `$LBCAL` line from laban.calibration, sent in acknowledged pieces, is answered with the
fingerprint of what the board holds (the host's Calibration.fingerprint, and once an
independent CRC of the floats the parser reads); it survives a reset; a write cut at any byte leaves the old or the new
calibration, never a mix; a damaged EEPROM gives a warning and the defaults."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from calibration_lines import random_calibration, reference_fingerprint
from firmware_sim import board, checked, is_hello, of_kind, upload
from laban import _core
from laban.calibration import Calibration
from laban.firmware import SimBoard
from laban.twin import Simulation, simulate

SLOT_SIZE = 159  # _core.CALSTORE_SLOT_SIZE: marker, format, sequence, flags, 38 floats, CRC


pytestmark = pytest.mark.usefixtures("firmware_built")


@pytest.fixture(scope="module")
def twin() -> Simulation:
    return simulate("static", 40.0, rate=200.0, seed=4)


def stored(b: SimBoard) -> tuple[str, int]:
    """What $LBCONF says is in use: the CAP's `cal` and the CAL line's fingerprint."""
    b.send_line("$LBCONF")
    capability = b.wait_line(b"$LBCAP", timeout=0.5)
    calibration = b.wait_line(b"$LBCAL,", timeout=0.5)
    b.wait_line(b"$LBOK", timeout=0.5)
    cal = re.search(rb",cal=(\w+),", capability.text)
    crc = re.search(rb",crc=([0-9A-F]{4})\*", calibration.text)
    assert cal and crc, (capability, calibration)
    return cal.group(1).decode(), int(crc.group(1), 16)


def test_an_upload_is_answered_with_its_fingerprint_and_kept_over_a_reset(twin: Simulation, tmp_path: Path) -> None:
    rng = np.random.default_rng(21)
    calibration = random_calibration(rng)
    line = calibration.upload_line()
    expected = calibration.fingerprint()
    assert expected == reference_fingerprint(line)
    eeprom = tmp_path / "board.eeprom"
    with board(simulation=twin, eeprom=eeprom) as b:
        b.wait_line(b"$LBCAP")
        default_cal, default_crc = stored(b)
        assert default_cal == "defaults"
        answer = upload(b, line)
        assert answer.text.startswith(b"$LBOK"), answer
        fields = answer.text.split(b"*")[0].split(b",")
        assert fields[2:] == [b"cal", str(calibration.flags()).encode(), f"crc={expected:04X}".encode()], answer
        assert stored(b) == ("eeprom", expected)
        assert expected != default_crc
        b.reset()
        hello = b.wait_line(is_hello)
        assert b"$LBHELLO,0,Laban," in hello.text and b",external*" in hello.text
        b.wait_line(b"$LBINFO,", timeout=0.2)
        b.wait_line(b"$LBCAP")
        assert stored(b) == ("eeprom", expected)
        b.stop()
    lines = checked(b.lines)
    assert [line.fields[0] for line in of_kind(lines, "INFO")] == ["eeprom"]
    assert len(of_kind(lines, "ACK")) >= len(line) // 32 - 1
    # and after a power cycle of the whole board (a new harness, the EEPROM file)
    with board(simulation=twin, eeprom=eeprom) as b:
        b.wait_line(b"$LBCAP")
        assert stored(b) == ("eeprom", expected)
        b.stop()


def test_a_write_cut_at_any_byte_leaves_the_old_or_the_new_calibration(twin: Simulation) -> None:
    """A reset just after the k-th EEPROM byte of a save (the board writes only the bytes
    that change: their number is computed here from the EEPROM's image and the C store),
    at the first, second, middle, next to last and last byte, for saves into either
    slot: at boot the board uses the calibration it had or the new one, whole (its
    fingerprint is one of the two), the old one before the last byte, the new one after."""
    rng = np.random.default_rng(5)
    calibration = random_calibration(rng)
    with board(simulation=twin) as b:
        b.wait_line(b"$LBCAP")
        assert upload(b, calibration.upload_line()).text.startswith(b"$LBOK")
        old = calibration.fingerprint()
        for where in ("first", "second", "middle", "next to last", "last") * 2:
            calibration = random_calibration(rng)  # a new one each time: every byte changes
            line = calibration.upload_line()
            new = calibration.fingerprint()
            image = b.eeprom()
            writes = sum(x != y for x, y in zip(image, _core.eeprom_save_line(image, 0, line), strict=True))
            assert writes > 100
            cut = {"first": 1, "second": 2, "middle": writes // 2, "next to last": writes - 1, "last": writes}[where]
            b.reset_after_eeprom_writes(cut)
            # the ACKs and the parse come before the first write, then the reset
            assert is_hello(upload(b, line).text), (where, cut, writes)
            b.wait_line(b"$LBCAP")
            cal, crc = stored(b)
            assert cal == "eeprom" and crc in (old, new), (where, cal, crc)
            assert crc == (new if where == "last" else old), (where, cut, writes)
            old = crc
        b.stop()
    checked(b.lines)


def test_a_damaged_eeprom_gives_a_warning_and_the_defaults(twin: Simulation, tmp_path: Path) -> None:
    eeprom = tmp_path / "board.eeprom"
    line = random_calibration(np.random.default_rng(8)).upload_line()
    with board(simulation=twin, eeprom=eeprom) as b:
        b.wait_line(b"$LBCAP")
        assert upload(b, line).text.startswith(b"$LBOK")
        b.stop()
    image = bytearray(eeprom.read_bytes())
    assert image[0] == 0x4C, "the record's marker at the first slot"
    image[40] ^= 0x10  # one bit of a float
    eeprom.write_bytes(bytes(image))
    with board(simulation=twin, eeprom=eeprom) as b:
        b.wait_line(b"$LBCAP")
        assert stored(b) == ("defaults", Calibration().fingerprint())
        b.stop()
    warnings = of_kind(checked(b.lines), "WARN")
    assert len(warnings) == 1 and warnings[0].fields[0] == "eeprom", warnings
    assert "damaged" in warnings[0].fields[1] and "upload it again" in warnings[0].fields[1]
