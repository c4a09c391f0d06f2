#!/usr/bin/env python3
"""Study: do the two solids of the packed bed turn with the drum, and together?

In a rolling drum the passive bed turns with the wall as a solid body, every
species alike. Each variant is the size scene (175 and 1000 um at 1760
kg/m3) with a few settings changed, run on the coarse mesh from the mixed
bed at rest; at every written time from ``--from`` on it measures each
phase's passive rotation (its speed along the drum's rotation over omega r,
``postprocess.bed.passive_rotation``: 1 for a bed turning with the drum),
the gap between the two, the dynamic angle of repose and the active layer,
and over the same window the mixing (:func:`segregation`: mean Lacey and
radial indices, the small phase's depth below the surface against the
large's). The evidence behind the scenes' ``solid_hindrance_coefficient``;
run longer (``--sim-time 60 --from 30``), whether it also keeps the bed
from segregating.

Usage::

    python scripts/slip_study.py [--cells 1400] [--sim-time 10] [--only NAME ...]
        [--workdir run/slip_study] [-o docs/results/slip_study.csv]
    python scripts/slip_study.py --markdown -o docs/results/slip_study.csv
    python scripts/slip_study.py --case CASE ...   # any case's latest time with velocities
"""

from __future__ import annotations

import argparse
import io
import json
import math
import sys
from pathlib import Path

import numpy as np

from cases.run import run_case
from cases.scene import load_scene
from cases.study import Study, add_arguments
from postprocess.bed import BedSampler
from postprocess.io import CaseError, DrumCase, run_status
from postprocess.report import measure
from postprocess.tables import markdown_table, read_table

SCENE = "size"
_OFF = {"solid_hindrance_coefficient": 0.0}
_PHASES_1000 = [{"name": "small", "diameter": 1000e-6, "density": 1760.0, "fraction": 0.5},
                {"name": "large", "diameter": 1000e-6, "density": 1760.0, "fraction": 0.5}]
_PHASES_500 = [{"name": "small", "diameter": 500e-6, "density": 1760.0, "fraction": 0.5},
               {"name": "large", "diameter": 1000e-6, "density": 1760.0, "fraction": 0.5}]

#: name -> overrides of the size scene (the table's, hindrance included)
VARIANTS: dict[str, dict] = {
    "no hindrance": _OFF,
    # the suspects, without the hindrance term
    "no hindrance, one solid in two phases (1000 um)": {**_OFF, "phases": _PHASES_1000},
    "no hindrance, 500 and 1000 um": {**_OFF, "phases": _PHASES_500},
    "no hindrance, friction on pf alone": {**_OFF, "friction_pressure": "frictional"},
    "no hindrance, Schaeffer 36 deg (no mu(I))": {
        **_OFF, "frictional_stress_model": "JohnsonJacksonSchaeffer", "friction_angle": 36.0},
    "no hindrance, Syamlal Cfr 0.3": {**_OFF, "solid_friction_coefficient": 0.3},
    # Gera et al. (2004): K_ls += C_hind p_f; 3e3 s/m2 is their 0.3 in cgs
    "C_hind 3e3": {"solid_hindrance_coefficient": 3e3},
    "C_hind 1e4": {"solid_hindrance_coefficient": 1e4},
    "C_hind 1e5 (table)": {},
}


#: the table's values when this study was run (2026-12-15) where they have
#: changed since: the bidisperse scenes' step cap went from 5e-3 to 1e-2 s
#: on 2026-12-15, and their outer correctors' p_rgh solves to the relative
#: tolerance on 2026-12-24; pinned, so that the kept cases resume and stay comparable
PINNED = {"max_delta_t": 5e-3, "relaxed_outer_pressure": False}

STUDY = Study(VARIANTS, prefix="slip_")


def variant_scene(name: str, cells: int, sim_time: float):
    """The scene of variant ``name``."""
    return load_scene(SCENE, cells=cells, end_time=sim_time, write_interval=2.0,
                      stop_when_steady=False, **{**PINNED, **VARIANTS[name]})


def measure_variant(name: str, case: Path, start: float) -> dict:
    """The passive rotation of each phase, the angle and the active layer, averaged."""
    c = DrumCase(case)
    status = run_status(case)
    times = [t for t in c.times() if t >= start - 1e-9]
    sampler = BedSampler(c.mesh.centres, c.scene["drum_diameter"] / 2)
    # report.measure reads each time's fields once, the passive rotation included
    beds = [measure(c, sampler, t)[0] for t in times]
    ratios = [b.rotation for b in beds]
    angles = [b.angle_deg for b in beds]
    layers = [b.active_layer_mm for b in beds]
    row: dict = {"variant": name, "overrides": json.dumps(VARIANTS[name]),
                 "cells": c.mesh.n_cells, "status": status["status"],
                 "sim_time_s": status["sim_time"], "window_s": f"{times[0]:g}-{times[-1]:g}"
                 if times else ""}
    for p in c.solid_phases:
        row[f"rotation_{p}"] = float(np.mean([r[p] for r in ratios])) if ratios else math.nan
    phases = c.solid_phases
    row["gap"] = row[f"rotation_{phases[0]}"] - row[f"rotation_{phases[-1]}"]
    row["angle_deg"] = float(np.nanmean(angles)) if angles else math.nan
    row["active_layer_mm"] = float(np.nanmean(layers)) if angles else math.nan
    row["wall_s_per_rev"] = (status["wall_seconds_total"] / status["sim_seconds_total"]
                             * c.period if status.get("sim_seconds_total") else math.nan)
    row.update(segregation(case, start))
    return row


def segregation(case: Path, start: float) -> dict[str, float]:
    """Mixing over the same window: mean Lacey and radial indices, mean depth gap.

    The hindrance that makes the phases turn together may also keep them
    from separating; ``depth_gap_mm`` is the small phase's mean depth below
    the surface minus the large phase's (positive: the small grains lower).
    """
    from postprocess.mixing import mixing_report, window_means

    mixing_report(case)
    means = window_means(case, start)
    return {"lacey_window": means["lacey"], "radial_window": means["radial_segregation"],
            "depth_gap_mm": 1e3 * (means["depth_small"] - means["depth_large"])}


def case_rotation(case: Path) -> tuple[float, dict[str, float]]:
    """Each phase's passive rotation at a case's latest time that has its velocities."""
    c = DrumCase(case)
    need = tuple(f"{q}.{p}" for p in c.solid_phases for q in ("alpha", "U"))
    times = c.times(complete_for=need)
    if not times:
        raise CaseError(f"{case}: no written time with {', '.join(need)}")
    t = times[-1]
    bed, _ = measure(c, BedSampler(c.mesh.centres, c.scene["drum_diameter"] / 2), t)
    return t, bed.rotation


#: the segregation columns of a table measured since 2026-12-15, and their formats
SEGREGATION_COLUMNS = {"lacey_window": ("Lacey (window)", ".3f"),
                       "radial_window": ("radial (window)", "+.3f"),
                       "depth_gap_mm": ("depth gap [mm]", "+.1f")}


def markdown(table: Path) -> str:
    """The table of docs/slip.md from a slip-study CSV (the segregation columns where measured)."""
    rows = read_table(table)
    extra = [k for k in SEGREGATION_COLUMNS if rows and k in rows[0]]
    return markdown_table(
        ["variant", "small: passive rotation", "large: passive rotation", "gap", "angle [deg]",
         "active layer [mm]", *(SEGREGATION_COLUMNS[k][0] for k in extra)],
        [[r["variant"], f"{float(r['rotation_small']):.3f}", f"{float(r['rotation_large']):.3f}",
          f"{float(r['gap']):+.3f}", f"{float(r['angle_deg']):.1f}",
          f"{float(r['active_layer_mm']):.1f}",
          *(format(float(r[k]), SEGREGATION_COLUMNS[k][1]) if r[k] else "-" for k in extra)]
         for r in rows])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cells", type=int, default=1400)
    parser.add_argument("--sim-time", type=float, default=10.0)
    parser.add_argument("--from", dest="start", type=float, default=6.0,
                        help="measure the written times from here on [s]")
    add_arguments(parser, output=Path("docs/results/slip_study.csv"),
                  workdir=Path("run/slip_study"))
    parser.add_argument("--markdown", action="store_true",
                        help="run nothing: print the table of --output as the README's markdown")
    parser.add_argument("--case", type=Path, nargs="+",
                        help="run nothing: print these cases' passive rotation, per phase")
    args = parser.parse_args(argv)
    if args.case:
        for case in args.case:
            try:
                t, rotation = case_rotation(case)
            except CaseError as err:
                print(err, file=sys.stderr)
                return 1
            print(f"{case}: t = {t:g} s: " + ", ".join(f"{p} {v:.3f}" for p, v in rotation.items()))
        return 0
    if args.markdown:
        print(markdown(args.output))
        return 0
    names = STUDY.select(args.only)
    failed = []

    def run_one(name: str, workdir: Path, mesh_from: Path | None) -> tuple[dict | None, Path]:
        case = STUDY.prepare(variant_scene(name, args.cells, args.sim_time), workdir, name,
                             mesh_from)
        if run_case(case, end_time=args.sim_time, progress_every=600, out=io.StringIO()):
            failed.append(name)
            print(f"{name}: the run failed (see {case})", file=sys.stderr, flush=True)
            return None, case
        return measure_variant(name, case, args.start), case

    # the table after every variant, keeping the rows of those this call does not run
    with STUDY.workdir(args.workdir) as workdir:
        STUDY.run(names, workdir, run_one, output=args.output, digits=4)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
