"""Commands that run the estimators: ``replay`` a log, ``evaluate`` against truth."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import click

from ..estimators import FILTERS
from .common import date_check, finite, friendly_errors, main, output_option, require_whole_place

filter_choice = click.Choice(list(FILTERS))


def declination_options(command: Any) -> Any:
    for option in reversed(
        [
            click.option("--declination", **finite(-180, 180), help="Declination, degrees east."),
            click.option("--lat", "latitude", **finite(-90, 90), help="Latitude for the WMM, degrees (with --lon)."),
            click.option(
                "--lon", "longitude", **finite(-180, 360), help="Longitude for the WMM, degrees (with --lat)."
            ),
            click.option(
                "--date", "date", **date_check, help="Date for the WMM, YYYY-MM-DD (default: the log's, else today)."
            ),
        ]
    ):
        command = option(command)
    return command


force_option = click.option(
    "--force", is_flag=True, help="Apply --cal even to a log whose metadata says it is calibrated."
)


cal_option = click.option(
    "--cal",
    "calibration_file",
    type=click.Path(exists=True, dir_okay=False, path_type=Path),
    help="Calibration from `laban calibrate` (CAL.json), applied before estimating.",
)


def _prepare(
    log_file: Path,
    calibration_file: Path | None,
    declination: float | None,
    latitude: float | None,
    longitude: float | None,
    date: str | None,
) -> tuple[Any, Any, Any]:
    from ..calibration.calfile import Calibration
    from ..logfile import read_log
    from ..replay import declination_for

    require_whole_place(latitude, longitude)
    if declination is not None and latitude is not None:
        raise click.UsageError("give either --declination or --lat/--lon, not both")
    calibration = Calibration.read(calibration_file) if calibration_file is not None else None
    log = read_log(log_file)
    chosen = declination_for(log, declination, latitude, longitude, date, calibration)
    return log, calibration, chosen


@main.command()
@click.argument("log_file", type=click.Path(exists=True, dir_okay=False, path_type=Path))
@output_option("Output log (default LOG.FILTER.csv).")
@click.option("--filter", "filter_name", type=filter_choice, default="laban", show_default=True, help="Estimator.")
@cal_option
@force_option
@declination_options
@friendly_errors
def replay(
    log_file: Path,
    output: Path | None,
    filter_name: str,
    calibration_file: Path | None,
    force: bool,
    declination: float | None,
    latitude: float | None,
    longitude: float | None,
    date: str | None,
) -> None:
    """Runs an estimator over LOG and writes LOG's columns plus qw qx qy qz (body → NWU)
    and roll pitch heading (degrees).

    \b
    --filter laban   quaternion estimator with bias, disturbance and acceleration handling (default)
    --filter smooth  offline: uses the whole recording, forward and backward
    --filter seed    the seed document's three kalman2 filters (for comparison)

    Heading is true when a declination is known (--declination, --lat/--lon, the
    calibration file's place or the log's), else magnetic.
    """
    from ..logfile import write_log
    from ..outputs import check_output
    from ..replay import replay as replay_log

    output = output if output is not None else log_file.with_name(f"{log_file.stem}.{filter_name}.csv")
    check_output(output, [log_file, calibration_file])
    log, calibration, chosen = _prepare(log_file, calibration_file, declination, latitude, longitude, date)
    result = replay_log(log, filter_name, calibration=calibration, declination=chosen, force=force)
    write_log(output, result)
    click.echo(f"declination {chosen.degrees:+.3f}° ({chosen.source})")
    click.echo(f"wrote {output} ({len(result)} samples, filter {filter_name})")


@main.command()
@click.argument("log_file", required=False, type=click.Path(exists=True, dir_okay=False, path_type=Path))
@click.option(
    "--broad",
    "broad_dir",
    type=click.Path(exists=True, file_okay=False, path_type=Path),
    help="Evaluate on the BROAD benchmark's trials in this directory instead of one log.",
)
@click.option("--filter", "filters", type=filter_choice, multiple=True, help="Estimator (repeatable; default all).")
@cal_option
@force_option
@declination_options
@click.option("--json", "as_json", is_flag=True, help="Print the figures as JSON (the table goes to stderr).")
@output_option("Also write the figures as JSON to this file.")
@click.option(
    "--plot",
    "plot_file",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Error traces (one log) or group bars (BROAD).",
)
@friendly_errors
def evaluate(
    log_file: Path | None,
    broad_dir: Path | None,
    filters: tuple[str, ...],
    calibration_file: Path | None,
    force: bool,
    declination: float | None,
    latitude: float | None,
    longitude: float | None,
    date: str | None,
    as_json: bool,
    output: Path | None,
    plot_file: Path | None,
) -> None:
    """Orientation error against ground truth: RMSE of the total, heading and
    inclination error (BROAD's metric, degrees) of each estimator.

    \b
    laban evaluate LOG            a log with truth columns (laban simulate, laban import broad)
    laban evaluate --broad DIR    every BROAD trial in DIR: per trial, per group, mean

    A log's `movement` column, when present, selects the samples that count.
    --json prints the figures as JSON (as `laban declination --json` does), -o FILE
    writes them to FILE.
    """
    from ..outputs import check_outputs

    chosen_filters = filters or FILTERS
    json_file = output

    def say(text: str) -> None:
        click.echo(text, err=as_json)

    if (log_file is None) == (broad_dir is None):
        raise click.UsageError("give either LOG_FILE or --broad DIR")
    check_outputs([json_file, plot_file], [log_file, calibration_file, broad_dir])
    if broad_dir is not None:
        given = [
            name
            for name, value in (("--cal", calibration_file), ("--declination", declination), ("--lat", latitude),
                                ("--lon", longitude), ("--date", date))
            if value is not None
        ]  # fmt: skip
        if given:
            raise click.UsageError(
                f"{', '.join(given)} cannot be used with --broad: BROAD's trials are calibrated by their authors "
                "and their truth is aligned to magnetic north (no declination); drop them"
            )
        from ..evaluation.broad_run import evaluate_trials

        report = evaluate_trials(broad_dir, chosen_filters, progress=True)
        say(report.text())
        payload: dict[str, Any] = report.as_json()
        if plot_file is not None:
            from .. import plots

            say(f"wrote {plots.save(plots.plot_group_bars(report.groups, 'BROAD: mean RMSE per group'), plot_file)}")
    else:
        assert log_file is not None
        from ..evaluation.logs import log_errors
        from ..evaluation.report import summary_dict, table
        from ..replay import run_estimator

        log, calibration, chosen = _prepare(log_file, calibration_file, declination, latitude, longitude, date)
        say(f"declination {chosen.degrees:+.3f}° ({chosen.source})")
        summaries = {}
        series = {}
        for name in chosen_filters:
            _, result = run_estimator(log, name, calibration=calibration, declination=chosen.degrees, force=force)
            series[name], summaries[name] = log_errors(log, result.quaternions)
        say(table({log_file.name: summaries}, "log"))
        scored = next(iter(summaries.values())).samples
        say(f"scored {scored} of {len(log)} samples (the first second, the estimators' start-up, left out)")
        payload = {
            "log": str(log_file),
            "declination_deg": chosen.degrees,
            "filters": {name: summary_dict(s) for name, s in summaries.items()},
        }
        if plot_file is not None:
            from .. import plots

            figure = plots.plot_errors(log.t, series, f"{log_file.name}: error against truth")
            say(f"wrote {plots.save(figure, plot_file)}")
    if json_file is not None:
        from ..outputs import write_text

        write_text(json_file, json.dumps(payload, indent=2) + "\n")
        say(f"wrote {json_file}")
    if as_json:
        click.echo(json.dumps(payload, indent=2))
