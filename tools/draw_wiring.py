"""Draws the wiring diagrams of docs/firmware.md and the README as SVG files.

    python tools/draw_wiring.py docs/images

writes wiring-gy521-gy271.svg (the seed's two modules) and wiring-gy87.svg (the
one-board GY-87). The pins are drawn in the order printed on the modules; the four
wires run on a bus, a dot where a pin joins it.
"""

from __future__ import annotations

import sys
from pathlib import Path

#: Wire colours, in the legend's order.
COLOURS = {"5V": "#d62728", "GND": "#222222", "SDA": "#1f77b4", "SCL": "#e6a700"}
#: The Arduino's pins top to bottom, as the modules print them (VCC, GND, SCL, SDA).
ORDER = ("5V", "GND", "SCL", "SDA")
#: The bus's vertical lanes, x in px.
LANES = {"5V": 330, "GND": 380, "SCL": 430, "SDA": 480}
#: Module pins a wire goes to (the Arduino's 5V is the module's VCC or VCC_IN).
SUPPLY_PINS = ("VCC", "VCC_IN")

Point = tuple[int, int]


def _start(title: str, width: int, height: int) -> list[str]:
    return [
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {width} {height}" width="{width}" '
        f'height="{height}" font-family="DejaVu Sans, Arial, sans-serif">',
        f'<rect width="{width}" height="{height}" fill="#ffffff"/>',
        f'<text x="20" y="30" font-size="18" font-weight="bold" fill="#222">{title}</text>',
    ]


def _arduino(x: int, y: int) -> tuple[list[str], dict[str, Point]]:
    svg = [
        f'<rect x="{x}" y="{y}" width="200" height="300" rx="12" fill="#00878f" stroke="#005c61" stroke-width="2"/>',
        f'<text x="{x + 100}" y="{y + 34}" font-size="18" font-weight="bold" fill="#fff" '
        'text-anchor="middle">Arduino</text>',
        f'<text x="{x + 100}" y="{y + 56}" font-size="14" fill="#e0f7f7" text-anchor="middle">'
        "Uno / Nano (ATmega328P)</text>",
        f'<rect x="{x + 20}" y="{y + 100}" width="80" height="80" fill="#222" rx="4"/>',
        f'<text x="{x + 60}" y="{y + 145}" font-size="10" fill="#bbb" text-anchor="middle">ATmega328P</text>',
    ]
    pins = {}
    for i, name in enumerate(ORDER):
        pin_y = y + 80 + i * 50
        label = {"SDA": "A4 = SDA", "SCL": "A5 = SCL"}.get(name, name)
        svg += [
            f'<rect x="{x + 186}" y="{pin_y - 8}" width="16" height="16" fill="#111" stroke="#aaa"/>',
            f'<circle cx="{x + 194}" cy="{pin_y}" r="4" fill="#d4af37"/>',
            f'<text x="{x + 178}" y="{pin_y + 5}" font-size="14" fill="#fff" text-anchor="end">{label}</text>',
        ]
        pins[name] = (x + 202, pin_y)
    return svg, pins


def _module(
    x: int, y: int, name: str, subtitle: str, pin_names: tuple[str, ...], colour: str
) -> tuple[list[str], dict[str, Point], int]:
    height = 54 + 28 * len(pin_names)
    svg = [
        f'<rect x="{x}" y="{y}" width="230" height="{height}" rx="8" fill="{colour}" stroke="#0d2a5a" '
        'stroke-width="2"/>',
        f'<text x="{x + 115}" y="{y + 26}" font-size="16" font-weight="bold" fill="#fff" '
        f'text-anchor="middle">{name}</text>',
        f'<text x="{x + 115}" y="{y + 44}" font-size="12" fill="#dde" text-anchor="middle">{subtitle}</text>',
    ]
    pins = {}
    for i, pin in enumerate(pin_names):
        pin_y = y + 62 + i * 28
        wired = pin in COLOURS or pin in SUPPLY_PINS
        svg += [
            f'<rect x="{x - 2}" y="{pin_y - 7}" width="14" height="14" fill="#111" stroke="#aaa"/>',
            f'<circle cx="{x + 5}" cy="{pin_y}" r="3.5" fill="#d4af37"/>',
            f'<text x="{x + 20}" y="{pin_y + 5}" font-size="13" fill="{"#fff" if wired else "#aab"}">{pin}</text>',
        ]
        pins[pin] = (x - 2, pin_y)
    return svg, pins, height


def _module_pin(pins: dict[str, Point], wire: str) -> Point:
    if wire == "5V":
        return next(pins[p] for p in SUPPLY_PINS if p in pins)
    return pins[wire]


def _bus(arduino: dict[str, Point], modules: list[dict[str, Point]]) -> list[str]:
    svg = []
    for wire in ORDER:
        points = [arduino[wire]] + [_module_pin(m, wire) for m in modules]
        lane, colour = LANES[wire], COLOURS[wire]
        ys = [y for _, y in points]
        svg.append(
            f'<line class="wire" x1="{lane}" y1="{min(ys)}" x2="{lane}" y2="{max(ys)}" stroke="{colour}" '
            'stroke-width="4" stroke-linecap="round"/>'
        )
        for x, y in points:
            svg += [
                f'<line class="wire" x1="{min(x, lane)}" y1="{y}" x2="{max(x, lane)}" y2="{y}" stroke="{colour}" '
                'stroke-width="4" stroke-linecap="round"/>',
                f'<circle cx="{lane}" cy="{y}" r="6" fill="{colour}" stroke="#fff" stroke-width="1.5"/>',
            ]
    return svg


def _legend(x: int, y: int, notes: list[str]) -> list[str]:
    svg = []
    for i, (wire, colour) in enumerate(COLOURS.items()):
        svg += [
            f'<line x1="{x + i * 110}" y1="{y}" x2="{x + i * 110 + 28}" y2="{y}" stroke="{colour}" stroke-width="4"/>',
            f'<text x="{x + i * 110 + 34}" y="{y + 5}" font-size="13" fill="#222">{wire}</text>',
        ]
    svg += [f'<text x="{x}" y="{y + 28 + i * 20}" font-size="13" fill="#333">{n}</text>' for i, n in enumerate(notes)]
    return svg


def two_modules() -> str:
    """The seed's wiring: a GY-521 and a GY-271 on one I²C bus."""
    svg = _start("GY-521 (MPU6050) + GY-271 (HMC5883L / QMC5883L) on an Uno or Nano", 860, 700)
    board, arduino = _arduino(30, 60)
    gy521 = ("VCC", "GND", "SCL", "SDA", "XDA", "XCL", "AD0", "INT")
    imu, imu_pins, imu_height = _module(590, 50, "GY-521", "MPU6050, I²C 0x68", gy521, "#1a4fa0")
    gy271 = ("VCC", "GND", "SCL", "SDA", "DRDY")
    mag, mag_pins, _ = _module(590, 80 + imu_height, "GY-271", "HMC5883L 0x1E or QMC5883L 0x0D", gy271, "#6a1b9a")
    svg += board + imu + mag + _bus(arduino, [imu_pins, mag_pins])
    x, y = imu_pins["AD0"]
    svg.append(
        f'<polyline points="{x},{y} {x - 30},{y} {x - 30},{imu_pins["GND"][1] + 8}" fill="none" stroke="#555" '
        'stroke-width="2" stroke-dasharray="5,4"/>'
    )
    svg += _legend(
        30,
        590,
        [
            "AD0 to GND (dashed; most GY-521 pull it low already): address 0x68; AD0 high gives 0x69.",
            "Both modules have their own 3.3 V regulator and I²C pull-ups: power them from 5V.",
            "XDA, XCL, INT and DRDY stay unconnected: Laban reads the FIFO and the status registers.",
            "Keep the compass a few cm from motors, batteries and steel screws.",
        ],
    )
    return "\n".join([*svg, "</svg>", ""])


def gy87() -> str:
    """The GY-87: MPU6050, HMC5883L (behind the MPU6050) and BMP180 on one board."""
    svg = _start("GY-87 (MPU6050 + HMC5883L + BMP180 on one board) on an Uno or Nano", 860, 480)
    board, arduino = _arduino(30, 60)
    pins = ("VCC_IN", "3.3V", "GND", "SCL", "SDA", "FSYNC", "INTA", "DRDY")
    module, module_pins, _ = _module(590, 60, "GY-87", "MPU6050 0x68, HMC5883L behind it", pins, "#1b5e20")
    svg += board + module + _bus(arduino, [module_pins])
    svg += _legend(
        30,
        400,
        [
            "The HMC5883L sits on the MPU6050's auxiliary bus: Laban turns on the MPU6050's I²C bypass",
            "(register 0x37 bit 1, its I²C master off), then finds the compass at 0x1E by itself.",
            "Leave 3.3V, FSYNC, INTA and DRDY unconnected.",
        ],
    )
    return "\n".join([*svg, "</svg>", ""])


def main(folder: str) -> None:
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    (out / "wiring-gy521-gy271.svg").write_text(two_modules(), encoding="utf-8")
    (out / "wiring-gy87.svg").write_text(gy87(), encoding="utf-8")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "docs/images")
