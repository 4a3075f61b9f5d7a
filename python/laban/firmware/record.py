"""From the firmware's lines to a Laban log: the RAW lines' register counts decoded by
the C core exactly as the board decodes them (same scales, same float32 operations),
with the board's own estimates (ATT lines) beside them.

The capability line (CAP) says how the counts are to be read: the MPU6050's ranges,
the fusion rate, the magnetometer and its axes in the body frame.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .. import hmc5883l, mpu6050, qmc5883l
from ..geometry import IDENTITY_AXES, AxisMap
from ..logfile import Log
from .protocol import Attitude, Line, ProtocolError, RawSample

_ACCEL_RANGES = {2: "RANGE_2G", 4: "RANGE_4G", 8: "RANGE_8G", 16: "RANGE_16G"}
_GYRO_RANGES = {250: "RANGE_250DPS", 500: "RANGE_500DPS", 1000: "RANGE_1000DPS", 2000: "RANGE_2000DPS"}


@dataclass(frozen=True)
class Capability:
    """What a CAP line says about the board."""

    firmware: str
    accel_range_g: int
    gyro_range_dps: int
    rate_hz: float
    magnetometer: str  #: "HMC5883L", "QMC5883L", "HMC5883L-nordy" or "none"
    mag_axes: AxisMap
    keys: dict[str, str]

    @classmethod
    def from_line(cls, line: Line) -> Capability:
        if line.kind != "CAP":
            raise ProtocolError(f"not a capability line: {line.text!r}")
        keys = line.keys()
        try:
            return cls(
                firmware=keys["fw"],
                accel_range_g=int(keys["acc"].removesuffix("g")),
                gyro_range_dps=int(keys["gyr"].removesuffix("dps")),
                rate_hz=float(keys["rate"]),
                magnetometer=keys["mag"].split("@")[0],
                mag_axes=AxisMap.parse(keys["magaxes"]) if "magaxes" in keys else IDENTITY_AXES,
                keys=keys,
            )
        except (KeyError, ValueError) as error:
            raise ProtocolError(f"capability line without a usable {error}: {line.text!r}") from error


@dataclass
class Recording:
    """The lines of one session with the board, sorted by kind."""

    capability: Capability | None = None
    raw: list[RawSample] = field(default_factory=list)
    attitude: list[Attitude] = field(default_factory=list)
    messages: list[Line] = field(default_factory=list)  #: INFO, WARN, ERR, OK, ...

    @classmethod
    def from_lines(cls, lines: Iterable[Line]) -> Recording:
        recording = cls()
        for line in lines:
            if line.kind == "CAP":
                recording.capability = Capability.from_line(line)
            elif line.kind == "RAW":
                recording.raw.append(RawSample.from_line(line))
            elif line.kind == "ATT":
                recording.attitude.append(Attitude.from_line(line))
            elif line.kind != "PLAIN":
                recording.messages.append(line)
        return recording


def _big_endian(values: NDArray[np.int64]) -> NDArray[np.uint8]:
    """(N, k) int16 values as (N, 2k) big-endian bytes."""
    return np.ascontiguousarray(values.astype(">i2")).view(np.uint8).reshape(values.shape[0], -1)


def raw_to_log(samples: list[RawSample], capability: Capability) -> Log:
    """RAW samples as a log: t = sample index / rate; accelerometer, gyroscope and the
    magnetometer (body frame, NaN rows without a new reading) decoded as on the board."""
    if not samples:
        raise ValueError("no RAW lines to make a log of: was the board in raw mode ($LBMODE,raw)?")
    index = np.array([s.sample for s in samples], dtype=np.int64)
    counts = np.array([(*s.accel, s.temperature, *s.gyro) for s in samples], dtype=np.int64)
    imu = mpu6050.decode(
        _big_endian(counts),
        getattr(mpu6050.Mpu6050AccelRange, _ACCEL_RANGES[capability.accel_range_g]),
        getattr(mpu6050.Mpu6050GyroRange, _GYRO_RANGES[capability.gyro_range_dps]),
    )
    mag = np.full((len(samples), 3), np.nan)
    rows = np.array([s.mag is not None for s in samples])
    if rows.any() and capability.magnetometer != "none":
        field_counts = np.array([s.mag for s in samples if s.mag is not None], dtype=np.int64)
        if capability.magnetometer == "QMC5883L":
            little = np.ascontiguousarray(field_counts.astype("<i2")).view(np.uint8).reshape(-1, 6)
            chip = qmc5883l.decode(little).magnetometer
        else:  # the HMC5883L's registers hold X, Z, Y
            chip = hmc5883l.decode(_big_endian(field_counts[:, [0, 2, 1]])).magnetometer
        mag[rows] = capability.mag_axes.to_body(chip)
    return Log(
        t=index / capability.rate_hz,
        gyr=imu.gyroscope.astype(np.float64),
        acc=imu.accelerometer.astype(np.float64),
        mag=mag,
        extra={"sample": index.astype(np.float64), "temp": imu.temperature.astype(np.float64)},
        meta={
            "rate_hz": capability.rate_hz,
            "imu": "MPU6050",
            "mag_chip": capability.magnetometer,
            "mag_axes": str(capability.mag_axes),
            "firmware": capability.firmware,
            "accel_range": f"{capability.accel_range_g}g",
            "gyro_range": f"{capability.gyro_range_dps}dps",
        },
    )
