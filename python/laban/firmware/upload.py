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
from collections.abc import Callable
from dataclasses import dataclass

from ..calibration import Calibration, CalibrationError
from .connect import BANNER_TIMEOUT, BoardError, wait_banner
from .protocol import Line, command, upload_chunks
from .recorder import Port, RecordError

__all__ = ["BoardCalibration", "Upload", "UploadError", "calibration_from_cal_line", "read_calibration",
           "reset_board", "send_upload_line", "upload_calibration", "wait_for_board"]  # fmt: skip

#: Wall seconds to wait for each ACK and for the answer (the EEPROM write takes about 0.5 s).
ANSWER_TIMEOUT = 5.0

#: Takes each line that arrives while an upload waits (RAW, ATT, STAT...).
LineHandler = Callable[[Line], None]
#: Takes the fraction of an upload done, 0 to 1.
Progress = Callable[[float], None]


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

    def report(self) -> str:
        """One line: stored and read back, or what differs."""
        if self.verified:
            return f"stored and read back: flags {self.stored.flags}, crc={self.fingerprint:04X}"
        return (
            f"the board holds another calibration than the one sent (host {self.fingerprint:04X}, board's answer "
            f"{self.answered:04X}, read back {self.stored.crc:04X} from {self.stored.source}): upload it again"
        )


def send_upload_line(
    port: Port,
    text: str,
    timeout: float = ANSWER_TIMEOUT,
    *,
    on_line: LineHandler | None = None,
    progress: Progress | None = None,
) -> tuple[Line, int]:
    """Sends a `$LBCAL` line in acknowledged pieces, each after the ACK that covers the
    one before; returns the board's answer (its OK or ERR for `cal`) and the number of
    ACKs. Refused midway, the rest is not sent (a line end closes the refused line).
    The lines that arrive meanwhile (the board goes on streaming RAW, ATT, STAT) go to
    `on_line`; `progress` gets the fraction of the line acknowledged, 0 to 1."""
    chunks = upload_chunks(text)
    acks = 0
    sent = 0
    for index, chunk in enumerate(chunks):
        port.handle.write(chunk.encode("ascii"))
        port.handle.flush()
        sent += len(chunk)
        last = index == len(chunks) - 1

        def accept(line: Line, last: bool = last, sent: int = sent) -> bool:
            is_answer = line.kind in ("OK", "ERR") and bool(line.fields) and line.fields[0] in ("cal", "busy")
            return is_answer or line.kind == "HELLO" or (not last and _acknowledged(line) >= sent)

        try:
            what = f"answer to the calibration upload (piece {index + 1} of {len(chunks)})"
            got, _ = port.wait(accept, timeout, what, on_line=on_line)
        except RecordError as error:
            raise UploadError(f"{error}: is the Laban firmware running, and not busy? try again") from None
        if got.kind == "HELLO":
            raise UploadError(f"the board reset during the upload ({','.join(got.fields)}): upload again")
        if got.kind == "ACK":
            acks += 1
            if progress is not None:
                progress(min(1.0, sent / len(text)))
            continue
        if got.kind == "ERR" and not last:
            port.handle.write(b"\n")
            port.handle.flush()
        return got, acks
    raise AssertionError("unreachable: the last piece always ends with an answer")


def _acknowledged(line: Line) -> int:
    """The characters an ACK line says the board has taken (-1 for any other line)."""
    if line.kind != "ACK" or not line.fields:
        return -1
    try:
        return int(line.fields[0])
    except ValueError:
        return -1


def _crc(line: Line) -> int | None:
    """The `crc=XXXX` field of an OK or CAL line."""
    crc = next((f.split("=", 1)[1] for f in line.fields if f.startswith("crc=")), None)
    try:
        return None if crc is None else int(crc, 16)
    except ValueError:
        return None


def read_calibration(
    port: Port, timeout: float = ANSWER_TIMEOUT, *, on_line: LineHandler | None = None
) -> BoardCalibration:
    """Asks `$LBCONF` and reads what the board uses: its CAP's cal and calflags and the
    CAL line's fingerprint (the lines before them go to `on_line`)."""
    port.send(command("CONF"))
    try:
        cap, _ = port.wait(lambda line: line.kind == "CAP", timeout, "CAP line after $LBCONF", on_line=on_line)
        cal, _ = port.wait(lambda line: line.kind == "CAL", timeout, "CAL line after $LBCONF", on_line=on_line)
        port.wait(
            lambda line: line.kind == "OK" and line.fields[:1] == ("conf",), timeout, "OK to $LBCONF", on_line=on_line
        )
    except RecordError as error:
        raise UploadError(str(error)) from None
    keys = cap.keys()
    crc = _crc(cal)
    if crc is None:
        raise UploadError(f"the board's CAL line has no crc (firmware too old? laban flash): {cal.text}")
    return BoardCalibration(keys.get("cal", "?"), int(keys.get("calflags", "0") or 0), crc, cal, cap)


def upload_calibration(
    port: Port,
    calibration: Calibration,
    timeout: float = ANSWER_TIMEOUT,
    *,
    on_line: LineHandler | None = None,
    progress: Progress | None = None,
) -> Upload:
    """Uploads a calibration into the board's EEPROM and reads it back ($LBCONF); the
    lines that arrive meanwhile go to `on_line`, the fraction done (0 to 1) to
    `progress`. Whether the board holds it bit for bit: the result's `verified`.

    Raises:
        UploadError: the board would refuse the line (checked here first, by its own
            parser), refused it (its reason), or did not answer.
    """
    try:
        fingerprint = calibration.fingerprint()
    except CalibrationError as error:
        raise UploadError(f"the board would refuse this calibration: {error}") from None
    answer, acks = send_upload_line(port, calibration.upload_line(), timeout, on_line=on_line, progress=progress)
    if answer.kind == "ERR":
        raise UploadError(f"the board refused the calibration: {','.join(answer.fields[1:])}")
    crc = _crc(answer)
    if crc is None:
        raise UploadError(f"the board's answer has no crc: {answer.text}")
    stored = read_calibration(port, timeout, on_line=on_line)
    if progress is not None:
        progress(1.0)
    return Upload(fingerprint, crc, stored, acks)


def calibration_from_cal_line(line: Line) -> Calibration:
    """What a CAL line ($LBCONF) says the board holds, as a Calibration (its numbers at
    the CAL line's six decimals, read by the firmware's parser).

    Raises:
        CalibrationError: the CAL line is not a calibration the parser takes.
    """
    values = [item for item in line.fields if not item.startswith("crc=")]
    return Calibration.from_upload_line(command("CAL", *values))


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
