"""The feed of the simulated board: the digital twin's register bytes per simulated time
step, which laban-board's virtual chips serve to the firmware (docs/sim.md).

Times are CPU cycles of the simulated ATmega328P (16 MHz): the twin's MPU6050 samples
fall on whole milliseconds, so they land on exact cycles, where the virtual MPU6050's
sample clock ticks. Each magnetometer record is the instant the chip's data registers
take the sample (its measurement plus the 6 ms conversion), with the bytes of every
HMC5883L gain and of both QMC5883L ranges, so that the chip serves the counts of the
range the firmware set.

The file layout is written out in sim/board/LabanBoardFeed.h.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .. import _core, mpu6050
from ..earth import MICROTESLA_PER_GAUSS
from ..hmc5883l import Hmc5883lGain
from ..qmc5883l import Qmc5883lRange
from ..twin.board import Simulation
from ..twin.magnetometer import CONVERSION_TIME_S

__all__ = [
    "DEFAULT_FREQUENCY_HZ",
    "Feed",
    "feed_from_simulation",
    "hmc5883l_bytes",
    "qmc5883l_bytes",
    "read_feed",
    "write_feed",
]

#: The Uno's clock, Hz: the feed's time unit is one cycle of it.
DEFAULT_FREQUENCY_HZ = 16_000_000

MAGIC = b"LBFEED01"
HEADER_BYTES = 64
MPU_RECORD = np.dtype([("cycle", "<u8"), ("burst", "u1", (14,))])
MAG_RECORD = np.dtype(
    [
        ("cycle", "<u8"),
        ("hmc", "u1", (8, 6)),
        ("qmc", "u1", (2, 6)),
        ("qmc_overflow", "u1", (2,)),
        ("qmc_temperature", "<i2"),
    ]
)
#: The QMC5883L's temperature sensor: about 100 LSB/°C, its offset not calibrated (the
#: datasheet: "only relative values of temperature are accurate"); the feed puts 0 at 25 °C.
QMC5883L_TEMPERATURE_LSB_PER_C = 100.0


def hmc5883l_bytes(chip_field: NDArray[np.float64], gain: Hmc5883lGain) -> NDArray[np.uint8]:
    """The HMC5883L's 6 data bytes (X, Z, Y; MSB first) for fields on its axes (K, 3) in
    µT at `gain`: counts rounded to nearest, a channel beyond -2048..2047 reads -4096
    (the datasheet's overflow), exactly as the twin rounds its own gain."""
    lsb_per_gauss = float(_core.hmc5883l_gain_lsb_per_gauss(gain))
    counts = np.rint(np.asarray(chip_field, dtype=np.float64) * lsb_per_gauss / MICROTESLA_PER_GAUSS)
    counts[np.abs(counts) > 2047] = -4096
    ordered = np.ascontiguousarray(counts[:, [0, 2, 1]].astype(">i2"))
    return ordered.view(np.uint8).reshape(len(counts), 6)


def qmc5883l_bytes(
    chip_field: NDArray[np.float64], range: Qmc5883lRange
) -> tuple[NDArray[np.uint8], NDArray[np.bool_]]:
    """The QMC5883L's 6 data bytes (X, Y, Z; LSB first) and its OVL flag for fields on
    its axes (K, 3) in µT at `range` (±2 G: 12000 LSB/G, ±8 G: 3000 LSB/G): counts
    rounded to nearest and saturated at -32768..32767, OVL where any channel was beyond."""
    counts = np.rint(
        np.asarray(chip_field, dtype=np.float64)
        * float(_core.qmc5883l_sensitivity_lsb_per_gauss(range))
        / MICROTESLA_PER_GAUSS
    )
    overflow = np.any((counts < -32768) | (counts > 32767), axis=1)
    words = np.ascontiguousarray(np.clip(counts, -32768, 32767).astype("<i2"))
    return words.view(np.uint8).reshape(len(counts), 6), overflow


@dataclass(frozen=True)
class Feed:
    """The records of a feed file, in memory."""

    frequency_hz: int
    mpu_period_cycles: int  #: between the twin's MPU6050 samples (0 without them)
    mpu_sample_rate_divider: int  #: the twin's SMPLRT_DIV, CONFIG, GYRO_CONFIG and ACCEL_CONFIG
    mpu_config: int
    mpu_gyro_config: int
    mpu_accel_config: int
    mpu: NDArray[np.void]  #: MPU_RECORD: cycle, burst (14 bytes from 0x3B)
    mag: NDArray[np.void]  #: MAG_RECORD: cycle, hmc (8 gains × 6), qmc (2 ranges × 6), qmc_overflow, qmc_temperature

    def mpu_index_at(self, cycle: int) -> int:
        """Index of the MPU6050 record in force at `cycle` (the latest at or before it), -1 if none."""
        return int(np.searchsorted(self.mpu["cycle"], np.uint64(cycle), side="right")) - 1

    def mag_index_at(self, cycle: int) -> int:
        """Index of the magnetometer record in force at `cycle`, -1 if none."""
        return int(np.searchsorted(self.mag["cycle"], np.uint64(cycle), side="right")) - 1

    def write(self, path: str | Path) -> Path:
        path = Path(path)
        header = bytearray(HEADER_BYTES)
        header[0:8] = MAGIC
        np.frombuffer(memoryview(header)[8:28], dtype="<u4")[:] = [
            HEADER_BYTES,
            self.frequency_hz,
            len(self.mpu),
            len(self.mag),
            self.mpu_period_cycles,
        ]
        header[28:32] = bytes(
            [self.mpu_sample_rate_divider, self.mpu_config, self.mpu_gyro_config, self.mpu_accel_config]
        )
        header[32:36] = np.array([MPU_RECORD.itemsize, MAG_RECORD.itemsize], dtype="<u2").tobytes()
        with path.open("wb") as out:
            out.write(bytes(header))
            out.write(np.ascontiguousarray(self.mpu, dtype=MPU_RECORD).tobytes())
            out.write(np.ascontiguousarray(self.mag, dtype=MAG_RECORD).tobytes())
        return path


def feed_from_simulation(simulation: Simulation, frequency_hz: int = DEFAULT_FREQUENCY_HZ) -> Feed:
    """The feed of a twin recording: its MPU6050 bursts at their sample times, its
    magnetometer samples at the end of their conversion, in cycles of `frequency_hz`."""
    imu_truth = simulation.truth["mpu6050"]
    if not isinstance(imu_truth, dict):
        raise ValueError("the simulation's truth has no MPU6050 settings: make it with laban.twin.simulate")
    divider = int(imu_truth["sample_rate_divider"])
    dlpf = mpu6050.Mpu6050Dlpf(int(imu_truth["dlpf"]["setting"]))
    accel_range = mpu6050.Mpu6050AccelRange[str(imu_truth["accel_range"])]
    gyro_range = mpu6050.Mpu6050GyroRange[str(imu_truth["gyro_range"])]
    internal_hz = 1000  # the twin models the DLPF on (settings 1..6)
    period = frequency_hz * (divider + 1) // internal_hz

    mpu = np.zeros(len(simulation.log.t), dtype=MPU_RECORD)
    mpu["cycle"] = np.rint(np.asarray(simulation.log.t) * frequency_hz).astype(np.uint64)
    mpu["burst"] = simulation.imu.bursts

    magnetometer = simulation.magnetometer
    field = np.asarray(magnetometer.chip_field, dtype=np.float64)
    mag = np.zeros(len(magnetometer.measured_at), dtype=MAG_RECORD)
    mag["cycle"] = np.rint((magnetometer.measured_at + CONVERSION_TIME_S) * frequency_hz).astype(np.uint64)
    for gain in Hmc5883lGain:
        mag["hmc"][:, int(gain)] = hmc5883l_bytes(field, gain)
    for qmc_range in (Qmc5883lRange.RANGE_2GA, Qmc5883lRange.RANGE_8GA):
        data, overflow = qmc5883l_bytes(field, qmc_range)
        mag["qmc"][:, int(qmc_range)] = data
        mag["qmc_overflow"][:, int(qmc_range)] = overflow
    die = np.interp(magnetometer.measured_at, simulation.log.t, simulation.imu.temperature)
    mag["qmc_temperature"] = np.rint((die - 25.0) * QMC5883L_TEMPERATURE_LSB_PER_C).astype(np.int16)

    return Feed(
        frequency_hz=frequency_hz,
        mpu_period_cycles=period,
        mpu_sample_rate_divider=divider,
        mpu_config=int(_core.mpu6050_config_byte(dlpf)),
        mpu_gyro_config=int(_core.mpu6050_gyro_config_byte(gyro_range)),
        mpu_accel_config=int(_core.mpu6050_accel_config_byte(accel_range)),
        mpu=mpu,
        mag=mag,
    )


def write_feed(simulation: Simulation, path: str | Path, frequency_hz: int = DEFAULT_FREQUENCY_HZ) -> Path:
    """Writes the feed file of a twin recording (for laban-board --feed); returns its path."""
    return feed_from_simulation(simulation, frequency_hz).write(path)


def read_feed(path: str | Path) -> Feed:
    """Reads a feed file back (the records, the twin's MPU6050 settings)."""
    raw = Path(path).read_bytes()
    if len(raw) < HEADER_BYTES or raw[:8] != MAGIC:
        raise ValueError(f"{path} is not a feed file (no {MAGIC.decode()} header): write it with write_feed")
    header_bytes, frequency, mpu_count, mag_count, period = np.frombuffer(raw[8:28], dtype="<u4").tolist()
    mpu_bytes, mag_bytes = np.frombuffer(raw[32:36], dtype="<u2").tolist()
    if (header_bytes, mpu_bytes, mag_bytes) != (HEADER_BYTES, MPU_RECORD.itemsize, MAG_RECORD.itemsize):
        raise ValueError(f"{path} has another layout (header {header_bytes}, records {mpu_bytes} and {mag_bytes})")
    expected = HEADER_BYTES + mpu_count * MPU_RECORD.itemsize + mag_count * MAG_RECORD.itemsize
    if len(raw) != expected:
        raise ValueError(f"{path} has {len(raw)} bytes, its header says {expected}: the file is damaged")
    mpu = np.frombuffer(raw, dtype=MPU_RECORD, count=mpu_count, offset=HEADER_BYTES).copy()
    mag = np.frombuffer(
        raw, dtype=MAG_RECORD, count=mag_count, offset=HEADER_BYTES + mpu_count * MPU_RECORD.itemsize
    ).copy()
    return Feed(int(frequency), int(period), raw[28], raw[29], raw[30], raw[31], mpu, mag)
