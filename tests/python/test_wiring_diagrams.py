"""The wiring diagrams (docs/images/wiring-*.svg) connect what docs/firmware.md's table says.

The drawing is read back as geometry: a pin is a gold dot with its label after it, a
wire a run of coloured lines; two lines are one net when an end of one lies on the
other. Each net must join exactly the pins of the table (5V-VCC, GND-GND, A4-SDA,
A5-SCL), whole, and no other pin.
"""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree
from pathlib import Path

import pytest

IMAGES = Path(__file__).resolve().parents[2] / "docs" / "images"
SVG = "{http://www.w3.org/2000/svg}"
PIN_COLOUR = "#d4af37"
#: A pin's square is 16 px: a wire ending within this distance of its centre is on it.
PIN_REACH = 8.0

#: docs/firmware.md's wiring table: the Arduino's pin label, and the modules' pins on it.
TABLE = {"5V": {"VCC", "VCC_IN"}, "GND": {"GND"}, "A4 = SDA": {"SDA"}, "A5 = SCL": {"SCL"}}
#: Module pins on each diagram (one entry per module).
MODULES = {"wiring-gy521-gy271.svg": 2, "wiring-gy87.svg": 1}

Segment = tuple[float, float, float, float]


def _read(name: str) -> tuple[list[tuple[str, str, float, float]], dict[str, list[Segment]]]:
    root = ElementTree.parse(IMAGES / name).getroot()
    elements = list(root)
    pins = []
    for i, element in enumerate(elements):
        if element.tag == SVG + "circle" and element.get("fill") == PIN_COLOUR:
            label = next(e for e in elements[i + 1 :] if e.tag == SVG + "text")
            side = "arduino" if label.get("text-anchor") == "end" else "module"  # the Arduino's labels end at its pins
            pins.append((side, label.text or "", float(element.get("cx", "0")), float(element.get("cy", "0"))))
    wires: dict[str, list[Segment]] = {}
    for element in elements:
        if element.tag == SVG + "line" and element.get("class") == "wire":
            ends = tuple(float(element.get(k, "0")) for k in ("x1", "y1", "x2", "y2"))
            wires.setdefault(element.get("stroke", ""), []).append(ends)  # type: ignore[arg-type]
    return pins, wires


def _on(x: float, y: float, segment: Segment, reach: float = 0.5) -> bool:
    x1, y1, x2, y2 = segment
    return min(x1, x2) - reach <= x <= max(x1, x2) + reach and min(y1, y2) - reach <= y <= max(y1, y2) + reach


def _nets(segments: list[Segment]) -> list[list[Segment]]:
    """Groups the lines of one colour into nets (lines touching end to line)."""
    nets: list[list[Segment]] = []
    for segment in segments:
        ends = [(segment[0], segment[1]), (segment[2], segment[3])]
        touching = [
            net
            for net in nets
            if any(any(_on(x, y, other) for x, y in ends) for other in net)
            or any(_on(x, y, segment) for other in net for x, y in ((other[0], other[1]), (other[2], other[3])))
        ]
        merged = [segment] + [s for net in touching for s in net]
        nets = [net for net in nets if not any(net is t for t in touching)] + [merged]
    return nets


@pytest.mark.parametrize("name", sorted(MODULES))
def test_every_wire_joins_the_pins_of_the_wiring_table(name: str) -> None:
    pins, wires = _read(name)
    assert len(wires) == len(TABLE), f"{name}: {len(wires)} wire colours, the table has {len(TABLE)} wires"
    wired_pins: set[tuple[str, str, float, float]] = set()
    for colour, segments in wires.items():
        nets = _nets(segments)
        assert len(nets) == 1, f"{name}: the {colour} wire is broken into {len(nets)} pieces"
        on_wire = [pin for pin in pins if any(_on(pin[2], pin[3], s, PIN_REACH) for s in nets[0])]
        arduino = [label for side, label, _, _ in on_wire if side == "arduino"]
        assert len(arduino) == 1, f"{name}: the {colour} wire reaches Arduino pins {arduino}"
        modules = [label for side, label, _, _ in on_wire if side == "module"]
        assert len(modules) == MODULES[name], f"{name}: the {colour} wire reaches {modules}"
        assert set(modules) <= TABLE[arduino[0]], f"{name}: {arduino[0]} is wired to {modules}"
        wired_pins.update(on_wire)
    assert len(wired_pins) == len(TABLE) * (1 + MODULES[name]), f"{name}: pins on wires {sorted(wired_pins)}"
