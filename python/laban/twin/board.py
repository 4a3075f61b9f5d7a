"""The simulated board: a scenario's motion, the Earth at a place and date, the
MPU6050 and the HMC5883L, into a Laban log with truth and a sidecar of every true
error parameter."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .. import __version__, earth, hmc5883l
from ..logfile import Log, write_log
from ..outputs import atomic_write, write_text
from . import scenarios
from .imu import INTERNAL_RATE_HZ, ImuErrors, ImuOutput, ImuSettings, sample_rate_divider, simulate_imu
from .magnetometer import MagnetometerErrors, MagnetometerOutput, simulate_magnetometer

#: Hanoi, where the seed's report was written.
DEFAULT_PLACE = (21.0285, 105.8542, 0.02)


@dataclass
class Simulation:
    """One simulated recording: the log, its truth sidecar and the raw register bytes."""

    log: Log
    truth: dict[str, object]
    imu: ImuOutput
    magnetometer: MagnetometerOutput
    field_nwu: NDArray[np.float64] = field(repr=False)

    def write(self, path: str | Path) -> tuple[Path, Path]:
        """Writes LOG and LOG.truth.json beside it (`sidecar_path`); returns both paths."""
        path = Path(path)
        write_log(path, self.log)
        sidecar = write_text(sidecar_path(path), json.dumps(self.truth, indent=2) + "\n")
        return path, sidecar

    def write_registers(self, path: str | Path) -> Path:
        """The raw register bytes (for the firmware-in-the-loop devices) as .npz."""
        path = Path(path)
        with atomic_write(path, binary=True) as handle:
            np.savez_compressed(
                handle,
                mpu6050_bursts=self.imu.bursts,
                hmc5883l_data=self.magnetometer.data,
                hmc5883l_rows=self.magnetometer.rows,
                t=self.log.t,
            )
        return path


def sidecar_path(log_path: str | Path) -> Path:
    """LOG.truth.json, beside LOG."""
    path = Path(log_path)
    return path.with_name(path.name + ".truth.json")


def board_errors_rng(board: int) -> np.random.Generator:
    """The generator that draws board `board`'s errors: its own stream, apart from any seed's."""
    if board < 0:
        raise ValueError(f"board {board}: a board id is a whole number >= 0")
    return np.random.default_rng([board, 0x1ABA7])


def simulate(
    scenario: str,
    duration: float,
    rate: float = 200.0,
    seed: int = 1,
    latitude: float = DEFAULT_PLACE[0],
    longitude: float = DEFAULT_PLACE[1],
    altitude_km: float = DEFAULT_PLACE[2],
    date: str | None = None,
    imu_errors: ImuErrors | None = None,
    magnetometer_errors: MagnetometerErrors | None = None,
    imu_settings: ImuSettings | None = None,
    board: int | None = None,
) -> Simulation:
    """Simulates `duration` seconds of a scenario at `rate` Hz.

    `seed` draws the motion and the noise. The board's errors (offsets, scale, axes,
    hard and soft iron) are drawn from `board` when given, the same for every seed
    (one board, many recordings), else from `seed` (each seed its own board); pass
    ImuErrors.ideal() and MagnetometerErrors.ideal() for a perfect board (noise still on).
    """
    divider = sample_rate_divider(rate)
    rng = np.random.default_rng(seed)
    motion_rng, imu_rng, mag_rng, error_rng = (np.random.default_rng(s) for s in rng.integers(0, 2**63, 4))
    if board is not None:
        error_rng = board_errors_rng(board)
    imu_errors = imu_errors if imu_errors is not None else ImuErrors.draw(error_rng)
    magnetometer_errors = magnetometer_errors if magnetometer_errors is not None else MagnetometerErrors.draw(error_rng)
    imu_settings = imu_settings or ImuSettings()

    field_model = earth.magnetic_field(latitude, longitude, altitude_km, date)
    field_nwu = field_model.vector_nwu()
    gravity = earth.gravity(latitude, altitude_km * 1000.0)

    trajectory = scenarios.build(scenario, duration, motion_rng)
    internal_t = np.arange(0.0, duration, 1.0 / INTERNAL_RATE_HZ)
    motion = trajectory.sample(internal_t)
    imu, dlpf = simulate_imu(motion, gravity, divider, imu_errors, imu_settings, imu_rng)
    t = internal_t[imu.sample_index]
    mag = simulate_magnetometer(trajectory, field_nwu, t, magnetometer_errors, mag_rng)
    truth_q = motion.orientation[imu.sample_index].as_quat(scalar_first=True)
    truth_q *= np.where(truth_q[:, :1] < 0, -1.0, 1.0)  # one hemisphere: w >= 0

    actual_rate = INTERNAL_RATE_HZ / (divider + 1)
    meta: dict[str, object] = {
        "rate_hz": actual_rate,
        "source": f"laban simulate {scenario} --duration {duration:g} --rate {rate:g} --seed {seed}"
        + ("" if board is None else f" --board {board}"),
        "scenario": scenario,
        "seed": seed,
        **({} if board is None else {"board": board}),
        "latitude_deg": latitude,
        "longitude_deg": field_model.longitude_deg,
        "altitude_km": altitude_km,
        "date": field_model.date,
        "declination_deg": round(field_model.declination_deg, 4),
        "inclination_deg": round(field_model.inclination_deg, 4),
        "field_ut": round(field_model.total_ut, 4),
        "gravity_ms2": round(gravity, 6),
        "imu": "MPU6050 (simulated)",
        "accel_range": imu_settings.accel_range.name.removeprefix("RANGE_").lower(),
        "gyro_range": imu_settings.gyro_range.name.removeprefix("RANGE_").lower(),
        "dlpf": int(imu_settings.dlpf),
        "mag_chip": "HMC5883L (simulated)",
        "mag_gain": hmc5883l.DEFAULT_SETTINGS.gain.name.removeprefix("GAIN_").replace("_", ".").lower(),
        "mag_rate_hz": 75,
        "mag_axes": str(magnetometer_errors.axes),
        "laban_version": __version__,
    }
    log = Log(
        t=t,
        acc=imu.samples.accelerometer,
        gyr=imu.samples.gyroscope,
        mag=mag.magnetometer,
        truth=truth_q,
        extra={"temp": imu.samples.temperature, "mag_overflow": mag.overflow_rows},
        meta=meta,
    )
    truth: dict[str, object] = {
        "laban_version": __version__,
        "scenario": scenario,
        "seed": seed,
        "board": board,
        "duration_s": duration,
        "rate_hz": actual_rate,
        "place": {
            "latitude_deg": latitude,
            "longitude_deg": field_model.longitude_deg,
            "altitude_km": altitude_km,
        },
        "date": field_model.date,
        "earth": {
            "gravity_ms2": gravity,
            "field": field_model.as_dict(),
            "field_nwu_ut": [float(v) for v in field_nwu],
        },
        "mpu6050": {
            **imu_errors.as_dict(),
            "gyro_bias_final": [float(v) for v in imu.gyro_bias[-1]],
            "accel_range": imu_settings.accel_range.name,
            "gyro_range": imu_settings.gyro_range.name,
            "sample_rate_divider": divider,
            "dlpf": dlpf,
            "saturated_samples": int(np.count_nonzero(imu.samples.saturated)),
        },
        "magnetometer": {
            "chip": "HMC5883L",
            "gain": hmc5883l.DEFAULT_SETTINGS.gain.name,
            "rate_hz": 75.0,
            **magnetometer_errors.as_dict(),
            "samples": len(mag.rows),
            "overflow_samples": mag.overflows,
        },
        "events": [{"kind": e.kind, "start_s": e.start_s, "end_s": e.end_s, **e.detail} for e in trajectory.events],
    }
    if trajectory.parameters:
        truth["motion"] = trajectory.parameters
    return Simulation(log, truth, imu, mag, field_nwu)
