#!/usr/bin/env python3
"""The cost of a size-scene revolution under the former and the default solid-solid closures.

Issue 21's cost criterion: a revolution of the size scene under the new
closures at most 1.3 times the cost under the closures of the day the issue
was filed (Syamlal's exchange with the hindrance lock, no segregation force,
eq 7's own collisional pressure, and the energy equations, which
``isothermal`` has removed since). This script runs the size scene
(``--cells``, the scenes' 5456-cell mesh by default) from rest to
``--start`` once under the default closures, then, from that written time,
the same ``--sim-time`` simulated seconds under each setting of
:data:`VARIANTS` (the last: the default without the library's pressure
caches, ``pressure_caches = false``), ``--repeats`` times each, alternating, one solver at a
time (the machine's other core may hold one other run; the solver's CPU
seconds are the firmer measure).

For each run the table (CSV, ``-o``) holds the driver's wall seconds, the
solver's CPU seconds of the steps after the first, the steps, the CPU ms a
step, the CPU seconds a revolution (CPU seconds per simulated second times
the period) and each setting's mean CPU cost a revolution over the first
setting's (``cost_ratio``).

Usage::

    python scripts/bench_closures.py [--cells 5500] [--start 10] [--sim-time 3]
        [--repeats 2] [--workdir run/closures_bench] [-o docs/results/closures_bench.csv]
    python scripts/bench_closures.py --markdown [-o docs/results/closures_bench.csv]

Cases are kept in ``--workdir``: a second call reuses the finished runs.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from bench_isothermal import (bench_main, by_setting, library_build, mean_by_setting, run_variant,
                              start_case, step_costs)
from cases.run import reached_end
from postprocess.io import DrumCase, run_status
from postprocess.tables import markdown_table
from segregation_study import FORMER

OUTPUT = Path("docs/results/closures_bench.csv")
WORKDIR = Path("run/closures_bench")
#: setting -> its overrides of the size scene; the first is the reference
VARIANTS: dict[str, dict] = {
    "former closures, energy equations (the issue's day)": {**FORMER, "isothermal": False},
    "former closures, isothermal": FORMER,
    "default closures": {},
    "default closures, no pressure caches": {"pressure_caches": False},
}


def bench(cells: int, start: float, sim_time: float, repeats: int, workdir: Path,
          out=sys.stdout) -> list[dict]:
    """Every run's row (module docstring)."""
    origin = start_case(workdir, cells, start, overrides={})
    rows = []
    for repeat in range(1, repeats + 1):
        for k, (name, overrides) in enumerate(VARIANTS.items()):
            folder = f"setting{k}_{repeat}"
            build = library_build() if not reached_end(workdir / folder) else "(earlier run)"
            case = run_variant(workdir, folder, overrides, cells, start, sim_time, origin)
            c = DrumCase(case)
            costs = step_costs(case)
            row = {"variant": name, "repeat": repeat, "cells": c.mesh.n_cells,
                   "start_s": start, "sim_time_s": sim_time,
                   "wall_s": run_status(case)["wall_seconds_total"], **costs,
                   "cpu_s_per_rev": costs["cpu_s"] / sim_time * c.period,
                   "library_build": build}
            rows.append(row)
            print(f"{name} #{repeat}: {row['steps']} steps, {row['ms_per_step']:.0f} CPU ms a"
                  f" step, {row['cpu_s_per_rev']:.0f} CPU s a revolution", file=out, flush=True)
    mean = mean_by_setting(rows, VARIANTS, "cpu_s_per_rev")
    reference = next(iter(VARIANTS))
    for r in rows:
        r["cost_ratio"] = mean[r["variant"]] / mean[reference]
    return rows


def markdown(rows: list[dict]) -> str:
    """The docs' table: each setting's runs, steps, CPU costs and ratio to the first."""
    lines = []
    for name, mine, f in by_setting(rows, VARIANTS):
        lines.append([name, str(len(mine)), " / ".join(f"{int(s)}" for s in f("steps")),
                      f"{np.mean(f('ms_per_step')):.0f}",
                      " / ".join(f"{v:.0f}" for v in f("cpu_s_per_rev")),
                      f"{float(mine[0]['cost_ratio']):.2f}"])
    return markdown_table(["setting", "runs", "steps", "CPU ms per step",
                           "CPU s per revolution (each run)", "cost / the first's"], lines)


def main(argv: list[str] | None = None) -> int:
    return bench_main(argv, __doc__.splitlines()[0], start=10.0, sim_time=3.0, workdir=WORKDIR,
                      output=OUTPUT, run=bench, table=markdown)


if __name__ == "__main__":
    sys.exit(main())
