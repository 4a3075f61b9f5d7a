"""The benchmark's motion capture: ``qualisys/<trial>.mat``, a MATLAB v5 export of
Qualisys Track Manager.

The file holds one variable named after the trial, a struct with ``FrameRate`` (Hz,
60), ``Frames`` and ``RigidBodies``; ``RigidBodies.Rotations`` is (bodies, 9, frames)
(or (9, frames) for one body), each column a rotation matrix in column-major order:
``reshape(3, 3, order="F")`` is the rigid body → room rotation. NaN where the body
was not tracked. Frame k is at k / FrameRate s of motion-capture time, as the
authors' loadQualisysDataset.m counts it. Like the authors, the first rigid body is
the phone's.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import scipy.io
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from ..logfile import LogError, LogWarning

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

#: A frame whose matrix is further than this from a rotation (max |RᵀR - I|, |det - 1|) is not used.
ORTHONORMAL_TOLERANCE = 1e-3


@dataclass(frozen=True, eq=False)
class MotionCapture:
    """The phone's rigid body, frame by frame."""

    path: Path
    rate_hz: float  #: frames per second
    rotations: Rotation  #: (F,) rigid body → room; identity on frames not tracked
    tracked: BoolArray  #: (F,) frames where the body was tracked
    body: str  #: the rigid body's name in QTM, e.g. "Nexus5-Handler"
    rejected: int  #: frames with a matrix that is not a rotation (treated as not tracked)

    @property
    def frames(self) -> int:
        return len(self.tracked)

    @property
    def times(self) -> FloatArray:
        """(F,) s of motion-capture time."""
        return np.arange(self.frames) / self.rate_hz

    def at(self, times: FloatArray, bad: BoolArray | None = None) -> tuple[Rotation, BoolArray]:
        """Rigid body → room at `times` (s of motion-capture time), by slerp between the
        two frames around each time.

        Args:
            bad: (F,) frames to treat as not tracked besides the untracked ones.

        Returns:
            The rotations (identity where invalid) and a mask of the valid ones: a time
            is valid when both neighbouring frames are tracked (the rule of the authors'
            interpNoValues) and it lies within the capture.
        """
        times = np.asarray(times, dtype=float)
        good = self.tracked if bad is None else self.tracked & ~bad
        position = times * self.rate_hz
        index = np.floor(position).astype(np.int64)
        inside = (index >= 0) & (index < self.frames - 1)
        index = np.clip(index, 0, self.frames - 2)
        fraction = np.where(inside, position - index, 0.0)
        valid = inside & good[index] & good[index + 1]
        first = self.rotations[index]
        step = (first.inv() * self.rotations[index + 1]).as_rotvec()
        out = first * Rotation.from_rotvec(step * fraction[:, None])
        return out, valid

    def body_rates(self, bad: BoolArray | None = None) -> tuple[FloatArray, FloatArray, BoolArray]:
        """The rigid body's angular rate over each frame interval, in its own frame.

        Returns:
            (F-1,) interval start times (s), (F-1, 3) rates rad/s (the rotation vector
            from frame k to k+1 times the frame rate), and a mask of intervals whose two
            frames are tracked.
        """
        good = self.tracked if bad is None else self.tracked & ~bad
        rates = (self.rotations[:-1].inv() * self.rotations[1:]).as_rotvec() * self.rate_hz
        return self.times[:-1], rates, good[:-1] & good[1:]


def _record(value: Any, path: Path, what: str) -> Any:
    """A MATLAB struct (a 1×1 structured array) as its one record."""
    array = np.asarray(value)
    if array.dtype.names is None or array.size != 1:
        raise LogError(f"{path}: {what} is not a MATLAB struct: not a QTM export of the benchmark")
    return array.reshape(-1)[0]


def _field(record: Any, name: str, path: Path, what: str) -> Any:
    names = record.dtype.names or ()
    if name not in names:
        raise LogError(f"{path}: {what} has no {name} (it has {', '.join(names)}): not a QTM export of the benchmark")
    return record[name]


def read_motion_capture(path: Path) -> MotionCapture:
    """Reads the phone's rigid body from a QTM .mat export.

    Raises:
        LogError: a missing or unreadable file, no RigidBodies or Rotations, a wrong
            shape, an invalid frame rate, or no tracked frame.
    """
    if not path.is_file():
        raise LogError(
            f"{path}: no such file (expected the trial's motion capture, qualisys/<trial>.mat; give it with --qualisys)"
        )
    try:
        contents = scipy.io.loadmat(path)
    except NotImplementedError as error:
        raise LogError(f"{path}: a MATLAB v7.3 file; the benchmark's exports are MATLAB v5 ({error})") from error
    except (scipy.io.matlab.MatReadError, ValueError, OSError, TypeError, IndexError, EOFError) as error:
        raise LogError(f"{path}: not a readable MATLAB v5 file ({error})") from error
    variables = [key for key in contents if not key.startswith("__")]
    if not variables:
        raise LogError(f"{path}: no variable in the file (expected the QTM export struct)")
    export = _record(contents[variables[0]], path, f"variable {variables[0]}")
    bodies = _record(_field(export, "RigidBodies", path, f"variable {variables[0]}"), path, "RigidBodies")
    rate = float(np.asarray(_field(export, "FrameRate", path, f"variable {variables[0]}"), dtype=float).ravel()[0])
    if not (np.isfinite(rate) and rate > 0):
        raise LogError(f"{path}: FrameRate {rate} is not a positive rate (Hz)")
    raw = np.asarray(_field(bodies, "Rotations", path, "RigidBodies"), dtype=float)
    if raw.ndim == 2:
        raw = raw[None]
    if raw.ndim != 3 or raw.shape[1] != 9 or raw.shape[2] < 2:
        raise LogError(
            f"{path}: RigidBodies.Rotations has shape {raw.shape}; expected (bodies, 9, frames), a column-major "
            "3×3 rotation matrix per frame"
        )
    body = "rigid body 1"
    if "Name" in (bodies.dtype.names or ()):
        names = np.asarray(bodies["Name"], dtype=object).ravel()
        if names.size:
            body = str(np.asarray(names[0]).ravel()[0])
    if raw.shape[0] > 1:
        warnings.warn(
            f"{path}: {raw.shape[0]} rigid bodies; the first ({body}) is taken as the phone's, as the authors do",
            LogWarning,
            stacklevel=2,
        )
    columns = raw[0]
    frames = columns.shape[1]
    matrices = columns.T.reshape(frames, 3, 3).transpose(0, 2, 1)  # column-major: M[:, j] = column j
    tracked = np.all(np.isfinite(columns), axis=0)
    safe = np.where(tracked[:, None, None], matrices, np.eye(3))
    departure = np.abs(np.einsum("kji,kjl->kil", safe, safe) - np.eye(3)).max(axis=(1, 2))
    orthonormal = (departure < ORTHONORMAL_TOLERANCE) & (np.abs(np.linalg.det(safe) - 1.0) < ORTHONORMAL_TOLERANCE)
    rejected = int(np.count_nonzero(tracked & ~orthonormal))
    if rejected:
        warnings.warn(
            f"{path}: {rejected} frames whose matrix is not a rotation (|RᵀR - I| or |det R - 1| over "
            f"{ORTHONORMAL_TOLERANCE:g}) are treated as not tracked",
            LogWarning,
            stacklevel=2,
        )
    tracked &= orthonormal
    if not tracked.any():
        raise LogError(f"{path}: the rigid body {body} is not tracked in any of the {frames} frames")
    rotations = Rotation.from_matrix(np.where(tracked[:, None, None], matrices, np.eye(3)))
    return MotionCapture(path, rate, rotations, tracked, body, rejected)
