"""How well readings cover the sphere of directions, and what to do about the gaps.

Directions are counted in equal-area bins: the sphere is cut into bands of equal
height in z (equal area, by Archimedes' hat-box theorem), each band into sectors of
equal longitude. A bin counts as covered when it holds at least `minimum` readings.
Gaps are described by the nearest body axis, in the words a user acts on.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

BANDS = 8
SECTORS = 16
BINS = BANDS * SECTORS

#: The six body axes and how a person names that side of the board.
FACES: tuple[tuple[str, FloatArray], ...] = (
    ("nose (+X)", np.array([1.0, 0.0, 0.0])),
    ("tail (-X)", np.array([-1.0, 0.0, 0.0])),
    ("left side (+Y)", np.array([0.0, 1.0, 0.0])),
    ("right side (-Y)", np.array([0.0, -1.0, 0.0])),
    ("top (+Z, parts side)", np.array([0.0, 0.0, 1.0])),
    ("bottom (-Z)", np.array([0.0, 0.0, -1.0])),
)


def bin_of(directions: FloatArray) -> NDArray[np.int64]:
    """The equal-area bin of each (N, 3) direction (any length)."""
    unit = directions / np.linalg.norm(directions, axis=1, keepdims=True)
    band = np.clip(((unit[:, 2] + 1.0) / 2.0 * BANDS).astype(np.int64), 0, BANDS - 1)
    longitude = np.arctan2(unit[:, 1], unit[:, 0])
    sector = np.clip(((longitude + np.pi) / (2.0 * np.pi) * SECTORS).astype(np.int64), 0, SECTORS - 1)
    return np.asarray(band * SECTORS + sector, dtype=np.int64)


def bin_centres() -> FloatArray:
    """(BINS, 3) unit direction at the centre of each bin."""
    z = -1.0 + (np.arange(BANDS) + 0.5) * 2.0 / BANDS
    longitude = -np.pi + (np.arange(SECTORS) + 0.5) * 2.0 * np.pi / SECTORS
    zz, ll = np.meshgrid(z, longitude, indexing="ij")
    r = np.sqrt(1.0 - zz**2)
    return np.column_stack([(r * np.cos(ll)).ravel(), (r * np.sin(ll)).ravel(), zz.ravel()])


@dataclass(frozen=True)
class Coverage:
    """Counts per equal-area bin and the faces whose directions are missing."""

    counts: NDArray[np.int64]  #: (BINS,)
    minimum: int
    missing_faces: list[str] = field(default_factory=list)  #: faces with many empty bins, worst first

    @property
    def fraction(self) -> float:
        return float(np.mean(self.counts >= self.minimum))

    @property
    def percent(self) -> float:
        return 100.0 * self.fraction


def coverage(directions: FloatArray, minimum: int = 2, face_threshold: float = 0.3) -> Coverage:
    """Coverage of (N, 3) directions; a face is missing when more than
    `face_threshold` of the bins nearest to it are empty."""
    counts = np.bincount(bin_of(directions), minlength=BINS).astype(np.int64)
    centres = bin_centres()
    nearest = np.argmax(centres @ np.array([axis for _, axis in FACES]).T, axis=1)
    empty = counts < minimum
    scores = []
    for index, (name, _) in enumerate(FACES):
        region = nearest == index
        missing = float(empty[region].mean())
        if missing > face_threshold:
            scores.append((missing, name))
    return Coverage(counts, minimum, [name for _, name in sorted(scores, reverse=True)])


def sparse_sides(faces: list[str]) -> str:
    """The sides whose directions the readings miss, in words: every one of them is
    "sparse on every side", not a list of all six."""
    if len(faces) == len(FACES):
        return "sparse on every side (the readings cover few directions anywhere)"
    return "sparse toward the " + ", ".join(faces)
