"""The $LBCAL upload line: Python writes it (Calibration.upload_line), the firmware's C
parser reads it (src/core/LabanCalText.h, through laban._core), and the two agree on
every number; damaged, cut, overlong and malformed lines are refused for the right
reason; feeding the parser in pieces is the same as feeding it the whole line. The
number conversions under it are checked against numpy's float32."""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from calibration_lines import PARTS, line_numbers, parsed_numbers, random_calibration
from laban import _core
from laban.calibration import Calibration, CalibrationError
from laban.calibration.calfile import checksum


def test_every_line_python_writes_reads_back_as_float32_of_its_text() -> None:
    rng = np.random.default_rng(20261214)
    for trial in range(300):
        parts = PARTS if trial % 3 == 0 else tuple(p for p in PARTS if rng.uniform() < 0.5)
        calibration = random_calibration(rng, parts)
        line = calibration.upload_line()
        data = _core.parse_calibration_line(line)
        assert data["version"] == 2 and data["flags"] == calibration.flags()
        expected = np.array([np.float32(float(text)) for text in line_numbers(line)], dtype=np.float64)
        np.testing.assert_array_equal(parsed_numbers(data), expected)
        soft = np.asarray(data["soft_iron"])
        np.testing.assert_array_equal(soft, soft.T)
        # and the Calibration it gives back: the same parts, the same values to 7 digits
        back = Calibration.from_upload_line(line + "\r\n")
        assert back.flags() == calibration.flags()
        for name in ("gyro_bias", "gyro_matrix", "accel_offset", "accel_matrix", "hard_iron", "soft_iron"):
            original, read = getattr(calibration, name), getattr(back, name)
            assert (original is None) == (read is None), name
            if original is not None:
                np.testing.assert_allclose(read, original, rtol=6e-7, atol=1e-30, err_msg=name)
        if calibration.declination_deg is None:
            assert back.declination_deg is None
        else:
            assert back.declination_deg == pytest.approx(calibration.declination_deg, rel=6e-7)
        assert (back.field_ut is None) == (calibration.field_ut is None)


def test_a_real_calibration_line_is_accepted(tmp_path: Path) -> None:
    calibration = Calibration.read(_write_example(tmp_path))
    back = Calibration.from_upload_line(calibration.upload_line())
    np.testing.assert_allclose(back.soft_iron, calibration.soft_iron, rtol=1e-6)
    assert back.flags() == 31


def _write_example(tmp_path: Path) -> Path:
    """docs/calibration.md's example file."""
    path = tmp_path / "cal.json"
    path.write_text(
        '{"format": "laban-calibration", "version": 2,'
        ' "gyro_bias": [0.0877, -0.0316, -0.0294],'
        ' "gyro_matrix": [[1.0268, 0.0188, -0.0203], [-0.0073, 1.0119, 0.0021], [0.0065, 0.0136, 1.0036]],'
        ' "accel_offset": [0.578, -0.222, -0.272],'
        ' "accel_matrix": [[1.0237, -0.0106, 0.0043], [-0.0106, 1.0253, -0.0039], [0.0043, -0.0039, 1.0264]],'
        ' "hard_iron": [-13.64, 8.90, 6.89],'
        ' "soft_iron": [[0.9827, -0.0156, 0.0054], [-0.0156, 0.9599, -0.0032], [0.0054, -0.0032, 0.8898]],'
        ' "declination_deg": -1.738, "field_ut": 45.70}'
    )
    return path


def version1_line(calibration: Calibration) -> str:
    """The version 1 line of the first calibration files (no gyro matrix), as they wrote it."""
    zero, eye = np.zeros(3), np.eye(3)
    soft = calibration.soft_iron if calibration.soft_iron is not None else eye
    values = [
        *(calibration.gyro_bias if calibration.gyro_bias is not None else zero),
        *(calibration.accel_offset if calibration.accel_offset is not None else zero),
        *(calibration.accel_matrix if calibration.accel_matrix is not None else eye).ravel(),
        *(calibration.hard_iron if calibration.hard_iron is not None else zero),
        *[soft[i, j] for i, j in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))],
        calibration.declination_deg or 0.0,
        calibration.field_ut or 0.0,
    ]
    body = f"LBCAL,1,{calibration.flags() & 15}," + ",".join(f"{v:.7g}" for v in values)
    return f"${body}*{checksum(body):02X}"


def test_version_1_lines_are_read_without_a_gyro_matrix() -> None:
    rng = np.random.default_rng(1)
    for _ in range(50):
        calibration = random_calibration(rng)
        line = version1_line(calibration)
        data = _core.parse_calibration_line(line)
        assert data["version"] == 1 and data["flags"] == calibration.flags() & 15
        np.testing.assert_array_equal(data["gyro_matrix"], np.eye(3))
        numbers = np.array([np.float32(float(t)) for t in line[1:].partition("*")[0].split(",")[3:]])
        np.testing.assert_array_equal(np.ravel(data["accel_matrix"]), numbers[6:15])
        np.testing.assert_array_equal(data["hard_iron"], numbers[15:18])
        assert Calibration.from_upload_line(line).gyro_matrix is None
    with pytest.raises(CalibrationError, match=r"flags \(field 2\).*version 1.*character 12"):
        Calibration.from_upload_line(_with_checksum("LBCAL,1,16," + ",".join(["0"] * 26)))


def _with_checksum(body: str) -> str:
    return f"${body}*{checksum(body):02X}"


def _parse(line: str) -> _core.CalTextParser:
    parser = _core.CalTextParser()
    parser.push(line.encode("latin-1"))
    return parser


def test_pieces_of_any_size_give_what_the_whole_line_gives() -> None:
    rng = np.random.default_rng(7)
    lines = [random_calibration(rng).upload_line() + "\r\n" for _ in range(20)]
    good = lines[0]
    lines += [good.replace(",", ",,", 1), good[:200] + "\n", good.replace("*", "0*"), good[:-4] + "00\r\n"]
    for line in lines:
        whole = _parse(line)
        assert whole.taken == len(line) or whole.status == _core.CalTextStatus.ERROR
        for size in (1, 2, 3, 7, 32, 64):
            parser = _core.CalTextParser()
            for start in range(0, len(line), size):
                parser.push(line[start : start + size].encode("latin-1"))
            assert (parser.status, parser.error, parser.error_field, parser.taken) == (
                whole.status,
                whole.error,
                whole.error_field,
                whole.taken,
            )
            assert parser.result() == whole.result()
    assert _parse(lines[0]).status == _core.CalTextStatus.DONE


def test_the_dollar_may_have_been_taken_already() -> None:
    line = random_calibration(np.random.default_rng(3)).upload_line() + "\n"
    without = _parse(line[1:])
    assert without.status == _core.CalTextStatus.DONE and without.taken == len(line)
    assert without.result() == _parse(line).result()


def _replace(index: int, text: str) -> Callable[[str], str]:
    """A change of a line: field `index` becomes `text` (the checksum made right)."""
    return lambda line: _rebuild(line, lambda fields: [*fields[:index], text, *fields[index + 1 :]])


@pytest.mark.parametrize(
    ("change", "error", "field", "message"),
    [
        (lambda line: line[:-2] + ("00" if line[-2:] != "00" else "01"), "CHECKSUM", 38, "damaged on the way"),
        (lambda line: line.partition("*")[0], "NO_CHECKSUM", 38, r"does not end in '\*'"),
        (lambda line: line[:150], "TOO_FEW_FIELDS", None, "cut short"),
        (lambda line: _rebuild(line, lambda f: [*f, "1"]), "TOO_MANY_FIELDS", 38, "one too many"),
        (_replace(12, "1.234567890123456"), "FIELD_TOO_LONG", 12, "more than 16"),
        (_replace(20, "1x"), "NUMBER", 20, r"\(m02\)"),
        (_replace(16, "nan"), "NOT_FINITE", 16, r"\(oy\)"),
        (lambda line: _rebuild(line, lambda f: [f[0], "3", *f[2:]]), "VERSION", 1, "version"),
        (lambda line: "$LBCONF*00", "START", 0, "must start with"),
        (_replace(36, "200"), "RANGE", 36, r"\(decl\)"),
        (_replace(30, "3"), "MATRIX", 30, r"\(a00\)"),
        (lambda line: line.replace(",", ",\t", 1), "CHARACTER", 1, "control character"),
    ],
)
def test_refused_lines_name_the_reason_and_the_field(
    change: Callable[[str], str], error: str, field: int | None, message: str
) -> None:
    line = change(random_calibration(np.random.default_rng(11)).upload_line())
    parser = _parse(line + "\n")
    assert parser.status == _core.CalTextStatus.ERROR
    assert parser.error == getattr(_core.CalTextError, error)
    if field is not None:
        assert parser.error_field == field
    with pytest.raises(ValueError, match=message):
        _core.parse_calibration_line(line)
    with pytest.raises(CalibrationError, match=re.escape(parser.message)):
        Calibration.from_upload_line(line)


def _rebuild(line: str, edit: Callable[[list[str]], list[str]]) -> str:
    """The line with its fields edited and the checksum made right again."""
    return _with_checksum(",".join(edit(line[1:].partition("*")[0].split(","))))


def test_a_single_damaged_character_is_never_taken() -> None:
    rng = np.random.default_rng(5)
    line = random_calibration(rng).upload_line()
    star = line.index("*")
    for position in range(1, star):
        for _ in range(3):
            replacement = chr(int(rng.integers(0x20, 0x7F)))
            if replacement == line[position]:
                continue
            damaged = line[:position] + replacement + line[position + 1 :]
            assert _parse(damaged + "\n").status == _core.CalTextStatus.ERROR, damaged


def test_a_cut_line_is_never_taken() -> None:
    line = random_calibration(np.random.default_rng(6)).upload_line()
    for length in range(len(line)):
        parser = _parse(line[:length] + "\n")
        assert parser.status == _core.CalTextStatus.ERROR
        assert parser.error.name in ("START", "TOO_FEW_FIELDS", "NO_CHECKSUM"), (length, parser.error)
    with pytest.raises(ValueError, match="more than one line"):
        _core.parse_calibration_line(line + "\n" + line)


def test_an_implausible_calibration_is_refused_by_the_host_as_by_the_board() -> None:
    calibration = random_calibration(np.random.default_rng(8))
    assert calibration.soft_iron is not None
    calibration.soft_iron = calibration.soft_iron * 0.01  # fitted to a field in gauss, not µT
    with pytest.raises(CalibrationError, match=r"matrix from field 30 \(a00\) cannot be a calibration"):
        Calibration.from_upload_line(calibration.upload_line())


# --- the numbers under the line ------------------------------------------------------


def _ulps(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Float32 steps between same-signed finite float32 arrays."""
    x = a.astype(np.float32).view(np.int32).astype(np.int64) & 0x7FFFFFFF
    y = b.astype(np.float32).view(np.int32).astype(np.int64) & 0x7FFFFFFF
    return np.abs(x - y)


def test_number_read_is_within_one_step_of_numpys_float32_of_the_text() -> None:
    rng = np.random.default_rng(99)
    values = rng.uniform(-1.0, 1.0, 20000) * 10.0 ** rng.uniform(-6, 4, 20000)
    texts = [f"{v:.7g}" for v in values] + [f"{v:.9g}" for v in values[:5000]] + [f"{v:.3e}" for v in values[:5000]]
    texts += [f"{v:.9e}" for v in rng.uniform(1.0, 10.0, 5000) * 10.0 ** rng.integers(-45, 38, 5000)]
    texts += ["0", "-0", "1e-45", "3.4028235e38", "1.17549435e-38", "16777217", ".5", "5.", "+1E+2"]
    ours = np.array([_core.number_read(text) for text in texts], dtype=np.float32)
    reference = np.array([np.float32(text) for text in texts], dtype=np.float32)
    assert np.all(np.signbit(ours) == np.signbit(reference))
    steps = _ulps(ours, reference)
    assert steps.max() <= 1, [t for t, s in zip(texts, steps, strict=True) if s > 1]
    # The 7-digit texts a calibration line carries: the same float32, every one.
    assert np.all(steps[:20000] == 0)
    for junk in ("", "1.2.3", " 1", "0x10", "1e", "infinity"):
        with pytest.raises(ValueError, match="not a decimal number"):
            _core.number_read(junk)
    for text in ("nan", "-inf", "1e39"):
        with pytest.raises(ValueError, match="not finite"):
            _core.number_read(text)


def test_fixed_decimals_are_pythons_format() -> None:
    rng = np.random.default_rng(101)
    values = (rng.uniform(-1.0, 1.0, 20000) * 10.0 ** rng.uniform(-4, 6, 20000)).astype(np.float32)
    values = np.concatenate([values, np.float32([0.125, -0.375, 2.5, 3.5, -0.5, 1e-9, 359.996, 21.4748363])])
    for value in values:
        decimals = int(rng.integers(0, 10))
        expected = f"{float(value):.{decimals}f}"
        if abs(float(value)) * 10.0**decimals >= 2147483647.5:
            expected = ""
        elif float(expected) == 0:
            expected = expected.lstrip("-")
        assert _core.number_format_fixed(float(value), decimals) == expected, (float(value), decimals)


def test_fixed_decimals_edge_cases() -> None:
    assert _core.number_format_fixed(12.345, 2) == "12.35"
    assert _core.number_format_fixed(-0.001, 2) == "0.00"
    assert _core.number_format_fixed(0.125, 2) == "0.12"
    assert _core.number_format_fixed(float("inf"), 2) == ""
    assert _core.number_format_fixed(3e9, 0) == ""
