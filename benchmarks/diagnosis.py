"""What made the previous estimator fail on strong translation, and what the new one
does there: the states over time on the trials where the previous one lost most against
VQF (issue 8, section 2), drawn for docs/estimators.md.

For each trial: the inclination and heading errors of the previous laban, of today's
and of VQF 9D; the previous laban's push weight (the share of its tilt gain that its
push rejection kept) and its field weight (the share of the heading correction its
heading rejection kept); today's rest and disturbance verdicts; the accelerometer's norm.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from laban.estimators import LabanFilter
from laban.evaluation.metrics import orientation_errors
from laban.evaluation.trial import Trial


def _smooth(values: np.ndarray, samples: int) -> np.ndarray:
    """A running mean over `samples` (for legible weights)."""
    kernel = np.ones(samples) / samples
    return np.convolve(values, kernel, mode="same")


def plot_trial(trial: Trial, vqf: np.ndarray, library: object, path: Path) -> Path:
    import matplotlib.pyplot as plt
    import previous

    from laban import plots

    dt = np.broadcast_to(trial.dt, (trial.samples,))
    before, states = previous.laban_states(library, trial.gyroscope, trial.accelerometer, trial.magnetometer, dt)
    filter_ = LabanFilter()
    now = np.empty((trial.samples, 4))
    still = np.zeros(trial.samples, dtype=bool)
    disturbed = np.zeros(trial.samples, dtype=bool)
    step = 200
    for start in range(0, trial.samples, step):
        stop = min(start + step, trial.samples)
        now[start:stop] = filter_.run(
            trial.gyroscope[start:stop], trial.accelerometer[start:stop], trial.magnetometer[start:stop],
            dt[start:stop],
        )  # fmt: skip
        still[start:stop] = filter_.diagnostics.still
        disturbed[start:stop] = filter_.diagnostics.magnetometer_disturbed
    t = np.cumsum(dt) - dt[0]
    rate = 1.0 / float(np.median(dt))
    figure, axes = plt.subplots(4, 1, figsize=(12, 10), sharex=True, layout="constrained")
    for label, quaternions, width in (("previous laban", before, 0.6), ("laban", now, 0.6), ("VQF 9D", vqf, 0.6)):
        errors = orientation_errors(quaternions, trial.truth, trial.movement)
        counted = errors.counted
        axes[0].plot(t[counted], errors.inclination[counted], lw=width, label=label)
        axes[1].plot(t[counted], errors.heading[counted], lw=width, label=label)
    axes[0].set_ylabel("inclination error (°)")
    axes[1].set_ylabel("heading error (°)")
    axes[0].legend(fontsize=8, ncol=3)
    second = int(rate)
    axes[2].plot(t, _smooth(states[:, 0], second), lw=0.8, label="previous: push weight (1 s mean)")
    axes[2].plot(t, _smooth(states[:, 1], second), lw=0.8, label="previous: field weight (1 s mean)")
    axes[2].plot(t, 1.05 + 0.1 * still, lw=0.8, label="laban: at rest")
    axes[2].plot(t, 1.25 + 0.1 * disturbed, lw=0.8, label="laban: field disturbed")
    axes[2].set_ylabel("weights, verdicts")
    axes[2].legend(fontsize=8, ncol=2)
    axes[3].plot(t, np.linalg.norm(trial.accelerometer, axis=1), lw=0.4)
    axes[3].set_ylabel("|accelerometer| (m/s²)")
    axes[3].set_xlabel("time (s)")
    figure.suptitle(f"{trial.name}: the previous laban, today's and VQF")
    return plots.save(figure, path)


def plots_for(trials: list[Trial], vqf: dict[str, np.ndarray], figures: Path) -> list[Path]:
    """One figure per trial, into figures/diagnosis-<trial>.png."""
    import previous

    with tempfile.TemporaryDirectory(prefix="laban-previous-") as directory:
        library = previous.build(Path(directory))
        return [plot_trial(t, vqf[t.name], library, figures / f"diagnosis-{t.name}.png") for t in trials]
