"""The BROAD benchmark: real IMU recordings with optical ground truth.

D. Laidig, M. Caruso, A. Cereatti, T. Seel, "BROAD — A Benchmark for Robust Inertial
Orientation Estimation", Data 6(7), 2021, doi:10.3390/data6070072 (CC BY 4.0).

A BROAD directory holds `trials.json` (all 39 trials and the groups each belongs to)
and trials as MATLAB v5 files `NN_<name>.mat` with `imu_gyr` (rad/s), `imu_acc`
(m/s²), `imu_mag` (µT), `opt_quat` (body → East-North-Up, NaN where the markers
were not seen), `movement` (the samples that count) and `sampling_rate` (Hz).

Here the truth is turned into Laban's frame, body → North-West-Up
(q_NWU = Rz(-90°) ⊗ q_ENU, by laban.geometry.enu_to_nwu). The benchmark's errors do
not depend on that choice (see laban.evaluation.metrics), so estimates compared in
NWU give BROAD's own figures.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import scipy.io

from .. import geometry
from .metrics import ErrorSummary, FloatArray, mean_summary, orientation_errors, rmse
from .trial import Trial

CATALOGUE_NAME = "trials.json"
_EXPECTED = (
    f"a BROAD directory holds {CATALOGUE_NAME} and trial files like 01_undisturbed_slow_rotation_A.mat "
    "(see ../shared/data/README.md; the benchmark is at doi:10.3390/data6070072)"
)

#: The estimator evaluate_broad runs: a trial in, (N, 4) quaternions body → NWU out.
Estimator = Callable[[Trial], Any]


@dataclass(frozen=True, eq=False, kw_only=True)
class BroadTrial(Trial):
    """One BROAD trial, its sensor data in SI units and its truth in Laban's frame
    (constant rate: 285.714 Hz; every row has a magnetometer sample)."""

    number: int  #: the trial's number in the benchmark, 1..39


def _read_catalogue(directory: Path) -> dict[str, Any]:
    if not directory.is_dir():
        raise FileNotFoundError(f"BROAD data not found: {directory} is not a directory; {_EXPECTED}")
    path = directory / CATALOGUE_NAME
    if not path.is_file():
        raise FileNotFoundError(f"BROAD data incomplete: {path} is missing; {_EXPECTED}")
    try:
        catalogue = json.loads(path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise ValueError(f"{path} is not valid JSON ({error}); {_EXPECTED}") from error
    if not isinstance(catalogue, dict) or not isinstance(catalogue.get("trials"), dict):
        raise ValueError(f"{path} has no 'trials' mapping (trial name → description, groups); {_EXPECTED}")
    return catalogue


def _array(path: Path, contents: Mapping[str, Any], key: str, columns: int, unit: str) -> FloatArray:
    if key not in contents:
        raise ValueError(f"BROAD trial {path} lacks '{key}' ((N, {columns}) in {unit})")
    array = np.asarray(contents[key], dtype=np.float64)
    if array.ndim != 2 or array.shape[1] != columns:
        raise ValueError(f"BROAD trial {path}: '{key}' must have shape (N, {columns}) in {unit}, got {array.shape}")
    return array


def _trial_from_file(path: Path, catalogue: Mapping[str, Any]) -> BroadTrial:
    name = path.stem
    info = catalogue["trials"].get(name)
    if info is None:
        raise ValueError(f"{path} is not a BROAD trial listed in {CATALOGUE_NAME}; {_EXPECTED}")
    number_text = name.split("_", 1)[0]
    if not number_text.isdigit():
        raise ValueError(f"BROAD trial names start with their number, like 01_...; got {name!r} ({path})")
    try:
        contents = scipy.io.loadmat(path)
    except (OSError, ValueError, NotImplementedError, scipy.io.matlab.MatReadError) as error:
        raise ValueError(f"cannot read BROAD trial {path} as a MATLAB v5 file: {error}") from error
    gyroscope = _array(path, contents, "imu_gyr", 3, "rad/s")
    accelerometer = _array(path, contents, "imu_acc", 3, "m/s²")
    magnetometer = _array(path, contents, "imu_mag", 3, "µT")
    truth_enu = _array(path, contents, "opt_quat", 4, "w, x, y, z body → ENU")
    if "movement" not in contents or "sampling_rate" not in contents:
        raise ValueError(f"BROAD trial {path} lacks 'movement' (N, 1) or 'sampling_rate' (Hz)")
    movement = np.asarray(contents["movement"]).reshape(-1).astype(np.bool_)
    sampling_rate = float(np.asarray(contents["sampling_rate"], dtype=np.float64).reshape(-1)[0])
    count = gyroscope.shape[0]
    lengths = {len(a) for a in (gyroscope, accelerometer, magnetometer, truth_enu, movement)}
    if lengths != {count}:
        raise ValueError(f"BROAD trial {path}: the arrays differ in length ({sorted(lengths)} samples)")
    if not (np.isfinite(sampling_rate) and sampling_rate > 0):
        raise ValueError(f"BROAD trial {path}: sampling_rate must be a positive rate in Hz, got {sampling_rate}")
    return BroadTrial(
        name=name,
        number=int(number_text),
        gyroscope=gyroscope,
        accelerometer=accelerometer,
        magnetometer=magnetometer,
        truth=geometry.enu_to_nwu(truth_enu),
        movement=movement,
        sampling_rate=sampling_rate,
        groups=[str(group) for group in info.get("groups", [])],
        description=str(info.get("description", "")),
    )


def load_trial(path: str | Path) -> BroadTrial:
    """One BROAD trial file, with its groups from the trials.json beside it.

    Args:
        path: a trial file such as .../broad/01_undisturbed_slow_rotation_A.mat.

    Raises:
        FileNotFoundError: the file or the trials.json beside it is missing.
        ValueError: the file is not a listed BROAD trial or lacks a key.
    """
    trial_path = Path(path)
    if not trial_path.is_file():
        raise FileNotFoundError(f"BROAD trial not found: {trial_path}; {_EXPECTED}")
    return _trial_from_file(trial_path, _read_catalogue(trial_path.parent))


def load_broad(directory: str | Path) -> list[BroadTrial]:
    """Every BROAD trial file in `directory`, in trial-number order.

    Raises:
        FileNotFoundError: the directory, its trials.json or any trial file is missing.
        ValueError: a .mat file there is not a trial listed in trials.json, or is malformed.
    """
    folder = Path(directory)
    catalogue = _read_catalogue(folder)
    paths = sorted(folder.glob("*.mat"))
    if not paths:
        raise FileNotFoundError(f"BROAD data incomplete: no trial .mat file in {folder}; {_EXPECTED}")
    trials = [_trial_from_file(path, catalogue) for path in paths]
    return sorted(trials, key=lambda trial: trial.number)


def evaluate_broad(estimate: Estimator, trials: Iterable[Trial]) -> dict[str, ErrorSummary]:
    """BROAD's per-trial RMS errors (degrees) of an estimator, over each trial's movement phase
    (any Trial: BROAD's, the tyrex benchmark's).

    Args:
        estimate: called with each trial; returns (N, 4) quaternions (w, x, y, z),
            body → North-West-Up, one per sample.
        trials: the trials to run, e.g. load_broad(directory).

    Returns:
        Trial name → ErrorSummary (RMS total / heading / inclination error, degrees,
        over the movement samples where the truth was seen).
    """
    results: dict[str, ErrorSummary] = {}
    for trial in trials:
        quaternions = np.asarray(estimate(trial), dtype=np.float64)
        if quaternions.shape != (trial.samples, 4):
            raise ValueError(
                f"the estimator returned shape {quaternions.shape} for trial {trial.name}; "
                f"expected ({trial.samples}, 4): one quaternion w, x, y, z (body → NWU) per sample"
            )
        results[trial.name] = rmse(orientation_errors(quaternions, trial.truth, trial.movement))
    return results


def _group_order(trials: Sequence[Trial]) -> list[str]:
    """Groups in an order that keeps every trial's listed order (trials.json lists each
    trial's groups from general to specific), ties going to the group seen first."""
    first_seen: dict[str, int] = {}
    before: dict[str, set[str]] = {}
    for trial in trials:
        for position, group in enumerate(trial.groups):
            first_seen.setdefault(group, len(first_seen))
            before.setdefault(group, set()).update(trial.groups[:position])
    order: list[str] = []
    while len(order) < len(first_seen):
        ready = [g for g in first_seen if g not in order and before[g] <= set(order)]
        if not ready:  # trials list groups in contradicting orders: fall back to first seen
            ready = [g for g in first_seen if g not in order]
        order.append(min(ready, key=first_seen.__getitem__))
    return order


def group_table(results: Mapping[str, ErrorSummary], trials: Sequence[Trial]) -> dict[str, ErrorSummary]:
    """The mean per-trial RMS errors (degrees) of each BROAD group, as the benchmark reports them.

    Args:
        results: trial name → ErrorSummary, e.g. from evaluate_broad.
        trials: the trials, whose `groups` (from trials.json) say which groups each is in.

    Returns:
        Group name → mean of its trials' ErrorSummary (`samples` is their total), for
        every group with at least one result, general groups first ("all_trials",
        "undisturbed", "rotation", ...).

    Raises:
        ValueError: a result names a trial that is not among `trials`.
    """
    by_name = {trial.name: trial for trial in trials}
    unknown = sorted(set(results) - set(by_name))
    if unknown:
        raise ValueError(f"results name trials that are not among the given trials: {', '.join(unknown)}")
    table: dict[str, ErrorSummary] = {}
    for group in _group_order([by_name[name] for name in results]):
        members = [summary for name, summary in results.items() if group in by_name[name].groups]
        table[group] = mean_summary(members)
    return table
