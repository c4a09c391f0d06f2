#!/usr/bin/env python3
"""Isothermal phases: a step's cost with and without the energy equations, and what they change.

Issue 25's first lever. The drum has no heat source, yet every phase is a
``purePhaseModel`` whose energy equation reactingMultiphaseEulerFoam solves
each outer corrector. The scene parameter ``isothermal`` makes every phase
(air and solids) a ``pureIsothermalPhaseModel`` (its temperature stays at its
initial field; no heat-transfer models). This script runs the size scene
(``--cells``, the scenes' 5456-cell mesh by default) from rest to ``--start``
once (``isothermal = false``), then, from that same written time, the same
``--sim-time`` simulated seconds with ``isothermal`` false and true,
``--repeats`` times each, alternating, one solver at a time on one core.

For each run the table (CSV, ``-o``) holds:

- its costs: the driver's wall seconds for the interval (solver start-up
  included), the solver's CPU seconds of the steps after the first (its
  ``ExecutionTime``), the steps and the ms per step, and the speed-ups of the
  mean wall and CPU times over ``isothermal = false``'s;
- its end state against the first ``isothermal = false`` run at the same
  time, for each solid: ``l1_rel_<phase>``, the area-weighted L1 of alpha
  divided by the reference's mean alpha over the drum (the speed study's
  map measure, ``scripts/speed_measures.py``, here of one snapshot),
  ``max_abs_<phase>``, the largest cell difference, and ``lacey_diff``, the
  Lacey indices' difference; a repeat of the same setting must give 0 (the
  solver is deterministic on one rank), so any other value is the setting's;
- ``t_change_k``: the largest change of any phase's temperature over the
  interval (what the energy equations did).

The study's tolerance (Lacey 0.02, maps 0.05) is for window means over
seconds 4-10 from rest (``scripts/speed_error.py``); a one-second snapshot
from a shared start is a far stricter comparison.

Usage::

    python scripts/bench_isothermal.py [--cells 5500] [--start 5] [--sim-time 1]
        [--repeats 2] [--workdir run/iso_bench] [-o docs/results/isothermal_bench.csv]
    python scripts/bench_isothermal.py --markdown [-o docs/results/isothermal_bench.csv]

Cases are kept in ``--workdir``: a second call reuses the finished runs
(their recorded times) and resumes the others.
"""

from __future__ import annotations

import argparse
import gzip
import io
import math
import re
import shutil
import sys
from pathlib import Path
from typing import Callable, Iterable, Iterator

import numpy as np

from cases.run import reached_end, run_case
from cases.scene import load_scene
from cases.variants import prepare_case
from postprocess.compare import norms
from postprocess.io import DrumCase, run_status, time_folder
from postprocess.tables import markdown_table, read_table_option, require_positive, write_table
from speed_measures import LACEY_TOL, MAP_TOL

SCENE = "size"
#: the two settings, by the phase model they write
VARIANTS = {"purePhaseModel": False, "pureIsothermalPhaseModel": True}
REFERENCE = "purePhaseModel"
OUTPUT = Path("docs/results/isothermal_bench.csv")
WORKDIR = Path("run/iso_bench")


def scene_of(overrides: dict, cells: int, end: float, write_interval: float):
    """The size scene with ``overrides``, run to ``end``, written every ``write_interval``."""
    return load_scene(SCENE, cells=cells, end_time=end, write_interval=write_interval,
                      stop_when_steady=False, **overrides)


def _run(case: Path, end: float) -> None:
    """Run or resume ``case`` to ``end``; exit naming the case if the solver failed."""
    if reached_end(case):
        return
    if run_case(case, end_time=end, progress_every=60, out=io.StringIO()) != 0:
        status = run_status(case)
        raise SystemExit(f"{Path(sys.argv[0]).name}: {case} {status.get('status')}:"
                         f" {status.get('message')}")


def start_case(workdir: Path, cells: int, start: float, overrides: dict | None = None) -> Path:
    """The shared start: the size scene with ``overrides`` (default: ``isothermal = false``)
    run from rest to ``start``."""
    overrides = {"isothermal": False} if overrides is None else overrides
    case = prepare_case(scene_of(overrides, cells, start, start), workdir / "start")
    _run(case, start)
    return case


def run_variant(workdir: Path, folder: str, overrides: dict, cells: int, start: float,
                sim_time: float, origin: Path) -> Path:
    """One timed run: a case of the setting, its mesh and ``start`` time from ``origin``, run on."""
    end = start + sim_time
    case = prepare_case(scene_of(overrides, cells, end, sim_time), workdir / folder, origin)
    src = time_folder(origin, start)
    if not (case / src.name).is_dir():
        shutil.copytree(src, case / src.name)
    _run(case, end)
    return case


def library_build() -> str:
    """The multi-solid library the solver loads (src/ on LD_LIBRARY_PATH): its SHA-1's first 10.

    Recorded with each run: the pairs compared must run the same build (a
    rebuild of src/ between two runs would be a difference of its own).
    """
    import hashlib
    import os

    for folder in os.environ.get("LD_LIBRARY_PATH", "").split(":"):
        lib = Path(folder) / "libmultiSolidKineticTheory.so"
        if folder and lib.is_file():
            return hashlib.sha1(lib.read_bytes()).hexdigest()[:10]
    return "not found"


def _log_text(case: Path, solver: str) -> str:
    """The solver's log, its rotated gzipped parts first (cases.run.RotatingLog)."""
    parts = sorted(case.glob(f"log.{solver}.*.gz"))
    text = "".join(gzip.open(p, "rt").read() for p in parts)
    return text + (case / f"log.{solver}").read_text()


def step_costs(case: Path) -> dict:
    """Steps and the solver's CPU seconds of the steps after the first (start-up left out)."""
    solver = DrumCase(case).scene["solver"]
    text = _log_text(case, solver)
    cpu = [float(x) for x in re.findall(r"^ExecutionTime = ([0-9.eE+-]+) s", text, re.M)]
    steps = len(cpu)
    stepping = cpu[-1] - cpu[0] if steps > 1 else math.nan
    return {"steps": steps, "cpu_s": stepping,
            "ms_per_step": 1e3 * stepping / (steps - 1) if steps > 1 else math.nan}


def end_state(case: Path, start: float, end: float) -> dict:
    """The solids' alpha at ``end``, the Lacey index there, and the temperatures' change."""
    from postprocess.mixing import final_indices, mixing_report

    c = DrumCase(case)
    mixing_report(c)
    alphas = {p: c.field(f"alpha.{p}", end) for p in c.solid_phases}
    change = max(float(np.abs(c.field(f"T.{p}", end) - c.field(f"T.{p}", start)).max())
                 for p in ["air", *c.solid_phases])
    return {"alpha": alphas, "lacey": final_indices(case)["lacey"], "t_change_k": change,
            "areas": c.mesh.areas}


def differences(state: dict, ref: dict) -> dict:
    """The end state's differences from the reference's (see the module docstring)."""
    out = {"lacey_diff": abs(state["lacey"] - ref["lacey"])}
    areas = ref["areas"]
    for phase, a in state["alpha"].items():
        b = ref["alpha"][phase]
        mean_ref = float(np.sum(b * areas) / np.sum(areas))
        out[f"l1_rel_{phase}"] = norms(a, b, areas)[0] / mean_ref
        out[f"max_abs_{phase}"] = float(np.abs(a - b).max())
    return out


def bench(cells: int, start: float, sim_time: float, repeats: int, workdir: Path,
          out=sys.stdout) -> list[dict]:
    """Every run's row (module docstring), the reference's first."""
    origin = start_case(workdir, cells, start)
    end = start + sim_time
    rows, ref = [], None
    for repeat in range(1, repeats + 1):
        for name, isothermal in VARIANTS.items():
            folder = f"{'isothermal' if isothermal else 'pure'}_{repeat}"
            build = library_build() if not reached_end(workdir / folder) else ""
            case = run_variant(workdir, folder, {"isothermal": isothermal}, cells, start,
                               sim_time, origin)
            status = run_status(case)
            state = end_state(case, start, end)
            ref = ref or state
            row = {"variant": name, "isothermal": isothermal, "repeat": repeat,
                   "cells": DrumCase(case).mesh.n_cells, "start_s": start, "sim_time_s": sim_time,
                   "status": status["status"], "wall_s": status["wall_seconds_total"],
                   **step_costs(case), "lacey": state["lacey"], **differences(state, ref),
                   "t_change_k": state["t_change_k"], "library_build": build or "(earlier run)"}
            rows.append(row)
            print(f"{name} #{repeat}: {row['wall_s']:.1f} wall s, {row['steps']} steps,"
                  f" {row['ms_per_step']:.1f} ms a step; against {REFERENCE} #1:"
                  f" Lacey {row['lacey_diff']:.2g}, "
                  + ", ".join(f"L1 {p} {row[f'l1_rel_{p}']:.2g}" for p in state["alpha"]),
                  file=out, flush=True)
    builds = {r["library_build"] for r in rows} - {"(earlier run)"}
    if len(builds) > 1:
        print(f"WARNING: the runs loaded different builds of the multi-solid library"
              f" ({', '.join(sorted(builds))}): src/ was rebuilt during the benchmark",
              file=out, flush=True)
    for key, column in (("wall_s", "speed_up"), ("cpu_s", "speed_up_cpu")):
        mean = mean_by_setting(rows, VARIANTS, key)
        for r in rows:
            r[column] = mean[REFERENCE] / mean[r["variant"]]
    return rows


def by_setting(rows: list[dict], names: Iterable[str]
               ) -> Iterator[tuple[str, list[dict], Callable[[str], list[float]]]]:
    """Each setting of ``names`` that has rows: its name, its rows, and a column reader."""
    for name in names:
        mine = [r for r in rows if r["variant"] == name]
        if mine:
            yield name, mine, lambda key, mine=mine: [float(r[key]) for r in mine]


def mean_by_setting(rows: list[dict], names: Iterable[str], key: str) -> dict[str, float]:
    """The mean of column ``key`` over each setting's rows."""
    return {name: float(np.mean(f(key))) for name, _, f in by_setting(rows, names)}


def markdown(rows: list[dict]) -> str:
    """The docs' table: each setting's mean costs and its largest differences."""
    phases = sorted({k[len("l1_rel_"):] for r in rows for k in r if k.startswith("l1_rel_")})
    lines = []
    for name, mine, f in by_setting(rows, VARIANTS):
        lines.append([
            name, str(len(mine)), f"{int(float(mine[0]['steps']))}",
            " / ".join(f"{w:.1f}" for w in f("wall_s")),
            f"{np.mean(f('ms_per_step')):.0f}", f"{float(mine[0]['speed_up']):.2f}",
            f"{float(mine[0]['speed_up_cpu']):.2f}",
            f"{max(f('lacey_diff')):.1e}",
            " / ".join(f"{max(float(r[f'l1_rel_{p}']) for r in mine):.1e}" for p in phases),
            " / ".join(f"{max(float(r[f'max_abs_{p}']) for r in mine):.1e}" for p in phases),
            f"{max(f('t_change_k')):.2g}"])
    return markdown_table(
        ["phase model", "runs", "steps", "wall s (each run)", "ms per step (CPU)",
         "speed-up (mean wall)", "speed-up (mean CPU)", "Lacey diff",
         f"L1/mean alpha ({' / '.join(phases)})",
         f"max abs alpha ({' / '.join(phases)})", "T change [K]"], lines)


def parse_bench_arguments(argv: list[str] | None, description: str, *, start: float,
                          sim_time: float, workdir: Path, output: Path
                          ) -> tuple[argparse.ArgumentParser, argparse.Namespace]:
    """The options of a benchmark of settings from one start (this one, bench_closures)."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--cells", type=int, default=5500)
    parser.add_argument("--start", type=float, default=start,
                        help="simulated time of the shared start [s] (run from rest once)")
    parser.add_argument("--sim-time", type=float, default=sim_time,
                        help="simulated seconds each run covers from the start")
    parser.add_argument("--repeats", type=int, default=2, help="runs of each setting")
    parser.add_argument("--workdir", type=Path, default=workdir,
                        help="where the cases are kept (default: %(default)s)")
    parser.add_argument("-o", "--output", type=Path, default=output,
                        help="the table (default: %(default)s)")
    parser.add_argument("--markdown", action="store_true",
                        help="print the docs' table of --output, run nothing")
    args = parser.parse_args(argv)
    if not args.markdown:
        require_positive(parser, args, "start", "sim_time", "repeats")
    return parser, args


def bench_main(argv: list[str] | None, description: str, *, start: float, sim_time: float,
               workdir: Path, output: Path, run: Callable[..., list[dict]],
               table: Callable[[list[dict]], str], footer: str = "") -> int:
    """A settings benchmark's command line: run (or, with --markdown, read) and print its table."""
    parser, args = parse_bench_arguments(argv, description, start=start, sim_time=sim_time,
                                         workdir=workdir, output=output)
    if args.markdown:
        print(table(read_table_option(parser, args.output)))
        return 0
    rows = run(args.cells, args.start, args.sim_time, args.repeats, args.workdir)
    write_table(args.output, rows)
    print()
    print(table(rows))
    if footer:
        print(footer)
    return 0


def main(argv: list[str] | None = None) -> int:
    return bench_main(argv, __doc__.splitlines()[0], start=5.0, sim_time=1.0, workdir=WORKDIR,
                      output=OUTPUT, run=bench, table=markdown,
                      footer=f"\n(the study's tolerance, on window means: Lacey {LACEY_TOL},"
                             f" maps {MAP_TOL})")


if __name__ == "__main__":
    sys.exit(main())
