"""Accuracy of an estimate against a log's ground truth (``laban evaluate LOG``).

The truth columns ``true_qw..true_qz`` are body → NWU with true north; the estimate
must then use the place's declination (replay.declination_for finds it) or its
heading error holds the declination. The first second (the estimators' start-up)
and samples where the log has a ``movement`` column equal to 0 (BROAD's rest
phases, as BROAD's metric does) are left out.
"""

from __future__ import annotations

import warnings

import numpy as np

from ..logfile import Log, LogWarning
from .metrics import ErrorSeries, ErrorSummary, orientation_errors, rmse


class TruthError(ValueError):
    """The log has no ground truth to compare with."""


#: Seconds at the start of a log left out of the errors: the estimators' start-up
#: (the first heading comes with the first magnetometer sample; averages settle).
START_UP_S = 1.0
#: Warned when fewer samples are scored: an RMSE over fewer says little.
FEW_SAMPLES = 100


def scored_samples(log: Log, skip_s: float = START_UP_S) -> np.ndarray:
    """The samples that count: after the first `skip_s` seconds, and where the log's
    ``movement`` column (if any) is set."""
    scored = np.asarray(log.t) >= float(log.t[0]) + skip_s
    movement = log.extra.get("movement")
    if movement is not None:
        scored &= np.asarray(movement) > 0.5
    return scored


def log_errors(log: Log, quaternions: np.ndarray, skip_s: float = START_UP_S) -> tuple[ErrorSeries, ErrorSummary]:
    """Per-sample errors and their RMS of body → NWU `quaternions` against the log's truth
    (the first `skip_s` seconds left out)."""
    if log.truth is None:
        raise TruthError(
            "the log has no truth columns (true_qw true_qx true_qy true_qz): evaluate needs a log from"
            " `laban simulate` or `laban import broad`; use `laban replay` for logs without truth"
        )
    scored = scored_samples(log, skip_s)
    series = orientation_errors(quaternions, log.truth, scored)
    if series.samples == 0:
        raise TruthError("no sample has both a valid estimate and a valid truth quaternion")
    truth_valid = np.all(np.isfinite(log.truth), axis=1) & scored
    no_estimate = int(np.count_nonzero(truth_valid & ~np.all(np.isfinite(quaternions), axis=1)))
    if no_estimate:
        warnings.warn(
            f"the estimate is missing (not finite) on {no_estimate} of the {int(truth_valid.sum())} samples with "
            f"truth: the error is over the other {series.samples} only; look for bad values in the log",
            LogWarning,
            stacklevel=2,
        )
    if series.samples < FEW_SAMPLES:
        warnings.warn(
            f"only {series.samples} samples scored (fewer than {FEW_SAMPLES}): the RMSE says little; "
            "evaluate a longer recording",
            LogWarning,
            stacklevel=2,
        )
    return series, rmse(series)
