#!/usr/bin/env python3
"""Bursts of granular temperature between a run's written times: a stretch rerun, densely written.

The stability suite (``scripts/stability.py``) checks a run's written times
and its monitor (the largest Theta every 20 steps) against Theta's clip,
100 m2/s2. A run can pass and still have bursts in between: for a few
tenths of a second grains are thrown into the freeboard hot, at a granular
temperature far above the square of the drum's wall speed (about 2e-3 m2/s2
in the size scene), and fall back. This script shows where and how large.
It copies a run's set-up and its written time ``--start`` into
``--workdir`` (the run is not touched), reruns the case's solver from there
to ``--end`` writing every ``--write-interval`` and reads each write:

- ``writes``: the times written;
- ``burst_writes``: those where a cell of solids fraction above ``--alpha``
  (the bed or a splash of it, not a near-empty cell of the freeboard) has a
  solid's Theta above ``--threshold``; ``first_burst_s``, the first of them;
- ``theta_peak``: the largest Theta over the cells above ``--alpha``, with
  ``theta_peak_s``, its time;
- ``hot_cells_max``: the most such cells above the threshold at one write,
  and ``hot_cells_fraction``, as a share of the mesh's cells.

A rerun resumes: the scratch case restarts from its newest write, and a
finished one is only read. The solver (and ``src/``'s library) must be on
the PATH: ``source scripts/env.sh``.

Usage::

    python scripts/theta_bursts.py CASE [CASE ...] --start 40 --end 60
        [--write-interval 0.05] [--threshold 0.5] [--alpha 0.01]
        [--workdir run/theta_bursts] [-o docs/results/theta_bursts.csv]
    python scripts/theta_bursts.py --markdown [-o docs/results/theta_bursts.csv]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
from foamlib import FoamFile

from bench_profile import copy_set_up
from cases.variants import case_folder
from postprocess.io import CaseError, as_case, time_folder, time_folders
from postprocess.tables import (markdown_table, merge_table, read_table_option,
                                require_positive)

OUTPUT = Path("docs/results/theta_bursts.csv")
#: the settings of a row's case that tell the runs of one hard case apart
SETTINGS = ("n_outer_correctors", "max_co", "max_delta_t", "n_alpha_subcycles")


def scratch(case: Path, start: float, end: float, write_interval: float, work: Path) -> Path:
    """``case``'s set-up and written time ``start`` in ``work``, to run to ``end`` (kept if there)."""
    if not (work / "system" / "controlDict").exists():
        try:
            folder = time_folder(case, start)
        except CaseError:
            raise SystemExit(f"parameter '--start': {case} has no written time {start:g}") from None
        work.mkdir(parents=True, exist_ok=True)
        copy_set_up(case, folder, work)
    with FoamFile(work / "system" / "controlDict") as control:
        control["startFrom"] = "latestTime"
        control["stopAt"] = "endTime"
        control["endTime"] = end
        control["writeControl"] = "adjustableRunTime"
        control["writeInterval"] = write_interval
    return work


def run(work: Path, end: float) -> None:
    """Run ``work``'s solver to ``end`` from its newest write, unless it has got there."""
    if time_folders(work)[-1][0] >= end - 1e-9:
        return
    solver = json.loads((work / "scene.json").read_text())["solver"]
    with open(work / f"log.{solver}", "a") as log:
        rc = subprocess.run([solver], cwd=work, stdout=log, stderr=subprocess.STDOUT).returncode
    if rc:
        raise RuntimeError(f"{work}: {solver} failed (exit {rc}); see log.{solver}")


def bursts(work: Path, start: float, threshold: float, alpha: float) -> dict:
    """The burst measures of the writes of ``work`` after ``start`` (see the module's list)."""
    c = as_case(work)
    cells = len(c.mesh.volumes)
    writes = burst_writes = hot_max = 0
    first, peak, peak_t = float("nan"), 0.0, float("nan")
    for t in c.times(complete_for=tuple(f"alpha.{p}" for p in c.solid_phases)):
        if t <= start + 1e-9:
            continue
        writes += 1
        solids = sum(c.field(f"alpha.{p}", t) for p in c.solid_phases)
        held = solids > alpha
        theta = np.max([c.field(f"Theta.{p}", t) for p in c.solid_phases], axis=0)
        hot = int(np.count_nonzero(held & (theta > threshold)))
        if held.any() and theta[held].max() > peak:
            peak, peak_t = float(theta[held].max()), t
        if hot:
            burst_writes += 1
            first = t if burst_writes == 1 else first
        hot_max = max(hot_max, hot)
    return {"writes": writes, "burst_writes": burst_writes, "first_burst_s": first,
            "theta_peak": peak, "theta_peak_s": peak_t, "hot_cells_max": hot_max,
            "hot_cells_fraction": hot_max / cells}


def markdown(rows: list[dict[str, str]]) -> str:
    """The table of docs/stability.md from the rows of a written table."""
    columns = ["case", "outer correctors", "max Co", "rerun [s]", "writes", "burst writes",
               "first burst [s]", "peak Θ [m²/s²]", "at [s]", "most hot cells"]
    return markdown_table(columns, [[
        f"`{r['case']}`", r["n_outer_correctors"], f"{float(r['max_co']):g}",
        f"{float(r['start_s']):g}-{float(r['end_s']):g}", r["writes"], r["burst_writes"],
        "-" if r["first_burst_s"] == "nan" else f"{float(r['first_burst_s']):g}",
        f"{float(r['theta_peak']):.3g}", f"{float(r['theta_peak_s']):g}",
        f"{r['hot_cells_max']} ({100 * float(r['hot_cells_fraction']):.0f} %)"] for r in rows])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("cases", nargs="*", type=Path, metavar="CASE",
                        help="run cases with a written time at --start")
    parser.add_argument("--start", type=float, help="the written time to rerun from")
    parser.add_argument("--end", type=float, help="the time to rerun to")
    parser.add_argument("--write-interval", type=float, default=0.05)
    parser.add_argument("--threshold", type=float, default=0.5, help="a burst's Theta [m2/s2]")
    parser.add_argument("--alpha", type=float, default=0.01,
                        help="the solids fraction above which a cell counts")
    parser.add_argument("--workdir", type=Path, default=Path("run/theta_bursts"))
    parser.add_argument("-o", "--output", type=Path, default=OUTPUT)
    parser.add_argument("--markdown", action="store_true", help="print the table --output holds")
    args = parser.parse_args(argv)
    if args.markdown:
        print(markdown(read_table_option(parser, args.output)))
        return 0
    if not args.cases:
        parser.error("parameter 'CASE' is required")
    for key in ("start", "end"):
        if getattr(args, key) is None:
            parser.error(f"parameter '--{key}' is required")
    require_positive(parser, args, "write_interval", "threshold", "alpha")
    if not args.end > args.start:
        parser.error(f"parameter '--end' ({args.end}) must be after '--start' ({args.start})")
    missing = [str(c) for c in args.cases if not (c / "scene.json").exists()]
    if missing:
        parser.error(f"parameter 'CASE': not a generated case: {', '.join(missing)}")
    rows = []
    for case in args.cases:
        work = scratch(case, args.start, args.end, args.write_interval,
                       case_folder(args.workdir, str(case)))
        print(f"{case}: rerunning {args.start} to {args.end} s in {work}", flush=True)
        run(work, args.end)
        scene = json.loads((case / "scene.json").read_text())
        row = {"case": str(case), **{k: scene[k] for k in SETTINGS},
               "start_s": args.start, "end_s": args.end, "write_interval_s": args.write_interval,
               "threshold": args.threshold, "alpha": args.alpha,
               **bursts(work, args.start, args.threshold, args.alpha)}
        rows.append(row)
        merge_table(args.output, rows, key="case")
        print("  " + ", ".join(f"{k} {v:.3g}" if isinstance(v, float) else f"{k} {v}"
                               for k, v in row.items() if k != "case"), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
