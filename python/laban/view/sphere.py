"""The MotionCal-style calibration in the page: while it runs, every field reading is
kept; every refresh fits hard and soft iron to them (laban.calibration's fit, with its
quality figures and its refusals) and sends the readings' directions on the sphere
with the coverage of its equal-area bins, so that the user sees where to turn.

Before a fit exists, directions are taken from the middle of the readings' bounding
box once it spans the field's strength on every axis (enough to show the sphere
filling in), and from zero before that (a board held still is one direction, not a
cloud of noise around its own reading).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..calibration.calfile import Calibration
from ..calibration.coverage import coverage
from ..calibration.errors import CalibrationError
from ..calibration.magnetometer import MagnetometerCalibration, calibrate_magnetometer
from ..earth import STANDARD_GRAVITY
from .messages import Message, _number

FloatArray = NDArray[np.float64]

#: Directions sent to the page at most (evenly thinned beyond).
MAX_POINTS = 1500
#: Readings the fit takes at most (evenly thinned beyond: a fit stays well under a second).
MAX_FIT = 3000


def _thin(rows: FloatArray, limit: int) -> FloatArray:
    if len(rows) <= limit:
        return rows
    return rows[np.linspace(0, len(rows) - 1, limit).round().astype(np.int64)]


class SphereSession:
    """The readings of one calibration and the latest fit.

    Args:
        field_ut: the Earth's field strength at the place (what |m_c| is fitted to);
            None: 50 µT, and the result's magnitude means nothing beyond its shape.
        inclination_deg: the Earth's dip, for the fit's dip check (or None).
        gravity: m/s².
    """

    def __init__(
        self, field_ut: float | None, inclination_deg: float | None = None, gravity: float = STANDARD_GRAVITY
    ) -> None:
        self.field_ut = field_ut
        self.inclination_deg = inclination_deg
        self.gravity = gravity
        self.active = False
        self._mag: list[FloatArray] = []
        self._acc: list[FloatArray] = []
        self.fit: MagnetometerCalibration | None = None
        self.problem = "press Start and turn the board slowly through every orientation"

    def start(self) -> None:
        self.active = True

    def stop(self) -> None:
        self.active = False

    def reset(self) -> None:
        self._mag.clear()
        self._acc.clear()
        self.fit = None
        self.problem = "turn the board slowly through every orientation"

    @property
    def count(self) -> int:
        return sum(len(block) for block in self._mag)

    def add(self, mag_ut: FloatArray, acc_ms2: FloatArray) -> None:
        """(N, 3) field readings (body frame, µT, uncalibrated) and their accelerometer rows."""
        if not self.active:
            return
        rows = np.all(np.isfinite(mag_ut), axis=1)
        if rows.any():
            self._mag.append(np.asarray(mag_ut[rows], dtype=float))
            self._acc.append(np.asarray(acc_ms2[rows], dtype=float))

    def refit(self) -> None:
        """Fits the readings so far; keeps the refusal's message when it fails."""
        if not self._mag:
            return
        mag = _thin(np.concatenate(self._mag), MAX_FIT)
        acc = _thin(np.concatenate(self._acc), MAX_FIT)
        try:
            self.fit = calibrate_magnetometer(mag, self.field_ut or 50.0, acc, self.inclination_deg, self.gravity)
            self.problem = ""
        except CalibrationError as error:
            self.fit = None
            self.problem = str(error)

    def directions(self) -> FloatArray:
        """(N, 3) unit directions of the readings: corrected by the fit, or from the box's middle."""
        if not self._mag:
            return np.zeros((0, 3))
        mag = np.concatenate(self._mag)
        if self.fit is not None:
            centred = self.fit.apply(mag)
        else:
            extent = mag.max(axis=0) - mag.min(axis=0)
            spans = np.all(extent > (self.field_ut or 50.0))
            centred = mag - (mag.max(axis=0) + mag.min(axis=0)) / 2.0 if spans else mag
        norms = np.linalg.norm(centred, axis=1, keepdims=True)
        keep = norms[:, 0] > 0
        return np.asarray(centred[keep] / norms[keep])

    def calibration(self) -> Calibration | None:
        """The fit as a calibration to upload (the magnetometer part, field and dip)."""
        if self.fit is None:
            return None
        return Calibration(
            hard_iron=self.fit.hard_iron,
            soft_iron=self.fit.soft_iron,
            field_ut=self.field_ut,
            inclination_deg=self.inclination_deg,
            quality={"mag": self.fit.quality.as_dict()},
            source="laban view",
        )

    def message(self) -> Message:
        """The `calibration` message: the state, the directions, the bins' counts, the fit's figures."""
        directions = self.directions()
        cover = coverage(directions) if len(directions) else None
        quality = None
        if self.fit is not None:
            q = self.fit.quality
            quality = {
                "spread_percent": _number(q.spread_percent, 2),
                "coverage_percent": _number(q.coverage_percent, 1),
                "condition": _number(q.condition, 2),
                "uncertainty_percent": _number(q.uncertainty_percent, 3),
                "outliers": q.outliers,
                "dip_deg": _number(q.dip_deg, 2),
                "expected_dip_deg": _number(q.expected_dip_deg, 2),
                "hard_iron_ut": [_number(v, 2) for v in self.fit.hard_iron],
                "warnings": list(q.warnings),
            }
        return {
            "type": "calibration",
            "active": self.active,
            "count": self.count,
            "points": np.round(_thin(directions, MAX_POINTS), 3).tolist(),
            "bins": [] if cover is None else cover.counts.tolist(),
            "minimum": 2 if cover is None else cover.minimum,
            "coverage_percent": 0.0 if cover is None else _number(cover.percent, 1),
            "missing_faces": [] if cover is None else cover.missing_faces,
            "quality": quality,
            "ready": self.fit is not None,
            "problem": self.problem,
        }
