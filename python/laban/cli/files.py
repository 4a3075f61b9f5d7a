"""Commands on files: importing public recordings, plotting, applying a calibration."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from .common import friendly_errors, main, output_option


@main.group(name="import")
def import_group() -> None:
    """Converts public recordings into Laban logs (units, frames, metadata)."""


def _import_output(source: Path, output: Path | None) -> Path:
    """The output (default NAME.csv here), refused before any work if it is the source."""
    from ..outputs import check_output

    return check_output(output if output is not None else Path(source.stem + ".csv"), [source])


def _write_imported(log: Any, output: Path) -> None:
    from ..logfile import write_log

    write_log(output, log)
    extra = ", truth" if log.truth is not None else ""
    click.echo(f"wrote {output} ({len(log)} samples, {log.rate_hz:.6g} Hz{extra})")


import_output = output_option("Log file (default: NAME.csv here).")


@import_group.command("broad")
@click.argument("file", type=click.Path(exists=True, dir_okay=False, path_type=Path))
@import_output
@friendly_errors
def import_broad(file: Path, output: Path | None) -> None:
    """A BROAD benchmark trial (.mat): IMU data with optical ground truth.

    Accelerometer m/s², gyroscope rad/s and magnetometer µT are kept; the optical
    quaternions (ENU) become body → North-West-Up truth columns (NaN rows where the
    markers were not seen); `movement` marks the samples the benchmark counts.
    BROAD: Laidig et al., Data 6(7), 2021, CC BY 4.0.
    """
    from ..importers import import_broad as convert

    target = _import_output(file, output)
    _write_imported(convert(file), target)


@import_group.command("fusion-csv")
@click.argument("file", type=click.Path(exists=True, dir_okay=False, path_type=Path))
@import_output
@friendly_errors
def import_fusion(file: Path, output: Path | None) -> None:
    """Fusion's example CSV (time s, gyroscope °/s, accelerometer g, magnetometer µT)."""
    from ..importers import import_fusion_csv as convert

    target = _import_output(file, output)
    _write_imported(convert(file), target)


@import_group.command("sunsided")
@click.argument("directory", type=click.Path(exists=True, file_okay=False, path_type=Path))
@import_output
@friendly_errors
def import_sunsided(directory: Path, output: Path | None) -> None:
    """One motion folder of the sunsided/sensor-fusion MPU6050 + HMC5883L set 1.

    Reads mpu6050_accelerometer.mat (g), mpu6050_gyroscope.mat (°/s),
    hmc5883l_compass.mat (gauss, 75 Hz) and mpu6050_temperature.mat (HDF5); negates
    the accelerometer and gyroscope X axes (the set's documented sign flip); puts each
    magnetometer sample on the next IMU row.
    """
    from ..importers import import_sunsided as convert

    target = _import_output(directory, output)
    _write_imported(convert(directory), target)


def _time_offset(value: str) -> str | float:
    if value in ("file", "gyro"):
        return value
    try:
        return float(value)
    except ValueError:
        raise click.BadParameter(f"{value!r}: give file, gyro or a number of seconds") from None


@import_group.command("tyrex")
@click.argument("trial_dir", type=click.Path(exists=True, file_okay=False, path_type=Path))
@import_output
@click.option(
    "--qualisys",
    type=click.Path(exists=True, dir_okay=False, path_type=Path),
    help="The trial's motion capture (default: ROOT/qualisys/TRIAL.mat, ROOT being TRIAL_DIR/../..).",
)
@click.option("--day", help="Calibration day, e.g. d2 (default: the trial's loadTest line in AttitudeBenchmarks.m).")
@click.option(
    "--benchmark-code",
    type=click.Path(dir_okay=False, path_type=Path),
    help="The authors' AttitudeBenchmarks.m (default: ROOT/src/Benchmark/AttitudeBenchmarks.m).",
)
@click.option(
    "--phone-calibration",
    is_flag=True,
    help="Use the phone's own bias and hard-iron estimates (iOS: its calibrated field, the gyroscope as measured).",
)
@click.option(
    "--time-offset",
    default="file",
    show_default=True,
    help="Phone → motion-capture time: file (timeAlignment.txt), gyro (where the rates agree best) or seconds.",
)
@friendly_errors
def import_tyrex(
    trial_dir: Path,
    output: Path | None,
    qualisys: Path | None,
    day: str | None,
    benchmark_code: Path | None,
    phone_calibration: bool,
    time_offset: str,
) -> None:
    """A trial of the smartphone benchmark (Michel et al., PerCom 2017, CeCILL 2.1).

    TRIAL_DIR is ROOT/android/<Person>_Nexus5_<Dist|NoDist>_<Motion> or
    ROOT/ios/<Person>_<iPhone4S|iPhone5>_...: record.properties makes it Android,
    description.txt iOS (accelerometer in g with Apple's sign, turned into m/s² of
    specific force; time stamps since boot, minus its BootTime). The rows are the
    gyroscope's samples with their real phone times; the gyroscope and magnetometer are
    calibrated as the authors do it (bias from the day's calib_gyr recording, hard and
    soft iron from its calib_mag tumble, by Laban's own fits; the phone's own estimates,
    with a warning, when those cannot be used), the accelerometer raw, the magnetometer
    on the rows that got a new sample. The truth (phone → North-West-Up, magnetic north)
    is the motion capture shifted by the time offset and interpolated by slerp, with two
    rotations fitted to the trial applied: phone → rigid body (gyroscope against the
    capture's body rates) and room → Earth (gravity's mean direction, the field's robust
    mean heading); empty where the rigid body was not tracked. `movement` marks the rows
    the authors score. A trial whose accelerometer does not read +g upward in m/s² in the
    frame the gyroscope and the magnetometer share is refused. Prints one line: samples,
    rate, calibration, the rotations and the check of the time alignment against the
    gyroscope.
    """
    from ..logfile import write_log
    from ..outputs import check_output
    from ..tyrex import import_tyrex as convert

    target = check_output(output if output is not None else Path(trial_dir.name + ".csv"), [trial_dir, qualisys])
    result = convert(
        trial_dir,
        qualisys=qualisys,
        day=day,
        benchmark_code=benchmark_code,
        phone_calibration_only=phone_calibration,
        time_offset=_time_offset(time_offset),
    )
    check_output(target, result.inputs)
    write_log(target, result.log)
    click.echo(f"wrote {target}: {result.summary()}")


@main.command()
@click.argument("log_file", type=click.Path(exists=True, dir_okay=False, path_type=Path))
@output_option("Image file (.png, .svg, .pdf).", required=True)
@click.option("--mag", is_flag=True, help="Magnetometer cloud in the XY, YZ and XZ planes instead of traces.")
@friendly_errors
def plot(log_file: Path, output: Path, mag: bool) -> None:
    """Plots a log: sensor traces and true/estimated angles, or the magnetometer cloud.

    Traces: accelerometer (m/s²), gyroscope (°/s), magnetometer (µT) against time,
    then roll, pitch and heading (degrees) of the truth and of the estimate where the
    log has them. With --mag: the three projections of the magnetometer readings, as
    in the seed's figures 7-8. The format follows the suffix (.png, .svg, .pdf).
    """
    from .. import plots
    from ..logfile import read_log
    from ..outputs import check_output

    check_output(output, [log_file])
    log = read_log(log_file)
    figure = plots.plot_magnetometer(log) if mag else plots.plot_traces(log)
    click.echo(f"wrote {plots.save(figure, output)}")


@main.command()
@click.argument("calibration_file", type=click.Path(exists=True, dir_okay=False, path_type=Path))
@click.argument("log_file", type=click.Path(exists=True, dir_okay=False, path_type=Path))
@output_option("Calibrated log.", required=True)
@click.option("--force", is_flag=True, help="Apply even to a log whose metadata says it is calibrated.")
@friendly_errors
def apply(calibration_file: Path, log_file: Path, output: Path, force: bool) -> None:
    """Writes LOG with CAL.json applied: gyro bias removed, accelerometer and
    magnetometer corrected (out = matrix (in - offset)), by the C core.

    A log whose metadata says a sensor is calibrated already is refused (correcting
    twice gives wrong headings) unless --force."""
    from ..calibration import Calibration
    from ..logfile import read_log, write_log
    from ..outputs import check_output

    check_output(output, [calibration_file, log_file])
    calibration = Calibration.read(calibration_file)
    calibrated = calibration.apply(read_log(log_file), calibration_file.name, force=force)
    write_log(output, calibrated)
    click.echo(f"wrote {output} ({calibrated.meta['calibrated']} calibrated)")
