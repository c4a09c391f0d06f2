#!/usr/bin/env python3
"""Study: where the size scene's fines go, under the former and the dense-regime solid-solid closures.

Each variant is the size scene (175 and 1000 um at 1760 kg/m3, 15 % fill) with
a few settings changed, run from the mixed bed at rest for ``--revolutions``;
it then measures, from the written times:

- the radial core index about the bed's centroid (``postprocess.core``:
  positive when the fines sit nearer the centre than the large grains), its
  value at the first written time after one avalanche (``--early`` s), its
  last-revolution mean, and its exponential fit (seed 004's form, tau in
  revolutions, R^2), on the written series and on its centred mean over
  ``SMOOTH_REV`` revolution (recorded with the row);
- the Lacey index over the last revolution (``postprocess.mixing``);
- the passive bed's flux balance and its rotation next to the wall
  (``postprocess.flux``);
- each solid's mass drift and the largest total solids fraction
  (``postprocess.report``);
- the fines' slip against the large grains in the flowing layer, across
  the flow (positive into the bed) and along it, last revolution
  (``postprocess.slip``);
- the wall time per revolution.

Each variant run is packed (``--no-archive``: not) into
``docs/results/segregation/<case>.tar.xz`` (:mod:`cases.restart`: its
newest time whole, its last revolution's solids fractions, its reports),
and a variant whose case is not on disk but whose archive is (another
checkout, a later day) is restored from it first: a finished run is then
measured again without running, a stopped one resumes, one asked for more
revolutions runs on.

Variants: the former default (the hindrance lock, no segregation force),
the lock off, the dense-regime drag without a segregation force, the dense
closures (drag + stress partition + remixing), its drag coefficient c_d at
three values (the sensitivity), and the dense closures on three meshes.

Usage::

    python scripts/segregation_study.py [--revolutions 2] [--cells 1400]
        [--only NAME ...] [--workdir run/segregation_study]
        [-o docs/results/segregation_study.csv] [--no-archive]
    python scripts/segregation_study.py --markdown
    python scripts/segregation_study.py --measure-only [--only NAME ...]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
from pathlib import Path

import numpy as np

from cases.restart import restore_or_start_over
from cases.run import run_case, written_times
from cases.scene import RESUMABLE, dem_references, judged_as, load_scene
from cases.study import Study, add_arguments
from cases.variants import BEFORE_PRESSURE_WORK
from postprocess.io import CaseError, DrumCase, run_status, series_gaps
from postprocess.tables import markdown_table, read_table

SCENE = "size"
#: the span of the centred mean that the second tau fit smooths the index over
#: [revolutions]: about one period of the flowing layer's swings of the index
#: (0.17-0.27 revolution in the size scene, ``scripts/tau_spans.py``), short
#: of the relaxation itself; rows made at 0.1 say so in their span column
SMOOTH_REV = 0.2
#: each variant's last c-map (postprocess.core.core_map)
FIGURES = Path(__file__).resolve().parent.parent / "docs" / "results" / "segregation"
#: the size scene's solid-solid closures before the dense-regime ones
#: what every variant sets whatever the scene table's current values: eq 7's
#: own collisional pressure and no shear gate unless a variant says otherwise
PINNED = {"collisional_pressure": "phase", "segregation_shear_rate": 0.0}
FORMER = {"solid_drag_model": "solidSolidSyamlal", "solid_hindrance_coefficient": 1e5,
          "segregation_stress_fraction": "none", **PINNED}
NEW = {"solid_drag_model": "solidSolidEffectiveViscosity", "solid_hindrance_coefficient": 0.0,
       "solid_drag_cd": 0.02, "segregation_stress_fraction": "sizeRatioPower", **PINNED}

#: the scaled drums' step control, which scaled_size_calibrated halves
_SCALED_STEP = {key: getattr(load_scene("scaled_size"), key) for key in ("max_co", "max_delta_t")}

#: the dense-regime drag alone, for the density scenes (eq 7's collisional pressure)
DENSE_DRAG = {"solid_drag_model": "solidSolidEffectiveViscosity",
              "solid_hindrance_coefficient": 0.0, "solid_drag_cd": 0.02,
              "segregation_stress_fraction": "none", "collisional_pressure": "phase"}

#: the stress partition on the pair's weight where enduring contacts carry
#: the contact pressure (src/ solidSolidSegregation, gate frictional)
GATED_WEIGHT = {"segregation_pressure_gradient": "weight", "segregation_gate": "frictional"}
#: the same where the solids are packed to the onset of friction (gate packing)
PACKED_WEIGHT = {"segregation_pressure_gradient": "weight", "segregation_gate": "packing"}

#: name -> (overrides of the scene, cells or None for --cells)
VARIANTS: dict[str, tuple[dict, int | None]] = {
    "former default (hindrance 1e5)": (FORMER, None),
    "hindrance off": ({**FORMER, "solid_hindrance_coefficient": 0.0}, None),
    "dense drag, no segregation force": ({**NEW, "segregation_stress_fraction": "none"}, None),
    "dense drag, volume-share partition + remixing": (
        {**NEW, "segregation_stress_fraction": "volumeFraction"}, None),
    "dense closures": (NEW, None),
    "dense closures, the solver's phase pressure": (
        {**NEW, "segregation_mixture_pressure": False}, None),
    "c_d 0.002": ({**NEW, "solid_drag_cd": 0.002}, None),
    "sieving above 2/s": ({**NEW, "segregation_shear_rate": 2.0}, None),
    "c_d 0.002, no segregation force": (
        {**NEW, "solid_drag_cd": 0.002, "segregation_stress_fraction": "none"}, None),
    "c_d 0.002, sieving above 2/s": (
        {**NEW, "solid_drag_cd": 0.002, "segregation_shear_rate": 2.0}, None),
    "c_d 0.002, no segregation force, air viscosity / 100": (
        {**NEW, "solid_drag_cd": 0.002, "segregation_stress_fraction": "none",
         "air_viscosity": 1.84e-7}, None),
    "c_d 0.002, no segregation force, mixture friction": (
        {**NEW, "solid_drag_cd": 0.002, "segregation_stress_fraction": "none",
         "friction_stress": "mixture"}, None),
    "c_d 0.002, mixture collisional pressure": (
        {**NEW, "solid_drag_cd": 0.002, "collisional_pressure": "mixture"}, None),
    "c_d 0.002, no segregation force, mixture collisional pressure": (
        {**NEW, "solid_drag_cd": 0.002, "segregation_stress_fraction": "none",
         "collisional_pressure": "mixture"}, None),
    "dense closures, mixture collisional pressure": (
        {**NEW, "collisional_pressure": "mixture"}, None),
    "c_d 0.002, air viscosity / 100": (
        {**NEW, "solid_drag_cd": 0.002, "air_viscosity": 1.84e-7}, None),
    "c_d 0.01": ({**NEW, "solid_drag_cd": 0.01}, None),
    "c_d 0.05": ({**NEW, "solid_drag_cd": 0.05}, None),
    "kappa 2": ({**NEW, "segregation_kappa": 2.0}, None),
    "dense closures, 5456 cells": (NEW, 5500),
    "dense closures, 21824 cells": (NEW, 22000),
    # the scaled drum of the DEM reference (docs/dem.md), on the DEM's mesh;
    # c_d from scripts/segregation_calibration.py at its layer's mid-depth
    "scaled drum, dense closures": ({**NEW, "solid_drag_cd": 0.2}, 2000),
    "scaled drum, dense closures, mixture friction": (
        {**NEW, "solid_drag_cd": 0.2, "friction_stress": "mixture"}, 2000),
    "scaled drum, dense closures, mixture collisional pressure": (
        {**NEW, "solid_drag_cd": 0.2, "collisional_pressure": "mixture"}, 2000),
    "c_d 0.002, mixture collisional pressure, sieving above 1/s": (
        {**NEW, "solid_drag_cd": 0.002, "collisional_pressure": "mixture",
         "segregation_shear_rate": 1.0}, None),
    "scaled drum, default closures, sieving above 1/s": (
        {**NEW, "solid_drag_cd": 0.2, "collisional_pressure": "mixture",
         "segregation_shear_rate": 1.0}, 2000),
    # the sensitivity to the drag coefficient, about the fitted 0.2
    "scaled drum, default closures, c_d 0.1": (
        {**NEW, "solid_drag_cd": 0.1, "collisional_pressure": "mixture",
         "segregation_shear_rate": 1.0}, 2000),
    "scaled drum, default closures, c_d 0.4": (
        {**NEW, "solid_drag_cd": 0.4, "collisional_pressure": "mixture",
         "segregation_shear_rate": 1.0}, 2000),
    "dense closures, mixture collisional pressure, 5456 cells": (
        {**NEW, "collisional_pressure": "mixture"}, 5500),
    "scaled drum, dense closures, no segregation force": (
        {**NEW, "solid_drag_cd": 0.2, "segregation_stress_fraction": "none"}, 2000),
    # the scene table's own closures (the size scenes' default) on the three
    # meshes, and the scaled drum's sensitivity to the stress fraction's kappa
    "default closures": ({}, None),
    "default closures, 5456 cells": ({}, 5500),
    # the mixture's collisional part from a solids fraction of 0.15 (weight
    # 1 at alphaMinFriction): the default ramp's Theta runs away at 1e-3 s
    "default closures, 5456 cells, mixture pressure from 0.15 to 0.25": (
        {"mixture_pressure_alpha0": 0.15, "mixture_pressure_alpha1": 0.25}, 5500),
    # the granular temperature's pressure work from each solid's share of
    # the mixture's collisional pressure (the default ramp's runaway gone)
    "default closures, 5456 cells, mixture pressure work": ({"pressure_work": "mixture"}, 5500),
    "default closures, 5456 cells, mixture pressure work, partial elimination": (
        {"pressure_work": "mixture", "partial_elimination": True}, 5500),
    # and at a quarter of the step (is the core converged in the step?)
    "default closures, 5456 cells, mixture pressure work, partial elimination, maxCo 0.25": (
        {"pressure_work": "mixture", "partial_elimination": True, "max_co": 0.25}, 5500),
    # on both cores: two ranks pay off best at this size (benchmarks.md)
    "default closures, 21824 cells": ({"n_procs": 2}, 22000),
    # one PIMPLE outer corrector instead of 3 (issue 25's outer-loop lever)
    "default closures, 5456 cells, 1 outer corrector": ({"n_outer_correctors": 1}, 5500),
    # the same with the drag's implicit elimination between the phases: with
    # one corrector the explicit part of a large solid-solid drag is not iterated
    "default closures, 5456 cells, 1 outer corrector, partial elimination": (
        {"n_outer_correctors": 1, "partial_elimination": True}, 5500),
    "scaled drum, default closures, kappa 0.5": ({"segregation_kappa": 0.5}, 2000),
    "scaled drum, default closures, kappa 2": ({"segregation_kappa": 2.0}, 2000),
    # the scaled drum with the mu(I) of its DEM grains (scripts/dem_rheology.py)
    # at the scaled drums' step: the bed sloshes
    "calibrated drum, default closures": (_SCALED_STEP, 2000),
    # the same at its scene's half Courant number and 2e-3 s cap
    "calibrated drum, default closures, maxCo 0.5": ({}, 2000),
    # the scaled density drum with its DEM grains' mu(I), at the same step
    "calibrated density, default closures": ({}, 2000),
    # the density scenes (one size: no size-segregation force) under the
    # former closures (the hindrance lock), the dense-regime drag (below) and
    # mixture theory
    "scaled density, former closures": (FORMER, 2000),
    # the fill scenes (175 um CaCO3 and 1000 um Al2O3) under the default, on
    # the default mesh (on 1364 cells the size scene stays mixed)
    "fill 10 %, default closures": ({}, 5500),
    "fill 15 %, default closures": ({}, 5500),
    "fill 20 %, default closures": ({}, 5500),
    # the mixture theory of Tripathi and Khakhar (2013): each solid takes its
    # volume share of the contact pressure's gradient (volumeFraction: no
    # partition force; the solver's composition part of p' grad(alpha_k)
    # taken back), so the heavy grains sink by their excess weight
    "density scene, mixture theory": (
        DENSE_DRAG | {"segregation_stress_fraction": "volumeFraction",
                      "collisional_pressure": "mixture"}, None),
    "scaled density, mixture theory": (
        DENSE_DRAG | {"solid_drag_cd": 0.2, "segregation_stress_fraction": "volumeFraction",
                      "collisional_pressure": "mixture"}, 2000),
    # the stress partition acting on the weight, not the contact pressure's
    # gradient (src/ solidSolidSegregation, pressureGradient weight)
    "default closures, 5456 cells, weight partition": (
        {"segregation_pressure_gradient": "weight"}, 5500),
    "fill 10 %, default closures, weight partition": (
        {"segregation_pressure_gradient": "weight"}, 5500),
    "fill 15 %, default closures, weight partition": (
        {"segregation_pressure_gradient": "weight"}, 5500),
    "fill 20 %, default closures, weight partition": (
        {"segregation_pressure_gradient": "weight"}, 5500),
    # the same on the scaled drum, whose DEM reference judges it
    "scaled drum, default closures, weight partition": (
        {"segregation_pressure_gradient": "weight"}, 2000),
    # the weight partition where enduring contacts carry the pressure (gate
    # frictional: times pf/p), so that grains in flight are not sieved
    "default closures, 5456 cells, gated weight partition": (GATED_WEIGHT, 5500),
    "scaled drum, default closures, gated weight partition": (GATED_WEIGHT, 2000),
    "fill 10 %, default closures, gated weight partition": (GATED_WEIGHT, 5500),
    "fill 15 %, default closures, gated weight partition": (GATED_WEIGHT, 5500),
    "fill 20 %, default closures, gated weight partition": (GATED_WEIGHT, 5500),
    # the fill scenes' light fines and heavy large grains at size ratio 3,
    # whose DEM (scaled_fill_dem) judges the partitions where size and
    # density drive apart
    "scaled fill, default closures": ({}, 2000),
    "scaled fill, default closures, gated weight partition": (GATED_WEIGHT, 2000),
    "scaled fill, default closures, weight partition, packing gate": (PACKED_WEIGHT, 2000),
    # the same under a 5e-3 s cap on the step (at the scenes' 1e-2 s it diverges)
    "scaled fill, default closures, weight partition, packing gate, 5e-3 s cap": (
        PACKED_WEIGHT | {"max_delta_t": 5e-3}, 2000),
    # and without the composition part of the phase pressure taken back (an
    # explicit anti-diffusion of the composition, the suspect of the divergence)
    "scaled fill, default closures, weight partition, packing gate, the solver's phase pressure": (
        PACKED_WEIGHT | {"segregation_mixture_pressure": False}, 2000),
    # the weight partition gated by the solids fraction (gate packing)
    "default closures, 5456 cells, weight partition, packing gate": (PACKED_WEIGHT, 5500),
    "scaled drum, default closures, weight partition, packing gate": (PACKED_WEIGHT, 2000),
    "fill 10 %, default closures, weight partition, packing gate": (PACKED_WEIGHT, 5500),
    "fill 15 %, default closures, weight partition, packing gate": (PACKED_WEIGHT, 5500),
    "fill 20 %, default closures, weight partition, packing gate": (PACKED_WEIGHT, 5500),
    # the density scenes' c_d fitted to Xiao et al.'s density segregation
    # (scripts/segregation_calibration.py) in place of the size scenes'
    "scaled density, mixture theory, c_d 0.63": (
        DENSE_DRAG | {"solid_drag_cd": 0.63, "segregation_stress_fraction": "volumeFraction",
                      "collisional_pressure": "mixture"}, 2000),
    "density scene, mixture theory, c_d 0.21": (
        DENSE_DRAG | {"solid_drag_cd": 0.21, "segregation_stress_fraction": "volumeFraction",
                      "collisional_pressure": "mixture"}, None),
    "density scene, dense drag": (DENSE_DRAG, None),
    "density scene, dense drag, mixture collisional pressure": (
        DENSE_DRAG | {"collisional_pressure": "mixture"}, None),
}
#: a variant's name prefix -> its scene (every other variant runs the size scene)
SCENE_PREFIXES = {"scaled drum": "scaled_size", "calibrated drum": "scaled_size_calibrated",
                  "calibrated density": "scaled_density_calibrated",
                  "scaled fill": "scaled_fill",
                  "scaled density": "scaled_density",
                  "density scene": "density", "fill 10 %": "fill10", "fill 15 %": "fill15",
                  "fill 20 %": "fill20"}
#: the scene of the variants that do not run the size scene
SCENE_OF = {name: scene for name in VARIANTS for prefix, scene in SCENE_PREFIXES.items()
            if name.startswith(prefix)}


STUDY = Study({name: overrides for name, (overrides, _) in VARIANTS.items()})


#: the stress partition of every variant that names none: the contact
#: pressure's gradient, ungated, the scene table's (for a day the gated
#: partition of the weight, the variants called "gated weight partition",
#: replaced it); the variants called "default closures" are the scene
#: table's closures under it
CONTACT = {"segregation_pressure_gradient": "contact", "segregation_gate": "none"}


def variant_scene(name: str, cells: int, revolutions: float):
    """The scene of variant ``name``, run for ``revolutions``."""
    overrides, own_cells = VARIANTS[name]
    base = SCENE_OF.get(name, SCENE)
    # a variant that names no pressure work or drag coupling takes the former
    # ones (BEFORE_PRESSURE_WORK), so that the variants made then stay as they
    # were; "default closures" are the scene table's closures under them
    scene = load_scene(base, cells=own_cells or cells, stop_when_steady=False,
                       **({"write_interval": 1.0} if base == SCENE else {}),
                       **{**CONTACT, **BEFORE_PRESSURE_WORK, **overrides})
    return dataclasses.replace(scene, end_time=revolutions * scene.period)


#: the scenes with a DEM reference: their archives keep the last
#: revolution's velocities too, for scripts/dem_compare.py's surface speed
DEM_JUDGED = tuple(dem_references())


def archive_of(case: Path) -> Path:
    """Where a variant's case is packed: beside its figure."""
    return FIGURES / f"{case.name}.tar.xz"


def archive(name: str, case: Path) -> None:
    """Pack a finished or stopped variant, with its last revolution's solids fractions.

    Another checkout then measures it, draws its map, resumes it, feeds
    the reduced level's bench with a mean over that revolution or compares
    it with the DEM (:data:`DEM_JUDGED`: with the velocities). An archive
    that already holds the run as it is stays as it is.
    """
    from cases.restart import RestartError, carry_over

    times = written_times(case)
    if not times:
        return
    try:
        said = carry_over(case, archive_of(case),
                          thinned_from=max(0.0, times[-1] - DrumCase(case).period),
                          skip_unchanged=True,
                          keep=("alpha.*", "U.*") if judged_as(SCENE_OF.get(name, SCENE)) in DEM_JUDGED
                          else ("alpha.*",))
    except RestartError as err:
        said = f"{name}: not packed: {err}"
    if said:
        print(said, flush=True)


def measure_variant(name: str, case: Path, early: float) -> dict:
    """The measures of the module docstring, for one finished (or stopped) case."""
    from postprocess.core import core_map, core_report, core_series, read_core
    from postprocess.flux import flux_report
    from postprocess.mixing import mixing_report, window_means
    from postprocess.report import report
    from postprocess.slip import slip_report
    from postprocess.timeseries import fit_relaxation

    c = DrumCase(case)
    status = run_status(case)
    period = c.period
    summary = core_report(c)
    rows = read_core(case)
    # a time without a bed (its row names the error) has no index: NaN
    t, ri = core_series(rows, "radial_index_centroid")
    last = t >= t[-1] - period + 1e-9
    # a case resumed from an archive packed without its core series: its
    # early times are gone, so only its last revolution is measured (no fit)
    gaps = series_gaps(t, float(c.scene["write_interval"]))
    if gaps:
        print(f"{name}: the core series misses {gaps} written times; no first-revolution"
              " index and no tau", flush=True)
    ri_early = np.where(last, ri, math.nan) if gaps else ri
    ri_fit = np.full_like(ri, math.nan) if gaps else ri
    fit = fit_relaxation(t / period, ri_fit)
    smooth = fit_relaxation(t / period, ri_fit, smooth_over=SMOOTH_REV)
    first = int(np.argmax(t >= early - 1e-9)) if np.any(t >= early - 1e-9) else -1
    mixing_report(c)
    lacey = window_means(case, t[-1] - period)["lacey"]
    try:
        flux = flux_report(c)
    except CaseError as err:    # a bed that has not rolled yet: no passive bed
        print(f"{name}: no flux balance: {err}", flush=True)
        flux = {}
    beds = report(c, maps=False)
    m0 = beds[0].masses
    row = {"variant": name, "overrides": json.dumps(VARIANTS[name][0]),
           "cells": c.mesh.n_cells, "status": status["status"],
           "sim_time_s": status["sim_time"], "revolutions": t[-1] / period,
           f"ri_at_{early:g}s": ri_early[first] if first >= 0 else math.nan,
           "ri_first_rev": float(np.nanmean(ri_early[(t > 0) & (t <= period + 1e-9)])),
           "ri_last_rev": float(np.nanmean(ri[last])),
           "c_inner_last_rev": float(np.nanmean([float(r.get("c_inner_centroid", math.nan))
                                                 for r, k in zip(rows, last) if k])),
           "c_outer_last_rev": float(np.nanmean([float(r.get("c_outer_centroid", math.nan))
                                                 for r, k in zip(rows, last) if k])),
           "tau_rev": fit.tau if fit.fitted else math.nan, "tau_r2": fit.r2,
           "tau_smoothed_rev": smooth.tau if smooth.fitted else math.nan,
           "tau_smoothed_r2": smooth.r2, "tau_smoothed_span_rev": SMOOTH_REV,
           "lacey_last_rev": lacey,
           "flux_up_ratio": flux.get("up_ratio", math.nan),
           "flux_down_over_up": flux.get("down_ratio", math.nan),
           "wall_rotation": flux.get("wall_rotation", math.nan),
           "max_solids": max(b.max_solids for b in beds),
           "wall_s_per_rev": (status["wall_seconds_total"] / status["sim_seconds_total"] * period
                              if status.get("sim_seconds_total") else math.nan)}
    for p in c.solid_phases:
        row[f"mass_drift_{p}"] = max(abs(b.masses[p] / m0[p] - 1) for b in beds)
    try:
        slip = slip_report(c)
        row.update(slip_layer_normal_mm_s=1e3 * slip.layer_normal,
                   slip_layer_along_mm_s=1e3 * slip.layer_along,
                   slip_passive_normal_mm_s=1e3 * slip.passive_normal,
                   slip_passive_along_mm_s=1e3 * slip.passive_along)
    except CaseError as err:
        print(f"{name}: no slip measures: {err}", flush=True)
    row["centre"] = summary.get("centre", "")
    FIGURES.mkdir(parents=True, exist_ok=True)
    core_map(c, path=FIGURES / f"{case.name}.png")
    return row


COLUMNS = {"variant": ("variant", "s"), "cells": ("cells", "d"),
           "revolutions": ("revolutions", ".2f"), "ri_at_4s": ("RI at 4 s", "+.3f"),
           "ri_first_rev": ("RI rev 1", "+.3f"), "ri_last_rev": ("RI last rev", "+.3f"), "c_inner_last_rev": ("c inner", ".3f"),
           "c_outer_last_rev": ("c outer", ".3f"), "tau_rev": ("tau [rev]", ".2f"),
           "tau_r2": ("R^2", ".2f"), "tau_smoothed_rev": ("tau, centred mean [rev]", ".2f"),
           "tau_smoothed_span_rev": ("its span [rev]", ".1f"),
           "tau_smoothed_r2": ("its R^2", ".2f"), "lacey_last_rev": ("Lacey last rev", ".3f"),
           "wall_rotation": ("wall rotation", ".3f"), "flux_up_ratio": ("flux up / ideal", ".3f"),
           "flux_down_over_up": ("flux down / up", ".3f"), "max_solids": ("max solids", ".3f"),
           "slip_layer_normal_mm_s": ("slip into bed, layer [mm/s]", "+.2f"),
           "slip_layer_along_mm_s": ("slip along flow, layer [mm/s]", "+.2f"),
           "slip_passive_along_mm_s": ("slip along flow, passive bed [mm/s]", "+.3f"),
           "wall_s_per_rev": ("wall s/rev", ".0f")}


def markdown(table: Path, only: list[str] | None = None) -> str:
    """The results page's table of a study CSV (the rows of ``only``, in its order; all without)."""
    rows = read_table(table)
    if only:
        by_name = {r["variant"]: r for r in rows}
        rows = [by_name[n] for n in only if n in by_name]
    keys = [k for k in COLUMNS if rows and any(r.get(k, "") != "" for r in rows)]

    def cell(r: dict, k: str) -> str:
        fmt = COLUMNS[k][1]
        if fmt == "s" or r.get(k, "") in ("", "nan"):
            return r.get(k, "") or "-"
        return format(int(float(r[k])) if fmt == "d" else float(r[k]), fmt)

    return markdown_table([COLUMNS[k][0] for k in keys], [[cell(r, k) for k in keys] for r in rows])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cells", type=int, default=1400)
    parser.add_argument("--revolutions", type=float, default=2.0)
    parser.add_argument("--early", type=float, default=4.0,
                        help="the time of the first-avalanche column [s]")
    add_arguments(parser, output=Path("docs/results/segregation_study.csv"),
                  workdir=Path("run/segregation_study"))
    parser.add_argument("--markdown", action="store_true",
                        help="run nothing: print the table of --output as markdown")
    parser.add_argument("--measure-only", action="store_true",
                        help="run nothing: measure the kept cases of --workdir again")
    parser.add_argument("--no-archive", action="store_true",
                        help="do not pack the cases run into docs/results/segregation/")
    args = parser.parse_args(argv)
    if args.markdown:
        print(markdown(args.output, args.only))
        return 0
    names = STUDY.select(args.only)
    failed = []

    def run_one(name: str, workdir: Path, mesh_from: Path | None) -> tuple[dict | None, Path]:
        if args.measure_only:
            case = STUDY.case(workdir, name)
            return (measure_variant(name, case, args.early) if case.is_dir() else None), case
        scene = variant_scene(name, args.cells, args.revolutions)
        case = STUDY.case(workdir, name)
        said = restore_or_start_over(archive_of(case), case, scene, ignore=RESUMABLE)
        if said:
            print(said, flush=True)
        case = STUDY.prepare(scene, workdir, name, mesh_from, RESUMABLE)
        if run_case(case, end_time=scene.end_time, progress_every=300, out=sys.stdout):
            failed.append(name)
            print(f"{name}: the run failed (see {case})", file=sys.stderr, flush=True)
        if not args.no_archive:
            archive(name, case)
        return measure_variant(name, case, args.early), case

    with STUDY.workdir(args.workdir) as workdir:
        STUDY.run(names, workdir, run_one, output=args.output, digits=4)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
