"""Shared test fixtures: where the public recordings live."""

from __future__ import annotations

import os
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
    """The whole public recordings, for the checks over whole datasets. Missing, they fail
    those checks (a skip would hide them), unless LABAN_WITHOUT_SHARED=1 says that this
    clone runs without them on purpose: then each says so in one line."""
    if not SHARED_DATA.is_dir():
        message = f"the whole recordings are not at {SHARED_DATA}: this check needs them"
        if os.environ.get("LABAN_WITHOUT_SHARED") == "1":
            pytest.skip(f"{message} (LABAN_WITHOUT_SHARED=1)")
        pytest.fail(f"{message}; set LABAN_WITHOUT_SHARED=1 to run the others without them")
    return SHARED_DATA


@pytest.fixture(scope="session")
def test_data() -> Path:
    """The excerpts in tests/data (BROAD, Fusion's CSV, sunsided set 1)."""
    return TEST_DATA


def pytest_terminal_summary(terminalreporter: pytest.TerminalReporter) -> None:
    """The firmware tests' note when they ran a build that does not fit the Uno."""
    from firmware_sim import OVERSIZE_NOTES

    for note in dict.fromkeys(OVERSIZE_NOTES):
        terminalreporter.write_line(f"NOTE: {note}", yellow=True, bold=True)
