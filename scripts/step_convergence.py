"""Is a run's answer converged in the time step? Measures of runs of one scene at several steps.

The speed-against-error study (``scripts/speed_error.py``) runs the size
scene at several steps; this table reads those runs (or any drum cases of
two solids) and puts side by side what changes with the step:

- ``mean_dt_s``: the run's mean step (run record);
- ``angle_early_deg``, ``angle_window_deg``: the angle of repose's mean over
  an early window (which a run stopped part way may reach) and over the
  study's window (``postProcessing/bed.csv``, ``drum-post report``);
- ``wall_rotation_3s``: how fast the bed's wall cells turn at 3 s, as a
  share of the drum's speed (``passive_rotation_<first solid>`` in ``bed.csv``):
  how quickly the bed at rest is spun up by the wall;
- ``theta_max_start``, ``theta_max``: the largest granular temperature of
  either solid over the first ``--start`` seconds and over all the times
  on disk [m2/s2] (the written ``Theta.*`` fields; nan where a thinned or
  restored run has no time that early);
- ``spray_cells``, ``solids_speed_max_mps``: at the last write within the
  early window (nan without one), the cells of total solids fraction between 0.05 and 0.4
  (the grains thrown over the bed) and the fastest solid's speed;
- ``radial_index_rev1``: the radial index about the circulation centre over
  the first revolution (``postProcessing/core_revolutions.csv``,
  ``drum-post core``), where it is there.

Usage::

    python scripts/step_convergence.py CASE [CASE ...] [--early 8 12.5] [--window 20 30]
        [--start 2] [-o docs/results/step_convergence.csv]
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from pathlib import Path

import numpy as np

from postprocess.io import as_case, run_status
from postprocess.tables import markdown_table, write_table

SPRAY = (0.05, 0.4)


def _bed_rows(case: Path) -> list[dict]:
    path = case / "postProcessing" / "bed.csv"
    if not path.exists():
        raise SystemExit(f"{case}: no postProcessing/bed.csv (run 'drum-post report {case}')")
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def _mean_over(rows: list[dict], key: str, lo: float, hi: float) -> float:
    values = [float(r[key]) for r in rows if lo <= float(r["time"]) <= hi]
    return float(np.nanmean(values)) if values else math.nan


def _at(rows: list[dict], key: str, time: float) -> float:
    """``key`` at the written time nearest ``time``; nan if none is within 10 % of it."""
    near = [r for r in rows if abs(float(r["time"]) - time) <= 0.1 * time]
    if not near:
        return math.nan
    return float(min(near, key=lambda r: abs(float(r["time"]) - time))[key])


def _radial_index_rev1(case: Path) -> float:
    path = case / "postProcessing" / "core_revolutions.csv"
    if not path.exists():
        return math.nan
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["revolution"] == "1"]
    return float(rows[0]["radial_index_circulation"]) if rows else math.nan


def measure(case: Path, early: tuple[float, float], window: tuple[float, float],
            start: float) -> dict:
    """One row of the table for ``case`` (see the module docstring)."""
    c = as_case(case)
    status = run_status(case)
    if "sim_seconds_total" not in status:
        raise SystemExit(f"{case}: no run record (postProcessing/run_status.json): not a run of"
                         " 'drum-case run'")
    steps = status.get("steps_total", status.get("steps", 0))
    rows = _bed_rows(case)
    solids = c.solid_phases
    # the times on disk that keep Theta: a thinned or restored run may have lost its early ones
    times = [t for t in c.times(complete_for=tuple(
        f"{f}.{p}" for p in solids for f in ("alpha", "U", "Theta"))) if t > 0]
    theta = {t: max(float(np.max(c.field(f"Theta.{p}", t))) for p in solids) for t in times}
    early_theta = [v for t, v in theta.items() if t <= start + 1e-9]
    theta_start = max(early_theta) if early_theta else math.nan
    theta_all = max(theta.values()) if theta else math.nan
    spray, speed = math.nan, math.nan
    in_early = [t for t in times if early[0] - 1e-9 <= t <= early[1] + 1e-9]
    if in_early:
        t = in_early[-1]
        alpha = sum(c.field(f"alpha.{p}", t) for p in solids)
        spray = int(np.count_nonzero((alpha > SPRAY[0]) & (alpha < SPRAY[1])))
        speed = max(float(np.max(np.linalg.norm(c.field(f"U.{p}", t), axis=1))) for p in solids)
    return {
        "case": case.name, "cells": c.mesh.n_cells, "sim_time_s": status["sim_time"],
        "mean_dt_s": status["sim_seconds_total"] / steps if steps else math.nan,
        "angle_early_deg": _mean_over(rows, "angle_deg", *early),
        "angle_window_deg": _mean_over(rows, "angle_deg", *window),
        "wall_rotation_3s": _at(rows, f"passive_rotation_{solids[0]}", 3.0),
        "theta_max_start": theta_start, "theta_max": theta_all,
        "spray_cells": spray, "solids_speed_max_mps": speed,
        "radial_index_rev1": _radial_index_rev1(case),
    }


def _cell(value: object) -> str:
    return f"{value:.3g}" if isinstance(value, float) else str(value)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cases", nargs="+", type=Path)
    parser.add_argument("--early", nargs=2, type=float, default=(8.0, 12.5),
                        help="early window of the angle and the spray [s] (default 8 12.5)")
    parser.add_argument("--window", nargs=2, type=float, default=(20.0, 30.0),
                        help="the study's window [s] (default 20 30)")
    parser.add_argument("--start", type=float, default=2.0,
                        help="the start-up span of theta_max_start [s] (default 2)")
    parser.add_argument("-o", "--output", type=Path, help="the CSV")
    args = parser.parse_args(argv)
    for name, (lo, hi) in (("--early", args.early), ("--window", args.window)):
        if not lo < hi:
            parser.error(f"{name} must be an increasing pair, got {lo} {hi}")
    if args.start <= 0:
        parser.error(f"--start must be positive, got {args.start}")
    missing = [str(c) for c in args.cases if not c.is_dir()]
    if missing:
        parser.error(f"no such case folder: {', '.join(missing)}")
    rows = [measure(c, tuple(args.early), tuple(args.window), args.start) for c in args.cases]
    if args.output:
        write_table(args.output, rows)
    print(markdown_table(list(rows[0]), [[_cell(v) for v in r.values()] for r in rows]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
