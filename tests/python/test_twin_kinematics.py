"""The exact kinematics under the twin's rigid-body scenarios: jets against central
differences, ramped rates against the trapezoid of their rate, and a closed lap."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

from laban.twin.jets import Jet, envelope, sine_wave
from laban.twin.paths import Route
from laban.twin.ramps import RampedRate

STEP_S = 1e-3


def numerical_derivative(values: np.ndarray, step: float) -> np.ndarray:
    return np.gradient(values, step, axis=0, edge_order=2)


def test_jets_follow_the_product_and_chain_rules():
    rng = np.random.default_rng(1)
    t = np.arange(0.0, 3.0, 1e-4)
    angle = sine_wave(t, 0.8, 1.3, 0.4) + Jet.time(t) * Jet.time(t) * 0.2
    axis = rng.normal(size=3)
    vector = Jet.stack(angle.cos(), angle * angle.sin(), Jet.time(t)) * envelope(t, 1.0, 2.0, 0.5)
    turned = (vector + rng.normal(size=3)).turned(axis / np.linalg.norm(axis), angle * 1.7)
    first = numerical_derivative(turned.value, 1e-4)
    second = numerical_derivative(first, 1e-4)
    # Central differences err by h²/6 x⁽³⁾ and h²/12 x⁽⁴⁾ (h = 0.1 ms): about 1e-6 of the
    # values here; a wrong rule (a missing 2 f' g', a sign) errs by the values themselves.
    inner = slice(10, -10)  # away from the one-sided ends
    assert np.abs(turned.second).max() > 10.0
    np.testing.assert_allclose(turned.first[inner], first[inner], atol=1e-4)
    np.testing.assert_allclose(turned.second[inner], second[inner], atol=1e-3)


def test_ramped_rate_integrates_its_rate_and_is_smooth_at_the_knots():
    profile = RampedRate(1.0, 0.5).hold(1.0).ramp_to(-2.0, 1.5).hold(0.7).ramp_to(0.0, 0.4)
    t = np.arange(-0.5, 5.0, 1e-4)
    value, rate = profile.value(t), profile.rate(t)
    integral = 1.0 + cumulative_trapezoid(rate.value, t, initial=0.0) - 0.5 * 0.5
    np.testing.assert_allclose(value.value, integral, atol=1e-8)
    np.testing.assert_allclose(value.first, rate.value)
    np.testing.assert_allclose(rate.first, numerical_derivative(rate.value, 1e-4), atol=1e-5)
    np.testing.assert_allclose(rate.second, numerical_derivative(rate.first, 1e-4), atol=1e-3)
    # No jump at a knot, up to the rate's second derivative.
    for knot in profile.knots:
        left, right = profile.rate(np.array([knot - 1e-9])), profile.rate(np.array([knot + 1e-9]))
        for a, b in ((left.value, right.value), (left.first, right.first), (left.second, right.second)):
            assert a[0] == pytest.approx(b[0], abs=1e-6)
    assert profile.value_at_end == pytest.approx(value.value[-1])  # the rate ends at 0


def test_a_lap_closes_on_itself():
    route = Route(np.radians(30.0)).go_straight(1.0).change_speed(1.4, 1.0, 0.4)
    start_time = route.duration
    route.lap(3, lambda r, degrees: r.go_straight(2.5).turn(-degrees, 70.0, 0.3))
    path = route.path()
    t = np.arange(0.0, route.duration, STEP_S)
    jet = path.jet(t)
    start = path.positions(np.array([start_time]))[0]
    end = path.positions(np.array([route.duration]))[0]
    heading = path.heading.value(np.array([start_time, route.duration])).value
    assert heading[1] - heading[0] == pytest.approx(-2.0 * np.pi)
    np.testing.assert_allclose(end, start, atol=1e-9)
    # The quadrature's positions against the trapezoid of the exact velocity.
    np.testing.assert_allclose(jet.value, cumulative_trapezoid(jet.first, t, axis=0, initial=0.0), atol=1e-6)
    assert np.ptp(jet.value[:, :2], axis=0).max() > 4.0  # it did travel
