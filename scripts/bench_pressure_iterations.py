#!/usr/bin/env python3
"""p_rgh's GAMG iteration cap: the same steps of a case under two caps, their cost and fields.

GAMG stops at ``maxIter`` when it cannot reach the absolute tolerance. A
solve that stalls at a round-off floor above ``pressure_tolerance`` (the
floor grows with the cell count and the flow) runs all of them for nothing.
This script copies one written time of a case (``--case``, ``--time``) into
``--workdir`` once for each cap (``--caps``, default 1000 (v1912's) and
200), runs ``--steps`` steps of the solver from it with the case's own
settings otherwise, and prints, per cap: the wall seconds, the p_rgh solves
and how many ran to the cap, and, against the first cap, the largest
difference of each field (``--fields``) beside its largest change over the
steps. Writes the table to ``-o`` (CSV).

Usage::

    python scripts/bench_pressure_iterations.py --case run/segregation_study/calibrated_density__default_closures \\
        --time 5.5 [--steps 20] [--caps 1000 200] [--workdir run/pressure_iterations]
        [-o docs/results/pressure_iterations.csv]
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import time as clock
from pathlib import Path

import numpy as np
from foamlib import FoamFile

from cases.casefiles import read_scene
from postprocess.logscan import SOLVING
from postprocess.tables import markdown_table, write_table



def field(case: Path, time: str, name: str) -> np.ndarray:
    """A written field's internal values."""
    return np.asarray(FoamFile(case / time / name)["internalField"], dtype=float)


def run_cap(source: Path, time: str, cap: int, steps: int, folder: Path) -> dict:
    """Run ``steps`` steps of ``source`` from ``time`` with GAMG capped at ``cap``."""
    if folder.exists():
        shutil.rmtree(folder)
    folder.mkdir(parents=True)
    for part in ("constant", "system", time):
        shutil.copytree(source / part, folder / part)
    fv = FoamFile(folder / "system" / "fvSolution")
    fv["solvers"]["p_rgh"]["maxIter"] = cap
    control = FoamFile(folder / "system" / "controlDict")
    dt = float(FoamFile(folder / time / "uniform" / "time")["deltaT"])
    # the same fixed steps under each cap, one write at the end, no function objects
    control["startFrom"] = "latestTime"
    control["stopAt"] = "endTime"
    control["endTime"] = float(time) + steps * dt
    control["adjustTimeStep"] = False
    control["deltaT"] = dt
    control["writeControl"] = "timeStep"
    control["writeInterval"] = steps
    control["functions"] = {}
    solver = read_scene(source).solver
    tic = clock.monotonic()
    with open(folder / f"log.{solver}", "w") as log:
        subprocess.run([solver], cwd=folder, stdout=log, stderr=subprocess.STDOUT, check=True)
    wall = clock.monotonic() - tic
    iterations = [int(n) for field, _, _, n in SOLVING.findall((folder / f"log.{solver}").read_text())
                  if field == "p_rgh" and n]
    end = min((p.name for p in folder.iterdir() if p.is_dir() and p.name != time
               and re.fullmatch(r"[0-9.eE+-]+", p.name)), key=float)
    return {"cap": cap, "wall_s": wall, "solves": len(iterations),
            "solves_at_cap": sum(n >= cap for n in iterations),
            "mean_iterations": float(np.mean(iterations)) if iterations else float("nan"),
            "end": end}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", type=Path, required=True)
    parser.add_argument("--time", required=True, help="the written time to start from")
    parser.add_argument("--steps", type=int, default=20)
    parser.add_argument("--caps", type=int, nargs="+", default=[1000, 200])
    parser.add_argument("--fields", nargs="+",
                        default=["alpha.light", "alpha.heavy", "U.light", "U.heavy", "p_rgh"])
    parser.add_argument("--workdir", type=Path, default=Path("run/pressure_iterations"))
    parser.add_argument("-o", "--output", type=Path,
                        default=Path("docs/results/pressure_iterations.csv"))
    args = parser.parse_args(argv)
    if args.steps < 1 or any(c < 1 for c in args.caps):
        parser.error("parameters 'steps' and 'caps' must be positive")
    if not (args.case / args.time).is_dir():
        parser.error(f"parameter 'time': {args.case / args.time} is not a written time")
    runs = [run_cap(args.case, args.time, cap, args.steps, args.workdir / f"cap_{cap}")
            for cap in args.caps]
    first = args.workdir / f"cap_{args.caps[0]}"
    rows = []
    for cap, r in zip(args.caps, runs):
        row = dict(r, steps=args.steps)
        here = args.workdir / f"cap_{cap}"
        for name in args.fields:
            start = field(first, args.time, name)
            reference = field(first, runs[0]["end"], name)
            row[f"{name}_max_diff"] = float(np.abs(field(here, r["end"], name) - reference).max())
            row[f"{name}_max_change"] = float(np.abs(reference - start).max())
        rows.append(row)
    write_table(args.output, rows)
    keys = ["cap", "steps", "wall_s", "solves", "solves_at_cap", "mean_iterations"]
    keys += [f"{n}_max_diff" for n in args.fields]
    print(markdown_table(keys, [[f"{row[k]:.3g}" if isinstance(row[k], float) else str(row[k])
                                 for k in keys] for row in rows]))
    print("largest change over the steps: " + ", ".join(
        f"{n} {rows[0][f'{n}_max_change']:.3g}" for n in args.fields))
    print(f"-> {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
