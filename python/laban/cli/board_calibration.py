"""``laban calibrate --port PORT``: the guided in-place calibration of a board.

The options live on the ``calibrate`` group (cli/calibration.py), which runs this when
no subcommand is given, so that the command reads as the issue and the docs spell it.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import click

from . import board_options as board

F = TypeVar("F", bound=Callable[..., Any])

board_options = [
    click.option(
        "--port", help="Calibrate a board in place: its serial port (/dev/ttyUSB0, COM3), or sim: the simulated board."
    ),
    click.option("--baud", default=115200, show_default=True, type=int, help="--port: the port's baud rate."),
    click.option(
        "-o",
        "--output",
        type=click.Path(dir_okay=False, path_type=Path),
        help="--port: the calibration file (default calibration.json; .h and .txt beside it).",
    ),
    click.option(
        "--log",
        "log_file",
        type=click.Path(dir_okay=False, path_type=Path),
        help="--port: where the recording goes (default OUTPUT's name with .log.csv).",
    ),
    click.option(
        "--duration",
        type=click.FloatRange(min=20.0),
        help="--port: the longest recording, s (default 180; sim: 80, the twin's session).",
    ),
    click.option(
        "--field-ut",
        "field_ut",
        type=click.FloatRange(min=1.0, max=100.0),
        help="--port: the local field strength, µT (instead of the WMM at --lat/--lon).",
    ),
    board.setup,
    click.option("--seed", default=1, show_default=True, type=int, help="sim: the twin's seed (its board's errors)."),
    click.option("--eeprom", type=click.Path(dir_okay=False, path_type=Path), help="sim: the board's EEPROM file."),
    board.firmware,
]


def with_board_options(command: F) -> F:
    for option in reversed(board_options):
        command = option(command)
    return command


def calibrate_board(
    port: str,
    baud: int,
    output: Path | None,
    log_file: Path | None,
    duration: float | None,
    latitude: float | None,
    longitude: float | None,
    altitude_km: float | None,
    date: str | None,
    field_ut: float | None,
    setup: str,
    seed: int,
    eeprom: Path | None,
    firmware: Path | None,
) -> None:
    """Guides, records, fits, writes the files, uploads and verifies (InPlaceCalibration)."""
    from tqdm import tqdm

    from ..calibration import CalibrationError, place_at, report
    from ..calibration.guidance import Step
    from ..firmware.inplace import InPlaceCalibration, changed_step
    from ..firmware.recorder import RecordError, open_port
    from ..firmware.upload import UploadError
    from ..twin import DEFAULT_PLACE
    from .calibration import write_files
    from .common import require_whole_place

    simulated = port == "sim"
    require_whole_place(latitude, longitude)
    if simulated and latitude is None:  # the twin's place
        latitude, longitude = DEFAULT_PLACE[0], DEFAULT_PLACE[1]
        altitude_km = DEFAULT_PLACE[2] if altitude_km is None else altitude_km
    if latitude is None and field_ut is None:
        raise click.ClickException(
            "the fit needs the local field: give --lat and --lon (and --date; the World Magnetic Model gives the "
            "field and the declination) or --field-ut F"
        )
    place = place_at(latitude, longitude, altitude_km or 0.0, date, field_ut)
    output = output if output is not None else Path("calibration.json")
    log_file = log_file if log_file is not None else output.with_name(output.name.removesuffix(".json") + ".log.csv")
    seconds = duration if duration is not None else (80.0 if simulated else 180.0)
    click.echo(
        "Calibrating in place: keep the board still, then hold it with each face and each corner up, then tumble "
        f"it slowly; recording to {log_file} (at most {seconds:g} s)"
    )
    bar = tqdm(total=100, unit="%", desc="still", disable=None, leave=False, bar_format="{desc} {bar} {postfix}")
    said: list[Step] = []

    def show(step: Step) -> None:
        bar.set_description_str(f"{step.stage:>6}")
        bar.n = round(100 * step.progress)
        bar.set_postfix_str(
            f"still {step.still_s:.1f} s, faces {len(step.faces)}/6, orientations {step.orientations}, "
            f"coverage {step.coverage_percent:.0f} %",
            refresh=True,
        )
        if not said or changed_step(said[-1], step):
            said.append(step)
            bar.write(f"{step.stage}: {step.message} (coverage {step.coverage_percent:.0f} %)")

    def save(calibration: Any) -> Any:
        bar.close()
        return write_files(calibration, output, ("gyro", "accel", "mag"))

    try:
        options: dict[str, Any] = {"scenario": "guided", "seed": seed, "duration": seconds, "setup": setup}
        with open_port(port, baud, firmware=firmware, eeprom=eeprom, **options) as opened:
            session = InPlaceCalibration(opened, log_file, place, max_seconds=seconds)
            try:
                outcome = session.run(show=show, save=save, report=lambda result: click.echo(report(result)))
            finally:
                bar.close()
                click.echo(session.outcome.recording.report())
    except CalibrationError as error:
        raise click.ClickException(f"{error} (the recording is kept in {log_file})") from None
    except (RecordError, UploadError) as error:
        raise click.ClickException(str(error)) from None
    upload = outcome.upload
    assert upload is not None and outcome.after_reset is not None
    click.echo(
        f"uploaded in {upload.acks + 1} acknowledged pieces: the board's answer {upload.answered:04X}, read back "
        f"{upload.stored.crc:04X}, after a reset {outcome.after_reset.crc:04X}; the host's fingerprint "
        f"{upload.fingerprint:04X}: verified, bit for bit"
    )
