"""The benchmark's phone text files (Android and iOS): one sample per line,
whitespace-separated numbers, the time stamp (s, phone clock) first.

Reading checks every line and names file, line and cause of the first problem. A
last line without its end of line was cut off mid-write: it is dropped with a
warning and every complete line before it is kept, as Laban's log reader does.
Samples whose time stamp repeats or goes backwards are dropped with a counted
warning, never silently.
"""

from __future__ import annotations

import configparser
import io
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ..logfile import LogError, LogWarning, increasing

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class SensorFile:
    """The samples of one sensor file, time stamps strictly increasing."""

    path: Path
    t: FloatArray  #: (N,) s, phone clock
    values: FloatArray  #: (N, columns - 1), the file's other columns
    dropped: int  #: samples dropped because their time stamp repeated or went backwards

    def __len__(self) -> int:
        return len(self.t)


def _data_lines(path: Path, text: str) -> tuple[list[str], list[int]]:
    """The non-blank lines and their 1-based line numbers; a cut-off last line dropped."""
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    elif lines:
        warnings.warn(
            f"{path}:{len(lines)}: the last line is truncated (no end of line); it was dropped and the "
            f"{len(lines) - 1} lines before it were kept",
            LogWarning,
            stacklevel=3,
        )
        lines.pop()
    numbers = [i + 1 for i, line in enumerate(lines) if line.strip()]
    return [lines[n - 1] for n in numbers], numbers


def _first_bad_line(path: Path, lines: list[str], numbers: list[int], columns: int, layout: str) -> str:
    """Slow path, only after a parse error: the first line that is not `columns` numbers."""
    for line, number in zip(lines, numbers, strict=True):
        fields = line.split()
        if len(fields) != columns:
            return (
                f"{path}:{number}: {len(fields)} fields where {path.name} has {columns} ({layout}); "
                "the line is damaged or the file is not this sensor's: fix or delete the line"
            )
        for field in fields:
            try:
                float(field)
            except ValueError:
                return f"{path}:{number}: {field!r} is not a number ({path.name} holds {layout})"
    return f"{path}: the numbers could not be read ({layout})"


def read_sensor_file(path: Path, columns: int, layout: str) -> SensorFile:
    """Reads one sensor file of `columns` numbers per line.

    Args:
        path: e.g. .../Guillaume_Nexus5_NoDist_AR/gyroscope.txt.
        columns: numbers per line, the time stamp included.
        layout: what the columns hold, for messages ("t s, x y z rad/s, ...").

    Raises:
        LogError: a missing or empty file, a line with another number of fields, a
            cell that is not a number, a value that is not finite; the message names
            file, line and cause.
    """
    if not path.is_file():
        raise LogError(f"{path}: no such file (expected {layout})")
    text = path.read_bytes().decode("utf-8", errors="replace")
    lines, numbers = _data_lines(path, text)
    if not lines:
        raise LogError(f"{path}: no samples (the file is empty; expected {layout})")
    try:
        table = np.loadtxt(io.StringIO("\n".join(lines)), ndmin=2, comments=None)
    except ValueError as error:
        raise LogError(_first_bad_line(path, lines, numbers, columns, layout)) from error
    if table.shape[1] != columns:
        raise LogError(_first_bad_line(path, lines, numbers, columns, layout))
    finite = np.all(np.isfinite(table), axis=1)
    if not finite.all():
        row = int(np.flatnonzero(~finite)[0])
        raise LogError(f"{path}:{numbers[row]}: a value is not finite ({lines[row].strip()!r})")
    t = table[:, 0]
    keep = increasing(t)
    dropped = int(np.count_nonzero(~keep))
    if dropped:
        first = int(np.flatnonzero(~keep)[0])
        warnings.warn(
            f"{path}:{numbers[first]}: {dropped} sample{'s' if dropped > 1 else ''} dropped whose time stamp "
            f"repeats or goes backwards (first: {t[first]:.6f} s after {t[first - 1]:.6f} s)",
            LogWarning,
            stacklevel=2,
        )
    return SensorFile(path, t[keep], table[keep, 1:], dropped)


def read_number(path: Path, what: str) -> float:
    """The one number of a file such as timeAlignment.txt."""
    if not path.is_file():
        raise LogError(f"{path}: no such file (expected {what})")
    fields = path.read_text(encoding="utf-8", errors="replace").split()
    if len(fields) != 1:
        raise LogError(f"{path}:1: {len(fields)} fields where the file holds one number ({what})")
    try:
        value = float(fields[0])
    except ValueError as error:
        raise LogError(f"{path}:1: {fields[0]!r} is not a number ({what})") from error
    if not np.isfinite(value):
        raise LogError(f"{path}:1: {fields[0]!r} is not a finite number ({what})")
    return value


def read_properties(path: Path, what: str) -> dict[str, str]:
    """An INI file (record.properties: [Device], [Time]; description.txt: [Time]) as
    "Section.Key" → value. `what` says what the file is, for messages."""
    if not path.is_file():
        raise LogError(f"{path}: no such file ({what})")
    parser = configparser.ConfigParser(interpolation=None)
    parser.optionxform = str  # type: ignore[assignment,method-assign]
    try:
        parser.read_string(path.read_text(encoding="utf-8", errors="replace"), source=str(path))
    except configparser.Error as error:
        line = getattr(error, "lineno", None)
        where = f"{path}:{line}" if line else str(path)
        raise LogError(
            f"{where}: not an INI file of [Section] and key = value lines ({what}; {' '.join(error.message.split())})"
        ) from error
    return {
        f"{section}.{key}": value.strip() for section in parser.sections() for key, value in parser[section].items()
    }


def find_property(properties: dict[str, str], name: str) -> str | None:
    """The value of "Section.Key", the names compared without case (as the authors'
    inifile.m reads them)."""
    wanted = name.lower()
    for key, value in properties.items():
        if key.lower() == wanted:
            return value
    return None
