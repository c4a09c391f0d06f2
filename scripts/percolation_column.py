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
from cases.scene import load_scene
from mesh.box_mesh import SIDE_PATCHES, box_block_mesh
from postprocess.io import time_folders
from postprocess.tables import require_positive, write_table

SOLVER = "reactingMultiphaseEulerFoam"


def column_case(folder: Path, overrides: dict, cells: int, height: float,
                angle: float = 0.0) -> Path:
    """The size scene with ``overrides`` on the column's mesh (no fields set yet).

    With an ``angle`` [deg] the column is an inclined chute: periodic sides
    and gravity tilted by ``angle`` along x.
    """
    shutil.rmtree(folder, ignore_errors=True)
    scene = load_scene("size", write_format="ascii", stop_when_steady=False, **overrides)
    case = generate(scene, folder)
    (case / "system" / "blockMeshDict").write_text(
        box_block_mesh(height / cells, height, 1, cells, side_kind(angle)))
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


def side_kind(angle: float) -> str:
    """The column's sides (:data:`mesh.box_mesh.SIDE_PATCHES`): periodic for a chute."""
    return "cyclic" if angle > 0 else "symmetry"


def set_boundaries(time: Path, sides: str) -> None:
    """The ``sides`` patches' type on every field of ``time``; a still floor and lid for U."""
    for f in time.iterdir():
        if f.is_file():
            with FoamFieldFile(f) as field:
                for patch, kind in SIDE_PATCHES[sides].items():
                    field.boundary_field[patch] = {"type": kind}
                if f.name.startswith("U."):
                    field.boundary_field["wall"] = {"type": "noSlip"}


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
    parser.add_argument("--workdir", type=Path, default=Path("run/percolation_column"))
    parser.add_argument("-o", "--output", type=Path, default=Path("docs/results/percolation_column.csv"))
    args = parser.parse_args(argv)
    require_positive(parser, args, "cells", "height", "bed", "alpha", "settle", "sim_time",
                     "cd", "shear_rate_floor", "max_nut")
    closures = {"solid_drag_cd": args.cd, "solid_drag_shear_rate_floor": args.shear_rate_floor,
                "max_nut": args.max_nut, "segregation_shear_rate": 0.0,
                "closure_diagnostics": True}
    # 1. settle, no force
    settle = column_case(args.workdir / "settle", {**closures, "end_time": args.settle,
                                                   "write_interval": args.settle,
                                                   "segregation_stress_fraction": "none"},
                         args.cells, args.height, args.angle)
    shutil.copytree(settle / "0.orig", settle / "0")
    y = (np.arange(args.cells) + 0.5) * args.height / args.cells
    alpha = args.alpha * 0.5 * (1 - np.tanh((y - args.bed) / (args.height / args.cells)))
    for name, value in (("alpha.small", alpha / 2), ("alpha.large", alpha / 2),
                        ("alpha.air", 1 - alpha)):
        with FoamFieldFile(settle / "0" / name) as f:
            f.internal_field = value
    set_boundaries(settle / "0", side_kind(args.angle))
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
    settled_row = {"time_s": float(settled.name), "gap_mm": np.nan, "rate_mm_s": np.nan,
                   "predicted_mm_s": np.nan, "floor_pressure_pa": floor, "weight_pa": weight,
                   "max_nut": args.max_nut, "angle_deg": args.angle,
                   "solids_floor": solids[0], "solids_lid": solids[-1], "max_speed_m_s": speed}
    # 2. percolate from the settled state
    end = args.settle + args.sim_time
    perc = column_case(args.workdir / "percolate", {**closures, "end_time": end,
                                                    "write_interval": args.sim_time / 10},
                       args.cells, args.height, args.angle)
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
        a = a_s + a_l
        gap = float((a_s * y).sum() / a_s.sum() - (a_l * y).sum() / a_l.sum())
        predicted = np.nan          # the settled time: no force written yet
        if (t / "segregationForce.smallInLarge").exists():
            force = field(t, "segregationForce.smallInLarge", 1)
            w = np.where(a > 0.3, force / np.maximum(field(t, "Kd.smallAndLarge"), 1e-30), 0.0)
            predicted = float((a_s * a_l / np.maximum(a, 1e-12) * w).sum()
                              * (1 / a_s.sum() + 1 / a_l.sum()))
        rate = ((gap - previous[1]) / (float(t.name) - previous[0]) if previous else np.nan)
        rows.append({**settled_row, "time_s": float(t.name), "gap_mm": 1e3 * gap,
                     "rate_mm_s": 1e3 * rate, "predicted_mm_s": 1e3 * predicted})
        previous = (float(t.name), gap)
        print(f"t = {t.name:>6s} s: gap {1e3 * gap:+8.3f} mm, rate {1e3 * rate:+8.3f} mm/s,"
              f" the closures' {1e3 * predicted:+8.3f} mm/s")
    write_table(args.output, rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
