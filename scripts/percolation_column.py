#!/usr/bin/env python3
"""A one-dimensional column of the size scene's mixture: does it percolate at the closures' speed?

The groundwork of issue 21's percolation test. A column of ``--cells``
cells, one cell wide between symmetry planes, a no-slip floor and lid, holds
a 50:50 bed of the size scene's 175 and 1000 um grains (total solids
``--alpha``, a ``--bed`` deep, a smooth surface) under air. It runs in two
stages of reactingMultiphaseEulerFoam with the scene's closures:

1. **settle**: ``--settle`` s without the segregation force; then the
   contact pressure at the floor against the bed's weight per area
   (``sum alpha rho g dy``): where the two differ, something other than the
   contact pressure carries the weight;
2. **percolate**: ``--sim-time`` s with the stress-partition force
   everywhere (no shear gate: the column does not shear), its drag at
   ``--cd`` with the shear-rate floor ``--shear-rate-floor`` standing for
   the shear of a flowing layer. At every write: the gap between the two
   solids' centroids (negative: the fines below the large grains), its
   rate, and the closures' own prediction of that rate, the bed's mean of
   ``alpha_s alpha_l/alpha (F/K)`` weighted as the gap is, from the written
   force ``F`` and exchange coefficient ``K``.

With ``--angle`` the column is an inclined chute (periodic sides, gravity
tilted along the floor), the weight that of the bed normal to the floor.
With ``--lid-speed`` it is a shear cell: periodic sides, gravity normal to
the floor, the bed filling the cell (``--bed`` is the height) and the lid,
a wall of its own, moving along x at that speed through both stages, so
the bed shears and its viscosity stays finite. ``--fines-on-top`` starts
the settling stage with the fines above the large grains (the two halves
of the bed) instead of mixed, and settles it under the volume-fraction
stress partition (no partition force, the mixture-pressure term kept).
If the percolation stage fails, the table holds the settled state alone
and the script exits 1.

``--max-nut`` caps the solids' viscosity (the scene's 1000 m2/s; the
frictional viscosity of a bed at rest is far above any small cap).

Usage::

    python scripts/percolation_column.py [--max-nut 1000] [--workdir run/percolation_column]
        [-o docs/results/percolation_column.csv]
"""

from __future__ import annotations

import argparse
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
from foamlib import FoamFieldFile, FoamFile

from cases.generate import generate
from cases.scene import SceneError, load_scene
from mesh.box_mesh import SIDE_PATCHES, box_block_mesh
from postprocess.io import time_folders
from postprocess.tables import require_positive, write_table

SOLVER = "reactingMultiphaseEulerFoam"


def _flag(text: str) -> bool:
    """``true``/``false`` (or yes/no, 1/0) from the command line."""
    value = {"true": True, "yes": True, "1": True, "false": False, "no": False, "0": False}.get(
        text.strip().lower())
    if value is None:
        raise argparse.ArgumentTypeError(f"expected true or false, got {text!r}")
    return value


#: the step controls the command line may set, each as its scene parameter
#: (``--max-co`` ...; default: the scene's, which validates them): type, help
STEP_CONTROLS = {
    "max_co": (float, "the solver's Courant number"),
    "max_delta_t": (float, "the solver's largest step [s]"),
    "n_alpha_subcycles": (int, "the alpha equation's sub-cycles"),
    "n_outer_correctors": (int, "the PIMPLE outer correctors"),
    "mules_extrema_coeff": (float, "MULES extremaCoeff of the alpha equations"),
    "partial_elimination": (_flag, "the drag's implicit elimination between the phases (true/false)"),
}
#: the columns measured at each write of the percolation stage (NaN in the
#: settled row when that stage fails)
PER_WRITE = ("gap_mm", "rate_mm_s", "flux_rate_mm_s", "predicted_mm_s", "w_interior_mm_s",
             "w_predicted_mm_s")


def column_case(folder: Path, overrides: dict, cells: int, height: float,
                angle: float = 0.0, lid: bool = False) -> Path:
    """The size scene with ``overrides`` on the column's mesh (no fields set yet).

    With an ``angle`` [deg] the column is an inclined chute: periodic sides
    and gravity tilted by ``angle`` along x. With ``lid`` the lid is a patch
    of its own (a shear cell's moving wall) and the sides are periodic.
    """
    shutil.rmtree(folder, ignore_errors=True)
    scene = load_scene("size", write_format="ascii", stop_when_steady=False, **overrides)
    case = generate(scene, folder)
    (case / "system" / "blockMeshDict").write_text(
        box_block_mesh(height / cells, height, 1, cells, side_kind(angle, lid), lid=lid))
    g = scene.gravity
    with FoamFile(case / "constant" / "g") as gravity:
        gravity["value"] = [g * math.sin(math.radians(angle)),
                            -g * math.cos(math.radians(angle)), 0.0]
    with open(case / "log.blockMesh", "w") as log:
        subprocess.run(["blockMesh"], cwd=case, stdout=log, stderr=subprocess.STDOUT, check=True)
    with FoamFile(case / "system" / "controlDict") as cd:
        cd["functions"]["exchange"] = {
            "type": "writeObjects", "libs": ["utilityFunctionObjects"],
            "objects": ["Kd.smallAndLarge"], "writeOption": "anyWrite",
            "writeControl": "writeTime"}
    return case


def side_kind(angle: float, lid: bool = False) -> str:
    """The column's sides (:data:`mesh.box_mesh.SIDE_PATCHES`): periodic for a chute
    or a shear cell."""
    return "cyclic" if angle > 0 or lid else "symmetry"


def set_boundaries(time: Path, sides: str, lid_speed: float | None = None) -> None:
    """The ``sides`` patches' type on every field of ``time``; a still floor (and
    lid) for U. With ``lid_speed`` the patch ``lid`` takes the wall's condition
    of every field but U, which moves along x at that speed."""
    for f in time.iterdir():
        if f.is_file():
            with FoamFieldFile(f) as field:
                for patch, kind in SIDE_PATCHES[sides].items():
                    field.boundary_field[patch] = {"type": kind}
                if f.name.startswith("U."):
                    field.boundary_field["wall"] = {"type": "noSlip"}
                if lid_speed is not None:
                    field.boundary_field["lid"] = (
                        {"type": "fixedValue", "value": [lid_speed, 0.0, 0.0]}
                        if f.name.startswith("U.") else dict(field.boundary_field["wall"]))


def run_solver(case: Path) -> None:
    """Run the solver in ``case``; exit naming the case and the log if it fails."""
    with open(case / f"log.{SOLVER}", "w") as log:
        rc = subprocess.run([SOLVER], cwd=case, stdout=log, stderr=subprocess.STDOUT).returncode
    if rc:
        raise SystemExit(f"percolation_column: {SOLVER} failed in {case} (log.{SOLVER})")


def field(time: Path, name: str, component: int | None = None) -> np.ndarray:
    """A written cell field (a vector field's ``component``)."""
    v = np.asarray(FoamFieldFile(time / name).internal_field, dtype=float)
    return v[:, component] if component is not None else v


def weight_force(a_s: np.ndarray, a_l: np.ndarray, f_s: np.ndarray, rho: float, g: float,
                 angle: float = 0.0) -> np.ndarray:
    """The partition force on the fines, ``(phi_s - f_s) alpha rho g`` along -y [N/m3],
    where the contact pressure's gradient carries the bed's weight normal to the floor.

    The closure applies ``-(f_s - phi_s) grad p`` (solidSolidSegregation,
    term 1); with ``grad p = -alpha rho g cos(angle) e_y`` this is the force
    behind seed 001's percolation velocity (eq 19), free of the cell-scale
    noise of the written pressure's gradient.
    """
    a = a_s + a_l
    phi_s = a_s / np.maximum(a, 1e-12)
    return -(phi_s - f_s) * a * rho * g * math.cos(math.radians(angle))


def gap_rate(a_s: np.ndarray, a_l: np.ndarray, w: np.ndarray) -> float:
    """The rate [m/s] at which a relative velocity ``w = u_s - u_l`` (normal to
    the floor) moves the fines' and the large grains' centroids apart.

    The fines' flux relative to the solids' mean is ``a_s a_l / a w``; summed
    over the bed cells (solids above 0.3) and divided by each species'
    volume it moves the two centroids apart.
    """
    a = a_s + a_l
    w = np.where(a > 0.3, w, 0.0)
    return float((a_s * a_l / np.maximum(a, 1e-12) * w).sum() * (1 / a_s.sum() + 1 / a_l.sum()))


def interior(values: np.ndarray) -> float:
    """The mean of a column's cell values over its middle half, clear of the
    floor's and the lid's no-slip layers."""
    n = len(values)
    return float(np.mean(values[n // 4:n - n // 4]))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cells", type=int, default=15)
    parser.add_argument("--height", type=float, default=0.03, help="column height [m]")
    parser.add_argument("--bed", type=float, default=0.024, help="bed depth [m]")
    parser.add_argument("--alpha", type=float, default=0.5, help="the bed's solids fraction")
    parser.add_argument("--settle", type=float, default=1.0, help="settling time [s]")
    parser.add_argument("--sim-time", type=float, default=0.5, help="percolation time [s]")
    parser.add_argument("--cd", type=float, default=0.002)
    parser.add_argument("--shear-rate-floor", type=float, default=10.0)
    parser.add_argument("--max-nut", type=float, default=1000.0)
    parser.add_argument("--angle", type=float, default=0.0,
                        help="the chute's inclination [deg] (0: the column at rest)")
    parser.add_argument("--lid-speed", type=float, default=None,
                        help="a shear cell: the lid's speed along x [m/s]")
    parser.add_argument("--fines-on-top", action="store_true",
                        help="settle from the fines above the large grains")
    for name, (kind, text) in STEP_CONTROLS.items():
        parser.add_argument(f"--{name.replace('_', '-')}", type=kind, default=None,
                            help=f"{text} (default: the scene's)")
    parser.add_argument("--workdir", type=Path, default=Path("run/percolation_column"))
    parser.add_argument("-o", "--output", type=Path, default=Path("docs/results/percolation_column.csv"))
    args = parser.parse_args(argv)
    require_positive(parser, args, "cells", "height", "bed", "alpha", "settle", "sim_time",
                     "cd", "shear_rate_floor", "max_nut")
    if args.lid_speed is not None:
        require_positive(parser, args, "lid_speed")
    if args.lid_speed is not None and args.angle:
        parser.error("parameter '--lid-speed' makes a shear cell: give it no '--angle'")
    lid = args.lid_speed is not None
    closures = {"solid_drag_cd": args.cd, "solid_drag_shear_rate_floor": args.shear_rate_floor,
                "max_nut": args.max_nut, "segregation_shear_rate": 0.0,
                "closure_diagnostics": True,
                **{name: getattr(args, name) for name in STEP_CONTROLS
                   if getattr(args, name) is not None}}
    try:
        load_scene("size", **closures)
    except SceneError as bad:
        parser.error(str(bad))
    # 1. settle, no force; a layered bed keeps the segregation model's
    # mixture-pressure term (f = phi: no partition force), without which the
    # solver's own composition diffusion mixes the layers within 0.5 s
    settle_fraction = "volumeFraction" if args.fines_on_top else "none"
    settle = column_case(args.workdir / "settle", {**closures, "end_time": args.settle,
                                                   "write_interval": args.settle,
                                                   "segregation_stress_fraction": settle_fraction},
                         args.cells, args.height, args.angle, lid)
    shutil.copytree(settle / "0.orig", settle / "0")
    y = (np.arange(args.cells) + 0.5) * args.height / args.cells
    bed = args.height if lid else args.bed
    alpha = args.alpha * 0.5 * (1 - np.tanh((y - bed) / (args.height / args.cells)))
    share = np.where(y > bed / 2, 1.0, 0.0) if args.fines_on_top else np.full_like(y, 0.5)
    for name, value in (("alpha.small", alpha * share), ("alpha.large", alpha * (1 - share)),
                        ("alpha.air", 1 - alpha)):
        with FoamFieldFile(settle / "0" / name) as f:
            f.internal_field = value
    set_boundaries(settle / "0", side_kind(args.angle, lid), args.lid_speed)
    run_solver(settle)
    settled = time_folders(settle)[-1][1]
    scene = load_scene("size")
    rho = scene.phases[0].density
    dy = args.height / args.cells
    solids = field(settled, "alpha.small") + field(settled, "alpha.large")
    # the weight normal to the floor (a chute's is cos(angle) of it)
    weight = float(np.sum(solids * rho * scene.gravity * dy) * math.cos(math.radians(args.angle)))
    floor = float(field(settled, "pContact.smallAndLarge")[0])
    speed = float(max(np.max(np.abs(field(settled, f"U.{p}", 0))) for p in ("small", "large")))
    print(f"settled at {settled.name} s: contact pressure at the floor {floor:.1f} Pa,"
          f" the bed's weight per floor area {weight:.1f} Pa (ratio {floor / weight:.2f});"
          f" total solids {solids[0]:.3f} at the floor, {solids[-1]:.3f} under the lid;"
          f" the solids' largest speed along the floor {speed:.2f} m/s")
    settled_row = {"time_s": float(settled.name), **dict.fromkeys(PER_WRITE, np.nan),
                   "floor_pressure_pa": floor, "weight_pa": weight,
                   "max_nut": args.max_nut, "angle_deg": args.angle,
                   "lid_speed_m_s": args.lid_speed if lid else 0.0,
                   "solids_floor": solids[0], "solids_lid": solids[-1], "max_speed_m_s": speed}
    # 2. percolate from the settled state
    end = args.settle + args.sim_time
    perc = column_case(args.workdir / "percolate", {**closures, "end_time": end,
                                                    "write_interval": args.sim_time / 10},
                       args.cells, args.height, args.angle, lid)
    shutil.copytree(settled, perc / settled.name)
    with FoamFile(perc / "system" / "controlDict") as cd:
        cd["startFrom"] = "latestTime"
    try:
        run_solver(perc)
    except SystemExit as failed:
        write_table(args.output, [settled_row])
        print(failed, file=sys.stderr)
        return 1
    rows, previous = [], None
    for _, t in time_folders(perc):
        a_s, a_l = field(t, "alpha.small"), field(t, "alpha.large")
        gap = float((a_s * y).sum() / a_s.sum() - (a_l * y).sum() / a_l.sum())
        w = field(t, "U.small", 1) - field(t, "U.large", 1)
        # the closures' relative velocity where the contact pressure carries
        # the weight (NaN at the settled time: no stress fraction written yet)
        w_closure = np.full_like(w, np.nan)
        if (t / "stressFraction.smallInLarge").exists():
            w_closure = weight_force(a_s, a_l, field(t, "stressFraction.smallInLarge"), rho,
                                     scene.gravity, args.angle) / field(t, "Kd.smallAndLarge")
        rate = ((gap - previous[1]) / (float(t.name) - previous[0]) if previous else np.nan)
        rows.append({**settled_row, "time_s": float(t.name), "gap_mm": 1e3 * gap,
                     "rate_mm_s": 1e3 * rate,
                     "flux_rate_mm_s": 1e3 * gap_rate(a_s, a_l, w),
                     "predicted_mm_s": 1e3 * gap_rate(a_s, a_l, w_closure),
                     "w_interior_mm_s": 1e3 * interior(w),
                     "w_predicted_mm_s": 1e3 * interior(w_closure)})
        previous = (float(t.name), gap)
        r = rows[-1]
        print(f"t = {t.name:>6s} s: gap {r['gap_mm']:+8.3f} mm, rate {r['rate_mm_s']:+8.4f} mm/s"
              f" (its fluxes' {r['flux_rate_mm_s']:+8.4f}, the closures' {r['predicted_mm_s']:+8.4f});"
              f" fines against large in the middle half {r['w_interior_mm_s']:+8.4f} mm/s"
              f" (the closures' {r['w_predicted_mm_s']:+8.4f})")
    times = np.array([r["time_s"] for r in rows])
    slope = float(np.polyfit(times, [r["gap_mm"] for r in rows], 1)[0])

    def mean(key: str) -> float:
        return float(np.nanmean([r[key] for r in rows[1:]]))

    print(f"over {times[-1] - times[0]:g} s: the gap falls at {slope:+.4f} mm/s (least squares);"
          f" its fluxes' mean {mean('flux_rate_mm_s'):+.4f}, the closures' on the weight"
          f" {mean('predicted_mm_s'):+.4f}; in the middle half the fines sink through the large"
          f" at {mean('w_interior_mm_s'):+.4f} mm/s, the closures' {mean('w_predicted_mm_s'):+.4f}")
    write_table(args.output, rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
