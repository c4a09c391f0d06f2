#!/usr/bin/env python3
"""Benchmark: MPI speed-up of a scene with 1 and N ranks (decomposePar, simple).

Runs the same case from the same initial state serially and decomposed
over ``--ranks`` ranks (the run driver's path: decomposePar, mpirun,
reconstructPar), for ``--sim-time`` simulated seconds at a fixed time step
(so both runs take the same steps), and prints wall seconds per simulated
second and the speed-up. Run it alone on the machine: the ranks need free
cores.

Usage::

    python scripts/bench_mpi.py [--scene size] [--cells 5500] [--ranks 2]
        [--sim-time 0.5] [-o docs/results/mpi_bench.csv]
"""

from __future__ import annotations

import argparse
import io
import json
import sys
import tempfile
from pathlib import Path

from cases.run import run_case
from cases.scene import load_scene
from cases.variants import case_folder, prepare_case
from postprocess.tables import write_table


def bench(scene_name: str, cells: int, ranks: int, sim_time: float, workdir: Path) -> list[dict]:
    rows, first = [], None
    for n in (1, ranks):
        scene = load_scene(scene_name, cells=cells, end_time=sim_time,
                           write_interval=sim_time, n_procs=n, adjust_time_step=False,
                           delta_t=1e-3)
        case = prepare_case(scene, case_folder(workdir, f"{n} ranks"), first)
        first = first or case
        rc = run_case(case, resume=False, end_time=sim_time, out=io.StringIO())
        status = json.loads((case / "postProcessing" / "run_status.json").read_text())
        rows.append({"ranks": n, "cells": cells, "status": "finished" if rc == 0
                     else status["status"], "sim_time_s": status["sim_seconds_total"],
                     "steps": status["steps"],
                     "wall_s_per_sim_s": status["wall_seconds_total"] / status["sim_seconds_total"]})
    for r in rows:
        r["speed_up"] = rows[0]["wall_s_per_sim_s"] / r["wall_s_per_sim_s"]
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", default="size")
    parser.add_argument("--cells", type=int, default=5500)
    parser.add_argument("--ranks", type=int, default=2)
    parser.add_argument("--sim-time", type=float, default=0.5)
    parser.add_argument("-o", "--output", type=Path)
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="bench_mpi_") as tmp:
        rows = bench(args.scene, args.cells, args.ranks, args.sim_time, Path(tmp))
    for r in rows:
        print(f"{r['ranks']} rank(s), {r['cells']} cells: {r['status']}, {r['steps']} steps,"
              f" {r['wall_s_per_sim_s']:.0f} wall s per simulated s, speed-up {r['speed_up']:.2f}")
    if args.output:
        write_table(args.output, rows)
    return 0 if all(r["status"] == "finished" for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
