#!/usr/bin/env python3
"""Stability suite: hard variants of the drum scenes, and their health checks.

Each hard case is a scene (monodisperse, or the bidisperse size scene) with a
few parameters changed (``HARD_CASES``). It runs for ``--sim-time`` seconds (or ``--revolutions``)
on the coarse mesh, and every written time is checked for:

- no NaN in the solids fractions, velocities and granular temperature;
- ``max sum(alpha_s) <= alphaMax + 0.01``;
- solids mass drift below 1e-6 (relative, per phase);
- a bounded granular temperature (``Theta <= 100`` m2/s2, the model's cap).

The mass drift and the largest Theta also take in the solver's monitors
(every ``monitor_interval`` steps, ``postprocess.monitors``), so a jump
between written times counts, in a run that stops before its first write
too; and the steps in which a phase fraction left [-0.01, 1.01] inside the
solver's iterations are counted from its log (``postprocess.logscan``),
reported beside the checks (a precursor, not a check: the solvers bound
what they write).

Prints one row per case and writes the table as CSV. The short version of
every case runs in CI (tests/test_stability.py).

Usage::

    python scripts/stability.py [--sim-time 0.3 | --revolutions 2] [--only NAME ...]
        [--cells 1400] [--set KEY=VALUE ...] [-o docs/results/stability.csv]
        [--workdir run/stability]
"""

from __future__ import annotations

import argparse
import io
import json
import math
import sys
from pathlib import Path

import numpy as np

from cases.generate import parse_overrides
from cases.run import run_case
from cases.scene import Scene, SceneError, load_scene
from cases.study import Study, add_arguments, markdown as study_markdown
from cases.variants import case_folder, prepare_case, select
from postprocess.tables import format_row, read_table, write_table
from postprocess.io import DrumCase, as_case, run_status
from postprocess.logscan import case_bounds
from postprocess.monitors import monitored_maxima, solids_volume_drift

#: name -> scene overrides; "scene" names the base scene (default
#: monodisperse, air + one solid; "size" is air + 175 and 1000 um; both in
#: reactingMultiphaseEulerFoam with the multi-solid library)
_SIZE = "size"
_TWO_PHASE = "twoPhaseEulerFoam"
HARD_CASES: dict[str, dict] = {
    "fill 30 %": {"fill": 0.30},
    "10 rpm": {"rpm": 10.0},
    "30 rpm": {"rpm": 30.0},
    "packed at alphaMax": {"alpha_initial": 0.6199},
    "restitution 0.7": {"restitution": 0.7},
    "restitution 0.99": {"restitution": 0.99},
    "175 um only": {"phases": [{"name": "particles", "diameter": 175e-6, "density": 1760.0}]},
    "700 cells": {"cells": 700},
    # the two cases above whose solids mass drifted most in twoPhaseEulerFoam,
    # the scenes' solver until 2026-12-15: the evidence for the switch
    "packed at alphaMax, twoPhaseEulerFoam": {"alpha_initial": 0.6199, "solver": _TWO_PHASE},
    "175 um only, twoPhaseEulerFoam": {
        "phases": [{"name": "particles", "diameter": 175e-6, "density": 1760.0}],
        "solver": _TWO_PHASE},
    "bidisperse: fill 30 %": {"scene": _SIZE, "fill": 0.30},
    "bidisperse: 10 rpm": {"scene": _SIZE, "rpm": 10.0},
    "bidisperse: 30 rpm": {"scene": _SIZE, "rpm": 30.0},
    "bidisperse: size ratio 10": {"scene": _SIZE, "phases": [
        {"name": "small", "diameter": 100e-6, "density": 1760.0, "fraction": 0.5},
        {"name": "large", "diameter": 1000e-6, "density": 1760.0, "fraction": 0.5}]},
    "bidisperse: density ratio 4": {"scene": _SIZE, "phases": [
        {"name": "light", "diameter": 1000e-6, "density": 750.0, "fraction": 0.5},
        {"name": "heavy", "diameter": 1000e-6, "density": 3000.0, "fraction": 0.5}]},
    "bidisperse: packed at alphaMax": {"scene": _SIZE, "alpha_initial": 0.6199},
    "bidisperse: restitution 0.7": {"scene": _SIZE, "restitution": 0.7},
    "bidisperse: restitution 0.99": {"scene": _SIZE, "restitution": 0.99},
    "bidisperse: 700 cells": {"scene": _SIZE, "cells": 700},
    # the algebraic granular temperature (the speed study's model-level
    # variant, which diverged at the default step on the default mesh)
    "bidisperse: equilibrium Theta": {"scene": _SIZE, "equilibrium": True},
    "bidisperse: equilibrium Theta, fixed dt 1e-3": {
        "scene": _SIZE, "equilibrium": True, "adjust_time_step": False, "delta_t": 1e-3},
    "bidisperse: equilibrium Theta, fixed dt 5e-4": {
        "scene": _SIZE, "equilibrium": True, "adjust_time_step": False, "delta_t": 5e-4},
    # a fixed step from the bed at rest under the default's partial
    # elimination (the adaptive step starts small), and the remedy
    # the scene table states for a fixed step: no partial elimination
    "bidisperse: fixed dt 2e-3": {"scene": _SIZE, "adjust_time_step": False, "delta_t": 2e-3},
    "bidisperse: fixed dt 1e-3": {"scene": _SIZE, "adjust_time_step": False, "delta_t": 1e-3},
    "bidisperse: fixed dt 2e-3, no partial elimination": {
        "scene": _SIZE, "adjust_time_step": False, "delta_t": 2e-3,
        "partial_elimination": False},
}

STUDY = Study(HARD_CASES, key="case", what="hard case", prefix="stability_")

THETA_CAP = 100.0
DRIFT_LIMIT = 1e-6
PACKING_MARGIN = 0.01


def check(case: "Path | DrumCase") -> dict:
    """Health of every written time of a run case, its monitors and its log."""
    c = as_case(case)
    times = c.times(complete_for=tuple(f"alpha.{p}" for p in c.solid_phases))
    alpha_max = float(c.scene["alpha_max"])
    nan, worst_pack, theta_max = False, 0.0, 0.0
    m0 = None
    drift = 0.0
    for t in times:
        alphas = {p: c.field(f"alpha.{p}", t) for p in c.solid_phases}
        fields = list(alphas.values())
        for p in c.solid_phases:
            for name in (f"U.{p}", f"Theta.{p}"):
                try:
                    fields.append(c.field(name, t))
                except Exception:
                    pass
            try:
                theta_max = max(theta_max, float(np.max(c.field(f"Theta.{p}", t))))
            except Exception:
                pass
        nan |= not all(np.isfinite(f).all() for f in fields)
        worst_pack = max(worst_pack, float(sum(alphas.values()).max()))
        masses = {p: float(np.sum(a * c.mesh.volumes)) for p, a in alphas.items()}
        m0 = m0 or masses
        drift = max(drift, max(abs(masses[p] / m0[p] - 1) for p in masses))
    try:
        drift = max(drift, *solids_volume_drift(c.path).values())
        maxima = monitored_maxima(c.path)
        nan |= any(math.isnan(v) for v in maxima.values())
        theta_max = max([theta_max] + [v for f, v in maxima.items() if f.startswith("Theta.")])
    except FileNotFoundError:
        pass  # not run far enough for a monitor row: the written times are all there is
    try:
        _, out = case_bounds(c.path)
        steps_out = len({r.time for r in out})
        first_out = min((r.time for r in out), default=math.nan)
    except FileNotFoundError:
        steps_out, first_out = 0, math.nan
    return {"times": len(times), "last_time_s": times[-1] if times else math.nan, "nan": nan,
            "max_solids": worst_pack, "packing_ok": worst_pack <= alpha_max + PACKING_MARGIN,
            "mass_drift": drift, "mass_ok": drift < DRIFT_LIMIT,
            "theta_max": theta_max, "theta_ok": theta_max < THETA_CAP,
            "steps_out_of_bounds": steps_out, "first_out_of_bounds_s": first_out}


def healthy(health: dict) -> bool:
    """Whether the written times :func:`check` looked at pass every check."""
    return (not health["nan"] and health["packing_ok"] and health["mass_ok"]
            and health["theta_ok"])


def hard_case_scene(name: str, cells: int, common: dict | None = None, **extra
                    ) -> tuple[dict, Scene]:
    """A hard case's own overrides (``common`` under the case's) and its scene, with ``extra`` set.

    Raises
    ------
    SceneError
        When an override names no parameter of the scene or has a bad value.
    """
    own = {**(common or {}), **HARD_CASES[name]}
    overrides = {"cells": cells, **own, **extra}
    return own, load_scene(overrides.pop("scene", "monodisperse"), **overrides)


def run_hard_case(name: str, sim_time: float, workdir: Path, cells: int = 1400,
                  write_interval: float | None = None, mesh_from: Path | None = None,
                  common: dict | None = None) -> dict:
    """Generate, mesh, run and check one hard case.

    ``mesh_from``: a meshed case whose mesh is reused when it has the hard
    case's cell count (the initial fields are still set per case).
    ``common``: overrides of every case (``--set``), under the case's own.
    """
    own, scene = hard_case_scene(name, cells, common, end_time=sim_time,
                                 write_interval=write_interval or sim_time / 3)
    case = prepare_case(scene, case_folder(workdir, name), mesh_from)
    rc = run_case(case, end_time=sim_time, progress_every=600, out=io.StringIO())
    status = run_status(case)
    row = {"case": name, "overrides": json.dumps(own),
           "status": status["status"], "message": status["message"] if rc else "",
           "sim_time_s": status["sim_time"], "wall_s": round(status["wall_seconds_total"], 1)}
    row.update(check(case))
    row["healthy"] = rc == 0 and healthy(row)
    return row


def _sig(value: str, digits: int = 3) -> str:
    try:
        x = float(value)
    except ValueError:
        return value
    if x == 0 or math.isnan(x):
        return f"{x:g}"
    return f"{x:.1e}" if abs(x) < 1e-2 else f"{x:.{digits}g}"


def _cells(r: dict) -> list[str]:
    status = r["status"] if r["status"] != "diverged" else f"diverged at {_sig(r['sim_time_s'], 4)} s"
    return [r["case"], status, _sig(r["sim_time_s"], 4), f"{float(r['max_solids']):.3f}",
            _sig(r["mass_drift"]), _sig(r["theta_max"]), r.get("steps_out_of_bounds", ""),
            r["healthy"]]


def markdown(table: Path, names: list[str]) -> str:
    """The table of docs/stability.md from a stability CSV: its rows, or those in ``names``."""
    return study_markdown(["hard case", "status", "simulated [s]", "max Σα_s", "mass drift",
                           "max Θ [m²/s²]", "steps out of [0, 1]", "healthy"],
                          read_table(table), _cells, names, key="case")


def recheck(table: Path, workdir: Path, names: list[str]) -> int:
    """Check the cases of ``workdir`` again and rewrite their rows of ``table``.

    Every row, or those in ``names``; a row whose case folder is gone is
    kept as it was (a table may hold cases that ``HARD_CASES`` no longer
    names, as they ran).
    """
    rows = read_table(table)
    for row in rows:
        case = case_folder(workdir, row["case"])
        if (names and row["case"] not in names) or not (case / "scene.json").exists():
            continue
        row.update(check(case))
        row["healthy"] = row["status"] == "finished" and healthy(row)
        print(format_row(row), flush=True)
    write_table(table, rows)
    return 0 if all(str(r["healthy"]) == "True" for r in rows) else 1


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sim-time", type=float, default=0.3)
    parser.add_argument("--revolutions", type=float, help="run this many revolutions instead")
    parser.add_argument("--cells", type=int, default=1400,
                        help="target cell count of every case (a case's own 'cells' wins)")
    add_arguments(parser)   # --only, -o, --workdir (with it, cases in --output are not rerun)
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="a scene parameter (JSON value) for every case, under the case's"
                             " own, e.g. --set 'segregation_pressure_gradient=\"weight\"'")
    parser.add_argument("--recheck", action="store_true",
                        help="run nothing: check the cases of --workdir again (after a change"
                             " to the checks) and rewrite their rows of --output")
    parser.add_argument("--markdown", action="store_true",
                        help="run nothing: print the table of --output as the README's"
                             " markdown")
    args = parser.parse_args(argv)
    if args.markdown:
        if not (args.output and args.output.exists()):
            parser.error("--markdown needs an existing --output")
        select(args.only, [r["case"] for r in read_table(args.output)], "hard case")
        print(markdown(args.output, args.only or []))
        return 0
    if args.recheck:
        if not (args.workdir and args.output and args.output.exists()):
            parser.error("--recheck needs --workdir and an existing --output")
        select(args.only, [r["case"] for r in read_table(args.output)], "hard case")
        return recheck(args.output, args.workdir, args.only or [])
    names = STUDY.select(args.only)
    try:
        common = parse_overrides(args.set)
        for name in names:      # a bad parameter stops here, before any case runs
            hard_case_scene(name, args.cells, common)
    except SceneError as err:
        parser.error(f"--set: {err}")
    # an interrupted case resumes; finished and diverged ones are results
    done = STUDY.results(args.output) if args.workdir else {}

    def run_one(name: str, workdir: Path, _mesh_from: Path | None) -> tuple[dict, Path]:
        rpm = HARD_CASES[name].get("rpm", 2.0)
        sim = args.revolutions * 60.0 / rpm if args.revolutions else args.sim_time
        return (run_hard_case(name, sim, workdir, cells=args.cells, common=common),
                STUDY.case(workdir, name))

    with STUDY.workdir(args.workdir) as workdir:
        rows, stopped = STUDY.run(names, workdir, run_one, output=args.output, done=done)
    if stopped:
        return 2
    return 0 if all(str(r["healthy"]) == "True" for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
