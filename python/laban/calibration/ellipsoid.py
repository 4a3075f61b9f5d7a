"""Fitting an ellipsoid to three-axis readings: the model behind magnetometer and
accelerometer calibration.

Readings x of a field of constant magnitude R (the Earth's field, or gravity) seen
through a linear distortion lie on an ellipsoid. Calibration finds the centre b and
a symmetric positive-definite A with |A (x - b)| = R for every reading:

1. an algebraic fit, Li & Griffiths (2004) "Least squares ellipsoid specific
   fitting": the quadric x'Qx + 2u'x + d = 0 with the ellipsoid constraint
   4J - I² = 1, solved as a generalised eigenproblem on centred, scaled data;
   b = -Q⁻¹u and A = R·sqrt(Q/(b'Qb - d)) (what Magneto computes);
2. a geometric refinement that minimises Σ (|A (x_i - b)| - R)², the spread of the
   corrected magnitudes itself rather than the algebraic residual (Levenberg-
   Marquardt, scipy.optimize.least_squares, analytic Jacobian), first with a robust
   loss, then again without the outliers it finds (residuals beyond 6 robust
   standard deviations).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import least_squares

FloatArray = NDArray[np.float64]

#: Li & Griffiths's ellipsoid constraint with k = 4 (the tightest that admits all ellipsoids).
_CONSTRAINT = np.array(
    [
        [-1.0, 1.0, 1.0, 0.0, 0.0, 0.0],
        [1.0, -1.0, 1.0, 0.0, 0.0, 0.0],
        [1.0, 1.0, -1.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, -4.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, -4.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, -4.0],
    ]
)
#: Indices of the six free elements of a symmetric 3×3 matrix (upper triangle, by rows).
UPPER = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))


class FitError(ValueError):
    """The readings cannot be fitted (too few, degenerate, not an ellipsoid)."""


def symmetric_from_upper(values: FloatArray) -> FloatArray:
    matrix = np.empty((3, 3))
    for value, (i, j) in zip(values, UPPER, strict=True):
        matrix[i, j] = matrix[j, i] = value
    return matrix


def upper_from_symmetric(matrix: FloatArray) -> FloatArray:
    return np.array([matrix[i, j] for i, j in UPPER])


def _symmetric_sqrt(matrix: FloatArray) -> FloatArray:
    values, vectors = np.linalg.eigh((matrix + matrix.T) / 2.0)
    return np.asarray((vectors * np.sqrt(values)) @ vectors.T)


def algebraic_fit(points: FloatArray, radius: float) -> tuple[FloatArray, FloatArray]:
    """Li & Griffiths's ellipsoid-specific fit, scaled to `radius`: returns (b, A)."""
    if len(points) < 10:
        raise FitError(f"{len(points)} readings are too few for an ellipsoid (9 unknowns)")
    mean = points.mean(axis=0)
    scale = float(np.sqrt(np.mean((points - mean) ** 2)))
    if not scale > 0:
        raise FitError("all readings are the same: the sensor never turned")
    x, y, z = ((points - mean) / scale).T
    design = np.column_stack(
        [x * x, y * y, z * z, 2 * y * z, 2 * x * z, 2 * x * y, 2 * x, 2 * y, 2 * z, np.ones_like(x)]
    )
    scatter = design.T @ design
    s11, s12, s22 = scatter[:6, :6], scatter[:6, 6:], scatter[6:, 6:]
    try:
        t = -np.linalg.solve(s22, s12.T)
    except np.linalg.LinAlgError as error:
        raise FitError("the readings are degenerate (all on a plane or a line)") from error
    reduced = np.linalg.solve(_CONSTRAINT, s11 + s12 @ t)
    values, vectors = np.linalg.eig(reduced)
    best = int(np.argmax(values.real))
    v1 = vectors[:, best].real
    v = np.concatenate([v1, t @ v1])
    a, b, c, f, g, h, p, q, r, d = v
    quadric = np.array([[a, h, g], [h, b, f], [g, f, c]])
    linear = np.array([p, q, r])
    try:
        centre = -np.linalg.solve(quadric, linear)
    except np.linalg.LinAlgError as error:
        raise FitError("the fitted quadric has no centre: the readings do not span an ellipsoid") from error
    level = centre @ quadric @ centre - d
    shape = quadric / level
    if not np.all(np.isfinite(shape)) or np.min(np.linalg.eigvalsh((shape + shape.T) / 2)) <= 0:
        raise FitError("the readings do not lie on an ellipsoid (too few directions, or a plane)")
    # Back from the centred, scaled coordinates.
    centre_x = mean + scale * centre
    matrix = radius * _symmetric_sqrt(shape) / scale
    return centre_x, matrix


@dataclass(frozen=True)
class EllipsoidFit:
    """The fitted calibration and its figures."""

    centre: FloatArray  #: (3,) b, in the readings' unit
    matrix: FloatArray  #: (3, 3) A, symmetric: corrected = A (x - b)
    radius: float  #: R, the magnitude the corrected readings have
    inliers: NDArray[np.bool_]  #: (N,) readings kept
    residuals: FloatArray  #: (N,) |A (x - b)| - R for every reading
    condition: float  #: of the column-scaled Jacobian at the solution (collinearity of the unknowns)
    centre_uncertainty: FloatArray  #: (3,) predicted 1σ error of b, in the readings' unit
    matrix_uncertainty: FloatArray  #: (6,) predicted 1σ error of A's upper triangle

    def uncertainty_percent(self) -> float:
        """The largest predicted 1σ error: of b in % of R, or of A in % of its mean diagonal."""
        centre = float(np.max(self.centre_uncertainty)) / self.radius
        matrix = float(np.max(self.matrix_uncertainty)) / float(np.mean(np.abs(np.diag(self.matrix))))
        return 100.0 * max(centre, matrix)

    @property
    def outliers(self) -> int:
        return int((~self.inliers).sum())

    def spread(self) -> float:
        """Standard deviation of |A (x - b)| over the inliers, in the readings' unit."""
        return float(np.std(self.residuals[self.inliers]))


def _pack(centre: FloatArray, matrix: FloatArray) -> FloatArray:
    return np.concatenate([centre, upper_from_symmetric(matrix)])


def _unpack(params: FloatArray) -> tuple[FloatArray, FloatArray]:
    return params[:3], symmetric_from_upper(params[3:])


def _residuals(params: FloatArray, points: FloatArray, radius: float) -> FloatArray:
    centre, matrix = _unpack(params)
    return np.asarray(np.linalg.norm((points - centre) @ matrix, axis=1) - radius)


_ROWS = np.array([i for i, _ in UPPER])
_COLUMNS = np.array([j for _, j in UPPER])
_OFF_DIAGONAL = _ROWS != _COLUMNS


def _jacobian(params: FloatArray, points: FloatArray, radius: float) -> FloatArray:
    centre, matrix = _unpack(params)
    v = points - centre
    c = v @ matrix  # A symmetric: A v
    unit = c / np.maximum(np.linalg.norm(c, axis=1), 1e-12)[:, None]
    jac = np.empty((len(points), 9))
    jac[:, :3] = -(unit @ matrix)
    # d|c|/dA_ij = u_i v_j + u_j v_i off the diagonal, u_i v_i on it.
    jac[:, 3:] = unit[:, _ROWS] * v[:, _COLUMNS] + _OFF_DIAGONAL * (unit[:, _COLUMNS] * v[:, _ROWS])
    return jac


def _sensitivity(params: FloatArray, points: FloatArray, radius: float, spread: float) -> tuple[float, FloatArray]:
    """Condition of the column-scaled Jacobian, and the predicted 1σ error of each
    unknown, spread² (JᵀJ)⁻¹ (white residuals of the fit's own spread)."""
    jac = _jacobian(params, points, radius)
    norms = np.linalg.norm(jac, axis=0)
    normal = jac.T @ jac
    if np.any(norms == 0):
        return float("inf"), np.full(9, np.inf)
    scaled = normal / np.outer(norms, norms)
    eigenvalues = np.linalg.eigvalsh(scaled)
    condition = float(np.sqrt(eigenvalues[-1] / eigenvalues[0])) if eigenvalues[0] > 0 else float("inf")
    try:
        covariance = spread**2 * np.linalg.inv(normal)
    except np.linalg.LinAlgError:
        return condition, np.full(9, np.inf)
    return condition, np.sqrt(np.abs(np.diag(covariance)))


#: The algebraic start and the robust stage use at most this many readings (evenly
#: spread through the recording); the final fit uses every inlier.
ROBUST_SUBSAMPLE = 50_000


#: The stages of `geometric_fit`, for a progress bar.
FIT_STAGES = 4


def geometric_fit(
    points: FloatArray, radius: float, outlier_sigmas: float = 6.0, step: Callable[[], object] | None = None
) -> EllipsoidFit:
    """Algebraic start, robust geometric fit, outlier rejection, final geometric fit;
    `step` is called after each of the FIT_STAGES stages (a progress bar's)."""
    done = step if step is not None else (lambda: None)
    subsample = points[:: max(1, len(points) // ROBUST_SUBSAMPLE)]
    centre, matrix = algebraic_fit(subsample, radius)
    start = _pack(centre, matrix)
    done()
    first = _residuals(start, subsample, radius)
    noise = max(1.4826 * float(np.median(np.abs(first - np.median(first)))), 1e-6 * radius)
    robust = least_squares(
        _residuals,
        start,
        jac=_jacobian,
        args=(subsample, radius),
        loss="soft_l1",
        f_scale=3.0 * noise,
        method="trf",
    )
    done()
    residuals = _residuals(robust.x, points, radius)
    spread = 1.4826 * float(np.median(np.abs(residuals - np.median(residuals))))
    inliers = np.abs(residuals - np.median(residuals)) <= outlier_sigmas * max(spread, 1e-6 * radius)
    if inliers.sum() < 10:
        raise FitError("after rejecting outliers fewer than 10 readings remain")
    final = least_squares(_residuals, robust.x, jac=_jacobian, args=(points[inliers], radius), method="lm")
    done()
    centre, matrix = _unpack(final.x)
    if np.min(np.linalg.eigvalsh(matrix)) <= 0:
        raise FitError("the fit ended on a matrix that is not positive definite: the readings are degenerate")
    residuals = _residuals(final.x, points, radius)
    condition, uncertainty = _sensitivity(final.x, points[inliers], radius, float(np.std(residuals[inliers])))
    done()
    return EllipsoidFit(
        centre=centre,
        matrix=matrix,
        radius=radius,
        inliers=inliers,
        residuals=residuals,
        condition=condition,
        centre_uncertainty=uncertainty[:3],
        matrix_uncertainty=uncertainty[3:],
    )
