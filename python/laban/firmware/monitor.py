"""Watching a board live (`laban monitor`): its angles, rates, sample rate, the lines
lost or damaged on the way, its STAT counters, calibration and capabilities.

    with open_port("/dev/ttyACM0") as port:
        monitor = Monitor(port)
        monitor.start()                      # waits for the banner, raw mode (as record does)
        while True:
            state = monitor.poll()           # the lines that came, folded into the state
            print(state.summary())

The board is put in raw mode (recorder.start_raw_mode), so that each sample's RAW line
gives the rates (decoded by the C core as the board decodes them) and its ATT lines the
board's own roll, pitch and heading. The sample rate is counted on the board's clock:
the sample index's advance over the last ten STAT lines, which the board sends once a
second, each up to 250 ms late (docs/protocol.md): over ten seconds that lateness is
at most 2.5 % of the rate, over one it was 25 %. From the
simulated board the twin's true angles for the last ATT sample come too.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import serial

from ..geometry import euler_from_quaternion
from .connect import BoardError
from .protocol import Attitude, Line, ProtocolError, RawSample
from .record import Capability, raw_to_log
from .recorder import DEFAULT_OUT, DEFAULT_RATE, Port, start_raw_mode

__all__ = ["Monitor", "MonitorState"]

#: Most recent WARN and ERR lines kept for the display.
MESSAGES_KEPT = 5


#: STAT lines (board seconds) the sample rate is measured over.
STAT_SPAN = 10


@dataclass
class MonitorState:
    """What the monitor shows. Angles in degrees (heading clockwise from north in
    [0, 360)), rates in °/s in the body frame."""

    port: str
    firmware: str = ""
    reset_cause: str = ""
    capability: Capability | None = None
    calibration: str = ""  #: CAP's `cal`: "eeprom" or "defaults"
    calibration_crc: str = ""  #: the fingerprint on the board's CAL line
    sample: int | None = None  #: the last RAW sample index
    attitude_sample: int | None = None  #: the sample of the last ATT line
    roll: float | None = None
    pitch: float | None = None
    heading: float | None = None
    flags: int | None = None  #: ATT flags: 1 magnetometer used, 2 at rest, 4 gyro bias still learnt
    rates_dps: tuple[float, float, float] | None = None
    field_ut: tuple[float, float, float] | None = None  #: the last magnetometer reading, µT, body frame
    truth: tuple[float, float, float] | None = None  #: sim: the twin's roll, pitch, heading at attitude_sample
    truth_declination_deg: float = 0.0  #: sim: the declination at the twin's place (its heading is true north)
    samples: int = 0  #: RAW lines taken
    attitudes: int = 0  #: ATT lines taken
    sample_rate_hz: float | None = None  #: samples a board second, over the last STAT_SPAN STAT lines
    lines_per_s: float | None = None  #: lines taken per wall-clock second, over the last STAT interval
    dropped: int = 0  #: lines missing from the sequence numbers
    corrupt: int = 0  #: lines with a bad checksum or cut short
    skipped: int = 0  #: jumps in the RAW sample index
    resets: int = 0  #: banners after the first
    reconnects: int = 0  #: times the port went away and came back
    stat: dict[str, str] = field(default_factory=dict)  #: the last STAT line's counters
    stats: int = 0  #: STAT lines taken
    messages: list[str] = field(default_factory=list)  #: the last WARN and ERR lines

    first_sample: int | None = None  #: the first RAW sample index since raw mode started

    @property
    def seconds(self) -> float:
        """Board seconds since the first sample (sample index / rate)."""
        if self.capability is None or self.sample is None or self.first_sample is None:
            return 0.0
        return (self.sample - self.first_sample) / self.capability.rate_hz

    def summary(self) -> list[str]:
        """The state as lines of text (the non-TTY display, --once)."""

        def angle(value: float | None) -> str:
            return "-" if value is None else f"{value:7.2f}"

        cap = self.capability
        lines = [
            f"board     Laban firmware {self.firmware} on {self.port} (reset: {self.reset_cause})",
        ]
        if cap is not None:
            keys = cap.keys
            lines.append(
                f"chips     {keys.get('imu', '?')}, {keys.get('mag', '?')}; ±{cap.accel_range_g} g, "
                f"±{cap.gyro_range_dps} °/s, dlpf {keys.get('dlpf', '?')}, estimator {keys.get('est', '?')}"
            )
            lines.append(
                f"rates     fusion {cap.rate_hz:g} Hz, ATT {keys.get('out', '?')} Hz, magnetometer "
                f"{keys.get('magrate', '?')} Hz, {keys.get('baud', '?')} baud"
            )
            crc = f", crc {self.calibration_crc}" if self.calibration_crc else ""
            lines.append(
                f"calib.    {self.calibration or '?'} (flags {keys.get('calflags', '?')}{crc}), declination "
                f"{keys.get('decl', '?')}°, field {keys.get('field', '?')} µT"
            )
        lines.append(
            f"attitude  roll {angle(self.roll)}  pitch {angle(self.pitch)}  heading {angle(self.heading)}  "
            f"(sample {self.attitude_sample}, flags {self.flags})"
        )
        if self.truth is not None:
            roll, pitch, heading = self.truth
            lines.append(
                f"truth     roll {roll:7.2f}  pitch {pitch:7.2f}  heading {heading:7.2f}  (the twin; true north, "
                f"declination {self.truth_declination_deg:.2f}°)"
            )
        if self.rates_dps is not None:
            gx, gy, gz = self.rates_dps
            lines.append(f"gyro      {gx:8.2f} {gy:8.2f} {gz:8.2f} °/s")
        if self.field_ut is not None:
            mx, my, mz = self.field_ut
            lines.append(f"field     {mx:8.2f} {my:8.2f} {mz:8.2f} µT")
        rate = "-" if self.sample_rate_hz is None else f"{self.sample_rate_hz:.0f} Hz"
        lines.append(
            f"stream    {self.samples} samples at {rate} (board clock), dropped lines {self.dropped}, "
            f"corrupt lines {self.corrupt}, samples skipped {self.skipped}, resets {self.resets}, "
            f"reconnects {self.reconnects}"
        )
        if self.stat:
            lines.append("STAT      " + " ".join(f"{key}={value}" for key, value in self.stat.items()))
        lines += [f"board     {message}" for message in self.messages]
        return lines


class Monitor:
    """Folds a board's lines into a MonitorState (`poll`), one read of the port at a time."""

    def __init__(self, port: Port, *, rate: float = DEFAULT_RATE, out: float = DEFAULT_OUT) -> None:
        self.port = port
        self.rate = rate
        self.out = out
        self.state = MonitorState(port.name)
        self._lines_since_stat = 0
        self._stat_wall: float | None = None
        self._stat_samples: deque[tuple[int, int]] = deque(maxlen=STAT_SPAN + 1)  #: (STAT count, sample index)
        self._base = (0, 0, 0)
        self._started = False
        self._last_raw: RawSample | None = None

    def start(self, banner_timeout: float = 5.0, *, banner: Line | None = None) -> MonitorState:
        """Waits for the banner (connect.wait_banner) and starts raw mode."""
        setup = start_raw_mode(self.port, self.rate, self.out, banner_timeout, banner=banner)
        state = self.state
        state.firmware = setup.hello.fields[1] if len(setup.hello.fields) > 1 else setup.capability.firmware
        state.reset_cause = setup.hello.fields[2] if len(setup.hello.fields) > 2 else "unknown"
        state.capability = setup.capability
        state.calibration = setup.capability.keys.get("cal", "")
        if setup.calibration is not None:
            state.calibration_crc = next(
                (f.split("=", 1)[1] for f in setup.calibration.fields if f.startswith("crc=")), ""
            )
        told = [f"{line.kind.lower()} {','.join(line.fields)}" for line in setup.warnings]
        state.messages = [*state.messages, *(m for m in told if m not in state.messages)][-MESSAGES_KEPT:]
        if not self._started:  # the counts start here; a reset or a reconnect carries them on
            self._started = True
            self._base = (self.port.corrupt, self.port.sequence.lost, self.port.banners)
        self._stat_samples.clear()  # the sample index starts again with the board
        self._stat_wall = None
        state.first_sample = None
        return state

    def _restart(self, banner: Line | None) -> None:
        """The board reset (its banner) or the port came back: its sample index starts again."""
        self.state.sample = None
        self._last_raw = None
        if hasattr(self.port.truth, "restart"):
            self.port.truth.restart()  # type: ignore[union-attr]
        self.start(banner=banner)

    def poll(self) -> MonitorState:
        """Takes the lines that have come (waiting up to the port's timeout) into the state.
        A board that reset is put in raw mode again; raises BoardError when it cannot be."""
        lines = self.port.lines()
        state = self.state
        raw: list[RawSample] = []
        for position, line in enumerate(lines):
            self._lines_since_stat += 1
            try:
                if line.kind == "RAW":
                    sample = RawSample.from_line(line)
                    if state.sample is not None and sample.sample != state.sample + 1:
                        state.skipped += (sample.sample - state.sample - 1) % 2**32
                    state.sample = sample.sample
                    if state.first_sample is None:
                        state.first_sample = sample.sample
                    state.samples += 1
                    self._last_raw = sample
                    raw.append(sample)
                elif line.kind == "ATT":
                    self._take_attitude(Attitude.from_line(line))
                elif line.kind == "STAT":
                    self._take_stat(line)
                elif line.kind == "CAP":
                    state.capability = Capability.from_line(line)
                elif line.kind in ("WARN", "ERR"):
                    state.messages = [*state.messages, f"{line.kind.lower()} {','.join(line.fields)}"][-MESSAGES_KEPT:]
                elif line.kind == "HELLO":  # the board reset: raw mode again, from this banner
                    self.port.push_back(lines[position + 1 :])
                    self._decode(raw)
                    self._restart(line)
                    break
            except ProtocolError:
                self.port.corrupt += 1
        else:
            self._decode(raw)
        state.corrupt = self.port.corrupt - self._base[0]
        state.dropped = self.port.sequence.lost - self._base[1]
        state.resets = self.port.banners - self._base[2]
        return state

    def _decode(self, raw: list[RawSample]) -> None:
        state = self.state
        if not raw or state.capability is None:
            return
        log = raw_to_log(raw, state.capability)  # the C core, once for the batch
        rates = np.degrees(log.gyr[-1])
        state.rates_dps = (float(rates[0]), float(rates[1]), float(rates[2]))
        assert log.mag is not None
        seen = np.flatnonzero(~np.isnan(log.mag[:, 0]))
        if len(seen):
            mag = log.mag[seen[-1]]
            state.field_ut = (float(mag[0]), float(mag[1]), float(mag[2]))

    def _take_attitude(self, attitude: Attitude) -> None:
        state = self.state
        state.attitudes += 1
        state.attitude_sample = attitude.sample
        state.roll, state.pitch, state.heading, state.flags = (
            attitude.roll,
            attitude.pitch,
            attitude.heading,
            attitude.flags,
        )
        last = self._last_raw
        if self.port.truth is not None and last is not None and last.sample == attitude.sample:
            # The ATT line follows its sample's RAW line: the twin's truth at that sample.
            q = self.port.truth([last])[0]
            if not np.isnan(q).any():
                roll, pitch, heading = euler_from_quaternion(q)
                state.truth = (float(roll), float(pitch), float(heading))
                state.truth_declination_deg = float(getattr(self.port.truth, "declination_deg", 0.0))

    def _take_stat(self, line: Line) -> None:
        state = self.state
        state.stat = line.keys()
        state.stats += 1
        now = time.monotonic()
        if self._stat_wall is not None:
            state.lines_per_s = self._lines_since_stat / max(now - self._stat_wall, 1e-9)
        if state.sample is not None:
            self._stat_samples.append((state.stats, state.sample))
            (first_stat, first_sample), (last_stat, last_sample) = self._stat_samples[0], self._stat_samples[-1]
            if last_stat > first_stat:  # the index wraps at 2**32
                state.sample_rate_hz = ((last_sample - first_sample) % 2**32) / (last_stat - first_stat)
        self._stat_wall = now
        self._lines_since_stat = 0

    def run(
        self,
        duration: float | None = None,
        on_update: Callable[[MonitorState], None] | None = None,
        *,
        stop: Callable[[MonitorState], bool] | None = None,
        reconnect: float = 0.0,
    ) -> MonitorState:
        """Polls until `duration` board seconds of samples (None: until `stop` says so or
        the port goes away); `on_update` after each read. A port that goes away is
        waited for up to `reconnect` wall seconds (as `record` does) and the board taken
        up again; else, or when it does not come back, BoardError."""
        while True:
            try:
                state = self.poll()
            except (serial.SerialException, OSError) as error:
                if reconnect <= 0:
                    raise BoardError(f"lost {self.port.name} ({error})") from None
                self.state.messages = [*self.state.messages, f"lost {self.port.name} ({error}): waiting for it"][
                    -MESSAGES_KEPT:
                ]
                if on_update is not None:
                    on_update(self.state)
                try:
                    self.port.reopen(reconnect)
                except BoardError:
                    raise BoardError(
                        f"lost {self.port.name} ({error}); it did not come back within {reconnect:g} s"
                    ) from None
                self.state.reconnects += 1
                self._restart(None)
                continue
            if self.port.idle and (failure := self.port.failure()):
                raise BoardError(failure)
            if on_update is not None:
                on_update(state)
            if duration is not None and state.seconds >= duration:
                return state
            if stop is not None and stop(state):
                return state
