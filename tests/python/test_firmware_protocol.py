"""The host side of the firmware's serial protocol (laban.firmware.protocol):
framed lines, checksums, sequence gaps, commands and the upload's pieces."""

from __future__ import annotations

from functools import reduce

import pytest

from laban.firmware import protocol


def framed(kind: str, sequence: int, *fields: str) -> str:
    body = ",".join([f"LB{kind}", str(sequence), *fields])
    return f"${body}*{reduce(lambda a, c: a ^ ord(c), body, 0):02X}"


def test_a_framed_line_parses_into_its_fields() -> None:
    line = protocol.parse_line(framed("ATT", 17, "1234", "1.50", "-2.25", "359.99", "3") + "\r\n")
    assert (line.kind, line.sequence, line.fields) == ("ATT", 17, ("1234", "1.50", "-2.25", "359.99", "3"))
    attitude = protocol.Attitude.from_line(line)
    assert attitude == protocol.Attitude(1234, 1.5, -2.25, 359.99, 3)
    no_heading = protocol.Attitude.from_line(protocol.parse_line(framed("ATT", 3, "9", "0.00", "1.00", "", "0")))
    assert no_heading.heading is None


def test_raw_lines_keep_the_counts_and_the_missing_field() -> None:
    fields = ["42", "-1", "2", "4096", "-3000", "100", "-200", "300", "11", "-22", "33"]
    sample = protocol.RawSample.from_line(protocol.parse_line(framed("RAW", 0, *fields)))
    assert sample == protocol.RawSample(42, (-1, 2, 4096), -3000, (100, -200, 300), (11, -22, 33))
    sample = protocol.RawSample.from_line(protocol.parse_line(framed("RAW", 0, *fields[:8], "", "", "")))
    assert sample.mag is None


def test_capability_keys() -> None:
    line = protocol.parse_line(framed("CAP", 2, "fw=0.1.0", "imu=MPU6050@68", "mag=HMC5883L@1E", "rate=200.0"))
    assert line.keys() == {"fw": "0.1.0", "imu": "MPU6050@68", "mag": "HMC5883L@1E", "rate": "200.0"}


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        (framed("ATT", 1, "1", "2")[:-1] + "0", "checksum"),  # a wrong digit
        (framed("ATT", 1, "1", "2").replace("2", "3", 1), "checksum"),  # a changed field
        (framed("ATT", 1, "1", "2")[:-3], "without a checksum"),  # cut short
        ("$LBATT,1,2*G0", "malformed"),
        (framed("XYZ", 1, "1"), "unknown line type"),
        ("Raw:1,2\x003", "control characters"),
        ("$LBATT,1,\xe9*00", "non-ASCII"),  # a byte of line noise, decoded as latin-1 by the recorder
        (framed("ATT", 1, "1", "2")[1:], "no '\\$'"),  # its start lost: not a plain line
        (framed("OK", 65536, "conf"), "beyond 65535"),
    ],
)
def test_damaged_lines_are_refused_with_their_cause(text: str, reason: str) -> None:
    with pytest.raises(protocol.ProtocolError, match=reason):
        protocol.parse_line(text)


def test_data_lines_with_junk_fields_are_refused_as_protocol_errors() -> None:
    with pytest.raises(protocol.ProtocolError, match="not a number"):
        protocol.Attitude.from_line(protocol.parse_line(framed("ATT", 1, "1", "x", "2", "", "0")))
    with pytest.raises(protocol.ProtocolError, match="not a count"):
        protocol.RawSample.from_line(protocol.parse_line(framed("RAW", 1, *["1"] * 7, "", "", "", "")))


def test_plain_lines_pass_through() -> None:
    line = protocol.parse_line("roll:1.00,pitch:2.00,heading:3.00\r\n")
    assert line.kind == "PLAIN" and line.sequence is None and line.fields[0] == "roll:1.00"
    good, bad = protocol.parse_lines(["Raw:1,2,3,4,5,6,7,8,9", "", framed("OK", 5, "mode", "raw"), "$LBOK,1*00"])
    assert [g.kind for g in good] == ["PLAIN", "OK"] and len(bad) == 1 and "checksum" in bad[0][1]


def test_sequence_gaps_wrap_and_resets() -> None:
    check = protocol.SequenceCheck()
    lines = [protocol.parse_line(framed("HELLO", 0, "Laban", "0.1.0", "power"))]
    lines += [protocol.parse_line(framed("ATT", n, "0", "0", "0", "0", "0")) for n in (1, 2, 5, 6)]
    lost = [check.feed(line) for line in lines]
    assert lost == [0, 0, 0, 2, 0] and check.lost == 2 and check.gaps == [(2, 5)]
    # 65535 is followed by 0 without a loss; a HELLO at 0 is a reset, not a gap.
    check = protocol.SequenceCheck(last=65534)
    assert check.feed(protocol.parse_line(framed("ATT", 65535, "0"))) == 0
    assert check.feed(protocol.parse_line(framed("ATT", 0, "0"))) == 0
    assert check.feed(protocol.parse_line(framed("HELLO", 0, "Laban"))) == 0 and check.resets == 1
    assert check.feed(protocol.parse_line(framed("ATT", 3, "0"))) == 2


def test_commands_carry_their_checksum() -> None:
    text = protocol.command("mode", "raw")
    assert text.startswith("$LBMODE,raw*")
    body = text[1 : text.index("*")]
    assert int(text[-2:], 16) == reduce(lambda a, c: a ^ ord(c), body, 0)
    assert protocol.command("CONF") == f"$LBCONF*{reduce(lambda a, c: a ^ ord(c), 'LBCONF', 0):02X}"


def test_upload_pieces_fit_the_receive_buffer_and_rebuild_the_line() -> None:
    line = "$LBCAL,2,31," + ",".join(f"{k * 0.1234567:.7g}" for k in range(35)) + "*5A"
    chunks = protocol.upload_chunks(line)
    assert all(len(chunk) <= protocol.UPLOAD_CHUNK < 64 for chunk in chunks)
    assert "".join(chunks) == line + "\n" and len(chunks) == -(-(len(line) + 1) // protocol.UPLOAD_CHUNK)
