"""`laban view`: the browser view of a board, the simulated board or a log."""

from __future__ import annotations

import time
from pathlib import Path

import click

from . import board_options as board
from .common import friendly_errors, main, with_place


@main.command()
@click.option("--port", help=board.PORT_HELP)
@click.option("--log", "log_path", type=click.Path(dir_okay=False, exists=True, path_type=Path), help="Replay a log.")
@board.baud
@board.setup
@board.scenario
@board.seed
@click.option(
    "--duration", default=300.0, show_default=True, type=click.FloatRange(min=1), help="sim: seconds of motion."
)
@board.firmware
@click.option(
    "--speed", default=1.0, show_default=True, type=click.FloatRange(min=0.1, max=20), help="log: replay speed."
)
@click.option(
    "--host", default="127.0.0.1", show_default=True, help="Address to serve on (0.0.0.0: the whole network)."
)
@click.option("--port-http", default=8765, show_default=True, type=click.IntRange(0, 65535), help="HTTP port (0: any).")
@click.option("--open/--no-open", "open_browser", default=False, help="Open the page in the default browser.")
@with_place("the log's place; --port sim: the twin's (Hanoi)")
@friendly_errors
def view(
    port: str | None,
    log_path: Path | None,
    baud: int,
    setup: str,
    scenario: str,
    seed: int,
    duration: float,
    firmware: Path | None,
    speed: float,
    host: str,
    port_http: int,
    open_browser: bool,
    latitude: float | None,
    longitude: float | None,
    altitude_km: float | None,
    date: str | None,
) -> None:
    """Shows a board live in the browser: a 3-D model turning with its estimate, an
    attitude indicator and compass rose, traces of the angles and raw sensors, a
    magnetic-disturbance warning, and a magnetometer calibration whose sphere fills in
    as the board turns, with a button that uploads the result to the board.

    --port PORT talks to a board (as laban record does: banner, raw mode); --port sim
    runs the real firmware in the simulated board, kept to the wall clock, with the
    twin's truth shown beside the estimate; --log LOG replays a log at real time.
    The page is served on 127.0.0.1 (this machine only) and needs no network: three.js
    is bundled in the package. Stop with Ctrl-C.
    """
    from ..view.server import ViewServer
    from ..view.sources import BoardSource, LogSource, Source

    if (port is None) == (log_path is None):
        raise click.ClickException("give --port PORT (a board, or sim) or --log LOG, one of them")
    place = {"latitude": latitude, "longitude": longitude, "altitude_km": altitude_km, "date": date}
    source: Source
    if log_path is not None:
        source = LogSource(log_path, speed=speed, place=place)
    else:
        assert port is not None
        options = {"scenario": scenario, "seed": seed, "duration": duration, "setup": setup, "firmware": firmware}
        source = BoardSource(port, baud, place=place, **options)  # type: ignore[arg-type]
    server = ViewServer(source, host, port_http)
    try:
        server.start()
    except OSError as error:
        raise click.ClickException(
            f"cannot serve on {host}:{port_http} ({error.strerror or error}): another program has the port; "
            "choose another with --port-http"
        ) from None
    click.echo(f"laban view: {server.url} (Ctrl-C to stop)")
    if open_browser:
        import webbrowser

        webbrowser.open(server.url)
    reported = False
    try:
        while True:
            if server.wait(0.5) and not reported:
                reported = True
                if source.error is not None:
                    server.stop()
                    raise click.ClickException(source.error)
                click.echo("the source has ended; the page stays up (Ctrl-C to stop)")
            time.sleep(0.1)
    except KeyboardInterrupt:
        click.echo("stopping")
    finally:
        server.stop()
