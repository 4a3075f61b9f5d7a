"""Property-based tests (Hypothesis) of the host's serial line parser
(laban.firmware.protocol): whatever bytes a serial port delivers, parse_line returns a
line or raises ProtocolError with a reason, never anything else; lines written from the
grammar of docs/protocol.md read back field for field; a line with one byte changed is
refused. The checksum here is the textbook XOR, written independently of the package.

Bounded and reproducible: a fixed number of examples, derandomized (the same examples on
every run), no example database written. No deadline: timing is never asserted (a hang
would stop the run; the parser is a regular expression without nested repetition).
"""

from __future__ import annotations

from functools import reduce
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from laban.calibration import Calibration, CalibrationError
from laban.firmware import protocol

#: A real upload line (laban calibrate's, tests/fuzz/corpus: its first byte is the fuzzer's options).
UPLOAD = (Path(__file__).parents[1] / "fuzz" / "corpus" / "cal_text" / "calibrate-v2").read_bytes()[1:].decode().strip()

BOUNDED = settings(
    max_examples=200, derandomize=True, database=None, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)

#: Characters a field may hold: printable ASCII but `,` `*` `$` (docs/protocol.md).
FIELD_CHARACTERS = "".join(chr(c) for c in range(0x20, 0x7F) if chr(c) not in ",*$")
fields_strategy = st.lists(st.text(alphabet=FIELD_CHARACTERS, max_size=12), max_size=12)


def xor(body: str) -> int:
    return reduce(lambda total, character: total ^ ord(character), body, 0)


def framed(kind: str, sequence: int, fields: list[str]) -> str:
    body = ",".join([f"LB{kind}", str(sequence), *fields])
    return f"${body}*{xor(body):02X}"


@st.composite
def valid_lines(draw: st.DrawFn) -> tuple[str, str, int, tuple[str, ...]]:
    kind = draw(st.sampled_from(protocol.LINE_TYPES))
    sequence = draw(st.integers(0, protocol.SEQUENCE_MODULO - 1))
    fields = draw(fields_strategy)
    return framed(kind, sequence, fields), kind, sequence, tuple(fields)


def parse_or_reason(text: str) -> protocol.Line | str:
    """The line, or the ProtocolError's reason: any other exception fails the test."""
    try:
        return protocol.parse_line(text)
    except protocol.ProtocolError as error:
        return str(error)


def check_conforms(line: protocol.Line) -> None:
    """An accepted line is one docs/protocol.md allows, checked from its text."""
    text = line.text
    if line.kind == "PLAIN":
        assert line.sequence is None and all(ord(c) >= 32 for c in text)
        return
    assert text.startswith("$LB") and all(0x20 <= ord(c) <= 0x7E for c in text)
    body, star, checksum = text[1:].partition("*")
    assert star and len(checksum) == 2 and int(checksum, 16) == xor(body) and "$" not in body
    assert line.kind in protocol.LINE_TYPES and line.sequence is not None
    assert 0 <= line.sequence < protocol.SEQUENCE_MODULO
    assert body.split(",") == [f"LB{line.kind}", str(line.sequence), *line.fields]


def check_result(result: protocol.Line | str) -> None:
    """A refusal has a reason; an accepted line conforms."""
    if isinstance(result, str):
        assert result.strip(), "a refusal without a reason"
    else:
        check_conforms(result)


@BOUNDED
@given(st.binary(max_size=200))
def test_any_bytes_give_a_line_or_a_reason(data: bytes) -> None:
    # The recorder's way: bytes as latin-1, one line per '\n'.
    for text in data.decode("latin-1").split("\n"):
        check_result(parse_or_reason(text))


@BOUNDED
@given(st.text(max_size=120))
def test_any_text_gives_a_line_or_a_reason(text: str) -> None:
    check_result(parse_or_reason(text))


@BOUNDED
@given(valid_lines(), st.sampled_from(["", "\r\n", "\n", "\r"]))
def test_lines_from_the_grammar_read_back_field_for_field(
    generated: tuple[str, str, int, tuple[str, ...]], ending: str
) -> None:
    text, kind, sequence, fields = generated
    line = protocol.parse_line(text + ending)
    assert (line.kind, line.sequence, line.fields, line.text) == (kind, sequence, fields, text)


@BOUNDED
@given(valid_lines(), st.data())
def test_one_changed_byte_is_refused(generated: tuple[str, str, int, tuple[str, ...]], data: st.DataObject) -> None:
    # Any one byte changed changes the XOR of the body, or breaks the frame (the '$', the
    # '*', the two upper-case hex digits): the line must be refused, never read as
    # another line or as a plain one.
    text = generated[0]
    at = data.draw(st.integers(0, len(text) - 1), label="position")
    byte = data.draw(st.integers(0, 255).filter(lambda b: b != ord(text[at])), label="new byte")
    damaged = text[:at] + chr(byte) + text[at + 1 :]
    result = parse_or_reason(damaged)
    assert isinstance(result, str) and result.strip(), f"{damaged!r} was read as {result!r}"


@BOUNDED
@given(valid_lines(), st.data())
def test_cut_or_garbled_lines_are_refused_or_still_conform(
    generated: tuple[str, str, int, tuple[str, ...]], data: st.DataObject
) -> None:
    text = generated[0]
    start = data.draw(st.integers(0, len(text)), label="start")
    stop = data.draw(st.integers(start, len(text)), label="stop")
    insert = data.draw(st.binary(max_size=4), label="inserted").decode("latin-1")
    garbled = text[:start] + insert + text[stop:]
    check_result(parse_or_reason(garbled))


@BOUNDED
@given(
    st.integers(0, 2**32 - 1),
    st.lists(st.integers(-32768, 32767), min_size=7, max_size=7),
    st.none() | st.lists(st.integers(-4096, 4095), min_size=3, max_size=3),
)
def test_raw_lines_read_back_their_counts(sample: int, counts: list[int], mag: list[int] | None) -> None:
    fields = [str(sample), *map(str, counts), *(map(str, mag) if mag else ["", "", ""])]
    raw = protocol.RawSample.from_line(protocol.parse_line(framed("RAW", 7, fields)))
    assert raw.sample == sample and raw.accel == tuple(counts[:3]) and raw.temperature == counts[3]
    assert raw.gyro == tuple(counts[4:7]) and raw.mag == (tuple(mag) if mag else None)


@BOUNDED
@given(
    st.integers(0, 2**32 - 1),
    st.lists(st.floats(-180, 360, allow_nan=False), min_size=3, max_size=3),
    st.booleans(),
    st.integers(0, 7),
)
def test_attitude_lines_read_back_as_the_board_writes_them(
    sample: int, angles: list[float], heading: bool, flags: int
) -> None:
    roll, pitch, yaw = (f"{a:.2f}" for a in angles)  # two decimals, as the board writes them
    line = protocol.parse_line(framed("ATT", 1, [str(sample), roll, pitch, yaw if heading else "", str(flags)]))
    attitude = protocol.Attitude.from_line(line)
    assert (attitude.sample, attitude.roll, attitude.pitch) == (sample, float(roll), float(pitch))
    assert attitude.heading == (float(yaw) if heading else None) and attitude.flags == flags


@BOUNDED
@given(st.sampled_from(["ATT", "RAW"]), fields_strategy)
def test_data_lines_with_other_fields_are_refused_with_a_reason(kind: str, fields: list[str]) -> None:
    line = protocol.parse_line(framed(kind, 3, fields))
    reader = protocol.Attitude if kind == "ATT" else protocol.RawSample
    try:
        reader.from_line(line)
    except protocol.ProtocolError as error:  # any other exception fails the test
        assert str(error).strip()
    else:
        assert len(fields) == (5 if kind == "ATT" else 11)


@BOUNDED
@given(st.integers(0, protocol.SEQUENCE_MODULO - 1), st.lists(st.integers(1, 300), max_size=60))
def test_sequence_gaps_are_counted_across_the_wrap(first: int, steps: list[int]) -> None:
    check = protocol.SequenceCheck()
    assert check.feed(protocol.parse_line(framed("ATT", first, []))) == 0
    sequence, lost, gaps, resets = first, 0, 0, 0
    for step in steps:
        sequence = (sequence + step) % protocol.SEQUENCE_MODULO
        if sequence == 0:  # a HELLO at 0 is a reset, not a gap
            assert check.feed(protocol.parse_line(framed("HELLO", 0, ["Laban"]))) == 0
            resets += 1
            continue
        assert check.feed(protocol.parse_line(framed("ATT", sequence, []))) == step - 1
        lost, gaps = lost + step - 1, gaps + (step > 1)
    assert (check.lost, len(check.gaps), check.resets) == (lost, gaps, resets)


@BOUNDED
@given(st.data())
def test_a_garbled_upload_line_is_read_or_refused_with_a_reason(data: st.DataObject) -> None:
    # The host reads $LBCAL lines with the firmware's C parser (through laban._core) to
    # check an upload: whatever the line holds, a Calibration or a CalibrationError.
    start = data.draw(st.integers(0, len(UPLOAD)), label="start")
    stop = data.draw(st.integers(start, min(len(UPLOAD), start + 8)), label="stop")
    insert = data.draw(st.binary(max_size=8), label="inserted").decode("latin-1")
    line = UPLOAD[:start] + insert + UPLOAD[stop:]
    try:
        calibration = Calibration.from_upload_line(line)
    except CalibrationError as error:
        assert "refused" in str(error)
    else:
        assert calibration.flags() & ~0x1F == 0
