"""The options of every command that talks to a board (record, monitor, view,
calibrate --port): the serial port's, and those of the simulated board (`--port sim`).

    from . import board_options as board

    @board.baud
    @board.firmware
"""

from __future__ import annotations

from pathlib import Path

import click

from ..firmware.sim import SETUPS
from ..twin.scenarios import SCENARIOS

PORT_HELP = "Serial port (/dev/ttyUSB0, /dev/ttyACM0, COM3), or sim: the simulated board."

baud = click.option("--baud", default=115200, show_default=True, type=int, help="The port's baud rate.")
rate = click.option("--rate", default=50.0, show_default=True, type=float, help="Fusion rate asked of the board, Hz.")
out = click.option("--out", "out_rate", default=25.0, show_default=True, type=float, help="ATT line rate, Hz.")
reconnect = click.option(
    "--reconnect",
    default=30.0,
    show_default=True,
    type=click.FloatRange(min=0),
    help="Seconds to wait for a port that went away (a cable pulled) to come back; 0: stop there.",
)
setup = click.option(
    "--setup", default="gy521+gy271", show_default=True, type=click.Choice(SETUPS), help="sim: the sensors."
)
scenario = click.option(
    "--scenario", default="tour", show_default=True, type=click.Choice(list(SCENARIOS)), help="sim: the motion."
)
seed = click.option("--seed", default=1, show_default=True, type=int, help="sim: the twin's seed.")
firmware = click.option(
    "--firmware", type=click.Path(dir_okay=False, exists=True, path_type=Path), help="sim: the ELF."
)
