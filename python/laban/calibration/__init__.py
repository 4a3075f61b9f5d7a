"""Calibration that replaces Magneto and hand-pasted constants: gyro bias from a
still period, accelerometer offset/scale/misalignment, magnetometer hard and soft
iron, each with the figures that say whether to trust it (docs/calibration.md)."""

from .accelerometer import AccelerometerCalibration, calibrate_accelerometer
from .calfile import Calibration, calibration_files, save_calibration
from .errors import CalibrationError
from .gyroscope import GyroscopeCalibration, calibrate_gyroscope
from .magnetometer import MagnetometerCalibration, calibrate_magnetometer
from .session import Place, Result, calibrate_log, place_at, report, resolve_place

__all__ = [
    "AccelerometerCalibration",
    "Calibration",
    "CalibrationError",
    "GyroscopeCalibration",
    "MagnetometerCalibration",
    "Place",
    "Result",
    "calibrate_accelerometer",
    "calibrate_gyroscope",
    "calibrate_log",
    "calibrate_magnetometer",
    "calibration_files",
    "place_at",
    "report",
    "resolve_place",
    "save_calibration",
]
