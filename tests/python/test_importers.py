"""Importers of the three public recordings: units, frames and sample placement,
checked against physics (gravity up, the field pointing north and down)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from laban import importers
from laban.logfile import LogError, read_log, write_log


def test_broad_truth_is_turned_into_north_west_up(test_data, tmp_path):
    path = test_data / "broad" / "01_undisturbed_slow_rotation_A.mat"
    log = importers.import_broad(path)
    assert log.meta["rate_hz"] == pytest.approx(285.714, abs=1e-3)
    assert "movement" in log.extra and set(np.unique(log.extra["movement"])) <= {0.0, 1.0}
    seen = np.all(np.isfinite(log.truth), axis=1)
    assert 0 < (~seen).sum() < 0.01 * len(log)  # markers not seen: NaN truth rows kept
    body_to_nwu = Rotation.from_quat(log.truth[seen], scalar_first=True)
    # Independent conversion by scipy: R_NWU = Rz(-90°) R_ENU.
    from scipy.io import loadmat

    q_enu = loadmat(path)["opt_quat"][seen]
    expected = Rotation.from_euler("z", -90, degrees=True) * Rotation.from_quat(q_enu, scalar_first=True)
    assert np.degrees((expected.inv() * body_to_nwu).magnitude()).max() < 1e-4
    # Physics: gravity points up, the field north and down (Berlin: dip about 68°).
    up = body_to_nwu.apply(log.acc[seen]).mean(axis=0)
    np.testing.assert_allclose(up, [0, 0, 9.81], atol=0.05)
    field = body_to_nwu.apply(log.mag[seen]).mean(axis=0)
    assert abs(np.degrees(np.arctan2(-field[1], field[0]))) < 15.0
    assert 60.0 < np.degrees(np.arctan2(-field[2], np.hypot(field[0], field[1]))) < 75.0
    write_log(tmp_path / "broad.csv", log)
    back = read_log(tmp_path / "broad.csv")
    np.testing.assert_array_equal(np.isnan(back.truth), np.isnan(log.truth))


def test_fusion_csv_units(test_data):
    log = importers.import_fusion_csv(test_data / "fusion-example" / "sensor_data.csv")
    assert len(log) == 1000
    still = slice(0, 200)
    assert np.linalg.norm(log.acc[still], axis=1).mean() == pytest.approx(9.8, abs=0.15)  # g -> m/s²
    assert np.abs(log.gyr[still]).max() < np.radians(5)  # °/s -> rad/s
    assert 20 < np.linalg.norm(log.mag, axis=1).mean() < 80  # µT
    assert log.meta["rate_hz"] == pytest.approx(100, rel=0.05)


def test_sunsided_units_sign_flip_and_magnetometer_rows(test_data):
    folder = test_data / "mpu6050-hmc5883l" / "set-1" / "unmoved-x-pointing-forward"
    log = importers.import_sunsided(folder)
    import h5py

    with h5py.File(folder / "mpu6050_accelerometer.mat") as handle:
        raw = handle["accelBuffer"][()]
    np.testing.assert_allclose(log.acc[:, 0], -raw[1, : len(log)] * 9.80665)  # X negated, g -> m/s²
    np.testing.assert_allclose(log.acc[:, 2], raw[3, : len(log)] * 9.80665)
    assert log.t[0] == 0.0 and np.all(np.diff(log.t) > 0)
    present = np.all(np.isfinite(log.mag), axis=1)
    with h5py.File(folder / "hmc5883l_compass.mat") as handle:
        compass = handle["compassBuffer"][()]
    assert 0.9 * compass.shape[1] < present.sum() <= compass.shape[1]
    assert 20 < np.linalg.norm(log.mag[present], axis=1).mean() < 80  # gauss -> µT
    assert "temp" in log.extra


def test_importers_name_bad_input(tmp_path):
    with pytest.raises(LogError, match="no such file"):
        importers.import_broad(tmp_path / "missing.mat")
    not_broad = tmp_path / "other.csv"
    not_broad.write_text("a,b\n1,2\n")
    with pytest.raises(LogError, match="the header must be Time"):
        importers.import_fusion_csv(not_broad)
    with pytest.raises(LogError, match="not a folder"):
        importers.import_sunsided(tmp_path / "nowhere")
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(LogError, match="no such file"):
        importers.import_sunsided(empty)
