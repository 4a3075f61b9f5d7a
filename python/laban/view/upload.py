"""Uploading a calibration to the board from the view: the `$LBCAL` line in the pieces
the board acknowledges (docs/protocol.md), each sent after the ACK that covers the one
before, then the board's `OK,cal,<flags>,crc=XXXX` checked against the fingerprint of
the line as the firmware's own parser reads it (the C core), and read back with
`$LBCONF` (the CAL line's crc).

Lines that arrive meanwhile (RAW, ATT, STAT: the board goes on streaming) are handed
to `on_line`, so the page keeps moving during the upload.
"""

from __future__ import annotations

import struct
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .. import _core
from ..calibration.calfile import checksum
from ..firmware.protocol import Line, command, upload_chunks
from ..firmware.recorder import Port

#: Wall seconds to wait for each ACK, and for the final answer (the EEPROM write of a
#: 159-byte slot takes about 0.6 s on the Uno).
ACK_TIMEOUT = 3.0
FINAL_TIMEOUT = 5.0
_PARTS = ("gyro_bias", "gyro_matrix", "accel_offset", "accel_matrix", "hard_iron", "soft_iron")


class UploadError(RuntimeError):
    """The board refused the upload or did not answer (the message says which)."""


@dataclass(frozen=True)
class UploadResult:
    crc: int  #: the fingerprint the board answered and read back
    flags: int
    text: str


def fingerprint(line: str) -> tuple[int, int]:
    """(flags, CRC-16/CCITT-FALSE of the flags byte and the 38 float32 of the set that
    the firmware's parser reads from `line`, little-endian): LabanCalStoreFingerprint."""
    data = _core.parse_calibration_line(line)
    floats = [float(x) for name in _PARTS for x in np.ravel(np.asarray(data[name], dtype=np.float64))]
    floats += [float(np.float64(data[name])) for name in ("declination_deg", "field_ut")]  # type: ignore[arg-type]
    flags = data["flags"]
    assert isinstance(flags, int)
    return flags, int(_core.crc16_ccitt(struct.pack("<B38f", flags, *floats), 0xFFFF))


def _crc_field(fields: tuple[str, ...]) -> int | None:
    for item in fields:
        if item.startswith("crc="):
            return int(item[4:], 16)
    return None


def _wait(
    port: Port, accept: Callable[[Line], bool], timeout: float, what: str, on_line: Callable[[Line], None]
) -> Line:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        for line in port.lines():
            if accept(line):
                return line
            if line.kind == "HELLO":
                raise UploadError("the board reset during the upload: nothing was stored, try again")
            on_line(line)
        if port.idle and (failure := port.failure()):
            raise UploadError(f"the board went away during the upload ({failure})")
    raise UploadError(f"no {what} from the board within {timeout:g} s: is it the Laban firmware?")


def _covers(sent: int) -> Callable[[Line], bool]:
    """An ACK of at least `sent` characters, or a refusal."""

    def accept(line: Line) -> bool:
        return (line.kind == "ACK" and bool(line.fields) and int(line.fields[0]) >= sent) or line.kind == "ERR"

    return accept


def upload_calibration(
    port: Port,
    line: str,
    *,
    on_line: Callable[[Line], None] = lambda line: None,
    progress: Callable[[float], None] = lambda fraction: None,
) -> UploadResult:
    """Sends the `$LBCAL` line to the board and checks what it stored.

    Raises:
        ValueError: the line is one the board would refuse (the C parser's reason).
        UploadError: the board refused it, reset, or did not answer.
    """
    flags, expected = fingerprint(line)
    chunks = upload_chunks(line)
    sent = 0
    for index, chunk in enumerate(chunks):
        port.handle.write(chunk.encode())
        port.handle.flush()
        sent += len(chunk)
        last = index == len(chunks) - 1
        if last:
            break
        # ACK,<n>: n characters taken so far; the one that covers this piece lets the next go.
        got = _wait(port, _covers(sent), ACK_TIMEOUT, "ACK", on_line)
        if got.kind == "ERR":
            port.handle.write(b"\n")  # refused midway: the board swallows the rest up to a line end
            raise UploadError(f"the board refused the calibration: {','.join(got.fields)}")
        progress(sent / len(line))
    answer = _wait(
        port,
        lambda item: item.kind == "ERR" or (item.kind == "OK" and bool(item.fields) and item.fields[0] == "cal"),
        FINAL_TIMEOUT,
        "answer to the calibration",
        on_line,
    )
    if answer.kind == "ERR":
        raise UploadError(f"the board refused the calibration: {','.join(answer.fields)}")
    crc = _crc_field(answer.fields)
    if crc != expected:
        raise UploadError(
            f"the board stored a calibration with fingerprint {crc if crc is None else f'{crc:04X}'}, "
            f"not the {expected:04X} sent: upload it again"
        )
    port.send(command("CONF"))
    stored = _wait(port, lambda item: item.kind == "CAL", ACK_TIMEOUT, "CAL line after $LBCONF", on_line)
    if _crc_field(stored.fields) != expected:
        raise UploadError(f"read back: the board holds {','.join(stored.fields[-1:])}, not crc={expected:04X}")
    progress(1.0)
    return UploadResult(expected, flags, f"stored and read back: flags {flags}, crc={expected:04X}")


def calibration_line_from_cal(fields: tuple[str, ...]) -> str:
    """The `$LBCAL` line of what a CAL line ($LBCONF) says the board holds (its numbers
    at the CAL line's six decimals), for Calibration.from_upload_line."""
    values = [item for item in fields if not item.startswith("crc=")]
    body = "LBCAL," + ",".join(values)
    return f"${body}*{checksum(body):02X}"
