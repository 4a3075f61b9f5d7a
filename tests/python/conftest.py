"""Shared test fixtures: where the public recordings live."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
#: The recordings described in ../shared/data/README.md (not copied into the repository).
SHARED_DATA = ROOT.parent / "shared" / "data"


@pytest.fixture(scope="session")
def shared_data() -> Path:
    if not SHARED_DATA.is_dir():
        pytest.fail(f"the shared recordings are missing: expected them at {SHARED_DATA}")
    return SHARED_DATA


def pytest_terminal_summary(terminalreporter: pytest.TerminalReporter) -> None:
    """The firmware tests' note when they ran a build that does not fit the Uno."""
    from firmware_sim import OVERSIZE_NOTES

    for note in dict.fromkeys(OVERSIZE_NOTES):
        terminalreporter.write_line(f"NOTE: {note}", yellow=True, bold=True)
