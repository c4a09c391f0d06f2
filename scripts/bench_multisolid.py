#!/usr/bin/env python3
"""Benchmark: the cost of the three-phase drum against the two-phase one.

Runs, on one core and the same mesh, for the same simulated interval:

- the monodisperse scene in twoPhaseEulerFoam (air + one solid);
- the same scene in reactingMultiphaseEulerFoam with the multi-solid
  library (one solid: the cost of the N-phase solver itself);
- the size scene (air + 175 um + 1000 um) in reactingMultiphaseEulerFoam;

and prints wall seconds per simulated second, steps, mean time step, wall
seconds per step, the ratio to the two-phase case, and where the time goes
(OpenFOAM's profiling: the largest shares of the solver's time).

Usage::

    python scripts/bench_multisolid.py [--cells 5500] [--sim-time 3]
        [-o docs/results/multisolid_bench.csv]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

from bench_timestep import bench
from postprocess.tables import write_table

VARIANTS: dict[str, dict] = {
    "two-phase (twoPhaseEulerFoam)": {"scene": "monodisperse", "solver": "twoPhaseEulerFoam"},
    "one solid (reactingMultiphaseEulerFoam)": {
        "scene": "monodisperse", "solver": "reactingMultiphaseEulerFoam"},
    "two solids (size scene)": {"scene": "size"},
}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cells", type=int, default=5500)
    parser.add_argument("--sim-time", type=float, default=3.0, help="simulated seconds per case")
    parser.add_argument("-o", "--output", type=Path)
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="bench_ms_") as tmp:
        rows = bench("monodisperse", args.cells, args.sim_time, Path(tmp), VARIANTS, profile=True)
    base = rows[0]["wall_s"] / rows[0]["sim_time_s"]
    for r in rows:
        r.pop("speed_up_vs_fixed", None)
        r["wall_s_per_sim_s"] = r["wall_s"] / r["sim_time_s"]
        r["wall_s_per_step"] = r["wall_s"] / r["steps"]
        r["cost_vs_two_phase"] = r["wall_s_per_sim_s"] / base
    for r in rows:
        print(f"{r['variant']}: {r['cells']} cells, {r['status']}, {r['wall_s_per_sim_s']:.1f}"
              f" wall s per simulated s, {r['steps']} steps (mean dt {r['mean_dt_s']:.2e} s,"
              f" {1e3 * r['wall_s_per_step']:.0f} ms/step), {r['cost_vs_two_phase']:.2f}x the"
              f" two-phase case, mass drift {r['mass_drift']:.1e}, max solids"
              f" {r['max_solids']:.3f}\n    time split: {r['profile']}")
    if args.output:
        write_table(args.output, rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
