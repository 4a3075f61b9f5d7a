"""Accuracy against ground truth: BROAD's orientation error metric, and the recordings
it scores (BROAD's trials, the tyrex smartphone benchmark's), as Trials.

Quaternions are (w, x, y, z), body → Earth, Earth frame North-West-Up; errors in degrees.
"""

from .broad import BroadTrial, evaluate_broad, group_table, load_broad, load_trial
from .metrics import ErrorSeries, ErrorSummary, mean_summary, orientation_errors, rmse
from .trial import Trial
from .tyrex import TyrexTrial, load_tyrex

__all__ = [
    "BroadTrial",
    "ErrorSeries",
    "ErrorSummary",
    "Trial",
    "TyrexTrial",
    "evaluate_broad",
    "group_table",
    "load_broad",
    "load_trial",
    "load_tyrex",
    "mean_summary",
    "orientation_errors",
    "rmse",
]
