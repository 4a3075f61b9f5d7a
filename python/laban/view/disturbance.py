"""The live magnetic-disturbance check: the field's magnitude and dip over the last
second against what the Earth gives at the place, and the board's own word (the ATT
line's flag 1: its estimator used the field).

The limit is the estimator's own (LabanFilter's magTolerance, read from the C core's
defaults): a change of the field's levelled parts by that fraction of the reference,
i.e. that much of the magnitude or that angle (in radians) of dip.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..calibration.magnetometer import _dip
from ..estimators.settings import LabanFilterSettings
from ..geometry import apply_calibration
from .messages import Message, _number

FloatArray = NDArray[np.float64]

#: Readings judged together: about a second at the twin's 75 Hz.
WINDOW = 75


@dataclass(frozen=True)
class Expected:
    """The undisturbed field at the place: µT, degrees (None when unknown)."""

    field_ut: float | None
    dip_deg: float | None
    declination_deg: float | None = None


class FieldCheck:
    """Keeps the last WINDOW field readings (body frame, µT, as the board reports them)
    with their accelerometer rows, corrects them with the board's calibration
    (m_c = soft (m − hard), by the C core) and judges them.

    Args:
        expected: the Earth's field at the place.
        hard_iron: (3,) µT, the board's, or None (not calibrated).
        soft_iron: (3, 3), or None.
    """

    def __init__(
        self,
        expected: Expected,
        hard_iron: FloatArray | None = None,
        soft_iron: FloatArray | None = None,
    ) -> None:
        self.expected = expected
        self.hard_iron = np.zeros(3) if hard_iron is None else np.asarray(hard_iron, dtype=float)
        self.soft_iron = np.eye(3) if soft_iron is None else np.asarray(soft_iron, dtype=float)
        self.calibrated = hard_iron is not None
        self.tolerance = LabanFilterSettings().mag_tolerance / 100.0
        self._mag: deque[FloatArray] = deque(maxlen=WINDOW)
        self._acc: deque[FloatArray] = deque(maxlen=WINDOW)
        self.field_used: bool | None = None

    def set_calibration(self, hard_iron: FloatArray, soft_iron: FloatArray) -> None:
        self.hard_iron, self.soft_iron, self.calibrated = np.asarray(hard_iron), np.asarray(soft_iron), True
        self._mag.clear()
        self._acc.clear()

    def add(self, mag_ut: FloatArray, acc_ms2: FloatArray) -> None:
        """(N, 3) rows of the same samples; NaN field rows (no reading) are skipped."""
        rows = np.all(np.isfinite(mag_ut), axis=1)
        for m, a in zip(mag_ut[rows], acc_ms2[rows], strict=True):
            self._mag.append(m)
            self._acc.append(a)

    def message(self) -> Message | None:
        """The `field` message: magnitude and dip now, expected, and the verdict: `disturbed`
        when they are off by more than the estimator's tolerance, `reasons` for people
        (with the board's own flag), `advice` on what to do."""
        if len(self._mag) < 5:
            return None
        corrected = apply_calibration(self.hard_iron, self.soft_iron, np.array(self._mag))
        magnitude = float(np.mean(np.linalg.norm(corrected, axis=1)))
        acc = np.array(self._acc)
        # At rest the accelerometer reads gravity, within its own scale error (uncalibrated:
        # a few %): the window's median magnitude is that reading.
        dip = _dip(corrected, acc, float(np.median(np.linalg.norm(acc, axis=1))))
        dip_deg = None if dip is None else dip[0]
        reasons: list[str] = []
        expected = self.expected
        if expected.field_ut:
            change = magnitude / expected.field_ut - 1.0
            if abs(change) > self.tolerance:
                reasons.append(
                    f"the field reads {magnitude:.1f} µT, {100 * change:+.0f} % from {expected.field_ut:.1f} µT"
                )
        if expected.dip_deg is not None and dip_deg is not None:
            limit = float(np.degrees(self.tolerance))
            if abs(dip_deg - expected.dip_deg) > limit:
                reasons.append(f"its dip is {dip_deg:.1f}° where the Earth's is {expected.dip_deg:.1f}°")
        disturbed = bool(reasons)
        if self.field_used is False:
            reasons.append("the board's estimator is not using the field (disturbed, or not yet proven by a turn)")
        advice = ""
        if disturbed:
            advice = (
                "calibrate the magnetometer (the calibration panel)"
                if not self.calibrated
                else "move away from iron, magnets, motors and currents"
            )
        return {
            "type": "field",
            "magnitude_ut": _number(magnitude, 2),
            "dip_deg": _number(dip_deg, 2),
            "expected_ut": _number(expected.field_ut, 2),
            "expected_dip_deg": _number(expected.dip_deg, 2),
            "tolerance_percent": _number(100 * self.tolerance, 1),
            "calibrated": self.calibrated,
            "disturbed": disturbed,  #: the field's magnitude or dip is off
            "field_used": self.field_used,  #: the board's flag 1 (None: no heading, or not known)
            "reasons": reasons,
            "advice": advice,
        }
