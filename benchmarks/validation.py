"""Out-of-sample validation of the estimators' defaults (issue 8, section 1).

Every default that was chosen by comparing values is chosen again here by a fixed
procedure on part of the data and scored on the rest, so that the figure we report is
one the choice never saw:

- leave-one-group-out within each dataset: BROAD's trials grouped by their kind (the
  motion and speed of the undisturbed ones, the disturbance of the others: 9 groups
  among the 20 shared trials), the tyrex trials by their motion (8 groups of 14). For
  each held-out group, each setting in turn takes the candidate value with the lowest
  mean error on the other groups (the others at their defaults); those choices together
  run on the held-out group. The held-out figure is the mean over all trials of the
  error so obtained;
- across datasets: the same choice made on all of one dataset, scored on the other.

The fit-set figure is the defaults on all trials (the defaults were chosen on these
same trials: that figure is optimistic). The reference filters take no settings from
us: their fit-set and held-out figures are the same. Error metric: BROAD's (RMSE over
the samples that count, per trial; the mean over trials), degrees.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from laban.estimators import LabanFilterSettings, SmoothFilterSettings, estimate
from laban.estimators.settings import EstimatorSettings
from laban.evaluation.broad_run import BroadReport
from laban.evaluation.metrics import orientation_errors, rmse
from laban.evaluation.trial import Trial

#: Candidate values of the laban filter's chosen settings: the default and values around
#: it a factor of about two apart (what a designer would have tried).
LABAN_CANDIDATES: dict[str, tuple[float, ...]] = {
    "accel_time_constant": (2.0, 4.0, 8.0),
    "mag_time_constant": (5.0, 10.0, 20.0),
    "rest_mag_time_constant": (1.0, 2.0, 10.0),
    "heading_error_limit": (5.0, 10.0, math.inf),
    "mag_tolerance": (10.0, 15.0, 25.0),
    "field_proof_turn": (45.0, 90.0, 180.0),
    "bias_measurement_noise": (1.0, 3.0, 10.0),
}
#: The smoother's own chosen settings.
SMOOTH_CANDIDATES: dict[str, tuple[float, ...]] = {
    "heading_time_constant": (20.0, 40.0, 80.0),
    "level_time_constant": (3.0, 6.0, 12.0),
    "heading_floor": (1.5, 3.0, 6.0),
}

Scores = dict[str, np.ndarray]  #: trial name → (total, heading, inclination) RMSE, degrees


def broad_fold(trial: Trial) -> str:
    """BROAD's kind of trial: its disturbance, or its motion and speed."""
    leaves = [
        g for g in trial.groups if g not in ("all_trials", "undisturbed", "disturbed", "no_breaks", "with_breaks")
    ]
    motion = [g for g in leaves if g in ("rotation", "translation", "combined")]
    speed = [g for g in leaves if g in ("slow", "fast")]
    if motion and speed:
        return f"{motion[0]} {speed[0]}"
    return leaves[-1] if leaves else trial.name


def tyrex_fold(trial: Trial) -> str:
    """The tyrex trial's motion (AR, BackPocket, ..., the same with and without perturbations)."""
    return trial.groups[-1] if trial.groups else trial.name


@dataclass
class Dataset:
    name: str
    trials: list[Trial]
    fold: Callable[[Trial], str]

    def folds(self) -> dict[str, list[str]]:
        out: dict[str, list[str]] = {}
        for trial in self.trials:
            out.setdefault(self.fold(trial), []).append(trial.name)
        return out


def score(trial: Trial, quaternions: np.ndarray) -> np.ndarray:
    s = rmse(orientation_errors(quaternions, trial.truth, trial.movement))
    return np.array([s.total, s.heading, s.inclination])


def _settings(filter_name: str, overrides: Mapping[str, float]) -> EstimatorSettings:
    if filter_name == "laban":
        return dataclasses.replace(LabanFilterSettings(), **overrides)
    return dataclasses.replace(SmoothFilterSettings(), **overrides)


def run(filter_name: str, trials: Sequence[Trial], overrides: Mapping[str, float]) -> Scores:
    settings = _settings(filter_name, overrides)
    return {
        t.name: score(
            t,
            estimate(
                t.gyroscope, t.accelerometer, t.magnetometer, t.dt, filter=filter_name, settings=settings
            ).quaternions,
        )
        for t in trials
    }


def mean_total(scores: Scores, names: Sequence[str]) -> float:
    return float(np.mean([scores[n][0] for n in names]))


@dataclass
class SettingStudy:
    """One setting: the error of every candidate on every trial, and which candidate each
    held-out fold's training set chose."""

    setting: str
    default: float
    candidates: tuple[float, ...]
    scores: dict[float, Scores]  #: candidate → per-trial scores
    chosen: dict[str, float]  #: fold → the candidate its training set chose


@dataclass
class Validation:
    """An estimator validated over several datasets at once (folds are groups of trials
    within each dataset; the choice is made on all other trials of every dataset)."""

    filter: str
    datasets: dict[str, list[str]]  #: dataset → its trial names
    fit: Scores  #: defaults, every trial
    held_out: Scores  #: each trial with the settings chosen without its group
    studies: list[SettingStudy]
    folds: dict[str, list[str]]  #: "dataset: group" → trial names
    seconds: float


def objective(scores: Scores, reference: Scores, datasets: Mapping[str, Sequence[str]], names: set[str]) -> float:
    """What a choice minimises: over the datasets, the mean of (mean total error / the
    reference filter's on the same trials), counting only `names`: the ratio the
    project is judged by, each dataset weighing the same."""
    ratios = []
    for members in datasets.values():
        kept = [n for n in members if n in names]
        if kept:
            ratios.append(mean_total(scores, kept) / mean_total(reference, kept))
    return float(np.mean(ratios))


def _choose(scores: dict[float, Scores], default: float, judge: Callable[[Scores], float]) -> float:
    """The candidate with the lowest objective; the default unless another beats it by
    more than 0.1 % (a tie is no reason to move)."""
    best = min(scores, key=lambda value: judge(scores[value]))
    return best if judge(scores[best]) < judge(scores[default]) * 0.999 else default


def validate(
    filter_name: str,
    datasets: Sequence[Dataset],
    candidates: Mapping[str, tuple[float, ...]],
    reference: Scores,
) -> Validation:
    started = time.perf_counter()
    trials = [t for d in datasets for t in d.trials]
    members = {d.name: [t.name for t in d.trials] for d in datasets}
    folds = {f"{d.name}: {group}": names for d in datasets for group, names in d.folds().items()}
    defaults = _settings(filter_name, {})
    fit = run(filter_name, trials, {})
    everyone = {t.name for t in trials}
    studies = []
    for setting, values in candidates.items():
        default = float(getattr(defaults, setting))
        scores = {v: fit if v == default else run(filter_name, trials, {setting: v}) for v in values}
        scores.setdefault(default, fit)
        chosen = {}
        for fold, held in folds.items():
            training = everyone - set(held)
            chosen[fold] = _choose(scores, default, lambda s, kept=training: objective(s, reference, members, kept))
        studies.append(SettingStudy(setting, default, tuple(sorted(scores)), scores, chosen))
    held_out: Scores = {}
    by_name = {t.name: t for t in trials}
    for fold, held in folds.items():
        overrides = {s.setting: s.chosen[fold] for s in studies if s.chosen[fold] != s.default}
        if overrides:
            held_out.update(run(filter_name, [by_name[n] for n in held], overrides))
        else:
            held_out.update({n: fit[n] for n in held})
    return Validation(filter_name, members, fit, held_out, studies, folds, time.perf_counter() - started)


# --- the report ------------------------------------------------------------------------------


def _value(value: float) -> str:
    return "∞" if math.isinf(value) else f"{value:g}"


def markdown(
    validations: dict[str, Validation],
    references: dict[str, Scores],
    previous: dict[str, Scores],
    reference_for: Mapping[str, str],
) -> list[str]:
    """validations[filter]; references and previous[name] → scores over every trial;
    reference_for[filter] names the reference it is compared with."""
    lines = [
        "## Validation: the defaults scored on trials their choice did not see",
        "",
        "Each default chosen by comparing values is chosen again by a fixed procedure. The trials of both "
        "datasets (BROAD's 20 shared trials in 9 groups by kind; the tyrex trials in 8 groups by motion) form "
        "17 folds; for each fold held out, every setting takes the candidate that minimises the ratio to the "
        "reference filter on all other trials (each dataset weighing the same; the default unless another "
        "beats it by 0.1 %), the others at their defaults, and those choices together run on the held-out "
        "group. *Held out* is the mean over a dataset's trials of the error so obtained; *fit set* is the "
        "defaults, which were chosen on all these trials. The reference filters take no settings from us. Mean "
        "of the per-trial RMSE (total), degrees; ratio to the reference in brackets; the worst group is the "
        "held-out group whose ratio to the reference is highest.",
        "",
        "| estimator | dataset | fit set | held out | reference | worst group (held out / reference) |",
        "|---|---|---:|---:|---|---|",
    ]
    for filter_name, v in validations.items():
        ref_name = reference_for[filter_name]
        ref_scores = references[ref_name]
        for dataset, names in v.datasets.items():
            ref = mean_total(ref_scores, names)
            fit, held = mean_total(v.fit, names), mean_total(v.held_out, names)
            groups = [(f, n) for f, n in v.folds.items() if f.startswith(dataset + ":")]
            worst = max(groups, key=lambda item: mean_total(v.held_out, item[1]) / mean_total(ref_scores, item[1]))
            ratio = mean_total(v.held_out, worst[1]) / mean_total(ref_scores, worst[1])
            lines.append(
                f"| {filter_name} | {dataset} | {fit:.2f} ({fit / ref:.2f}) | **{held:.2f} ({held / ref:.2f})** | "
                f"{ref_name} {ref:.2f} | {worst[0].split(': ', 1)[1]}: {ratio:.2f} |"
            )
        for name, scores in previous.items():
            if not name.startswith(filter_name):
                continue
            for dataset, names in v.datasets.items():
                value, ref = mean_total(scores, names), mean_total(ref_scores, names)
                lines.append(f"| {name} | {dataset} | {value:.2f} ({value / ref:.2f}) | | {ref_name} | |")
    datasets = next(iter(validations.values())).datasets
    for name, scores in references.items():
        for dataset, names in datasets.items():
            lines.append(f"| {name} | {dataset} | {mean_total(scores, names):.2f} | | | |")
    lines += [
        "",
        "What each setting's candidates score (mean total RMSE over each dataset's trials, degrees; the default "
        "in bold) and which candidate the 17 held-out folds chose:",
        "",
        "| estimator | setting | BROAD | tyrex | folds' choice |",
        "|---|---|---|---|---|",
    ]
    for filter_name, v in validations.items():
        for study in v.studies:
            cells = []
            for names in v.datasets.values():
                cells.append(", ".join(
                    (f"**{_value(c)}: {mean_total(study.scores[c], names):.3f}**" if c == study.default else
                     f"{_value(c)}: {mean_total(study.scores[c], names):.3f}")
                    for c in study.candidates
                ))  # fmt: skip
            counts: dict[float, int] = {}
            for value in study.chosen.values():
                counts[value] = counts.get(value, 0) + 1
            choice = ", ".join(f"{_value(c)} ×{n}" for c, n in sorted(counts.items()))
            lines.append(f"| {filter_name} | {study.setting} | {' | '.join(cells)} | {choice} |")
    lines.append("")
    return lines


def scores_from(report: BroadReport) -> dict[str, Scores]:
    """Per estimator, per trial (total, heading, inclination) of a report already run."""
    out: dict[str, Scores] = {}
    for trial, cells in report.trials.items():
        for name, summary in cells.items():
            out.setdefault(name, {})[trial] = np.array([summary.total, summary.heading, summary.inclination])
    return out


def section(datasets: Sequence[Dataset], reports: Sequence[BroadReport]) -> list[str]:
    """Validates laban and smooth over the datasets; the reference filters' scores come
    from reports already run on the same trials, and the previous estimators run here.
    Returns the report's lines (printing progress)."""
    import previous

    trials = [t for d in datasets for t in d.trials]
    references: dict[str, Scores] = {}
    for report in reports:
        for name, per_trial in scores_from(report).items():
            if not name.startswith("Laban"):
                references.setdefault(name, {}).update(per_trial)
    reference_for = {"laban": "VQF 9D", "smooth": "VQF offline"}
    missing = [r for r in reference_for.values() if r not in references]
    if missing:
        print(f"{', '.join(missing)} not installed (`make bench` installs vqf): the validation section is left out")
        return []
    validations = {}
    for filter_name, candidates in (("laban", LABAN_CANDIDATES), ("smooth", SMOOTH_CANDIDATES)):
        v = validate(filter_name, datasets, candidates, references[reference_for[filter_name]])
        validations[filter_name] = v
        for dataset, names in v.datasets.items():
            print(f"validation, {filter_name} on {dataset}: fit set {mean_total(v.fit, names):.3f}°, held out "
                  f"{mean_total(v.held_out, names):.3f}° ({v.seconds:.0f} s)")  # fmt: skip
    before: dict[str, Scores] = {}
    try:
        old, keep = previous.estimators()
        with keep:
            for label, estimator in old.items():
                before[label] = {
                    t.name: score(t, estimator(t.gyroscope, t.accelerometer, t.magnetometer,
                                               np.broadcast_to(t.dt, (t.samples,))))
                    for t in trials
                }  # fmt: skip
    except RuntimeError as error:
        print(f"the previous estimator is left out: {error}")
    return markdown(validations, references, before, reference_for)
