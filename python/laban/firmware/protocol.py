"""The firmware's serial protocol on the host side (docs/protocol.md): reading its
lines, checking checksums and sequence numbers, and writing its commands.

Every framed line is ``$LB<TYPE>,<seq>,<fields>*HH``; the plotter and MotionCal
modes send plain lines. Lines that fail their checksum or are cut short raise
ProtocolError (a ValueError) naming the cause; a reader counts them and goes on.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass, field

from ..calibration.calfile import checksum

#: Types of the framed lines the board sends.
LINE_TYPES = ("HELLO", "CAP", "INFO", "WARN", "ERR", "OK", "ACK", "ATT", "RAW", "CAL", "STAT")
#: The `$LBCAL` upload goes in pieces of at most this many characters, each after the
#: ACK that covers the one before (the Uno's receive buffer holds 64).
UPLOAD_CHUNK = 32
#: Sequence numbers wrap from 65535 to 0.
SEQUENCE_MODULO = 65536

_FRAMED = re.compile(r"^\$LB([A-Z]+),([0-9]{1,5})(,[^*$]*)?\*([0-9A-F]{2})$")
#: What a framed line may hold: printable ASCII (docs/protocol.md: no control characters).
_PRINTABLE = re.compile(r"^[\x20-\x7e]*$")
#: The `*HH` end of a framed line, on a line that has lost its `$`.
_CHECKSUM_END = re.compile(r"\*[0-9A-Fa-f]{2}$")


class ProtocolError(ValueError):
    """A line that is not what the protocol allows (the message says why)."""


@dataclass(frozen=True)
class Line:
    """One line from the board: its type (or "PLAIN"), sequence number and fields."""

    kind: str
    sequence: int | None
    fields: tuple[str, ...]
    text: str

    def keys(self) -> dict[str, str]:
        """The fields of a CAP or STAT line as key=value pairs."""
        pairs: dict[str, str] = {}
        for item in self.fields:
            key, separator, value = item.partition("=")
            if separator:
                pairs[key] = value
        return pairs


def parse_line(text: str) -> Line:
    """One line (without its line end) into a Line; ProtocolError when it is damaged."""
    text = text.rstrip("\r\n")
    if not text.startswith("$"):
        if "\x00" in text or any(ord(c) < 32 for c in text):
            raise ProtocolError(f"plain line with control characters: {text!r}")
        if _CHECKSUM_END.search(text):
            raise ProtocolError(f"line with a checksum but no '$' (its start damaged or lost): {text[:60]!r}")
        return Line("PLAIN", None, tuple(text.split(",")), text)
    if not _PRINTABLE.match(text):
        raise ProtocolError(f"line with a control or non-ASCII character: {text[:60]!r}")
    match = _FRAMED.match(text)
    if match is None:
        if "*" not in text:
            raise ProtocolError(f"line without a checksum (cut short?): {text[:60]!r}")
        raise ProtocolError(f"malformed line: {text[:60]!r}")
    kind, sequence, rest, expected = match.groups()
    body = text[1 : text.index("*")]
    actual = checksum(body)
    if actual != int(expected, 16):
        raise ProtocolError(f"checksum {expected} does not match the line's {actual:02X}: {text[:60]!r}")
    if kind not in LINE_TYPES:
        raise ProtocolError(f"unknown line type {kind!r}: {text[:60]!r}")
    if int(sequence) >= SEQUENCE_MODULO:
        raise ProtocolError(f"sequence number {sequence} beyond {SEQUENCE_MODULO - 1}: {text[:60]!r}")
    fields = tuple(rest[1:].split(",")) if rest else ()
    return Line(kind, int(sequence), fields, text)


def command(name: str, *arguments: object) -> str:
    """A command line with its checksum, e.g. command("MODE", "raw") -> "$LBMODE,raw*HH"."""
    body = "LB" + ",".join([name.upper(), *(str(a) for a in arguments)])
    return f"${body}*{checksum(body):02X}"


def upload_chunks(upload_line: str) -> list[str]:
    """The `$LBCAL` line and its line end, in the pieces the board acknowledges."""
    text = upload_line + "\n"
    return [text[start : start + UPLOAD_CHUNK] for start in range(0, len(text), UPLOAD_CHUNK)]


@dataclass
class Attitude:
    """An ATT line: sample index, degrees, flags (1 field used, 2 at rest, 4 bias learning)."""

    sample: int
    roll: float
    pitch: float
    heading: float | None
    flags: int

    @classmethod
    def from_line(cls, line: Line) -> Attitude:
        if line.kind != "ATT" or len(line.fields) != 5:
            raise ProtocolError(f"not an attitude line with 5 fields: {line.text!r}")
        sample, roll, pitch, heading, flags = line.fields
        try:
            return cls(int(sample), float(roll), float(pitch), float(heading) if heading else None, int(flags))
        except ValueError as error:
            raise ProtocolError(f"attitude line with a field that is not a number ({error}): {line.text!r}") from error


@dataclass
class RawSample:
    """A RAW line: the register counts as read (the magnetometer's None without a new reading)."""

    sample: int
    accel: tuple[int, int, int]
    temperature: int
    gyro: tuple[int, int, int]
    mag: tuple[int, int, int] | None

    @classmethod
    def from_line(cls, line: Line) -> RawSample:
        if line.kind != "RAW" or len(line.fields) != 11:
            raise ProtocolError(f"not a raw line with 11 fields: {line.text!r}")
        values = line.fields
        try:
            ints = [int(v) for v in values[:8]]
            mag = tuple(int(v) for v in values[8:]) if values[8] else None
        except ValueError as error:
            raise ProtocolError(f"raw line with a field that is not a count ({error}): {line.text!r}") from error
        return cls(
            ints[0],
            (ints[1], ints[2], ints[3]),
            ints[4],
            (ints[5], ints[6], ints[7]),
            mag,  # type: ignore[arg-type]
        )


@dataclass
class SequenceCheck:
    """Counts the framed lines lost between those received (a HELLO at 0 starts again)."""

    last: int | None = None
    lost: int = 0
    resets: int = 0
    gaps: list[tuple[int, int]] = field(default_factory=list)

    def feed(self, line: Line) -> int:
        """Takes one line; returns how many lines were lost just before it."""
        if line.sequence is None:
            return 0
        if line.kind == "HELLO" and line.sequence == 0:
            if self.last is not None:
                self.resets += 1
            self.last = 0
            return 0
        missing = 0
        if self.last is not None:
            missing = (line.sequence - self.last - 1) % SEQUENCE_MODULO
            if missing:
                self.lost += missing
                self.gaps.append((self.last, line.sequence))
        self.last = line.sequence
        return missing


def parse_lines(lines: Iterator[str] | list[str]) -> tuple[list[Line], list[tuple[str, str]]]:
    """Parses many lines; returns the good ones and (line, reason) for each damaged one."""
    good: list[Line] = []
    bad: list[tuple[str, str]] = []
    for text in lines:
        if not text.strip():
            continue
        try:
            good.append(parse_line(text))
        except ProtocolError as error:
            bad.append((text, str(error)))
    return good, bad
