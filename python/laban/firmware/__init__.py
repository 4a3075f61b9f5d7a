"""The Laban firmware seen from the host: its serial protocol (protocol, docs/protocol.md)
and the simulated board that runs the real firmware ELF in simavr (sim), its sensors fed
from the digital twin through the feed of twin register bytes (feed). docs/sim.md
describes the harness."""

from .feed import Feed, feed_from_simulation, read_feed, write_feed
from .sim import SETUPS, Line, SimBoard, SimBoardEndedError, SimBoardError, SimBoardTimeoutError, find_harness

__all__ = [
    "SETUPS",
    "Feed",
    "Line",
    "SimBoard",
    "SimBoardEndedError",
    "SimBoardError",
    "SimBoardTimeoutError",
    "feed_from_simulation",
    "find_harness",
    "read_feed",
    "write_feed",
]
