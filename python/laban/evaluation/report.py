"""Accuracy tables as text and JSON: per estimator, per BROAD trial and group."""

from __future__ import annotations

from collections.abc import Mapping

from .metrics import ErrorSummary


def summary_dict(summary: ErrorSummary) -> dict[str, float | int]:
    """An ErrorSummary as JSON-ready numbers (degrees, samples)."""
    return {
        "total_deg": round(summary.total, 4),
        "heading_deg": round(summary.heading, 4),
        "inclination_deg": round(summary.inclination, 4),
        "samples": summary.samples,
    }


def table(rows: Mapping[str, Mapping[str, ErrorSummary]], first_column: str) -> str:
    """A text table: one row per key of `rows`, one column group per estimator, each
    with total / heading / inclination RMSE in degrees, and the samples scored."""
    estimators = list(next(iter(rows.values())).keys()) if rows else []
    width = max([len(first_column), len("RMSE, degrees"), *(len(name) for name in rows)])
    head = f"{first_column:<{width}}" + "".join(f" | {name:^23}" for name in estimators)
    units = f"{'RMSE, degrees':<{width}}" + " | total heading  incl  " * len(estimators)
    lines = [head, units.rstrip(), "-" * len(head)]
    for name, by_estimator in rows.items():
        cells = "".join(
            f" | {s.total:6.2f} {s.heading:7.2f} {s.inclination:6.2f} " for s in (by_estimator[e] for e in estimators)
        )
        lines.append(f"{name:<{width}}{cells.rstrip()}")
    return "\n".join(lines)
