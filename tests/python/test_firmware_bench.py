"""The firmware benchmark's own arithmetic and its AVR pipeline program
(benchmarks/firmware.py, sim/avr/LabanBenchPipeline.c): deterministic, a few seconds."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))
import firmware  # noqa: E402  (benchmarks/firmware.py)


def test_a_14_byte_register_read_is_156_scl_periods() -> None:
    # docs/sim.md: START, SLA+W, register, repeated START, SLA+R, 14 bytes, STOP.
    assert firmware.register_read_periods(14) == 156


@pytest.mark.parametrize(("rate", "out"), [(200.0, 100), (250.0, 125), (1000.0 / 3.0, 111), (500.0, 100)])
def test_the_att_rate_is_the_smallest_divisor_rate_at_or_above_100_hz(rate: float, out: int) -> None:
    assert firmware.output_rate(rate) == out


def test_the_pipeline_program_marks_each_stage_where_the_firmware_does_the_work() -> None:
    if not firmware.avr_bench.program("pipeline").is_file():
        pytest.fail("build/sim/avr/bench-pipeline.elf is missing: run make sim")
    recording = firmware.avr_bench.twin_recording("random", 2.0, 200.0, 1)
    rows = firmware.avr_bench.records(recording.gyr, recording.acc, recording.mag, recording.dt)
    run = firmware.avr_bench.run(firmware.avr_bench.program("pipeline"), rows)
    with_field = np.isfinite(rows[:, 6])
    for stage in (11, 12, 14, 15):
        assert np.all(run.cycles[:, stage] > 0), firmware.PIPELINE_STAGES[stage]
    np.testing.assert_array_equal(run.cycles[:, 13] > 0, with_field, err_msg="magnetometer stage on its samples only")
    assert np.all(run.cycles[:, 1:8].sum(axis=1) > 0), "the estimator ran on every sample"
    # An ATT line of this program is $LBATT,seq,sample,roll,pitch,heading,flags*HH\r\n: 7 fields or more.
    assert np.all(run.outputs[:, 0] >= len("$LBATT,0,1,0.00,0.00,0.00,0*HH\r\n"))
    assert np.all(run.outputs[:, 1] >= len("$LBRAW,0,1,0,0,0,0,0,0,0,,,*HH\r\n"))
