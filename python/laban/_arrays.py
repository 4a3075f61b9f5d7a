"""Turning user input into the contiguous float32/uint8 arrays the C core takes.

Every check raises with a message that names the argument, what was expected
(shape, unit) and what was given, so a wrong call is fixed without reading code.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray


def rows3(name: str, values: ArrayLike, unit: str) -> tuple[NDArray[np.float32], bool]:
    """`values` as a C-contiguous float32 (N, 3) array, and whether one (3,) row was given."""
    array = np.asarray(values)
    if not np.issubdtype(array.dtype, np.number) or np.issubdtype(array.dtype, np.complexfloating):
        raise TypeError(f"{name} must be real numbers ({unit}), got dtype {array.dtype}")
    single = array.shape == (3,)
    if single:
        array = array.reshape(1, 3)
    if array.ndim != 2 or array.shape[1] != 3:
        raise ValueError(
            f"{name} must have shape (N, 3): one row per sample, columns x, y, z in {unit}; got shape {array.shape}"
        )
    return np.ascontiguousarray(array, dtype=np.float32), single


def vector(name: str, values: ArrayLike, unit: str) -> NDArray[np.float32]:
    """`values` as a C-contiguous float32 1-D array."""
    array = np.asarray(values)
    if not np.issubdtype(array.dtype, np.number) or np.issubdtype(array.dtype, np.complexfloating):
        raise TypeError(f"{name} must be real numbers ({unit}), got dtype {array.dtype}")
    if array.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional (one value per sample, {unit}); got shape {array.shape}")
    return np.ascontiguousarray(array, dtype=np.float32)


def byte_rows(name: str, values: ArrayLike, width: int, layout: str) -> tuple[NDArray[np.uint8], bool]:
    """`values` as a C-contiguous uint8 (N, width) array, and whether one row was given.

    Accepts bytes, bytearray, or integer arrays whose values are 0..255.
    """
    if isinstance(values, (bytes, bytearray, memoryview)):
        array = np.frombuffer(bytes(values), dtype=np.uint8)
    else:
        array = np.asarray(values)
        if not np.issubdtype(array.dtype, np.integer):
            raise TypeError(f"{name} must be register bytes (integers 0..255), got dtype {array.dtype}")
        if array.size and (array.min() < 0 or array.max() > 255):
            raise ValueError(f"{name} must hold bytes 0..255; found values from {array.min()} to {array.max()}")
    single = array.shape == (width,)
    if single:
        array = array.reshape(1, width)
    if array.ndim != 2 or array.shape[1] != width:
        raise ValueError(f"{name} must have shape (N, {width}) ({layout}); got shape {array.shape}")
    return np.ascontiguousarray(array, dtype=np.uint8), single


def finite_scalar(name: str, value: float, unit: str, *, minimum: float | None = None) -> float:
    """A Python float finite in float32 (the C core's type: |x| <= 3.4e38), optionally at
    least `minimum`."""
    number = float(value)
    if not np.isfinite(number) or abs(number) > float(np.finfo(np.float32).max):
        raise ValueError(
            f"{name} must be a finite number within ±3.4e38 (the C core's float32) ({unit}), got {value!r}"
        )
    if minimum is not None and number < minimum:
        raise ValueError(f"{name} must be at least {minimum} ({unit}), got {value!r}")
    return number


def first_bad_index(mask: NDArray[np.bool_]) -> int:
    """Index of the first True in `mask` (callers check that one exists)."""
    return int(np.flatnonzero(mask)[0])
