"""`laban view`'s server (laban.view): the message format both sides speak, the
magnetic-disturbance check, the calibration sphere and its fit, a log replayed over the
WebSocket, the upload to the real firmware in the simulated board (from the library
and from the page's request), the bundle shipped in the package, and the command's
one-line errors. The page itself runs in a browser in test_view_browser.py."""

from __future__ import annotations

import asyncio
import json
import socket
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import aiohttp
import numpy as np
import pytest
from click.testing import CliRunner
from scipy.spatial.transform import Rotation

from calibration_lines import random_calibration
from firmware_sim import FIRMWARE, oversize_allowed, sim_port
from laban import twin
from laban.calibration.calfile import Calibration
from laban.cli import main
from laban.firmware.recorder import BANNER_TIMEOUT, DEFAULT_OUT, DEFAULT_RATE, start_raw_mode
from laban.firmware.upload import UploadError, upload_calibration
from laban.logfile import write_log
from laban.view import ViewServer, messages, static_dir
from laban.view.disturbance import Expected, FieldCheck
from laban.view.sources import BoardSource, LogSource
from laban.view.sphere import SphereSession


def scipy_heading(q: Any) -> float:
    """Heading (degrees clockwise from north) of a body → NWU quaternion (w, x, y, z), by scipy."""
    w, x, y, z = q
    return float(np.mod(-Rotation.from_quat([x, y, z, w]).as_euler("ZYX", degrees=True)[0], 360.0))


# --- the message format ------------------------------------------------------------------


def test_an_attitude_message_carries_the_angles_and_their_quaternion() -> None:
    rng = np.random.default_rng(5)
    for roll, pitch, heading in rng.uniform([-170, -80, 0], [170, 80, 360], (20, 3)):
        m = messages.attitude(7, 0.14, roll, pitch, heading, 3, truth=[roll + 1, pitch, heading])
        text = json.dumps(m, allow_nan=False)  # what the hub sends: no NaN on the wire
        assert json.loads(text)["type"] == "attitude" and m["sample"] == 7 and m["flags"] == 3
        assert m["heading_deg"] == pytest.approx(heading, abs=0.005)
        assert abs((scipy_heading(m["q"]) - heading + 180) % 360 - 180) < 0.01
        roll_deg = np.degrees(Rotation.from_quat([*m["q"][1:], m["q"][0]]).as_euler("ZYX")[2])
        assert roll_deg == pytest.approx(roll, abs=0.01)
        assert m["truth"]["roll_deg"] == pytest.approx(roll + 1, abs=0.005)


def test_missing_values_are_null_never_nan() -> None:
    m = messages.attitude(1, 0.0, 1.0, 2.0, None, 0, truth=[np.nan] * 4)
    assert m["heading_deg"] is None and m["truth"] is None
    raw = messages.raw(3, 0.06, [0.0, 0.0, 9.8], [np.pi, 0.0, -np.pi / 2], None)
    assert raw["gyr_dps"] == [180.0, 0.0, -90.0] and raw["mag_ut"] is None
    assert messages.raw(3, 0.06, [np.nan, 0, 0], [0, 0, 0], [1, 2, np.inf])["acc_ms2"] is None
    json.dumps([m, raw], allow_nan=False)


@pytest.mark.parametrize(
    ("request_", "reason"),
    [
        ([1, 2], "JSON object"),
        ({"type": "reboot"}, "unknown request type 'reboot'"),
        ({"type": "calibrate"}, "needs an action"),
        ({"type": "calibrate", "action": "explode"}, "needs an action"),
    ],
)
def test_bad_requests_are_refused_with_a_reason(request_: object, reason: str) -> None:
    with pytest.raises(ValueError, match=reason):
        messages.parse_request(request_)
    assert messages.parse_request({"type": "upload"}) == {"type": "upload"}


# --- the disturbance check and the sphere -------------------------------------------------


@pytest.fixture(scope="module")
def tumble() -> tuple[twin.Simulation, twin.MagnetometerErrors]:
    errors = twin.MagnetometerErrors.draw(np.random.default_rng(11))
    return twin.simulate("calibration", 60.0, rate=50.0, seed=3, magnetometer_errors=errors), errors


def test_the_field_check_warns_only_when_the_field_is_off(tumble: tuple[twin.Simulation, Any]) -> None:
    sim, errors = tumble
    log = sim.log
    assert log.mag is not None
    expected = Expected(float(str(log.meta["field_ut"])), float(str(log.meta["inclination_deg"])))
    good = FieldCheck(expected, errors.hard_iron, errors.soft_iron)
    good.add(log.mag[:200], log.acc[:200])
    verdict = good.message()
    assert verdict is not None and not verdict["disturbed"], verdict
    assert verdict["magnitude_ut"] == pytest.approx(expected.field_ut, rel=0.02) and verdict["reasons"] == []
    good.field_used = False  # the board's ATT flag: its estimator did not take the field
    held = good.message()
    assert held is not None and not held["disturbed"] and held["field_used"] is False and held["advice"] == ""
    assert "not using the field" in held["reasons"][0]
    # up from the twin's uncalibrated accelerometer: its offsets (tenths of m/s²) tilt it by 1-2°
    assert verdict["dip_deg"] == pytest.approx(expected.dip_deg, abs=3.0)
    # The same readings on an uncalibrated board: tens of µT of hard iron.
    raw = FieldCheck(expected)
    raw.add(log.mag[:200], log.acc[:200])
    verdict = raw.message()
    assert verdict is not None and verdict["disturbed"] and "calibrate" in verdict["advice"]
    # A magnet near the calibrated board: 30 % more field, then the dip tipped by 15°.
    near = FieldCheck(expected, errors.hard_iron, errors.soft_iron)
    near.add(errors.hard_iron + (log.mag[:200] - errors.hard_iron) * 1.3, log.acc[:200])
    verdict = near.message()
    assert verdict is not None and verdict["disturbed"] and "+30 %" in verdict["reasons"][0], verdict
    assert "iron" in verdict["advice"]
    quiet = np.abs(np.linalg.norm(log.acc, axis=1) - 9.79) < 0.1
    tipped = FieldCheck(expected)
    rows = np.flatnonzero(quiet)[:100]
    field = errors.soft_iron @ (log.mag[rows] - errors.hard_iron).T
    up = (log.acc[rows] / np.linalg.norm(log.acc[rows], axis=1, keepdims=True)).T
    axis = np.cross(up.T, field.T)  # turning about up × field takes the field away from up: more dip
    turned = Rotation.from_rotvec(np.radians(15.0) * axis / np.linalg.norm(axis, axis=1, keepdims=True)).apply(field.T)
    tipped.add(turned, log.acc[rows])
    verdict = tipped.message()
    assert verdict is not None and verdict["disturbed"] and any("dip" in r for r in verdict["reasons"]), verdict


def test_the_sphere_fills_in_and_its_fit_finds_the_twins_iron(tumble: tuple[twin.Simulation, Any]) -> None:
    sim, errors = tumble
    log = sim.log
    assert log.mag is not None
    session = SphereSession(float(str(log.meta["field_ut"])), float(str(log.meta["inclination_deg"])))
    session.add(log.mag, log.acc)
    assert session.count == 0, "nothing is kept before Start"
    session.start()
    session.add(log.mag[:300], log.acc[:300])  # the first seconds: held still, then one turn
    session.refit()
    early = session.message()
    assert not early["ready"] and early["problem"] and early["coverage_percent"] < 25.0
    session.add(log.mag[300:], log.acc[300:])
    session.refit()
    late = session.message()
    json.dumps(late, allow_nan=False)
    assert late["ready"] and late["problem"] == "" and late["coverage_percent"] > 60.0
    assert len(late["bins"]) == 128 and len(late["points"]) <= 1500
    assert np.allclose(np.linalg.norm(late["points"], axis=1), 1.0, atol=0.01)
    assert session.fit is not None
    np.testing.assert_allclose(session.fit.hard_iron, errors.hard_iron, atol=0.5)
    np.testing.assert_allclose(session.fit.soft_iron, errors.soft_iron, atol=0.01)
    calibration = session.calibration()
    assert calibration is not None and calibration.flags() == 4
    session.reset()
    assert session.count == 0 and session.fit is None


# --- the server ----------------------------------------------------------------------------


async def _collect(url: str, seconds: float, send: list[object] | None = None) -> list[dict[str, Any]]:
    got: list[dict[str, Any]] = []
    async with aiohttp.ClientSession() as session, session.ws_connect(url) as ws:
        for request in send or []:
            await ws.send_str(request if isinstance(request, str) else json.dumps(request))
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            try:
                message = await ws.receive(timeout=max(0.05, end - time.monotonic()))
            except asyncio.TimeoutError:
                break
            if message.type != aiohttp.WSMsgType.TEXT:
                break
            got.append(json.loads(message.data))
            if got[-1]["type"] == "end":
                break
    return got


def test_a_log_replays_over_the_websocket_with_its_truth(tmp_path: Path) -> None:
    ideal = {"imu_errors": twin.ImuErrors.ideal(), "magnetometer_errors": twin.MagnetometerErrors.ideal()}
    sim = twin.simulate("tour", 4.0, rate=100.0, seed=2, **ideal)  # type: ignore[arg-type]
    path = tmp_path / "tour.csv"
    write_log(path, sim.log)
    with ViewServer(LogSource(path, speed=8.0), port=0) as server:
        url = server.url.replace("http", "ws") + "ws"
        got = asyncio.run(_collect(url, 6.0, ["not json", {"type": "reboot"}]))
    kinds = [m["type"] for m in got]
    assert kinds[0] == "hello" and kinds[-1] == "end", kinds[:3]
    assert got[0]["source"] == "log" and got[0]["expected"]["field_ut"] == pytest.approx(sim.log.meta["field_ut"], 0.01)
    assert len(got[0]["bins"]) == 128
    refused = [m for m in got if m["type"] == "board" and m["level"] == "err"]
    assert len(refused) == 2 and "unknown request type" in refused[1]["text"]
    attitude = [m for m in got if m["type"] == "attitude"]
    assert len(attitude) >= 0.8 * 4.0 * 25 and [m["sample"] for m in attitude] == sorted(m["sample"] for m in attitude)
    assert sim.log.truth is not None
    for m in attitude[::10]:
        assert m["truth"]["heading_deg"] == pytest.approx(scipy_heading(sim.log.truth[m["sample"]]), abs=0.02)
        assert m["t_s"] == pytest.approx(sim.log.t[m["sample"]], abs=1e-3)
    # No estimate in the log: the laban estimator's (magnetic heading), which follows the
    # truth (true north) of the ideal twin after its first second.
    declination = float(str(sim.log.meta["declination_deg"]))
    errors = [(m["heading_deg"] + declination - m["truth"]["heading_deg"] + 180) % 360 - 180 for m in attitude[25:]]
    assert np.sqrt(np.mean(np.square(errors))) < 2.0, errors
    assert sum(m["type"] == "raw" for m in got) >= 0.8 * 4.0 * 50


def test_a_recorded_logs_own_estimate_is_replayed(tmp_path: Path) -> None:
    """A log as `laban record` writes it: the board's roll, pitch, heading on the rows of
    its ATT lines only (25 a second on 50 Hz rows), with their flags."""
    sim = twin.simulate("tour", 3.0, rate=50.0, seed=4)
    count = len(sim.log)
    rng = np.random.default_rng(2)
    euler = np.full((count, 3), np.nan)
    rows = np.arange(1, count, 2)  # odd rows: never the ones a fixed stride of the row index picks
    euler[rows] = rng.uniform([-60, -30, 0], [60, 30, 360], (len(rows), 3))
    flags = np.full(count, np.nan)
    flags[rows] = 3
    path = tmp_path / "recorded.csv"
    write_log(path, replace(sim.log, euler=euler, extra={"flags": flags}))
    with ViewServer(LogSource(path, speed=6.0), port=0) as server:
        got = asyncio.run(_collect(server.url.replace("http", "ws") + "ws", 5.0))
    attitude = [m for m in got if m["type"] == "attitude"]
    assert len(attitude) >= 0.8 * len(rows), len(attitude)
    for m in attitude:
        assert m["sample"] in set(rows.tolist()) and m["flags"] == 3
        np.testing.assert_allclose([m["roll_deg"], m["pitch_deg"], m["heading_deg"]], euler[m["sample"]], atol=0.006)


def test_the_page_and_its_bundle_are_in_the_installed_package() -> None:
    folder = static_dir()
    bundle = (folder / "view.js").read_text()
    assert "WebGLRenderer" in bundle and 'window.__THREE__="187"' in bundle  # three.js r187, bundled
    assert "https://" not in (folder / "index.html").read_text()  # nothing from a CDN


# --- the upload ----------------------------------------------------------------------------


def test_an_upload_is_stored_and_read_back_by_the_firmware(firmware_built: None) -> None:
    calibration = random_calibration(np.random.default_rng(8))
    refused = replace(calibration, soft_iron=np.zeros((3, 3)))
    with sim_port(duration=20.0) as port:
        start_raw_mode(port, DEFAULT_RATE, DEFAULT_OUT, BANNER_TIMEOUT)
        others: list[str] = []
        steps: list[float] = []
        result = upload_calibration(
            port, calibration, on_line=lambda got: others.append(got.kind), progress=steps.append
        )
        # One the firmware's parser would refuse is refused here, by the same C parser, before a byte goes.
        with pytest.raises(UploadError, match="would refuse"):
            upload_calibration(port, refused)
    assert result.verified and result.stored.crc == calibration.fingerprint()
    assert f"crc={calibration.fingerprint():04X}" in result.report() and "read back" in result.report()
    assert "RAW" in others, "the board kept streaming during the upload, and the lines were handed on"
    assert steps == sorted(steps) and steps[-1] == 1.0


def test_the_pages_upload_button_stores_the_spheres_fit_on_the_board(
    firmware_built: None, tumble: tuple[twin.Simulation, Any]
) -> None:
    calibration_sim, errors = tumble
    assert calibration_sim.log.mag is not None
    source = BoardSource("sim", duration=20.0, firmware=FIRMWARE)
    with oversize_allowed(), ViewServer(source, port=0) as server:
        url = server.url.replace("http", "ws") + "ws"
        first = asyncio.run(_collect(url, 4.0))
        assert first and first[0]["type"] == "hello" and first[0]["calibrated"] is False
        assert source.sphere is not None
        # The readings of a tumble (the twin's), as if the board had been turned: a
        # session stopped (the board's own readings no longer go in) with its fit.
        tumbled = SphereSession(source.sphere.field_ut, source.sphere.inclination_deg)
        tumbled.start()
        tumbled.add(calibration_sim.log.mag, calibration_sim.log.acc)
        tumbled.stop()
        tumbled.refit()
        source.sphere = tumbled
        got = asyncio.run(_collect(url, 8.0, [{"type": "upload"}]))
    uploads = [m for m in got if m["type"] == "upload"]
    assert uploads[-1]["state"] == "done", uploads
    assert source.calibration.hard_iron is not None
    np.testing.assert_allclose(source.calibration.hard_iron, errors.hard_iron, atol=0.5)
    fitted = tumbled.calibration()
    assert fitted is not None
    expected = Calibration().merged(fitted)
    assert f"crc={expected.fingerprint():04X}" in uploads[-1]["text"]


# --- the command -------------------------------------------------------------------------------


def test_the_command_names_what_is_wrong_in_one_line(tmp_path: Path) -> None:
    runner = CliRunner()
    result = runner.invoke(main, ["view"])
    assert result.exit_code == 1 and "give --port PORT" in result.output and "Traceback" not in result.output
    sim = twin.simulate("static", 1.0, rate=50.0, seed=1)
    path = tmp_path / "static.csv"
    write_log(path, sim.log)
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        result = runner.invoke(main, ["view", "--log", str(path), "--port-http", str(port)])
    assert result.exit_code == 1 and f"cannot serve on 127.0.0.1:{port}" in result.output, result.output
    assert "--port-http" in result.output.splitlines()[-1]
