"""What the view shows: a board on a serial port (or the simulated board, `--port sim`)
or a log replayed at real time. Each source runs in its own thread, sends messages
(messages.py) through `emit` and takes the page's requests from a queue.
"""

from __future__ import annotations

import contextlib
import queue
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..calibration.calfile import Calibration
from ..calibration.coverage import bin_centres
from ..calibration.errors import CalibrationError
from ..calibration.session import Place, resolve_place
from ..estimators.batch import estimate
from ..firmware.connect import BANNER_TIMEOUT
from ..firmware.protocol import Attitude, Line, ProtocolError, RawSample, command
from ..firmware.record import raw_to_log
from ..firmware.recorder import DEFAULT_OUT, DEFAULT_RATE, Port, RecordError, open_port, sim_twin, start_raw_mode
from ..firmware.upload import UploadError, calibration_from_cal_line, upload_calibration
from ..geometry import euler_from_quaternion
from ..logfile import read_log
from . import messages
from .disturbance import Expected, FieldCheck
from .messages import Message
from .sphere import SphereSession

if TYPE_CHECKING:
    from ..twin.board import Simulation

FloatArray = NDArray[np.float64]
Emit = Callable[[Message], None]

#: Estimates a second sent from a log (the board's ATT rate in raw mode).
ATTITUDE_HZ = 25.0
#: Wall seconds between field checks and between calibration refits.
FIELD_PERIOD = 0.5
FIT_PERIOD = 1.5


def _expected(place: Place) -> Expected:
    return Expected(place.field_ut, place.inclination_deg, place.declination_deg)


def hello(source: str, name: str, place: Place, **more: Any) -> Message:
    expected = _expected(place)
    return {
        "type": "hello",
        "source": source,
        "name": name,
        "expected": {
            "field_ut": messages._number(expected.field_ut, 2),
            "dip_deg": messages._number(expected.dip_deg, 2),
            "declination_deg": messages._number(expected.declination_deg, 2),
            "place": place.description,
        },
        "bins": np.round(bin_centres(), 4).tolist(),
        **more,
    }


class Source:
    """A thread that feeds the view; `requests` takes the page's requests."""

    name = "source"

    def __init__(self) -> None:
        self.requests: queue.Queue[Message] = queue.Queue()
        self.stopping = threading.Event()
        self.error: str | None = None
        self.sphere: SphereSession | None = None
        self.field: FieldCheck | None = None
        self._emit: Emit = lambda message: None
        self._last_field = 0.0
        self._last_fit = 0.0

    def run(self, emit: Emit) -> None:
        self._emit = emit
        try:
            self._run()
        except (RecordError, OSError, ValueError) as error:
            self.error = str(error)
            emit(messages.end(self.error))

    def _run(self) -> None:
        raise NotImplementedError

    def stop(self) -> None:
        self.stopping.set()

    # --- shared by the sources ----------------------------------------------------------

    def _sensors(self, mag: FloatArray | None, acc: FloatArray) -> None:
        """Field rows (NaN: no reading) for the field check and the calibration."""
        if mag is None:
            return
        if self.field is not None:
            self.field.add(mag, acc)
        if self.sphere is not None:
            self.sphere.add(mag, acc)
        now = time.monotonic()
        if self.field is not None and now - self._last_field >= FIELD_PERIOD:
            self._last_field = now
            if (message := self.field.message()) is not None:
                self._emit(message)
        if self.sphere is not None and self.sphere.active and now - self._last_fit >= FIT_PERIOD:
            self.sphere.refit()
            self._emit(self.sphere.message())
            self._last_fit = time.monotonic()

    def _calibrate(self, action: str) -> None:
        if self.sphere is None:
            self._emit(messages.board("err", "no magnetometer here: nothing to calibrate"))
            return
        getattr(self.sphere, action)()
        if action == "stop":
            self.sphere.refit()
        self._emit(self.sphere.message())

    def _take_requests(self) -> None:
        while True:
            try:
                request = self.requests.get_nowait()
            except queue.Empty:
                return
            if request["type"] == "calibrate":
                self._calibrate(str(request["action"]))
            elif request["type"] == "upload":
                self._upload()

    def _upload(self) -> None:
        self._emit(messages.upload("failed", 0.0, "a log cannot take a calibration: view a board to upload"))


class BoardSource(Source):
    """A board behind a serial port, or "sim": the real firmware in the simulated board
    (the twin `simulation`, or one made from `scenario`, `seed`, `duration`), kept to
    the wall clock. The board is put in raw mode (RAW lines at 50 Hz, ATT at 25 Hz) as
    `laban record` does."""

    def __init__(
        self,
        port: str,
        baud: int = 115200,
        *,
        scenario: str = "tour",
        seed: int = 1,
        duration: float = 300.0,
        setup: str = "gy521+gy271",
        firmware: str | Path | None = None,
        simulation: Simulation | None = None,
        place: dict[str, Any] | None = None,
    ) -> None:
        super().__init__()
        self.port = port
        self.baud = baud
        self.setup = setup
        self.firmware = firmware
        self.simulation = simulation
        if port == "sim" and simulation is None:
            self.simulation = sim_twin(scenario, duration, DEFAULT_RATE, seed)
        self.place_options = place or {}
        self.name = "sim" if port == "sim" else port
        self.calibration = Calibration()
        self.opened: Port | None = None
        #: The twin's roll, pitch, heading (degrees) by sample index, for the ATT lines.
        self._truth: dict[int, FloatArray] = {}

    def _run(self) -> None:
        with open_port(
            self.port, self.baud, setup=self.setup, firmware=self.firmware, simulation=self.simulation, realtime=True
        ) as port:
            self.opened = port
            setup = start_raw_mode(port, DEFAULT_RATE, DEFAULT_OUT, BANNER_TIMEOUT)
            self.capability = setup.capability
            meta = self.simulation.log.meta if self.simulation is not None else {}
            place = resolve_place(meta, **self.place_options)
            keys = setup.capability.keys
            field_ut = place.field_ut or (float(keys["field"]) if float(keys.get("field", "0") or 0) > 0 else None)
            place = Place(field_ut, place.inclination_deg, place.declination_deg, place.gravity_ms2, place.description)
            calibrated = keys.get("cal") == "eeprom"
            if setup.calibration is not None:
                try:
                    self.calibration = calibration_from_cal_line(setup.calibration)
                except CalibrationError:
                    self.calibration = Calibration()
            has_mag = setup.capability.magnetometer != "none"
            hard = self.calibration.hard_iron if calibrated else None
            soft = self.calibration.soft_iron if calibrated else None
            self.field = FieldCheck(_expected(place), hard, soft) if has_mag else None
            self.sphere = SphereSession(place.field_ut, place.inclination_deg, place.gravity_ms2) if has_mag else None
            self._emit(
                hello(
                    "sim" if self.port == "sim" else "board",
                    self.name,
                    place,
                    firmware=setup.capability.firmware,
                    magnetometer=setup.capability.magnetometer,
                    calibrated=calibrated,
                    can_upload=True,
                )
            )
            for line in setup.warnings:
                self._emit(messages.board(line.kind.lower(), ",".join(line.fields)))
            while not self.stopping.is_set():
                self._take_requests()
                self._lines(port.lines())
                if port.idle and (failure := port.failure()):
                    self._emit(messages.end(failure))
                    return
            _leave(port)

    def _lines(self, lines: list[Line]) -> None:
        samples: list[RawSample] = []
        for line in lines:
            if line.kind == "RAW":
                try:
                    samples.append(RawSample.from_line(line))
                except ProtocolError:
                    continue
        if samples:
            self._raw(samples)
        for line in lines:
            if line.kind == "ATT":
                try:
                    a = Attitude.from_line(line)
                except ProtocolError:
                    continue
                t = a.sample / self.capability.rate_hz
                if self.field is not None:
                    self.field.field_used = bool(a.flags & 1) if a.heading is not None else None
                truth = self._truth.get(a.sample)
                self._emit(messages.attitude(a.sample, t, a.roll, a.pitch, a.heading, a.flags, truth))
            elif line.kind in ("WARN", "ERR", "INFO"):
                self._emit(messages.board(line.kind.lower(), ",".join(line.fields)))
            elif line.kind == "STAT":
                self._emit(messages.board("stat", ", ".join(line.fields)))
            elif line.kind == "HELLO":
                self._emit(messages.board("warn", "the board reset: its estimator starts again"))

    def _raw(self, samples: list[RawSample]) -> None:
        assert self.opened is not None
        log = raw_to_log(samples, self.capability)
        if self.opened.truth is not None:
            euler = euler_from_quaternion(self.opened.truth(samples))
            for sample, angles in zip(samples, euler, strict=True):
                self._truth[sample.sample] = angles
            while len(self._truth) > 500:
                del self._truth[next(iter(self._truth))]
        mag = log.mag
        for i, sample in enumerate(samples):
            m = None if mag is None or not np.all(np.isfinite(mag[i])) else mag[i]
            self._emit(messages.raw(sample.sample, float(log.t[i]), log.acc[i], log.gyr[i], m))
        self._sensors(mag, log.acc)

    def _upload(self) -> None:
        port = self.opened
        fitted = self.sphere.calibration() if self.sphere is not None else None
        if port is None or fitted is None:
            problem = self.sphere.problem if self.sphere is not None else "no magnetometer"
            self._emit(messages.upload("failed", 0.0, f"no calibration to upload yet: {problem}"))
            return
        merged = self.calibration.merged(fitted)
        size = len(merged.upload_line())
        self._emit(messages.upload("sending", 0.0, f"sending {size} characters in acknowledged pieces"))
        try:
            result = upload_calibration(
                port,
                merged,
                on_line=lambda item: self._lines([item]),
                progress=lambda fraction: self._emit(messages.upload("sending", fraction, "sending")),
            )
        except (UploadError, CalibrationError) as error:
            self._emit(messages.upload("failed", 0.0, str(error)))
            return
        if not result.verified:
            self._emit(messages.upload("failed", 0.0, result.report()))
            return
        self.calibration = merged
        if self.field is not None and merged.hard_iron is not None and merged.soft_iron is not None:
            self.field.set_calibration(merged.hard_iron, merged.soft_iron)
        self._emit(messages.upload("done", 1.0, result.report()))


def _leave(port: Port) -> None:
    """Puts the board back in attitude mode as the view leaves it."""
    with contextlib.suppress(OSError):
        port.send(command("MODE", "att"))


class LogSource(Source):
    """A Laban log replayed at real time (`speed` times faster), its estimate (the
    log's roll, pitch, heading or quaternion columns, else the laban estimator run
    over it by the C core) with its truth when it has one. Plays once."""

    def __init__(self, path: str | Path, *, speed: float = 1.0, place: dict[str, Any] | None = None) -> None:
        super().__init__()
        self.path = Path(path)
        self.log = read_log(self.path)
        self.speed = speed
        self.name = self.path.name
        log = self.log
        if log.euler is not None:
            self.euler = log.euler
        elif log.quaternion is not None:
            self.euler = euler_from_quaternion(log.quaternion)
        else:
            dt = np.diff(log.t, prepend=log.t[0] - 1.0 / log.rate_hz)
            self.euler = estimate(log.gyr, log.acc, log.mag, dt).euler
        self.truth = euler_from_quaternion(log.truth) if log.truth is not None else None
        self.place = resolve_place(log, **(place or {}))
        self.field = FieldCheck(_expected(self.place)) if log.mag is not None else None
        if log.mag is not None:
            self.sphere = SphereSession(self.place.field_ut, self.place.inclination_deg, self.place.gravity_ms2)

    def _run(self) -> None:
        log = self.log
        self._emit(hello("log", self.name, self.place, firmware=str(log.meta.get("firmware", "")), can_upload=False))
        raw_every = max(1, round(log.rate_hz / 50.0))
        flags = log.extra.get("flags")
        start = time.monotonic()
        index = 0
        count = len(log)
        shown = -np.inf  # the time of the last estimate sent: at most 25 a second, rows with one
        while index < count and not self.stopping.is_set():
            self._take_requests()
            now = log.t[0] + (time.monotonic() - start) * self.speed
            stop = int(np.searchsorted(log.t, now, side="right"))
            for i in range(index, stop):
                if i % raw_every == 0:
                    mag = None if log.mag is None or not np.all(np.isfinite(log.mag[i])) else log.mag[i]
                    self._emit(messages.raw(i, float(log.t[i]), log.acc[i], log.gyr[i], mag))
                roll, pitch, heading = self.euler[i]
                if np.isfinite(roll) and log.t[i] - shown >= 0.9 / ATTITUDE_HZ:
                    shown = log.t[i]
                    truth = self.truth[i] if self.truth is not None else None
                    h = float(heading) if np.isfinite(heading) else None
                    flag = int(flags[i]) if flags is not None and np.isfinite(flags[i]) else 0
                    self._emit(messages.attitude(i, float(log.t[i]), roll, pitch, h, flag, truth))
            if stop > index:
                self._sensors(log.mag[index:stop] if log.mag is not None else None, log.acc[index:stop])
            index = stop
            time.sleep(0.02)
        if index >= count:
            self._emit(messages.end(f"the replay of {self.name} has ended ({log.t[-1] - log.t[0]:.1f} s)"))


__all__ = ["BoardSource", "LogSource", "Source"]
