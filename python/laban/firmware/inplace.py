"""Guided in-place calibration of a board over its serial port (`laban calibrate --port`).

    with open_port("/dev/ttyUSB0") as port:
        session = InPlaceCalibration(port, "board.log.csv", place_at(21.03, 105.85))
        outcome = session.run(show=print)   # record with guidance, fit, upload, reset, verify

The session records the board (laban.firmware.recorder.record, raw mode) while
`Guidance` follows the samples and says what to do (still, faces, tumble, with the
magnetometer's coverage); it stops once there is enough, or after `max_seconds`. The
fit is `calibrate_log` on the log written (refused, with the reason, when coverage or
orientations are too few; the log stays). The calibration then goes to the board's
EEPROM in acknowledged pieces, is read back ($LBCONF: the fingerprint of what the board
holds equals the host's, bit for bit), the board is reset and read back again.

On the simulated board (`open_port("sim", scenario="guided")`) the twin does the
motions while the same code guides, records, fits and uploads.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from ..calibration import Calibration, CalibrationError, Place, Result, calibrate_log
from ..calibration.guidance import Guidance, Step
from ..logfile import read_log
from .protocol import Line, ProtocolError, RawSample
from .record import Capability, raw_to_log
from .recorder import Port, RecordSummary, record
from .upload import BoardCalibration, Upload, UploadError, read_calibration, reset_board, upload_calibration

__all__ = ["InPlaceCalibration", "InPlaceOutcome", "changed_step"]

#: Kinds of line kept in the session's transcript (the board's own words, not its data).
TRANSCRIPT_KINDS = ("HELLO", "INFO", "WARN", "ERR", "CAP", "CAL", "OK")


@dataclass
class InPlaceOutcome:
    """What a guided calibration did, step by step."""

    log: Path
    recording: RecordSummary
    steps: list[Step] = field(default_factory=list)  #: the guidance whenever it asked for something else
    result: Result | None = None
    calibration: Calibration | None = None  #: the one uploaded
    before: BoardCalibration | None = None  #: what the board used before the upload
    upload: Upload | None = None
    after_reset: BoardCalibration | None = None
    transcript: list[Line] = field(default_factory=list)  #: the board's banners, INFO, WARN, CAP, CAL, OK lines

    @property
    def verified(self) -> bool:
        """The upload's answer and read-back, and the read-back after the reset, all equal the host's fingerprint."""
        return (
            self.upload is not None
            and self.upload.verified
            and self.after_reset is not None
            and self.after_reset.crc == self.upload.fingerprint
            and self.after_reset.source == "eeprom"
        )


class InPlaceCalibration:
    """One guided calibration on an open port.

    Args:
        port: the board's port (recorder.open_port), just opened: the banner is awaited.
        log: where the recording goes (a Laban log, kept whatever happens).
        place: the field and gravity there (calibration.place_at): the fit needs the
            field strength, the upload carries the declination.
        max_seconds: the longest recording, s of samples.
        guidance: the stages' settings (Guidance()).
        rate: fusion rate asked of the board, Hz.
    """

    def __init__(
        self,
        port: Port,
        log: str | Path,
        place: Place,
        max_seconds: float = 180.0,
        guidance: Guidance | None = None,
        rate: float = 50.0,
    ) -> None:
        self.port = port
        self.log = Path(log)
        self.place = place
        self.max_seconds = max_seconds
        self.guidance = guidance or Guidance(field_ut=place.field_ut, inclination_deg=place.inclination_deg)
        self.rate = rate
        self._capability: Capability | None = None
        self._pending: list[RawSample] = []
        self.outcome = InPlaceOutcome(self.log, RecordSummary(self.log))
        port.listeners.append(self._listen)

    def _listen(self, line: Line) -> None:
        if line.kind == "RAW" and self._capability is not None:
            with contextlib.suppress(ProtocolError, ValueError):  # the recorder counts it as corrupt
                self._pending.append(RawSample.from_line(line))
        elif line.kind in TRANSCRIPT_KINDS:
            self.outcome.transcript.append(line)
            if line.kind == "CAP" and line.keys().get("mode") == "raw":
                self._capability = Capability.from_line(line)

    def guide(self, show: Callable[[Step], None] | None = None) -> RecordSummary:
        """Records with guidance until the guidance has enough or max_seconds have passed."""
        steps = self.outcome.steps

        def follow(summary: RecordSummary) -> None:
            if not self._pending or self._capability is None:
                return
            samples, self._pending = self._pending, []
            step = self.guidance.add(raw_to_log(samples, self._capability))
            if not steps or changed_step(steps[-1], step):
                steps.append(step)
            if show is not None:
                show(step)

        summary = record(self.port, self.log, self.max_seconds, rate=self.rate, progress=follow, until=self._enough)
        self.outcome.recording = summary
        return summary

    def _enough(self) -> bool:
        return self.guidance.done

    def fit(self) -> Result:
        """calibrate_log on the recording (gyro, accel, mag). Raises CalibrationError."""
        log = read_log(self.log)
        result = calibrate_log(log, place=self.place, source=self.log.name)
        self.outcome.result = result
        return result

    def upload(self, calibration: Calibration) -> Upload:
        """Uploads into the EEPROM and reads back; then resets the board and reads back
        again. Raises UploadError when the board refuses it or a read-back differs."""
        self.outcome.before = read_calibration(self.port)
        self.outcome.calibration = calibration
        result = upload_calibration(self.port, calibration)
        self.outcome.upload = result
        if not result.verified:
            raise UploadError(result.report())
        reset_board(self.port)
        self.outcome.after_reset = read_calibration(self.port)
        if not self.outcome.verified:
            raise UploadError(
                f"after a reset the board uses {self.outcome.after_reset.source} calibration "
                f"{self.outcome.after_reset.crc:04X}, not the {result.fingerprint:04X} uploaded: its EEPROM may be "
                "failing"
            )
        return result

    def run(
        self,
        show: Callable[[Step], None] | None = None,
        save: Callable[[Calibration], Calibration] | None = None,
        report: Callable[[Result], None] | None = None,
    ) -> InPlaceOutcome:
        """guide, fit, (report the figures), save the files (save returns the calibration
        to upload: the file's, merged), upload and verify."""
        self.guide(show)
        if self.outcome.recording.error is not None:
            raise CalibrationError(self.outcome.recording.error)
        result = self.fit()
        if report is not None:
            report(result)
        calibration = save(result.calibration) if save is not None else result.calibration
        self.upload(calibration)
        return self.outcome


def changed_step(before: Step, now: Step) -> bool:
    """The guidance asks for something else (in the tumble: its stage and first side)."""
    if now.stage == "tumble" == before.stage:
        return now.turn_to[:1] != before.turn_to[:1]
    return (now.stage, now.message) != (before.stage, before.message)
