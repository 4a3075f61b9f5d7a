"""The real firmware's data (docs/protocol.md): in raw mode the register counts are the
twin's own, sample after sample; the board's estimate is the host's replay of those
samples through the same C estimator; its orientation follows the twin's truth as the
estimator does on the host; a minute in attitude mode loses nothing."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from firmware_sim import board, checked, of_kind
from laban import twin
from laban.estimators import estimate
from laban.evaluation.metrics import orientation_errors, rmse
from laban.firmware import feed_from_simulation
from laban.firmware.protocol import Attitude, Line, RawSample
from laban.firmware.record import Capability, Recording, raw_to_log
from laban.geometry import quaternion_from_euler

#: Raw mode: the fusion rate lowered so that a RAW line (about 75 characters) and the
#: ATT lines fit 115200 baud; the twin is made at that rate (one burst per sample).
RAW_RATE = 50.0
RAW_OUT = 10.0
RAW_S = 8.0
#: The HMC5883L's default gain (±1.3 Ga) in the feed's table of gains.
HMC_DEFAULT_GAIN = 1


pytestmark = pytest.mark.usefixtures("firmware_built")


@pytest.fixture(scope="module")
def raw_twin() -> twin.Simulation:
    return twin.simulate("tour", RAW_S + 3.0, rate=RAW_RATE, seed=7)


@dataclasses.dataclass
class RawRun:
    lines: list[Line]
    cycles: list[int]  #: when each line arrived
    capability: Capability
    recording: Recording


@pytest.fixture(scope="module")
def raw_run(raw_twin: twin.Simulation) -> RawRun:
    with board(simulation=raw_twin) as b:
        b.wait_line(b"$LBCAP")
        assert b",rate,50.0*" in b.command(f"$LBRATE,{RAW_RATE:g}", b"$LBOK").text
        assert b",out,10.0*" in b.command(f"$LBOUT,{RAW_OUT:g}", b"$LBOK").text
        b.command("$LBMODE,raw", b"$LBOK")
        b.run(RAW_S)
        b.stop()
    lines = checked(b.lines)
    # Raw mode starts the sensors and the estimator again: its own CAP line, then RAW.
    capability = Capability.from_line(of_kind(lines, "CAP")[-1])
    assert capability.keys["mode"] == "raw" and capability.rate_hz == RAW_RATE
    start = lines.index(of_kind(lines, "CAP")[-1])
    return RawRun(lines, [line.cycle for line in b.lines], capability, Recording.from_lines(lines[start:]))


def test_raw_counts_are_the_twins_register_values(raw_run: RawRun, raw_twin: twin.Simulation) -> None:
    raw = raw_run.recording.raw
    assert len(raw) > 0.95 * RAW_S * RAW_RATE
    index = np.array([s.sample for s in raw])
    np.testing.assert_array_equal(np.diff(index), 1, err_msg="a sample index skipped: a sample lost")
    counts = np.array([(*s.accel, s.temperature, *s.gyro) for s in raw])
    bursts = np.frombuffer(raw_twin.imu.bursts.tobytes(), dtype=">i2").reshape(-1, 7).astype(np.int64)
    first = np.flatnonzero((bursts == counts[0]).all(axis=1))
    assert len(first) == 1, "the first RAW sample is one of the twin's bursts"
    offset = int(first[0]) - int(index[0])
    np.testing.assert_array_equal(counts, bursts[index + offset], err_msg="RAW counts differ from the twin's bursts")

    # The magnetometer: each reading is one of the twin's HMC5883L samples (X, Z, Y
    # registers) that had been measured when its line came (the latest or one of the
    # two before it), in order and none twice.
    feed = feed_from_simulation(raw_twin)
    registers = feed.mag["hmc"][:, HMC_DEFAULT_GAIN].astype(np.uint8)
    chip = np.frombuffer(registers.tobytes(), dtype=">i2").reshape(-1, 3)[:, [0, 2, 1]].astype(np.int64)
    order = []
    for line, cycle in zip(raw_run.lines, raw_run.cycles, strict=True):
        if line.kind != "RAW" or not line.fields[8]:
            continue
        reading = [int(value) for value in line.fields[8:]]
        latest = feed.mag_index_at(cycle)
        window = [k for k in range(max(0, latest - 2), latest + 1) if list(chip[k]) == reading]
        assert window, f"RAW field {reading} is none of the twin's last readings {chip[latest - 2 : latest + 1]}"
        order.append(window[-1])
    assert len(order) > 0.95 * RAW_RATE * RAW_S
    steps = np.diff(order)
    assert np.all(steps >= 1), (np.flatnonzero(steps < 1), steps[steps < 1])


def test_no_raw_line_is_late_or_lost(raw_run: RawRun) -> None:
    stats = [line.keys() for line in of_kind(raw_run.lines, "STAT")]
    assert len(stats) >= RAW_S - 1
    for keys in stats:
        assert (keys["fifo"], keys["lost"], keys["late"], keys["bus"]) == ("0", "0", "0", "0"), keys
        assert abs(int(keys["mag"]) - RAW_RATE) <= 2, keys


def test_the_boards_estimate_is_the_host_replay_of_its_samples(raw_run: RawRun) -> None:
    """The RAW samples decoded as the board decodes them and run through the C core's
    LabanFilter (default settings, dt = 1/rate) give the ATT lines' angles: 0.01° (the
    lines' two decimals)."""
    raw = raw_run.recording.raw
    log = raw_to_log(raw, raw_run.capability)
    euler = estimate(log.gyr, log.acc, log.mag, 1.0 / RAW_RATE).euler
    position = {sample.sample: row for row, sample in enumerate(raw)}
    attitude = [a for a in raw_run.recording.attitude if a.sample in position]
    assert len(attitude) > 0.95 * RAW_S * RAW_OUT
    board_angles = np.array([(a.roll, a.pitch, a.heading) for a in attitude], dtype=float)
    host = euler[[position[a.sample] for a in attitude]]
    difference = board_angles - host
    difference[:, 2] = (difference[:, 2] + 180.0) % 360.0 - 180.0
    assert np.max(np.abs(difference)) < 0.01, np.max(np.abs(difference), axis=0)
    # and it is not trivially so: the tour turns the board.
    assert np.ptp(host[:, 2]) > 30.0


# --- orientation against the truth (attitude mode, 200 Hz) -------------------------------

RATE = 200.0
TRUTH_S = 30.0
#: Degrees RMS, inclination and heading: the laban estimator's on the host on an ideal
#: board (tests/python/test_estimators.py LIMITS), counted from 1 s after it starts.
LIMITS = {"tour": (0.2, 0.4), "rotations": (0.6, 0.8)}


@pytest.mark.parametrize("scenario", sorted(LIMITS))
def test_the_boards_orientation_follows_the_truth(scenario: str) -> None:
    sim = twin.simulate(
        scenario,
        TRUTH_S + 2.0,
        RATE,
        1,
        imu_errors=twin.ImuErrors.ideal(),
        magnetometer_errors=twin.MagnetometerErrors.ideal(),
    )
    declination = float(str(sim.log.meta["declination_deg"]))
    truth = sim.log.truth
    assert truth is not None
    bursts = np.frombuffer(sim.imu.bursts.tobytes(), dtype=">i2").reshape(-1, 7).astype(np.int64)
    with board(simulation=sim) as b:
        b.wait_line(b"$LBCAP")
        # stored before it is answered: up to 159 EEPROM bytes, one per sample at most (0.8 s)
        b.command(f"$LBDECL,{declination:.2f}", b"$LBOK,", timeout=2.0)
        # One RAW line ties the sample index to the twin's bursts; raw mode also starts
        # the estimator again, from which the errors are counted.
        b.command("$LBMODE,raw", b"$LBOK")
        first = RawSample.from_line(checked([b.wait_line(b"$LBRAW")])[0])
        b.command("$LBMODE,att", b"$LBOK")
        b.run(TRUTH_S)
        b.stop()
    lines = checked(b.lines)
    assert of_kind(lines, "CAP")[-1].keys()["decl"] == f"{declination:.2f}"
    match = np.flatnonzero((bursts == [*first.accel, first.temperature, *first.gyro]).all(axis=1))
    assert len(match) == 1
    offset = int(match[0]) - first.sample
    attitude = [Attitude.from_line(line) for line in of_kind(lines, "ATT")]
    attitude = [a for a in attitude if a.sample > first.sample + RATE]  # 1 s after the start
    assert len(attitude) > 0.9 * (TRUTH_S - 1.5) * 100.0
    samples = np.array([a.sample for a in attitude]) + offset
    # The ATT line's angles back to a quaternion; errors as the estimators' tests count
    # them (BROAD's inclination and heading, not Euler-angle differences).
    assert all(a.heading is not None for a in attitude), "a heading on every line"
    board_q = np.array([quaternion_from_euler(a.roll, a.pitch, a.heading or 0.0) for a in attitude])
    summary = rmse(orientation_errors(board_q, truth[samples]))
    inclination, heading = summary.inclination, summary.heading
    limit_inclination, limit_heading = LIMITS[scenario]
    assert inclination < limit_inclination, (scenario, inclination)
    assert heading < limit_heading, (scenario, heading)


def test_a_minute_in_attitude_mode_loses_nothing() -> None:
    """60 s at 200 Hz, 100 ATT lines a second: the stack stays clear of the statics, no
    sequence gap, no sample index skipped, and the STAT lines count no FIFO overflow, no
    lost sample, no late line, no bus error."""
    sim = twin.simulate("random", 61.0, rate=RATE, seed=5)
    with board(simulation=sim) as b:
        b.run(60.5)
        summary = b.stop()
    stack = summary["stack"]
    assert stack["free_bytes"] > 0, f"the stack ran into the statics: {stack}"
    lines = checked(b.lines)
    index = np.array([Attitude.from_line(line).sample for line in of_kind(lines, "ATT")])
    assert len(index) > 0.99 * 60.0 * 100.0
    np.testing.assert_array_equal(np.diff(index), 2)
    stats = [line.keys() for line in of_kind(lines, "STAT")]
    assert len(stats) >= 59
    for keys in stats:
        assert (keys["fifo"], keys["lost"], keys["late"], keys["bus"]) == ("0", "0", "0", "0"), keys
    assert of_kind(lines, "WARN") == of_kind(lines, "WARN")[:1], "only the boot's eeprom warning"
