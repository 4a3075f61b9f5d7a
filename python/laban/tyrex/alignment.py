"""The constant rotations between the phone, its rigid body, the room and the Earth,
estimated once per trial from the data, and the check of the time alignment.

The truth a Laban log gets is body (the phone's axes) → North-West-Up:

    q(t) = E · R(t + offset) · C

- R: the rigid body → room rotation of the motion capture, at motion-capture time;
- offset: timeAlignment.txt, s added to phone time to get motion-capture time;
- C, phone → rigid body: the phone sits a few degrees off the rigid body's axes.
  Fitted to the gyroscope: the body rates of the motion capture over each frame
  interval, ω_rb = log(R_k⁻¹ R_k+1) · rate, against the mean gyroscope rate over the
  same interval, ω_rb ≈ C ω_phone, a Wahba / Kabsch problem over the moving intervals
  (scipy's align_vectors);
- E, room → NWU: the tilt of the room's vertical from gravity (the accelerometer,
  turned into the room by R·C, averaged over the trial: the person's accelerations
  average out over two minutes, gravity does not), then the room's heading offset
  to magnetic north from the magnetometer turned into the levelled room: the
  direction of its horizontal part, a robust circular mean over the samples whose
  magnitude and dip match the undisturbed field (the perturbations of the Dist
  trials change both, and would bias a plain mean). Magnetic north: no declination.

The time check: the lag that maximises the correlation of the rate magnitudes
|ω_rb| and |ω_phone| (which do not depend on C), against timeAlignment.txt.

Each rotation comes with its scatter: the RMS angle between the estimates from each
10 s window of the trial and the trial's own.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from .mocap import MotionCapture

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

#: Length of the windows whose estimates give each rotation's scatter, s.
WINDOW_S = 10.0
#: Frame intervals used for the phone → rigid body fit turn faster than this, rad/s.
MOVING_RATE = 0.5
#: The time check searches this far either side of the file's offset, s.
LAG_SEARCH_S = 1.0
#: A step between phone samples longer than this many median periods is a gap: no rate over it.
GAP_PERIODS = 3.0
#: Magnetometer samples trusted for the heading: magnitude within this fraction of the
#: undisturbed field, and dip within DIP_TOLERANCE_DEG of its dip.
FIELD_TOLERANCE = 0.05
DIP_TOLERANCE_DEG = 4.0
#: Samples further than this many robust standard deviations from the heading are left out.
HEADING_SIGMAS = 3.0


def _angle_deg(rotations: Rotation) -> FloatArray:
    return np.asarray(np.degrees(rotations.magnitude()), dtype=float)


def _rms(values: FloatArray) -> float:
    return float(np.sqrt(np.mean(np.square(values)))) if len(values) else float("nan")


def _windows(times: FloatArray, minimum: int) -> list[NDArray[np.int64]]:
    """Indices of `times` by WINDOW_S window, windows with at least `minimum` of them."""
    if not len(times):
        return []
    label = np.floor((times - times[0]) / WINDOW_S).astype(np.int64)
    groups = np.split(np.arange(len(times)), np.flatnonzero(np.diff(label)) + 1)
    return [group for group in groups if len(group) >= minimum]


# --- the gyroscope over the motion capture's frame intervals ---------------------------------------


@dataclass(frozen=True, eq=False)
class GyroscopeIntegral:
    """The gyroscope's running integral, to average it over any interval."""

    t: FloatArray  #: (N,) s, phone clock
    integral: FloatArray  #: (N, 3) rad, trapezoidal
    gaps: NDArray[np.int64]  #: (N,) running count of steps longer than GAP_PERIODS periods

    @classmethod
    def of(cls, t: FloatArray, gyroscope: FloatArray) -> GyroscopeIntegral:
        steps = np.diff(t)
        increments = 0.5 * (gyroscope[1:] + gyroscope[:-1]) * steps[:, None]
        integral = np.vstack([np.zeros((1, 3)), np.cumsum(increments, axis=0)])
        long = np.concatenate([[0], (steps > GAP_PERIODS * np.median(steps)).astype(np.int64)])
        return cls(t, integral, np.cumsum(long))

    def mean_rates(self, start: FloatArray, end: FloatArray) -> tuple[FloatArray, BoolArray]:
        """Mean rate over each [start, end] (phone time, s) and whether it is measured
        there (inside the recording, no gap)."""
        t = self.t
        values = np.column_stack(
            [np.interp(end, t, self.integral[:, k]) - np.interp(start, t, self.integral[:, k]) for k in range(3)]
        )
        rates = values / (end - start)[:, None]
        first = np.clip(np.searchsorted(t, start, side="right"), 1, len(t) - 1)
        last = np.clip(np.searchsorted(t, end, side="left"), 1, len(t) - 1)
        valid = (start >= t[0]) & (end <= t[-1]) & (self.gaps[last] - self.gaps[first - 1] == 0)
        return rates, valid


def _frame_rates(
    capture: MotionCapture, gyro: GyroscopeIntegral, offset: float, bad: BoolArray | None
) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray]:
    """Interval start (motion-capture time), truth body rates, gyroscope rates, valid mask."""
    starts, truth, both = capture.body_rates(bad)
    phone, measured = gyro.mean_rates(starts - offset, starts + 1.0 / capture.rate_hz - offset)
    return starts, truth, phone, both & measured


# --- time check --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class TimeCheck:
    """The time alignment of timeAlignment.txt against the gyroscope's."""

    file_offset_s: float  #: timeAlignment.txt
    best_offset_s: float  #: the offset at which the rate magnitudes correlate best
    correlation_best: float  #: Pearson r of |ω_rb| and |ω_phone| there
    correlation_file: float  #: the same at the file's offset
    intervals: int  #: frame intervals compared

    @property
    def disagreement_ms(self) -> float:
        """best - file, ms: negative when the gyroscope's alignment is earlier."""
        return 1000.0 * (self.best_offset_s - self.file_offset_s)

    @property
    def at_search_edge(self) -> bool:
        return abs(self.best_offset_s - self.file_offset_s) > LAG_SEARCH_S - 0.01

    def text(self) -> str:
        return (
            f"rates correlate best at {self.best_offset_s:+.4f} s (r {self.correlation_best:.3f}; at "
            f"timeAlignment.txt's {self.file_offset_s:+.3f} s r {self.correlation_file:.3f}): "
            f"{self.disagreement_ms:+.0f} ms over {self.intervals} frame intervals"
        )


def _correlation(truth: FloatArray, phone: FloatArray) -> float:
    if len(truth) < 10 or np.std(truth) == 0 or np.std(phone) == 0:
        return float("nan")
    return float(np.corrcoef(truth, phone)[0, 1])


def check_time(
    capture: MotionCapture, gyro: GyroscopeIntegral, file_offset: float, bad: BoolArray | None = None
) -> TimeCheck:
    """Searches the offset (s, phone → motion-capture time) within LAG_SEARCH_S of the
    file's at which |ω_rb| and |ω_phone| correlate best: 5 ms steps, then 0.25 ms."""
    starts, truth, both = capture.body_rates(bad)
    magnitude = np.linalg.norm(truth, axis=1)
    period = 1.0 / capture.rate_hz

    def correlation(offset: float) -> tuple[float, int]:
        phone, measured = gyro.mean_rates(starts - offset, starts + period - offset)
        use = both & measured
        return _correlation(magnitude[use], np.linalg.norm(phone[use], axis=1)), int(use.sum())

    def best(offsets: FloatArray) -> float:
        scores = np.array([correlation(float(o))[0] for o in offsets])
        scores = np.where(np.isfinite(scores), scores, -np.inf)
        return float(offsets[int(np.argmax(scores))])

    coarse = best(file_offset + np.arange(-LAG_SEARCH_S, LAG_SEARCH_S + 1e-9, 0.005))
    fine = best(coarse + np.arange(-0.005, 0.005 + 1e-9, 0.00025))
    at_best, count = correlation(fine)
    return TimeCheck(file_offset, fine, at_best, correlation(file_offset)[0], count)


# --- phone → rigid body ------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class RotationFit:
    """A constant rotation estimated from a trial."""

    rotation: Rotation
    scatter_deg: float  #: RMS angle of the 10 s windows' estimates from this one
    windows: int  #: windows that gave an estimate
    samples: int  #: samples (or frame intervals) used
    residual: float  #: what is left: rad/s RMS for the rate fit, m/s² |mean| shortfall for gravity
    uncertainty_deg: float = float("nan")  #: predicted 1σ error (white residuals), degrees

    @property
    def angle_deg(self) -> float:
        return float(np.degrees(self.rotation.magnitude()))

    @property
    def rotvec_deg(self) -> FloatArray:
        return np.asarray(self.rotation.as_rotvec(degrees=True), dtype=float)

    def rotvec_text(self) -> str:
        return "[" + ", ".join(f"{v:.3f}" for v in self.rotvec_deg) + "]"


def _wahba(a: FloatArray, b: FloatArray) -> tuple[Rotation, float]:
    """The rotation R with a ≈ R b (Kabsch), and its predicted 1σ error about the worst
    determined axis, degrees: σ² (Σ |c|² I - c cᵀ)⁻¹ with c = R b and σ² the residual
    variance per component (white residuals; the windows' scatter is the honest figure)."""
    rotation, _ = Rotation.align_vectors(a, b)
    turned = rotation.apply(b)
    information = np.sum(np.square(turned)) * np.eye(3) - turned.T @ turned
    variance = float(np.mean(np.square(a - turned)))
    smallest = float(np.linalg.eigvalsh(information)[0])
    uncertainty = float(np.degrees(np.sqrt(variance / smallest))) if smallest > 0 else float("inf")
    return rotation, uncertainty


#: The phone → body fit is refused, and a window's left out, when its predicted 1σ error is larger, degrees.
MAXIMUM_UNCERTAINTY_DEG = 1.0


def phone_to_body(
    capture: MotionCapture, gyro: GyroscopeIntegral, offset: float, bad: BoolArray | None = None
) -> RotationFit:
    """C, phone → rigid body, from the body rates over the frame intervals turning
    faster than MOVING_RATE (offset: phone → motion-capture time, s).

    Raises:
        ValueError: fewer than 100 moving intervals, or motion about one axis only.
    """
    starts, truth, phone, valid = _frame_rates(capture, gyro, offset, bad)
    moving = valid & (np.linalg.norm(truth, axis=1) > MOVING_RATE)
    if moving.sum() < 100:
        raise ValueError(
            f"only {int(moving.sum())} motion-capture frame intervals turn faster than {MOVING_RATE} rad/s with the "
            "gyroscope measured: too little motion to fit the phone's axes to the rigid body's"
        )
    a, b = truth[moving], phone[moving]
    rotation, uncertainty = _wahba(a, b)
    if uncertainty > MAXIMUM_UNCERTAINTY_DEG:
        raise ValueError(
            f"the trial turns about too few axes: the phone's axes are fitted to the rigid body's only to "
            f"{uncertainty:.2f}° (at most {MAXIMUM_UNCERTAINTY_DEG:g}°)"
        )
    estimates = []
    for window in _windows(starts[moving], 50):
        local, local_uncertainty = _wahba(a[window], b[window])
        if local_uncertainty <= MAXIMUM_UNCERTAINTY_DEG:
            estimates.append(local)
    scatter = _rms(_angle_deg(Rotation.concatenate(estimates) * rotation.inv())) if estimates else float("nan")
    residual = _rms(np.linalg.norm(a - rotation.apply(b), axis=1))
    return RotationFit(rotation, scatter, len(estimates), int(moving.sum()), residual, uncertainty)


def rate_fit_residual(
    capture: MotionCapture, gyro: GyroscopeIntegral, offset: float, bad: BoolArray | None = None
) -> tuple[float, int]:
    """How much of the rigid body's rates no rotation of the gyroscope's explains: the
    RMS residual of the best (Kabsch) rotation over the intervals turning faster than
    MOVING_RATE, as a fraction of the rates' RMS, and the intervals used (NaN, 0 with
    fewer than 100). About 0.1-0.3 for a phone whose gyroscope shares the rigid body's
    axes up to a rotation; about 1 for a mirrored or sign-flipped one, which no
    rotation turns onto them."""
    _, truth, phone, valid = _frame_rates(capture, gyro, offset, bad)
    moving = valid & (np.linalg.norm(truth, axis=1) > MOVING_RATE)
    if moving.sum() < 100:
        return float("nan"), int(moving.sum())
    a, b = truth[moving], phone[moving]
    rotation, _ = Rotation.align_vectors(a, b)
    residual = _rms(np.linalg.norm(a - rotation.apply(b), axis=1))
    return residual / _rms(np.linalg.norm(a, axis=1)), int(moving.sum())


# --- room → Earth --------------------------------------------------------------------------------


def _level(up: FloatArray) -> Rotation:
    """The smallest rotation that turns direction `up` onto +z."""
    unit = up / np.linalg.norm(up)
    axis = np.cross(unit, [0.0, 0.0, 1.0])
    sine = float(np.linalg.norm(axis))
    angle = float(np.arctan2(sine, unit[2]))
    return Rotation.from_rotvec(axis / sine * angle) if sine > 1e-12 else Rotation.identity()


def room_vertical(specific_force_room: FloatArray, times: FloatArray, gravity: float) -> RotationFit:
    """T, room → levelled room: the mean specific force in the room frame is gravity,
    up; T turns it onto +z. `residual`: gravity minus the mean's magnitude, m/s²
    (the part the accelerations did not average out, plus the accelerometer's scale)."""
    if len(specific_force_room) < 100:
        raise ValueError(f"only {len(specific_force_room)} samples with truth: too few to find the room's vertical")
    mean = specific_force_room.mean(axis=0)
    rotation = _level(mean)
    estimates = [_level(specific_force_room[w].mean(axis=0)) for w in _windows(times, 100)]
    scatter = _rms(_angle_deg(Rotation.concatenate(estimates) * rotation.inv())) if estimates else float("nan")
    return RotationFit(
        rotation, scatter, len(estimates), len(specific_force_room), gravity - float(np.linalg.norm(mean))
    )


@dataclass(frozen=True, eq=False)
class HeadingFit:
    """The levelled room's heading offset to magnetic north."""

    rotation: Rotation  #: levelled room → NWU, about +z
    room_x_heading_deg: float  #: the room's x axis as a compass heading (clockwise from magnetic north)
    scatter_deg: float  #: RMS deviation of the 10 s windows' estimates, degrees
    spread_deg: float  #: robust standard deviation of the trusted samples' directions, degrees
    trusted: int  #: samples used
    candidates: int  #: samples with truth
    plain_room_x_heading_deg: float  #: what a plain circular mean over every sample gives
    reference_ut: float  #: the undisturbed field's magnitude the samples were held against
    reference_dip_deg: float  #: and its dip
    rule: str  #: which samples were trusted, in words

    @property
    def trusted_percent(self) -> float:
        return 100.0 * self.trusted / max(self.candidates, 1)

    @property
    def plain_bias_deg(self) -> float:
        """How far a plain mean would have put the room's heading, degrees."""
        return float((self.plain_room_x_heading_deg - self.room_x_heading_deg + 180.0) % 360.0 - 180.0)


def _circular_mean(angles: FloatArray) -> float:
    return float(np.angle(np.mean(np.exp(1j * angles))))


def _wrap(angles: FloatArray) -> FloatArray:
    return np.asarray((angles + np.pi) % (2.0 * np.pi) - np.pi, dtype=float)


def _robust_direction(angles: FloatArray) -> tuple[float, float, NDArray[np.bool_]]:
    """Circular mean after leaving out samples beyond HEADING_SIGMAS robust standard
    deviations (median absolute deviation), iterated; (mean, robust σ, kept) in radians."""
    estimate = _circular_mean(angles)
    kept = np.ones(len(angles), dtype=bool)
    sigma = 0.0
    for _ in range(5):
        residual = _wrap(angles - estimate)
        sigma = max(1.4826 * float(np.median(np.abs(residual[kept]))), np.radians(0.5))
        kept = np.abs(residual) <= HEADING_SIGMAS * sigma
        estimate = _circular_mean(angles[kept])
    return estimate, sigma, kept


def room_heading(
    field_levelled: FloatArray,
    times: FloatArray,
    reference_ut: float,
    reference_dip_deg: float,
    *,
    field_tolerance: float = FIELD_TOLERANCE,
    dip_tolerance_deg: float = DIP_TOLERANCE_DEG,
) -> HeadingFit:
    """The heading offset from the magnetometer samples turned into the levelled room.

    Trusted samples: magnitude within `field_tolerance` (a fraction) of `reference_ut`
    and dip within `dip_tolerance_deg` of `reference_dip_deg` (the undisturbed field);
    then a robust circular mean of their horizontal directions.

    Raises:
        ValueError: fewer than 50 trusted samples.
    """
    norm = np.linalg.norm(field_levelled, axis=1)
    dip = np.degrees(np.arcsin(np.clip(-field_levelled[:, 2] / norm, -1.0, 1.0)))
    direction = np.arctan2(field_levelled[:, 1], field_levelled[:, 0])  # magnetic north, from room x (to +y)
    trusted = (np.abs(norm - reference_ut) <= field_tolerance * reference_ut) & (
        np.abs(dip - reference_dip_deg) <= dip_tolerance_deg
    )
    if trusted.sum() < 50:
        raise ValueError(
            f"only {int(trusted.sum())} of {len(norm)} magnetometer samples match the undisturbed field "
            f"({reference_ut:.1f} µT ± {100 * field_tolerance:.0f} %, dip {reference_dip_deg:.1f}° ± "
            f"{dip_tolerance_deg:g}°): the room's heading cannot be found"
        )
    north, sigma, kept = _robust_direction(direction[trusted])
    rotation = Rotation.from_rotvec([0.0, 0.0, -north])  # turns magnetic north onto +x
    estimates = []
    trusted_times = times[trusted][kept]
    trusted_directions = direction[trusted][kept]
    for window in _windows(trusted_times, 20):
        estimates.append(_circular_mean(trusted_directions[window]))
    scatter = _rms(np.degrees(_wrap(np.array(estimates) - north))) if estimates else float("nan")
    plain = _circular_mean(direction)

    def room_x(north_angle: float) -> float:
        # Magnetic north lies `north_angle` from room x toward +y (counter-clockwise about up), so
        # room x lies that far clockwise from north: its compass heading.
        return float(np.degrees(north_angle) % 360.0)

    return HeadingFit(
        rotation=rotation,
        room_x_heading_deg=room_x(north),
        scatter_deg=scatter,
        spread_deg=float(np.degrees(sigma)),
        trusted=int(kept.sum()),
        candidates=len(norm),
        plain_room_x_heading_deg=room_x(plain),
        reference_ut=reference_ut,
        reference_dip_deg=reference_dip_deg,
        rule=(
            f"magnitude within {100 * field_tolerance:g} % of {reference_ut:.2f} µT and dip within "
            f"{dip_tolerance_deg:g}° of {reference_dip_deg:.1f}°, then within {HEADING_SIGMAS:g} robust σ"
            if np.isfinite(field_tolerance)
            else f"every sample, then within {HEADING_SIGMAS:g} robust σ"
        ),
    )
