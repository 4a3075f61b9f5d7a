"""The C core's estimators on the ATmega328P, measured in simavr (docs/avr.md).

`make sim` builds the runner (build/sim/laban-sim, sim/LabanSimRunner.c) and one
bench program per estimator (build/sim/avr/bench-*.elf: sim/avr/LabanBench.c with
the same src/core sources the Python package compiles). This module streams a
recording through a bench program, one sample per step, and reports what the AVR
spent and gave back:

    report = bench("laban", gyr, acc, mag, dt)
    print(report.text())

or, from the shell (a twin scenario on a board with the datasheets' noise):

    python sim/avr_bench.py --estimator laban --scenario random --duration 20 --rate 200

Cycles are simulated, so they are the same on every run and every machine.
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import tempfile
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "build" / "sim"
RUNNER = BUILD / "laban-sim"
AVR_BUILD = BUILD / "avr"
#: The estimators with a bench program, and "none": the bench alone (the baseline).
ESTIMATORS: tuple[str, ...] = ("laban", "seed")
BASELINE = "none"
#: The ATmega328P's clock on an Uno or Nano.
FREQUENCY_HZ = 16_000_000
#: Flash the Uno leaves to a sketch (32 KiB less the 512 B bootloader), and its SRAM.
UNO_FLASH_BYTES = 32_256
UNO_SRAM_BYTES = 2048
#: First SRAM address of the ATmega328P (below it: registers and I/O).
SRAM_START = 0x100

#: The budget of the default estimator on the ATmega328P (issue 8, section 3), in one place.
BUDGET: dict[str, int] = {
    "cycles_mean": 24_800,  #: mean cycles per fused sample (a plain Mahony 9-axis update)
    "cycles_max": 80_000,  #: no sample slower (200 Hz holds without the FIFO)
    "flash_estimator": 8192,  #: bytes of the estimator's own code (its src/core objects)
    "state": 512,  #: bytes, sizeof the estimator's state
    "stack": 384,  #: bytes of stack the update needs below its caller
}

INPUT_FLOATS = 10
STAGES = 16
RECORD = np.dtype([("cycles", "<u4", (STAGES,)), ("stack", "<u4"), ("updates", "<u4"), ("output", "<f4", (4,))])
#: Largest cycles one step may take before the runner calls it a hang (0.6 s at 16 MHz).
STEP_CYCLES = 10_000_000

FloatArray = NDArray[np.float64]


class AvrBenchError(RuntimeError):
    """The runner or a bench program failed; the message names the cause and the fix."""


def stage_names(config: Path = ROOT / "src/core/LabanConfig.h") -> dict[int, str]:
    """Stage number → name, from the LABAN_STAGE_* numbers of LabanConfig.h."""
    names = {
        int(number): name.lower()
        for name, number in re.findall(r"#define LABAN_STAGE_(\w+)\s+(\d+)", config.read_text())
    }
    if 1 not in names:
        raise AvrBenchError(f"{config} defines no LABAN_STAGE_UPDATE 1: the stage names cannot be read")
    return names


def program(estimator: str) -> Path:
    """The bench program of an estimator ("laban", "seed", "none", or "probe")."""
    return AVR_BUILD / f"bench-{estimator}.elf"


def _need(path: Path) -> Path:
    if not path.is_file():
        shown = path.relative_to(ROOT) if path.is_relative_to(ROOT) else path
        raise AvrBenchError(f"{shown} is missing: run `make sim` (it builds the runner and the bench programs)")
    return path


# --- running ------------------------------------------------------------------------------


@dataclass(frozen=True)
class Run:
    """What one run of a bench program gave, per step (one input record each)."""

    summary: dict[str, Any]  #: the runner's JSON summary
    cycles: NDArray[np.uint32]  #: (N, 16): [:, 0] the step's update, [:, n] its stage n
    stack: NDArray[np.uint32]  #: (N,) bytes below the caller's stack pointer, deepest update of the step
    updates: NDArray[np.uint32]  #: (N,) updates in the step (1 for a bench program)
    outputs: NDArray[np.float32]  #: (N, 4) the program's output after each step


def records(gyr: ArrayLike, acc: ArrayLike, mag: ArrayLike | None, dt: ArrayLike | float) -> NDArray[np.float32]:
    """(N, 10) float32 input records: gyroscope rad/s, accelerometer m/s², magnetometer µT
    (NaN rows: no new sample; None: never), dt s (one value or one per sample)."""
    gyroscope = np.asarray(gyr, dtype=np.float64)
    count = gyroscope.shape[0]
    accelerometer = np.asarray(acc, dtype=np.float64)
    field_ = np.full((count, 3), np.nan) if mag is None else np.asarray(mag, dtype=np.float64)
    steps = np.broadcast_to(np.asarray(dt, dtype=np.float64), (count,))
    for name, rows in (("gyr", gyroscope), ("acc", accelerometer), ("mag", field_)):
        if rows.shape != (count, 3):
            raise ValueError(f"{name} must be ({count}, 3) like gyr, got {rows.shape}")
    return np.ascontiguousarray(np.column_stack([gyroscope, accelerometer, field_, steps]), dtype="<f4")


def run(elf: Path, inputs: ArrayLike, step_cycles: int = STEP_CYCLES, timeout_s: float = 900.0) -> Run:
    """Streams (N, 10) input records through a bench program; raises AvrBenchError with
    the runner's message when anything fails."""
    rows = np.ascontiguousarray(inputs, dtype="<f4")
    if rows.ndim != 2 or rows.shape[1] != INPUT_FLOATS:
        raise ValueError(f"input records must be (N, {INPUT_FLOATS}) float32, got {rows.shape}")
    _need(RUNNER)
    with tempfile.TemporaryDirectory(prefix="laban-sim-") as directory:
        input_path = Path(directory) / "input.f32"
        output_path = Path(directory) / "steps.bin"
        rows.tofile(input_path)
        command = [str(RUNNER), "--input", str(input_path), "--output", str(output_path),
                   "--step-cycles", str(step_cycles), str(elf)]  # fmt: skip
        try:
            result = subprocess.run(command, capture_output=True, text=True, timeout=timeout_s, check=False)
        except subprocess.TimeoutExpired:
            raise AvrBenchError(
                f"{elf.name} ran longer than {timeout_s:g} s of wall clock on {len(rows)} records: "
                "give fewer records, or a larger timeout_s"
            ) from None
        if result.returncode != 0:
            message = result.stderr.strip() or f"laban-sim exited with code {result.returncode} and no message"
            raise AvrBenchError(message)
        summary: dict[str, Any] = json.loads(result.stdout)
        steps = np.fromfile(output_path, dtype=RECORD)
    if len(steps) != len(rows):
        raise AvrBenchError(f"laban-sim wrote {len(steps)} step records for {len(rows)} inputs: rebuild it (make sim)")
    return Run(summary, steps["cycles"], steps["stack"], steps["updates"], steps["output"])


# --- flash and RAM from the linker's map ----------------------------------------------------


@dataclass(frozen=True)
class Section:
    """One input section the linker kept."""

    output: str  #: .text, .data, .bss ...
    name: str  #: e.g. .text.LabanFilterUpdate
    size: int  #: bytes
    source: str  #: the object: "LabanFilter.o", "libm.a(mulsf3x.o)"
    group: str  #: core, bench, libm, libgcc, libc, crt, fill (alignment padding)


def _group(path: str) -> str:
    if "libm.a(" in path:
        return "libm"
    if "libgcc.a(" in path:
        return "libgcc"
    if ".a(" in path:
        return "libc"
    if "/core/" in path:
        return "core"
    if Path(path).name.startswith("crt"):
        return "crt"
    return "bench"


def map_sections(map_path: Path) -> list[Section]:
    """The kept input sections of the flash and RAM output sections, from a GNU ld map."""
    text = _need(map_path).read_text()
    start = text.find("Linker script and memory map")
    if start < 0:
        raise AvrBenchError(f"{map_path} is not a GNU ld map file (no memory map): relink it with -Wl,-Map")
    sections: list[Section] = []
    output = ""
    pending: str | None = None
    entry = re.compile(r"^\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S.*)$")
    for line in text[start:].splitlines():
        if re.match(r"^\.\S+", line):
            output = line.split()[0]
            pending = None
            continue
        if output not in (".text", ".data", ".bss", ".noinit"):
            continue
        fill = re.match(r"^ \*fill\*\s+0x[0-9a-f]+\s+0x([0-9a-f]+)", line)
        if fill:
            sections.append(Section(output, "*fill*", int(fill.group(1), 16), "alignment", "fill"))
            pending = None
            continue
        named = re.match(r"^ (\.\S+)(.*)$", line)
        if named:
            name, rest = named.group(1), named.group(2)
            if not rest.strip():
                pending = name
                continue
            line, pending = " " + rest, name
        match = entry.match(line)
        if match and pending is not None:
            size = int(match.group(2), 16)
            source = match.group(3).strip()
            if size and source != "linker stubs":
                label = re.sub(r"^.*/", "", source)
                sections.append(Section(output, pending, size, label, _group(source)))
        pending = None
    return sections


@dataclass(frozen=True)
class Flash:
    """Flash of a bench program, bytes (RAM-resident constants count here too: .data is
    copied from flash at start-up)."""

    estimator: int  #: the estimator's own code and constants: its src/core objects
    by_object: dict[str, int]  #: those, per object file
    functions: list[tuple[str, int]]  #: the estimator's functions, largest first
    float_library: int  #: avr-libc's float routines (libm) it pulls in
    runtime: int  #: libgcc and libc beyond the baseline's
    bench: int  #: the bench's own code for this estimator (its call adapter) and alignment padding
    total: int  #: the whole program
    baseline: int  #: the whole baseline program (the bench without an estimator)


@dataclass(frozen=True)
class Ram:
    """RAM, bytes."""

    state: int  #: sizeof the estimator's state
    static: int  #: .data + .bss of the whole program
    static_estimator: int  #: .data + .bss of the estimator's objects (constants and settings copied to RAM)
    stack: int  #: deepest stack of an update, below the caller's stack pointer
    stack_program: int  #: the whole program's deepest stack (from the top of SRAM)


def _flash_bytes(sections: Sequence[Section]) -> int:
    return sum(s.size for s in sections if s.output in (".text", ".data"))


def flash(estimator: str) -> Flash:
    """The flash split of an estimator's bench program, against the baseline's."""
    sections = map_sections(program(estimator).with_suffix(".map"))
    baseline = map_sections(program(BASELINE).with_suffix(".map"))
    core = [s for s in sections if s.group == "core" and s.output in (".text", ".data")]
    by_object: dict[str, int] = {}
    for s in core:
        by_object[s.source] = by_object.get(s.source, 0) + s.size
    functions = sorted(
        ((s.name.removeprefix(".text."), s.size) for s in core if s.output == ".text"), key=lambda item: -item[1]
    )
    runtime = _flash_bytes([s for s in sections if s.group in ("libgcc", "libc")])
    runtime_base = _flash_bytes([s for s in baseline if s.group in ("libgcc", "libc")])
    bench = _flash_bytes([s for s in sections if s.group in ("bench", "crt", "fill")])
    bench_base = _flash_bytes([s for s in baseline if s.group in ("bench", "crt", "fill")])
    return Flash(
        estimator=sum(by_object.values()),
        by_object=dict(sorted(by_object.items(), key=lambda item: -item[1])),
        functions=functions,
        float_library=_flash_bytes([s for s in sections if s.group == "libm"]),
        runtime=runtime - runtime_base,
        bench=bench - bench_base,
        total=_flash_bytes(sections),
        baseline=_flash_bytes(baseline),
    )


# --- figures --------------------------------------------------------------------------------


@dataclass(frozen=True)
class Cycles:
    """Cycles per update of a set of samples."""

    samples: int
    mean: float
    max: int
    p50: float
    p99: float

    @staticmethod
    def of(values: NDArray[np.uint32]) -> Cycles:
        if len(values) == 0:
            return Cycles(0, float("nan"), 0, float("nan"), float("nan"))
        return Cycles(
            len(values),
            float(values.mean()),
            int(values.max()),
            float(np.percentile(values, 50)),
            float(np.percentile(values, 99)),
        )


@dataclass(frozen=True)
class Report:
    """An estimator on the ATmega328P over one or more recordings."""

    estimator: str
    all: Cycles  #: every fused sample
    with_mag: Cycles  #: samples with a magnetometer reading
    without_mag: Cycles  #: samples without one
    stages: dict[str, Cycles]  #: per stage marked (the update's own part is "update")
    flash: Flash
    ram: Ram
    slowest: tuple[int, int]  #: (recording, sample) of the slowest update, both from 0
    quaternions: list[NDArray[np.float32]] = field(repr=False)  #: the AVR's output per recording

    def ms(self, cycles: float) -> float:
        """Milliseconds at 16 MHz."""
        return cycles / FREQUENCY_HZ * 1e3

    def text(self) -> str:
        c = self.all
        lines = [
            f"{self.estimator} on the ATmega328P at 16 MHz (simavr), {c.samples} samples",
            f"  cycles per update: mean {c.mean:,.0f} ({self.ms(c.mean):.2f} ms), max {c.max:,} "
            f"({self.ms(c.max):.2f} ms), median {c.p50:,.0f}, 99th percentile {c.p99:,.0f}",
            f"  with a magnetometer sample: mean {self.with_mag.mean:,.0f}, max {self.with_mag.max:,} "
            f"({self.with_mag.samples} samples)",
            f"  without: mean {self.without_mag.mean:,.0f}, max {self.without_mag.max:,} "
            f"({self.without_mag.samples} samples)",
            f"  slowest: recording {self.slowest[0]}, sample {self.slowest[1]}",
        ]
        for name, stage in self.stages.items():
            lines.append(f"  stage {name}: mean {stage.mean:,.0f}, max {stage.max:,}")
        f, r = self.flash, self.ram
        lines += [
            f"  flash: estimator {f.estimator:,} B, float library {f.float_library:,} B, other runtime "
            f"{f.runtime:,} B, bench adapter {f.bench:,} B; whole program {f.total:,} B "
            f"(baseline {f.baseline:,} B, Uno {UNO_FLASH_BYTES:,} B)",
            "  estimator objects: " + ", ".join(f"{name} {size:,}" for name, size in f.by_object.items()),
            "  largest functions: " + ", ".join(f"{name} {size:,}" for name, size in f.functions[:5]),
            f"  RAM: state {r.state} B, static {r.static} B (estimator objects {r.static_estimator} B), "
            f"stack {r.stack} B under the update, {r.stack_program} B for the program",
        ]
        return "\n".join(lines)


@dataclass(frozen=True)
class Recording:
    """Sensor arrays as laban.estimators.estimate takes them."""

    gyr: ArrayLike  #: (N, 3) rad/s, body frame, calibrated
    acc: ArrayLike  #: (N, 3) m/s²
    mag: ArrayLike | None  #: (N, 3) µT, NaN rows where the magnetometer has no new sample
    dt: ArrayLike | float  #: s, one value or (N,)


def bench(estimator: str, gyr: ArrayLike, acc: ArrayLike, mag: ArrayLike | None, dt: ArrayLike | float) -> Report:
    """Runs an estimator's bench program over one recording; returns its report."""
    return bench_recordings(estimator, [Recording(gyr, acc, mag, dt)])


def bench_recordings(estimator: str, recordings: Sequence[Recording], jobs: int = 1) -> Report:
    """Runs an estimator's bench program over each recording (a fresh estimator each,
    `jobs` simulations at a time); the figures pool every sample of every recording."""
    if estimator not in ESTIMATORS:
        raise ValueError(f"unknown estimator {estimator!r}: choose one of {', '.join(ESTIMATORS)}")
    if not recordings:
        raise ValueError("give at least one recording")
    elf = _need(program(estimator))
    inputs = [records(r.gyr, r.acc, r.mag, r.dt) for r in recordings]
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        runs = list(pool.map(lambda rows: run(elf, rows), inputs))
    has_mag = [np.all(np.isfinite(rows[:, 6:9]), axis=1) for rows in inputs]
    cycles = np.concatenate([r.cycles for r in runs])
    mask = np.concatenate(has_mag)
    total = cycles[:, 0]
    names = stage_names()
    stages = {names.get(n, f"stage {n}"): Cycles.of(cycles[:, n]) for n in range(1, STAGES) if np.any(cycles[:, n])}
    first = runs[0].summary
    static_estimator = sum(
        s.size
        for s in map_sections(program(estimator).with_suffix(".map"))
        if s.group == "core" and s.output in (".data", ".bss")
    )
    ram = Ram(
        state=int(first["state_bytes"]),
        static=int(first["static_end"]) - SRAM_START,
        static_estimator=static_estimator,
        stack=int(max(r.stack.max() for r in runs)),
        stack_program=int(first["ramend"]) + 1 - min(int(r.summary["stack_lowest_address"]) for r in runs),
    )
    worst = int(np.argmax(total))
    starts = np.cumsum([0] + [len(r.cycles) for r in runs])
    recording = int(np.searchsorted(starts, worst, side="right")) - 1
    return Report(
        estimator,
        Cycles.of(total),
        Cycles.of(total[mask]),
        Cycles.of(total[~mask]),
        stages,
        flash(estimator),
        ram,
        (recording, worst - int(starts[recording])),
        [r.outputs for r in runs],
    )


def twin_recording(scenario: str, duration: float, rate: float, seed: int = 1) -> Recording:
    """A twin scenario on a board with the datasheets' noise and no other error (so no
    calibration is needed), the HMC5883L's 75 Hz samples with NaN rows between them.

    The twin makes the MPU6050's rates with its DLPF on (1 kHz / (1 + SMPLRT_DIV): 200,
    250, 333 Hz...). Another rate below 1 kHz, such as 400 Hz (which the chip gives only
    with the DLPF off), is the twin's 1 kHz recording resampled: gyroscope and
    accelerometer interpolated linearly (the DLPF has removed what lies above 188 Hz),
    each magnetometer sample on the first row at or after its time."""
    from laban import twin
    from laban.logfile import Log
    from laban.twin.imu import INTERNAL_RATE_HZ, sample_rate_divider

    def simulate(at: float) -> Log:
        ideal_imu, ideal_mag = twin.ImuErrors.ideal(), twin.MagnetometerErrors.ideal()
        return twin.simulate(scenario, duration, at, seed, imu_errors=ideal_imu, magnetometer_errors=ideal_mag).log

    try:
        sample_rate_divider(rate)
    except ValueError:
        if not 0.0 < rate < INTERNAL_RATE_HZ:
            raise
    else:
        log = simulate(rate)
        return Recording(log.gyr, log.acc, log.mag, 1.0 / rate)
    log = simulate(INTERNAL_RATE_HZ)
    t = np.arange(0.0, log.t[-1], 1.0 / rate)
    gyr = np.column_stack([np.interp(t, log.t, column) for column in log.gyr.T])
    acc = np.column_stack([np.interp(t, log.t, column) for column in log.acc.T])
    mag = np.full((len(t), 3), np.nan)
    assert log.mag is not None
    present = np.all(np.isfinite(log.mag), axis=1)
    rows = np.ceil(log.t[present] * rate - 1e-6).astype(int)
    keep = rows < len(t)
    mag[rows[keep]] = log.mag[present][keep]
    return Recording(gyr, acc, mag, 1.0 / rate)


#: The recordings `make bench` and the budget check take the figures on: twin scenarios
#: that run every path of an estimator (turns with linear acceleration; pushes while
#: turning slowly; objects passing by the magnetometer during a compass tour).
BENCH_SCENARIOS: tuple[str, ...] = ("random", "accel-bursts", "magnetic-disturbance")
BENCH_DURATION_S = 20.0
BENCH_RATES_HZ: tuple[float, ...] = (200.0, 400.0)
BENCH_SEED = 1


def bench_twin(
    estimator: str,
    rate: float,
    scenarios: Sequence[str] = BENCH_SCENARIOS,
    duration: float = BENCH_DURATION_S,
    seed: int = BENCH_SEED,
    jobs: int = 2,
) -> Report:
    """An estimator over the twin's scenarios at one IMU rate (the magnetometer at 75 Hz)."""
    recordings = [twin_recording(name, duration, rate, seed) for name in scenarios]
    return bench_recordings(estimator, recordings, jobs=jobs)


def _cycles_cell(cycles: float) -> str:
    return f"{cycles:,.0f} ({cycles / FREQUENCY_HZ * 1e3:.2f} ms)"


def markdown(reports: dict[tuple[str, float], Report]) -> list[str]:
    """The ATmega328P section of docs/benchmarks.md: reports by (estimator, IMU rate)."""
    keys = list(reports)
    budget = BUDGET
    header = "| figure | " + " | ".join(f"{e} {rate:g} Hz" for e, rate in keys) + " | budget (laban) |"
    rule = "|---|" + "---:|" * len(keys) + "---:|"

    def row(label: str, cell: Any, limit: str = "") -> str:
        return f"| {label} | " + " | ".join(cell(reports[k], k[1]) for k in keys) + f" | {limit} |"

    stage_labels = sorted({name for r in reports.values() for name in r.stages})
    first = reports[keys[0]]
    scenarios = ", ".join(BENCH_SCENARIOS)
    lines = [
        "## ATmega328P (simavr)",
        "",
        f"Each estimator's C code, compiled for the ATmega328P with avr-gcc -Os (the core's flags, "
        f"tools/check_targets.sh) and avr-libc's float library, run cycle by cycle in simavr at 16 MHz "
        f"(sim/, [docs/avr.md](avr.md)), with the default settings. Recordings: the twin's {scenarios}, "
        f"{BENCH_DURATION_S:g} s each, a board with the datasheets' noise (seed {BENCH_SEED}), the "
        "HMC5883L at 75 Hz (NaN rows between its samples); 400 Hz is the twin's 1 kHz recording resampled. "
        "Simulated cycles are exact and the same on every machine. ms = cycles at 16 MHz. The budget is "
        "the default estimator's (issue 8); seed is shown beside it for comparison.",
        "",
        header,
        rule,
        row(
            "cycles per sample, mean", lambda r, _: _cycles_cell(r.all.mean), f"≤ {_cycles_cell(budget['cycles_mean'])}"
        ),
        row("cycles per sample, max", lambda r, _: _cycles_cell(r.all.max), f"≤ {_cycles_cell(budget['cycles_max'])}"),
        row("mean with a magnetometer sample", lambda r, _: _cycles_cell(r.with_mag.mean)),
        row("mean without", lambda r, _: _cycles_cell(r.without_mag.mean)),
        row("max with / without", lambda r, _: f"{r.with_mag.max:,} / {r.without_mag.max:,}"),
        row("median / 99th percentile", lambda r, _: f"{r.all.p50:,.0f} / {r.all.p99:,.0f}"),
        *(
            row(
                f"stage {name}, mean / max",
                lambda r, _, name=name: (
                    f"{r.stages[name].mean:,.0f} / {r.stages[name].max:,}" if name in r.stages else "—"
                ),
            )
            for name in stage_labels
        ),
        row("CPU time at this rate", lambda r, rate: f"{100.0 * r.all.mean * rate / FREQUENCY_HZ:.0f} %"),
        row("samples", lambda r, _: f"{r.all.samples:,} ({r.with_mag.samples:,} with a field)"),
        "",
        "Flash and RAM, bytes (the same at every rate). Flash: the estimator's own code and constants "
        "(its src/core objects, after the linker drops what is not called), the float routines it pulls in "
        "(avr-libc's libm), and the whole bench program; the baseline is the bench without an estimator "
        f"({first.flash.baseline:,} B). Stack: the update's, below its caller; the program's, from the top of SRAM.",
        "",
        "| figure | " + " | ".join(ESTIMATORS) + " | budget (laban) |",
        "|---|" + "---:|" * len(ESTIMATORS) + "---:|",
    ]
    by_estimator = {e: next(reports[k] for k in keys if k[0] == e) for e in ESTIMATORS if any(k[0] == e for k in keys)}

    def size_row(label: str, value: Any, limit: str = "") -> str:
        return f"| {label} | " + " | ".join(value(r) for r in by_estimator.values()) + f" | {limit} |"

    lines += [
        size_row("flash: estimator's code", lambda r: f"{r.flash.estimator:,}", f"≤ {budget['flash_estimator']:,}"),
        size_row("flash: float routines", lambda r: f"{r.flash.float_library:,}"),
        size_row("flash: whole program", lambda r: f"{r.flash.total:,}", f"Uno: {UNO_FLASH_BYTES:,}"),
        size_row("RAM: state", lambda r: f"{r.ram.state:,}", f"≤ {budget['state']}"),
        size_row("RAM: static (.data + .bss), program", lambda r: f"{r.ram.static:,}"),
        size_row("stack: update", lambda r: f"{r.ram.stack:,}", f"≤ {budget['stack']}"),
        size_row("stack: program", lambda r: f"{r.ram.stack_program:,}", f"SRAM: {UNO_SRAM_BYTES:,}"),
        "",
    ]
    for name, r in by_estimator.items():
        objects = ", ".join(f"{o} {size:,}" for o, size in r.flash.by_object.items())
        functions = ", ".join(f"{f} {size:,}" for f, size in r.flash.functions[:4])
        lines.append(f"- {name}: objects {objects}; largest functions {functions}.")
    verdicts = []
    for (e, rate), r in reports.items():
        if e == "laban":
            over = over_budget(r)
            verdicts.append(f"at {rate:g} Hz " + ("within every limit" if not over else "over in " + ", ".join(over)))
    lines += ["", "laban against the budget: " + "; ".join(verdicts) + ".", ""]
    return lines


def over_budget(report: Report) -> list[str]:
    """The figures of a report that exceed BUDGET, each with its value and limit."""
    checks = [
        ("mean cycles", report.all.mean, BUDGET["cycles_mean"]),
        ("max cycles", report.all.max, BUDGET["cycles_max"]),
        ("estimator flash", report.flash.estimator, BUDGET["flash_estimator"]),
        ("state", report.ram.state, BUDGET["state"]),
        ("stack", report.ram.stack, BUDGET["stack"]),
    ]
    return [f"{name} ({value:,.0f} > {limit:,})" for name, value, limit in checks if value > limit]


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--estimator", choices=ESTIMATORS, default="laban")
    parser.add_argument("--scenario", default="random", help="a twin scenario (laban simulate --help lists them)")
    parser.add_argument("--duration", type=float, default=20.0, help="s")
    parser.add_argument("--rate", type=float, default=200.0, help="IMU rate, Hz (the magnetometer runs at 75 Hz)")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args(argv)
    recording = twin_recording(args.scenario, args.duration, args.rate, args.seed)
    try:
        report = bench_recordings(args.estimator, [recording])
    except AvrBenchError as error:
        parser.exit(1, f"error: {error}\n")
    print(f"{args.scenario}, {args.duration:g} s at {args.rate:g} Hz, seed {args.seed}:")
    print(report.text())


if __name__ == "__main__":
    main()
