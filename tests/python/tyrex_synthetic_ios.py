"""A synthetic iOS trial of the tyrex smartphone benchmark, written in the exact format
the authors' loadiOSDataset.m reads (and the SensLogs iOS recorder writes), from the
known motion of tests/python/tyrex_synthetic.py, with its own known phone → rigid
body rotation C, room → Earth rotation E, time offset, boot time, sensor errors and
calibration recordings (for tests/python/test_tyrex_ios.py).

A folder ios/<name>/ holds, one sample per line, numbers separated by one space, in
"%.4f" (the accuracy "%d"), each file's time stamps (s since the phone's boot) on its
own sensor's clock and rate, a little irregular:

- gyroscope.txt: t, x y z rad/s, raw (the bias not removed);
- accelerometer.txt: t, x y z in g with Apple's sign, i.e. -specific force / 9.80665;
- magnetometer.txt: t, x y z µT, raw (soft and hard iron);
- magnetometer-calibrated.txt: t, x y z µT, iOS's calibrated field, accuracy (0-2);
- attitude.txt: t, w x y z (the phone's own attitude: written, not read);
- description.txt: "[Time]\\nBootTime = <uptime at the start>", no end of line;
- timeAlignment.txt: s added to phone time (t - BootTime) to get motion-capture time.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from tyrex_synthetic import (
    FIELD_NWU,
    GRAVITY,
    Synthetic,
    linear_acceleration,
    orientation,
    write_capture,
    write_catalogue_line,
)

STANDARD_GRAVITY = 9.80665  #: m/s² per g, as loadiOSDataset.m's Constants.STANDARD_GRAVITY
GYRO_PERIOD = 0.01  #: s
MAG_PERIOD = 0.02
MOTION_PERIOD = 0.01  #: device motion (attitude, calibrated field)
JITTER = 0.0003  #: s, each time stamp off its period's grid by up to this
BOOT_S = 51873.2216  #: the phone's uptime when the trial's recording started, s
SOFT = np.array([[0.96, -0.03, 0.02], [-0.03, 1.04, 0.01], [0.02, 0.01, 0.99]])  #: raw = SOFT m + HARD
HARD = np.array([-143.0, 36.5, -212.0])  #: µT
GYRO_BIAS = np.array([-0.0183, 0.0091, 0.0047])  #: rad/s
PHONE_FIELD_ERROR = np.array([0.8, -1.1, 0.6])  #: µT, iOS's calibrated field is off by this
OFFSET = -1.7  #: s, phone → motion-capture time
PHONE_TO_BODY = Rotation.from_rotvec(np.radians([-3.0, 1.5, 2.2]))  #: C
ROOM_X_HEADING_DEG = 140.0
ROOM_TO_NWU = Rotation.from_euler("z", -ROOM_X_HEADING_DEG, degrees=True) * Rotation.from_rotvec(
    np.radians([-0.25, 0.4, 0.0])
)  #: E


def stamps(start: float, period: float, seconds: float, rng: np.random.Generator) -> np.ndarray:
    """A sensor's time stamps (s from the recording's start), irregular by up to JITTER."""
    grid = start + np.arange(int(seconds / period)) * period
    return np.sort(grid + rng.uniform(-JITTER, JITTER, len(grid)))


def rates(motion: Callable[[np.ndarray], Rotation], t: np.ndarray, step: float = 1e-4) -> np.ndarray:
    """ω in the phone frame, rad/s (central difference of the orientation)."""
    return np.asarray((motion(t - step / 2).inv() * motion(t + step / 2)).as_rotvec() / step)


def write_file(path: Path, t: np.ndarray, values: np.ndarray, accuracy: np.ndarray | None = None) -> None:
    """One sensor file as the recorder writes it: "%.4f" separated by one space."""
    table = np.column_stack([t, values])
    lines = [" ".join(f"{v:.4f}" for v in row) for row in table]
    if accuracy is not None:
        lines = [f"{line} {int(a)}" for line, a in zip(lines, accuracy, strict=True)]
    path.write_text("".join(f"{line}\n" for line in lines))


def write_recording(
    folder: Path,
    motion: Callable[[np.ndarray], Rotation],
    linear: Callable[[np.ndarray], np.ndarray],
    seconds: float,
    rng: np.random.Generator,
    boot: float = BOOT_S,
) -> None:
    """The phone's files of one iOS recording (trial or calibration) of `motion` (phone →
    NWU) with linear acceleration `linear` (NWU, m/s²), from its start (t = 0 at BootTime)."""
    folder.mkdir(parents=True)
    t = stamps(0.0213, GYRO_PERIOD, seconds, rng)
    gyro = rates(motion, t) + GYRO_BIAS + rng.normal(0.0, 0.002, (len(t), 3))
    write_file(folder / "gyroscope.txt", t + boot, gyro)
    t = stamps(0.0249, GYRO_PERIOD, seconds, rng)
    force = motion(t).inv().apply(linear(t) + [0.0, 0.0, GRAVITY])  # specific force, phone frame, m/s²
    apple = -force / STANDARD_GRAVITY + rng.normal(0.0, 0.002, force.shape)  # g, Apple's sign
    write_file(folder / "accelerometer.txt", t + boot, apple)
    t = stamps(0.0131, MAG_PERIOD, seconds, rng)
    field = motion(t).inv().apply(np.tile(FIELD_NWU, (len(t), 1)))
    write_file(folder / "magnetometer.txt", t + boot, field @ SOFT.T + HARD + rng.normal(0.0, 0.3, field.shape))
    t = stamps(0.0158, MOTION_PERIOD, seconds, rng)
    q = motion(t)
    field = q.inv().apply(np.tile(FIELD_NWU, (len(t), 1))) + PHONE_FIELD_ERROR + rng.normal(0.0, 0.2, (len(t), 3))
    accuracy = np.where(np.arange(len(t)) < 50, 0, 2)  # low at first, then high (uncalibrated is not written)
    write_file(folder / "magnetometer-calibrated.txt", t + boot, field, accuracy)
    write_file(folder / "attitude.txt", t + boot, q.as_quat(scalar_first=True))
    (folder / "description.txt").write_text(f"[Time]\nBootTime = {boot:.4f}")


def write_calibrations(ios: Path, device: str = "iPhone5", day: str = "d3", seed: int = 11) -> None:
    """calib_gyr_<device>_<day> (12 s still) and calib_mag_<device>_<day> (a 60 s tumble)."""
    rng = np.random.default_rng(seed)

    def still(t: np.ndarray) -> Rotation:
        return Rotation.from_euler("ZYX", np.tile([2.1, -0.03, 0.02], (len(t), 1)))

    def tumble(t: np.ndarray) -> Rotation:
        return Rotation.from_euler("ZYX", np.column_stack([0.9 * t, 1.3 * np.sin(0.21 * t), 1.1 * t]))

    def resting(t: np.ndarray) -> np.ndarray:
        return np.zeros((len(t), 3))

    write_recording(ios / f"calib_gyr_{device}_{day}", still, resting, 12.0, rng, boot=40211.5032)
    write_recording(ios / f"calib_mag_{device}_{day}", tumble, resting, 60.0, rng, boot=39920.0871)


def write_ios_trial(
    root: Path,
    name: str = "Synth_iPhone5_NoDist_AR",
    *,
    day: str = "d3",
    catalogue: bool = True,
    seed: int = 5,
) -> Synthetic:
    """An iOS trial folder, its motion capture, the day's calibration recordings and an
    AttitudeBenchmarks.m line that lists it (calibration 'i5<day>'), under `root`."""
    rng = np.random.default_rng(seed)
    ios = root / "ios"
    folder = ios / name
    device = name.split("_")[1]
    write_recording(folder, orientation, linear_acceleration, 44.0, rng)
    (folder / "timeAlignment.txt").write_text(f"  {OFFSET:.7e}\n")
    untracked = (12.0, 12.4)
    write_capture(root, name, orientation, OFFSET, PHONE_TO_BODY, ROOM_TO_NWU, untracked)
    if not (ios / f"calib_gyr_{device}_{day}").exists():
        write_calibrations(ios, device, day)
    excluded = (25.0, 26.5)
    if catalogue:
        prefix = {"iPhone5": "i5", "iPhone4S": "i4"}[device]
        write_catalogue_line(root, name, device, f"{prefix}{day}", excluded)
    return Synthetic(root, name, folder, OFFSET, PHONE_TO_BODY, ROOM_TO_NWU, ROOM_X_HEADING_DEG, untracked, excluded)
