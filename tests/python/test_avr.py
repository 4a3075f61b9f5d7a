"""The C core on the ATmega328P in simavr (sim/, docs/avr.md): the same code gives the
host's results to float rounding, and the runner measures what it claims to.

Simulated cycles and stack are deterministic (the same on every run and machine), so
they are asserted exactly here; wall-clock speed never is.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from laban.estimators import estimate

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "sim"))

import avr_bench  # noqa: E402  (sim/ is not a package: the runner's driver lives beside the runner)

#: Largest angle between the host's and the AVR's orientation, degrees. Both compute in
#: IEEE float32 rounded to nearest (SSE on the host, avr-libc's float library on the AVR),
#: without fused multiply-adds, so they part only where a routine rounds differently in
#: its last place (avr-libc's against glibc's sinf, cosf, atan2f: an ulp or two; any
#: basic operation avr-libc does not round exactly). A float32 unit quaternion resolves 2·2⁻²⁴ rad
#: (7e-6°) and the seed filter's angles, kept in degrees up to 360, 2⁻¹⁵° (3e-5°). A
#: difference left by one sample is carried by the filter's memory and meets new ones
#: like a random walk over its slowest time constant (the heading's 20 s, 4000 samples
#: at 200 Hz: ×√4000 ≈ 63): 63 × 3e-5° × a few ulps ≈ 0.005°. The tolerance is twice
#: that; a real difference (a setting, dt, a double promotion, another order of
#: operations in a changed source) shows as 0.1° or more.
PARITY_TOLERANCE_DEG = 0.01
#: The seed's filter is held closer: its update uses only +, -, ×, ÷, √ (each correctly
#: rounded by avr-libc as by SSE) and comparisons, no libm routine, so its roll, pitch
#: and heading are the same bits on both sides. Only its quaternion is made with sinf and
#: cosf of the half angles (LabanQuaternionFromEuler), whose last places differ: a few
#: ulps of each component, a few 2⁻²⁴ rad (7e-6°) of rotation, and no memory to carry
#: them (measured: 1.9e-5°). A changed order of operations in its update is carried by
#: the filters' memory (one division replaced by a product with a reciprocal moved this
#: recording by 1.8e-4°), so 1e-4° is the limit.
SEED_PARITY_TOLERANCE_DEG = 1e-4


def _angle_between(q: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Rotation angle of q⁻¹ ⊗ r per row, degrees, in float64 (accurate for tiny angles)."""
    q = np.asarray(q, dtype=np.float64)
    r = np.asarray(r, dtype=np.float64)
    w = np.sum(q * r, axis=1)
    vector = q[:, :1] * r[:, 1:] - r[:, :1] * q[:, 1:] - np.cross(q[:, 1:], r[:, 1:])
    return np.degrees(2.0 * np.arctan2(np.linalg.norm(vector, axis=1), np.abs(w)))


@pytest.fixture(scope="module")
def twin_random() -> avr_bench.Recording:
    """The twin's random scenario (turns through any orientation with linear
    acceleration), 20 s at 200 Hz, the magnetometer at 75 Hz, board seed 2."""
    return avr_bench.twin_recording("random", 20.0, 200.0, seed=2)


@pytest.fixture(scope="module")
def reports(twin_random: avr_bench.Recording) -> dict[str, avr_bench.Report]:
    return {name: avr_bench.bench_recordings(name, [twin_random], jobs=1) for name in avr_bench.ESTIMATORS}


@pytest.mark.parametrize("estimator", avr_bench.ESTIMATORS)
def test_host_and_avr_agree_to_float_rounding(
    estimator: str, twin_random: avr_bench.Recording, reports: dict[str, avr_bench.Report]
) -> None:
    r = twin_random
    host = estimate(r.gyr, r.acc, r.mag, r.dt, filter=estimator).quaternions
    avr = reports[estimator].quaternions[0]
    assert avr.shape == host.shape
    assert np.all(np.isfinite(avr))
    # The scenario turns the board through large angles, so agreement means something.
    assert _angle_between(host[:1].repeat(len(host), axis=0), host).max() > 90.0
    angle = _angle_between(host, avr)
    tolerance = SEED_PARITY_TOLERANCE_DEG if estimator == "seed" else PARITY_TOLERANCE_DEG
    assert angle.max() < tolerance, f"worst {angle.max():.2g}° at sample {angle.argmax()}"


def test_the_report_counts_every_sample(twin_random: avr_bench.Recording, reports: dict[str, avr_bench.Report]) -> None:
    report = reports["laban"]
    mag = np.asarray(twin_random.mag)
    with_mag = int(np.count_nonzero(np.all(np.isfinite(mag), axis=1)))
    assert report.all.samples == len(mag)
    assert report.with_mag.samples == with_mag
    assert report.without_mag.samples == len(mag) - with_mag
    # 75 Hz of 200 Hz rows carry a field.
    assert with_mag / len(mag) == pytest.approx(75.0 / 200.0, abs=0.01)
    assert report.with_mag.mean > report.without_mag.mean
    assert report.all.max == max(report.with_mag.max, report.without_mag.max)
    # The stages the core marks add up to the whole update, sample by sample.
    assert {"strapdown", "accelerometer", "magnetometer", "rest", "bias"} <= set(report.stages)
    assert sum(stage.mean for stage in report.stages.values()) == pytest.approx(report.all.mean)
    assert report.ram.state > 0 and report.ram.stack > 0
    assert report.ram.static + report.ram.stack_program < avr_bench.UNO_SRAM_BYTES


#: What the seed's filter may cost on the recording above (20 s of the twin's random
#: scenario at 200 Hz): what its rewrite for the AVR reached there (31,809 cycles mean,
#: 40,903 max, 8,202 B of code, 167 B of state, 257 B of stack; docs/avr.md has the bench's
#: figures), rounded up, so that they can only shrink.
SEED_CEILING: dict[str, int] = {"cycles_mean": 32_500, "cycles_max": 42_000, "flash": 8_300, "state": 170, "stack": 270}


def test_the_seed_filter_stays_cheap(reports: dict[str, avr_bench.Report]) -> None:
    r = reports["seed"]
    figures = {
        "cycles_mean": r.all.mean,
        "cycles_max": float(r.all.max),
        "flash": float(r.flash.estimator),
        "state": float(r.ram.state),
        "stack": float(r.ram.stack),
    }
    over = {
        name: f"{value:,.0f} > {SEED_CEILING[name]:,}" for name, value in figures.items() if value > SEED_CEILING[name]
    }
    assert not over, f"the seed's filter grew on the ATmega328P: {over} (functions: {r.flash.functions[:6]})"


# --- the runner measures what it claims to ---------------------------------------------------


def _probe(*steps: tuple[int, int], step_cycles: int = avr_bench.STEP_CYCLES) -> avr_bench.Run:
    rows = np.zeros((len(steps), avr_bench.INPUT_FLOATS), dtype=np.float32)
    rows[:, :2] = steps
    return avr_bench.run(avr_bench.program("probe"), rows, step_cycles=step_cycles)


def test_cycles_of_a_known_instruction_sequence_are_exact() -> None:
    # Stage 2: OUT + 7 NOP = 8 cycles; stage 3: OUT + n × (SBIW 2 + BRNE 2) - 1 = 4n
    # cycles (the AVR instruction set manual's cycle counts; see LabanBenchProbe.c).
    passes = [1, 2, 10, 100, 1000, 20000]
    run = _probe(*((0, n) for n in passes))
    assert list(run.cycles[:, 2]) == [8] * len(passes)
    assert list(run.cycles[:, 3]) == [4 * n for n in passes]
    assert list(run.updates) == [1] * len(passes)
    # The step's total is its stages' sum; what remains is the same C glue every step.
    assert np.array_equal(run.cycles[:, 0], run.cycles[:, 1:].sum(axis=1))
    assert len(set(run.cycles[:, 1])) == 1
    assert run.summary["stage_cycles"]["3"] == 4 * sum(passes)
    assert list(run.outputs[:, 0]) == passes  # and the output came back through the mailbox


def test_stack_of_a_known_recursion_is_exact() -> None:
    # A recursion n deep needs 3n + 3 bytes (see LabanBenchProbe.c); every update is
    # measured on its own, so a shallow one after a deep one reads shallow.
    depths = [0, 1, 5, 40, 3, 100, 0]
    run = _probe(*((1, d) for d in depths))
    assert list(run.stack) == [3 * d + 3 for d in depths]
    assert run.summary["stack_update_max"] == 3 * 100 + 3
    assert run.summary["state_bytes"] == 4  # the probe's state: one float


def test_a_crash_names_the_place_and_the_step() -> None:
    with pytest.raises(avr_bench.AvrBenchError, match=r"crashed at PC 0x8000 .* in step 2 .*look for a write outside"):
        _probe((0, 1), (2, 0))


def test_a_hang_stops_at_the_step_limit() -> None:
    with pytest.raises(avr_bench.AvrBenchError, match=r"step 2 has run 100000 cycles .*raise --step-cycles"):
        _probe((0, 1), (3, 0), step_cycles=100_000)


def test_a_stage_out_of_range_or_left_open_is_a_protocol_error() -> None:
    with pytest.raises(avr_bench.AvrBenchError, match=r"stage marker 16 .*LABAN_STAGE_\* numbers"):
        _probe((4, 0))
    with pytest.raises(avr_bench.AvrBenchError, match=r"stage 1 was still open when step 1 ended"):
        _probe((5, 0))


def test_a_missing_program_says_how_to_build_it(tmp_path: Path) -> None:
    rows = np.zeros((1, avr_bench.INPUT_FLOATS), dtype=np.float32)
    with pytest.raises(avr_bench.AvrBenchError, match=r"cannot open the AVR program .*missing\.elf.*make sim"):
        avr_bench.run(tmp_path / "missing.elf", rows)
    text = tmp_path / "not-an.elf"
    text.write_text(":100000000C9434000C943E000C943E000C943E0082\n")
    with pytest.raises(avr_bench.AvrBenchError, match=r"is not an ELF file: give the \.elf"):
        avr_bench.run(text, rows)


def test_a_program_without_a_mailbox_is_named() -> None:
    rows = np.zeros((1, avr_bench.INPUT_FLOATS), dtype=np.float32)
    with pytest.raises(avr_bench.AvrBenchError, match=r"no mailbox was announced within .*silent\.elf is not a bench"):
        avr_bench.run(avr_bench.AVR_BUILD / "silent.elf", rows)


# --- flash and RAM -------------------------------------------------------------------------------


def _avr_size(elf: Path) -> dict[str, int]:
    """text, data, bss of an ELF, as avr-size (Berkeley format) prints them."""
    out = subprocess.run(["avr-size", str(elf)], capture_output=True, text=True, check=True).stdout
    text, data, bss = (int(v) for v in out.splitlines()[1].split()[:3])
    return {"text": text, "data": data, "bss": bss}


@pytest.mark.parametrize("estimator", avr_bench.ESTIMATORS)
def test_flash_split_adds_up_to_the_program(estimator: str) -> None:
    flash = avr_bench.flash(estimator)
    size = _avr_size(avr_bench.program(estimator))
    baseline = _avr_size(avr_bench.program(avr_bench.BASELINE))
    assert flash.total == size["text"] + size["data"]
    assert flash.baseline == baseline["text"] + baseline["data"]
    parts = flash.estimator + flash.float_library + flash.runtime + flash.bench + flash.baseline
    assert parts == flash.total
    assert flash.estimator == sum(flash.by_object.values())
    assert flash.float_library > 0  # software float: avr-libc's routines are linked
    update = {"laban": "LabanFilterUpdate", "seed": "LabanSeedFilterUpdate"}[estimator]
    assert update in dict(flash.functions)
    assert flash.functions == sorted(flash.functions, key=lambda item: -item[1])


def test_ram_figures_match_the_linker(reports: dict[str, avr_bench.Report]) -> None:
    for estimator, report in reports.items():
        size = _avr_size(avr_bench.program(estimator))
        assert report.ram.static == size["data"] + size["bss"]
        # The state the program publishes is the adapter's static state in the map.
        state = [
            s
            for s in avr_bench.map_sections(avr_bench.program(estimator).with_suffix(".map"))
            if s.name == ".bss.state"
        ]
        assert [s.size for s in state] == [report.ram.state]


def test_stage_names_come_from_laban_config() -> None:
    names = avr_bench.stage_names()
    header = (ROOT / "src/core/LabanConfig.h").read_text()
    assert names[1] == "update"
    assert len(names) == len(re.findall(r"#define LABAN_STAGE_\w+\s+\d+", header))
    assert all(1 <= n < avr_bench.STAGES for n in names)


def test_the_400_hz_recording_keeps_the_magnetometer_at_75_hz() -> None:
    recording = avr_bench.twin_recording("tour", 4.0, 400.0, seed=1)
    mag = np.asarray(recording.mag)
    gyr = np.asarray(recording.gyr)
    assert recording.dt == pytest.approx(1.0 / 400.0)
    assert len(gyr) == pytest.approx(4.0 * 400.0, abs=2)
    present = np.flatnonzero(np.all(np.isfinite(mag), axis=1))
    assert len(present) / 4.0 == pytest.approx(75.0, abs=1.0)
    assert np.all(np.diff(present) >= 5)  # 400 / 75 = 5.3 rows apart
