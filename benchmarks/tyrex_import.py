"""What `laban import tyrex` finds on every trial (Android and iOS) of the smartphone
benchmark, as the Markdown tables of docs/datasets.md, and how long the import takes.

    python benchmarks/tyrex_import.py [--root ../shared/data/tyrex]
"""

from __future__ import annotations

import argparse
import time
import warnings
from pathlib import Path

import numpy as np

from laban.evaluation.tyrex import trial_folders
from laban.tyrex import TyrexImport, import_tyrex
from laban.tyrex.calibrate import SensorCalibration

ROOT = Path(__file__).resolve().parents[1]


def rows(results: list[TyrexImport]) -> list[str]:
    lines = [
        "| trial | rows | Hz | truth | scored | calibration | phone→body ° (windows) | room tilt ° (windows) | "
        "room x heading ° (windows, trusted) | time check ms (r at best / at file) | notes |",
        "|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---|",
    ]
    for result in results:
        log, c, tilt, heading, check = (
            result.log,
            result.phone_to_body,
            result.room_tilt,
            result.room_heading,
            result.time_check,
        )
        assert log.truth is not None
        truth = np.all(np.isfinite(log.truth), axis=1).mean()
        scored = (log.extra["movement"] > 0).mean()
        notes = []
        if log.meta["gyro_gaps"] != "none":
            notes.append(f"gyroscope gaps: {log.meta['gyro_gaps']}")
        if log.meta["accel_saturated"] != "none":
            notes.append(f"accelerometer saturated: {log.meta['accel_saturated']}")
        dropped = str(log.meta["dropped_samples"])
        if not dropped.startswith("gyroscope.txt 0, accelerometer.txt 0, magnetometer.txt 0"):
            notes.append(dropped)
        if log.meta["excluded_intervals_s"] != "none":
            notes.append(f"excluded {log.meta['excluded_intervals_s']} s")
        lines.append(
            f"| {result.name.removeprefix('Guillaume_Nexus5_')} | {len(log)} | {log.rate_hz:.1f} | {100 * truth:.0f} % "
            f"| {100 * scored:.0f} % | {result.calibration.day or 'phone'} | {c.angle_deg:.2f} ({c.scatter_deg:.2f}) "
            f"| {tilt.angle_deg:.2f} ({tilt.scatter_deg:.2f}) | {heading.room_x_heading_deg:.1f} "
            f"({heading.scatter_deg:.1f}, {heading.trusted_percent:.0f} %) | {check.disagreement_ms:+.0f} "
            f"({check.correlation_best:.3f} / {check.correlation_file:.3f}) | {'; '.join(notes)} |"
        )
    return lines


def frame_rows(results: list[TyrexImport]) -> list[str]:
    """The frame check's figures (laban.tyrex.checks) per trial."""
    lines = [
        "| trial | rows at rest | \\|f\\| at rest m/s² | field dip at rest ° (rows) | mean f from the room's z ° "
        "| field dip in the levelled room ° | gyroscope fit residual |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]
    for result in results:
        f = result.frame_check
        lines.append(
            f"| {result.name.removeprefix('Guillaume_Nexus5_')} | {f.rest_rows} | {f.gravity_at_rest_ms2:.2f} "
            f"| {f.dip_at_rest_deg:.1f} ({f.dip_rows}) | {f.room_tilt_deg:.2f} | {f.room_dip_deg:.1f} "
            f"| {f.gyro_residual:.3f} |"
        )
    return lines


def calibration_rows(calibrations: dict[tuple[str, str], SensorCalibration]) -> list[str]:
    lines = ["| phone, day | gyroscope (calib_gyr) | magnetometer (calib_mag) |", "|---|---|---|"]
    for (device, day), calibration in sorted(calibrations.items()):
        gyro = calibration.quality["gyro"].split(": ", 1)[1]
        mag = calibration.quality["mag"].split(": ", 1)[1]
        lines.append(f"| {device} {day} | {gyro} | {mag} |")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--root", type=Path, default=ROOT.parent / "shared/data/tyrex", help="the benchmark's root")
    args = parser.parse_args()
    calibrations: dict[tuple[str, str], SensorCalibration] = {}
    results = []
    start = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for folder in trial_folders(args.root):
            results.append(import_tyrex(folder, calibrations=calibrations))
    elapsed = time.perf_counter() - start
    print("\n".join(rows(results)))
    print()
    print("\n".join(frame_rows(results)))
    print()
    print("\n".join(calibration_rows(calibrations)))
    print()
    for warning in caught:
        print(f"warning: {warning.message}")
    print(f"\n{len(results)} trials imported in {elapsed:.1f} s ({elapsed / len(results):.2f} s per trial)")


if __name__ == "__main__":
    main()
