"""A synthetic trial of the tyrex smartphone benchmark, written in the benchmark's
exact file formats from a known motion, with known constant rotations, time offset,
sensor errors and calibration recordings (for tests/python/test_tyrex.py).

The motion: the phone (body) → NWU orientation Q(t) lies still for its first 2 s (the
frame check's rows at rest), then turns about every axis (rates to about 3 rad/s)
while it is carried in loops, with a walking-like linear acceleration.
The motion capture sees its rigid body, R_k = E⁻¹ Q(τ_k - offset) C⁻¹ at τ_k = k / 60 s,
with C phone → rigid body and E room → NWU.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.io
from scipy.spatial.transform import Rotation

from laban import earth
from laban.tyrex.calibrate import LATITUDE_DEG

GYRO_PERIOD = 0.0050354  #: s, the Nexus 5's
MAG_PERIOD = 0.0201416
FRAME_RATE = 60.0
GRAVITY = earth.gravity(LATITUDE_DEG, 200.0)
#: The room's field: WMM-like strength and dip (so the calibration's dip check stays quiet).
FIELD_UT = 47.06
DIP_DEG = 61.05
FIELD_NWU = FIELD_UT * np.array([np.cos(np.radians(DIP_DEG)), 0.0, -np.sin(np.radians(DIP_DEG))])
SOFT = np.array([[1.03, 0.02, -0.01], [0.02, 0.97, 0.015], [-0.01, 0.015, 1.01]])  #: raw = SOFT m + HARD
HARD = np.array([60.0, -50.0, 400.0])  #: µT
GYRO_BIAS = np.array([0.0138, -0.0052, 0.0710])  #: rad/s, the phone's real one
PHONE_BIAS_ERROR = np.array([0.002, -0.003, 0.0025])  #: rad/s, the phone's own estimate is off by this
PHONE_HARD_IRON_ERROR = np.array([1.5, -2.0, 1.0])  #: µT


@dataclass
class Synthetic:
    """What the synthetic trial was made with."""

    root: Path
    name: str
    folder: Path
    offset: float  #: the true phone → motion-capture time offset, s
    phone_to_body: Rotation  #: C
    room_to_nwu: Rotation  #: E
    room_x_heading_deg: float
    untracked_s: tuple[float, float]  #: motion-capture time span of untracked frames
    excluded_s: tuple[float, float]  #: the interval the .m file excludes

    def orientation(self, t: np.ndarray) -> Rotation:
        """The true phone → NWU orientation at phone times t."""
        return orientation(t)


STILL_S = 2.0  #: phone time until which the phone lies still, s; it starts moving over the next 2 s


def _onset(t: np.ndarray) -> np.ndarray:
    """0 while still, rising smoothly to 1 over 2 s."""
    x = np.clip((np.asarray(t, dtype=float) - STILL_S) / 2.0, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def orientation(t: np.ndarray) -> Rotation:
    roll = 0.5 * np.sin(2 * np.pi * 0.7 * t) + 0.2 * np.sin(2 * np.pi * 1.9 * t + 1.0)
    pitch = 0.4 * np.sin(2 * np.pi * 0.45 * t + 0.3) + 0.15 * np.sin(2 * np.pi * 2.3 * t)
    yaw = 0.3 * t + 0.8 * np.sin(2 * np.pi * 0.2 * t)
    return Rotation.from_euler("ZYX", np.column_stack([yaw, pitch, roll]) * _onset(t)[:, None])


def body_rates(t: np.ndarray, step: float = 1e-4) -> np.ndarray:
    """ω in the phone frame, rad/s (central difference of the orientation)."""
    return (orientation(t - step / 2).inv() * orientation(t + step / 2)).as_rotvec() / step


def linear_acceleration(t: np.ndarray) -> np.ndarray:
    return _onset(t)[:, None] * np.column_stack(
        [1.5 * np.sin(2 * np.pi * 1.8 * t), 1.2 * np.sin(2 * np.pi * 1.8 * t + 1.3), 2.0 * np.sin(2 * np.pi * 3.6 * t)]
    )


def _write(path: Path, t: np.ndarray, *blocks: np.ndarray) -> None:
    table = np.column_stack([t, *blocks])
    lines = [" ".join([f"{row[0]:.9f}", *(f"{v:.8g}" for v in row[1:])]) for row in table]
    path.write_text("\n".join(lines) + "\n")


def _properties(path: Path, start: float) -> None:
    path.write_text(
        "[Device]\nManufacturer = LGE\nModel = Nexus 5\nOSVersion = 23\nID = 0000000000000000\n\n"
        f"[Time]\nStartTime = {start:.0f}\n"
    )


def _recording(
    folder: Path,
    t_gyro: np.ndarray,
    t_mag: np.ndarray,
    rates: np.ndarray,
    accel: np.ndarray,
    field: np.ndarray,
    rng: np.random.Generator,
    start: float = 1464872308.0,
) -> None:
    """Writes the phone files of one recording (trial or calibration): the true rates,
    specific force and field (phone frame) with the phone's errors and noise."""
    folder.mkdir(parents=True)
    gyro = rates + GYRO_BIAS + rng.normal(0, 0.002, rates.shape)
    _write(folder / "gyroscope.txt", t_gyro, gyro, np.tile(GYRO_BIAS + PHONE_BIAS_ERROR, (len(t_gyro), 1)))
    _write(folder / "accelerometer.txt", t_gyro + 0.0011, accel + rng.normal(0, 0.02, accel.shape))
    raw = field @ SOFT.T + HARD + rng.normal(0, 0.3, field.shape)
    _write(folder / "magnetometer.txt", t_mag, raw, np.tile(HARD + PHONE_HARD_IRON_ERROR, (len(t_mag), 1)))
    _properties(folder / "record.properties", start)


def write_calibrations(android: Path, day: str = "d1", seed: int = 7) -> None:
    """calib_gyr_Nexus5_<day> (12 s still) and calib_mag_Nexus5_<day> (a 60 s tumble)."""
    rng = np.random.default_rng(seed)
    t = 0.5 + np.arange(int(12.0 / GYRO_PERIOD)) * GYRO_PERIOD
    t_mag = 0.51 + np.arange(int(12.0 / MAG_PERIOD)) * MAG_PERIOD
    still = Rotation.from_euler("ZYX", [0.7, 0.02, -0.01])
    accel = np.tile(still.inv().apply([0.0, 0.0, GRAVITY]), (len(t), 1))
    field = np.tile(still.inv().apply(FIELD_NWU), (len(t_mag), 1))
    _recording(android / f"calib_gyr_Nexus5_{day}", t, t_mag, np.zeros((len(t), 3)), accel, field, rng, 1464854701.0)

    def tumble(times: np.ndarray) -> Rotation:
        return Rotation.from_euler("ZYX", np.column_stack([1.1 * times, 1.4 * np.sin(0.23 * times), 0.9 * times]))

    t = 0.5 + np.arange(int(60.0 / GYRO_PERIOD)) * GYRO_PERIOD
    t_mag = 0.52 + np.arange(int(60.0 / MAG_PERIOD)) * MAG_PERIOD
    q = tumble(t)
    rates = (tumble(t - 5e-5).inv() * tumble(t + 5e-5)).as_rotvec() / 1e-4
    accel = q.inv().apply(np.tile([0.0, 0.0, GRAVITY], (len(t), 1)))
    field = tumble(t_mag).inv().apply(np.tile(FIELD_NWU, (len(t_mag), 1)))
    _recording(android / f"calib_mag_Nexus5_{day}", t, t_mag, rates, accel, field, rng, 1464854406.0)


def write_trial(
    root: Path,
    name: str = "Synth_Nexus5_NoDist_AR",
    *,
    file_offset_error: float = 0.0,
    disturbance_ut: float = 0.0,
    day: str = "d1",
    catalogue: bool = True,
    seed: int = 3,
) -> Synthetic:
    """A trial folder, its motion capture, the day's calibration recordings and an
    AttitudeBenchmarks.m that lists it, under `root`.

    Args:
        file_offset_error: added to the true offset in timeAlignment.txt, s.
        disturbance_ut: a field of this strength added in NWU during 30 % of the trial
            (a Dist trial's perturbations), µT.
    """
    rng = np.random.default_rng(seed)
    android = root / "android"
    folder = android / name
    offset = -2.5
    phone_to_body = Rotation.from_rotvec(np.radians([1.2, -2.0, 0.7]))
    heading = 60.0
    room_to_nwu = Rotation.from_euler("z", -heading, degrees=True) * Rotation.from_rotvec(np.radians([0.3, -0.2, 0.0]))

    t = 0.4 + np.arange(int(44.0 / GYRO_PERIOD)) * GYRO_PERIOD
    t_mag = 0.37 + np.arange(int(44.0 / MAG_PERIOD)) * MAG_PERIOD
    q = orientation(t)
    accel = q.inv().apply(linear_acceleration(t) + [0.0, 0.0, GRAVITY])
    field = orientation(t_mag).inv().apply(np.tile(FIELD_NWU, (len(t_mag), 1)))
    if disturbance_ut:
        disturbed = np.sin(2 * np.pi * t_mag / 10.0) > 0.59  # about 30 % of the time, in bursts
        bump = disturbance_ut * np.array([0.3, 0.9, -0.3]) / np.linalg.norm([0.3, 0.9, -0.3])
        field[disturbed] += orientation(t_mag[disturbed]).inv().apply(bump)
    _recording(folder, t, t_mag, body_rates(t), accel, field, rng)
    # One repeated time stamp, as a phone's buffer sometimes writes.
    lines = (folder / "gyroscope.txt").read_text().splitlines(keepends=True)
    lines.insert(1000, lines[999])
    (folder / "gyroscope.txt").write_text("".join(lines))
    (folder / "timeAlignment.txt").write_text(f"  {offset + file_offset_error:.7e}\n")

    untracked = (20.0, 20.5)
    write_capture(root, name, orientation, offset, phone_to_body, room_to_nwu, untracked)
    if not (android / f"calib_gyr_Nexus5_{day}").exists():
        write_calibrations(android, day)
    excluded = (30.0, 31.0)
    if catalogue:
        write_catalogue_line(root, name, "Nexus5", f"N5{day}", excluded)
    return Synthetic(root, name, folder, offset, phone_to_body, room_to_nwu, heading, untracked, excluded)


def write_capture(
    root: Path,
    name: str,
    motion: Callable[[np.ndarray], Rotation],
    offset: float,
    phone_to_body: Rotation,
    room_to_nwu: Rotation,
    untracked: tuple[float, float],
    seconds: float = 40.0,
) -> None:
    """qualisys/<name>.mat as QTM exports it: the rigid body R_k = E⁻¹ Q(τ_k - offset) C⁻¹
    at τ_k = k / 60 s, NaN over `untracked` (s of motion-capture time)."""
    frames = int(seconds * FRAME_RATE)
    tau = np.arange(frames) / FRAME_RATE
    rigid = room_to_nwu.inv() * motion(tau - offset) * phone_to_body.inv()
    columns = rigid.as_matrix().transpose(0, 2, 1).reshape(frames, 9).T  # column-major per frame
    columns[:, (tau >= untracked[0]) & (tau <= untracked[1])] = np.nan
    capture = {
        "File": "synthetic.qtm",
        "FrameRate": FRAME_RATE,
        "Frames": float(frames),
        "RigidBodies": {"Bodies": 1.0, "Name": np.array([["Phone-Handler"]], dtype=object), "Rotations": columns[None]},
    }
    (root / "qualisys").mkdir(exist_ok=True)
    scipy.io.savemat(root / "qualisys" / f"{name}.mat", {name: capture})


def write_catalogue_line(root: Path, name: str, device: str, calibration: str, excluded: tuple[float, float]) -> None:
    """Appends the trial's loadTest line (and a commented one) to src/Benchmark/AttitudeBenchmarks.m."""
    code = root / "src" / "Benchmark"
    code.mkdir(parents=True, exist_ok=True)
    dist = "true" if "_Dist_" in name else "false"
    with (code / "AttitudeBenchmarks.m").open("a") as handle:
        handle.write(
            f"% a comment line: obj.loadTest('Ignored', 'x', '{device}', false, 'ar', [], '{calibration[:2]}d9');\n"
            f"            obj.datasets{{end + 1}} = obj.loadTest('{name}', 'synth', '{device}', {dist}, 'ar', "
            f"[{excluded[0]} {excluded[1]}], '{calibration}');\n"
        )
