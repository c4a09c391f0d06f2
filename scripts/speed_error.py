#!/usr/bin/env python3
"""Speed against error: variants of the size scene measured against a reference.

Every variant is the ``size`` scene (175 and 1000 um at 1760 kg/m3, 15 %
fill, 2 rpm, from a well-mixed bed at rest) with a few settings changed
(``VARIANTS``): mesh, time step, pressure-velocity loop, model level,
discretisation. Each runs ``--horizon`` simulated seconds and is compared
with the reference run (``REFERENCE``: the 21824-cell mesh at maxCo 0.1, on
2 ranks) at the same times, and those on the scenes' 5456-cell mesh also
with that mesh's finest step (``SAME_MESH_REFERENCE``, maxCo 0.1; columns
``*_same_mesh``), which leaves out the mesh's error:

- ``lacey_error``: |Lacey - Lacey_ref| at the horizon, and
  ``lacey_window_error``: the same for the Lacey index averaged over the
  measuring window (the tolerance's: see below);
- ``centroid_error_mm``: distance between the small phase's centroids at the
  horizon;
- ``map_l1_rel``: L1 of each solid's alpha map against the reference's, on
  a common raster when the meshes differ, divided by the reference's mean
  alpha over the drum (the largest over the two solids), for the maps
  averaged over the measuring window (``--window-start`` to the horizon) and,
  as ``snapshot_map_l1_rel``, for the maps at the horizon alone;
- ``angle_error_deg`` and ``active_layer_error_mm``: the difference of the
  window means of the dynamic angle of repose and the active-layer thickness.

Why window means: the bed does not roll steadily but avalanches (its angle
swings by about 6 degrees within a second), so a single snapshot compares
avalanche phases as much as settings; the reference's own snapshot-to-
snapshot difference is printed as the noise floor.

Costs: wall seconds per simulated revolution (one core per variant, two
variants at a time on a two-core machine; a variant with ``n_procs`` runs
on that many ranks, column ``ranks``), steps, mean time step and the
solver's peak resident memory. Health as in ``scripts/stability.py``.

A variant is ``healthy`` by the stability suite's checks (no NaN, packing,
solids mass drift below 1e-6, bounded Theta) and ``within_tolerance`` when
healthy with ``lacey_window_error <= 0.02`` and ``map_l1_rel <= 0.05``, both
on window means: a snapshot of the avalanching bed swings the Lacey index
by about 0.02 from one written second to the next; the Pareto
front is drawn through healthy variants only. Writes the table (CSV), after every finished
variant, and the speed-against-error plot (PNG, Pareto front marked).
Cases live in ``--workdir`` and resume when the script is run again.

What a new checkout lacks (``run/`` is not kept) is not lost:

- every finished variant is archived beside the table
  (``<stem>_compared/<variant>/``: its measures and its compared maps,
  about 0.1 MB on 5456 cells; each mesh once), is not run again
  (``--rerun NAME`` does), and is compared from there: so a new reference
  re-measures every archived variant's errors without running it;
- a variant stopped part-way (a signal, the machine's end of day) is packed into
  ``<stem>_runs/<variant>.tar.xz`` (:mod:`cases.restart`, with the times of
  its measuring window thinned to the solids fractions the window means
  need), restored in a new work folder and resumed; the pack is removed once
  the variant finishes;
- a variant neither archived nor run keeps its row of the existing table.

The study's parts: this script holds the variants and runs them (through
:func:`cases.batch.run_cases`, the suite's one parallel runner, each by its
``drum-case run`` to the horizon; the study harness :mod:`cases.study` for
``--only`` and the work folder); ``scripts/speed_measures.py`` measures a
run and its errors; ``scripts/speed_table.py`` tabulates, plots and prints
them.

Usage::

    python scripts/speed_error.py [--defaults current|cell-centred-schaeffer|segregation|work]
        [--workdir DIR]
        [--jobs 2] [--only NAME ...] [--horizon 10] [-o docs/results/speed_error.csv]
        [--archive DIR] [--rerun NAME ...] [--reference NAME] [--study NAME]
"""

from __future__ import annotations

import argparse
import asyncio
import sys
from pathlib import Path

from cases.batch import NOT_STARTED, run_cases
from cases.restart import RestartError, carry_over, restore_or_start_over
from cases.run import reached_end
from cases.scene import load_scene
from cases.study import Study
from cases.variants import (BEFORE_PRESSURE_WORK, CELL_CENTRED_SCHAEFFER_DEFAULTS,
                            SCHAEFFER_PF_DEFAULTS, prepare_case)
from postprocess.io import RUN_STATUS, run_status
from postprocess.tables import write_table
import speed_table
# the measures, re-exported: the study's tests and callers name them from here
from speed_measures import MEASURE_VERSION, SAME_MESH, ComparedRun, measure  # noqa: F401

SCENE = "size"
#: the issue's reference: the 21824-cell mesh at maxCo 0.1, on 2 ranks
REFERENCE = "22000 cells, maxCo 0.1"
#: the study's fixed step
_FIXED_STUDY_STEP = {"adjust_time_step": False, "delta_t": 1e-3}
#: the size scene's solid-solid closures before the segregation closures
#: (cases/scenes.toml until 2026-12-17): Syamlal's drag with Gera's
#: hindrance, no segregation force, each solid's own collisional pressure
_EARLIER_CLOSURES = {"solid_drag_model": "solidSolidSyamlal", "solid_hindrance_coefficient": 1e5,
                     "segregation_stress_fraction": "none", "collisional_pressure": "phase"}
#: name -> overrides of the size scene, run in this order; the model and
#: loop variants keep the time step of the scenes when the study started
#: (maxCo 1, maxDeltaT 5e-3), "maxCo 1, maxDeltaT 5e-3". The reference and
#: the study's setting first (the
#: longest), then the scene's own setting and the cheaper ones the defaults
#: could take (fewer outer correctors, larger steps, the coarse mesh), then
#: the model and loop variants; the slowest last (no solid-solid drag: a
#: step of 2e-4 s; 22000 cells: 5.5 times the step's cost), the ones to
#: leave out when short of time (``--only``).
VARIANTS: dict[str, dict] = {
    # (4.6 wall hours for 10 s on 2 ranks, measured; it resumed across checkouts from its
    # run archive)
    REFERENCE: {"cells": 22000, "max_co": 0.1, "n_procs": 2},
    # the finest step on the scenes' mesh (the reference until 2026-12-16):
    # its errors are the mesh's, and the scenes' mesh variants' are also
    # taken against it
    "maxCo 0.1": {"max_co": 0.1},
    "fixed dt 1e-3 (study)": dict(_FIXED_STUDY_STEP),
    "maxCo 1, maxDeltaT 5e-3": {},
    "1 outer corrector": {"n_outer_correctors": 1},
    # the bidisperse scenes' step cap, chosen from this table
    "maxCo 1, maxDeltaT 1e-2": {"max_delta_t": 1e-2},
    "maxCo 2, maxDeltaT 2e-2": {"max_co": 2.0, "max_delta_t": 2e-2},
    "maxCo 1, maxDeltaT 2e-2": {"max_delta_t": 2e-2},
    "1400 cells": {"cells": 1400},
    "1400 cells, maxCo 2, maxDeltaT 2e-2": {"cells": 1400, "max_co": 2.0, "max_delta_t": 2e-2},
    # the cheap settings together: the candidates for a faster default
    "1 outer corrector, maxDeltaT 1e-2": {"n_outer_correctors": 1, "max_delta_t": 1e-2},
    "1 outer corrector, maxCo 2, maxDeltaT 2e-2": {"n_outer_correctors": 1, "max_co": 2.0,
                                                   "max_delta_t": 2e-2},
    "2 outer correctors": {"n_outer_correctors": 2},
    # the pressure correctors within each outer corrector (the default is 1)
    "2 pressure correctors": {"n_correctors": 2},
    "2 pressure correctors, maxDeltaT 1e-2": {"n_correctors": 2, "max_delta_t": 1e-2},
    "upwind": {"alpha_scheme": "upwind", "u_scheme": "upwind",
               "theta_scheme": "upwind"},
    "maxCo 0.5": {"max_co": 0.5},
    "equilibrium Theta": {"equilibrium": True},
    "mixture-referenced p_rgh": {"buoyancy_reference": "mixture"},
    # the table's friction until 2026-12-15 (Schaeffer, 45 deg, on pf
    # alone), with the current defaults otherwise
    "Schaeffer 45 deg on pf": dict(SCHAEFFER_PF_DEFAULTS),
    "alphaMinFriction 0.5": {"alpha_min_friction": 0.5},
    "maxCo 0.25": {"max_co": 0.25},
    # (a no-op in reactingMultiphaseEulerFoam, whose v1912 sources never read
    # momentumPredictor: measured bit-identical to the default; kept as the proof)
    "momentum predictor": {"momentum_predictor": True},
    "no solid-solid drag": {"solid_solid_drag": False},
    "22000 cells": {"cells": 22000},
    # between the scenes' mesh and the fine one: how the mesh error falls
    "11000 cells": {"cells": 11000},
    # towards the 20-fold goal: fewer outer correctors, more pressure
    # correctors within each (one outer corrector alone misses the maps)
    "1 outer corrector, 3 pressure correctors": {"n_outer_correctors": 1, "n_correctors": 3},
    "1 outer corrector, 3 pressure correctors, maxDeltaT 1e-2": {
        "n_outer_correctors": 1, "n_correctors": 3, "max_delta_t": 1e-2},
    "2 outer correctors, 2 pressure correctors": {"n_outer_correctors": 2, "n_correctors": 2},
    # virtual mass of the solids in the air (the scenes have none)
    "virtual mass 0.5": {"virtual_mass_coefficient": 0.5},
    # issue 25's levers on the bidisperse scenes' step (maxCo 1, the 1e-2 s
    # cap; under --defaults segregation that is the scene table's own)
    "maxDeltaT 1e-2, 2 ranks": {"max_delta_t": 1e-2, "n_procs": 2},
    # p_rgh's relTol 0.01 in the first two outer correctors (v1912 solves
    # every one to the final tolerance; scripts/patches)
    "maxDeltaT 1e-2, relaxed outer pressure": {"max_delta_t": 1e-2,
                                               "relaxed_outer_pressure": True},
    "maxDeltaT 1e-2, GAMG 100 coarsest cells": {"max_delta_t": 1e-2,
                                                "pressure_coarsest_cells": 100},
    "maxDeltaT 1e-2, relaxed outer pressure, 2 ranks": {
        "max_delta_t": 1e-2, "relaxed_outer_pressure": True, "n_procs": 2},
    "maxDeltaT 1e-2, relaxed outer pressure, GAMG 100 coarsest cells": {
        "max_delta_t": 1e-2, "relaxed_outer_pressure": True, "pressure_coarsest_cells": 100},
    # the alpha equations (a fifth of a step): one MULES sub-cycle, not 2
    "maxDeltaT 1e-2, relaxed outer pressure, 1 alpha sub-cycle": {
        "max_delta_t": 1e-2, "relaxed_outer_pressure": True, "n_alpha_subcycles": 1},
    # the default with the drag's implicit elimination between the phases
    "maxDeltaT 1e-2, relaxed outer pressure, partial elimination": {
        "max_delta_t": 1e-2, "relaxed_outer_pressure": True, "partial_elimination": True},
    # the step's error under the segregation closures, on the coarse mesh
    # (a revolution in minutes): without partial elimination v1912 takes
    # the drag from the other phases' fluxes of the previous outer
    # corrector, and the dense bed's solid-solid drag (K dt >> alpha rho)
    # is then far from converged in three correctors; the drag's implicit
    # elimination removes that lag
    "1400 cells, partial elimination": {"cells": 1400, "partial_elimination": True},
    "1400 cells, fixed dt 1e-3": {"cells": 1400, "adjust_time_step": False, "delta_t": 1e-3},
    "1400 cells, fixed dt 1e-3, partial elimination": {
        "cells": 1400, "adjust_time_step": False, "delta_t": 1e-3, "partial_elimination": True},
    "1400 cells, maxCo 0.1": {"cells": 1400, "max_co": 0.1},
    "1400 cells, maxCo 0.1, partial elimination": {"cells": 1400, "max_co": 0.1,
                                                   "partial_elimination": True},
    # which segregation closure lets Theta run away at the study's step on
    # the scenes' mesh (a short horizon: it shows within 2 s): each one
    # taken back to the earlier default, one at a time, then all of them
    "fixed dt 1e-3, phase collisional pressure": {**_FIXED_STUDY_STEP,
                                                  "collisional_pressure": "phase"},
    "fixed dt 1e-3, no segregation force": {**_FIXED_STUDY_STEP,
                                            "segregation_stress_fraction": "none"},
    "fixed dt 1e-3, no mixture-theory pressure term": {**_FIXED_STUDY_STEP,
                                                       "segregation_mixture_pressure": False},
    "fixed dt 1e-3, earlier closures": {**_FIXED_STUDY_STEP, **_EARLIER_CLOSURES},
    # the same runaway with Theta in local equilibrium (no transport of it)?
    "fixed dt 1e-3, equilibrium Theta": {**_FIXED_STUDY_STEP, "equilibrium": True},
    # the mixture's collisional part from a denser solids fraction: the
    # runaway's hot cells lie in the default ramp (0.05 to 0.1)
    "fixed dt 1e-3, mixture pressure from 0.1 to 0.2": {
        **_FIXED_STUDY_STEP, "mixture_pressure_alpha0": 0.1, "mixture_pressure_alpha1": 0.2},
    "fixed dt 1e-3, mixture pressure from 0.15 to 0.25": {
        **_FIXED_STUDY_STEP, "mixture_pressure_alpha0": 0.15, "mixture_pressure_alpha1": 0.25},
    # the granular temperature's pressure work from the phase's share of the
    # mixture's collisional pressure, the work of the force it feels
    "fixed dt 1e-3, mixture pressure work": {**_FIXED_STUDY_STEP, "pressure_work": "mixture"},
    "maxCo 1, maxDeltaT 1e-2, mixture pressure work": {"max_delta_t": 0.01,
                                                       "pressure_work": "mixture"},
    "maxCo 1, maxDeltaT 1e-2, partial elimination, mixture pressure work": {
        "max_delta_t": 0.01, "partial_elimination": True, "pressure_work": "mixture"},
    # the study's fixed step under the "work" defaults without partial
    # elimination: with it a fixed step from rest diverges in its first
    # steps (1e-3 s on 5456 cells), where the adaptive step starts small
    "fixed dt 1e-3, no partial elimination": {**_FIXED_STUDY_STEP,
                                              "partial_elimination": False},
    # larger steps, once the drag's lag is gone
    "maxCo 1, maxDeltaT 2e-2, partial elimination, mixture pressure work": {
        "max_delta_t": 0.02, "partial_elimination": True, "pressure_work": "mixture"},
    "maxCo 2, maxDeltaT 2e-2, partial elimination, mixture pressure work": {
        "max_co": 2.0, "max_delta_t": 0.02, "partial_elimination": True,
        "pressure_work": "mixture"},
    # the new default's levers over a revolution (--defaults work, whose cap
    # is the scene table's 1e-2 s): besides "maxCo 2, maxDeltaT 2e-2", "2
    # outer correctors" (partial elimination removes the drag's lag between
    # them), "maxDeltaT 1e-2, relaxed outer pressure, 1 alpha sub-cycle" and
    # "maxDeltaT 1e-2, 2 ranks" (the default on both cores)
    "maxCo 1.5, maxDeltaT 2e-2": {"max_co": 1.5, "max_delta_t": 2e-2},
    "maxCo 1.5, maxDeltaT 2e-2, 2 ranks": {"max_co": 1.5, "max_delta_t": 2e-2, "n_procs": 2},
    "2 outer correctors, 1 alpha sub-cycle": {"n_outer_correctors": 2, "n_alpha_subcycles": 1},
    # the levers that pass alone, combined (each with the 2e-2 s cap)
    "maxCo 1.5, 2 outer correctors": {"max_co": 1.5, "max_delta_t": 2e-2,
                                      "n_outer_correctors": 2},
    "maxCo 1.5, 1 alpha sub-cycle": {"max_co": 1.5, "max_delta_t": 2e-2,
                                     "n_alpha_subcycles": 1},
    "maxCo 1.5, 2 outer correctors, 1 alpha sub-cycle": {
        "max_co": 1.5, "max_delta_t": 2e-2, "n_outer_correctors": 2, "n_alpha_subcycles": 1},
    # and the default's step under that ramp, against it
    "maxCo 1, maxDeltaT 1e-2, mixture pressure from 0.15 to 0.25": {
        "max_delta_t": 0.01, "mixture_pressure_alpha0": 0.15, "mixture_pressure_alpha1": 0.25},
    "maxCo 1, maxDeltaT 1e-2, partial elimination, mixture pressure from 0.15 to 0.25": {
        "max_delta_t": 0.01, "partial_elimination": True, "mixture_pressure_alpha0": 0.15,
        "mixture_pressure_alpha1": 0.25},
}
STUDY = "fixed dt 1e-3 (study)"
#: the study's fixed step by --defaults, where it is not STUDY: under the
#: "work" defaults a fixed step from rest can diverge with partial
#: elimination, so their fixed step runs without it
STUDIES = {"work": "fixed dt 1e-3, no partial elimination"}
#: the finest step on the scenes' mesh, while the reference is on a finer
#: mesh (None: the reference is on the scenes' mesh)
SAME_MESH_REFERENCE: str | None = "maxCo 0.1"
#: The scene defaults a table is measured under (``--defaults``): the
#: table's current defaults, or the earlier cell-centred ones (momentum,
#: Schaeffer 40 deg from 0.35 on pf, a first step of 1e-3 s), under which
#: docs/results/speed_error_cell_centred_schaeffer.csv was measured; pinned, so that a
#: rerun or a new variant stays comparable with it.
DEFAULTS: dict[str, dict] = {
    # the table's defaults when this study started (2026-12-15), with the
    # step they had then: the bidisperse scenes' cap went to 1e-2 s on the
    # study's own evidence, and the variants measured before stay comparable
    "current": {"max_delta_t": 5e-3, "relaxed_outer_pressure": False, **BEFORE_PRESSURE_WORK},
    "cell-centred-schaeffer": {**CELL_CENTRED_SCHAEFFER_DEFAULTS, "delta_t": 1e-3,
                               "relaxed_outer_pressure": False, **BEFORE_PRESSURE_WORK},
    # the scene table's size scene (the segregation closures, the 1e-2 s
    # cap) with every outer corrector's p_rgh solved to the end, as when
    # issue 25's levers were measured on it; its core builds over a
    # revolution, so give it a horizon of one (--horizon 30 --window-start 20);
    # before the mixture's pressure work
    "segregation": {"relaxed_outer_pressure": False, **BEFORE_PRESSURE_WORK},
    # the scene table's size scene since the runaway's cause was found: the
    # mixture's pressure work, partial elimination, the relaxed outer
    # pressure (--horizon 30 --window-start 20)
    "work": {"relaxed_outer_pressure": True, "pressure_work": "mixture",
             "partial_elimination": True},
}
#: where each defaults' cases and table go unless told
OUTPUTS = {"current": (Path("run/speed_error_current"), Path("docs/results/speed_error.csv")),
           "cell-centred-schaeffer": (Path("run/speed_error"), Path("docs/results/speed_error_cell_centred_schaeffer.csv")),
           "segregation": (Path("run/speed_error_segregation"),
                           Path("docs/results/speed_error_segregation.csv")),
           "work": (Path("run/speed_error_work"), Path("docs/results/speed_error_work.csv"))}


def variant_scene(name: str, horizon: float, write_interval: float,
                  defaults: str = "current"):
    """The scene of variant ``name`` under the scene defaults ``defaults``."""
    return load_scene(SCENE, end_time=horizon, write_interval=write_interval,
                      stop_when_steady=False, **{**DEFAULTS[defaults], **VARIANTS[name]})


# ----------------------------------------------------------------- the table, of these variants
def table(names: list[str], cases: dict[str, Path], window_start: float,
          reference: str | None = None, archive: Path | None = None,
          previous: Path | None = None, same_mesh_reference: str | None = None,
          study: str = "") -> list[dict]:
    """:func:`speed_table.table` of this study's variants (reference: :data:`REFERENCE`;
    the speed-ups over ``study``, by default :data:`STUDY`)."""
    return speed_table.table(names, cases, window_start, variants=VARIANTS,
                             reference=reference or REFERENCE, study_setting=study or STUDY,
                             archive=archive, previous=previous,
                             same_mesh_reference=same_mesh_reference)


def cheapest(rows: list[dict], suffix: str = "") -> dict | None:
    """:func:`speed_table.cheapest`, leaving out this study's same-mesh reference."""
    return speed_table.cheapest(rows, suffix, SAME_MESH_REFERENCE)


def verdict(rows: list[dict]) -> str:
    """:func:`speed_table.verdict` of this study."""
    return speed_table.verdict(rows, SAME_MESH_REFERENCE)


def markdown(path: Path) -> str:
    """The table of docs/speed_error.md from this study's CSV (:func:`speed_table.markdown`)."""
    return speed_table.markdown(path, SAME_MESH_REFERENCE)


pareto = speed_table.pareto
diff = speed_table.diff


# ----------------------------------------------------------------- command line and runs
def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--defaults", choices=sorted(DEFAULTS), default="current",
                        help="the scene defaults the variants change (default: %(default)s)")
    parser.add_argument("--workdir", type=Path,
                        help="where the cases live (default: by --defaults, OUTPUTS:"
                             " run/speed_error_current, run/speed_error or"
                             " run/speed_error_segregation)")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--only", nargs="*",
                        help="variant names (and the reference, unless it is archived)")
    parser.add_argument("--reference", default=REFERENCE,
                        help="the variant the errors are measured against (default: %(default)s;"
                             " another, finer-run variant while that one is not finished)")
    parser.add_argument("--same-mesh-reference", default=SAME_MESH_REFERENCE,
                        help="a finer-stepped run on the scenes' mesh: the variants on that mesh"
                             " also get their errors against it (default: %(default)s)")
    parser.add_argument("--study",
                        help="the study's fixed-step run the speed-ups are taken over (default:"
                             f" {STUDY!r}; under --defaults work {STUDIES['work']!r})")
    parser.add_argument("--horizon", type=float, default=10.0, help="simulated seconds")
    parser.add_argument("--window-start", type=float, default=4.0,
                        help="start of the averaging window [s]")
    parser.add_argument("--write-interval", type=float, default=0.25)
    parser.add_argument("-o", "--output", type=Path,
                        help="the CSV; the plot beside it (default: by --defaults, OUTPUTS:"
                             " docs/results/speed_error.csv, speed_error_cell_centred_schaeffer.csv"
                             " or speed_error_segregation.csv)")
    parser.add_argument("--archive", type=Path,
                        help="where every finished variant's measures and compared maps are"
                             " kept (default: beside --output, <stem>_compared/): an archived"
                             " variant is not run again, and is compared from there")
    parser.add_argument("--rerun", nargs="+", default=[], metavar="NAME",
                        help="run these variants even though they are archived")
    parser.add_argument("--report-only", action="store_true",
                        help="tabulate what has run, run nothing")
    parser.add_argument("--markdown", action="store_true",
                        help="print docs/speed_error.md's table of --output's CSV, run nothing")
    parser.add_argument("--diff", type=Path, metavar="CSV",
                        help="print each variant's measures in another table (an earlier"
                             " run's) against --output's (--only: those variants), run nothing")
    return parser


def _names(args: argparse.Namespace, study: Study) -> list[str]:
    """The variants of this call: ``--only``'s and the references; unknown names refused."""
    study.select(args.only)
    study.select(args.rerun, option="--rerun")
    study.select([n for n in (args.reference, args.same_mesh_reference) if n],
                 option="--reference/--same-mesh-reference")
    return [n for n in VARIANTS if not args.only or n in args.only
            or n in (args.reference, args.same_mesh_reference)]


def _archived(args: argparse.Namespace, name: str, case: Path) -> bool:
    """Whether variant ``name`` is archived with these settings and not run here."""
    run = ComparedRun.load(args.archive, name)
    return (run is not None and name not in args.rerun
            and run.measured.get("overrides") == VARIANTS[name]
            and abs(run.window_start - args.window_start) <= 1e-9
            and abs(run.measured["horizon_s"] - args.horizon) <= 1e-6
            and not (case / RUN_STATUS).exists())


def _report(args: argparse.Namespace, names: list[str], cases: dict[str, Path]) -> None:
    """Measure what has run, write the table and the plot, print the summary."""
    try:
        rows = table(names, cases, args.window_start, args.reference, args.archive,
                     args.output, args.same_mesh_reference, args.study)
    except ValueError as err:
        sys.exit(f"speed_error: {err}")
    if not rows:
        return
    write_table(args.output, rows)
    speed_table.plot(rows, args.output.with_suffix(".png"), args.reference)
    keys = ("variant", "cells", "status", "healthy", "wall_s_per_rev", "lacey_window_error",
            "map_l1_rel", "snapshot_map_l1_rel", "angle_error_deg", "within_tolerance")
    print(" | ".join(keys))
    for r in rows:
        print(" | ".join(f"{r.get(k, ''):.3g}" if isinstance(r.get(k), float)
                         else str(r.get(k, "")) for k in keys), flush=True)
    ref = ComparedRun.load(args.archive, args.reference)
    if ref is not None:
        print(f"reference snapshot noise (map L1 of its horizon against 1 s earlier):"
              f" {ref.snapshot_noise:.3f}; its window-mean angle"
              f" {ref.measured['angle_deg']:.1f} +- {ref.measured['angle_se_deg']:.1f}"
              " deg (standard error)")


def _prepare(args: argparse.Namespace, to_run: list[str], cases: dict[str, Path],
             runs: Path) -> None:
    """Generate and mesh the variants to run (restored from their packs where stopped before)."""
    meshed: dict[int, Path] = {}
    for name in to_run:
        scene = variant_scene(name, args.horizon, args.write_interval, args.defaults)
        said = restore_or_start_over(runs / (cases[name].name + ".tar.xz"), cases[name], scene)
        if said:
            print(said, flush=True)
        prepare_case(scene, cases[name], meshed.get(scene.cells))
        meshed.setdefault(scene.cells, cases[name])


def _carry(name: str, case: Path, packed: Path, window_start: float) -> None:
    """Pack a variant stopped part-way, to resume in another checkout; drop a finished one's pack.

    With the times of its window thinned to the maps (the window means need them).
    """
    if run_status(case).get("status") == "interrupted":
        try:
            said = carry_over(case, packed, thinned_from=window_start)
        except RestartError as err:
            said = f"{name}: not packed: {err}"
        if said:
            print(said, flush=True)
    elif reached_end(case) and packed.exists():
        packed.unlink()
        print(f"{name}: finished; its restart archive {packed} was removed", flush=True)


def _run(args: argparse.Namespace, to_run: list[str], names: list[str],
         cases: dict[str, Path], runs: Path) -> tuple[list[str], bool]:
    """Run ``to_run``, ``--jobs`` at once; after each, pack and tabulate. Failed ones, stopped?

    A stop signal stops the batch cleanly (:func:`cases.batch.run_cases`):
    no queued variant starts, the running ones write their time and stop,
    and a rerun resumes them.
    """
    by_case = {cases[n]: n for n in to_run}
    failed: list[str] = []
    stopped = False

    def done(case: Path, error: str | None) -> None:
        nonlocal stopped
        name = by_case[case]
        if error == NOT_STARTED:
            stopped = True
            return
        interrupted = run_status(case).get("status") == "interrupted"
        stopped |= interrupted
        state = "finished" if error is None else ("interrupted" if interrupted else "FAILED")
        print(f"{name}: {state} (log: {case})", flush=True)
        if error is not None:
            failed.append(name)
        # packed before it is measured: packing reconstructs a decomposed
        # run's newest times, which the measures need
        _carry(name, case, runs / (case.name + ".tar.xz"), args.window_start)
        _report(args, names, cases)

    cpus = {cases[n]: int(VARIANTS[n].get("n_procs", 1)) for n in to_run}
    # the driver alone, to the horizon (a kept case may have been made for
    # another); the measures post-process what it wrote
    command = [sys.executable, "-m", "cases.cli", "run", ".", "--end-time", repr(args.horizon)]
    asyncio.run(run_cases([cases[n] for n in to_run], args.jobs, cpus=cpus, command=command,
                          on_done=done))
    return failed, stopped


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    if args.markdown:
        print(markdown(args.output or OUTPUTS[args.defaults][1]))
        return 0
    if args.diff:
        print(diff(args.output or OUTPUTS[args.defaults][1], args.diff, args.only))
        return 0
    given_study = args.study
    args.study = args.study or STUDIES.get(args.defaults, STUDY)
    args.workdir = args.workdir or OUTPUTS[args.defaults][0]
    args.output = args.output or OUTPUTS[args.defaults][1]
    args.archive = args.archive or args.output.with_name(args.output.stem + "_compared")
    # the restart archives of the variants stopped part-way (cases.restart)
    runs = args.output.with_name(args.output.stem + "_runs")
    study = Study(VARIANTS)
    if given_study:          # the defaults' own study needs no check (a test's table lacks it)
        study.select([given_study], option="--study")
    names = _names(args, study)
    with study.workdir(args.workdir) as workdir:
        cases = {n: study.case(workdir, n) for n in names}
        done = [n for n in names if _archived(args, n, cases[n])]
        if done:
            print(f"archived in {args.archive}, not run again (--rerun NAME runs one):"
                  f" {', '.join(done)}", flush=True)
        if args.report_only:
            _report(args, names, cases)
            return 0
        to_run = [n for n in names if n not in done]
        _prepare(args, to_run, cases, runs)
        failed, stopped = _run(args, to_run, names, cases, runs)
    if stopped:
        print("stopped by a signal: the running variants wrote their time;"
              " run the script again to resume", flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
