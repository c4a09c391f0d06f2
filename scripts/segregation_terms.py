#!/usr/bin/env python3
"""Which term moves the fines where: the closures' fields of kept study cases.

For each case of ``scripts/segregation_study.py`` named, the script restarts
the case from a written time for ``--duration`` s with the closure
diagnostics on (the pair's ``Kvisc``, ``segregationForce`` and each phase's
``pPrime``; a copy in ``--workdir``, the case itself is not touched), and
reports, in the flowing layer and the passive bed (``postprocess.slip``):

- the phase-pressure derivative of the fines over the large grains'
  (``pPrime.<phase>``): the solver pushes each phase down its own fraction
  gradient with it, so a ratio far above 1 pushes the fines out of the
  dilating layer towards the free surface;
- the segregation model's whole force on the fines along the flow and into
  the bed (partition, remixing and the phase pressure's composition part
  taken back), and the slip it alone would give, force/K_visc;
- the mean solids fraction and the partition's gate (``sieveGate``, 1
  where the scene has none);
- its partition term alone, ``(phi_s - f_s) grad(p)`` times the gate, with
  p the contact pressure (``pContact``, its gradient from ``postProcess``),
  or the pair's weight ``alpha rho_b g`` under the weight partition, the slip it
  alone would give, and the contact support: the contact pressure's
  gradient into the bed over the solids' weight into the bed (1 where the
  contact pressure holds the bed up, as the partition's theory assumes);
- the light grains' buoyancy in the mixture, ``alpha phi_s phi_l (rho_s -
  rho_l) g`` on the fines (each solid's weight against its volume share of
  a pressure gradient that holds the bed's weight: the mixture theory's
  density segregation, which the solver applies through gravity and the
  phase pressure), and the slip it alone would give, buoyancy/K_visc;
- the slip of the fines against the large grains that the run shows.

Usage::

    python scripts/segregation_terms.py NAME [NAME ...] [--time 20] [--duration 0.2]
        [--study-workdir run/segregation_study] [--workdir run/segregation_terms]
        [-o docs/results/segregation_terms.csv]
"""

from __future__ import annotations

import argparse
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
from foamlib import FoamFile

from cases.variants import case_folder
from postprocess.core import fines_and_large, omega_of
from postprocess.io import DrumCase, time_folder
from postprocess.slip import bed_regions
from postprocess.tables import merge_table



def pair_names(case: DrumCase) -> tuple[str, str, float]:
    """The phase pair's drag and lift (segregation) names, and the sign of the force on the fines.

    Both name the scene's phases in their order (``cases.generate``), the
    second capitalised (OpenFOAM's phasePairKey); the written force is minus
    the force on the first phase.
    """
    a, b = (p["name"] for p in case.scene["phases"])
    s, _ = fines_and_large(case)
    b = b[:1].upper() + b[1:]
    return f"{a}And{b}", f"{a}In{b}", (-1.0 if s == a else 1.0)


def diagnostic_copy(case: Path, time: float, duration: float, target: Path) -> Path:
    """A copy of ``case`` from ``time`` that runs ``duration`` s with the closure fields written."""
    if target.exists():
        shutil.rmtree(target)
    target.mkdir(parents=True)
    for part in ("constant", "system", "0.orig", "scene.json"):
        src = case / part
        (shutil.copytree if src.is_dir() else shutil.copy)(src, target / part)
    start = time_folder(case, time)
    shutil.copytree(start, target / start.name)
    text = (target / "constant" / "phaseProperties").read_text()
    (target / "constant" / "phaseProperties").write_text(
        text.replace("writeFields     no;", "writeFields     yes;"))
    for props in (target / "constant").glob("turbulenceProperties.*"):
        with FoamFile(props) as f:
            if "RAS" in f and "multiSolidKineticTheoryCoeffs" in f["RAS"]:
                f["RAS"]["multiSolidKineticTheoryCoeffs"]["writeFields"] = True
    with FoamFile(target / "system" / "controlDict") as cd:
        cd["startFrom"] = "latestTime"
        cd["endTime"] = float(start.name) + duration
        cd["writeControl"] = "adjustableRunTime"
        cd["writeInterval"] = duration
        solver = cd["application"]
    with open(target / f"log.{solver}", "w") as log:
        subprocess.run([solver], cwd=target, stdout=log, stderr=subprocess.STDOUT, check=True)
    pair, _, _ = pair_names(DrumCase(target))
    with open(target / "log.postProcess", "w") as log:
        subprocess.run(["postProcess", "-func", f"grad(pContact.{pair})", "-latestTime"],
                       cwd=target, stdout=log, stderr=subprocess.STDOUT, check=True)
    return target


def terms(case_path: Path) -> dict:
    """The region means of the module docstring, at the copy's last time."""
    case = DrumCase(case_path)
    t = case.times()[-1]
    s, l = fines_and_large(case)
    mesh = case.mesh
    a_s, a_l = case.field(f"alpha.{s}", t), case.field(f"alpha.{l}", t)
    u_s, u_l = case.field(f"U.{s}", t), case.field(f"U.{l}", t)
    r = bed_regions(a_s, a_l, u_s, u_l, mesh.centres, mesh.volumes, omega_of(case),
                    float(case.scene["drum_diameter"]) / 2)
    row: dict = {"time": t}
    slip_along, slip_normal = r.components(u_s - u_l)
    ratio = case.field(f"pPrime.{s}", t) / np.maximum(case.field(f"pPrime.{l}", t), 1e-30)
    pair, lift, sign = pair_names(case)
    k = np.maximum(case.field(f"Kvisc.{pair}", t), 1e-30)
    has_force = case.has_field(f"segregationForce.{lift}", t)
    if has_force:
        force = sign * case.field(f"segregationForce.{lift}", t)
        f_along, f_normal = r.components(force)
    rho = {p["name"]: float(p["density"]) for p in case.scene["phases"]}
    alpha = np.maximum(a_s + a_l, 1e-12)
    gravity = np.array([0.0, -float(case.scene["gravity"])])
    buoyancy = ((a_s * a_l / alpha) * (rho[s] - rho[l]))[:, None] * gravity
    _, b_normal = r.components(buoyancy)
    _, weight_normal = r.components((a_s * rho[s] + a_l * rho[l])[:, None] * gravity)
    grad_p = case.field(f"grad(pContact.{pair})", t)[:, :2]
    _, grad_p_normal = r.components(grad_p)
    # the partition's gate (sieveGate, written where the scene gates it): 1 without
    gate = (case.field(f"sieveGate.{lift}", t) if case.has_field(f"sieveGate.{lift}", t)
            else np.ones(len(a_s)))
    if case.has_field(f"stressFraction.{lift}", t):
        # (phi_1 - f_1) grad(p) on the pair's first phase; on the fines with the force's sign
        first = case.scene["phases"][0]["name"]
        phi_1 = case.field(f"alpha.{first}", t) / alpha
        gap = -sign * (phi_1 - case.field(f"stressFraction.{lift}", t))
        if case.scene.get("segregation_pressure_gradient") == "weight":
            # the weight partition: the pair's weight alpha rho_b g for grad(p)
            partitioned = (a_s * rho[s] + a_l * rho[l])[:, None] * gravity
        else:
            partitioned = grad_p
        _, partition_normal = r.components((gap * gate)[:, None] * partitioned)
    else:
        partition_normal = np.full(len(a_s), math.nan)
    for region in ("layer", "passive"):
        row[f"{region}_cells"] = int(getattr(r, region).sum())
        row[f"{region}_alpha"] = r.mean(a_s + a_l, region)
        row[f"{region}_sieve_gate"] = r.mean(gate, region)
        row[f"{region}_pprime_ratio"] = r.mean(ratio, region)
        row[f"{region}_slip_normal_mm_s"] = 1e3 * r.mean(slip_normal, region)
        row[f"{region}_slip_along_mm_s"] = 1e3 * r.mean(slip_along, region)
        row[f"{region}_force_normal"] = r.mean(f_normal, region) if has_force else math.nan
        row[f"{region}_force_along"] = r.mean(f_along, region) if has_force else math.nan
        row[f"{region}_force_slip_normal_mm_s"] = (
            1e3 * r.mean(f_normal / k, region) if has_force else math.nan)
        row[f"{region}_contact_support"] = (r.mean(grad_p_normal, region)
                                            / r.mean(weight_normal, region))
        row[f"{region}_partition_normal"] = r.mean(partition_normal, region)
        row[f"{region}_partition_slip_normal_mm_s"] = 1e3 * r.mean(partition_normal / k, region)
        row[f"{region}_buoyancy_normal"] = r.mean(b_normal, region)
        row[f"{region}_buoyancy_slip_normal_mm_s"] = 1e3 * r.mean(b_normal / k, region)
    return row


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="+", help="variants of scripts/segregation_study.py")
    parser.add_argument("--time", type=float, default=20.0, help="the written time to start from [s]")
    parser.add_argument("--duration", type=float, default=0.2)
    parser.add_argument("--study-workdir", type=Path, default=Path("run/segregation_study"))
    parser.add_argument("--workdir", type=Path, default=Path("run/segregation_terms"))
    parser.add_argument("-o", "--output", type=Path,
                        default=Path("docs/results/segregation_terms.csv"))
    args = parser.parse_args(argv)
    rows = []
    for name in args.names:
        case = case_folder(args.study_workdir, name)
        if not case.is_dir():
            print(f"{name}: no case {case}; run scripts/segregation_study.py --only {name!r}",
                  file=sys.stderr)
            continue
        copy = diagnostic_copy(case, args.time, args.duration, case_folder(args.workdir, name))
        row = {"variant": name, **terms(copy)}
        rows.append(row)
        print(" | ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}"
                         for k, v in row.items()), flush=True)
    if rows:
        merge_table(args.output, rows, "variant")
    return 0 if rows else 1


if __name__ == "__main__":
    sys.exit(main())
