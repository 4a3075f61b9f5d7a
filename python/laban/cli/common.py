"""What every command shares: the group, error handling and the place options."""

from __future__ import annotations

import functools
import math
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import click

from .. import __version__

F = TypeVar("F", bound=Callable[..., Any])


def _show_warning(message: Warning | str, category: type[Warning], *args: object, **kwargs: object) -> None:
    click.secho(f"warning: {message}", fg="yellow", err=True)


def os_error_message(error: OSError) -> str:
    """One line for a failed file operation: the file, the reason and what to do (an
    error raised with its own message, no errno, already says them)."""
    if error.errno is None and error.args:
        return str(error)
    where = f"{error.filename}: " if error.filename is not None else ""
    reason = error.strerror or str(error)
    return f"{where}{reason}; check the path, its permissions and the free space, then run again"


def _debugging() -> bool:
    context = click.get_current_context(silent=True)
    return bool(context is not None and context.find_root().params.get("debug"))


def friendly_errors(command: F) -> F:
    """The error boundary of every command: the package's input errors (bad data, bad
    options, a file that cannot be read or written) become one clear line and exit
    status 1; `laban --debug COMMAND` shows the traceback instead."""

    @functools.wraps(command)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        from ..logfile import LogError

        with warnings.catch_warnings():
            # The package's warnings (a truncated log line, a date outside the WMM) are
            # printed once each, whatever filters the caller had set.
            warnings.simplefilter("default", UserWarning)
            warnings.showwarning = _show_warning
            try:
                return command(*args, **kwargs)
            except (LogError, ValueError) as error:
                if _debugging():
                    raise
                raise click.ClickException(str(error)) from error
            except OSError as error:
                if _debugging():
                    raise
                raise click.ClickException(os_error_message(error)) from error

    return wrapper  # type: ignore[return-value]


class LabanGroup(click.Group):
    """The root group: a file name no system can open (a NUL byte in it: click's Path
    type stats it while parsing, before any command's error boundary) is a usage error."""

    def invoke(self, ctx: click.Context) -> Any:
        try:
            return super().invoke(ctx)
        except ValueError as error:
            if "null byte" not in str(error):
                raise
            raise click.UsageError("a file name holds a NUL character, which no file system takes") from None


@click.group(cls=LabanGroup, context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100})
@click.version_option(__version__, "--version", "-V", prog_name="laban")
@click.option("--debug", is_flag=True, help="Show the traceback of an error instead of its one-line message.")
def main(debug: bool) -> None:
    """Laban: roll, pitch and a compass heading you can trust from an MPU6050 + HMC5883L.

    Every command runs the same C core as the firmware. Units: m/s², rad/s, µT,
    degrees; heading clockwise from north in [0, 360). Run `laban COMMAND --help`
    for each command.
    """


def output_option(help_text: str, *, required: bool = False, old: tuple[str, ...] = ()) -> Callable[[F], F]:
    """The `-o/--output FILE` option every command that writes a file has; `old` are
    earlier spellings, still accepted but not shown."""

    def decorate(command: F) -> F:
        command = click.option(
            "-o", "--output", "output", required=required, type=click.Path(dir_okay=False, path_type=Path),
            help=help_text,
        )(command)  # fmt: skip
        for spelling in old:
            command = click.option(spelling, "output", hidden=True, type=click.Path(path_type=Path))(command)
        return command

    return decorate


def _finite(ctx: click.Context, param: click.Parameter, value: float | None) -> float | None:
    if value is not None and not math.isfinite(value):
        raise click.BadParameter(f"{value} is not a finite number")
    return value


def finite(low: float, high: float) -> dict[str, Any]:
    """An option's type and check: a finite number in [low, high] (click's FloatRange
    alone lets nan through)."""
    return {"type": click.FloatRange(low, high), "callback": _finite}


def _date(ctx: click.Context, param: click.Parameter, value: str | None) -> str | None:
    from ..earth import resolve_date

    if value is not None:
        try:
            resolve_date(value)
        except (ValueError, OverflowError):
            raise click.BadParameter(
                f"{value!r} is not a date: write YYYY-MM-DD (e.g. 2026-12-14) or a decimal year"
            ) from None
    return value


#: A --date option's check: YYYY-MM-DD or a decimal year, refused when the option is read.
date_check: dict[str, Any] = {"callback": _date}


def with_place(default: str) -> Callable[[F], F]:
    """--lat, --lon, --alt-km and --date; `default` says what a command uses without them."""

    def decorate(command: F) -> F:
        for option in reversed(
            [
                click.option(
                    "--lat",
                    "latitude",
                    **finite(-90, 90),
                    help=f"Latitude, degrees north, with --lon (default: {default}).",
                ),
                click.option("--lon", "longitude", **finite(-180, 360), help="Longitude, degrees east, with --lat."),
                click.option("--alt-km", "altitude_km", **finite(-1, 850), help="Height above the ellipsoid, km."),
                click.option("--date", "date", **date_check, help="Date YYYY-MM-DD (default: the log's, else today)."),
            ]
        ):
            command = option(command)
        return command

    return decorate


def require_whole_place(latitude: float | None, longitude: float | None) -> None:
    """Refuses half a place: --lat without --lon or the reverse."""
    if (latitude is None) != (longitude is None):
        given, missing = ("--lat", "--lon") if longitude is None else ("--lon", "--lat")
        raise click.UsageError(f"{given} was given without {missing}: give both (or neither)")
