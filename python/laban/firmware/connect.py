"""Opening a board and waiting for its banner: the one place every command that talks
to the firmware (record, monitor, flash's read-back, a reconnect) starts from.

Opening an Uno's port toggles DTR and resets it, so the first bytes read may be the end
of a line from before the reset, and the board is not listening until it has booted.
wait_banner() therefore takes nothing until the `$LBHELLO` banner and the boot checks'
`$LBCAP` line after it; another banner meanwhile (a second reset: a replug, or the port
opened twice) starts the wait again.

    with connect("/dev/ttyACM0") as (port, banner):
        print(banner.firmware, banner.capability.magnetometer)
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from .protocol import Line, ProtocolError
from .record import Capability

if TYPE_CHECKING:
    from .recorder import Port

__all__ = ["BANNER_TIMEOUT", "Banner", "BoardError", "connect", "wait_banner"]

#: Wall seconds to wait for the banner after opening the port (an Uno boots in about 2 s).
BANNER_TIMEOUT = 5.0
#: Wall seconds from the banner to the capability line (the boot checks take under 1 s).
CAP_TIMEOUT = 10.0


class BoardError(RuntimeError):
    """A board did not answer as the command needs: one line naming the cause and the fix."""


@dataclass(frozen=True)
class Banner:
    """What a board says when it boots: its banner and the capability line after it."""

    hello: Line
    cap: Line
    capability: Capability
    boot: list[Line] = field(default_factory=list)  #: the lines between the banner and CAP

    @property
    def firmware(self) -> str:
        """The firmware version, from the banner."""
        return self.hello.fields[1] if len(self.hello.fields) > 1 else self.capability.firmware

    @property
    def reset_cause(self) -> str:
        """power, external, watchdog, brownout or unknown."""
        return self.hello.fields[2] if len(self.hello.fields) > 2 else "unknown"

    def chips(self) -> str:
        """The chips found, as CAP says them: "MPU6050@68, HMC5883L@1E"."""
        keys = self.capability.keys
        return f"{keys.get('imu', '?')}, {keys.get('mag', '?')}"

    def describe(self) -> str:
        """One line for people: "Laban firmware 0.9.0 (reset: power), MPU6050@68, HMC5883L@1E"."""
        return f"Laban firmware {self.firmware} (reset: {self.reset_cause}), {self.chips()}"


def no_banner_message(name: str, timeout: float) -> str:
    return (
        f"no Laban banner on {name} within {timeout:g} s: is the Laban firmware flashed? "
        f"(laban flash --port {name}, or avrdude -p atmega328p -c arduino -P {name} -b 115200 "
        "-U flash:w:LabanFirmware.ino.hex:i)"
    )


def wait_banner(port: Port, timeout: float = BANNER_TIMEOUT, *, after: Line | None = None) -> Banner:
    """Waits for the banner and the capability line after it (`after`: a banner already
    read, e.g. one that came in the middle of a recording). Raises BoardError."""
    hello = after
    while True:
        if hello is None:
            try:
                hello, _ = port.wait(lambda line: line.kind == "HELLO", timeout, "banner")
            except BoardError:
                raise BoardError(no_banner_message(port.name, timeout)) from None
        got, boot = port.wait(
            lambda line: line.kind in ("CAP", "HELLO"), CAP_TIMEOUT, "capability line after the banner"
        )
        if got.kind == "HELLO":  # reset again before it finished booting: start from this one
            hello = got
            continue
        try:
            capability = Capability.from_line(got)
        except ProtocolError as error:
            raise BoardError(f"{port.name}: {error}") from None
        return Banner(hello, got, capability, boot)


@contextmanager
def connect(
    name: str, baud: int = 115200, *, timeout: float = BANNER_TIMEOUT, **sim: Any
) -> Iterator[tuple[Port, Banner]]:
    """Opens the port (recorder.open_port: "sim" for the simulated board, with its
    options) and waits for the banner; yields the port and what the board said."""
    from .recorder import open_port

    with open_port(name, baud, **sim) as port:
        yield port, wait_banner(port, timeout)
