"""The ``calibrate`` commands."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from .board_calibration import with_board_options
from .common import finite, friendly_errors, main, output_option, require_whole_place, with_place

if TYPE_CHECKING:
    from ..calibration import Calibration as CalibrationType


@main.group(invoke_without_command=True)
@with_board_options
@with_place("--port sim: the twin's place (Hanoi); a board: none, give it or --field-ut")
@click.pass_context
@friendly_errors
def calibrate(ctx: click.Context, /, port: str | None, **options: Any) -> None:
    """Calibrates the gyroscope, accelerometer and magnetometer, of a board in place or from a log.

    \b
    laban calibrate --port PORT [--lat --lon --date] [-o CAL.json]
                                guided, on the board: still, faces, tumble; the fit;
                                the upload to its EEPROM, read back bit for bit
    laban calibrate --port sim  the same on the simulated board (its twin does the motions)
    laban calibrate gyro LOG    bias from a still period (found, not assumed)
    laban calibrate accel LOG   offset, scale, misalignment from still orientations
    laban calibrate mag LOG     hard and soft iron, m_c = A (m - b), at the local field
    laban calibrate all LOG     all three from one recording (still, then orientations)

    Each writes CAL.json (merged into it if it exists), CAL.h (constants for a
    sketch) and CAL.txt (the line the firmware's calibration upload takes), and
    prints the figures that say whether to trust the fit. A fit that cannot be
    trusted is refused with the reason and what to do.

    With --port the session tells what to do as it records (how long still, which
    face next, where to turn for the magnetometer's coverage), stops when there is
    enough, fits, writes the files, uploads the calibration in acknowledged pieces,
    checks the board's fingerprint of it against the host's, resets the board and
    checks again.
    """
    if ctx.invoked_subcommand is not None:
        if port is not None:
            raise click.UsageError("--port calibrates a board in place: give it without gyro, accel, mag or all")
        return
    if port is None:
        click.echo(ctx.get_help())
        return
    from .board_calibration import calibrate_board

    calibrate_board(port, **options)


def _calibrate(
    sensors: tuple[str, ...],
    log_file: Path,
    output: Path | None,
    latitude: float | None = None,
    longitude: float | None = None,
    altitude_km: float | None = None,
    date: str | None = None,
    field_ut: float | None = None,
    method: str = "ellipsoid",
    plot_file: Path | None = None,
) -> None:
    from ..calibration import calibrate_log, report, resolve_place
    from ..logfile import read_log
    from ..outputs import check_outputs

    require_whole_place(latitude, longitude)
    from ..calibration import calibration_files

    output, header, line = calibration_files(output if output is not None else log_file.with_suffix(".cal.json"))
    check_outputs([output, header, line, plot_file], [log_file])
    log = read_log(log_file)
    place = resolve_place(log, latitude, longitude, altitude_km, date, field_ut)
    # `calibrate all` keeps the parts that work when one is refused (and says which).
    result = calibrate_log(
        log, sensors, place, accel_method=method, source=log_file.name, keep_going=len(sensors) > 1, progress=True
    )
    click.echo(report(result))
    write_files(result.calibration, output, sensors)
    if plot_file is not None and "mag" not in result.refused:
        if result.mag is None or log.mag is None:
            raise click.ClickException("--plot draws the magnetometer fit: calibrate mag (or all) to use it")
        from .. import plots

        figure = plots.plot_magnetometer_fit(log.mag, result.mag, f"{log_file.name}: magnetometer calibration")
        click.echo(f"wrote {plots.save(figure, plot_file)}")
    if result.refused:
        written = ", ".join(s for s in sensors if s not in result.refused)
        raise click.ClickException(
            f"{', '.join(result.refused)} not calibrated (the reason is printed above); {written} written to "
            f"{output}: record again for the missing part and run `laban calibrate {next(iter(result.refused))}`"
        )


field_option = click.option("--field-ut", **finite(1.0, 100.0), help="Local field strength, µT (instead of the WMM).")
method_option = click.option(
    "--method",
    type=click.Choice(["ellipsoid", "six-position"]),
    default="ellipsoid",
    show_default=True,
    help="Accelerometer method.",
)
plot_option = click.option(
    "--plot",
    "plot_file",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Magnetometer fit figure (PNG/SVG/PDF).",
)


def write_files(calibration: CalibrationType, output: Path, sensors: tuple[str, ...]) -> CalibrationType:
    """CAL.json (merged), CAL.h and CAL.txt, said so; refused (nothing written) when the
    board would refuse the calibration."""
    from ..calibration import save_calibration

    calibration, paths, merged = save_calibration(calibration, output)
    if merged:
        click.echo(f"updated {', '.join(sensors)} in {output}")
    click.echo(f"wrote {', '.join(str(p) for p in paths[:-1])} and {paths[-1]}")
    return calibration


def calibrate_command(sensors: tuple[str, ...], name: str, summary: str) -> None:
    """`laban calibrate NAME`, with only the options that apply to `sensors`: the place
    for the accelerometer (gravity) and the magnetometer (field), --field-ut and --plot
    for the magnetometer, --method for the accelerometer."""

    def command(log_file: Path, output: Path | None, **options: Any) -> None:
        _calibrate(sensors, log_file, output, **options)

    decorated: Any = friendly_errors(command)
    if "mag" in sensors:
        decorated = plot_option(field_option(decorated))
    if "accel" in sensors:
        decorated = method_option(decorated)
    if "accel" in sensors or "mag" in sensors:
        decorated = with_place("the log's place and date")(decorated)
    decorated = output_option("Calibration file (default LOG.cal.json); CAL.h and CAL.txt are written beside it.")(
        decorated
    )
    decorated = click.argument("log_file", type=click.Path(exists=True, dir_okay=False, path_type=Path))(decorated)
    calibrate.command(name=name, help=summary)(decorated)


calibrate_command(
    ("gyro",),
    "gyro",
    """Gyroscope bias from the longest still period of LOG (at least 2 s).

    Stillness is detected (the readings' spread and the gravity direction), not
    assumed; a log in which the sensor never rests, or rests while turning steadily
    (seen by the magnetometer), is refused. The die temperature is recorded with it.""",
)
calibrate_command(
    ("accel",),
    "accel",
    """Accelerometer offset and scale from orientations held still.

    --method ellipsoid (default): offset, scale and misalignment from 9 or more still
    orientations (every face up, and tilted between), fitted to the local gravity.
    --method six-position: offset and scale per axis from each face held up in turn;
    missing faces are named.""",
)
calibrate_command(
    ("mag",),
    "mag",
    """Magnetometer hard iron b and soft iron A (m_c = A (m - b)) from LOG.

    Turn the sensor slowly through every orientation while recording. The fit
    (Li & Griffiths's ellipsoid, refined geometrically, outliers rejected) is scaled
    to the World Magnetic Model's field strength at the place and date (from the
    log's metadata or --lat/--lon/--date), or to --field-ut. Printed: spread of |m_c|,
    coverage of directions (and which sides to turn toward the field), condition,
    outliers, and the dip angle measured against the WMM inclination.""",
)
calibrate_command(
    ("gyro", "accel", "mag"),
    "all",
    """Gyroscope, accelerometer and magnetometer from one recording: keep the sensor
    still for 5 s, then hold it still for 3 s in a dozen orientations, turning it
    slowly between them (`laban simulate calibration` makes such a recording).""",
)
