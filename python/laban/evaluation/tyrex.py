"""The smartphone benchmark of Michel, Genevès, Fourati and Layaïda ("On Attitude
Estimation with Smartphones", PerCom 2017, hal-01376745; CeCILL 2.1) as an
evaluation set: its Android and iOS trials, imported by laban.tyrex, as Trials that
the same code scores as BROAD's (laban.evaluation.broad_run.evaluate_estimators).

A benchmark root holds ``android/<Person>_<Phone>_<Dist|NoDist>_<Motion>/`` (the
Nexus 5's) and ``ios/<Person>_<Phone>_...`` (the iPhones'), each with the day's
``calib_gyr_*`` and ``calib_mag_*`` recordings beside them, ``qualisys/<trial>.mat``
and, where present, the authors' ``src/Benchmark/AttitudeBenchmarks.m``.

Timing: the phone's samples are irregular in principle (in practice the Nexus 5's
5.035 ms step with rare gaps); each trial carries its per-sample periods (`sample_periods`, what
Laban's estimators take as dt) and its median rate (`sampling_rate`, for filters that
need a constant period). Groups: "all", "NoDist" or "Dist", then the motion ("AR",
"BackPocket", ...).

One cut, the same for every filter: rows that come after the last scored row *and*
after a gyroscope gap longer than GAP_CUT_S are left out of the trial. Nothing there
is scored, and no filter can bridge the gap (the phone moved while its gyroscope was
silent), but an offline filter would carry the jump back into the scored rows. On
the 14 trials in ../shared this cuts Guillaume_Nexus5_NoDist_AR after t = 67.1 s
(a 23.7 s gap; the authors exclude 64-120 s of it).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from tqdm import tqdm

from ..logfile import LogError
from ..replay import sample_periods
from ..tyrex import TrialName, TyrexImport, import_tyrex
from ..tyrex.calibrate import SensorCalibration
from .metrics import BoolArray, FloatArray
from .trial import Trial

_EXPECTED = (
    "a tyrex benchmark root holds android/ and/or ios/ with <Person>_<Phone>_<Dist|NoDist>_<Motion>/ trial "
    "folders, their calib_gyr_* and calib_mag_* recordings, and qualisys/<trial>.mat (see ../shared/data/README.md)"
)
#: The folders of a benchmark root that hold trials, one per platform.
PLATFORM_FOLDERS = ("android", "ios")
#: A gyroscope gap longer than this (s) after the last scored row ends the trial there.
GAP_CUT_S = 1.0
#: The title of a tyrex report.
TYREX_TITLE = (
    "tyrex smartphone benchmark (Michel et al., PerCom 2017, CeCILL 2.1): RMSE over the samples the authors "
    "score, degrees"
)


@dataclass(frozen=True, eq=False, kw_only=True)
class TyrexTrial(Trial):
    """One trial of the benchmark (Android or iOS), with what its import found."""

    t: FloatArray  #: (N,) s, the phone's clock (motion-capture time = t + meta["time_offset_s"])
    person: str  #: e.g. "Guillaume"
    device: str  #: e.g. "Nexus5", "iPhone4S"
    motion: str  #: e.g. "BackPocket"
    disturbed: bool  #: the Dist trials (magnetic perturbations)
    meta: dict[str, object] = field(default_factory=dict)  #: the imported log's metadata


def trial_from_import(result: TyrexImport) -> TyrexTrial:
    """An imported trial as a Trial (its log's columns, movement as booleans)."""
    log = result.log
    assert log.mag is not None and log.truth is not None
    name = result.trial_name
    if name is None:
        raise ValueError(
            f"{result.name}: not a trial name of the benchmark (<Person>_<Phone>_<Dist|NoDist>_<Motion>); "
            "the evaluation needs its groups"
        )
    movement = log.extra["movement"] > 0
    rows = _rows_kept(log.t, movement)
    meta = dict(log.meta)
    if rows < len(log):
        meta["evaluation_rows"] = (
            f"the first {rows} of {len(log)}: the rest follows a {log.t[rows] - log.t[rows - 1]:.1f} s gyroscope gap "
            "after the last scored row"
        )
    return TyrexTrial(
        name=result.name,
        gyroscope=log.gyr[:rows],
        accelerometer=log.acc[:rows],
        magnetometer=log.mag[:rows],
        truth=log.truth[:rows],
        movement=movement[:rows],
        sampling_rate=log.rate_hz,
        sample_periods=sample_periods(log.t[:rows]),
        groups=["all", "Dist" if name.disturbed else "NoDist", name.motion],
        description=f"{name.person}, {name.device}, {name.motion}, {'with' if name.disturbed else 'without'} "
        "magnetic perturbations",
        t=log.t[:rows],
        person=name.person,
        device=name.device,
        motion=name.motion,
        disturbed=name.disturbed,
        meta=meta,
    )


def _rows_kept(t: FloatArray, movement: BoolArray) -> int:
    """How many rows to keep: all, or those before the first gap longer than GAP_CUT_S
    that follows the last scored row."""
    scored = np.flatnonzero(movement)
    if not scored.size:
        return len(t)
    gaps = np.flatnonzero(np.diff(t) > GAP_CUT_S) + 1  # the row after each gap
    after = gaps[gaps > scored[-1]]
    return int(after[0]) if after.size else len(t)


def trial_folders(root: str | Path) -> list[Path]:
    """The trial folders (android/ and ios/) of a benchmark root that have a motion
    capture, by name.

    Raises:
        FileNotFoundError: neither android/ nor ios/, or no trial in them.
    """
    base = Path(root)
    platforms = [base / name for name in PLATFORM_FOLDERS if (base / name).is_dir()]
    if not platforms:
        raise FileNotFoundError(
            f"tyrex data not found: neither {base / 'android'} nor {base / 'ios'} is a folder; {_EXPECTED}"
        )
    folders = sorted(
        (
            folder
            for platform in platforms
            for folder in platform.iterdir()
            if folder.is_dir() and TrialName.parse(folder.name) is not None
        ),
        key=lambda folder: folder.name,
    )
    with_capture = [folder for folder in folders if (base / "qualisys" / f"{folder.name}.mat").is_file()]
    for folder in sorted(set(folders) - set(with_capture)):
        warnings.warn(f"{folder.name}: no qualisys/{folder.name}.mat beside it: left out", UserWarning, stacklevel=2)
    if not with_capture:
        raise FileNotFoundError(f"tyrex data incomplete: no trial with its motion capture under {base}; {_EXPECTED}")
    return with_capture


def load_tyrex(
    root: str | Path,
    *,
    names: Sequence[str] | None = None,
    time_offset: str | float = "file",
    progress: bool = False,
) -> list[TyrexTrial]:
    """Every trial of the benchmark under `root` (or those named), Android and iOS, imported.

    Each calibration day is fitted once and shared by its trials.

    Args:
        root: the benchmark's root (android/, ios/, qualisys/, src/).
        names: trial folder names to load (default: every trial with a motion capture).
        time_offset: as laban.tyrex.import_tyrex: "file", "gyro" or seconds.
        progress: a progress bar on stderr.

    Raises:
        FileNotFoundError: the root or a named trial is missing.
        LogError: a trial's input is damaged (file, line and cause named).
    """
    base = Path(root)
    folders = trial_folders(base)
    if names is not None:
        by_name = {folder.name: folder for folder in folders}
        missing = [name for name in names if name not in by_name]
        if missing:
            raise FileNotFoundError(f"tyrex trials not found under {base}: {', '.join(missing)}; {_EXPECTED}")
        folders = [by_name[name] for name in names]
    calibrations: dict[tuple[str, str], SensorCalibration] = {}
    trials = []
    for folder in tqdm(folders, desc="tyrex import", unit="trial", disable=not progress, leave=False):
        try:
            result = import_tyrex(folder, time_offset=time_offset, calibrations=calibrations)
        except LogError as error:
            raise LogError(f"tyrex trial {folder.name}: {error}") from error
        trials.append(trial_from_import(result))
    return trials
