"""Property-based tests (hypothesis, bounded examples) over the log reader, the
calibration-file reader, the Fusion importer and the command line's options: no
traceback, no silent NaN or inf, and no input file changed (issue 11)."""

from __future__ import annotations

import json
import math
import shutil
import tempfile
import warnings
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from laban import twin
from laban.calibration import Calibration, CalibrationError
from laban.cli import main
from laban.importers import FUSION_COLUMNS, import_fusion_csv
from laban.logfile import ACCEL, GYRO, MAG, SAMPLE_LIMITS, LogError, read_log

BOUNDED = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])

#: Cells a damaged or hand-edited file holds.
cells = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.sampled_from(["", "nan", "NaN", "inf", "-inf", "Infinity", "1e30", "-1e309", "0x10", "1,2", " ", "abc", "1e"]),
    st.text(alphabet=st.characters(codec="utf-8", exclude_characters="\n\r,"), max_size=8),
)


@pytest.fixture(scope="module")
def log_text(tmp_path_factory: pytest.TempPathFactory) -> str:
    path = tmp_path_factory.mktemp("p") / "tour.csv"
    twin.simulate("tour", 1.0, 100.0, 2).write(path)
    return path.read_text()


def _replace_cell(text: str, row: int, column: int, cell: str) -> str:
    lines = text.split("\n")
    header = next(i for i, line in enumerate(lines) if not line.startswith("#"))
    fields = lines[header + 1 + row].split(",")
    fields[column % len(fields)] = cell
    lines[header + 1 + row] = ",".join(fields)
    return "\n".join(lines)


@BOUNDED
@given(row=st.integers(0, 90), column=st.integers(0, 20), cell=cells)
def test_the_reader_refuses_or_returns_only_sane_values(log_text: str, row: int, column: int, cell: str):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "log.csv"
        path.write_text(_replace_cell(log_text, row, column, cell))
        try:
            log = read_log(path)
        except LogError as error:
            assert str(error).startswith(str(path)), error  # names the file (and the line)
            return
    assert np.all(np.isfinite(log.t)) and np.all(np.isfinite(log.acc)) and np.all(np.isfinite(log.gyr))
    assert log.mag is not None and not np.any(np.isinf(log.mag))
    for group, block in ((ACCEL, log.acc), (GYRO, log.gyr), (MAG, log.mag)):
        assert not np.any(np.abs(block) > SAMPLE_LIMITS[group][0])


numbers = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-(10**40), 10**40))
vectors = st.lists(numbers, min_size=3, max_size=3)
matrices = st.one_of(
    st.lists(vectors, min_size=3, max_size=3),
    st.builds(lambda d: (np.eye(3) * d).tolist(), numbers),
    st.just(None),
)


@BOUNDED
@given(hard=vectors, soft=matrices, declination=st.one_of(numbers, st.none(), st.text(max_size=3)))
def test_the_calibration_reader_refuses_or_returns_a_usable_calibration(hard, soft, declination):
    data = {"format": "laban-calibration", "version": 2, "hard_iron": hard, "soft_iron": soft,
            "declination_deg": declination}  # fmt: skip
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "cal.json"
        path.write_text(json.dumps(data, default=float))
        try:
            calibration = Calibration.read(path)
        except CalibrationError as error:
            assert str(path) in str(error)
            return
    assert calibration.soft_iron is not None and calibration.hard_iron is not None
    assert np.all(np.isfinite(calibration.soft_iron)) and np.linalg.det(calibration.soft_iron) > 0
    assert calibration.declination_deg is None or math.isfinite(calibration.declination_deg)


@BOUNDED
@given(row=st.integers(0, 19), column=st.integers(0, 9), cell=cells, cut=st.booleans())
def test_the_fusion_importer_never_returns_what_the_reader_refuses(row: int, column: int, cell: str, cut: bool):
    lines = [",".join(FUSION_COLUMNS)] + [
        f"{i / 100:.2f},0.1,-0.2,0.3,0.01,0.02,1.0,20.0,-5.0,-40.0" for i in range(20)
    ]
    fields = lines[1 + row].split(",")
    fields[column] = cell
    lines[1 + row] = ",".join(fields)
    with tempfile.TemporaryDirectory() as folder:
        source = Path(folder) / "f.csv"
        source.write_text("\n".join(lines) + ("" if cut else "\n"))
        before = source.read_bytes()
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                log = import_fusion_csv(source)
            except LogError:
                assert source.read_bytes() == before
                return
        assert source.read_bytes() == before
        assert not cut or any("cut off" in str(w.message) for w in caught)  # a dropped line is said
        out = Path(folder) / "out.csv"
        from laban.logfile import write_log

        write_log(out, log)
        assert len(read_log(out)) == len(log)


@pytest.fixture(scope="module")
def small_log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("cli") / "tour.csv"
    twin.simulate("tour", 2.0, 100.0, 3).write(path)
    return path


option_values = st.one_of(cells, st.floats(allow_nan=True, allow_infinity=True).map(str))


@settings(
    derandomize=True,
    database=None,
    max_examples=25,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(
    option=st.sampled_from(["--declination", "--lat", "--lon", "--date", "--filter", "-o", "--cal"]),
    value=option_values,
)
def test_replay_options_never_give_a_traceback_nor_change_the_input(small_log: Path, option: str, value: str):
    with tempfile.TemporaryDirectory() as folder:
        log = Path(folder) / "in.csv"
        shutil.copy(small_log, log)
        before = log.read_bytes()
        output = Path(folder) / ("out.csv" if option != "-o" else value.replace("/", "_") or "_")
        arguments = ["replay", str(log), option, value if option != "-o" else str(output)]
        if option != "-o":
            arguments += ["-o", str(output)]
        result = CliRunner().invoke(main, arguments)
        assert result.exit_code in (0, 1, 2), result.output
        assert result.exception is None or isinstance(result.exception, SystemExit), result.exc_info
        assert log.read_bytes() == before
        if result.exit_code == 0:
            out = read_log(output)
            assert out.quaternion is not None and np.all(np.isfinite(out.quaternion[1:]))
