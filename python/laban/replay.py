"""Running an estimator over a recorded log: the library side of ``laban replay``.

The log's sensor columns (body frame; m/s², rad/s, µT) go through an optional
calibration, then through one estimator of the C core; the result is the same log
with the estimate columns ``qw qx qy qz`` (body → NWU) and ``roll pitch heading``
(degrees; heading true when a declination is given) filled in.
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass

import numpy as np

from . import earth
from .calibration.calfile import Calibration
from .estimators import Estimate, estimate, settings_for
from .logfile import Log, LogWarning


@dataclass(frozen=True)
class Declination:
    """The declination an estimate uses, and where it came from."""

    degrees: float  #: east positive
    source: str  #: e.g. "--declination", "WMM2025 at 21.0285°, 105.8542°, 2026-06-01", "none: magnetic heading"


def declination_for(
    log: Log,
    declination: float | None = None,
    latitude: float | None = None,
    longitude: float | None = None,
    date: str | None = None,
    calibration: Calibration | None = None,
) -> Declination:
    """The declination to use: as given; else the World Magnetic Model's at the place and
    date given; else the calibration's (the place it was made at); else the one recorded
    in the log (by the simulator, or by applying a calibration); else the WMM's at the
    place and date in the log's metadata; else none (headings are then magnetic)."""
    if declination is not None:
        if latitude is not None or longitude is not None:
            raise ValueError("give either --declination or --lat/--lon, not both")
        return Declination(float(declination), "--declination")
    if (latitude is None) != (longitude is None):
        raise ValueError("give both --lat and --lon (or neither)")
    if latitude is None and calibration is not None and calibration.declination_deg is not None:
        return Declination(float(calibration.declination_deg), "from the calibration file's place")
    recorded = log.meta.get("declination_deg")
    if latitude is None and isinstance(recorded, (int, float)):
        return Declination(float(recorded), "recorded in the log")
    lat = latitude if latitude is not None else log.meta.get("latitude_deg")
    lon = longitude if longitude is not None else log.meta.get("longitude_deg")
    day = date if date is not None else log.meta.get("date")
    if isinstance(lat, (int, float)) and isinstance(lon, (int, float)):
        altitude = log.meta.get("altitude_km", 0.0)
        model = earth.magnetic_field(
            float(lat),
            float(lon),
            float(altitude) if isinstance(altitude, (int, float)) else 0.0,
            None if day is None else str(day),
        )
        where = "given" if latitude is not None else "from the log"
        return Declination(
            model.declination_deg, f"{model.model} at {float(lat):.4f}°, {float(lon):.4f}°, {model.date} ({where})"
        )
    return Declination(0.0, "none (no place known): headings are magnetic")


def sample_periods(t: np.ndarray) -> np.ndarray:
    """dt of each sample, s: the time since the previous one (the first: the median step)."""
    steps = np.diff(np.asarray(t, dtype=np.float64))
    first = float(np.median(steps)) if steps.size else 0.0
    return np.concatenate([[first], steps])


def run_estimator(
    log: Log,
    filter: str = "laban",
    *,
    calibration: Calibration | None = None,
    declination: float = 0.0,
    force: bool = False,
) -> tuple[Log, Estimate]:
    """The log after `calibration` (if any; `force`: even on a log whose metadata says it
    is calibrated, see `Calibration.apply`), and one estimator's output over it."""
    if not np.isfinite(declination):
        raise ValueError(f"the declination must be a finite number of degrees, got {declination}")
    source = log
    if calibration is not None:
        source = calibration.apply(log, force=force)
    elif log.meta.get("calibrated") in (None, "", "none"):
        warnings.warn(
            "the log is not calibrated: pass --cal CAL.json (from `laban calibrate`) for headings you can trust",
            LogWarning,
            stacklevel=2,
        )
    if source.mag is None:
        warnings.warn(
            "the log has no magnetometer columns: heading runs on the gyroscope alone", LogWarning, stacklevel=2
        )
    elif not np.isfinite(source.mag).any():
        warnings.warn(
            "the log's magnetometer columns are all empty: heading runs on the gyroscope alone "
            "(was the magnetometer connected? `laban record` names a missing one)",
            LogWarning,
            stacklevel=2,
        )
    result = estimate(
        source.gyr,
        source.acc,
        source.mag,
        sample_periods(source.t),
        filter=filter,
        settings=settings_for(filter, declination),
    )
    return source, result


def replay(
    log: Log,
    filter: str = "laban",
    *,
    calibration: Calibration | None = None,
    declination: Declination | None = None,
    force: bool = False,
) -> Log:
    """`log` with an estimator's output in its estimate columns (and its metadata noted)."""
    chosen = declination if declination is not None else declination_for(log)
    source, result = run_estimator(log, filter, calibration=calibration, declination=chosen.degrees, force=force)
    meta = dict(source.meta)
    meta.update(estimator=filter, declination_deg=chosen.degrees, declination_source=chosen.source)
    return dataclasses.replace(source, quaternion=result.quaternions, euler=result.euler, meta=meta)
