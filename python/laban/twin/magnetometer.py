"""The simulated HMC5883L on a board with hard and soft iron.

The chip samples on its own clock (75 Hz nominal, a small clock error), each
measurement being of the field at that instant in the board's distortion:

    m_board = W m + b + n        m = Rᵀ (B_earth + disturbance)   (body frame)

with W symmetric (soft iron and the chip's gain tolerance) and b the hard iron. The
calibration that undoes it is m_c = A (m_board - b) with A = W⁻¹: the sidecar stores
b as ``hard_iron_ut`` and A as ``soft_iron``. The reading is then put on the chip's
axes (the board's signed axis map), rounded to counts of the configured gain; a
channel beyond -2048..2047 reads -4096 (overflow), as the datasheet says. The
firmware sees a new sample a conversion time later, on the first of its own sample
instants after that; the log's other rows have no magnetometer value.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .. import _core, hmc5883l
from ..earth import MICROTESLA_PER_GAUSS
from ..geometry import IDENTITY_AXES, AxisMap
from .motion import FloatArray, Motion


@dataclass(frozen=True)
class MagnetometerErrors:
    """One board's magnetometer errors."""

    hard_iron: FloatArray  #: (3,) µT, body frame
    distortion: FloatArray  #: (3, 3) W, symmetric, body frame
    noise: float = 0.2  #: µT per axis (about 2 mG, the datasheet's noise floor)
    clock_error: float = 0.0  #: relative error of the 75 Hz output clock
    axes: AxisMap = IDENTITY_AXES  #: how the chip's axes sit in the body frame

    @property
    def soft_iron(self) -> FloatArray:
        """A = W⁻¹, what calibration must find."""
        return np.asarray(np.linalg.inv(self.distortion))

    @classmethod
    def draw(cls, rng: np.random.Generator, axes: AxisMap = IDENTITY_AXES) -> MagnetometerErrors:
        """A realistic board: tens of µT of hard iron, soft iron within ±10 %."""
        off = rng.normal(0.0, 0.03, (3, 3))
        distortion = np.eye(3) + np.diag(rng.normal(0.0, 0.05, 3)) + (off + off.T) / 2.0
        hard_iron = np.clip(rng.normal(0.0, 20.0, 3), -60.0, 60.0)
        return cls(hard_iron, distortion, clock_error=float(rng.normal(0.0, 0.005)), axes=axes)

    @classmethod
    def ideal(cls, noise: bool = True) -> MagnetometerErrors:
        return cls(np.zeros(3), np.eye(3), noise=0.2 if noise else 0.0)

    def as_dict(self) -> dict[str, object]:
        return {
            "hard_iron_ut": [float(v) for v in self.hard_iron],
            "soft_iron": [[float(v) for v in row] for row in self.soft_iron],
            "distortion": [[float(v) for v in row] for row in self.distortion],
            "noise_ut": self.noise,
            "clock_error": self.clock_error,
            "axes": str(self.axes),
        }


@dataclass(frozen=True)
class MagnetometerOutput:
    """What the firmware read from the simulated chip."""

    data: NDArray[np.uint8]  #: (K, 6) bytes from register 0x03 (X, Z, Y big-endian)
    rows: NDArray[np.int64]  #: (K,) log row on which each sample appears
    measured_at: FloatArray  #: (K,) s, when the chip measured
    magnetometer: FloatArray  #: (N, 3) µT, body frame; NaN rows without a new sample
    overflow_rows: FloatArray  #: (N,) 1 on rows whose new sample overflowed (-4096), else 0
    #: (K, 3) µT on the chip's axes, noise included, before rounding to counts: what the
    #: firmware-in-the-loop feed turns into the counts of other gains and of the QMC5883L
    chip_field: FloatArray

    @property
    def overflows(self) -> int:
        """Samples with a -4096 channel."""
        return int(self.overflow_rows.sum())


#: Time from the start of a measurement to data ready with 8 samples averaged, s.
CONVERSION_TIME_S = 0.006


def simulate_magnetometer(
    trajectory: Motion,
    field_nwu: FloatArray,
    log_times: FloatArray,
    errors: MagnetometerErrors,
    rng: np.random.Generator,
    gain: hmc5883l.Hmc5883lGain = hmc5883l.DEFAULT_SETTINGS.gain,
    rate_hz: float = 75.0,
) -> MagnetometerOutput:
    """Samples the chip on its own clock and places each sample on a log row."""
    period = 1.0 / (rate_hz * (1.0 + errors.clock_error))
    first = float(rng.uniform(0.0, period))
    measured_at = np.arange(first, log_times[-1] - CONVERSION_TIME_S, period)
    motion = trajectory.sample(measured_at)
    field_body = motion.orientation.inv().apply(field_nwu + motion.disturbance)
    board = field_body @ errors.distortion.T + errors.hard_iron
    board += rng.normal(0.0, errors.noise, board.shape)
    chip = errors.axes.to_sensor(board)
    counts = np.rint(chip * float(_core.hmc5883l_gain_lsb_per_gauss(gain)) / MICROTESLA_PER_GAUSS)
    overflow = np.abs(counts) > 2047
    counts[overflow] = -4096
    ordered = counts[:, [0, 2, 1]].astype(">i2")  # registers hold X, Z, Y
    data = np.ascontiguousarray(ordered).view(np.uint8).reshape(len(measured_at), 6)

    rows = np.searchsorted(log_times, measured_at + CONVERSION_TIME_S, side="left").astype(np.int64)
    keep = rows < len(log_times)
    # Two samples before one read: the register holds the later one.
    keep &= np.append(rows[1:] != rows[:-1], True)
    data, rows, measured_at, overflow_rows = data[keep], rows[keep], measured_at[keep], overflow[keep]
    chip_field = chip[keep]
    decoded = hmc5883l.decode(data, gain)
    magnetometer = np.full((len(log_times), 3), np.nan)
    magnetometer[rows] = errors.axes.to_body(decoded.magnetometer)
    flags = np.zeros(len(log_times))
    flags[rows] = overflow_rows.any(axis=1)
    return MagnetometerOutput(data, rows, measured_at, magnetometer, flags, chip_field)
