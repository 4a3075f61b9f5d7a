"""The Earth at a place and date: the World Magnetic Model 2025 (offline, from the
pygeomag package's own coefficient file) and normal gravity (the C core's WGS 84
formula).

Angles in degrees (declination east positive, inclination positive downwards),
field in µT, Earth frame North-West-Up.
"""

from __future__ import annotations

import contextlib
import datetime as dt
import warnings
from dataclasses import asdict, dataclass

import numpy as np
from numpy.typing import NDArray

from . import _core

#: Standard gravity, m/s² (the g of the MPU6050's sensitivity tables), from the C core.
STANDARD_GRAVITY: float = float(_core.STANDARD_GRAVITY)
#: Microtesla per gauss, from the C core.
MICROTESLA_PER_GAUSS: float = float(_core.MICROTESLA_PER_GAUSS)

#: The coefficient file shipped inside pygeomag: no network is ever used.
WMM_COEFFICIENTS = "wmm/WMM_2025.COF"


class ModelValidityWarning(UserWarning):
    """A date outside the World Magnetic Model's five-year validity."""


@dataclass(frozen=True)
class EarthField:
    """The geomagnetic field at one place and time (WMM)."""

    latitude_deg: float
    longitude_deg: float
    altitude_km: float
    date: str  #: ISO date
    decimal_year: float
    declination_deg: float  #: east positive
    inclination_deg: float  #: positive when the field points down
    total_ut: float
    horizontal_ut: float
    north_ut: float
    east_ut: float
    down_ut: float
    model: str
    valid: bool  #: False when the date lies outside the model's validity

    def vector_nwu(self) -> NDArray[np.float64]:
        """The field in North-West-Up, µT (computed by the C core)."""
        return np.array(_core.earth_field_vector(self.declination_deg, self.inclination_deg, self.total_ut))

    def as_dict(self) -> dict[str, object]:
        return asdict(self)


def decimal_year(date: dt.date) -> float:
    """A date as a decimal year (start of the day), as the WMM takes it."""
    start = dt.date(date.year, 1, 1)
    days = (dt.date(date.year + 1, 1, 1) - start).days
    return date.year + (date - start).days / days


def parse_date(text: str | dt.date | None) -> dt.date:
    """An ISO date (YYYY-MM-DD), a date, or today when None."""
    if text is None:
        return dt.date.today()
    if isinstance(text, dt.date):
        return text
    try:
        return dt.date.fromisoformat(text)
    except ValueError as error:
        raise ValueError(f"date {text!r} must be written YYYY-MM-DD (e.g. 2026-12-14) or as a decimal year") from error


def resolve_date(date: str | float | dt.date | None) -> tuple[str, float]:
    """(ISO day, decimal year) of a date given as YYYY-MM-DD, a decimal year (2027.5),
    a date, or None for today."""
    if isinstance(date, str):
        with contextlib.suppress(ValueError):
            date = float(date)
    if isinstance(date, bool):
        raise ValueError(f"date {date!r} must be YYYY-MM-DD or a decimal year")
    if isinstance(date, (int, float)):
        year = int(np.floor(date))
        days = (dt.date(year + 1, 1, 1) - dt.date(year, 1, 1)).days
        day = dt.date(year, 1, 1) + dt.timedelta(days=int((date - year) * days))
        return day.isoformat(), float(date)
    day = parse_date(date)
    return day.isoformat(), decimal_year(day)


def magnetic_field(
    latitude_deg: float,
    longitude_deg: float,
    altitude_km: float = 0.0,
    date: str | float | dt.date | None = None,
    *,
    coefficients: str = WMM_COEFFICIENTS,
) -> EarthField:
    """The WMM2025 field at a place and date (today when date is None).

    Args:
        latitude_deg: geodetic latitude, -90..90 (north positive).
        longitude_deg: longitude, -180..360 (east positive).
        altitude_km: height above the WGS 84 ellipsoid, -1..850 km.
        date: the day as ISO YYYY-MM-DD, or a decimal year (2027.5); today when None.
        coefficients: another coefficient file shipped with pygeomag (e.g.
            "wmm/WMM_2015v2.COF" for a recording made in 2015-2019).

    A date outside 2025.0..2030.0 still gives the model's extrapolation, with a
    ModelValidityWarning and ``valid = False``.
    """
    from pygeomag import GeoMag

    if not -90.0 <= latitude_deg <= 90.0:
        raise ValueError(f"latitude {latitude_deg} must be between -90 and 90 degrees (north positive)")
    if not -180.0 <= longitude_deg <= 360.0:
        raise ValueError(f"longitude {longitude_deg} must be between -180 and 360 degrees (east positive)")
    if not -1.0 <= altitude_km <= 850.0:
        raise ValueError(f"altitude {altitude_km} km is outside the model's -1..850 km")
    longitude = longitude_deg if longitude_deg < 180.0 else longitude_deg - 360.0
    day, year = resolve_date(date)
    model = GeoMag(coefficients_file=coefficients)
    start, end = model.life_span
    valid = start <= year < end
    if not valid:
        warnings.warn(
            f"{day} is outside {model.model}'s validity ({start:.0f}.0 to {end:.0f}.0): "
            "the field is extrapolated and may be off by a degree or more; use a date inside the range "
            "or a newer model",
            ModelValidityWarning,
            stacklevel=2,
        )
    result = model.calculate(
        glat=latitude_deg, glon=longitude, alt=altitude_km, time=year, allow_date_outside_lifespan=True
    )
    return EarthField(
        latitude_deg=latitude_deg,
        longitude_deg=longitude,
        altitude_km=altitude_km,
        date=day,
        decimal_year=year,
        declination_deg=float(result.d),
        inclination_deg=float(result.i),
        total_ut=float(result.f) / 1000.0,
        horizontal_ut=float(result.h) / 1000.0,
        north_ut=float(result.x) / 1000.0,
        east_ut=float(result.y) / 1000.0,
        down_ut=float(result.z) / 1000.0,
        model=str(model.model),
        valid=valid,
    )


def gravity(latitude_deg: float, height_m: float = 0.0) -> float:
    """Normal gravity (m/s²) at a latitude and height above the ellipsoid (WGS 84)."""
    return float(_core.earth_gravity(float(latitude_deg), float(height_m)))
