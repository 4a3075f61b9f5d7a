"""What the benchmark's authors say about each trial: the ``loadTest`` lines of
``src/Benchmark/AttitudeBenchmarks.m``, and the trial folders' names.

    obj.loadTest('Guillaume_Nexus5_Dist_Swinging', 'guillaume', 'Nexus5', true, 'swinging',
                 [59.7 60.5; 73.1 73.5], 'N5d3');

gives the person, the phone, whether the magnetic field was disturbed, the motion,
the intervals (s, motion-capture time) the authors exclude from scoring because the
motion capture was wrong there, and the calibration set: 'N5d3' is the Nexus 5's
recordings of day 3, ``calib_gyr_Nexus5_d3`` and ``calib_mag_Nexus5_d3``. The file
lists every trial of the benchmark, also those not in ../shared.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from ..logfile import LogError

#: Where the authors' code sits, relative to the benchmark's root (beside android/, qualisys/).
BENCHMARK_CODE = Path("src") / "Benchmark" / "AttitudeBenchmarks.m"
#: The scoring window of the authors' getAttitudeErrors.m, s of motion-capture time.
SCORED_WINDOW_S = (0.0, 120.0)
#: Calibration-set prefixes of AttitudeBenchmarks.m → the device in folder names.
DEVICES = {"N5": "Nexus5", "N4": "Nexus4", "i4": "iPhone4S", "i5": "iPhone5"}

_LOAD_TEST = re.compile(
    r"loadTest\(\s*'(?P<name>[^']+)'\s*,\s*'(?P<person>[^']*)'\s*,\s*'(?P<device>[^']*)'\s*,"
    r"\s*(?P<disturbed>true|false)\s*,\s*'(?P<motion>[^']*)'\s*,\s*\[(?P<excluded>[^\]]*)\]\s*,"
    r"\s*'(?P<calibration>[^']*)'\s*\)"
)
_TRIAL_NAME = re.compile(
    r"^(?P<person>[A-Za-z]+)_(?P<device>[A-Za-z0-9]+)_(?P<dist>Dist|NoDist)_(?P<motion>[A-Za-z]+)$"
)
_CALIBRATION = re.compile(r"^(?P<device>[A-Za-z][A-Za-z0-9])(?P<day>d\d+)$")


@dataclass(frozen=True)
class TrialName:
    """A trial folder's name, <Person>_<Device>_<Dist|NoDist>_<Motion>."""

    person: str  #: e.g. "Guillaume"
    device: str  #: e.g. "Nexus5"
    disturbed: bool  #: Dist (magnetic perturbations) or NoDist
    motion: str  #: e.g. "BackPocket"

    @classmethod
    def parse(cls, name: str) -> TrialName | None:
        match = _TRIAL_NAME.match(name)
        if match is None:
            return None
        return cls(match["person"], match["device"], match["dist"] == "Dist", match["motion"])


@dataclass(frozen=True)
class CatalogueEntry:
    """One loadTest line."""

    name: str  #: the trial folder's name
    person: str  #: as the authors write it, e.g. "guillaume"
    device: str  #: e.g. "Nexus5"
    disturbed: bool
    motion: str  #: e.g. "backpocket"
    excluded_s: tuple[tuple[float, float], ...]  #: (start, end) s of motion-capture time, not scored
    calibration: str  #: e.g. "N5d2"
    line: int  #: where in AttitudeBenchmarks.m

    @property
    def day(self) -> str:
        """The calibration day, e.g. "d2"."""
        match = _CALIBRATION.match(self.calibration)
        return match["day"] if match else self.calibration

    @property
    def calibration_device(self) -> str:
        """The device of the calibration set, in folder spelling ("Nexus5")."""
        match = _CALIBRATION.match(self.calibration)
        return DEVICES.get(match["device"], self.device) if match else self.device


def _intervals(path: Path, line: int, text: str) -> tuple[tuple[float, float], ...]:
    rows = [row.replace(",", " ").split() for row in text.split(";") if row.strip()]
    out = []
    for row in rows:
        try:
            values = [float(value) for value in row]
        except ValueError as error:
            raise LogError(f"{path}:{line}: excluded interval [{text}] is not numbers ({error})") from error
        if len(values) != 2 or values[1] < values[0]:
            raise LogError(f"{path}:{line}: excluded interval {row} must be 'start end' with start <= end (s)")
        out.append((values[0], values[1]))
    return tuple(out)


def read_catalogue(path: Path) -> dict[str, CatalogueEntry]:
    """Every loadTest line of AttitudeBenchmarks.m, by trial name (commented lines skipped).

    Raises:
        LogError: the file is missing, lists no trial, or has a malformed interval.
    """
    if not path.is_file():
        raise LogError(f"{path}: no such file (the benchmark's src/Benchmark/AttitudeBenchmarks.m)")
    entries: dict[str, CatalogueEntry] = {}
    for number, line in enumerate(path.read_text(encoding="utf-8", errors="replace").splitlines(), start=1):
        code = line.split("%", 1)[0]
        match = _LOAD_TEST.search(code)
        if match is None:
            continue
        entries[match["name"]] = CatalogueEntry(
            name=match["name"],
            person=match["person"],
            device=match["device"],
            disturbed=match["disturbed"] == "true",
            motion=match["motion"],
            excluded_s=_intervals(path, number, match["excluded"]),
            calibration=match["calibration"],
            line=number,
        )
    if not entries:
        raise LogError(f"{path}: no loadTest(...) line: not the benchmark's AttitudeBenchmarks.m")
    return entries
