"""Commands that talk to a board over its serial port (or to the simulated board)."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from . import board_options as board
from .common import friendly_errors, main


@main.command()
@click.option("--port", required=True, help=board.PORT_HELP)
@click.option("-o", "--output", required=True, type=click.Path(dir_okay=False, path_type=Path), help="Log file.")
@click.option("--duration", default=30.0, show_default=True, type=click.FloatRange(min=0.1), help="Seconds of samples.")
@board.baud
@board.rate
@board.out
@board.setup
@board.scenario
@board.seed
@board.reconnect
@board.firmware
@click.option(
    "--eeprom",
    type=click.Path(dir_okay=False, path_type=Path),
    help="sim: the board's EEPROM file (e.g. one `laban calibrate --port sim --eeprom FILE` wrote); default erased.",
)
@friendly_errors
def record(
    port: str,
    output: Path,
    duration: float,
    baud: int,
    rate: float,
    out_rate: float,
    setup: str,
    scenario: str,
    seed: int,
    reconnect: float,
    firmware: Path | None,
    eeprom: Path | None,
) -> None:
    """Records a board's raw samples and its own estimates into a Laban log.

    Waits for the board's banner (opening the port resets an Uno), reads its ranges,
    chips and calibration, switches it to raw mode and writes each sample, decoded
    as the board decodes it, with the board's roll, pitch and heading beside it.
    Rows are flushed as they arrive: a crash or a kill loses nothing received.
    Corrupt lines and sequence gaps are counted (at the end and in the log's
    metadata), never written. When the port goes away (the cable pulled) it waits
    for it to come back (--reconnect), waits for the banner of the board that reset
    and goes on in the same log, saying so and counting the gap; a board reset with
    the port open is taken up the same way. --port sim runs the real firmware in the simulated
    board behind a pseudo-terminal and adds the twin's truth columns; its EEPROM is
    erased (no calibration) unless --eeprom gives one, e.g. from a calibration in place.
    """
    from tqdm import tqdm

    from ..firmware.recorder import RecordError, RecordSummary, open_port
    from ..firmware.recorder import record as record_log
    from ..outputs import check_output

    check_output(output, [eeprom, firmware])  # before the board is opened: nothing recorded into a bad place

    bar = tqdm(total=round(duration, 2), unit="s", desc="record", disable=None, leave=False, bar_format=None)

    def show(summary: RecordSummary) -> None:
        bar.n = round(min(summary.seconds, duration), 2)
        rate_now = summary.rows / summary.wall_s if summary.wall_s > 0 else 0.0
        bar.set_postfix_str(
            f"{summary.rows} rows, {rate_now:.0f}/s, corrupt {summary.corrupt}, gaps {summary.lost}", refresh=True
        )

    def say(text: str) -> None:
        bar.write(f"record: {text}", file=sys.stderr)

    try:
        options = {"scenario": scenario, "seed": seed, "duration": duration, "setup": setup, "rate": rate}
        with open_port(port, baud, firmware=firmware, eeprom=eeprom, **options) as p:  # type: ignore[arg-type]
            summary = record_log(
                p, output, duration, rate=rate, out=out_rate, progress=show, reconnect=reconnect, say=say
            )
    except RecordError as error:
        raise click.ClickException(str(error)) from None
    finally:
        bar.close()
    click.echo(summary.report())
    for message in summary.messages:
        click.echo(f"board: {message}", err=True)
    if summary.error is not None:
        raise click.ClickException(summary.error)
