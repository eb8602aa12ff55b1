"""Roadmap build time per paper scenario: median and range of N runs, with the machine.

Run: ``make roadmap-bench`` or ``.venv/bin/python benchmarks/roadmap_bench.py [N]``.
Times are wall-clock seconds of ``build_roadmap`` (C-free slices, convex regions, edges,
start/goal lookup) and, separately, of ``value_iteration``.
"""

from __future__ import annotations

import os
import platform
import statistics
import sys
import time
from pathlib import Path

import vimiqp  # noqa: F401  (before numpy: pins its kernels, vimiqp.numerics)

# isort: split
import shapely

from vimiqp.roadmap import build_roadmap, value_iteration
from vimiqp.scenario.reader import load_scenario

PAPER = ("block-pivot", "corridor", "peg", "t-unpeg", "unpeg", "unpeg-traversal")
SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"


def cpu_model() -> str:
    """The CPU model name, as the benchmark command reports it."""
    from vimiqp.runs.bench import machine_info

    return str(machine_info()["cpu"])


def timed(func, *args) -> tuple[float, object]:
    t0 = time.perf_counter()
    result = func(*args)
    return time.perf_counter() - t0, result


def main(runs: int = 5) -> None:
    print(f"machine: {os.cpu_count()} cores, {cpu_model()}; Python {platform.python_version()}, "
          f"shapely {shapely.__version__} (GEOS {shapely.geos_version_string})")
    print(f"{'scenario':<16} {'slices':>6} {'regions':>7} {'edges':>5} {'VI':>3} "
          f"{'build median':>12} {'min':>8} {'max':>8} {'VI median':>10}")
    for name in PAPER:
        path = SCENARIOS / f"{name}.yaml"
        if not path.exists():
            print(f"{name:<16} (missing)")
            continue
        scenario = load_scenario(path)
        builds, vis = [], []
        for _ in range(runs):
            t_build, roadmap = timed(build_roadmap, scenario)
            t_vi, values = timed(value_iteration, roadmap)
            builds.append(t_build)
            vis.append(t_vi)
        print(f"{name:<16} {len(roadmap.slices):>6} {len(roadmap.regions):>7} "
              f"{len(roadmap.edges):>5} {values.iterations:>3} "
              f"{statistics.median(builds):>11.4f}s {min(builds):>7.4f}s {max(builds):>7.4f}s "
              f"{statistics.median(vis) * 1e3:>8.3f}ms")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
