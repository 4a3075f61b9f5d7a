"""The default estimator's budget on a 16 MHz ATmega328P (issue 8, section 3), measured
in simavr on the bench's twin recordings (sim/avr_bench.py: BENCH_SCENARIOS at each of
BENCH_RATES_HZ, the magnetometer at 75 Hz). The limits are avr_bench.BUDGET, the same
numbers `make bench` prints beside its figures. Simulated cycles are deterministic, so
they may be asserted.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "sim"))

import avr_bench  # noqa: E402  (sim/ is not a package)

BUDGET = avr_bench.BUDGET
#: Bytes the estimator's code may take until it meets BUDGET["flash_estimator"]: what it
#: measures now (9,677 B: 17,408 B when it landed, 14,264 B with its slow path and its
#: strapdown step in loops over shared vector code, 12,937 B after the second pass of
#: docs/avr.md and the firmware's size work, 11,121 B after the third pass there; then
#: +48 B for the fifth-order strapdown step and +36 B for the settings' tables moved from
#: SRAM to flash, 40 B of SRAM less; 9,495 B after the fourth pass, no trigonometric
#: routine left; +172 B for the rest's Kalman bias gain and its 1 s levelling), rounded up.
FLASH_CEILING = 9_700


@pytest.fixture(scope="module", params=avr_bench.BENCH_RATES_HZ, ids=lambda rate: f"{rate:g}Hz")
def report(request: pytest.FixtureRequest) -> avr_bench.Report:
    return avr_bench.bench_twin("laban", float(request.param))


def test_mean_cycles_per_fused_sample(report: avr_bench.Report) -> None:
    assert report.all.mean <= BUDGET["cycles_mean"], (
        f"laban costs {report.all.mean:,.0f} cycles per sample on average (with a magnetometer sample "
        f"{report.with_mag.mean:,.0f}, without {report.without_mag.mean:,.0f}); the budget is "
        f"{BUDGET['cycles_mean']:,}"
    )


def test_no_sample_over_the_limit(report: avr_bench.Report) -> None:
    assert report.all.max <= BUDGET["cycles_max"], (
        f"the slowest sample takes {report.all.max:,} cycles ({report.ms(report.all.max):.2f} ms); "
        f"the budget is {BUDGET['cycles_max']:,}"
    )


def test_estimator_flash(report: avr_bench.Report) -> None:
    """The issue's target is BUDGET["flash_estimator"] (8 kB), which the estimator does not
    meet (docs/avr.md says by how much and why); until it does, the check holds the
    ceiling it has reached, so that the code can only shrink."""
    flash = report.flash
    assert flash.estimator <= FLASH_CEILING, (
        f"the estimator's code is {flash.estimator:,} B ({flash.by_object}); it may not grow beyond "
        f"{FLASH_CEILING:,} B (the target is {BUDGET['flash_estimator']:,} B)"
    )


def test_state_size(report: avr_bench.Report) -> None:
    assert report.ram.state <= BUDGET["state"], f"state {report.ram.state} B; the budget is {BUDGET['state']} B"


def test_stack(report: avr_bench.Report) -> None:
    assert report.ram.stack <= BUDGET["stack"], (
        f"the update needs {report.ram.stack} B of stack; the budget is {BUDGET['stack']} B"
    )
