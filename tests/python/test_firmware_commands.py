"""The real firmware's commands (docs/protocol.md): what it refuses (an unknown command,
a wrong checksum, a line over 63 characters, bad arguments, a `$LBCAL` line with a wrong
checksum, a NaN or too few fields) is answered by one ERR line naming the cause, nothing
changes, and the board runs on (the sequence numbers continue); what it takes is
answered by OK."""

from __future__ import annotations

import math

import numpy as np
import pytest

from calibration_lines import random_calibration
from firmware_sim import board, checked, of_kind, upload
from laban.calibration.calfile import checksum
from laban.firmware import SimBoard
from laban.firmware.protocol import command
from laban.twin import Simulation, simulate

pytestmark = pytest.mark.usefixtures("firmware_built")


@pytest.fixture(scope="module")
def twin() -> Simulation:
    return simulate("tour", 12.0, rate=200.0, seed=9)


def calibration_in_use(b: SimBoard) -> bytes:
    """The CAL line's fields after its sequence number ($LBCONF), its OK awaited."""
    text = b.command("$LBCONF", b"$LBCAL,", timeout=0.5).text
    b.wait_line(b"$LBOK", timeout=0.2)
    return text.split(b"*")[0].split(b",", 2)[2]


def reframed(line: str, numbers: list[str]) -> str:
    """A `$LBCAL` line with other number fields and its checksum made right again."""
    head = line[1:].partition("*")[0].split(",")[:3]
    body = ",".join(head + numbers)
    return f"${body}*{checksum(body):02X}"


#: (command, the ERR code, words of its message)
REFUSED = [
    ("$LBFROB", "unknown", "LBHELP lists them"),
    ("$LBCONF*00", "checksum", "does not match"),
    (command("CONF")[:-2] + "FF", "checksum", "ignored"),
    ("$LBMODE," + "x" * 70, "toolong", "63 characters"),
    ("$LB" + "C" * 100, "toolong", "63 characters"),
    ("$LBMODE,fast", "range", "att raw plot motioncal or quiet"),
    ("$LBMODE", "range", "att raw"),
    ("$LBRATE,abc", "range", "RATE must be a number from 4.0 to 500.0"),
    ("$LBRATE,9000", "range", "4.0 to 500.0"),
    ("$LBRATE,nan", "range", "4.0 to 500.0"),
    ("$LBRATE,", "range", "4.0 to 500.0"),
    ("$LBOUT,-5", "range", "OUT must be a number from 0.0 to 200.0"),
    ("$LBDECL,200", "range", "-180.0 to 180.0"),
    ("$LBDECL,1e", "range", "-180.0 to 180.0"),
]


def test_every_refused_command_gets_one_err_and_the_board_runs_on(twin: Simulation) -> None:
    with board(simulation=twin) as b:
        b.wait_line(b"$LBCAP")
        before = calibration_in_use(b)
        for text, code, words in REFUSED:
            b.take_lines()
            b.send_line(text)
            answer = b.wait_line(lambda line: line.startswith((b"$LBOK", b"$LBERR")), timeout=0.3)
            assert answer.text.startswith(b"$LBERR,"), (text, answer)
            fields = answer.text.split(b"*")[0].split(b",")
            assert fields[2].decode() == code and words in fields[3].decode(), (text, answer)
            extra = [line for line in b.run(0.05) if line.text.startswith((b"$LBOK", b"$LBERR"))]
            assert extra == [], f"one answer to {text!r}, not {extra}"
        # nothing changed: the same rate, mode, declination and calibration
        assert calibration_in_use(b) == before
        capability = [line for line in b.lines if line.text.startswith(b"$LBCAP")][-1]
        assert b",rate=200.0,out=100.0," in capability.text and b",mode=att," in capability.text
        assert b",decl=0.00," in capability.text
        # and the board still takes good commands
        assert b.command(command("OUT", 50), b"$LBOK").text.split(b"*")[0].endswith(b",out,50.0")
        assert b.command("$LBHELP", b"$LBOK", timeout=0.5)
        b.run(0.3)
        b.stop()
    lines = checked(b.lines)
    errors = of_kind(lines, "ERR")
    assert len(errors) == len(REFUSED)
    assert len(of_kind(lines, "INFO")) == 7, "$LBHELP: one INFO line a command"
    attitude = [line for line in b.lines if line.text.startswith(b"$LBATT,")]
    assert b.lines[-1].t - attitude[-1].t < 0.05, "attitude lines to the end"


def test_a_refused_calibration_changes_nothing(twin: Simulation) -> None:
    rng = np.random.default_rng(3)
    good = random_calibration(rng).upload_line()
    numbers = good[1:].partition("*")[0].split(",")[3:]
    assert len(numbers) == 35
    with_nan = reframed(good, [*numbers[:5], "nan", *numbers[6:]])
    with_inf = reframed(good, [*numbers[:7], "inf", *numbers[8:]])
    too_few = reframed(good, numbers[:30])
    bad_checksum = good[:-2] + ("00" if good[-2:] != "00" else "01")
    refused = [
        (bad_checksum, "checksum"),
        (with_nan, "not finite"),
        (with_inf, "not finite"),
        (too_few, "too few fields"),
        (good.replace(",", ",,", 1), "version"),
    ]
    with board(simulation=twin) as b:
        b.wait_line(b"$LBCAP")
        before = calibration_in_use(b)
        for text, reason in refused:
            answer = upload(b, text)
            assert answer.text.startswith(b"$LBERR,"), (reason, answer)
            message = answer.text.split(b"*")[0].split(b",")
            assert message[2] == b"cal" and reason.encode() in message[3], (reason, answer)
            assert b"nothing changed" in message[3]
            b.run(0.05)
            assert calibration_in_use(b) == before, reason
        # the board takes the good line after all the bad ones
        assert upload(b, good).text.startswith(b"$LBOK,")
        b.stop()
    lines = checked(b.lines)
    assert len(of_kind(lines, "ERR")) == len(refused)
    assert not math.isnan(float(of_kind(lines, "ATT")[-1].fields[1]))
