"""Commands that watch and program a board: `laban monitor` and `laban flash`."""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import click

from . import board_options as board
from .common import friendly_errors, main

if TYPE_CHECKING:
    from ..firmware.monitor import Monitor, MonitorState

#: sim: the twin's motion when monitor runs without --duration (then it holds still).
SIM_SECONDS = 60.0


@main.command()
@click.option("--port", required=True, help=board.PORT_HELP)
@board.baud
@board.rate
@board.out
@click.option(
    "--duration", type=click.FloatRange(min=0.1), help="Stop after this many seconds of samples and print the figures."
)
@click.option(
    "--once", is_flag=True, help="Print the figures once the sample rate is known (two STAT lines), then stop."
)
@board.reconnect
@board.setup
@board.scenario
@board.seed
@board.firmware
@friendly_errors
def monitor(
    port: str,
    baud: int,
    rate: float,
    out_rate: float,
    duration: float | None,
    once: bool,
    reconnect: float,
    setup: str,
    scenario: str,
    seed: int,
    firmware: Path | None,
) -> None:
    """Shows a board live: roll, pitch, heading, rates, the sample rate, lines lost and damaged.

    Waits for the board's banner (opening the port resets an Uno), puts it in raw
    mode and shows, updating in place: the board's own roll, pitch and heading
    (degrees), the gyroscope (°/s) and magnetometer (µT) as decoded by the C core,
    the sample rate on the board's clock, dropped lines (sequence gaps), corrupt
    lines (bad checksums, cut lines), the STAT counters, the calibration in use and
    the chips, ranges and rates of its CAP line. A port that goes away is waited for
    (--reconnect) and the board taken up again. Ctrl-C stops it and puts the board
    back in attitude mode. Without a terminal (a pipe), or with --once or
    --duration, it prints the figures as text. --port sim runs the real firmware in
    the simulated board (in real time on a terminal) and shows the twin's truth too.
    """
    from ..firmware.monitor import Monitor
    from ..firmware.protocol import command
    from ..firmware.recorder import RecordError, open_port

    live_display = sys.stdout.isatty() and not once
    sim_seconds = duration if duration is not None else SIM_SECONDS
    options = {"scenario": scenario, "seed": seed, "duration": sim_seconds, "setup": setup, "rate": rate}
    try:
        with open_port(port, baud, firmware=firmware, realtime=live_display, **options) as p:  # type: ignore[arg-type]
            watcher = Monitor(p, rate=rate, out=out_rate)
            watcher.start()
            stop: Callable[[MonitorState], bool] | None = (lambda s: s.stats >= 2 and s.attitudes > 0) if once else None
            try:
                if live_display:
                    state = _live(watcher, duration, stop, reconnect)
                else:
                    printed = [0]

                    def each_second(s: MonitorState) -> None:
                        if not once and duration is None and s.stats > printed[0]:
                            printed[0] = s.stats
                            click.echo("\n".join(s.summary()) + "\n")

                    state = watcher.run(duration, each_second, stop=stop, reconnect=reconnect)
            except KeyboardInterrupt:
                state = watcher.state
            finally:
                with contextlib.suppress(Exception):
                    p.send(command("MODE", "att"))
    except RecordError as error:
        raise click.ClickException(str(error)) from None
    click.echo("\n".join(state.summary()))


def _live(
    watcher: Monitor, duration: float | None, stop: Callable[[MonitorState], bool] | None, reconnect: float
) -> MonitorState:
    """The display: a rich table of the state's lines, redrawn in place."""
    from rich.console import Console
    from rich.live import Live
    from rich.table import Table

    def table(state: MonitorState) -> Table:
        view = Table(title=f"laban monitor {state.port}", show_header=False, expand=False)
        view.add_column(style="bold cyan")
        view.add_column()
        for line in state.summary():
            view.add_row(line[:10].strip(), line[10:])
        return view

    with Live(table(watcher.state), console=Console(), refresh_per_second=8, transient=True) as live:
        return watcher.run(duration, lambda state: live.update(table(state)), stop=stop, reconnect=reconnect)


@main.command()
@click.option("--port", required=True, help="Serial port of the Uno or Nano (/dev/ttyACM0, /dev/ttyUSB0, COM3).")
@click.option(
    "--baud",
    type=int,
    help="The bootloader's baud rate (default: 115200, the Uno's, then 57600, an old Nano's).",
)
@click.option("--dry-run", is_flag=True, help="Print the avrdude commands and do nothing.")
@click.option(
    "--firmware",
    type=click.Path(dir_okay=False, exists=True, path_type=Path),
    help="The image: an .elf (its .hex beside it) or a .hex (default: build the main sketch, as make firmware).",
)
@friendly_errors
def flash(port: str, baud: int | None, dry_run: bool, firmware: Path | None) -> None:
    """Builds the Laban firmware and flashes it with avrdude, then reads its banner back.

    Tries the Uno's bootloader at 115200 baud, then an old Nano's at 57600, and says
    which answered. When no bootloader answers but the Laban firmware does (the
    reset into the bootloader failed), it says so. After flashing it reports the
    firmware version and the chips the board found. A build over the Uno's flash is
    refused. --dry-run prints the exact avrdude commands (-c arduino -p atmega328p
    -P PORT -b BAUD -U flash:w:HEX:i) and flashes nothing.
    """
    from ..firmware import flash as flashing
    from ..firmware.sim import UNO_FLASH

    try:
        image = firmware if firmware is not None else flashing.build_firmware()
        plan = flashing.plan_flash(port, image, baud=baud, check_size=not dry_run)
        if dry_run:
            if plan.size is not None and plan.size > UNO_FLASH:
                click.echo(f"warning: {image.name} is {plan.size} B, over the Uno's {UNO_FLASH} B", err=True)
            click.echo("\n".join(plan.commands()))
            return
        result = flashing.flash(plan)
    except flashing.FlashError as error:
        raise click.ClickException(str(error)) from None
    click.echo(result.report())
