"""The seed's two-state Kalman filter (kalman2), run over whole arrays in C.

State x = [position, velocity], control u = acceleration, measurement z = position:
A = [[1, dt], [0, 1]], B = [dt²/2, dt], H = [1, 0], Q = diag(q1, q2), R = r. The
equations are written out in src/core/LabanKalman2.h exactly as the seed derives them.
Units are the caller's, used consistently (e.g. degrees, °/s, °/s², deg², s).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _arrays, _core

DEFAULT_Q1: float = float(_core.KALMAN2_DEFAULT_Q1)
DEFAULT_Q2: float = float(_core.KALMAN2_DEFAULT_Q2)
DEFAULT_R: float = float(_core.KALMAN2_DEFAULT_R)


def kalman2(
    z: ArrayLike,
    u: ArrayLike,
    dt: ArrayLike,
    q1: float = DEFAULT_Q1,
    q2: float = DEFAULT_Q2,
    r: float = DEFAULT_R,
    x0: Sequence[float] = (0.0, 0.0),
    p0: Sequence[Sequence[float]] = ((1.0, 0.0), (0.0, 1.0)),
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Runs kalman2 over N samples: predict with u[k] over dt[k], then update with z[k].

    Args:
        z: (N,) position measurements; NaN means no measurement at that step
            (prediction only).
        u: (N,) control input (acceleration), finite.
        dt: time step in s, a scalar or (N,) values, finite and >= 0.
        q1: process noise added to the position variance per step (position²).
        q2: process noise added to the velocity variance per step (velocity²).
        r: measurement noise variance (position²).
        x0: initial [position, velocity].
        p0: initial 2×2 covariance, rows.

    Returns:
        (x, P): x of shape (N, 2), the state after each step, and P of shape
        (N, 2, 2), its covariance.
    """
    measurements = _arrays.vector("z", z, "position units")
    count = measurements.shape[0]
    control = _arrays.vector("u", u, "acceleration units")
    if control.shape[0] != count:
        raise ValueError(f"u must have one value per sample: {count} expected, got {control.shape[0]}")
    if not np.all(np.isfinite(control)):
        bad = _arrays.first_bad_index(~np.isfinite(control))
        raise ValueError(f"u must be finite; u[{bad}] is {control[bad]}")
    steps = _arrays.vector("dt", np.atleast_1d(np.asarray(dt)), "s")
    if steps.shape[0] not in (1, count):
        raise ValueError(f"dt must be a scalar or have {count} values, got {steps.shape[0]}")
    if not np.all(np.isfinite(steps) & (steps >= 0)):
        bad = _arrays.first_bad_index(~(np.isfinite(steps) & (steps >= 0)))
        raise ValueError(f"dt must be finite and >= 0 s; dt[{bad}] is {steps[bad]}")
    q1_value = _arrays.finite_scalar("q1", q1, "position²", minimum=0.0)
    q2_value = _arrays.finite_scalar("q2", q2, "velocity²", minimum=0.0)
    r_value = _arrays.finite_scalar("r", r, "position²", minimum=0.0)
    if len(x0) != 2:
        raise ValueError(f"x0 must be [position, velocity], got {x0!r}")
    position = _arrays.finite_scalar("x0[0]", x0[0], "position units")
    velocity = _arrays.finite_scalar("x0[1]", x0[1], "velocity units")
    covariance0 = np.asarray(p0, dtype=np.float64)
    if covariance0.shape != (2, 2) or not np.all(np.isfinite(covariance0)):
        raise ValueError(f"p0 must be a finite 2×2 covariance, got {p0!r}")
    if not np.allclose(covariance0, covariance0.T) or np.any(np.linalg.eigvalsh(covariance0) < 0):
        raise ValueError(
            f"p0 must be a covariance: symmetric and positive semi-definite (variances >= 0), got {p0!r}; "
            "start from e.g. ((1, 0), (0, 1))"
        )
    p11, p12, p21, p22 = (
        _arrays.finite_scalar(f"p0[{i // 2}][{i % 2}]", value, "state units²")
        for i, value in enumerate(covariance0.ravel())
    )

    state = np.empty((count, 2), dtype=np.float32)
    covariance = np.empty((count, 4), dtype=np.float32)
    refused = _core.kalman2_run(
        measurements,
        control,
        steps,
        q1_value,
        q2_value,
        r_value,
        position,
        velocity,
        p11,
        p12,
        p21,
        p22,
        state,
        covariance,
    )
    if refused:
        raise RuntimeError(f"the C core refused {refused} predictions after validation passed (a bug in Laban)")
    return state.astype(np.float64), covariance.reshape(count, 2, 2).astype(np.float64)
