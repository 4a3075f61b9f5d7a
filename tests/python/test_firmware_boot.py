"""The real firmware at boot, for every sensor set-up of the simulated board: the banner,
the capability line naming the chips and their addresses, and one WARN or ERR line
naming the part, its address and the fix when something is missing or wrong
(docs/protocol.md). Every line's checksum and sequence number are checked."""

from __future__ import annotations

import pytest

from firmware_sim import board, checked, of_kind
from laban import __version__
from laban.firmware import SETUPS
from laban.twin import Simulation, simulate

#: setup: (CAP's mag, the WARN or ERR line's kind and code, words its message must hold)
EXPECTED: dict[str, tuple[str, tuple[str, str] | None, tuple[str, ...]]] = {
    "gy521+gy271": ("HMC5883L@1E", None, ()),
    "gy87": ("HMC5883L@1E-bypass", None, ()),
    "qmc": ("QMC5883L@0D", None, ()),
    "nomag": ("none", ("WARN", "nomag"), ("0x1E", "0x0D", "GY-87", "roll and pitch only", "SDA SCL and VCC")),
    "nompu": ("none", ("ERR", "nompu"), ("MPU6050", "0x68", "SDA=A4 SCL=A5", "AD0 low", "trying again every 2 s")),
    "stuck": ("none", ("ERR", "bus"), ("stuck (timeout)", "SDA or SCL held low", "pull-ups", "power-cycle")),
    "da5883": ("HMC5883L-nordy@1E", ("WARN", "mag"), ("look-alike", "0x1E", "data-ready", "75 Hz timer")),
    "qmc5883p": ("none", ("WARN", "mag"), ("QMC5883P", "0x2C", "roll and pitch only")),
}
#: Without an MPU6050 the board tries again every 2 s: long enough for a second try.
RETRY_S = 2.3


pytestmark = pytest.mark.usefixtures("firmware_built")


@pytest.fixture(scope="module")
def twin() -> Simulation:
    return simulate("static", 3.0, rate=200.0, seed=3)


def test_every_setup_is_expected() -> None:
    assert set(EXPECTED) == set(SETUPS)


@pytest.mark.parametrize("setup", SETUPS)
def test_boot_names_the_parts_and_what_is_wrong(setup: str, twin: Simulation) -> None:
    mag, problem, words = EXPECTED[setup]
    has_mpu = setup not in ("nompu", "stuck")
    with board(setup, simulation=twin) as b:
        b.run(RETRY_S if not has_mpu else 0.6)
        b.command("$LBCONF", b"$LBOK", timeout=0.5)
        b.stop()
    received = b.lines
    lines = checked(received)

    hello = lines[0]
    assert (hello.kind, hello.sequence, hello.fields) == ("HELLO", 0, ("Laban", __version__, "power"))
    assert of_kind(lines, "HELLO") == [hello]
    capability = of_kind(lines, "CAP")
    assert len(capability) == 2, "one CAP line at boot and one for $LBCONF"
    keys = capability[0].keys()
    assert keys["fw"] == __version__ and keys["mag"] == mag, keys
    if has_mpu:
        assert keys["imu"] == "MPU6050@68" and keys["rate"] == "200.0" and keys["out"] == "100.0", keys
    else:
        assert keys["imu"] == "none", keys
    assert keys["magrate"] == {"HMC5883L": "75", "QMC5883L": "100", "none": "0"}[mag.split("@")[0].split("-")[0]]
    assert keys["cal"] == "defaults" and keys["acc"] == "8g" and keys["gyr"] == "500dps", keys

    warnings = [line for line in lines if line.kind in ("WARN", "ERR") and line.fields[0] != "eeprom"]
    if problem is None:
        assert warnings == []
    else:
        kind, code = problem
        first = warnings[0]
        assert (first.kind, first.fields[0]) == (kind, code), first.text
        assert len(first.fields) == 2, f"the message holds no comma: {first.text}"
        for word in words:
            assert word in first.fields[1], (word, first.text)
        # Said once per attempt: once at boot with a magnetometer problem, again at each
        # retry without an MPU6050.
        assert [(w.kind, w.fields[0]) for w in warnings] == [problem] * (1 if has_mpu else 2)
        if not has_mpu:
            retry = [line for line in received if line.text.startswith(f"$LB{kind},".encode())]
            assert 1.9 < retry[1].t - retry[0].t < 2.2

    attitude = of_kind(lines, "ATT")
    if has_mpu:
        assert len(attitude) > 30
        headings = {line.fields[3] != "" for line in attitude}
        assert headings == {mag != "none"}, "a heading exactly when there is a magnetometer"
    else:
        assert attitude == [], "no attitude without an MPU6050"


def test_a_stuck_bus_times_out_and_the_board_keeps_answering(twin: Simulation) -> None:
    """SDA held low: Wire's timeout ends each transfer (no hang), the ERR names the stuck
    bus, and commands are still answered between the retries."""
    with board("stuck", simulation=twin) as b:
        error = b.wait_line(b"$LBERR", timeout=0.2)
        assert b",bus,I2C bus stuck (timeout)" in error.text
        assert error.t < 0.1, "the timeout (25 ms a transfer) ends the boot's tries quickly"
        for command, answer in (("$LBHELP", b"$LBOK"), ("$LBCONF", b"$LBOK"), ("$LBRATE,100", b"$LBERR")):
            b.command(command, answer, timeout=0.5)
        received = b.run(2.2)
        b.stop()
    assert any(b",bus," in line.text for line in received), "the retry fails the same way"
    checked(b.lines)
