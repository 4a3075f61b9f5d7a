"""Helpers of the command-line tests: a `laban` command run in this process (click's
runner, as a user's shell would), and the one line a refused command prints."""

from __future__ import annotations

from click.testing import CliRunner, Result

from laban.cli import main


def run(*args: str) -> Result:
    return CliRunner().invoke(main, list(args))


def one_line_error(result: Result) -> str:
    """The message of a refused command: exit 1 (2 for a bad option), one line, no traceback."""
    assert result.exit_code in (1, 2), result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exc_info
    lines = [line for line in result.output.splitlines() if line.startswith("Error:")]
    assert len(lines) == 1, result.output
    assert "Traceback" not in result.output
    return lines[0]
