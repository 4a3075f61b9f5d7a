"""`laban import tyrex` on the benchmark's iOS trials, and the frame check every trial
passes.

A synthetic iOS trial in the exact format of the authors' loadiOSDataset.m
(tests/python/tyrex_synthetic_ios.py: time stamps since boot and description.txt's
BootTime, the accelerometer in g with Apple's sign, raw gyroscope and magnetometer,
iOS's calibrated field) with a known motion, phone → rigid-body rotation C, room →
Earth rotation E and time offset checks that the import recovers each, writes the
truth of the known orientation and reads +g upward; sensors that do not read as the
importer takes them are refused; bad inputs give one clear line. One real Nexus 5
trial, rewritten as the iOS recorder would have written it, imports to the same log
as through the Android reader (no real iOS trial is available here).
"""

from __future__ import annotations

import shutil
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from scipy.spatial.transform import Rotation

from laban.cli import main
from laban.evaluation.broad_run import evaluate_estimators, laban_estimator
from laban.evaluation.tyrex import TYREX_TITLE, load_tyrex
from laban.logfile import LogError, LogWarning, read_log
from laban.tyrex import FrameCheckError, import_tyrex, recording_platform
from laban.tyrex.catalogue import BENCHMARK_CODE
from tyrex_synthetic import FIELD_NWU, GRAVITY, Synthetic, linear_acceleration, write_trial
from tyrex_synthetic_ios import BOOT_S, GYRO_BIAS, STANDARD_GRAVITY, rates, write_ios_trial

#: The true inclination of the synthetic field (tyrex_synthetic.DIP_DEG) and the room's true tilt.
DIP_DEG = 61.05


def angle_deg(a: Rotation, b: Rotation) -> np.ndarray:
    return np.asarray(np.degrees((a * b.inv()).magnitude()))


def quiet(folder: Path, **options: object) -> object:
    """import_tyrex, any warning an error (the synthetic iOS trial gives none)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return import_tyrex(folder, **options)  # type: ignore[arg-type]


def table(path: Path) -> np.ndarray:
    return np.loadtxt(path, ndmin=2)


def rewrite(path: Path, change: Callable[[np.ndarray], np.ndarray], accuracy: bool = False) -> None:
    """Rewrites a sensor file's value columns (not the time stamps) in the recorder's format."""
    numbers = table(path)
    values = change(numbers[:, 1:4])
    lines = [" ".join(f"{v:.4f}" for v in (row[0], *new)) for row, new in zip(numbers, values, strict=True)]
    if accuracy:
        lines = [f"{line} {int(row[4])}" for line, row in zip(lines, numbers, strict=True)]
    path.write_text("".join(f"{line}\n" for line in lines))


@pytest.fixture(scope="module")
def pristine(tmp_path_factory: pytest.TempPathFactory) -> Synthetic:
    return write_ios_trial(tmp_path_factory.mktemp("tyrex-ios"))


@pytest.fixture(scope="module")
def imported(pristine: Synthetic) -> object:
    return quiet(pristine.folder)


@pytest.fixture
def spoiled(pristine: Synthetic, tmp_path: Path) -> Synthetic:
    """A copy of the synthetic root to damage."""
    root = tmp_path / "copy"
    shutil.copytree(pristine.root, root)
    return Synthetic(
        root,
        pristine.name,
        root / "ios" / pristine.name,
        pristine.offset,
        pristine.phone_to_body,
        pristine.room_to_nwu,
        pristine.room_x_heading_deg,
        pristine.untracked_s,
        pristine.excluded_s,
    )


# --- what the import must recover ----------------------------------------------------------------------


def test_recovers_the_rotations_and_the_time_offset(pristine, imported):
    assert recording_platform(pristine.folder) == "ios"
    assert angle_deg(imported.phone_to_body.rotation, pristine.phone_to_body) < 0.05
    room_to_nwu = imported.room_heading.rotation * imported.room_tilt.rotation
    assert angle_deg(room_to_nwu, pristine.room_to_nwu) < 0.3
    assert imported.room_heading.room_x_heading_deg == pytest.approx(pristine.room_x_heading_deg, abs=0.3)
    # The time base is t - BootTime: the gyroscope's rates meet the capture's at the true offset.
    assert imported.time_check.best_offset_s == pytest.approx(pristine.offset, abs=0.002)
    assert imported.time_offset_s == pristine.offset
    assert imported.calibration.kind == "own" and imported.calibration.day == "d3"
    assert "calib_mag_iPhone5_d3" in imported.calibration.description


def test_the_truth_it_writes_is_the_known_orientation(pristine, imported):
    log = imported.log
    seen = np.all(np.isfinite(log.truth), axis=1)
    errors = angle_deg(Rotation.from_quat(log.truth[seen], scalar_first=True), pristine.orientation(log.t[seen]))
    assert np.sqrt(np.mean(errors**2)) < 0.3 and errors.max() < 0.5
    mocap = log.t + pristine.offset
    period = 1 / 60
    outside = (mocap < 0) | (mocap > 40 - period)
    untracked = (mocap > pristine.untracked_s[0] - period) & (mocap < pristine.untracked_s[1] + period)
    np.testing.assert_array_equal(~seen, outside | untracked)
    start, end = pristine.excluded_s
    assert not (log.extra["movement"][(mocap >= start) & (mocap <= end)] > 0).any()


def test_units_signs_and_time_base(pristine, imported):
    log = imported.log
    folder = pristine.folder
    # Rows: the gyroscope's time stamps minus BootTime, inside the accelerometer's span.
    gyro = table(folder / "gyroscope.txt")
    accel = table(folder / "accelerometer.txt")
    stamps = gyro[:, 0] - BOOT_S
    inside = (gyro[:, 0] >= accel[0, 0]) & (gyro[:, 0] <= accel[-1, 0])
    np.testing.assert_allclose(log.t, stamps[inside], atol=1e-9)
    assert 0.0 < log.t[0] < 0.05  # the recording starts at BootTime
    # The accelerometer: -9.80665 × the file's g, interpolated onto the rows ...
    expected = np.column_stack([np.interp(log.t, accel[:, 0] - BOOT_S, accel[:, k]) for k in (1, 2, 3)])
    np.testing.assert_allclose(log.acc, -STANDARD_GRAVITY * expected, atol=1e-9)
    # ... which is the specific force: +g upward once turned by the true orientation.
    up = pristine.orientation(log.t).apply(log.acc) - linear_acceleration(log.t)
    still = log.t < 2.0
    np.testing.assert_allclose(np.median(up[still], axis=0), [0.0, 0.0, GRAVITY], atol=0.02)
    assert np.sqrt(np.mean(np.sum((up - [0.0, 0.0, GRAVITY]) ** 2, axis=1))) < 0.15  # noise and interpolation
    # The gyroscope in rad/s, its bias removed by the day's still recording.
    residual = log.gyr - rates(pristine.orientation, log.t)
    assert np.abs(residual.mean(axis=0)).max() < 3e-4
    np.testing.assert_allclose(imported.calibration.gyroscope_bias, GYRO_BIAS, atol=3e-4)
    # The magnetometer in µT, hard and soft iron removed: the known field once turned into NWU.
    has = np.all(np.isfinite(log.mag), axis=1)
    sampled = table(folder / "magnetometer.txt")[:, 0] - BOOT_S  # each row holds the latest sample before it
    latest = np.searchsorted(sampled, log.t[has], side="right") - 1
    field = pristine.orientation(sampled[latest]).apply(log.mag[has])
    assert np.median(np.linalg.norm(field - FIELD_NWU, axis=1)) < 1.0
    meta = log.meta
    assert meta["platform"] == "ios" and "BootTime 51873.2216 s" in meta["phone_clock"]
    assert "-9.80665" in meta["phone_units"] and meta["device"].startswith("Apple iPhone5")


def test_the_frame_check_passes_with_the_known_figures(pristine, imported):
    check = imported.frame_check
    assert check.passed and not check.unchecked
    assert check.gravity_at_rest_ms2 == pytest.approx(GRAVITY, abs=0.02)
    assert check.dip_at_rest_deg == pytest.approx(DIP_DEG, abs=0.5)
    true_tilt = np.degrees(np.linalg.norm(np.radians([-0.25, 0.4])))  # tyrex_synthetic_ios.ROOM_TO_NWU's tilt
    assert check.room_tilt_deg == pytest.approx(true_tilt, abs=0.1)
    assert check.room_dip_deg == pytest.approx(DIP_DEG, abs=0.5)
    assert check.gyro_residual < 0.05  # noise only
    assert imported.log.meta["frame_check"].endswith("passed")


def test_the_phone_calibration_is_ios_calibrated_field_and_the_raw_gyroscope(pristine):
    result = quiet(pristine.folder, phone_calibration_only=True)
    log = result.log
    assert result.calibration.kind == "phone" and "magnetometer-calibrated.txt" in result.calibration.description
    gyro = table(pristine.folder / "gyroscope.txt")
    rows = np.searchsorted(gyro[:, 0] - BOOT_S, log.t - 1e-7)
    np.testing.assert_allclose(log.gyr, gyro[rows, 1:4], atol=1e-9)  # iOS records no bias estimate
    calibrated = table(pristine.folder / "magnetometer-calibrated.txt")
    has = np.flatnonzero(np.all(np.isfinite(log.mag), axis=1))
    # Each row with a field holds the latest calibrated sample at or before it.
    latest = np.searchsorted(calibrated[:, 0] - BOOT_S, log.t[has] + 1e-7) - 1
    np.testing.assert_allclose(log.mag[has], calibrated[latest, 1:4], atol=1e-9)
    assert result.log.meta["phone_mag_calibration"].startswith("magnetometer-calibrated.txt")


def test_uncalibrated_ios_fields_are_left_out(spoiled):
    path = spoiled.folder / "magnetometer-calibrated.txt"
    lines = path.read_text().splitlines(keepends=True)
    lines[3] = lines[3].rsplit(" ", 1)[0] + " -1\n"
    path.write_text("".join(lines))
    result = quiet(spoiled.folder, phone_calibration_only=True)
    assert "1 uncalibrated sample (accuracy -1) left out" in result.log.meta["phone_mag_calibration"]


def test_without_any_magnetometer_calibration_the_trial_is_refused(spoiled):
    (spoiled.folder / "magnetometer-calibrated.txt").unlink()
    with pytest.raises(LogError, match=r"no calibration of the magnetometer: the phone's own is none: no magnetom"):
        quiet(spoiled.folder, phone_calibration_only=True)


# --- the frame check refuses sensors that do not read as the importer takes them -----------------------


@pytest.mark.parametrize(
    ("spoil", "options", "message"),
    [
        # The accelerometer with the specific force's sign (as Android's), not Apple's.
        (
            lambda f: rewrite(f / "accelerometer.txt", np.negative),
            {},
            r"accelerometer.txt against magnetometer.txt: at rest the field dips -6\d\.\d° below the plane across the "
            r"specific force.*does not read \+g upward",
        ),
        # The accelerometer in m/s², not g.
        (
            lambda f: rewrite(f / "accelerometer.txt", lambda v: v * STANDARD_GRAVITY),
            {},
            r"accelerometer.txt: at rest \(\d+ rows turning slower than 0.5 rad/s\) it reads 96\.\d\d m/s², not "
            r"gravity's 9\.81 m/s²",
        ),
        # A gyroscope with its sign flipped: no rotation turns it onto the rigid body's rates.
        (
            lambda f: rewrite(f / "gyroscope.txt", np.negative),
            {},
            r"gyroscope.txt against the motion capture: the best rotation of its rates onto the rigid body's leaves",
        ),
        # iOS's calibrated field with its sign flipped: it points up where the field dips down.
        (
            lambda f: rewrite(f / "magnetometer-calibrated.txt", np.negative, accuracy=True),
            {"phone_calibration_only": True},
            r"magnetometer.txt against the motion capture: the field, turned into the levelled room by the truth, "
            r"dips -6\d\.\d°",
        ),
    ],
)
def test_the_frame_check_refuses_the_trial(spoiled, spoil, options, message):
    spoil(spoiled.folder)
    with pytest.raises(FrameCheckError, match=message) as error, warnings.catch_warnings():
        warnings.simplefilter("ignore", LogWarning)
        import_tyrex(spoiled.folder, **options)
    text = str(error.value)
    assert "\n" not in text and "the trial is refused" in text and "loadiOSDataset.m" in text


# --- bad inputs: one line naming file, line and cause ---------------------------------------------------


def damage(folder: Path, name: str, line: int, values: str) -> None:
    """Replaces what follows the time stamp on one line (which keeps its stamp)."""
    lines = (folder / name).read_text().splitlines(keepends=True)
    lines[line - 1] = f"{lines[line - 1].split()[0]} {values}\n"
    (folder / name).write_text("".join(lines))


@pytest.mark.parametrize(
    ("spoil", "message"),
    [
        (lambda f: (f / "description.txt").unlink(), r"description.txt: no such file \(the iOS recorder's file"),
        (lambda f: (f / "description.txt").write_text("[Time]\nStart = 1"), r"description.txt: no BootTime"),
        (
            lambda f: (f / "description.txt").write_text("[Time]\nBootTime = soon"),
            r"description.txt: BootTime 'soon' is not a number of seconds",
        ),
        (lambda f: (f / "description.txt").write_text("BootTime = 1"), r"description.txt:1: not an INI file"),
        (lambda f: (f / "gyroscope.txt").unlink(), r"gyroscope.txt: no such file \(expected t s since boot"),
        (
            lambda f: damage(f, "gyroscope.txt", 1, "-0.0170 0.0094 0.0057 0.0 0.0 0.0"),
            r"gyroscope.txt:1: 7 fields where gyroscope.txt has 4 \(t s since boot, x y z rad/s",
        ),
        (
            lambda f: damage(f, "accelerometer.txt", 40, "-0.01"),
            r"accelerometer.txt:40: 2 fields where accelerometer.txt has 4 \(t s since boot, x y z g with Apple's sign",
        ),
        (lambda f: damage(f, "magnetometer.txt", 7, "1.0 x 2.0"), r"magnetometer.txt:7: 'x' is not a number"),
        (
            lambda f: damage(f, "magnetometer-calibrated.txt", 9, "1.0 2.0 3.0"),
            r"magnetometer-calibrated.txt:9: 4 fields where magnetometer-calibrated.txt has 5",
        ),
        (
            lambda f: damage(f, "magnetometer-calibrated.txt", 9, "1.0 2.0 3.0 7"),
            r"magnetometer-calibrated.txt: the calibration accuracy 7 at t = 51873\.\d{4} s is not one of -1, 0, 1, 2",
        ),
        (
            lambda f: (f / "record.properties").write_text("[Device]\nModel = Nexus 5\n"),
            r"both record.properties \(the Android recorder's\) and description.txt",
        ),
        (
            lambda f: (f / "description.txt").write_text("[Time]\nBootTime = 0.0"),
            r"only 0 % of the phone's rows .*description.txt's BootTime 0\.0000 s\) fall inside the motion capture",
        ),
    ],
)
def test_bad_ios_files_are_named(spoiled, spoil, message):
    spoil(spoiled.folder)
    with pytest.raises(LogError, match=message) as error, warnings.catch_warnings():
        warnings.simplefilter("ignore", LogWarning)
        import_tyrex(spoiled.folder)
    assert "\n" not in str(error.value)


def test_ios_files_under_an_android_name_are_refused(spoiled):
    android = spoiled.root / "android" / "Synth_Nexus5_NoDist_AR"
    shutil.copytree(spoiled.folder, android)
    with pytest.raises(LogError, match=r"says an Android recording, but it holds description.txt, the iOS recorder's"):
        import_tyrex(android)


def test_a_truncated_last_line_is_dropped_with_a_warning(spoiled, imported):
    path = spoiled.folder / "gyroscope.txt"
    text = path.read_text()
    path.write_text(text[: len(text) - 12])  # cut inside the last line
    with pytest.warns(LogWarning, match=rf"gyroscope.txt:{text.count(chr(10))}: the last line is truncated"):
        result = import_tyrex(spoiled.folder)
    cut = float(text.splitlines()[-1].split()[0]) - BOOT_S
    full = imported.log.t
    np.testing.assert_array_equal(result.log.t, full[full < cut - 1e-6])  # every complete line kept


# --- the command and the evaluation set -----------------------------------------------------------------


def test_command_imports_an_ios_trial(pristine, tmp_path):
    out = tmp_path / "ios.csv"
    result = CliRunner().invoke(main, ["import", "tyrex", str(pristine.folder), "-o", str(out)])
    assert result.exit_code == 0, result.output
    (summary,) = [line for line in result.output.splitlines() if line.startswith("wrote")]
    assert "samples at 100.0 Hz" in summary and "calibration own d3" in summary
    log = read_log(out)
    assert log.meta["platform"] == "ios" and log.truth is not None


def test_load_tyrex_reads_both_platforms(spoiled):
    write_trial(spoiled.root)  # an Android trial beside the iOS one
    with pytest.warns(LogWarning, match="repeats or goes backwards"):  # the Android trial's repeated stamp
        trials = load_tyrex(spoiled.root)
    assert [(t.name, t.device) for t in trials] == [
        ("Synth_Nexus5_NoDist_AR", "Nexus5"),
        ("Synth_iPhone5_NoDist_AR", "iPhone5"),
    ]
    ios = trials[1]
    assert ios.groups == ["all", "NoDist", "AR"] and ios.sample_period == pytest.approx(0.01, rel=1e-3)

    def oracle(t: object) -> np.ndarray:
        return np.where(np.isfinite(t.truth), t.truth, [1.0, 0.0, 0.0, 0.0])  # type: ignore[attr-defined]

    report = evaluate_estimators({"truth": oracle, "laban": laban_estimator("laban")}, trials, title=TYREX_TITLE)
    assert report.trials[ios.name]["truth"].total < 1e-3
    assert np.isfinite(report.trials[ios.name]["laban"].total)


# --- a real trial, rewritten as the iOS recorder writes ------------------------------------------------


REAL = "Guillaume_Nexus5_NoDist_Texting"  # day d2
AS_IOS = "Guillaume_iPhone5_NoDist_Texting"


def as_ios(source: Path, target: Path, boot: float) -> None:
    """An Android recording rewritten in the iOS format: stamps since boot, the
    accelerometer in g with Apple's sign, 4-column raw gyroscope and magnetometer, the
    phone's calibrated field with accuracy 2, description.txt."""
    target.mkdir(parents=True)

    def write(name: str, numbers: np.ndarray, accuracy: bool = False) -> None:
        lines = [" ".join(f"{v:.4f}" for v in row) + (" 2" if accuracy else "") for row in numbers]
        (target / name).write_text("".join(f"{line}\n" for line in lines))

    gyro = table(source / "gyroscope.txt")
    accel = table(source / "accelerometer.txt")
    mag = table(source / "magnetometer.txt")
    write("gyroscope.txt", np.column_stack([gyro[:, 0] + boot, gyro[:, 1:4]]))
    write("accelerometer.txt", np.column_stack([accel[:, 0] + boot, -accel[:, 1:4] / STANDARD_GRAVITY]))
    write("magnetometer.txt", np.column_stack([mag[:, 0] + boot, mag[:, 1:4]]))
    write("magnetometer-calibrated.txt", np.column_stack([mag[:, 0] + boot, mag[:, 1:4] - mag[:, 4:7]]), True)
    (target / "description.txt").write_text(f"[Time]\nBootTime = {boot:.4f}")
    if (source / "timeAlignment.txt").is_file():
        shutil.copy(source / "timeAlignment.txt", target / "timeAlignment.txt")


@pytest.fixture(scope="module")
def tyrex_root(shared_data: Path) -> Path:
    root = shared_data / "tyrex"
    if not (root / "android" / REAL).is_dir():
        pytest.skip(f"the tyrex recordings are not in {root}")
    return root


@pytest.fixture(scope="module")
def real_as_ios(tyrex_root: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("real-ios")
    android = tyrex_root / "android"
    as_ios(android / REAL, root / "ios" / AS_IOS, boot=183207.5519)
    for kind in ("gyr", "mag"):
        as_ios(android / f"calib_{kind}_Nexus5_d2", root / "ios" / f"calib_{kind}_iPhone5_d2", boot=180311.0274)
    (root / "qualisys").mkdir()
    (root / "qualisys" / f"{AS_IOS}.mat").symlink_to(tyrex_root / "qualisys" / f"{REAL}.mat")
    code = root / BENCHMARK_CODE
    code.parent.mkdir(parents=True)
    entry = (tyrex_root / BENCHMARK_CODE).read_text().splitlines()
    (line,) = [line for line in entry if f"'{REAL}'" in line]
    code.write_text(line.replace(REAL, AS_IOS).replace("'Nexus5'", "'iPhone5'").replace("'N5d2'", "'i5d2'") + "\n")
    return root / "ios" / AS_IOS


def _real(folder: Path) -> object:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LogWarning)  # the calibration's dip check
        return import_tyrex(folder)


def test_a_real_trial_through_the_ios_reader_gives_the_android_readers_log(tyrex_root, real_as_ios):
    android, ios = _real(tyrex_root / "android" / REAL), _real(real_as_ios)
    a, b = android.log, ios.log  # type: ignore[attr-defined]
    assert len(a) == len(b)
    np.testing.assert_allclose(b.t, a.t, atol=1e-4)  # the iOS recorder's "%.4f"
    np.testing.assert_allclose(b.acc, a.acc, atol=1e-3)  # 1e-4 g
    np.testing.assert_allclose(b.gyr, a.gyr, atol=2e-4)
    # A field sample within 0.1 ms of a row may move to the next row with the rounding: a handful.
    with_a, with_b = np.all(np.isfinite(a.mag), axis=1), np.all(np.isfinite(b.mag), axis=1)
    assert np.count_nonzero(with_a != with_b) < 1e-3 * len(a)
    both = with_a & with_b
    np.testing.assert_allclose(b.mag[both], a.mag[both], atol=0.02)
    seen = np.all(np.isfinite(a.truth), axis=1)
    np.testing.assert_array_equal(np.all(np.isfinite(b.truth), axis=1), seen)
    q = Rotation.from_quat(a.truth[seen], scalar_first=True)
    assert angle_deg(Rotation.from_quat(b.truth[seen], scalar_first=True), q).max() < 0.05
    assert ios.frame_check.passed and b.meta["platform"] == "ios"  # type: ignore[attr-defined]


def test_a_real_trial_with_the_accelerometers_sign_unflipped_is_refused(real_as_ios, tmp_path):
    # A recorder that wrote the specific force where Apple's CMAccelerometerData has its negative.
    root = tmp_path / "root"
    shutil.copytree(real_as_ios.parents[1], root, symlinks=True)
    folder = root / "ios" / AS_IOS
    rewrite(folder / "accelerometer.txt", np.negative)
    with pytest.raises(FrameCheckError, match=r"at rest the field dips -\d\d\.\d° below the plane across"):
        _real(folder)
