"""The sample rate `laban monitor` shows, from lines fed through pyserial's loopback
into the monitor's real Port (no simulator needed)."""

from __future__ import annotations

import serial

from laban.calibration.calfile import checksum
from laban.firmware.monitor import Monitor
from laban.firmware.recorder import Port


def test_the_sample_rate_holds_when_stat_lines_come_late() -> None:
    """The board sends STAT once a second, each up to 250 ms late (docs/protocol.md):
    samples counted between two STAT lines would read 150-250 Hz at 200 Hz. Counted over
    the last ten, the rate is within 250 ms / 10 s = 2.5 % (no simulator: the lines
    through pyserial's loopback into the monitor's real Port)."""
    handle = serial.serial_for_url("loop://", timeout=0.01)
    monitor = Monitor(Port("loop", handle))
    sequence = 0

    def send(body: str) -> None:
        nonlocal sequence
        framed = f"LB{body.split(',', 1)[0]},{sequence}" + ("," + body.split(",", 1)[1] if "," in body else "")
        handle.write(f"${framed}*{checksum(framed):02X}\n".encode())
        sequence += 1

    rate = 200
    late = [0, 50] * 7  # samples: on time, then 250 ms late, alternately
    rates = []
    for second in range(len(late)):
        for index in range(second * rate, (second + 1) * rate):
            send(f"RAW,{index},0,0,4096,0,0,0,0,,,")
            if index == second * rate + late[second]:
                send("STAT,fifo=0,lost=0,late=0,bus=0,mag=75,load=50")
            if handle.in_waiting > 2000:
                state = monitor.poll()
        state = monitor.poll()
        while handle.in_waiting:
            state = monitor.poll()
        rates.append(state.sample_rate_hz)
    assert state.samples == rate * len(late) and state.stats == len(late)
    assert rates[-1] is not None and abs(rates[-1] - rate) <= 0.025 * rate, rates
