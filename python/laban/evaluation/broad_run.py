"""Laban's estimators on the BROAD trials (or any evaluation set of Trials, such as the
tyrex benchmark's): per trial, per group, with the worst trial."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from tqdm import tqdm

from ..estimators import estimate
from .broad import evaluate_broad, group_table, load_broad
from .metrics import ErrorSummary
from .report import summary_dict, table
from .trial import Trial

#: An estimator over a trial: (N, 4) body → NWU quaternions.
TrialEstimator = Callable[[Trial], np.ndarray]

#: The title of a BROAD report.
BROAD_TITLE = "BROAD (Laidig et al., Data 6(7), 2021, CC BY 4.0): RMSE over movement samples, degrees"


def laban_estimator(filter_name: str) -> TrialEstimator:
    """One of Laban's estimators with its defaults, over a trial's arrays and its dt (one
    period, or one per sample where the trial's timing is irregular). The truth of BROAD
    and of the tyrex trials is aligned to magnetic north, so no declination."""

    def run(trial: Trial) -> np.ndarray:
        return estimate(
            trial.gyroscope, trial.accelerometer, trial.magnetometer, trial.dt, filter=filter_name
        ).quaternions

    return run


@dataclass(frozen=True)
class BroadReport:
    """Estimator name → trial or group name → RMSE summary."""

    trials: dict[str, dict[str, ErrorSummary]]  #: trial → estimator → summary
    groups: dict[str, dict[str, ErrorSummary]]  #: group (all_trials first) → estimator → summary
    title: str = BROAD_TITLE  #: the report's first line

    @property
    def estimators(self) -> list[str]:
        return list(next(iter(self.trials.values())).keys())

    def worst(self, estimator: str) -> tuple[str, ErrorSummary]:
        """The trial with the largest total RMSE."""
        name = max(self.trials, key=lambda trial: self.trials[trial][estimator].total)
        return name, self.trials[name][estimator]

    def text(self) -> str:
        lines = [self.title, ""]
        lines.append(table(self.trials, "trial"))
        lines += ["", table(self.groups, "group (mean of trials)"), ""]
        for name in self.estimators:
            trial, summary = self.worst(name)
            lines.append(f"worst trial for {name}: {trial} ({summary.total:.2f}°)")
        return "\n".join(lines)

    def as_json(self) -> dict[str, object]:
        def convert(rows: dict[str, dict[str, ErrorSummary]]) -> dict[str, dict[str, object]]:
            return {row: {name: summary_dict(s) for name, s in cells.items()} for row, cells in rows.items()}

        return {
            "metric": "BROAD RMSE over movement samples, degrees",
            "trials": convert(self.trials),
            "groups": convert(self.groups),
        }


def evaluate_estimators(
    estimators: dict[str, TrialEstimator],
    trials: Sequence[Trial],
    *,
    progress: bool = False,
    title: str = BROAD_TITLE,
) -> BroadReport:
    """Runs each estimator over each trial (a progress bar on stderr when asked)."""
    per_estimator: dict[str, dict[str, ErrorSummary]] = {}
    label = title.split(" ", 1)[0]
    bar = tqdm(total=len(estimators) * len(trials), desc=label, unit="trial", disable=not progress, leave=False)
    for name, run in estimators.items():

        def counted(trial: Trial, run: TrialEstimator = run, name: str = name) -> np.ndarray:
            bar.set_postfix_str(f"{name} {trial.name[:24]}")
            result = run(trial)
            bar.update()
            return result

        per_estimator[name] = evaluate_broad(counted, trials)
    bar.close()
    trial_rows = {trial.name: {name: per_estimator[name][trial.name] for name in estimators} for trial in trials}
    group_rows: dict[str, dict[str, ErrorSummary]] = {}
    for name in estimators:
        for group, summary in group_table(per_estimator[name], list(trials)).items():
            group_rows.setdefault(group, {})[name] = summary
    return BroadReport(trial_rows, group_rows, title)


def evaluate_trials(directory: str | Path, filters: Sequence[str], *, progress: bool = False) -> BroadReport:
    """Laban's estimators (by name) over every BROAD trial in `directory`."""
    trials = load_broad(directory)
    return evaluate_estimators({name: laban_estimator(name) for name in filters}, trials, progress=progress)
