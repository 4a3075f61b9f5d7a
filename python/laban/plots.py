"""Plots a person would rather look at than read: sensor traces, estimated against
true angles, and magnetometer clouds in three projections (the seed's figures 7-8).
Matplotlib with the non-interactive Agg backend; every axis carries its unit."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure
from numpy.typing import NDArray

from .calibration.magnetometer import MagnetometerCalibration
from .evaluation.metrics import ErrorSeries, ErrorSummary
from .geometry import euler_from_quaternion, wrap_180
from .logfile import Log

AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")


def _title(log: Log) -> str:
    """What the figure shows: the recording, and for an estimate the filter, the
    calibration and the declination it ran with."""
    title = str(log.meta.get("source", "Laban log"))
    estimator = log.meta.get("estimator")
    if estimator is None:
        return title
    calibrated = log.meta.get("calibrated")
    if calibrated in (None, "", "none", "nothing"):
        calibration = "uncalibrated"
    else:
        by = log.meta.get("calibration")
        calibration = f"calibrated ({calibrated}{f' by {by}' if by else ''})"
    declination = log.meta.get("declination_deg")
    heading = f"declination {float(declination):+.2f}°" if isinstance(declination, (int, float)) else "magnetic"
    return f"{title}\nestimate: filter {estimator}, {calibration}, {heading}"


def _wrapped_line(axes: Axes, t: NDArray[np.float64], heading: NDArray[np.float64], **style: object) -> None:
    """Draws a 0..360° heading without the vertical jumps at the wrap."""
    jumps = np.abs(np.diff(heading)) > 180.0
    values = heading.copy()
    values[1:][jumps] = np.nan
    axes.plot(t, values, **style)  # type: ignore[arg-type]


def _shade_movement(axes: Axes, log: Log) -> None:
    movement = log.extra.get("movement")
    if movement is None:
        return
    axes.fill_between(
        log.t, 0, 1, where=movement > 0.5, transform=axes.get_xaxis_transform(), color="0.9", zorder=0, lw=0
    )


def plot_traces(log: Log) -> Figure:
    """Sensors against time, and roll/pitch/heading (truth and estimate) when present."""
    angles = log.truth is not None or log.euler is not None
    rows = 3 + (3 if angles else 0)
    figure, axes = plt.subplots(rows, 1, sharex=True, figsize=(11, 2.0 * rows + 0.6), layout="constrained")
    panels = [
        (log.acc, "accelerometer (m/s²)"),
        (np.degrees(log.gyr), "gyroscope (°/s)"),
        (log.mag, "magnetometer (µT)"),
    ]
    for ax, (values, label) in zip(axes[:3], panels, strict=True):
        _shade_movement(ax, log)
        if values is None:
            ax.text(0.5, 0.5, "no magnetometer columns", ha="center", va="center", transform=ax.transAxes)
        else:
            present = np.all(np.isfinite(values), axis=1)
            for i, name in enumerate("xyz"):
                style = {"marker": ".", "ms": 1.5, "ls": "none"} if label.startswith("magnetometer") else {"lw": 0.7}
                ax.plot(log.t[present], values[present, i], color=AXIS_COLOURS[i], label=name, **style)
            ax.legend(loc="upper right", ncol=3, fontsize=8, markerscale=6)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    if angles:
        truth = euler_from_quaternion(log.truth) if log.truth is not None else None
        estimate = log.euler
        for i, (ax, name) in enumerate(zip(axes[3:], ("roll", "pitch", "heading"), strict=True)):
            _shade_movement(ax, log)
            for values, label, colour in ((truth, "truth", "k"), (estimate, "estimate", "tab:orange")):
                if values is None:
                    continue
                style = {"color": colour, "lw": 1.0 if label == "truth" else 0.8, "label": label}
                if name == "heading":
                    _wrapped_line(ax, log.t, values[:, i], **style)
                else:
                    ax.plot(log.t, values[:, i], **style)
            ax.set_ylabel(f"{name} (°)")
            ax.grid(alpha=0.3)
            ax.legend(loc="upper right", fontsize=8)
        axes[-1].set_ylim(0, 360)
        axes[-1].set_yticks([0, 90, 180, 270, 360])
    axes[-1].set_xlabel("time (s)")
    figure.suptitle(_title(log))
    return figure


def plot_magnetometer(log: Log, calibrated: NDArray[np.float64] | None = None, field_ut: float | None = None) -> Figure:
    """The magnetometer cloud in the XY, YZ and XZ planes (raw, and calibrated if given).

    A calibrated cloud is a sphere centred on 0 of the local field's radius; the raw
    one is an offset ellipsoid (hard and soft iron), as in the seed's figures 7 and 8.
    """
    if log.mag is None:
        raise ValueError("the log has no magnetometer columns (mx, my, mz) to plot")
    raw = log.mag[np.all(np.isfinite(log.mag), axis=1)]
    figure, axes = plt.subplots(1, 3, figsize=(15, 5.2), layout="constrained")
    planes = ((0, 1), (1, 2), (0, 2))
    for ax, (i, j) in zip(axes, planes, strict=True):
        ax.plot(raw[:, i], raw[:, j], ".", ms=1.5, color="tab:red", alpha=0.5, label="raw")
        if calibrated is not None:
            good = calibrated[np.all(np.isfinite(calibrated), axis=1)]
            ax.plot(good[:, i], good[:, j], ".", ms=1.5, color="tab:blue", alpha=0.5, label="calibrated")
        if field_ut:
            circle = np.linspace(0, 2 * np.pi, 200)
            ax.plot(
                field_ut * np.cos(circle),
                field_ut * np.sin(circle),
                "k--",
                lw=0.8,
                label=f"{field_ut:.1f} µT",
            )
        ax.axhline(0, color="0.6", lw=0.5)
        ax.axvline(0, color="0.6", lw=0.5)
        ax.set_xlabel(f"m{'xyz'[i]} (µT)")
        ax.set_ylabel(f"m{'xyz'[j]} (µT)")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8, markerscale=6)
    figure.suptitle(f"{_title(log)}: magnetometer, {len(raw)} samples")
    return figure


def save(figure: Figure, path: str | Path) -> Path:
    """Writes a figure (format from the suffix: .png, .svg, .pdf) through a temporary
    file (`laban.outputs.atomic_write`) and closes it."""
    from .outputs import OutputError, atomic_write

    path = Path(path)
    kind = path.suffix.lower().lstrip(".")
    supported = figure.canvas.get_supported_filetypes()
    try:
        if kind not in supported:
            raise OutputError(f"{path}: cannot draw a .{kind} file; name it .png, .svg or .pdf")
        with atomic_write(path, binary=True) as handle:
            figure.savefig(handle, dpi=120, format=kind)
    finally:
        plt.close(figure)
    return path


def plot_calibration(
    raw: NDArray[np.float64],
    calibrated: NDArray[np.float64],
    counts: NDArray[np.int64],
    field_ut: float,
    title: str,
    summary: str = "",
) -> Figure:
    """Raw against calibrated magnetometer readings in three projections, with the
    fitted sphere, and the sphere of directions coloured by how many readings fell in
    each equal-area bin (grey: none); `summary` (the fit's figures) beside the map."""
    from .calibration import coverage as cover

    figure = plt.figure(figsize=(15, 9.5), layout="constrained")
    grid = figure.add_gridspec(2, 3, height_ratios=[1.0, 0.8])
    circle = np.linspace(0, 2 * np.pi, 200)
    for column, (i, j) in enumerate(((0, 1), (1, 2), (0, 2))):
        ax = figure.add_subplot(grid[0, column])
        ax.plot(raw[:, i], raw[:, j], ".", ms=1.5, color="tab:red", alpha=0.4, label="raw")
        ax.plot(calibrated[:, i], calibrated[:, j], ".", ms=1.5, color="tab:blue", alpha=0.4, label="calibrated")
        ax.plot(field_ut * np.cos(circle), field_ut * np.sin(circle), "k--", lw=0.9, label=f"{field_ut:.1f} µT")
        ax.set_xlabel(f"m{'xyz'[i]} (µT)")
        ax.set_ylabel(f"m{'xyz'[j]} (µT)")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8, markerscale=6)
    text = figure.add_subplot(grid[1, 0])
    text.axis("off")
    text.text(0.0, 1.0, summary, va="top", ha="left", family="monospace", fontsize=9, transform=text.transAxes)
    ax = figure.add_subplot(grid[1, 1:], projection="mollweide")
    z_edges = np.linspace(-1.0, 1.0, cover.BANDS + 1)
    latitude_edges = np.arcsin(z_edges)
    longitude_edges = np.linspace(-np.pi, np.pi, cover.SECTORS + 1)
    grid_counts = counts.reshape(cover.BANDS, cover.SECTORS).astype(float)
    shown = np.ma.masked_where(grid_counts == 0, grid_counts)
    colours = plt.get_cmap("viridis").with_extremes(bad="0.8")
    norm = LogNorm(vmin=1, vmax=max(float(grid_counts.max()), 2.0))
    mesh = ax.pcolormesh(longitude_edges, latitude_edges, shown, cmap=colours, norm=norm, shading="flat")
    figure.colorbar(mesh, ax=ax, shrink=0.8, label="readings per bin (grey: none)")
    ax.set_xticklabels([])
    ax.set_yticklabels([])
    for name, axis in cover.FACES:
        lon, lat = np.arctan2(axis[1], axis[0]), np.arcsin(axis[2])
        lon = min(lon, np.pi * 0.97)  # -X sits on the map's edge
        label = name.split(" (")[1].rstrip(")").split(",")[0]
        ax.text(
            lon,
            lat * 0.92,
            label,
            ha="center",
            va="center",
            fontsize=10,
            weight="bold",
            bbox={"boxstyle": "round", "fc": "white", "alpha": 0.8},
        )
    covered = 100.0 * np.mean(counts >= 2)
    ax.set_title(f"directions of the calibrated field in the body frame: {covered:.0f} % of bins covered")
    ax.grid(alpha=0.3)
    figure.suptitle(title)
    return figure


def plot_magnetometer_fit(raw: NDArray[np.float64], fit: MagnetometerCalibration, title: str) -> Figure:
    """plot_calibration for a fitted magnetometer: the raw readings (NaN rows dropped),
    corrected by the fit (C core), and their coverage of directions."""
    from .calibration.coverage import BINS, bin_of

    present = raw[np.all(np.isfinite(raw), axis=1)]
    corrected = fit.apply(present)
    counts = np.bincount(bin_of(corrected), minlength=BINS)
    q = fit.quality
    summary = "\n".join(
        [
            "hard iron (µT)  " + "  ".join(f"{v:7.2f}" for v in fit.hard_iron),
            "soft iron       "
            + "\n                ".join("  ".join(f"{v:7.4f}" for v in row) for row in fit.soft_iron),
            f"field           {q.field_ut:.2f} µT",
            f"spread          {q.spread_ut:.3f} µT ({q.spread_percent:.2f} %; raw {q.raw_spread_percent:.1f} %)",
            f"coverage        {q.coverage_percent:.0f} % of directions",
            f"readings        {q.samples} ({q.outliers} outliers rejected)",
            f"predicted error {q.uncertainty_percent:.3f} % of the field",
        ]
    )
    return plot_calibration(present, corrected, counts, float(q.field_ut), title, summary)


def plot_errors(t: NDArray[np.float64], series: Mapping[str, ErrorSeries], title: str) -> Figure:
    """Heading and inclination error against time, one line per estimator."""
    figure, axes = plt.subplots(2, 1, sharex=True, figsize=(11, 5.6), layout="constrained")
    for name, errors in series.items():
        for ax, values, label in ((axes[0], errors.heading, "heading"), (axes[1], errors.inclination, "inclination")):
            shown = np.where(errors.counted, values, np.nan)
            rms = float(np.sqrt(np.nanmean(shown**2))) if np.any(errors.counted) else float("nan")
            ax.plot(t, shown, lw=0.8, label=f"{name} (RMS {rms:.2f}°)")
            ax.set_ylabel(f"{label} error (°)")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
        ax.set_ylim(bottom=0)
    axes[-1].set_xlabel("time (s)")
    figure.suptitle(title)
    return figure


def plot_group_bars(groups: Mapping[str, Mapping[str, ErrorSummary]], title: str) -> Figure:
    """Mean total RMSE per group, one bar per estimator, each labelled with its value
    (a linear scale: 1.27 looks as much smaller than 1.98 as it is)."""
    names = list(groups)
    estimators = list(next(iter(groups.values())).keys()) if groups else []
    figure, ax = plt.subplots(figsize=(14.0, 5.2), layout="constrained")
    width = 0.84 / max(1, len(estimators))
    x = np.arange(len(names))
    for i, estimator in enumerate(estimators):
        values = [groups[g][estimator].total for g in names]
        bars = ax.bar(x + (i - (len(estimators) - 1) / 2) * width, values, width, label=estimator)
        ax.bar_label(bars, fmt="%.2f", fontsize=7, rotation=90, padding=2)
    ax.set_xticks(x, names, rotation=30, ha="right")
    ax.set_ylabel("mean total RMSE (°)")
    ax.margins(y=0.15)
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize=8, ncol=3)
    ax.set_title(title)
    return figure


def plot_headings(
    series: Mapping[str, tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]], title: str
) -> Figure:
    """Heading against time and each series' error against its own truth (wrapped into
    ±180°). `series`: name -> (t in s, heading, true heading), degrees 0..360; the first
    series' truth is drawn."""
    figure, axes = plt.subplots(2, 1, sharex=True, figsize=(11, 6), layout="constrained")
    for index, (name, (t, heading, truth)) in enumerate(series.items()):
        if index == 0:
            _wrapped_line(axes[0], t, truth, color="k", lw=2.0, label="truth")
        error = wrap_180(heading - truth)
        rms = float(np.sqrt(np.nanmean(error**2)))
        _wrapped_line(axes[0], t, heading, lw=0.9, label=name)
        axes[1].plot(t, error, lw=0.9, label=f"{name} (RMS {rms:.2f}°)")
    axes[0].set_ylabel("heading (°)")
    axes[0].set_ylim(0, 360)
    axes[1].set_ylabel("heading error (°)")
    axes[1].set_xlabel("time (s)")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    figure.suptitle(title)
    return figure
