"""`laban import tyrex` and the tyrex evaluation set.

A synthetic trial in the benchmark's exact file formats (tests/python/tyrex_synthetic.py)
with a known motion, phone → rigid-body rotation C, room → Earth rotation E and time
offset checks that the import recovers each and writes the right truth; bad inputs
give one clear message; one real trial from ../shared/data/tyrex checks physical
sense (gyroscope against the truth's rates, gravity against its vertical, the field
against magnetic north) and two trials of different days check that the room they
find is the same room.
"""

from __future__ import annotations

import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest
import scipy.io
from click.testing import CliRunner
from scipy.spatial.transform import Rotation

from laban.cli import main
from laban.evaluation.broad_run import evaluate_estimators, laban_estimator
from laban.evaluation.trial import Trial
from laban.evaluation.tyrex import TYREX_TITLE, load_tyrex
from laban.logfile import LogError, LogWarning, read_log
from laban.tyrex import FrameCheckError, import_tyrex, read_catalogue
from laban.tyrex.catalogue import BENCHMARK_CODE
from tyrex_synthetic import GYRO_BIAS, HARD, PHONE_BIAS_ERROR, Synthetic, write_trial

REPEATED_STAMP = "repeats or goes backwards"


def angle_deg(a: Rotation, b: Rotation) -> np.ndarray:
    return np.asarray(np.degrees((a * b.inv()).magnitude()))


def quiet_import(folder: Path, **options: object) -> object:
    """import_tyrex on a synthetic trial, which has exactly one repeated time stamp."""
    with pytest.warns(LogWarning, match=REPEATED_STAMP):
        return import_tyrex(folder, **options)  # type: ignore[arg-type]


def recorded(folder: Path, **options: object) -> tuple[object, str]:
    """import_tyrex and every warning it gave, joined."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = import_tyrex(folder, **options)  # type: ignore[arg-type]
    assert all(issubclass(w.category, LogWarning) for w in caught)
    return result, "\n".join(str(w.message) for w in caught)


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory: pytest.TempPathFactory) -> Synthetic:
    return write_trial(tmp_path_factory.mktemp("tyrex"))


@pytest.fixture(scope="module")
def imported(synthetic: Synthetic) -> object:
    return quiet_import(synthetic.folder)


# --- the synthetic trial: what the import must recover -----------------------------------------------


def test_recovers_the_constant_rotations_and_the_time_offset(synthetic, imported):
    # C from noise-level gyroscope errors over 2000+ intervals: well under a tenth of a degree.
    assert angle_deg(imported.phone_to_body.rotation, synthetic.phone_to_body) < 0.05
    room_to_nwu = imported.room_heading.rotation * imported.room_tilt.rotation
    # E: the tilt from the mean specific force (the walking accelerations average out over 40 s) and
    # the heading from the calibrated field (the fit leaves a few tenths of a percent of soft iron).
    assert angle_deg(room_to_nwu, synthetic.room_to_nwu) < 0.3
    assert imported.room_heading.room_x_heading_deg == pytest.approx(synthetic.room_x_heading_deg, abs=0.3)
    # The time check finds the true offset to within a frame interval's fraction.
    assert imported.time_check.best_offset_s == pytest.approx(synthetic.offset, abs=0.002)
    assert imported.time_offset_s == synthetic.offset


def test_the_truth_it_writes_is_the_known_orientation(synthetic, imported):
    log = imported.log
    seen = np.all(np.isfinite(log.truth), axis=1)
    errors = angle_deg(Rotation.from_quat(log.truth[seen], scalar_first=True), synthetic.orientation(log.t[seen]))
    # C, E (tenths of a degree) and slerp between 60 Hz frames (second order in the rates).
    assert np.sqrt(np.mean(errors**2)) < 0.3 and errors.max() < 0.5
    assert np.all(log.truth[seen, 0] >= 0)
    # Empty outside the capture (40 s from motion-capture time 0) and where the body was not tracked
    # at either neighbouring frame.
    mocap = log.t + synthetic.offset
    period = 1 / 60
    outside = (mocap < 0) | (mocap > 40 - period)
    untracked = (mocap > synthetic.untracked_s[0] - period) & (mocap < synthetic.untracked_s[1] + period)
    np.testing.assert_array_equal(~seen, outside | untracked)


def test_movement_counts_what_the_authors_score(synthetic, imported):
    log = imported.log
    movement = log.extra["movement"] > 0
    mocap = log.t + synthetic.offset
    seen = np.all(np.isfinite(log.truth), axis=1)
    assert not movement[~seen].any()
    start, end = synthetic.excluded_s
    assert not movement[(mocap >= start - 1 / 60) & (mocap <= end + 1 / 60)].any()
    assert not movement[(mocap < 0) | (mocap > 120)].any()
    expected = seen & ~((mocap > start - 1 / 60) & (mocap < end + 1 / 60))
    np.testing.assert_array_equal(movement, expected)
    assert log.meta["excluded_intervals_s"] == "30-31"


def test_rows_timing_and_calibration(synthetic, imported):
    log = imported.log
    raw = np.loadtxt(synthetic.folder / "gyroscope.txt")
    stamps = np.unique(raw[:, 0])  # the repeated stamp dropped, counted
    inside = stamps[(stamps >= log.t[0]) & (stamps <= log.t[-1])]
    np.testing.assert_array_equal(log.t, inside)
    assert log.meta["dropped_samples"].startswith("gyroscope.txt 1,")
    # The gyroscope keeps its real times; the own calibration removes the true bias to noise level
    # (0.002 rad/s noise averaged over a 10 s still recording).
    keep = np.isin(raw[:, 0], log.t)
    first = np.unique(raw[keep, 0], return_index=True)[1]
    residual = log.gyr - (raw[keep][first, 1:4] - GYRO_BIAS)
    assert np.abs(residual.mean(axis=0)).max() < 2e-4
    # The accelerometer (own clock, 1.1 ms later) is interpolated onto the rows.
    accel = np.loadtxt(synthetic.folder / "accelerometer.txt")
    np.testing.assert_allclose(log.acc[:, 2], np.interp(log.t, accel[:, 0], accel[:, 3]))
    # Each magnetometer sample on the first row at or after it, NaN rows elsewhere.
    mag = np.loadtxt(synthetic.folder / "magnetometer.txt")
    present = np.all(np.isfinite(log.mag), axis=1)
    landed = np.searchsorted(log.t, mag[:, 0])
    landed = landed[(landed < len(log)) & (mag[:, 0] >= log.t[0] - 0.006)]
    np.testing.assert_array_equal(np.flatnonzero(present), np.unique(landed))
    # Calibrated field: hard iron gone, magnitude that of the place (47.06 µT) to the fit's spread.
    norms = np.linalg.norm(log.mag[present], axis=1)
    assert np.median(norms) == pytest.approx(47.06, rel=0.01)
    assert np.abs(np.array(eval(log.meta["mag_hard_iron_ut"])) - HARD).max() < 1.0
    assert log.meta["calibration"].startswith("own: day d1")
    assert log.meta["declination_deg"] == 0.0


def test_a_wrong_file_offset_is_reported_and_gyro_alignment_repairs_it(tmp_path):
    synthetic = write_trial(tmp_path, file_offset_error=0.03)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LogWarning)
        from_file = import_tyrex(synthetic.folder)
        from_gyro = import_tyrex(synthetic.folder, time_offset="gyro")
    assert from_file.time_check.disagreement_ms == pytest.approx(-30.0, abs=2.0)
    # The rotations do not depend on the offset the truth is written with.
    assert angle_deg(from_file.phone_to_body.rotation, from_gyro.phone_to_body.rotation) < 1e-9

    def truth_error(result: object) -> float:
        log = result.log  # type: ignore[attr-defined]
        seen = np.all(np.isfinite(log.truth), axis=1)
        q = Rotation.from_quat(log.truth[seen], scalar_first=True)
        return float(np.sqrt(np.mean(angle_deg(q, synthetic.orientation(log.t[seen])) ** 2)))

    # 30 ms at rates of about 2 rad/s is several degrees; the gyroscope's offset takes it back.
    assert truth_error(from_file) > 2.0
    assert truth_error(from_gyro) < 0.3


def test_perturbed_field_does_not_bias_the_heading(tmp_path):
    synthetic = write_trial(tmp_path, "Synth_Nexus5_Dist_AR", disturbance_ut=25.0)
    result = quiet_import(synthetic.folder)
    heading = result.room_heading
    assert heading.room_x_heading_deg == pytest.approx(synthetic.room_x_heading_deg, abs=0.5)
    assert heading.trusted_percent < 85  # the perturbed samples were left out ...
    assert abs(heading.plain_bias_deg) > 2.0  # ... where a plain mean would have been pulled off


def test_without_calibration_recordings_the_phone_calibration_is_used_with_a_warning(tmp_path):
    synthetic = write_trial(tmp_path)
    for folder in (tmp_path / "android").glob("calib_*"):
        shutil.rmtree(folder)
    result, messages = recorded(synthetic.folder)
    assert "phone's own estimates" in messages and REPEATED_STAMP in messages
    assert result.calibration.kind == "phone"
    raw = np.loadtxt(synthetic.folder / "gyroscope.txt")
    expected = raw[np.searchsorted(raw[:, 0], result.log.t), 1:4] - (GYRO_BIAS + PHONE_BIAS_ERROR)
    np.testing.assert_allclose(result.log.gyr, expected, atol=1e-6)
    assert result.log.meta["calibration"].startswith("phone:")


def test_without_the_authors_list_the_day_comes_from_the_dates(tmp_path):
    synthetic = write_trial(tmp_path, catalogue=False)
    result, messages = recorded(synthetic.folder)
    assert "AttitudeBenchmarks.m: no such file" in messages and "recordings' dates" in messages
    assert result.calibration.day == "d1" and result.log.meta["excluded_intervals_s"].startswith("unknown")


def test_catalogue_and_day_option(synthetic, tmp_path):
    entries = read_catalogue(synthetic.root / BENCHMARK_CODE)
    assert list(entries) == [synthetic.name]  # the commented line is skipped
    entry = entries[synthetic.name]
    assert (entry.day, entry.excluded_s, entry.disturbed, entry.calibration_device) == (
        "d1",
        ((30.0, 31.0),),
        False,
        "Nexus5",
    )
    result, messages = recorded(synthetic.folder, day="d7")  # no such recordings: the phone's, with a warning
    assert result.calibration.kind == "phone" and "the day d7 recordings cannot be used" in messages


# --- bad inputs: one line naming file, line and cause ---------------------------------------------------


def damage(folder: Path, name: str, line: int, text: str) -> None:
    lines = (folder / name).read_text().splitlines(keepends=True)
    lines[line - 1] = text
    (folder / name).write_text("".join(lines))


@pytest.mark.parametrize(
    ("spoil", "message"),
    [
        (lambda f: (f / "magnetometer.txt").unlink(), r"magnetometer.txt: no such file"),
        (
            lambda f: damage(f, "accelerometer.txt", 5, "0.1 0.2 0.3 9.8 7.7\n"),
            r"accelerometer.txt:5: 5 fields where accelerometer.txt has 4",
        ),
        (lambda f: damage(f, "gyroscope.txt", 12, "0.46 0.1 x 0.2 0 0 0\n"), r"gyroscope.txt:12: 'x' is not a number"),
        (
            lambda f: (f / "gyroscope.txt").write_text("0.4 0.1 0.2 0.3\n0.5 0.1 0.2 0.3\n"),
            r"gyroscope.txt:1: 4 fields where gyroscope.txt has 7",
        ),
        (lambda f: (f / "timeAlignment.txt").write_text("soon\n"), r"timeAlignment.txt:1: 'soon' is not a number"),
        (lambda f: (f / "record.properties").unlink(), r"record.properties: no such file"),
    ],
)
def test_bad_phone_files_are_named(tmp_path, spoil, message):
    synthetic = write_trial(tmp_path)
    spoil(synthetic.folder)
    with pytest.raises(LogError, match=message), warnings.catch_warnings():
        warnings.simplefilter("ignore", LogWarning)
        import_tyrex(synthetic.folder)


def test_a_truncated_last_line_is_dropped_with_a_warning(tmp_path):
    synthetic = write_trial(tmp_path)
    path = synthetic.folder / "magnetometer.txt"
    text = path.read_text()
    path.write_text(text[: len(text) - 9])  # cut inside the last line
    lines = text.count("\n")
    result, messages = recorded(synthetic.folder)
    assert f"magnetometer.txt:{lines}: the last line is truncated (no end of line); it was dropped" in messages
    assert result.log.meta["mag_samples"].endswith("outside the rows)")


def test_bad_motion_capture_is_named(tmp_path):
    synthetic = write_trial(tmp_path)
    mat = synthetic.root / "qualisys" / f"{synthetic.name}.mat"
    scipy.io.savemat(mat, {synthetic.name: {"FrameRate": 60.0, "Frames": 10.0}})
    with pytest.raises(LogError, match=r"\.mat: variable Synth_Nexus5_NoDist_AR has no RigidBodies"):
        quiet_import(synthetic.folder)
    mat.write_bytes(b"not a mat file at all")
    with pytest.raises(LogError, match=r"\.mat: not a readable MATLAB v5 file"):
        quiet_import(synthetic.folder)
    mat.unlink()
    with pytest.raises(LogError, match=r"\.mat: no such file"):
        quiet_import(synthetic.folder)


def test_an_android_accelerometer_in_g_is_refused(tmp_path):
    # The frame check runs on every trial: an Android file holding g (as iOS's do) is not m/s².
    synthetic = write_trial(tmp_path)
    path = synthetic.folder / "accelerometer.txt"
    numbers = np.loadtxt(path)
    numbers[:, 1:] /= 9.80665
    path.write_text("".join(" ".join(f"{v:.9g}" for v in row) + "\n" for row in numbers))
    with pytest.raises(
        FrameCheckError, match=r"accelerometer.txt: at rest .* reads 1\.00 m/s², not gravity's 9\.81"
    ) as error:
        quiet_import(synthetic.folder)
    assert "accelerometer.txt as m/s² of specific force" in str(error.value)


# --- the command ------------------------------------------------------------------------------------


def test_command_writes_the_log_and_one_summary_line(synthetic, tmp_path):
    out = tmp_path / "trial.csv"
    result = CliRunner().invoke(main, ["import", "tyrex", str(synthetic.folder), "-o", str(out)])
    assert result.exit_code == 0, result.output
    summary = [line for line in result.output.splitlines() if line.startswith("wrote")]
    assert len(summary) == 1
    for part in (
        "samples at 198.6 Hz",
        "calibration own d1",
        "phone→body",
        "room tilt",
        "magnetic heading 60",
        "time check: gyroscope +0 ms",
    ):
        assert part in summary[0]
    assert REPEATED_STAMP in result.output  # the warning, on its own line
    log = read_log(out)
    assert log.truth is not None and "movement" in log.extra
    assert log.meta["time_offset_s"] == synthetic.offset


def test_command_refuses_to_overwrite_an_input(synthetic):
    target = synthetic.folder / "gyroscope.txt"
    before = target.read_bytes()
    result = CliRunner().invoke(main, ["import", "tyrex", str(synthetic.folder), "-o", str(target)])
    assert result.exit_code == 1
    assert "this output is the input" in result.output and "choose another output name" in result.output
    assert target.read_bytes() == before


# --- the evaluation set -----------------------------------------------------------------------------


def test_load_tyrex_scores_through_the_broad_code_path(synthetic):
    with pytest.warns(LogWarning, match=REPEATED_STAMP):
        trials = load_tyrex(synthetic.root)
    (trial,) = trials
    assert trial.groups == ["all", "NoDist", "AR"] and trial.motion == "AR" and not trial.disturbed
    assert isinstance(trial.dt, np.ndarray) and trial.dt.shape == (trial.samples,)
    np.testing.assert_allclose(trial.dt[1:], np.diff(trial.t))
    assert trial.sample_period == pytest.approx(0.0050354, rel=1e-4)

    def oracle(t: object) -> np.ndarray:
        return np.where(np.isfinite(t.truth), t.truth, [1.0, 0.0, 0.0, 0.0])  # type: ignore[attr-defined]

    report = evaluate_estimators({"truth": oracle, "laban": laban_estimator("laban")}, trials, title=TYREX_TITLE)
    assert report.trials[synthetic.name]["truth"].total < 1e-3
    assert report.groups["all"]["laban"].total < 10.0
    assert report.text().startswith("tyrex")


def test_trial_gives_estimators_one_period_or_one_per_sample():
    arrays = {
        "gyroscope": np.zeros((3, 3)),
        "accelerometer": np.zeros((3, 3)),
        "truth": np.zeros((3, 4)),
        "movement": np.ones(3, dtype=bool),
    }
    even = Trial(name="even", magnetometer=np.zeros((3, 3)), sampling_rate=200.0, **arrays)
    assert even.dt == even.sample_period == 0.005
    uneven = Trial(
        name="uneven",
        magnetometer=np.zeros((3, 3)),
        sampling_rate=200.0,
        sample_periods=np.array([0.005, 0.004, 0.006]),
        **arrays,
    )
    np.testing.assert_array_equal(uneven.dt, [0.005, 0.004, 0.006])
    with pytest.raises(ValueError, match=r"magnetometer must have shape \(3, 3\)"):
        Trial(name="bad", magnetometer=np.zeros((2, 3)), sampling_rate=200.0, **arrays)


# --- real data ----------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def tyrex_root(shared_data: Path) -> Path:
    root = shared_data / "tyrex"
    if not (root / "android").is_dir():
        pytest.skip(f"the tyrex recordings are not in {root}")
    return root


def _real(root: Path, name: str, **options: object) -> object:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LogWarning)  # the calibration's dip check, gaps, saturation
        return import_tyrex(root / "android" / name, **options)  # type: ignore[arg-type]


def test_real_trial_makes_physical_sense(tyrex_root):
    result = _real(tyrex_root, "Guillaume_Nexus5_NoDist_Phoning", time_offset="gyro")
    log = result.log
    seen = np.all(np.isfinite(log.truth), axis=1)
    q = Rotation.from_quat(np.where(seen[:, None], log.truth, [1.0, 0, 0, 0]), scalar_first=True)
    # The gyroscope against the truth's own rates, row to row: what is left is the capture's noise
    # differentiated at 200 Hz, far below the motion.
    pair = seen[:-1] & seen[1:] & (np.diff(log.t) < 0.01)
    rates = (q[:-1].inv() * q[1:]).as_rotvec() / np.diff(log.t)[:, None]
    gyro = 0.5 * (log.gyr[:-1] + log.gyr[1:])
    residual = np.linalg.norm(rates[pair] - gyro[pair], axis=1)
    assert np.sqrt(np.mean(residual**2)) < 0.25 * np.sqrt(np.mean(np.sum(gyro[pair] ** 2, axis=1)))
    # Gravity: where the phone reads about 1 g and barely turns, its specific force, turned by the
    # truth, points up to within what a walker's accelerations tilt it (about 1 m/s², 6°).
    force = q[seen].apply(log.acc[seen])
    quiet = (np.abs(np.linalg.norm(log.acc[seen], axis=1) - 9.81) < 0.3) & (np.linalg.norm(log.gyr[seen], axis=1) < 0.3)
    tilt = np.degrees(np.arccos(force[quiet, 2] / np.linalg.norm(force[quiet], axis=1)))
    assert quiet.sum() > 1000 and np.median(tilt) < 5.0
    # A NoDist trial: the field turned by the truth points to magnetic north and down.
    field = q[seen].apply(log.mag[seen])
    field = field[np.all(np.isfinite(field), axis=1)]
    heading = np.degrees(np.arctan2(-field[:, 1], field[:, 0]))
    assert abs(np.median(heading)) < 2.0 and np.subtract(*np.percentile(heading, [75, 25])) < 10.0
    dip = np.degrees(np.arctan2(-field[:, 2], np.hypot(field[:, 0], field[:, 1])))
    assert 50.0 < np.median(dip) < 66.0  # Grenoble's 61° give or take an indoor field


def test_two_days_find_the_same_room(tyrex_root):
    # The room does not move between days: two trials of other days, motions and calibrations.
    first = _real(tyrex_root, "Guillaume_Nexus5_NoDist_Texting")  # day d2
    second = _real(tyrex_root, "Guillaume_Nexus5_Dist_Phoning")  # day d3, perturbed field
    assert first.calibration.day == "d2" and second.calibration.day == "d3"
    assert abs(first.room_heading.room_x_heading_deg - second.room_heading.room_x_heading_deg) < 3.0
    assert angle_deg(first.room_tilt.rotation, second.room_tilt.rotation) < 0.5
    # timeAlignment.txt was found by the authors in 10 ms steps from the acceleration's norm.
    for result in (first, second):
        assert abs(result.time_check.disagreement_ms) < 50.0
        assert result.time_check.correlation_best > 0.9


def test_real_catalogue_lists_every_shared_trial(tyrex_root):
    entries = read_catalogue(tyrex_root / BENCHMARK_CODE)
    shared = [f.name for f in (tyrex_root / "android").iterdir() if not f.name.startswith("calib_")]
    assert all(name in entries for name in shared)
    assert entries["Guillaume_Nexus5_Dist_Swinging"].excluded_s == ((59.7, 60.5), (73.1, 73.5))
    assert entries["Guillaume_Nexus5_NoDist_RunningHand"].day == "d4"
    assert len({e.person for e in entries.values()}) == 3


def test_phone_calibrated_files_are_the_raw_files_minus_the_estimates(tyrex_root):
    # Why the phone's columns 5-7 stand for its calibrated files.
    folder = tyrex_root / "android" / "Guillaume_Nexus5_NoDist_Texting"
    for raw_name, calibrated_name, tolerance in (
        ("gyroscope", "gyroscope-calibrated", 1e-5),
        ("magnetometer", "magnetometer-calibrated", 5e-3),
    ):
        raw = np.loadtxt(folder / f"{raw_name}.txt")
        calibrated = np.loadtxt(folder / f"{calibrated_name}.txt")
        _, left, right = np.intersect1d(raw[:, 0], calibrated[:, 0], return_indices=True)
        assert len(left) > 0.99 * min(len(raw), len(calibrated))
        np.testing.assert_allclose(raw[left, 1:4] - raw[left, 4:7], calibrated[right, 1:4], atol=tolerance)
