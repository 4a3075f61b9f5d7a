"""The simulated MPU6050: datasheet noise, biases, scale and cross-axis errors, the
DLPF, the configured ranges with saturation, int16 registers.

Signal path, at the chip's 1 kHz internal rate (DLPF on):

    gyro   ω_m = M_g ω + b_g(t) + n_g        b_g(t): initial offset + random walk
    accel  f_m = M_a f + b_a + n_a           f = Rᵀ (a + g·Up), the specific force

then the DLPF (first-order low-pass at the datasheet bandwidth, followed by a pure
delay that brings the total to the datasheet delay where a first-order filter is
faster than that), decimation by 1 + SMPLRT_DIV, and rounding to int16 counts of
the configured range (saturating at -32768 / 32767). The log's values are those
register bytes decoded by the C core, as on the board.

Datasheet figures (PS-MPU-6000A rev. 3.4): gyro noise 0.005 °/s/√Hz, initial ZRO
tolerance ±20 °/s, sensitivity tolerance ±3 %, cross-axis ±2 %; accel noise
400 µg/√Hz, zero-g offset up to ±80 mg, sensitivity tolerance ±3 %, cross-axis ±2 %.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.signal import lfilter

from .. import _core, mpu6050
from ..earth import STANDARD_GRAVITY
from .motion import FloatArray, MotionSamples

#: The chip's internal sample rate with the DLPF on, Hz.
INTERNAL_RATE_HZ = 1000.0


def _matrix_list(matrix: FloatArray) -> list[list[float]]:
    return [[float(v) for v in row] for row in matrix]


@dataclass(frozen=True)
class ImuErrors:
    """One chip's errors (drawn once per simulated board)."""

    gyro_bias: FloatArray  #: (3,) rad/s at power-on
    gyro_bias_walk: float  #: rad/s/√s, random walk of the gyro bias
    gyro_matrix: FloatArray  #: (3, 3) scale and cross-axis, ω_m = M_g ω + ...
    gyro_noise_density: float  #: rad/s/√Hz
    accel_bias: FloatArray  #: (3,) m/s²
    accel_matrix: FloatArray  #: (3, 3)
    accel_noise_density: float  #: m/s²/√Hz
    temperature_start_c: float = 25.0  #: die temperature at power-on
    temperature_rise_c: float = 4.0  #: warm-up, reached with time constant below
    temperature_time_constant_s: float = 120.0

    @classmethod
    def draw(cls, rng: np.random.Generator) -> ImuErrors:
        """A realistic chip: offsets and tolerances drawn within the datasheet's limits."""

        def matrix(scale: float, cross: float) -> FloatArray:
            m = np.eye(3) + np.diag(rng.uniform(-scale, scale, 3))
            off = rng.uniform(-cross, cross, (3, 3))
            np.fill_diagonal(off, 0.0)
            return m + off

        gyro_bias = np.radians(np.clip(rng.normal(0.0, 5.0, 3), -20.0, 20.0))
        accel_bias = np.clip(rng.normal(0.0, 0.03, 3), -0.08, 0.08) * STANDARD_GRAVITY
        return cls(
            gyro_bias=gyro_bias,
            gyro_bias_walk=np.radians(0.002),
            gyro_matrix=matrix(0.03, 0.02),
            gyro_noise_density=np.radians(0.005),
            accel_bias=accel_bias,
            accel_matrix=matrix(0.03, 0.02),
            accel_noise_density=400e-6 * STANDARD_GRAVITY,
        )

    @classmethod
    def ideal(cls, noise: bool = True) -> ImuErrors:
        """No offsets, no scale or cross-axis error; datasheet noise unless noise=False."""
        return cls(
            gyro_bias=np.zeros(3),
            gyro_bias_walk=0.0,
            gyro_matrix=np.eye(3),
            gyro_noise_density=np.radians(0.005) if noise else 0.0,
            accel_bias=np.zeros(3),
            accel_matrix=np.eye(3),
            accel_noise_density=400e-6 * STANDARD_GRAVITY if noise else 0.0,
            temperature_rise_c=4.0,
        )

    def as_dict(self) -> dict[str, object]:
        out: dict[str, object] = {}
        for key, value in asdict(self).items():
            if isinstance(value, np.ndarray):
                out[key] = _matrix_list(value) if value.ndim == 2 else [float(v) for v in value]
            else:
                out[key] = float(value)
        return out


@dataclass(frozen=True)
class ImuSettings:
    """Register settings of the simulated chip (the firmware's defaults)."""

    accel_range: mpu6050.Mpu6050AccelRange = mpu6050.DEFAULT_SETTINGS.accel_range
    gyro_range: mpu6050.Mpu6050GyroRange = mpu6050.DEFAULT_SETTINGS.gyro_range
    dlpf: mpu6050.Mpu6050Dlpf = mpu6050.DEFAULT_SETTINGS.dlpf


def sample_rate_divider(rate_hz: float) -> int:
    """SMPLRT_DIV for an output rate; raises unless 1 kHz / rate is a whole number 1..256."""
    if not np.isfinite(rate_hz) or rate_hz <= 0:
        raise ValueError(
            f"{rate_hz:g} Hz is not a sample rate: give a positive rate the MPU6050 makes, "
            "1000 Hz / (1 + SMPLRT_DIV) (e.g. 1000, 500, 250, 200, 125, 100, 50)"
        )
    ratio = INTERNAL_RATE_HZ / rate_hz
    divider = round(ratio) - 1
    if not 0 <= divider <= 255 or abs(ratio - round(ratio)) > 1e-6 * ratio:
        lower = INTERNAL_RATE_HZ / (int(np.floor(ratio)) or 1)
        upper = INTERNAL_RATE_HZ / (int(np.ceil(ratio)) or 1)
        raise ValueError(
            f"{rate_hz:g} Hz is not a rate the MPU6050 makes with its DLPF on (1000 Hz / (1 + SMPLRT_DIV)); "
            f"nearest: {upper:.6g} or {lower:.6g} Hz (e.g. 1000, 500, 250, 200, 125, 100, 50)"
        )
    return int(divider)


@dataclass
class DlpfModel:
    """First-order low-pass plus a pure delay at the internal rate, for one sensor."""

    bandwidth_hz: float
    datasheet_delay_s: float
    extra_delay_samples: int = field(init=False)
    modelled_delay_s: float = field(init=False)

    def __post_init__(self) -> None:
        first_order_delay = 1.0 / (2.0 * np.pi * self.bandwidth_hz)
        self.extra_delay_samples = max(0, round((self.datasheet_delay_s - first_order_delay) * INTERNAL_RATE_HZ))
        self.modelled_delay_s = first_order_delay + self.extra_delay_samples / INTERNAL_RATE_HZ

    def apply(self, signal: FloatArray) -> FloatArray:
        alpha = 1.0 - np.exp(-2.0 * np.pi * self.bandwidth_hz / INTERNAL_RATE_HZ)
        filtered, _ = lfilter([alpha], [1.0, alpha - 1.0], signal, axis=0, zi=np.outer([1.0 - alpha], signal[0]))
        if self.extra_delay_samples:
            filtered = np.concatenate([np.repeat(filtered[:1], self.extra_delay_samples, axis=0), filtered])
            filtered = filtered[: len(signal)]
        return np.asarray(filtered)


@dataclass(frozen=True)
class ImuOutput:
    """What the simulated chip produced at the output rate."""

    sample_index: NDArray[np.int64]  #: (N,) index into the internal-rate motion
    bursts: NDArray[np.uint8]  #: (N, 14) register bytes from 0x3B
    samples: mpu6050.Mpu6050Samples  #: the bursts decoded by the C core
    gyro_bias: FloatArray  #: (N, 3) true gyro bias at each sample, rad/s
    temperature: FloatArray  #: (N,) true die temperature, °C


def _counts(values: FloatArray, lsb_per_unit: float) -> NDArray[np.int16]:
    return np.clip(np.rint(values * lsb_per_unit), -32768, 32767).astype(np.int16)


def simulate_imu(
    motion: MotionSamples,
    gravity: float,
    divider: int,
    errors: ImuErrors,
    settings: ImuSettings,
    rng: np.random.Generator,
) -> tuple[ImuOutput, dict[str, object]]:
    """Runs the chip model over motion sampled at INTERNAL_RATE_HZ; returns the output and
    the DLPF description for the truth sidecar."""
    count = len(motion.t)
    dt = 1.0 / INTERNAL_RATE_HZ
    specific_force = motion.orientation.inv().apply(motion.linear_acceleration + np.array([0.0, 0.0, gravity]))
    walk = rng.normal(0.0, errors.gyro_bias_walk * np.sqrt(dt), (count, 3))
    bias = errors.gyro_bias + np.cumsum(walk, axis=0)
    white = np.sqrt(INTERNAL_RATE_HZ / 2.0)
    gyro = motion.angular_rate @ errors.gyro_matrix.T + bias
    gyro += rng.normal(0.0, errors.gyro_noise_density * white, (count, 3))
    accel = specific_force @ errors.accel_matrix.T + errors.accel_bias
    accel += rng.normal(0.0, errors.accel_noise_density * white, (count, 3))

    info = mpu6050.dlpf_info(settings.dlpf)
    gyro_filter = DlpfModel(info.gyro_bandwidth_hz, info.gyro_delay_s)
    accel_filter = DlpfModel(info.accel_bandwidth_hz, info.accel_delay_s)
    gyro = gyro_filter.apply(gyro)
    accel = accel_filter.apply(accel)

    index = np.arange(0, count, divider + 1, dtype=np.int64)
    temperature = errors.temperature_start_c + errors.temperature_rise_c * (
        1.0 - np.exp(-motion.t[index] / errors.temperature_time_constant_s)
    )
    accel_counts = _counts(
        accel[index], float(_core.mpu6050_accel_sensitivity(settings.accel_range)) / STANDARD_GRAVITY
    )
    gyro_counts = _counts(gyro[index], float(_core.mpu6050_gyro_sensitivity(settings.gyro_range)) * 180.0 / np.pi)
    temperature_counts = np.clip(np.rint((temperature - 36.53) * 340.0), -32768, 32767).astype(np.int16)
    words = np.column_stack([accel_counts, temperature_counts, gyro_counts]).astype(">i2")
    bursts = np.ascontiguousarray(words).view(np.uint8).reshape(len(index), 14)
    samples = mpu6050.decode(bursts, settings.accel_range, settings.gyro_range)
    dlpf = {
        "setting": int(settings.dlpf),
        "model": "first-order low-pass at the datasheet bandwidth plus a pure delay (1 kHz internal rate)",
        "gyro_bandwidth_hz": gyro_filter.bandwidth_hz,
        "gyro_delay_s": gyro_filter.modelled_delay_s,
        "accel_bandwidth_hz": accel_filter.bandwidth_hz,
        "accel_delay_s": accel_filter.modelled_delay_s,
    }
    return ImuOutput(index, bursts, samples, bias[index], temperature), dlpf
