"""The messages of the view's WebSocket, one JSON object each, `type` first.

Server → page (units in the key names; frames as MISSION.md: body frame B, Earth
North-West-Up, quaternions body → NWU, w first; heading clockwise from north):

- ``hello``: what is shown (``source`` "board", "sim" or "log", ``name``), the board's
  ``firmware``, ``calibrated`` (stored calibration in use), ``expected``
  (``field_ut``, ``dip_deg``, ``declination_deg`` at the place, None when unknown),
  ``bins`` (the centres of the equal-area coverage bins, unit vectors, body frame).
- ``attitude``: ``sample``, ``t_s``, ``roll_deg``, ``pitch_deg``, ``heading_deg``
  (None without a magnetometer), ``flags`` (the ATT line's), ``q`` (the quaternion of
  those angles, by the C core), ``truth`` (the twin's or the log's roll, pitch,
  heading for that sample, or None).
- ``raw``: ``sample``, ``t_s``, ``acc_ms2``, ``gyr_dps``, ``mag_ut`` (None on samples
  without a magnetometer reading), as decoded by the C core.
- ``field``: the magnetic-disturbance check (disturbance.FieldCheck).
- ``calibration``: the sphere of magnetometer directions (sphere.SphereSession).
- ``upload``: ``state`` ("sending", "done", "failed"), ``progress`` 0..1, ``text``.
- ``board``: a line from the board for people: ``level`` (info, warn, err, stat),
  ``text``.
- ``end``: the source has ended (``text`` says why).

Page → server: ``{"type": "calibrate", "action": "start" | "stop" | "reset"}`` and
``{"type": "upload"}``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..geometry import quaternion_from_euler

Message = dict[str, Any]

MESSAGE_TYPES = ("hello", "attitude", "raw", "field", "calibration", "upload", "board", "end")
#: What the page may ask.
REQUEST_TYPES = ("calibrate", "upload")
CALIBRATE_ACTIONS = ("start", "stop", "reset")


def _number(value: float | None, digits: int = 3) -> float | None:
    """A finite float rounded for the wire, or None (JSON has no NaN)."""
    if value is None or not math.isfinite(value):
        return None
    return round(float(value), digits)


def _vector(values: ArrayLike | None, digits: int = 3) -> list[float | None] | None:
    if values is None:
        return None
    array = np.asarray(values, dtype=float)
    if not np.all(np.isfinite(array)):
        return None
    return [_number(float(v), digits) for v in array]


def angles(roll_deg: float, pitch_deg: float, heading_deg: float | None) -> dict[str, float | None]:
    """Degrees, two decimals (the ATT line's)."""
    return {
        "roll_deg": _number(roll_deg, 2),
        "pitch_deg": _number(pitch_deg, 2),
        "heading_deg": _number(heading_deg, 2),
    }


def attitude(
    sample: int,
    t_s: float,
    roll_deg: float,
    pitch_deg: float,
    heading_deg: float | None,
    flags: int,
    truth: ArrayLike | None = None,
) -> Message:
    """An estimate for the page: its angles, the quaternion the 3-D model takes (the C
    core's, from the angles; heading 0 when there is none) and the truth's angles
    ((3,) roll, pitch, heading in degrees, or None)."""
    q = quaternion_from_euler(roll_deg, pitch_deg, heading_deg if heading_deg is not None else 0.0)
    true = None
    if truth is not None:
        values = np.asarray(truth, dtype=float)
        if np.all(np.isfinite(values)):
            true = angles(float(values[0]), float(values[1]), float(values[2]))
    return {
        "type": "attitude",
        "sample": int(sample),
        "t_s": _number(t_s, 3),
        **angles(roll_deg, pitch_deg, heading_deg),
        "flags": int(flags),
        "q": _vector(q, 6),
        "truth": true,
    }


def raw(sample: int, t_s: float, acc_ms2: ArrayLike, gyr_rads: ArrayLike, mag_ut: ArrayLike | None) -> Message:
    """A sample's sensors: accelerometer m/s², gyroscope rad/s (sent in °/s), field µT (body frame)."""
    return {
        "type": "raw",
        "sample": int(sample),
        "t_s": _number(t_s, 3),
        "acc_ms2": _vector(acc_ms2),
        "gyr_dps": _vector(np.degrees(np.asarray(gyr_rads, dtype=float)), 2),
        "mag_ut": _vector(mag_ut, 2),
    }


def board(level: str, text: str) -> Message:
    return {"type": "board", "level": level, "text": text}


def end(text: str) -> Message:
    return {"type": "end", "text": text}


def upload(state: str, progress: float, text: str) -> Message:
    return {"type": "upload", "state": state, "progress": _number(progress, 3), "text": text}


def parse_request(message: object) -> Message:
    """A page's request, checked; ValueError naming what is wrong."""
    if not isinstance(message, dict):
        raise ValueError(f"a request is a JSON object, not {type(message).__name__}")
    kind = message.get("type")
    if kind not in REQUEST_TYPES:
        raise ValueError(f"unknown request type {kind!r}: one of {', '.join(REQUEST_TYPES)}")
    if kind == "calibrate" and message.get("action") not in CALIBRATE_ACTIONS:
        raise ValueError(f"calibrate needs an action: one of {', '.join(CALIBRATE_ACTIONS)}")
    return message
