"""Importers: public recordings as Laban logs (units, frames and metadata converted).

- BROAD (Laidig et al., Data 6(7), 2021; CC BY 4.0): MATLAB v5 files with IMU data
  and optical ground truth relative to East-North-Up, turned into North-West-Up.
- Fusion's example (xioTechnologies/Fusion, MIT): CSV in s, °/s, g, µT.
- sunsided/sensor-fusion set 1 (EUPL-1.2): MPU6050 + HMC5883L, MATLAB v7.3 (HDF5),
  in g, °/s and gauss, with the accelerometer and gyroscope X axes flipped.

Every importer checks its log as the reader does (`laban.logfile.check_log`) before
returning it, so nothing is written that `read_log` would refuse. Rows dropped (time
not increasing, a cut-off last line) are counted in a warning.
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from .earth import MICROTESLA_PER_GAUSS, STANDARD_GRAVITY
from .geometry import enu_to_nwu
from .logfile import Log, LogError, LogWarning, check_log, increasing, read_input

FloatArray = NDArray[np.float64]


def _require_file(path: Path, kind: str) -> None:
    if not path.is_file():
        raise LogError(f"{path}: no such file (expected {kind})")


def import_broad(path: str | Path) -> Log:
    """One BROAD trial (.mat) as a log with truth; the ``movement`` column marks the
    samples the benchmark's errors count."""
    from scipy.io import loadmat
    from scipy.io.matlab import MatReadError

    path = Path(path)
    _require_file(path, "a BROAD trial .mat file")
    try:
        data = loadmat(path)
    except (ValueError, OSError, NotImplementedError, MatReadError) as error:
        raise LogError(
            f"{path}: not a readable MATLAB v5 file ({error}); is it empty or cut short? download the trial again"
        ) from error
    missing = [k for k in ("imu_acc", "imu_gyr", "imu_mag", "opt_quat", "sampling_rate") if k not in data]
    if missing:
        raise LogError(f"{path}: not a BROAD trial, missing {', '.join(missing)}")
    rate = float(np.asarray(data["sampling_rate"], dtype=float).ravel()[0])
    if not (np.isfinite(rate) and rate > 0):
        raise LogError(f"{path}: sampling_rate is {rate}, not a positive rate in Hz")
    acc = np.asarray(data["imu_acc"], dtype=float)
    count = len(acc)
    quat_enu = np.asarray(data["opt_quat"], dtype=float)
    truth = enu_to_nwu(quat_enu)
    truth[~np.all(np.isfinite(quat_enu), axis=1)] = np.nan
    truth *= np.where(truth[:, :1] < 0, -1.0, 1.0)
    movement = np.asarray(data.get("movement", np.ones((count, 1))), dtype=float).ravel()
    trial = path.stem
    meta: dict[str, object] = {
        "rate_hz": rate,
        "source": f"BROAD trial {trial}",
        "dataset": "BROAD, Laidig, Caruso, Cereatti, Seel, Data 6(7), 2021, doi:10.3390/data6070072",
        "licence": "CC BY 4.0",
        "imu": "myon aktos-t",
        "truth": "optical (Optitrack), turned from ENU into NWU: q_NWU = Rz(-90 deg) * q_ENU",
        "trial": trial,
        "calibrated": "gyro,accel,mag",
        "calibration": "by the BROAD authors (the published trials are calibrated)",
    }
    trials = path.parent / "trials.json"
    if trials.is_file():
        info = json.loads(trials.read_text()).get("trials", {}).get(trial, {})
        if "description" in info:
            meta["description"] = str(info["description"]).replace("\n", " ")
    try:
        log = Log(
            t=np.arange(count) / rate,
            acc=acc,
            gyr=np.asarray(data["imu_gyr"], dtype=float),
            mag=np.asarray(data["imu_mag"], dtype=float),
            truth=truth,
            extra={"movement": movement},
            meta=meta,
        )
    except ValueError as error:
        raise LogError(f"{path}: not a BROAD trial: {error}") from error
    check_log(log, f"{path}: not imported")
    return log


FUSION_COLUMNS = (
    "Time (s)",
    "Gyroscope X (deg/s)",
    "Gyroscope Y (deg/s)",
    "Gyroscope Z (deg/s)",
    "Accelerometer X (g)",
    "Accelerometer Y (g)",
    "Accelerometer Z (g)",
    "Magnetometer X (uT)",
    "Magnetometer Y (uT)",
    "Magnetometer Z (uT)",
)


def import_fusion_csv(path: str | Path) -> Log:
    """Fusion's example CSV (time s, gyro °/s, accel g, mag µT) as a log."""
    import io

    path = Path(path)
    _require_file(path, "a Fusion sensor_data.csv")
    data = read_input(path, "Fusion sensor_data.csv")
    if data and not data.endswith(b"\n"):
        cut = data.rfind(b"\n") + 1
        line = data[:cut].count(b"\n") + 1
        warnings.warn(
            f"{path}:{line}: the last line is cut off (no end of line); it was dropped",
            LogWarning,
            stacklevel=2,
        )
        data = data[:cut]
    try:
        frame = pd.read_csv(io.BytesIO(data), dtype=float, skip_blank_lines=True)
    except (ValueError, pd.errors.ParserError, pd.errors.EmptyDataError) as error:
        raise LogError(f"{path}: not a Fusion CSV of numbers ({error}); fix or delete the damaged row") from error
    columns = [c.strip() for c in frame.columns]
    if tuple(columns) != FUSION_COLUMNS:
        raise LogError(f"{path}: the header must be {', '.join(FUSION_COLUMNS)}; found {', '.join(columns)}")
    values = frame.to_numpy(dtype=float)
    short = np.flatnonzero(~np.all(np.isfinite(values), axis=1))
    if short.size:
        raise LogError(
            f"{path}:{int(short[0]) + 2}: a field is missing or not a finite number (the row needs "
            f"{len(FUSION_COLUMNS)}); fix or delete that row"
        )
    if len(values) < 2:
        raise LogError(f"{path}: {len(values)} data rows; a recording needs at least 2")
    t, keep = _increasing(values[:, 0], path)
    values = values[keep]
    log = Log(
        t=t,
        gyr=np.radians(values[:, 1:4]),
        acc=values[:, 4:7] * STANDARD_GRAVITY,
        mag=values[:, 7:10],
        meta={
            "rate_hz": round(float(1.0 / np.median(np.diff(t))), 3),
            "source": f"Fusion example {path.name}",
            "dataset": "xioTechnologies/Fusion, Examples/Python/sensor_data.csv",
            "licence": "MIT",
        },
    )
    check_log(log, f"{path}: not imported")
    return log


def _increasing(t: FloatArray, source: Path) -> tuple[FloatArray, NDArray[np.bool_]]:
    """Keeps the samples whose time increases (drops repeated or backwards stamps, with a
    warning that counts them)."""
    keep = increasing(t)
    dropped = int(np.count_nonzero(~keep))
    if dropped:
        first = int(np.flatnonzero(~keep)[0])
        warnings.warn(
            f"{source}: {dropped} of {len(t)} samples dropped because their time does not increase "
            f"(the first: sample {first}, t = {t[first]:g} s after {t[first - 1]:g} s)",
            LogWarning,
            stacklevel=3,
        )
    return t[keep], keep


def _read_buffer(path: Path, key: str, rows: int) -> FloatArray:
    import h5py

    _require_file(path, f"an HDF5 .mat file with {key}")
    try:
        with h5py.File(path, "r") as handle:
            if key not in handle:
                raise LogError(f"{path}: no dataset {key} (found {', '.join(handle.keys())})")
            values = np.asarray(handle[key][()], dtype=float)
    except OSError as error:
        raise LogError(f"{path}: not a MATLAB v7.3 (HDF5) file ({error})") from error
    if values.ndim != 2 or values.shape[0] != rows:
        raise LogError(f"{path}: {key} has shape {values.shape}, expected ({rows}, N)")
    return values


def import_sunsided(directory: str | Path) -> Log:
    """One folder of sunsided/sensor-fusion set 1 as a log.

    The MPU6050 (100 Hz) gives the rows; each HMC5883L sample (75 Hz, own clock) is
    put on the first row at or after its time stamp, the other rows have no
    magnetometer value. The accelerometer and gyroscope X axes are negated (the
    set's documented sign flip); gauss become µT, g m/s², °/s rad/s.
    """
    directory = Path(directory)
    if not directory.is_dir():
        raise LogError(f"{directory}: not a folder (expected one motion folder of the sunsided set)")
    accel = _read_buffer(directory / "mpu6050_accelerometer.mat", "accelBuffer", 4)
    gyro = _read_buffer(directory / "mpu6050_gyroscope.mat", "gyroBuffer", 4)
    compass = _read_buffer(directory / "hmc5883l_compass.mat", "compassBuffer", 4)
    if accel.shape != gyro.shape or not np.array_equal(accel[0], gyro[0]):
        raise LogError(f"{directory}: accelerometer and gyroscope time stamps differ; the set stores them together")
    t, keep = _increasing(accel[0], directory)
    acc = accel[1:, keep].T * STANDARD_GRAVITY
    gyr = np.radians(gyro[1:, keep].T)
    acc[:, 0] *= -1.0
    gyr[:, 0] *= -1.0
    extra: dict[str, FloatArray] = {}
    temperature_file = directory / "mpu6050_temperature.mat"
    if temperature_file.is_file():
        temperature = _read_buffer(temperature_file, "temperatureBuffer", 2)
        if temperature.shape[1] == accel.shape[1]:
            extra["temp"] = temperature[1, keep]
    mag = np.full((len(t), 3), np.nan)
    mag_t = compass[0]
    rows = np.searchsorted(t, mag_t, side="left")
    inside = rows < len(t)
    # Several samples before one row: the latest wins, as a register would hold it.
    order = np.flatnonzero(inside)
    mag[rows[order]] = compass[1:, order].T * MICROTESLA_PER_GAUSS
    placed = len(np.unique(rows[order]))
    log = Log(
        t=t - t[0],
        acc=acc,
        gyr=gyr,
        mag=mag,
        extra=extra,
        meta={
            "rate_hz": round(float(len(t) / (t[-1] - t[0])), 3),
            "source": f"sunsided/sensor-fusion set 1, {directory.name}",
            "dataset": "sunsided/sensor-fusion, set 1 (MPU6050 + HMC5883L)",
            "licence": "EUPL-1.2",
            "imu": "MPU6050, accel ±2 g, gyro ±250 dps (saturates)",
            "mag_chip": "HMC5883L",
            "mag_axes": "+x+y+z (as recorded; not aligned to north)",
            "time_origin_s": float(t[0]),
            "corrections": "accelerometer and gyroscope X negated (documented sign flip of set 1)",
            "mag_samples": f"{placed} of {len(mag_t)} placed on rows",
        },
    )
    check_log(log, f"{directory}: not imported")
    return log
