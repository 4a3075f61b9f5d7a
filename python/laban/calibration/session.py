"""Calibrating from a log: the place (field strength, inclination, gravity), the
sensors asked for, and a report a person reads."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from .. import earth
from ..logfile import Log
from .accelerometer import AccelerometerCalibration, calibrate_accelerometer
from .calfile import Calibration
from .coverage import sparse_sides
from .errors import CalibrationError
from .gyro_matrix import GyroMatrixCalibration, calibrate_gyro_matrix
from .gyroscope import GyroscopeCalibration, calibrate_gyroscope
from .magnetometer import DIP_TOLERANCE_DEG, MagnetometerCalibration, calibrate_magnetometer

SENSORS = ("gyro", "accel", "mag")


@dataclass(frozen=True)
class Place:
    """Where and when a recording was made, and what the Earth does there."""

    field_ut: float | None
    inclination_deg: float | None
    declination_deg: float | None
    gravity_ms2: float
    description: str
    place: dict[str, object] = field(default_factory=dict)
    date: str | None = None


def resolve_place(
    log: Log | Mapping[str, object],
    latitude: float | None = None,
    longitude: float | None = None,
    altitude_km: float | None = None,
    date: str | None = None,
    field_ut: float | None = None,
) -> Place:
    """The field strength and gravity for a calibration: --field-ut, else the WMM at the
    place and date given, else at those in the log's metadata (`log`: a log or its
    meta, e.g. the twin's)."""
    meta = log.meta if isinstance(log, Log) else log
    if (latitude is None) != (longitude is None):
        raise CalibrationError("give both --lat and --lon (or neither)")
    lat = latitude if latitude is not None else meta.get("latitude_deg")
    lon = longitude if longitude is not None else meta.get("longitude_deg")
    alt = altitude_km if altitude_km is not None else meta.get("altitude_km", 0.0)
    day = date if date is not None else meta.get("date")
    return place_at(
        float(lat) if isinstance(lat, (int, float)) else None,
        float(lon) if isinstance(lon, (int, float)) else None,
        float(alt) if isinstance(alt, (int, float)) else 0.0,
        None if day is None else str(day),
        field_ut,
    )


def place_at(
    latitude: float | None,
    longitude: float | None,
    altitude_km: float = 0.0,
    date: str | None = None,
    field_ut: float | None = None,
) -> Place:
    """The field (WMM, or `field_ut` µT) and gravity at a latitude and longitude
    (degrees), a height (km) and a date (YYYY-MM-DD, None: today); with no place,
    `field_ut` and standard gravity."""
    if latitude is not None and longitude is not None:
        model = earth.magnetic_field(latitude, longitude, altitude_km, date)
        gravity = earth.gravity(latitude, altitude_km * 1000.0)
        strength = field_ut if field_ut is not None else model.total_ut
        source = f"--field-ut {field_ut:g} µT" if field_ut is not None else f"{model.model} {model.total_ut:.2f} µT"
        return Place(
            field_ut=strength,
            inclination_deg=model.inclination_deg,
            declination_deg=model.declination_deg,
            gravity_ms2=gravity,
            description=f"{source} at {latitude:.4f}°, {longitude:.4f}°, {model.date}",
            place={"latitude_deg": latitude, "longitude_deg": longitude, "altitude_km": altitude_km},
            date=model.date,
        )
    description = f"--field-ut {field_ut:g} µT" if field_ut is not None else "place unknown"
    return Place(field_ut, None, None, earth.STANDARD_GRAVITY, description + ", standard gravity")


@dataclass
class Result:
    """What a calibration run produced."""

    calibration: Calibration
    gyro: GyroscopeCalibration | None = None
    gyro_matrix: GyroMatrixCalibration | None = None
    gyro_matrix_skipped: str | None = None  #: why the gyro matrix was not calibrated
    accel: AccelerometerCalibration | None = None
    mag: MagnetometerCalibration | None = None
    place: Place | None = None
    refused: dict[str, str] = field(default_factory=dict)  #: sensor → why (with keep_going)


def _calibrate_magnetometer(log: Log, place: Place, acc: np.ndarray, result: Result, progress: bool) -> None:
    """The magnetometer part of `calibrate_log`, into `result`."""
    if log.mag is None:
        raise CalibrationError(
            "the log has no magnetometer columns (mx, my, mz): record with the magnetometer connected "
            "(the board prints 'HMC5883L found' or 'QMC5883L found' at start-up)"
        )
    if place.field_ut is None:
        raise CalibrationError(
            "the local field strength is unknown (the log has no place): give --lat, --lon and --date "
            "(the World Magnetic Model gives it) or --field-ut"
        )
    overflow_column = log.extra.get("mag_overflow")
    overflow = int(np.nansum(overflow_column)) if overflow_column is not None else 0
    result.mag = calibrate_magnetometer(
        log.mag, place.field_ut, acc, place.inclination_deg, place.gravity_ms2, overflow
    )
    calibration = result.calibration
    calibration.hard_iron = result.mag.hard_iron
    calibration.soft_iron = result.mag.soft_iron
    calibration.field_ut = place.field_ut
    calibration.inclination_deg = place.inclination_deg
    calibration.quality["mag"] = result.mag.quality.as_dict()


def calibrate_log(
    log: Log,
    sensors: tuple[str, ...] = SENSORS,
    place: Place | None = None,
    accel_method: str = "ellipsoid",
    source: str | None = None,
    keep_going: bool = False,
    progress: bool = False,
) -> Result:
    """Calibrates the sensors asked for from one log.

    The accelerometer, when calibrated, is corrected before the magnetometer's dip
    check. Raises CalibrationError with the cause and the fix; with `keep_going`, a
    sensor that fails is recorded in `Result.refused` and the others are still
    calibrated (the error is raised only when every sensor fails). `progress` shows
    the magnetometer fit's stages on stderr.
    """
    for sensor in sensors:
        if sensor not in SENSORS:
            raise CalibrationError(f"unknown sensor {sensor!r}: choose from {', '.join(SENSORS)}")
    place = place or resolve_place(log)
    result = Result(Calibration(source=source, place=place.place, date=place.date), place=place)
    calibration = result.calibration
    calibration.gravity_ms2 = place.gravity_ms2

    def refuse(sensor: str, error: CalibrationError) -> None:
        if not keep_going:
            raise error
        result.refused[sensor] = str(error)

    if "gyro" in sensors:
        try:
            result.gyro = calibrate_gyroscope(log.t, log.gyr, log.acc, log.mag, log.extra.get("temp"))
        except CalibrationError as error:
            refuse("gyro", error)
        else:
            calibration.gyro_bias = result.gyro.bias
            calibration.quality["gyro"] = {
                **result.gyro.quality.as_dict(),
                "temperature_c": result.gyro.temperature_c,
            }
    acc = log.acc
    if "accel" in sensors:
        try:
            result.accel = calibrate_accelerometer(log.t, log.acc, log.gyr, place.gravity_ms2, accel_method)
        except CalibrationError as error:
            refuse("accel", error)
        else:
            calibration.accel_offset = result.accel.offset
            calibration.accel_matrix = result.accel.matrix
            calibration.quality["accel"] = result.accel.quality.as_dict()
            acc = result.accel.apply(log.acc)
    if "mag" in sensors:
        try:
            _calibrate_magnetometer(log, place, acc, result, progress)
        except CalibrationError as error:
            refuse("mag", error)
    if len(result.refused) == len(sensors):
        raise CalibrationError("; ".join(f"{sensor}: {why}" for sensor, why in result.refused.items()))
    gyro_ready = result.gyro is not None and result.accel is not None and result.mag is not None
    if "gyro" in sensors and gyro_ready and result.gyro is not None and result.mag is not None and log.mag is not None:
        # Scale and cross-axis from the turns between holds, in the frame the calibrated
        # accelerometer and magnetometer define.
        mag = result.mag.apply(log.mag)
        try:
            result.gyro_matrix = calibrate_gyro_matrix(log.t, log.gyr, acc, mag, result.gyro.bias)
        except CalibrationError as error:
            result.gyro_matrix_skipped = str(error)
        else:
            calibration.gyro_matrix = result.gyro_matrix.matrix
            calibration.quality["gyro_matrix"] = result.gyro_matrix.quality.as_dict()
    calibration.declination_deg = place.declination_deg
    return result


def _vector(values: np.ndarray, unit: str, digits: int = 3) -> str:
    return "[" + ", ".join(f"{v:.{digits}f}" for v in values) + f"] {unit}"


def _matrix(matrix: np.ndarray) -> list[str]:
    return ["[" + ", ".join(f"{v:8.5f}" for v in row) + "]" for row in matrix]


def report(result: Result) -> str:
    """The calibration figures, as a person reads them."""
    lines: list[str] = []
    if result.place is not None:
        lines.append(f"place: {result.place.description}; gravity {result.place.gravity_ms2:.5f} m/s²")
    if result.gyro is not None:
        g = result.gyro
        lines += [
            "gyroscope:",
            f"  bias        {_vector(np.degrees(g.bias), '°/s', 4)}",
            f"  still       {g.quality.still_seconds:.1f} s from t = {g.quality.start_s:.1f} s "
            f"({g.quality.samples} samples, noise {g.quality.noise_dps:.3f} °/s)"
            + (f", die at {g.temperature_c:.1f} °C" if g.temperature_c is not None else ""),
        ]
    if result.gyro_matrix is not None:
        gm = result.gyro_matrix
        gq = gm.quality
        lines += [
            "  matrix      " + ("\n              ".join(_matrix(gm.matrix))),
            f"  turns       {gq.turns} between still holds agree to {gq.residual_after_deg:.2f}° RMS "
            f"(without the matrix {gq.residual_before_deg:.2f}°); scale {_vector(np.array(gq.scale_percent), '%', 2)}, "
            f"cross-axis up to {gq.cross_axis_percent:.2f} %, condition {gq.condition:.3g}",
        ]
    elif result.gyro is not None and result.gyro_matrix_skipped is not None:
        lines.append(f"  matrix      not calibrated: {result.gyro_matrix_skipped}")
    if result.accel is not None:
        a = result.accel
        aq = a.quality
        lines += [
            f"accelerometer ({aq.method}):",
            f"  offset      {_vector(a.offset, 'm/s²', 4)} = "
            f"{_vector(a.offset / earth.STANDARD_GRAVITY * 1000, 'mg', 1)}",
            "  matrix      " + ("\n              ".join(_matrix(a.matrix))),
            f"  spread      {aq.spread_ms2:.4f} m/s² = {aq.spread_percent:.2f} % of gravity, "
            f"{aq.orientations} orientations, {aq.still_samples} still samples"
            + (f", condition {aq.condition:.3g}" if aq.condition is not None else ""),
        ]
    if result.mag is not None:
        m = result.mag
        q = m.quality
        lines += [
            f"magnetometer: {q.samples} samples ({q.dropped_overflow} overflow and {q.dropped_invalid} invalid "
            f"dropped, {q.outliers} outliers rejected)",
            f"  hard iron   {_vector(m.hard_iron, 'µT')}",
            "  soft iron   " + ("\n              ".join(_matrix(m.soft_iron))),
            f"  field       {q.field_ut:.3f} µT",
            f"  spread      {q.spread_ut:.3f} µT = {q.spread_percent:.2f} % of the field (before: "
            f"{q.raw_spread_percent:.1f} %)",
            f"  coverage    {q.coverage_percent:.0f} % of 128 equal-area directions"
            + (f"; {sparse_sides(q.missing_faces)}" if q.missing_faces else ""),
            f"  condition   {q.condition:.3g} (1 is ideal; over 100 is refused); predicted error "
            f"{q.uncertainty_percent:.3f} % (over 1 % is refused)",
        ]
        if q.dip_deg is not None:
            expected = f" against the WMM's {q.expected_dip_deg:.2f}°" if q.expected_dip_deg is not None else ""
            lines.append(f"  dip check   {q.dip_deg:.2f}° ± {q.dip_spread_deg:.2f}° from gravity and field{expected}")
            if q.dip_spread_deg is not None and q.dip_spread_deg > DIP_TOLERANCE_DEG:
                lines.append(
                    f"              (a scatter over {DIP_TOLERANCE_DEG:g}°: the sensor moved in its quiet samples, "
                    "so this check sees only large axis errors)"
                )
    for part in (result.gyro, result.accel, result.mag):
        if part is not None:
            lines += [f"warning: {w}" for w in part.quality.warnings]
    lines += [f"not calibrated: {sensor}: {why}" for sensor, why in result.refused.items()]
    return "\n".join(lines)
