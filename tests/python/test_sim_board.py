"""The simulated board (sim/board/, laban.firmware, docs/sim.md): the firmware-in-the-loop
harness runs a probe sketch (sim/board/probes/BoardProbe) that does to the virtual chips,
the serial port and the EEPROM what the firmware will, and these tests check the answers
against the chips' datasheets, the twin's register bytes and the serial line's timing.

Everything here is simulated time and deterministic (the same calls give the same lines
at the same cycles), so cycle-level figures are asserted; wall-clock speed is not.
"""

from __future__ import annotations

import itertools
import re
import subprocess
import zlib
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from laban import _core, hmc5883l, qmc5883l
from laban.firmware import (
    SimBoard,
    SimBoardEndedError,
    SimBoardError,
    SimBoardTimeoutError,
    feed_from_simulation,
    read_feed,
    write_feed,
)
from laban.firmware.feed import Feed, hmc5883l_bytes, qmc5883l_bytes
from laban.twin import Simulation, simulate

ROOT = Path(__file__).resolve().parents[2]
HARNESS = ROOT / "build" / "sim" / "laban-board"
PROBE = ROOT / "build" / "sim" / "probes" / "BoardProbe" / "BoardProbe.ino.elf"
TWI_POLL = ROOT / "build" / "sim" / "probes" / "TwiPoll" / "TwiPoll.ino.elf"
F = 16_000_000
#: 115200 baud as the Arduino core sets it (U2X, UBRR 16): 17 × 8 cycles a bit, 10 bits a frame.
FRAME_CYCLES = 17 * 8 * 10
#: MPU6050 at 200 Hz as the firmware sets it: SMPLRT_DIV 4, CONFIG 1 (DLPF 188 Hz),
#: GYRO_CONFIG 0x08 (±500 °/s), ACCEL_CONFIG 0x10 (±8 g): the twin's own settings.
MPU_200HZ = "w 68 19 04 01 08 10"


@pytest.fixture(scope="module", autouse=True)
def built() -> None:
    for path in (HARNESS, PROBE, TWI_POLL):
        if not path.is_file():
            pytest.fail(f"{path} is missing: run make sim")


@pytest.fixture(scope="module")
def twin() -> Simulation:
    """6 s of the twin's random turns at 200 Hz (the magnetometer at 75 Hz), board seed 11."""
    return simulate("random", 6.0, rate=200.0, seed=11)


@pytest.fixture(scope="module")
def feed(twin: Simulation) -> Feed:
    return feed_from_simulation(twin)


def board(setup: str = "gy521+gy271", **options: object) -> SimBoard:
    return SimBoard(PROBE, setup, harness=HARNESS, **options)  # type: ignore[arg-type]


@pytest.fixture
def gy521(twin: Simulation) -> Iterator[SimBoard]:
    with board(simulation=twin) as b:
        b.wait_line(b"boot")
        yield b


def registers(b: SimBoard, address: int, register: int, count: int) -> bytes:
    """The probe's "r": a register read with a repeated START; fails on a bus error."""
    line = b.command(f"r {address:x} {register:x} {count}", b"r ", timeout=0.5)
    status, got, data, _ = line.text.split()[1:]
    assert (status, got) == (b"0", str(count).encode()), f"read of 0x{address:02x}/0x{register:02x} failed: {line}"
    return bytes.fromhex(data.decode())


def write(b: SimBoard, address: int, register: int, *values: int) -> None:
    line = b.command(f"w {address:x} {register:x} " + " ".join(f"{v:x}" for v in values), b"w ", timeout=0.5)
    assert line.text.split()[1] == b"0", f"write to 0x{address:02x}/0x{register:02x} failed: {line}"


def present(b: SimBoard, address: int) -> bool:
    return b.command(f"p {address:x}", b"p ", timeout=0.5).text == b"p 0"


# --- the harness --------------------------------------------------------------------


def test_power_on_and_reset_causes_reach_the_firmware() -> None:
    """MCUSR as the chip sets it: PORF at power-on, EXTRF after the reset pin, PORF again
    after a power cycle; the simulated clock runs on across resets."""
    with board() as b:
        first = b.wait_line(b"boot")
        assert first.text == b"boot 01"
        b.run(0.01)
        before = b.cycle
        b.reset()
        assert b.wait_line(b"boot").text == b"boot 02"
        b.reset("power")
        assert b.wait_line(b"boot").text == b"boot 01"
        assert b.cycle > before
        summary = b.stop()
    assert [cause for _, cause in b.resets] == ["external", "power"]
    assert summary["resets"] == 2
    assert [r["cause"] for r in summary["reset_log"]] == ["external", "power"]


def test_a_watchdog_reset_is_seen_and_named() -> None:
    with board() as b:
        b.wait_line(b"boot")
        b.send_line("W")
        b.wait_line(b"W ok")
        sent = b.cycle
        assert b.wait_line(b"boot").text == b"boot 08"  # WDRF
        ((t, cause),) = b.resets
    assert cause == "watchdog"
    assert 0.015 <= t - sent / F < 0.03  # WDTO_15MS: 16 ms nominal


def test_a_reset_at_a_simulated_time() -> None:
    with board(reset_at=[0.05, 0.08]) as b:
        b.run(0.1)
        boots = [line for line in b.lines if line.text.startswith(b"boot")]
    assert [line.text for line in boots] == [b"boot 01", b"boot 02", b"boot 02"]
    assert [round(t, 4) for t, _ in b.resets] == [0.05, 0.08]
    assert [cause for _, cause in b.resets] == ["reset-at", "reset-at"]
    assert 0.05 < boots[1].t < 0.06


def test_the_summary_counts_what_happened(gy521: SimBoard) -> None:
    registers(gy521, 0x68, 0x75, 1)
    registers(gy521, 0x1E, 0x0A, 3)
    summary = gy521.stop()
    assert summary["ended"] == "quit"
    assert summary["cycles"] == gy521.cycle
    assert summary["simulated_s"] == pytest.approx(gy521.cycle / F, abs=1e-6)
    assert summary["wall_s"] > 0
    devices = summary["i2c"]["devices"]
    assert devices["MPU6050@68"]["transactions"] == 1
    assert devices["MPU6050@68"]["transfers"] == 2
    assert (devices["MPU6050@68"]["bytes_written"], devices["MPU6050@68"]["bytes_read"]) == (1, 1)
    assert (devices["HMC5883L@1E"]["bytes_written"], devices["HMC5883L@1E"]["bytes_read"]) == (1, 3)
    sent = sum(len(line.text) + 2 for line in gy521.lines)
    assert summary["uart"]["bytes_out"] == sent
    assert summary["uart"]["bytes_in"] == len("r 68 75 1\nr 1e a 3\n")
    assert summary["uart"]["frame_cycles"] == FRAME_CYCLES
    assert summary["feed"]["mpu6050_records"] == 1200


def test_the_same_inputs_give_the_same_outputs_and_cycles(twin: Simulation) -> None:
    def session() -> tuple[list[tuple[bytes, int]], int, int]:
        with board(simulation=twin) as b:
            b.wait_line(b"boot")
            write(b, 0x68, 0x6B, 0x00)
            write(b, 0x68, 0x19, 0x04, 0x01, 0x08, 0x10)
            b.send_line("m 68 20")
            for _ in range(20):
                b.wait_line(b"m ")
            registers(b, 0x1E, 0x03, 6)
            summary = b.stop()
        return [(line.text, line.cycle) for line in b.lines], summary["cycles"], summary["uart"]["bytes_out"]

    assert session() == session()


def test_the_summary_gives_the_stack_peak_and_the_cycles() -> None:
    """The probe's "s N" recurses N calls deep, 64 bytes of locals a frame, and prints SP in
    the deepest frame: that is the lowest SP of the run (nothing lower runs meanwhile),
    and each call costs the same bytes. The frame set-up writes SPH, then SPL, whose half
    old, half new value in between is not a stack use. At 20 calls the stack runs into
    the sketch's .bss, and free_bytes says so."""

    def peak(depth: int) -> tuple[int, dict[str, int], int]:
        with board() as b:
            b.wait_line(b"boot")
            sp = int(b.command(f"s {depth}", b"s ").text.split()[1])
            b.run(0.01)
            summary = b.stop()
        return sp, summary["stack"], summary["cycles"]

    sizes = subprocess.run(["avr-size", str(PROBE)], capture_output=True, text=True, check=True).stdout
    data, bss = (int(v) for v in sizes.splitlines()[1].split()[1:3])
    peaks = {depth: peak(depth) for depth in (0, 1, 8, 20)}
    for depth, (sp, stack, cycles) in peaks.items():
        assert stack["ramend"] == 0x8FF and stack["static_bytes"] == data + bss
        assert stack["lowest_sp"] == sp, depth
        assert stack["peak_bytes"] == 0x8FF - sp
        assert stack["free_bytes"] == sp + 1 - (0x100 + data + bss)
        assert cycles > 0.01 * F
    frame = peaks[0][0] - peaks[1][0]
    assert 64 < frame < 80
    assert peaks[0][0] - peaks[8][0] == 8 * frame
    assert peaks[8][1]["free_bytes"] > 0 > peaks[20][1]["free_bytes"]


def test_harness_errors_are_one_line_with_an_exit_code(tmp_path: Path) -> None:
    def run(*arguments: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run([str(HARNESS), *arguments], capture_output=True, text=True, timeout=60)

    missing = run(str(tmp_path / "none.elf"))
    assert missing.returncode == 2 and "cannot open the firmware" in missing.stderr
    (tmp_path / "text.elf").write_text("not an ELF\n")
    assert "not an ELF file" in run(str(tmp_path / "text.elf")).stderr
    assert run("--setup", "gy999", str(PROBE)).returncode == 2
    assert "unknown option --fast" in run("--fast", str(PROBE)).stderr
    too_big = run("--flash-size", "262144", str(PROBE))
    assert too_big.returncode == 2 and "--flash-size is an even number of bytes" in too_big.stderr
    (tmp_path / "bad.feed").write_bytes(b"LBFEED00" + bytes(56))
    bad = run("--feed", str(tmp_path / "bad.feed"), str(PROBE))
    assert bad.returncode == 2 and "is not a feed file" in bad.stderr
    (tmp_path / "short.eeprom").write_bytes(bytes(100))
    short = run("--eeprom", str(tmp_path / "short.eeprom"), str(PROBE))
    assert short.returncode == 2 and "is not 1024 bytes" in short.stderr
    for result in (missing, bad, short):
        assert len(result.stderr.strip().splitlines()) == 1
        assert result.stderr.startswith("laban-board: error: ")


def test_a_crash_ends_the_run_with_its_place() -> None:
    with board() as b:
        b.wait_line(b"boot")
        b.send_line("z")
        with pytest.raises(SimBoardError, match=r"crashed at PC 0x8000") as error:
            b.wait_line(b"never")
    assert error.value.exit_code == 4


def test_a_larger_flash_runs_the_same_program() -> None:
    """--flash-size gives room to a development build; a program that fits runs as before,
    and its jump past 32 KB runs on through erased flash (0xFFFF words) to the end of the
    64 KB given, where the part has no more program memory: the crash is reported there,
    not at 0x8000 as on the ATmega328P's own 32 KB."""
    with board(flash_size=65536) as b:
        b.wait_line(b"boot")
        b.send_line("z")
        with pytest.raises(SimBoardError, match=r"crashed at PC 0x10000"):
            b.wait_line(b"never", timeout=0.2)


def test_a_program_that_stops_ends_the_run() -> None:
    with board() as b:
        b.wait_line(b"boot")
        b.send_line("q")
        b.wait_line(b"q ok")
        with pytest.raises(SimBoardEndedError, match=r"ended \(program\)"):
            b.wait_line(b"never", timeout=0.1)
        assert b.stop()["ended"] == "program"


def test_a_wait_runs_out_of_simulated_time() -> None:
    with board() as b:
        b.wait_line(b"boot")
        start = b.cycle
        with pytest.raises(SimBoardTimeoutError, match=r"within 0.25 s of simulated time"):
            b.wait_line(b"never", timeout=0.25)
        assert b.cycle - start == pytest.approx(0.25 * F, abs=64)


def test_the_feed_ends_the_run_or_holds_its_last_sample(tmp_path: Path) -> None:
    short = simulate("static", 0.3, rate=200.0, seed=4)
    with board(simulation=short) as b:
        b.run(1.0)
        assert b.ended == "feed"
        assert b.time == pytest.approx(0.3, abs=1e-4)
    with board(simulation=short, at_end="hold") as b:
        b.wait_line(b"boot")
        write(b, 0x68, 0x6B, 0x00)
        write(b, 0x68, 0x19, 0x04, 0x01, 0x08, 0x10)
        b.run(0.5)
        assert b.ended is None
        assert registers(b, 0x68, 0x3B, 14) == bytes(short.imu.bursts[-1])


def test_raw_mode_passes_the_serial_port_through(tmp_path: Path) -> None:
    summary = tmp_path / "summary.json"
    result = subprocess.run(
        [str(HARNESS), "--duration", "0.1", "--summary", str(summary), str(PROBE)],
        input=b"p 68\np 1e\np 0d\n",
        capture_output=True,
        timeout=60,
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout == b"boot 01\r\np 0\r\np 0\r\np 2\r\n"
    assert '"ended": "duration"' in summary.read_text()


# --- I2C timing ----------------------------------------------------------------------


def test_i2c_takes_the_time_a_real_bus_takes() -> None:
    """An SCL period is 16 + 2·TWBR cycles (TWPS 0): 40 at 400 kHz, 160 at 100 kHz; a byte
    takes nine. A 14-byte register read (START, SLA+W, register, repeated START, SLA+R, 14
    bytes, STOP) is 156 periods on the bus, 390 µs at 400 kHz, plus the firmware's time
    between bytes (Wire's interrupt), which does not depend on the clock."""

    def burst(clock: int) -> tuple[list[float], float, float]:
        with board(trace_i2c=True) as b:
            b.wait_line(b"boot")
            b.command(f"c {clock}", b"c ok")
            elapsed = int(b.command("r 68 3b 14", b"r ").text.split()[-1])
            device = b.stop()["i2c"]["devices"]["MPU6050@68"]
        assert (device["transactions"], device["bytes_written"], device["bytes_read"]) == (1, 1, 14)
        reads = [float(t) * 1e6 for t in re.findall(r"i2c ([0-9.]+) s: read 0x", b.log)]
        return reads, elapsed, device["bus_us"]

    fast_reads, fast, fast_bus = burst(400_000)
    slow_reads, slow, slow_bus = burst(100_000)
    assert len(fast_reads) == len(slow_reads) == 14
    # Byte after byte: nine periods plus the same interrupt routine at either clock.
    fast_steps, slow_steps = np.diff(fast_reads), np.diff(slow_reads)
    # (The routine starts a few cycles later when the main loop is inside micros(), whose
    # cli() Wire's timeout polls: up to 2 µs. A bit more or less per byte would be 7.5 µs.)
    assert np.ptp(fast_steps) < 2.0 and np.ptp(slow_steps) < 2.0
    assert np.median(slow_steps) - np.median(fast_steps) == pytest.approx(9 * (10.0 - 2.5), abs=2.0)
    assert 22.5 < np.median(fast_steps) < 22.5 + 10.0
    # The whole read: at least the bus's 156 periods (the START's own before the count).
    assert 155 * 2.5 <= fast_bus < 155 * 2.5 + 17 * 10.0
    assert 155 * 10.0 <= slow_bus < 155 * 10.0 + 17 * 10.0
    assert slow - fast == pytest.approx(156 * 7.5, rel=0.03)  # the firmware's micros()


def test_a_polling_driver_reads_the_datasheets_status_at_the_bus_time() -> None:
    """TWSR holds its new status when TWINT rises (simavr 1.6's own TWI gave the data
    phase's 0x28 after SLA+W), and a byte takes nine SCL periods: 9 × 40 cycles at
    400 kHz against the START's one period; the polling loop costs the same in each."""
    result = subprocess.run([str(HARNESS), "--duration", "0.01", str(TWI_POLL)], capture_output=True, timeout=60)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.decode().split("\r\n")
    steps = [tuple(int(v, 16 if i == 0 else 10) for i, v in enumerate(line.split())) for line in lines[:6]]
    assert [status for status, _ in steps] == [0x08, 0x18, 0x28, 0x10, 0x40, 0x58]
    start, *rest = (cycles for _, cycles in steps)
    assert 40 < start < 40 + 32
    assert [cycles - start for cycles in rest] == [320, 320, 0, 320, 320]
    assert lines[6] == "value 68"


# --- MPU6050 ---------------------------------------------------------------------------


def test_mpu6050_identity_reset_values_and_address() -> None:
    with board() as b:
        b.wait_line(b"boot")
        assert registers(b, 0x68, 0x75, 1) == b"\x68"
        assert registers(b, 0x68, 0x6B, 1) == b"\x40"  # asleep after power-on
        assert registers(b, 0x68, 0x19, 4) == bytes(4)
        assert not present(b, 0x69)
    with board(mpu_address=0x69, mpu_id=0x98) as b:
        b.wait_line(b"boot")
        assert not present(b, 0x68)
        assert registers(b, 0x69, 0x75, 1) == b"\x98"


def test_mpu6050_pointer_increments_through_a_burst(gy521: SimBoard) -> None:
    write(gy521, 0x68, 0x19, 0x04, 0x01, 0x08, 0x10)
    assert registers(gy521, 0x68, 0x19, 4) == bytes([0x04, 0x01, 0x08, 0x10])
    write(gy521, 0x68, 0x7E, 0x11, 0x22, 0x33)  # 0x7E, 0x7F, then 0x00
    assert registers(gy521, 0x68, 0x7E, 3) == bytes([0x11, 0x22, 0x33])
    write(gy521, 0x68, 0x6B, 0x80)  # DEVICE_RESET: every register to its reset value
    assert registers(gy521, 0x68, 0x19, 4) == bytes(4)
    assert registers(gy521, 0x68, 0x6B, 1) == b"\x40"


def test_mpu6050_asleep_takes_no_samples(gy521: SimBoard) -> None:
    write(gy521, 0x68, 0x19, 0x04, 0x01, 0x08, 0x10)
    gy521.command("d 20", b"d ok")
    assert registers(gy521, 0x68, 0x3A, 1) == b"\x00"
    assert registers(gy521, 0x68, 0x3B, 14) == bytes(14)
    write(gy521, 0x68, 0x6B, 0x00)
    gy521.command("d 20", b"d ok")
    assert registers(gy521, 0x68, 0x3A, 1) == b"\x01"  # DATA_RDY
    assert registers(gy521, 0x68, 0x3A, 1) == b"\x00"  # cleared by the read
    assert registers(gy521, 0x68, 0x3B, 14) != bytes(14)


def test_mpu6050_samples_are_the_twins_bursts_in_order(gy521: SimBoard, feed: Feed) -> None:
    """The probe polls DATA_RDY and reads each sample: 60 consecutive twin samples, none
    missed or repeated, each read after its sampling instant (5 ms apart)."""
    write(gy521, 0x68, 0x19, 0x04, 0x01, 0x08, 0x10)
    write(gy521, 0x68, 0x6B, 0x00)
    gy521.send_line("m 68 60")
    lines = [gy521.wait_line(b"m ") for _ in range(60)]
    bursts = feed.mpu["burst"]
    first = feed.mpu_index_at(lines[0].cycle)
    for k, line in enumerate(lines):
        index = first + k
        assert bytes.fromhex(line.text[2:].decode()) == bytes(bursts[index]), f"sample {k}"
        assert int(feed.mpu["cycle"][index]) < line.cycle
    assert np.all(np.diff(feed.mpu["cycle"][first : first + 60]) == 80_000)
    assert len({bytes(b) for b in bursts[first : first + 60]}) == 60  # real data, all different


def test_mpu6050_burst_reads_one_sampling_instant() -> None:
    """At 100 kHz a 14-byte read takes 1.7 ms and the chip samples at 1 kHz, so samples
    come in the middle of every read: the data registers must still give one sample
    (the chip updates them only between transactions)."""
    fast = simulate("random", 1.0, rate=1000.0, seed=6)
    bursts = {bytes(b) for b in fast.imu.bursts}
    with board(simulation=fast) as b:
        b.wait_line(b"boot")
        b.command("c 100000", b"c ok")
        write(b, 0x68, 0x19, 0x00, 0x01, 0x08, 0x10)
        write(b, 0x68, 0x6B, 0x00)
        reads = [registers(b, 0x68, 0x3B, 14) for _ in range(20)]
    assert all(read in bursts for read in reads)
    assert len(set(reads)) == 20


def test_mpu6050_fifo_holds_whole_samples_in_register_order(gy521: SimBoard, feed: Feed) -> None:
    write(gy521, 0x68, 0x19, 0x04, 0x01, 0x08, 0x10)
    write(gy521, 0x68, 0x6A, 0x44)  # FIFO_EN, FIFO_RESET
    write(gy521, 0x68, 0x23, 0xF8)  # temperature, gyroscope, accelerometer
    write(gy521, 0x68, 0x6B, 0x00)
    gy521.command("d 50", b"d ok")
    write(gy521, 0x68, 0x6B, 0x40)  # asleep: the FIFO stops filling
    count = int.from_bytes(registers(gy521, 0x68, 0x72, 2), "big")
    assert count % 14 == 0 and 9 * 14 <= count <= 12 * 14
    # FIFO_COUNT_H loads both bytes; FIFO_COUNT_L alone gives the count last loaded.
    registers(gy521, 0x68, 0x74, 14)
    assert registers(gy521, 0x68, 0x73, 1)[0] == count & 0xFF
    assert int.from_bytes(registers(gy521, 0x68, 0x72, 2), "big") == count - 14
    count -= 14
    line = gy521.command(f"f 68 {count}", b"f ", timeout=0.5)
    content = bytes.fromhex(line.text[2:].decode())
    packets = [content[i : i + 14] for i in range(0, count, 14)]
    first = [bytes(b) for b in feed.mpu["burst"]].index(packets[0])
    assert packets == [bytes(feed.mpu["burst"][first + k]) for k in range(len(packets))]
    assert int.from_bytes(registers(gy521, 0x68, 0x72, 2), "big") == 0
    # Empty: FIFO_R_W gives the last byte popped again.
    assert registers(gy521, 0x68, 0x74, 3) == content[-1:] * 3


def test_mpu6050_fifo_selects_registers(gy521: SimBoard, feed: Feed) -> None:
    write(gy521, 0x68, 0x19, 0x04, 0x01, 0x08, 0x10)
    write(gy521, 0x68, 0x6A, 0x44)
    write(gy521, 0x68, 0x23, 0x48)  # XG_FIFO_EN and ACCEL_FIFO_EN: 8 bytes per sample
    write(gy521, 0x68, 0x6B, 0x00)
    gy521.command("d 30", b"d ok")
    write(gy521, 0x68, 0x6B, 0x40)
    count = int.from_bytes(registers(gy521, 0x68, 0x72, 2), "big")
    assert count % 8 == 0 and count >= 40
    content = bytes.fromhex(gy521.command(f"f 68 {count}", b"f ").text[2:].decode())
    selected = [bytes(b[0:6]) + bytes(b[8:10]) for b in feed.mpu["burst"]]
    first = selected.index(content[:8])
    assert content == b"".join(selected[first : first + count // 8])


def test_mpu6050_fifo_overflow_drops_the_oldest_bytes() -> None:
    """At 1 kHz the 1024-byte FIFO fills in 74 samples; past that the oldest bytes go,
    byte by byte, so the FIFO no longer starts at a sample (1024 = 73 × 14 + 2) and
    FIFO_OFLOW is set until INT_STATUS is read."""
    fast = simulate("random", 1.0, rate=1000.0, seed=5)
    stream = feed_from_simulation(fast).mpu["burst"].reshape(-1).tobytes()
    with board(simulation=fast) as b:
        b.wait_line(b"boot")
        write(b, 0x68, 0x19, 0x00, 0x01, 0x08, 0x10)
        write(b, 0x68, 0x6A, 0x44)
        write(b, 0x68, 0x23, 0xF8)
        write(b, 0x68, 0x6B, 0x00)
        b.command("d 150", b"d ok")
        write(b, 0x68, 0x6B, 0x40)
        assert registers(b, 0x68, 0x3A, 1) == b"\x11"  # FIFO_OFLOW, DATA_RDY
        assert registers(b, 0x68, 0x3A, 1) == b"\x00"
        assert registers(b, 0x68, 0x72, 2) == b"\x04\x00"
        content = bytes.fromhex(b.command("f 68 1024", b"f ", timeout=0.5).text[2:].decode())
        summary = b.stop()["i2c"]["devices"]["MPU6050@68"]
    start = stream.find(content)
    assert start > 0 and stream.count(content) == 1
    assert start % 14 == 12  # the last 2 bytes of one sample, then 73 whole ones
    assert summary["fifo_overflows"] > 0
    # Every byte pushed is in the FIFO or was dropped: whole samples in all.
    assert summary["fifo_bytes_dropped"] > 0 and (summary["fifo_bytes_dropped"] + 1024) % 14 == 0


# --- HMC5883L, its look-alike, the GY-87 bypass ------------------------------------------


def test_hmc5883l_identity_and_pointer_rules(gy521: SimBoard) -> None:
    """Reset values CRA 0x10, CRB 0x20, MODE 0x01; after register 8 the pointer goes back
    to 3, after 12 to 0; the identification registers read 'H', '4', '3'."""
    assert registers(gy521, 0x1E, 0x0A, 3) == b"H43"
    assert registers(gy521, 0x1E, 0x0A, 5) == b"H43" + bytes([0x10, 0x20])
    assert registers(gy521, 0x1E, 0x00, 2) == bytes([0x10, 0x20])
    data = registers(gy521, 0x1E, 0x03, 6)
    assert registers(gy521, 0x1E, 0x03, 8) == data + data[:2]
    write(gy521, 0x1E, 0x0A, 0x00, 0x00)  # read-only: ignored
    assert registers(gy521, 0x1E, 0x0A, 3) == b"H43"


def test_hmc5883l_continuous_data_are_the_twins(gy521: SimBoard, twin: Simulation, feed: Feed) -> None:
    write(gy521, 0x1E, 0x00, 0x18, 0x20, 0x00)  # 75 Hz, gain 1090 LSB/G, continuous
    assert registers(gy521, 0x1E, 0x03, 6) == bytes(6)  # no measurement yet
    gy521.command("d 20", b"d ok")
    seen = set()
    for _ in range(25):
        sent = gy521.cycle
        line = gy521.command("r 1e 3 6", b"r ")
        data = bytes.fromhex(line.text.split()[3].decode())
        candidates = range(feed.mag_index_at(sent), feed.mag_index_at(line.cycle) + 1)
        assert any(data == bytes(twin.magnetometer.data[i]) for i in candidates if i >= 0), line
        seen.add(data)
        gy521.command("d 9", b"d ok")
    assert len(seen) >= 15  # new samples at 75 Hz, read every ~13 ms


def test_hmc5883l_lock_holds_the_data_until_all_six_are_read(gy521: SimBoard) -> None:
    write(gy521, 0x1E, 0x00, 0x18, 0x20, 0x00)
    gy521.command("d 20", b"d ok")
    assert registers(gy521, 0x1E, 0x09, 1) == b"\x01"  # RDY
    first = registers(gy521, 0x1E, 0x03, 3)  # half the data: LOCK
    assert registers(gy521, 0x1E, 0x09, 1) == b"\x03"
    gy521.command("d 60", b"d ok")  # four measurements come meanwhile, held off
    rest = registers(gy521, 0x1E, 0x06, 3)
    assert registers(gy521, 0x1E, 0x09, 1) == b"\x01"  # unlocked
    held = first + rest
    assert registers(gy521, 0x1E, 0x03, 6) != held  # the waiting measurement came in at the STOP
    registers(gy521, 0x1E, 0x02, 1)  # reading the mode register locks too
    assert registers(gy521, 0x1E, 0x09, 1) == b"\x03"


def test_hmc5883l_ready_drops_before_each_measurement(twin: Simulation) -> None:
    """In continuous mode RDY stays set between measurements (the datasheet clears it
    only while new data are written, 250 µs); the look-alike's never shows it."""

    def polls(setup: str) -> bytes:
        with board(setup, simulation=twin) as b:
            b.wait_line(b"boot")
            write(b, 0x1E, 0x00, 0x18, 0x20, 0x00)
            b.command("d 20", b"d ok")
            return bytes.fromhex(b.command("P 1e 9 400", b"P ", timeout=1.0).text[2:].decode())

    status = polls("gy521+gy271")
    assert set(status) == {0x00, 0x01}
    drops = sum(1 for k in range(1, len(status)) if status[k] == 0 and status[k - 1] == 1)
    ones = status.count(1) / len(status)
    assert 3 <= drops <= 6  # 400 polls of ~190 µs: 76 ms, 5 to 6 measurements at 75 Hz
    assert 0.9 < ones < 1.0
    assert set(polls("da5883")) == {0x00}


def test_hmc5883l_single_measurement(gy521: SimBoard, twin: Simulation, feed: Feed) -> None:
    gy521.command("d 100", b"d ok")
    assert registers(gy521, 0x1E, 0x02, 1) == b"\x03"  # the power-on measurement is done: idle
    write(gy521, 0x1E, 0x02, 0x01)
    requested = gy521.cycle
    assert registers(gy521, 0x1E, 0x09, 1)[0] & 1 == 0  # no RDY until the measurement ends
    gy521.command("d 8", b"d ok")
    assert registers(gy521, 0x1E, 0x09, 1)[0] & 1 == 1
    assert registers(gy521, 0x1E, 0x02, 1) == b"\x03"
    data = registers(gy521, 0x1E, 0x03, 6)
    due = requested + 0.006 * F
    candidates = range(feed.mag_index_at(int(due) - 5 * FRAME_CYCLES * 12), feed.mag_index_at(int(due) + 1) + 1)
    assert any(data == bytes(twin.magnetometer.data[i]) for i in candidates)


def test_hmc5883l_gain_selects_the_counts(gy521: SimBoard, twin: Simulation, feed: Feed) -> None:
    write(gy521, 0x1E, 0x00, 0x18, 0xE0, 0x00)  # gain 7: 230 LSB/G
    gy521.command("d 30", b"d ok")
    sent = gy521.cycle
    line = gy521.command("r 1e 3 6", b"r ")
    data = bytes.fromhex(line.text.split()[3].decode())
    candidates = range(feed.mag_index_at(sent), feed.mag_index_at(line.cycle) + 1)
    assert any(data == bytes(feed.mag["hmc"][i, 7]) for i in candidates)
    decoded = hmc5883l.decode(np.frombuffer(data, np.uint8), hmc5883l.Hmc5883lGain.GAIN_8_1GA).magnetometer
    assert np.linalg.norm(decoded) == pytest.approx(np.linalg.norm(twin.magnetometer.chip_field[candidates[0]]), 0.05)


def test_da5883_look_alike_never_shows_ready(twin: Simulation) -> None:
    with board("da5883", simulation=twin) as b:
        b.wait_line(b"boot")
        assert registers(b, 0x1E, 0x0A, 3) == b"H43"
        write(b, 0x1E, 0x00, 0x18, 0x20, 0x00)
        b.command("d 50", b"d ok")
        assert registers(b, 0x1E, 0x03, 6) != bytes(6)  # it measures; only its status is silent


def test_gy87_magnetometer_is_behind_the_bypass(twin: Simulation) -> None:
    with board("gy87", simulation=twin) as b:
        b.wait_line(b"boot")
        assert present(b, 0x68)
        assert not present(b, 0x1E)
        write(b, 0x68, 0x37, 0x02)  # INT_PIN_CFG.I2C_BYPASS_EN
        assert registers(b, 0x1E, 0x0A, 3) == b"H43"
        write(b, 0x68, 0x6A, 0x20)  # USER_CTRL.I2C_MST_EN: the MPU6050 takes its auxiliary bus back
        assert not present(b, 0x1E)
        write(b, 0x68, 0x6A, 0x00)
        assert present(b, 0x1E)
        summary = b.stop()
    assert summary["i2c"]["nacks"]["0x1e"] == 2


# --- QMC5883L and QMC5883P ---------------------------------------------------------------


def test_qmc5883l_registers_status_and_data(twin: Simulation, feed: Feed) -> None:
    with board("qmc", simulation=twin) as b:
        b.wait_line(b"boot")
        assert not present(b, 0x1E)
        assert registers(b, 0x0D, 0x0D, 1) == b"\xff"
        assert registers(b, 0x0D, 0x09, 3) == bytes(3)  # standby after power-on
        write(b, 0x0D, 0x0A, 0x41)  # roll-over pointer, interrupt pin off
        write(b, 0x0D, 0x0B, 0x01)
        write(b, 0x0D, 0x09, 0x11)  # over-sample 512, ±8 G, 10 Hz, continuous
        b.command("d 120", b"d ok")
        sent = b.cycle
        line = b.command("r d 0 9", b"r ")
        burst = bytes.fromhex(line.text.split()[3].decode())
        assert burst[7:9] == burst[0:2]  # after register 6 the pointer rolled over to 0
        assert burst[6] & 0x01 == 0x01  # DRDY, read with the data it belongs to
        candidates = range(feed.mag_index_at(sent - 0.1 * F), feed.mag_index_at(line.cycle) + 1)
        assert any(burst[:6] == bytes(feed.mag["qmc"][i, 1]) for i in candidates)
        assert registers(b, 0x0D, 0x06, 1)[0] & 0x05 == 0  # reading the data cleared DRDY and DOR
        b.command("d 250", b"d ok")  # two measurements unread
        assert registers(b, 0x0D, 0x06, 1)[0] & 0x05 == 0x05  # DRDY and DOR
        write(b, 0x0D, 0x0A, 0x80)  # soft reset
        assert registers(b, 0x0D, 0x09, 2) == bytes(2)
        assert registers(b, 0x0D, 0x0D, 1) == b"\xff"


def test_qmc5883p_is_found_at_its_own_address() -> None:
    with board("qmc5883p") as b:
        b.wait_line(b"boot")
        assert not present(b, 0x0D) and not present(b, 0x1E)
        assert registers(b, 0x2C, 0x00, 1) == b"\x80"


@pytest.mark.parametrize(
    ("setup", "answering"),
    [
        ("gy521+gy271", {0x68, 0x1E}),
        ("gy87", {0x68}),
        ("qmc", {0x68, 0x0D}),
        ("nomag", {0x68}),
        ("nompu", {0x1E}),
        ("da5883", {0x68, 0x1E}),
        ("qmc5883p", {0x68, 0x2C}),
    ],
)
def test_each_setup_puts_its_chips_on_the_bus(setup: str, answering: set[int]) -> None:
    with board(setup) as b:
        b.wait_line(b"boot")
        found = {address for address in (0x0D, 0x1E, 0x2C, 0x68, 0x69) if present(b, address)}
    assert found == answering


def test_a_stuck_bus_times_out_and_the_board_runs_on() -> None:
    """SDA held low: no START completes; Wire's timeout (3 ms here) ends each transfer
    with status 5 and resets the TWI; the firmware and the simulation go on."""
    with board("stuck") as b:
        b.wait_line(b"boot")
        b.command("t 3000", b"t ok")
        for _ in range(3):
            line = b.command("r 68 75 1", b"r ", timeout=0.5)
            status, got, data, elapsed = line.text.split()[1:]
            assert (status, got, data) == (b"5", b"0", b"-")
            assert 3000 <= int(elapsed) < 3000 + 4000  # endTransmission's timeout, then requestFrom's
        assert b.command("p 1e", b"p ").text == b"p 5"
        before = b.cycle
        b.command("u", b"u ")
        assert b.cycle > before
        summary = b.stop()["i2c"]
    assert summary["starts"] == 0 and summary["starts_held_off"] >= 7
    assert all(device["transactions"] == 0 for device in summary["devices"].values())


# --- the serial port -------------------------------------------------------------------


def test_thousands_of_lines_come_out_without_a_stall() -> None:
    count, width = 4000, 24
    with board() as b:
        b.wait_line(b"boot")
        b.send_line(f"L {count} {width}")
        first = b.wait_line(b"L ")
        last = b.wait_line(f"L {count - 1} ".encode(), timeout=30.0)
        lines = [first, *b.lines[b.lines.index(first) + 1 : b.lines.index(last) + 1]]
    assert [int(line.text.split()[1]) for line in lines] == list(range(count))
    for i in (0, 1, count // 2, count - 1):
        assert lines[i].text[-width:] == bytes(ord("a") + (i + k) % 26 for k in range(width))
    # The line rate is the serial port's: every byte one frame time, back to back.
    sent = sum(len(line.text) + 2 for line in lines[1:])
    assert last.cycle - first.cycle == pytest.approx(sent * FRAME_CYCLES, rel=0.002)


@pytest.mark.parametrize(("baud", "frame"), [(250_000, 640), (500_000, 320), (1_000_000, 160)])
def test_the_baud_rate_sets_the_frame_time_both_ways(baud: int, frame: int) -> None:
    """U2X, UBRR = 7, 3, 1: 64, 32, 16 cycles a bit. The output is paced by the frame
    time as long as the firmware keeps up; at 1 Mbaud it does not (Print and
    HardwareSerial cost about 230 cycles a byte), and the line rate is the firmware's,
    never faster than the frames."""
    with board() as b:
        b.wait_line(b"boot")
        b.command(f"b {baud}", f"b {baud}".encode())
        b.send_line("L 200 40")
        lines = [b.wait_line(b"L ") for _ in range(200)]
        spans = [(later.cycle - earlier.cycle, len(later.text) + 2) for earlier, later in itertools.pairwise(lines)]
        assert all(cycles >= count * frame for cycles, count in spans)  # never faster than the line
        total = sum(cycles for cycles, _ in spans) / sum(count * frame for _, count in spans)
        if frame >= 320:
            assert total == pytest.approx(1.0, abs=0.002)  # back to back (a cycle or two of jitter)
        else:
            assert total > 1.2  # the firmware is slower than the line
        # Input back to back: at 1 Mbaud the echo (about 230 cycles a byte) falls behind
        # the 160-cycle frames and the core's 64-byte receive buffer would overflow after
        # about 200 bytes, so there the text is shorter than the buffer's worth of lag.
        count = 300 if frame >= 320 else 60
        text = bytes(np.random.default_rng(13).integers(48, 123, count, dtype=np.uint8))
        b.send_line(f"y {count}")
        b.run(0.001)
        start = b.cycle
        b.send(text)
        echo = b.wait_line(re.compile(rf"y {count}$".encode()))
        assert echo.text == text + f"y {count}".encode()
        if frame >= 640:  # the echo keeps up (at 500 kbaud it lags ~10%): the frames, "y N\r\n", a frame or two
            tail = len(f"y {count}\r\n")
            assert (count + tail) * frame <= echo.cycle - start <= (count + tail + 3) * frame
        uart = b.stop()["uart"]
    assert (uart["baud"], uart["frame_cycles"]) == (baud, frame)


def test_a_long_text_in_32_byte_pieces_arrives_intact() -> None:
    rng = np.random.default_rng(7)
    text = bytes(rng.integers(32, 127, 4096, dtype=np.uint8))
    with board() as b:
        b.wait_line(b"boot")
        b.send_line(f"x {len(text)}")
        for offset in range(0, len(text), 32):
            b.send(text[offset : offset + 32])
            b.wait_line(f"a {offset + 32}".encode(), timeout=0.2)
        line = b.wait_line(b"x ")
    assert line.text == f"x {len(text)} {zlib.crc32(text):X}".encode()


def test_input_arrives_at_the_line_rate_and_is_never_lost() -> None:
    """2000 bytes sent at once reach the firmware one frame time apart (it echoes them),
    with no XOFF stall: simavr's receive FIFO is never left full."""
    rng = np.random.default_rng(8)
    text = bytes(rng.integers(48, 123, 2000, dtype=np.uint8))
    with board() as b:
        b.wait_line(b"boot")
        b.send_line("y 2000")
        b.run(0.01)
        start = b.cycle
        b.send(text)
        end = b.wait_line(re.compile(rb"y 2000$"), timeout=1.0)  # the echo has no line end of its own
    assert end.text == text + b"y 2000"
    assert end.cycle - start == pytest.approx(len(text) * FRAME_CYCLES, rel=0.01)


# --- EEPROM ----------------------------------------------------------------------------


def eeprom_write(b: SimBoard, address: int, values: bytes) -> int:
    line = b.command(f"ew {address:x} " + " ".join(f"{v:x}" for v in values), b"ew ", timeout=1.0)
    assert line.text.split()[1] == str(len(values)).encode()
    return int(line.text.split()[2])


def eeprom_read(b: SimBoard, address: int, count: int) -> bytes:
    return bytes.fromhex(b.command(f"er {address:x} {count}", b"er ").text[3:].decode())


def test_eeprom_writes_take_their_time_and_persist(tmp_path: Path) -> None:
    path = tmp_path / "board.eeprom"
    data = bytes(np.random.default_rng(9).integers(0, 256, 24, dtype=np.uint8))
    with board(eeprom=path) as b:
        b.wait_line(b"boot")
        assert eeprom_read(b, 0x100, 8) == b"\xff" * 8  # a new EEPROM is erased
        elapsed = eeprom_write(b, 0x100, data)
        assert elapsed == pytest.approx(23 * 3400, abs=200)  # each byte waits for the one before (EEPE)
        assert eeprom_read(b, 0x100, len(data)) == data
        b.reset()
        b.wait_line(b"boot")
        assert eeprom_read(b, 0x100, len(data)) == data
        assert b.eeprom()[0x100 : 0x100 + len(data)] == data
        assert b.stop()["eeprom"]["writes"] == len(data)
    image = path.read_bytes()
    assert len(image) == 1024 and image[0x100 : 0x100 + len(data)] == data and image[:0x100] == b"\xff" * 0x100
    with board(eeprom=path) as b:
        b.wait_line(b"boot")
        assert eeprom_read(b, 0x100, len(data)) == data


@pytest.mark.parametrize("power", [False, True])
def test_a_reset_after_the_kth_eeprom_write_leaves_the_rest_unwritten(tmp_path: Path, power: bool) -> None:
    path = tmp_path / "board.eeprom"
    rng = np.random.default_rng(10)
    old = bytes(rng.integers(0, 256, 20, dtype=np.uint8))
    new = bytes(rng.integers(0, 256, 20, dtype=np.uint8))
    with board(eeprom=path) as b:
        b.wait_line(b"boot")
        eeprom_write(b, 0, old)
    option = "power_off_after_eeprom_writes" if power else "reset_after_eeprom_writes"
    with board(eeprom=path, **{option: 7}) as b:
        b.wait_line(b"boot")
        b.send_line("ew 0 " + " ".join(f"{v:x}" for v in new))
        boot = b.wait_line(b"boot", timeout=1.0)
        assert boot.text == (b"boot 01" if power else b"boot 02")
        assert not any(line.text.startswith(b"ew ") for line in b.lines)
        stored = eeprom_read(b, 0, 20)
        assert b.resets[0][1] == ("power-off-after-eeprom-writes" if power else "reset-after-eeprom-writes")
    # The 7th byte finishes after a reset (the datasheet); a power loss leaves it erased.
    assert stored[:6] == new[:6]
    assert stored[6] == (0xFF if power else new[6])
    assert stored[7:] == old[7:]


def test_resets_armed_during_a_run_cut_each_write_at_its_byte(tmp_path: Path) -> None:
    """What a test of interrupted calibration writes does: one board, one write cut at
    each byte in turn; the bytes before the cut are new, those after it old."""
    rng = np.random.default_rng(12)
    with board(eeprom=tmp_path / "board.eeprom") as b:
        b.wait_line(b"boot")
        for k in (1, 4, 8):
            old, new = bytes(rng.integers(0, 256, 8, dtype=np.uint8)), bytes(rng.integers(0, 256, 8, dtype=np.uint8))
            eeprom_write(b, 0x40, old)
            b.reset_after_eeprom_writes(k)
            b.send_line("ew 40 " + " ".join(f"{v:x}" for v in new))
            assert b.wait_line(b"boot", timeout=1.0).text == b"boot 02"
            assert eeprom_read(b, 0x40, 8) == new[:k] + old[k:]
        assert len(b.resets) == 3


# --- the feed ---------------------------------------------------------------------------


def test_the_feed_is_the_twins_bytes_at_exact_cycles(twin: Simulation, tmp_path: Path) -> None:
    path = write_feed(twin, tmp_path / "twin.feed")
    feed = read_feed(path)
    assert feed.frequency_hz == F and feed.mpu_period_cycles == 80_000
    assert (feed.mpu_sample_rate_divider, feed.mpu_config, feed.mpu_gyro_config, feed.mpu_accel_config) == (
        4,
        0x01,
        0x08,
        0x10,
    )
    assert np.array_equal(feed.mpu["burst"], twin.imu.bursts)
    assert np.array_equal(feed.mpu["cycle"], np.arange(len(twin.log.t), dtype=np.uint64) * 80_000)
    ready = np.rint((twin.magnetometer.measured_at + 0.006) * F).astype(np.uint64)
    assert np.array_equal(feed.mag["cycle"], ready)
    # The default gain's bytes are the twin's own; every gain decodes to the same field.
    assert np.array_equal(feed.mag["hmc"][:, 1], twin.magnetometer.data)
    for gain in hmc5883l.Hmc5883lGain:
        decoded = hmc5883l.decode(feed.mag["hmc"][:, int(gain)], gain)
        ok = decoded.valid
        lsb_ut = 100.0 / float(_core.hmc5883l_gain_lsb_per_gauss(gain))
        assert ok.sum() > 0.5 * len(ok)  # the highest gains overflow on part of the sphere
        assert np.abs(decoded.magnetometer[ok] - twin.magnetometer.chip_field[ok]).max() <= 0.5 * lsb_ut + 1e-4


def test_qmc5883l_counts_follow_the_range(twin: Simulation) -> None:
    field = twin.magnetometer.chip_field
    for qmc_range, lsb_per_gauss in (
        (qmc5883l.Qmc5883lRange.RANGE_2GA, 12000.0),
        (qmc5883l.Qmc5883lRange.RANGE_8GA, 3000.0),
    ):
        data, overflow = qmc5883l_bytes(field, qmc_range)
        decoded = qmc5883l.decode(data, None, qmc_range).magnetometer
        assert not overflow.any()
        assert np.abs(decoded - field).max() <= 0.5 * 100.0 / lsb_per_gauss + 1e-6
    strong = np.array([[400.0, 0.0, 0.0]])  # 4 G: beyond ±2 G, within ±8 G
    assert qmc5883l_bytes(strong, qmc5883l.Qmc5883lRange.RANGE_2GA)[1].tolist() == [True]
    assert qmc5883l_bytes(strong, qmc5883l.Qmc5883lRange.RANGE_8GA)[1].tolist() == [False]
    assert hmc5883l_bytes(strong, hmc5883l.Hmc5883lGain.GAIN_1_3GA)[0, :2].tobytes() == (-4096).to_bytes(
        2, "big", signed=True
    )


def test_a_rate_the_feed_was_not_made_for_is_reported_once(twin: Simulation) -> None:
    with board(simulation=twin) as b:
        b.wait_line(b"boot")
        write(b, 0x68, 0x19, 0x09, 0x01, 0x08, 0x10)  # 100 Hz against the feed's 200 Hz
        write(b, 0x68, 0x6B, 0x00)
        b.run(0.3)
        registers(b, 0x68, 0x3B, 14)  # the chip catches up with its clock when it is read
        summary = b.stop()
    warnings = [w for w in summary["warnings"] if "samples the MPU6050 every 10 ms" in w]
    assert len(warnings) == 1 and "the feed every 5 ms" in warnings[0]
    assert b.log.count("samples the MPU6050") == 1


def test_realtime_keeps_to_the_wall_clock() -> None:
    with board(realtime=True) as b:
        b.run(0.3)
        summary = b.stop()
    assert summary["wall_s"] >= 0.3


def test_i2c_trace_names_each_event() -> None:
    with board(trace_i2c=True) as b:
        b.wait_line(b"boot")
        registers(b, 0x68, 0x75, 1)
        present(b, 0x0D)
        b.stop()
    assert re.search(r"i2c [0-9.]+ s: 0x68 write: ACK \(MPU6050@68\)", b.log)
    assert re.search(r"0x0d write: NACK", b.log)
