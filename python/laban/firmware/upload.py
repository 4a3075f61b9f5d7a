"""A calibration onto the board's EEPROM, checked bit for bit (docs/protocol.md).

    with open_port("/dev/ttyUSB0") as port:
        wait_for_board(port)
        result = upload_calibration(port, calibration)   # raises UploadError if refused
        assert result.verified

The `$LBCAL` line goes in pieces of 32 characters, each after the board's ACK of the one
before; the board answers `OK,cal,<flags>,crc=XXXX` with the fingerprint of what it
now holds, and `$LBCONF`'s CAL line gives it again. The host's fingerprint comes from
the same line read by the firmware's parser and hashed by the firmware's store
(Calibration.fingerprint), so the three agree only when the board holds exactly the
float32 numbers the host means.
"""

from __future__ import annotations

import contextlib
import time
from dataclasses import dataclass

from ..calibration import Calibration, CalibrationError
from .connect import BANNER_TIMEOUT, BoardError, wait_banner
from .protocol import Line, command, upload_chunks
from .recorder import Port, RecordError

__all__ = ["BoardCalibration", "Upload", "UploadError", "read_calibration", "reset_board", "send_upload_line",
           "upload_calibration", "wait_for_board"]  # fmt: skip

#: Wall seconds to wait for each ACK and for the answer (the EEPROM write takes about 0.5 s).
ANSWER_TIMEOUT = 5.0


class UploadError(RuntimeError):
    """The board refused an upload or did not answer: one line with the cause and the fix."""


@dataclass(frozen=True)
class BoardCalibration:
    """What `$LBCONF` says the board uses."""

    source: str  #: "eeprom" or "defaults" (CAP's cal)
    flags: int  #: the calibration's parts (CAP's calflags)
    crc: int  #: the CAL line's fingerprint
    line: Line  #: the CAL line
    capability: Line  #: the CAP line


@dataclass(frozen=True)
class Upload:
    """An upload's outcome: the host's fingerprint, the board's answer and its read-back."""

    fingerprint: int  #: the host's, of the calibration sent
    answered: int  #: the crc in the board's OK
    stored: BoardCalibration  #: $LBCONF afterwards
    acks: int  #: ACK lines received

    @property
    def verified(self) -> bool:
        return self.fingerprint == self.answered == self.stored.crc and self.stored.source == "eeprom"


def send_upload_line(port: Port, text: str, timeout: float = ANSWER_TIMEOUT) -> tuple[Line, int]:
    """Sends a `$LBCAL` line in acknowledged pieces; returns the board's answer (its OK
    or ERR for `cal`) and the number of ACKs. Refused midway, the rest is not sent (a
    line end closes the refused line)."""
    chunks = upload_chunks(text)
    acks = 0
    for index, chunk in enumerate(chunks):
        port.handle.write(chunk.encode("ascii"))
        port.handle.flush()
        last = index == len(chunks) - 1

        def accept(line: Line, last: bool = last) -> bool:
            is_answer = line.kind in ("OK", "ERR") and bool(line.fields) and line.fields[0] in ("cal", "busy")
            return is_answer or line.kind == "HELLO" or (line.kind == "ACK" and not last)

        try:
            what = f"answer to the calibration upload (piece {index + 1} of {len(chunks)})"
            got, _ = port.wait(accept, timeout, what)
        except RecordError as error:
            raise UploadError(f"{error}: is the Laban firmware running, and not busy? try again") from None
        if got.kind == "HELLO":
            raise UploadError(f"the board reset during the upload ({','.join(got.fields)}): upload again")
        if got.kind == "ACK":
            acks += 1
            continue
        if got.kind == "ERR" and not last:
            port.handle.write(b"\n")
            port.handle.flush()
        return got, acks
    raise AssertionError("unreachable: the last piece always ends with an answer")


def read_calibration(port: Port, timeout: float = ANSWER_TIMEOUT) -> BoardCalibration:
    """Asks `$LBCONF` and reads what the board uses: its CAP's cal and calflags and the
    CAL line's fingerprint."""
    port.send(command("CONF"))
    try:
        cap, _ = port.wait(lambda line: line.kind == "CAP", timeout, "CAP line after $LBCONF")
        cal, _ = port.wait(lambda line: line.kind == "CAL", timeout, "CAL line after $LBCONF")
        port.wait(lambda line: line.kind == "OK" and line.fields[:1] == ("conf",), timeout, "OK to $LBCONF")
    except RecordError as error:
        raise UploadError(str(error)) from None
    keys = cap.keys()
    crc = next((f.split("=", 1)[1] for f in cal.fields if f.startswith("crc=")), None)
    if crc is None:
        raise UploadError(f"the board's CAL line has no crc (firmware too old? laban flash): {cal.text}")
    return BoardCalibration(keys.get("cal", "?"), int(keys.get("calflags", "0") or 0), int(crc, 16), cal, cap)


def upload_calibration(port: Port, calibration: Calibration, timeout: float = ANSWER_TIMEOUT) -> Upload:
    """Uploads a calibration into the board's EEPROM and reads it back.

    Raises:
        UploadError: the board would refuse the line (checked here first, by its own
            parser), refused it (its reason), or did not answer.
    """
    try:
        fingerprint = calibration.fingerprint()
    except CalibrationError as error:
        raise UploadError(f"the board would refuse this calibration: {error}") from None
    answer, acks = send_upload_line(port, calibration.upload_line(), timeout)
    if answer.kind == "ERR":
        raise UploadError(f"the board refused the calibration: {','.join(answer.fields[1:])}")
    crc = next((f.split("=", 1)[1] for f in answer.fields if f.startswith("crc=")), None)
    if crc is None:
        raise UploadError(f"the board's answer has no crc: {answer.text}")
    return Upload(fingerprint, int(crc, 16), read_calibration(port, timeout), acks)


def wait_for_board(port: Port, timeout: float = BANNER_TIMEOUT) -> tuple[Line, list[Line]]:
    """The banner and the boot's lines up to its CAP (opening an Uno's port resets it):
    connect.wait_banner, its failure an UploadError."""
    try:
        banner = wait_banner(port, timeout)
    except BoardError as error:
        raise UploadError(str(error)) from None
    return banner.hello, [*banner.boot, banner.cap]


def reset_board(port: Port, timeout: float = BANNER_TIMEOUT) -> tuple[Line, list[Line]]:
    """Resets the board (the simulated board's reset pin; a real one's DTR, as an Uno's
    auto-reset does) and waits for its banner and CAP."""
    if port.bridge is not None:
        port.bridge.reset()
    else:
        with contextlib.suppress(OSError, ValueError):
            port.handle.dtr = False
            time.sleep(0.1)
            port.handle.dtr = True
    return wait_for_board(port, timeout)
