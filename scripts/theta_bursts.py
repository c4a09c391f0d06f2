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
to ``--end`` writing every ``--write-interval`` and reads each write. A
cell is hot when a solid whose own fraction there is above ``--alpha`` has
a Theta above ``--threshold`` (a near-empty phase's Theta does not count):

- ``writes``: the times written; ``burst_writes``, those with a hot cell;
  ``bursts``, the runs of consecutive such writes; ``first_burst_s``, the
  first of them;
- ``theta_peak``: the largest Theta of a solid above ``--alpha``, with
  ``theta_peak_s``, its time, and ``theta_peak_solids``, the solids
  fraction of its cell;
- ``hot_cells_max``: the most hot cells at one write (``hot_cells_fraction``
  of the mesh's), and ``hot_solids_max``, the densest hot cell's solids
  fraction: whether a burst is in the bed or a splash above it.

A rerun resumes: the scratch case restarts from its newest whole write (an
incomplete one is set aside), a finished one is only read, and one made
with another ``--start`` or ``--write-interval`` is refused. A solver that
fails leaves the row of what it wrote, with its status. The solver (and
``src/``'s library) must be on the PATH: ``source scripts/env.sh``.

Usage::

    python scripts/theta_bursts.py CASE [CASE ...] --start 40 --end 60
        [--write-interval 0.05] [--threshold 0.5] [--alpha 0.01]
        [--workdir run/theta_bursts] [-o docs/results/theta_bursts.csv]
    python scripts/theta_bursts.py --markdown [-o docs/results/theta_bursts.csv]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from bench_profile import is_whole, scratch_copy
from cases.run import set_aside_incomplete
from cases.variants import case_folder
from postprocess.io import CaseError, as_case, time_folder, time_folders
from postprocess.tables import (markdown_table, merge_table, read_table_option,
                                require_positive)

OUTPUT = Path("docs/results/theta_bursts.csv")
#: the settings of a row's case that tell the runs of one hard case apart
SETTINGS = ("n_outer_correctors", "max_co", "max_delta_t", "n_alpha_subcycles")
#: what a scratch case was made for, kept beside it
MADE_FOR = "theta_bursts.json"


def whole_start(case: Path, start: float) -> Path:
    """The written time ``start`` of ``case``, whole (not thinned to the fractions)."""
    try:
        folder = time_folder(case, start)
    except CaseError:
        raise ValueError(f"{case} has no written time {start:g}") from None
    if not is_whole(folder):
        raise ValueError(f"{case}'s time {start:g} is thinned: rerun from a whole one")
    return folder


def scratch(case: Path, start: float, end: float, write_interval: float, work: Path) -> Path:
    """``case``'s set-up and written time ``start`` in ``work``, to run to ``end`` (kept if there).

    Raises
    ------
    ValueError
        When ``work`` was made from another start or with another write interval.
    """
    made_for = {"case": str(case.resolve()), "start": start, "write_interval": write_interval}
    if (work / MADE_FOR).exists():
        was = json.loads((work / MADE_FOR).read_text())
        if was != made_for:
            raise ValueError(f"{work} was made for {was}, not {made_for}: remove it or give"
                             " another --workdir")
    else:
        work.mkdir(parents=True, exist_ok=True)
        (work / MADE_FOR).write_text(json.dumps(made_for))
    scratch_copy(case, whole_start(case, start), work,
                 {"startFrom": "latestTime", "stopAt": "endTime", "endTime": end,
                  "writeControl": "adjustableRunTime", "writeInterval": write_interval})
    return work


def run(work: Path, end: float) -> str:
    """Run ``work``'s solver to ``end`` from its newest write: "finished" or why not."""
    set_aside_incomplete(work)
    if time_folders(work)[-1][0] >= end - 1e-9:
        return "finished"
    solver = json.loads((work / "scene.json").read_text())["solver"]
    try:
        with open(work / f"log.{solver}", "a") as log:
            rc = subprocess.run([solver], cwd=work, stdout=log,
                                stderr=subprocess.STDOUT).returncode
    except FileNotFoundError:
        raise SystemExit(f"theta_bursts: {solver} is not on the PATH"
                         " (source scripts/env.sh)") from None
    return "finished" if rc == 0 else f"{solver} failed (exit {rc}; see {work}/log.{solver})"


def bursts(work: Path, start: float, end: float, threshold: float, alpha: float) -> dict:
    """The burst measures of the writes of ``work`` in (start, end] (see the module's list)."""
    c = as_case(work)
    cells = len(c.mesh.volumes)
    writes = burst_writes = n_bursts = hot_max = 0
    first = peak_t = peak_solids = math.nan
    peak = hot_solids = 0.0
    hot_before = False
    for t in c.times(complete_for=tuple(f"alpha.{p}" for p in c.solid_phases)):
        if not start + 1e-9 < t <= end + 1e-9:
            continue
        writes += 1
        alphas = {p: c.field(f"alpha.{p}", t) for p in c.solid_phases}
        solids = sum(alphas.values())
        # each solid's Theta where its own fraction counts, the hottest of them
        theta = np.max([np.where(alphas[p] > alpha, c.field(f"Theta.{p}", t), 0.0)
                        for p in c.solid_phases], axis=0)
        if theta.max() > peak:
            i = int(np.argmax(theta))
            peak, peak_t, peak_solids = float(theta[i]), t, float(solids[i])
        hot = theta > threshold
        if hot.any():
            if not burst_writes:
                first = t
            burst_writes += 1
            n_bursts += not hot_before
            hot_solids = max(hot_solids, float(solids[hot].max()))
        hot_before = bool(hot.any())
        hot_max = max(hot_max, int(np.count_nonzero(hot)))
    return {"writes": writes, "burst_writes": burst_writes, "bursts": n_bursts,
            "first_burst_s": first, "theta_peak": peak, "theta_peak_s": peak_t,
            "theta_peak_solids": peak_solids, "hot_cells_max": hot_max,
            "hot_cells_fraction": hot_max / cells, "hot_solids_max": hot_solids}


def markdown(rows: list[dict[str, str]]) -> str:
    """The table of docs/stability.md from the rows of a written table."""
    columns = ["case", "outer correctors", "alpha sub-cycles", "rerun [s]", "status", "writes",
               "burst writes", "bursts", "first burst [s]", "peak Θ [m²/s²]", "at [s]",
               "its cell's solids", "most hot cells", "densest hot cell's solids"]

    def number(value: str, fmt: str) -> str:
        return "-" if math.isnan(float(value)) else format(float(value), fmt)

    return markdown_table(columns, [[
        f"`{r['case']}`", r["n_outer_correctors"], r["n_alpha_subcycles"],
        f"{float(r['start_s']):g}-{float(r['end_s']):g}", r["status"], r["writes"],
        r["burst_writes"], r["bursts"], number(r["first_burst_s"], "g"),
        f"{float(r['theta_peak']):.3g}", number(r["theta_peak_s"], "g"),
        number(r["theta_peak_solids"], ".3f"),
        f"{r['hot_cells_max']} ({100 * float(r['hot_cells_fraction']):.0f} %)",
        "-" if not int(r["hot_cells_max"]) else f"{float(r['hot_solids_max']):.3f}"]
        for r in rows])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("cases", nargs="*", type=Path, metavar="CASE",
                        help="run cases with a whole written time at --start")
    parser.add_argument("--start", type=float, help="the written time to rerun from")
    parser.add_argument("--end", type=float, help="the time to rerun to")
    parser.add_argument("--write-interval", type=float, default=0.05)
    parser.add_argument("--threshold", type=float, default=0.5, help="a burst's Theta [m2/s2]")
    parser.add_argument("--alpha", type=float, default=0.01,
                        help="a solid's fraction above which its Theta counts")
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
    if args.alpha >= 1:
        parser.error(f"parameter '--alpha' must be below 1, got {args.alpha}")
    if not args.end > args.start:
        parser.error(f"parameter '--end' ({args.end}) must be after '--start' ({args.start})")
    missing = [str(c) for c in args.cases if not (c / "scene.json").exists()]
    if missing:
        parser.error(f"parameter 'CASE': not a generated case: {', '.join(missing)}")
    for case in args.cases:                       # every case checked before the first runs
        try:
            whole_start(case, args.start)
        except ValueError as err:
            parser.error(f"parameter '--start': {err}")
    rows = []
    for case in args.cases:
        name = os.path.relpath(case)
        try:
            work = scratch(case, args.start, args.end, args.write_interval,
                           case_folder(args.workdir, name))
        except ValueError as err:
            parser.error(f"parameter '--workdir': {err}")
        print(f"{name}: rerunning {args.start:g} to {args.end:g} s in {work}", flush=True)
        status = run(work, args.end)
        scene = json.loads((case / "scene.json").read_text())
        row = {"case": name, **{k: scene[k] for k in SETTINGS}, "status": status,
               "start_s": args.start, "end_s": args.end, "write_interval_s": args.write_interval,
               "threshold": args.threshold, "alpha": args.alpha,
               **bursts(work, args.start, args.end, args.threshold, args.alpha)}
        rows.append(row)
        merge_table(args.output, rows, key="case")
        print("  " + ", ".join(f"{k} {v:.3g}" if isinstance(v, float) else f"{k} {v}"
                               for k, v in row.items() if k != "case"), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
