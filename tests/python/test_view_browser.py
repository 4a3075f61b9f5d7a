"""`laban view` in a real browser: headless Chromium (Debian's chromium and
chromium-driver, driven by Selenium) loads the page served against the simulated board
(the real firmware in simavr, kept to the wall clock) with every host but this machine
unreachable, and the heading it shows follows the twin's truth; the 3-D model is turned
to the shown estimate; a screenshot is kept in build/test-artifacts/view.png."""

from __future__ import annotations

import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from selenium import webdriver
from selenium.webdriver.chrome.service import Service

from firmware_sim import FIRMWARE, ROOT, oversize_allowed
from laban import twin
from laban.firmware.recorder import DEFAULT_RATE
from laban.view import ViewServer
from laban.view.sources import BoardSource

CHROMIUM = Path("/usr/bin/chromium")
CHROMEDRIVER = Path("/usr/bin/chromedriver")
ARTIFACTS = ROOT / "build" / "test-artifacts"
#: Seconds of the tour watched in the page, after the estimator's first seconds.
WATCH_S = 14.0
SETTLE_S = 4.0
#: Degrees: the board's heading against the truth on an ideal twin (the estimator's
#: error, 0.4° RMS at 200 Hz in test_firmware_data, and the page's one decimal).
HEADING_RMS_DEG = 1.0
HEADING_MAX_DEG = 3.0


pytestmark = pytest.mark.usefixtures("firmware_built")


def heading_of(quaternions: Any) -> Any:
    """Compass headings (degrees clockwise from north, [0, 360)) of body → NWU
    quaternions (w, x, y, z), by scipy: -yaw of the ZYX angles."""
    q = np.atleast_2d(np.asarray(quaternions, dtype=float))
    yaw = Rotation.from_quat(q[:, [1, 2, 3, 0]]).as_euler("ZYX", degrees=True)[:, 0]
    return np.mod(-yaw, 360.0)


def wrapped(degrees: Any) -> Any:
    return (np.asarray(degrees) + 180.0) % 360.0 - 180.0


@pytest.fixture
def chromium() -> Iterator[webdriver.Chrome]:
    for path, package in ((CHROMIUM, "chromium"), (CHROMEDRIVER, "chromium-driver")):
        if not path.is_file():
            pytest.fail(f"{path} is missing: install Debian's {package} (make setup does)")
    options = webdriver.ChromeOptions()
    options.binary_location = str(CHROMIUM)
    for argument in (
        "--headless=new",
        "--no-sandbox",  # root in CI
        "--disable-dev-shm-usage",
        "--window-size=1400,1250",
        # WebGL in software (no GPU here)
        "--use-angle=swiftshader",
        "--enable-unsafe-swiftshader",
        "--ignore-gpu-blocklist",
        # offline: no name resolves but this machine's
        "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
    ):
        options.add_argument(argument)
    driver = webdriver.Chrome(service=Service(str(CHROMEDRIVER)), options=options)
    try:
        yield driver
    finally:
        driver.quit()


READ = """
const h = document.getElementById('heading');
const v = window.labanView;
return {sample: h.dataset.sample, text: h.textContent, model: v.model(), connected: v.connected,
        frames: v.frames, truth: document.getElementById('heading-truth').textContent};
"""


def test_the_page_shows_the_boards_heading_following_the_twins_truth(chromium: webdriver.Chrome) -> None:
    sim = twin.simulate(
        "tour",
        SETTLE_S + WATCH_S + 12.0,
        rate=DEFAULT_RATE,
        seed=2,
        imu_errors=twin.ImuErrors.ideal(),
        magnetometer_errors=twin.MagnetometerErrors.ideal(),
    )
    truth = sim.log.truth
    assert truth is not None
    declination = float(str(sim.log.meta["declination_deg"]))  # the board's heading is magnetic (no $LBDECL)
    source = BoardSource("sim", simulation=sim, firmware=FIRMWARE)
    shown: list[tuple[int, float, Any]] = []
    with oversize_allowed(), ViewServer(source, port=0) as server:
        chromium.get(server.url)
        deadline = time.monotonic() + 90.0  # a guard against a hang (about 20 s on an idle machine)
        while not shown or shown[-1][0] < shown[0][0] + WATCH_S * DEFAULT_RATE:
            assert time.monotonic() < deadline, f"the page showed {len(shown)} headings in 90 s: {source.error}"
            state = chromium.execute_script(READ)
            if state["sample"] and state["text"].endswith("°"):
                sample, heading = int(state["sample"]), float(state["text"].rstrip("°"))
                if sample / DEFAULT_RATE >= SETTLE_S and (not shown or sample != shown[-1][0]):
                    shown.append((sample, heading, state["model"]))
            time.sleep(0.2)
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        chromium.save_screenshot(str(ARTIFACTS / "view.png"))
        resources = chromium.execute_script("return performance.getEntriesByType('resource').map(e => e.name)")
        offset = source.opened.truth.offset if source.opened is not None else None  # type: ignore[union-attr]
    assert state["connected"] and state["frames"] > 10
    assert offset is not None, "the board's samples were never tied to the twin's rows"
    # Offline: the page and everything it loaded came from the view's own server.
    origin = urlsplit(server.url).netloc
    assert resources and all(urlsplit(name).netloc == origin for name in resources), resources
    samples = np.array([s for s, _, _ in shown])
    headings = np.array([h for _, h, _ in shown])
    expected = np.mod(heading_of(truth[samples + offset]) - declination, 360.0)
    errors = wrapped(headings - expected)
    assert len(shown) >= 25, shown
    assert np.ptp(expected) > 90.0, "the tour turned the board while the page was watched"
    assert np.sqrt(np.mean(errors**2)) < HEADING_RMS_DEG, errors
    assert np.max(np.abs(errors)) < HEADING_MAX_DEG, errors
    # The 3-D model shows the same estimate as the numbers (its quaternion read back
    # from three.js through the scene's axes).
    model = heading_of(np.array([m for _, _, m in shown]))
    assert np.max(np.abs(wrapped(model - headings))) < 0.1
    print(
        f"heading shown - truth over {len(shown)} samples: rms {np.sqrt(np.mean(errors**2)):.2f}°, "
        f"max {np.max(np.abs(errors)):.2f}°"
    )
