"""The demonstration behind ``laban demo`` (and ``make demo``): the seed's workflow on
the real firmware, in the simulated board, with no hardware.

The firmware's ELF runs on a simulated ATmega328P (laban-board, simavr) with a virtual
GY-87 (MPU6050 + HMC5883L behind its bypass) fed by the digital twin at Hanoi on today's
date, in the World Magnetic Model's field. Over its serial port, through the same code
that talks to a real board (pyserial on a pseudo-terminal):

1. the board boots (its banner, the sensors it found, "no calibration in EEPROM") and
   does a compass tour through headings at several tilts, uncalibrated;
2. `laban calibrate --port`'s session: the gyroscope's still period, the faces and
   corners for the accelerometer, a magnetometer tumble with live coverage, recorded
   over serial; the fit and its quality figures; the upload into the EEPROM, read back
   bit for bit; a reset and the read-back again;
3. the board is powered off and on (the EEPROM kept) and does the same tour (the same
   twin: the same motion and noise) with its calibration.

The board's own heading (its ATT lines) is scored against the twin's truth before and
after; on the calibrated tour's raw samples the host runs the seed's one-shot formulas
(level and tilt-compensated heading, with and without the declination) and the three
estimators, calibrated and not (laban.demo's comparisons). Plots and a self-contained
HTML report go to the output directory.
"""

from __future__ import annotations

import base64
import html
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from . import plots
from .calibration import Calibration, place_at, report, save_calibration
from .calibration.guidance import Step
from .demo import START_UP_S, AngleErrors, _errors, _estimates, _estimator_rows, _formula_rows
from .firmware.inplace import InPlaceCalibration, InPlaceOutcome, changed_step
from .firmware.protocol import Line
from .firmware.recorder import RecordSummary, open_port, record
from .geometry import euler_from_quaternion
from .logfile import Log, read_log
from .twin import DEFAULT_PLACE

#: Seconds at the start of each tour left out of the board's scores (its estimator starts up).
BOARD_START_UP_S = 3.0
#: The tour's length, s: level, then rolled 20°, then pitched (scenarios.tour).
TOUR_S = 40.0
#: The longest guided session, s (the twin's `guided` scenario: still, faces, corners, tumble).
GUIDED_S = 80.0


@dataclass
class BoardDemo:
    """What the demonstration did and measured."""

    output: Path
    place: str
    transcript: list[Line]  #: the first boot's banner, INFO, WARN, CAP
    calibration: InPlaceOutcome
    before: Log  #: the tour, uncalibrated
    after: Log  #: the same tour, calibrated from the EEPROM
    board_rows: list[AngleErrors]  #: the board's own estimates against truth
    host_rows: list[AngleErrors]  #: the host's formulas and estimators on the calibrated tour's samples
    recordings: list[RecordSummary] = field(default_factory=list)
    figures: list[Path] = field(default_factory=list)
    report_path: Path | None = None
    wall_s: float = 0.0

    def row(self, name: str) -> AngleErrors:
        return next(row for row in self.board_rows + self.host_rows if row.name == name)


def _board_scored(log: Log) -> NDArray[np.bool_]:
    """The rows of the board's log that are scored: an ATT line and truth, after its start-up."""
    assert log.euler is not None and log.truth is not None
    scored = np.all(np.isfinite(log.euler), axis=1) & np.all(np.isfinite(log.truth), axis=1)
    return np.asarray(scored & (log.t >= log.t[0] + BOARD_START_UP_S), dtype=np.bool_)


def _board_errors(name: str, log: Log) -> AngleErrors:
    """The board's ATT roll, pitch and heading against the truth, after its start-up."""
    assert log.euler is not None and log.truth is not None
    scored = _board_scored(log)
    return _errors(name, log.euler[scored], euler_from_quaternion(log.truth[scored]))


def _tour(
    output: Path, name: str, seed: int, setup: str, eeprom: Path, firmware: Path | None, seconds: float
) -> tuple[Log, RecordSummary, list[Line]]:
    path = output / f"{name}.csv"
    transcript: list[Line] = []
    options = {"scenario": "tour", "seed": seed, "duration": seconds, "setup": setup, "eeprom": eeprom}
    with open_port("sim", firmware=firmware, **options) as port:  # type: ignore[arg-type]
        port.listeners.append(lambda line: transcript.append(line) if line.kind not in ("RAW", "ATT") else None)
        summary = record(port, path, seconds)
    if summary.error is not None:
        raise RuntimeError(summary.error)
    return read_log(path), summary, transcript


def run(
    output: Path = Path("out/demo"),
    seed: int = 1,
    tour_s: float = TOUR_S,
    guided_s: float = GUIDED_S,
    setup: str = "gy87",
    firmware: Path | None = None,
    say: Callable[[str], None] | None = None,
) -> BoardDemo:
    """Runs the whole demonstration (about a minute of wall time for the defaults)."""
    started = time.monotonic()
    tell = say if say is not None else (lambda text: None)
    output.mkdir(parents=True, exist_ok=True)
    eeprom = output / "board.eeprom"
    eeprom.unlink(missing_ok=True)  # a new board: its EEPROM erased
    for stale in ("calibration.json", "calibration.h", "calibration.txt"):
        (output / stale).unlink(missing_ok=True)
    place = place_at(*DEFAULT_PLACE)
    tell(f"1. A new board boots and does a {tour_s:g} s compass tour, uncalibrated")
    before, first, transcript = _tour(output, "tour-before", seed, setup, eeprom, firmware, tour_s)
    for line in transcript:
        if line.kind in ("HELLO", "INFO", "WARN", "ERR", "CAP"):
            tell(f"   board: {line.text}")
    tell("2. Guided calibration over serial (laban calibrate --port): still, faces and corners, tumble")
    options = {"scenario": "guided", "seed": seed, "duration": guided_s, "setup": setup, "eeprom": eeprom}
    with open_port("sim", firmware=firmware, **options) as port:  # type: ignore[arg-type]
        session = InPlaceCalibration(port, output / "calibration.log.csv", place, max_seconds=guided_s)

        def save(calibration: Calibration) -> Calibration:
            return save_calibration(calibration, output / "calibration.json")[0]

        shown: list[Step] = []

        def show(step: Step) -> None:  # the guidance, live, whenever it asks for something else
            if not shown or changed_step(shown[-1], step):
                shown.append(step)
                tell(f"   {step.line()}")

        outcome = session.run(show=show, save=save)
    tell(f"3. The board powered off and on, the same {tour_s:g} s tour with its calibration from EEPROM")
    after, second, _ = _tour(output, "tour-after", seed, setup, eeprom, firmware, tour_s)
    board_rows = [
        _board_errors("board (firmware), uncalibrated", before),
        _board_errors("board (firmware), calibrated in place", after),
    ]
    host_rows = _host_rows(after, outcome)
    demo = BoardDemo(
        output,
        place.description,
        transcript,
        outcome,
        before,
        after,
        board_rows,
        host_rows,
        [first, outcome.recording, second],
    )
    demo.figures = _figures(demo)
    demo.wall_s = time.monotonic() - started
    demo.report_path = write_html(demo)
    return demo


def _host_rows(log: Log, outcome: InPlaceOutcome) -> list[AngleErrors]:
    """laban.demo's comparisons on the board's recorded samples: calibrated, then not."""
    assert outcome.calibration is not None and log.truth is not None
    calibration = outcome.calibration
    declination = float(calibration.declination_deg or 0.0)
    keep = log.t >= log.t[0] + BOARD_START_UP_S - START_UP_S  # demo's rows leave out START_UP_S more
    trimmed = Log(
        t=log.t[keep], gyr=log.gyr[keep], acc=log.acc[keep], mag=None if log.mag is None else log.mag[keep],
        truth=log.truth[keep], meta=log.meta,
    )  # fmt: skip
    corrected = calibration.apply(trimmed)
    truth = euler_from_quaternion(trimmed.truth)  # type: ignore[arg-type]
    return (
        _formula_rows(corrected, truth, declination, "")
        + _estimator_rows(corrected, _estimates(corrected, declination), truth, "")
        + _formula_rows(trimmed, truth, declination, ", uncalibrated")[:1]
        + _estimator_rows(trimmed, _estimates(trimmed, declination), truth, ", uncalibrated")
    )


def _figures(demo: BoardDemo) -> list[Path]:
    out = demo.output
    written = []
    result = demo.calibration.result
    raw = read_log(demo.calibration.log).mag
    if result is not None and result.mag is not None and raw is not None:
        figure = plots.plot_magnetometer_fit(
            raw, result.mag, "guided tumble on the board: magnetometer before and after"
        )
        written.append(plots.save(figure, out / "calibration.png"))
    # The rows the table scores, each log against its own truth: the legend's RMS is the table's.
    headings = {}
    for name, log in (("board, uncalibrated", demo.before), ("board, calibrated in place", demo.after)):
        shown = _board_scored(log)
        truth = euler_from_quaternion(np.asarray(log.truth)[shown])[:, 2]
        headings[name] = (log.t[shown] - log.t[0], np.asarray(log.euler)[shown, 2], truth)
    figure = plots.plot_headings(headings, "compass tour on the board: its heading against the truth")
    written.append(plots.save(figure, out / "tour-heading.png"))
    return written


def _table(rows: list[AngleErrors]) -> list[tuple[str, float, float, float, float]]:
    table = []
    for row in rows:
        roll, pitch, heading = (float(x) for x in row.rms())
        table.append((row.name, roll, pitch, heading, float(row.maximum()[2])))
    return table


def summary(demo: BoardDemo) -> str:
    """The plain-text report the command prints."""
    outcome = demo.calibration
    result = outcome.result
    upload = outcome.upload
    assert result is not None and upload is not None and outcome.after_reset is not None
    lines = [f"Board: real firmware on a simulated ATmega328P, virtual GY-87; {demo.place}", ""]
    lines += [f"   board: {line.text}" for line in demo.transcript if line.kind in ("HELLO", "INFO", "WARN", "CAP")]
    lines += ["", "Calibration in place (recorded over serial):", *("   " + s for s in report(result).splitlines())]
    lines += [
        "",
        f"Upload: {upload.acks + 1} acknowledged pieces; fingerprint host {upload.fingerprint:04X}, board's answer "
        f"{upload.answered:04X}, read back {upload.stored.crc:04X}, after a reset {outcome.after_reset.crc:04X}: "
        + ("verified bit for bit" if outcome.verified else "NOT VERIFIED"),
        "",
        f"Compass tour, {demo.after.t[-1] - demo.after.t[0]:.0f} s at {demo.after.meta.get('rate_hz')} Hz, errors "
        "against the truth, degrees",
        f"   {'method':<66} {'roll':>6} {'pitch':>6} {'heading':>8} {'max':>7}",
        f"   {'':<66} {'RMS':>6} {'RMS':>6} {'RMS':>8} {'heading':>7}",
    ]
    for name, roll, pitch, heading, worst in _table(demo.board_rows + demo.host_rows):
        lines.append(f"   {name:<66} {roll:>6.2f} {pitch:>6.2f} {heading:>8.2f} {worst:>7.2f}")
    before, after = (row.rms()[2] for row in demo.board_rows)
    lines += [
        "",
        f"Summary: the board's heading error {before:.2f}° RMS before calibration, {after:.2f}° after "
        f"({before / after:.0f} times smaller); wall time {demo.wall_s:.0f} s",
    ]
    if demo.report_path is not None:
        lines.append(f"Report: {demo.report_path} (plots: {', '.join(str(p) for p in demo.figures)})")
    return "\n".join(lines)


def write_html(demo: BoardDemo) -> Path:
    """index.html: one self-contained page (the images inlined) with the board's words,
    the calibration's figures, the upload's check, the errors table and the plots."""
    path = demo.output / "index.html"
    demo.report_path = path
    text = summary(demo)
    images = "".join(
        f'<figure><img alt="{html.escape(p.stem)}" src="data:image/png;base64,'
        f'{base64.b64encode(p.read_bytes()).decode("ascii")}"><figcaption>{html.escape(p.name)}</figcaption></figure>'
        for p in demo.figures
    )
    rows = "".join(
        f"<tr><td>{html.escape(name)}</td><td>{roll:.2f}</td><td>{pitch:.2f}</td><td>{heading:.2f}</td>"
        f"<td>{worst:.2f}</td></tr>"
        for name, roll, pitch, heading, worst in _table(demo.board_rows + demo.host_rows)
    )
    board = "\n".join(line.text for line in demo.transcript if line.kind in ("HELLO", "INFO", "WARN", "CAP"))
    result = demo.calibration.result
    page = f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>Laban demo</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em}}
pre{{background:#f4f4f4;padding:1em;overflow-x:auto}}table{{border-collapse:collapse}}
td,th{{border:1px solid #ccc;padding:.3em .6em;text-align:right}}td:first-child{{text-align:left}}
img{{max-width:100%}}</style></head><body>
<h1>Laban demo: the real firmware on a simulated board</h1>
<p>{html.escape(demo.place)}. Wall time {demo.wall_s:.0f} s.</p>
<h2>The board at boot</h2><pre>{html.escape(board)}</pre>
<h2>Calibration in place</h2><pre>{html.escape(report(result) if result is not None else "")}</pre>
<h2>Compass tour: errors against the truth (degrees)</h2>
<table><tr><th>method</th><th>roll RMS</th><th>pitch RMS</th><th>heading RMS</th><th>max heading</th></tr>
{rows}</table>
<h2>Plots</h2>{images}
<h2>The whole report</h2><pre>{html.escape(text)}</pre>
</body></html>
"""
    path.write_text(page, encoding="utf-8")
    return path
