"""Shared test fixtures: where the public recordings live."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import settings

# Property-based tests run the same examples on every run (a failure in CI is one that
# reproduces here), write no example database, and assert no timing (no deadline).
settings.register_profile("laban", derandomize=True, database=None, deadline=None)
settings.load_profile("laban")

ROOT = Path(__file__).resolve().parents[2]
#: The recordings described in ../shared/data/README.md (not copied into the repository).
SHARED_DATA = ROOT.parent / "shared" / "data"
#: Small excerpts of them, with their licences (tests/data/README.md).
TEST_DATA = ROOT / "tests" / "data"


@pytest.fixture(scope="session")
def shared_data() -> Path:
    """The whole public recordings, for the checks over whole datasets: where they are
    absent (a clone on its own, issue 11) each of those checks says so in one line
    instead of running; where they are present (here, CI) they run."""
    if not SHARED_DATA.is_dir():
        pytest.skip(f"the whole recordings are not at {SHARED_DATA} (a clone on its own): this check needs them")
    return SHARED_DATA


@pytest.fixture(scope="session")
def test_data() -> Path:
    """The excerpts in tests/data (BROAD, Fusion's CSV, sunsided set 1)."""
    return TEST_DATA


@pytest.fixture(scope="session")
def firmware_built() -> None:
    """The firmware-in-the-loop tests' precondition: the firmware ELF (make firmware)
    and the simulated board (make sim) are built; a missing one fails with the command
    that builds it. A module asks for it with
    `pytestmark = pytest.mark.usefixtures("firmware_built")`."""
    from firmware_sim import require_built

    require_built()


def pytest_terminal_summary(terminalreporter: pytest.TerminalReporter) -> None:
    """The firmware tests' note when they ran a build that does not fit the Uno."""
    from firmware_sim import OVERSIZE_NOTES

    for note in dict.fromkeys(OVERSIZE_NOTES):
        terminalreporter.write_line(f"NOTE: {note}", yellow=True, bold=True)
