"""Plots are written as real images, for logs with and without truth."""

from __future__ import annotations

import numpy as np
import pytest

from laban import plots, twin
from laban.logfile import Log

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def simulated_log() -> Log:
    return twin.simulate("tour", 20.0, 100.0, seed=1).log


def test_traces_with_truth(tmp_path, simulated_log):
    path = plots.save(plots.plot_traces(simulated_log), tmp_path / "traces.png")
    data = path.read_bytes()
    assert data.startswith(PNG_SIGNATURE) and len(data) > 50_000


def test_magnetometer_projections(tmp_path, simulated_log):
    figure = plots.plot_magnetometer(simulated_log, field_ut=45.0)
    assert [ax.get_xlabel() for ax in figure.axes] == ["mx (µT)", "my (µT)", "mx (µT)"]
    path = plots.save(figure, tmp_path / "mag.svg")
    assert path.read_text().lstrip().startswith("<?xml")


def test_magnetometer_plot_needs_magnetometer_columns(simulated_log):
    no_mag = Log(t=simulated_log.t, acc=simulated_log.acc, gyr=simulated_log.gyr)
    with pytest.raises(ValueError, match="no magnetometer columns"):
        plots.plot_magnetometer(no_mag)


def test_group_bars_are_linear_and_labelled_with_their_values():
    from laban.evaluation.metrics import ErrorSummary

    groups = {
        "slow": {"laban": ErrorSummary(1.27, 0.9, 0.5, 10), "seed": ErrorSummary(1.98, 1.5, 0.8, 10)},
        "fast": {"laban": ErrorSummary(3.10, 2.0, 1.0, 10), "seed": ErrorSummary(7.45, 6.0, 2.0, 10)},
    }
    figure = plots.plot_group_bars(groups, "groups")
    ax = figure.axes[0]
    assert ax.get_yscale() == "linear"
    labels = sorted(float(text.get_text()) for text in ax.texts)
    assert labels == [1.27, 1.98, 3.10, 7.45]
    heights = sorted(round(bar.get_height(), 2) for bar in ax.patches)
    assert heights == labels


def test_trace_title_names_the_filter_and_the_calibration(simulated_log):
    import dataclasses

    replayed = dataclasses.replace(
        simulated_log,
        meta={**simulated_log.meta, "estimator": "smooth", "calibrated": "gyro,mag", "calibration": "cal.json"},
    )
    title = plots.plot_traces(replayed).get_suptitle()
    assert "filter smooth" in title and "calibrated (gyro,mag by cal.json)" in title and "declination" in title
    assert "filter" not in plots.plot_traces(simulated_log).get_suptitle()


def test_fit_figure_has_no_blank_panel():
    import numpy as np

    from laban.calibration import calibrate_magnetometer

    rng = np.random.default_rng(3)
    directions = rng.normal(size=(2000, 3))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    raw = directions * 45.0 @ np.diag([1.1, 0.95, 1.0]) + [10.0, -5.0, 3.0] + rng.normal(0, 0.2, (2000, 3))
    fit = calibrate_magnetometer(raw, 45.0)
    figure = plots.plot_magnetometer_fit(raw, fit, "fit")
    summary = figure.axes[3]
    assert not summary.axison
    text = summary.texts[0].get_text()
    assert "hard iron (µT)" in text and f"{fit.hard_iron[0]:7.2f}" in text and "coverage" in text


def test_each_heading_error_is_against_its_own_truth():
    """Two recordings of a tour need not start on the same sample: each series' error
    (the lower panel, and the RMS in its legend) is against its own truth."""
    t = np.arange(0.0, 10.0, 0.1)
    truth_a = np.mod(36.0 * t, 360.0)
    truth_b = np.mod(36.0 * t + 90.0, 360.0)  # the same tour, a quarter turn later
    series = {"a": (t, np.mod(truth_a + 2.0, 360.0), truth_a), "b": (t, np.mod(truth_b - 3.0, 360.0), truth_b)}
    figure = plots.plot_headings(series, "test")
    errors = {line.get_label().split(" ")[0]: line.get_ydata() for line in figure.axes[1].get_lines()}
    np.testing.assert_allclose(errors["a"], 2.0, atol=1e-9)
    np.testing.assert_allclose(errors["b"], -3.0, atol=1e-9)
    labels = [line.get_label() for line in figure.axes[1].get_lines()]
    assert labels == ["a (RMS 2.00°)", "b (RMS 3.00°)"]
