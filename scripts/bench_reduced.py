#!/usr/bin/env python3
"""Benchmark of the reduced model level: its speed, and its error against the full runs.

For each of the study's bidisperse scenes (size, fill10, fill15, fill20) it
generates the reduced case (``model = "reduced"``, analytic kinematics, the
scene's own mesh), runs it to its steady state (``drum-case run CASE``, a
Python of its own: its wall time from start-up, and the run's and the
solver's from ``run_status.json``) and measures, at its last
time, the fines' share ``c`` (:func:`postprocess.compare.compare`'s ``x``,
L1 over the bed on a common raster), the radial index about the bed's
centroid (:func:`postprocess.core.radial_index`) and the Lacey index
(:mod:`postprocess.indices`, 10 mm windows). Where a full multi-fluid run's
fields are archived (``docs/results/<scene>/restart.tar.xz``: its newest
time whole, and with ``drum-case pack --thinned-from`` the solids
fractions of the times before it) the same measures, averaged over the
written times of its last revolution (:func:`reference_times`; the newest
time alone where the archive holds no other), are the reference, and a
second reduced case takes its kinematics from that run
(``reduced_kinematics = "case"``). The DEM references are averaged the
same way. Where only the full run's indices are archived
(``docs/results/<scene>/indices.csv``), its Lacey index and radial
segregation over its last revolution are the reference. Then a grid study
(``reduced_cells_across_layer``) of fill15, and the segregation sweep at
this level (``cases/sweeps/segregation_reduced.toml``, ``drum-case sweep``
timed from its start-up to ``results.csv``, with the load average).

Writes ``docs/results/reduced_bench.csv`` (one row per run),
``docs/results/reduced_bench.png`` (wall time against the errors),
``docs/results/reduced_fill15_maps.png``, ``reduced_bench_sweep.json`` and
``reduced_sweep.csv`` (the sweep's ``results.csv``), and prints the
markdown table of ``docs/reduced.md``.

Usage::

    python scripts/bench_reduced.py [--workdir run/reduced_bench] [--skip-sweep]
    python scripts/bench_reduced.py --dem        # the scaled scenes against their DEM runs
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from cases.generate import generate  # noqa: E402
from cases.restart import restored_copy  # noqa: E402
from cases.scene import dem_references, load_scene  # noqa: E402
from cases.variants import case_folder  # noqa: E402
from postprocess.compare import compare  # noqa: E402
from postprocess.core import bed_centroid, radial_index  # noqa: E402
from postprocess.indices import WINDOW, WindowMap, bed_samples, mixing_indices  # noqa: E402
from postprocess.io import DrumCase  # noqa: E402
from postprocess.mixing import small_and_large, window_means  # noqa: E402
from postprocess.tables import write_table  # noqa: E402

SCENES = ("size", "fill10", "fill15", "fill20")
RESULTS = ROOT / "docs" / "results"
COLUMNS = ("scene", "level", "kinematics", "angle_deg", "cells_across_layer", "bed_cells",
           "process_wall_s", "process_cpu_s", "wall_s",
           "solver_wall_s", "revolutions", "stopped_because", "fines_drift", "reference",
           "l1_c", "radial_index", "radial_index_reference", "radial_index_error", "lacey",
           "lacey_reference", "lacey_error", "radial_segregation",
           "radial_segregation_reference", "radial_segregation_error")


def measures(case: DrumCase, times: float | list[float] | tuple[float, ...]) -> dict[str, float]:
    """Lacey (10 mm windows), radial index about the centroid, radial segregation.

    At one written time, or the mean of each over a list of times.
    """
    from postprocess.segregation import radial_segregation

    if isinstance(times, (list, tuple)) and not times:
        raise ValueError("parameter 'times' is empty: no written time to measure")
    a, b = small_and_large(case)
    mesh = case.mesh
    windows = WindowMap.build(mesh.polygons, WINDOW)
    rows = []
    for t in times if isinstance(times, (list, tuple)) else [times]:
        aa, ab = case.field(f"alpha.{a['name']}", t), case.field(f"alpha.{b['name']}", t)
        lacey = mixing_indices(bed_samples(aa, ab, mesh.areas, mesh.depth, a["diameter"],
                                           b["diameter"], windows)).lacey
        centre = bed_centroid(aa, ab, mesh.centres, mesh.areas)
        rows.append({"lacey": lacey,
                     "radial_index": radial_index(aa, ab, mesh.centres, mesh.areas,
                                                  centre).radial_index,
                     "radial_segregation": radial_segregation(aa, ab, mesh.centres,
                                                              mesh.areas, 0.3)})
    return {k: float(np.mean([r[k] for r in rows])) for k in rows[0]}


def reference_times(case: DrumCase) -> list[float]:
    """The written times after 0 of a reference's last revolution that hold its solids fractions.

    The initial bed is left out: a run shorter than a revolution is
    averaged over what it computed.
    """
    from postprocess.core import fraction_window

    times = fraction_window(case)
    return [t for t in times if t > 0] or times[-1:]


def over(times: list[float]) -> str:
    """How a reference's measures were taken: a snapshot, or a mean over its times."""
    if len(times) == 1:
        return f"snapshot t = {times[0]:g} s"
    return f"mean over t = {times[0]:g}-{times[-1]:g} s ({len(times)} times)"


#: the full runs under the bidisperse default: scene -> its variant of
#: scripts/segregation_study.py, whose case is packed with ``drum-case pack
#: CASE -o docs/results/segregation/<case folder>.tar.xz``
DEFAULT_RUNS = {"size": "default closures, 5456 cells",
                "fill10": "fill 10 %, default closures",
                "fill15": "fill 15 %, default closures",
                "fill20": "fill 20 %, default closures"}
#: the references ``--reference`` chooses from
REFERENCES = ("default", "study")


def default_archive(scene: str) -> Path:
    """The archive of ``scene``'s full run under the bidisperse default (it may be absent)."""
    return case_folder(RESULTS / "segregation", DEFAULT_RUNS[scene]).with_suffix(".tar.xz")


def default_case(workdir: Path, scene: str) -> Path:
    """Where :func:`full_reference` restores ``scene``'s run under the default.

    A copy of another archive (an earlier default's run, or this one's
    before it was extended) is restored again (:func:`cases.restart.restored_copy`).
    """
    return workdir / f"default_{scene}"


def full_reference(scene: str, workdir: Path, which: str = "study"
                   ) -> tuple[DrumCase | None, dict[str, float], str]:
    """The full run of a scene: its restored case (or None), its measures, what they are.

    ``which`` is ``"default"`` (the run under the bidisperse default, where
    archived; else the study's) or ``"study"`` (the study's run,
    ``docs/results/<scene>/``, under the closures of its day).
    """
    if which == "default" and default_archive(scene).exists():
        case = DrumCase(restored_copy(default_archive(scene), default_case(workdir, scene)))
        times = reference_times(case)
        return case, measures(case, times), (f"full run under the default"
                                             f" ({case_folder(Path(), DEFAULT_RUNS[scene]).name}),"
                                             f" {over(times)}")
    folder = RESULTS / scene
    archive = folder / "restart.tar.xz"
    if archive.exists():
        case = DrumCase(restored_copy(archive, workdir / f"full_{scene}"))
        times = reference_times(case)
        return case, measures(case, times), f"full run {over(times)}"
    summary = json.loads((folder / "summary.json").read_text())
    start = summary["window_revolutions"][0] * 60.0 / 2.0
    means = window_means(folder / "indices.csv", start, interval=0)
    return None, {"lacey": means["lacey"], "radial_index": math.nan,
                  "radial_segregation": means["radial_segregation"]}, (
        f"full run indices, mean over revolutions {summary['window_revolutions'][0]:.2f}"
        f"-{summary['window_revolutions'][1]:.2f} (no fields archived)")


def children_cpu() -> float:
    """CPU seconds (user and system) of this process's finished children so far.

    A single-threaded child's CPU time is what its wall time would be on an
    idle core: on a machine whose cores other jobs share, the wall time
    also holds the time it waited for one.
    """
    import resource

    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run_one(name: str, scene_name: str, overrides: dict, workdir: Path,
            full: DrumCase | None, ref: dict[str, float], ref_text: str, log) -> dict:
    """Generate, run and measure one reduced case; its table row."""
    scene = load_scene(scene_name, model="reduced", **overrides)
    case_dir = workdir / name
    if case_dir.exists():
        shutil.rmtree(case_dir)
    generate(scene, case_dir)
    # as a user runs it: `drum-case run CASE`, a Python of its own (start-up,
    # imports and the compiled kernel's loading included)
    tic, cpu = time.monotonic(), children_cpu()
    log.flush()
    subprocess.run([sys.executable, "-m", "cases.cli", "run", str(case_dir)], cwd=ROOT,
                   stdout=log, stderr=subprocess.STDOUT, check=True)
    process_wall, process_cpu = time.monotonic() - tic, children_cpu() - cpu
    status = json.loads((case_dir / "postProcessing" / "run_status.json").read_text())
    case = DrumCase(case_dir)
    t = case.times()[-1]
    own = measures(case, t)
    l1 = math.nan
    if full is not None:
        l1 = next(d.l1 for d in compare(case, full, t, reference_times(full)) if d.field == "x")
    from reduced.case import build

    model = build(scene)
    row = {"scene": scene_name, "level": "reduced", "kinematics": scene.reduced_kinematics,
           "angle_deg": model.kinematics.angle_deg,
           # solver cells across delta0 (the raster nests in the output mesh:
           # reduced_cells_across_layer is met to within a factor k/(k-1))
           "cells_across_layer": model.settings.layer_depth / model.solver.h,
           "bed_cells": len(model.problem.cap),
           "process_wall_s": process_wall, "process_cpu_s": process_cpu,
           "wall_s": status["wall_seconds"],
           "solver_wall_s": status["solver_wall_seconds"],
           "revolutions": status["revolutions"], "stopped_because": status["stopped_because"],
           "fines_drift": status["fines_drift"], "reference": ref_text, "l1_c": l1}
    for key in ("radial_index", "lacey", "radial_segregation"):
        row[key], row[f"{key}_reference"] = own[key], ref[key]
        row[f"{key}_error"] = own[key] - ref[key]
    print(f"{name}: {process_wall:.1f} wall s as a process ({process_cpu:.1f} s of CPU),"
          f" {row['wall_s']:.1f} in its run"
          f" ({row['solver_wall_s']:.1f} solver),"
          f" {row['revolutions']:.2f} rev, L1(c) {l1:.3f}, radial index {own['radial_index']:+.3f}"
          f" (ref {ref['radial_index']:+.3f}), Lacey {own['lacey']:.3f} (ref {ref['lacey']:.3f})",
          flush=True)
    return row


#: DEM references: scene -> its DEM case folder (cases/dem.py, docs/dem.md)
DEM_REFERENCES = {scene: ROOT / "cases" / dem for scene, dem in dem_references().items()}


def dem_rows(workdir: Path, log) -> list[dict]:
    """The reduced level against the DEM runs of the scaled scenes, over their last revolution."""
    rows = []
    for scene, folder in DEM_REFERENCES.items():
        if not (folder / "scene.json").exists():
            print(f"{scene}: no DEM case at {folder}; skipped")
            continue
        dem = DrumCase(folder)
        times = reference_times(dem)
        t = times[-1]
        ref = measures(dem, times)
        status = json.loads((folder / "postProcessing" / "run_status.json").read_text())
        text = f"DEM {over(times)} (to {t / dem.period:.2f} rev)"
        rows.append({"scene": scene, "level": "DEM", "kinematics": "LAMMPS",
                     "wall_s": status.get("wall_seconds_total"), "revolutions": t / dem.period,
                     "reference": text, "l1_c": 0.0,
                     **{k: ref[k] for k in ("radial_index", "lacey", "radial_segregation")}})
        rows.append(run_one(f"{scene}_analytic", scene, {}, workdir, dem, ref, text, log))
        rows.append(run_one(f"{scene}_from_dem", scene,
                            {"reduced_kinematics": "case", "reduced_kinematics_case": str(folder)},
                            workdir, dem, ref, text, log))
    return rows


def kinematics_rows(workdir: Path) -> list[dict]:
    """The analytic kinematics against each archived full run's (the bench's restored cases).

    Per scene and source: the surface angle, the fastest bulk speed, the
    share of the bed sheared faster than 0.5 1/s and its mean shear rate
    there, the shear rate integrated over the bed; for the full run also its
    summary's passive rotation (the passive bed's speed over the drum's).
    """
    from reduced.case import build

    rows = []
    for scene in SCENES:
        sources = {"analytic": {}}
        if (workdir / f"full_{scene}" / "scene.json").exists():
            sources["case"] = {"reduced_kinematics": "case",
                               "reduced_kinematics_case": str(workdir / f"full_{scene}")}
        for kind, overrides in sources.items():
            model = build(load_scene(scene, model="reduced", **overrides))
            kin = model.kinematics
            shear = kin.shear_rate[kin.active]
            u = kin.cell_velocity()[kin.active]
            sheared = shear > 0.5
            summary = json.loads((RESULTS / scene / "summary.json").read_text())
            rows.append({"scene": scene, "kinematics": kind, "angle_deg": kin.angle_deg,
                         "max_speed_mps": float(np.hypot(u[:, 0], u[:, 1]).max()),
                         "sheared_share": float(sheared.mean()),
                         "mean_shear_rate_sheared": float(shear[sheared].mean()),
                         "shear_rate_area_m2_s": float(shear.sum() * model.solver.cell_area),
                         "phi_mean": float(kin.phi[kin.active].mean()),
                         "full_run_passive_rotation": (float(np.mean(list(
                             summary["passive_rotation_mean"].values()))) if kind == "case"
                             else math.nan)})
    return rows


def full_row(scene: str, full: DrumCase | None, ref: dict[str, float], ref_text: str) -> dict:
    """The full run's own row: its cost (its summary, or its run status), its measures.

    A run under the default (restored from :func:`default_archive`) has no
    study summary: its angle is the mean of ``postProcessing/bed.csv`` over
    its last revolution, its cost that of its run status.
    """
    if full is not None and full.path == default_case(full.path.parent, scene):
        from postprocess.tables import read_table

        status = json.loads((full.path / "postProcessing" / "run_status.json").read_text())
        bed = read_table(full.path / "postProcessing" / "bed.csv")
        revs = float(status["revolutions"])
        angle = float(np.mean([float(r["angle_deg"]) for r in bed
                               if float(r["revolutions"]) >= revs - 1 - 1e-9]))
        cost = {"angle_deg": angle, "wall_s": status["wall_seconds_total"],
                "revolutions": revs, "stopped_because": status["status"]}
    else:
        summary = json.loads((RESULTS / scene / "summary.json").read_text())
        cost = {"angle_deg": summary["angle_deg_mean"], "wall_s": summary["wall_seconds"],
                "revolutions": summary["revolutions"],
                "stopped_because": summary.get("stopped_because", summary.get("run_status"))}
    return {"scene": scene, "level": "multifluid", "kinematics": "KTGF", **cost,
            "reference": ref_text, "l1_c": 0.0 if full is not None else math.nan,
            **{k: ref[k] for k in ("radial_index", "lacey", "radial_segregation")}}


def sweep_time(workdir: Path) -> dict:
    """Run the reduced segregation sweep from scratch in ``workdir``; its wall time."""
    import tomllib

    spec = tomllib.loads((ROOT / "cases" / "sweeps" / "segregation_reduced.toml").read_text())
    out = workdir / "sweep"
    if out.exists():
        shutil.rmtree(out)
    lines = [f'base = "{spec["base"]}"', f'mode = "{spec["mode"]}"',
             f'max_parallel = {spec["max_parallel"]}', f'output = "{out}"', "[axes]"]
    lines += [f"{k} = {json.dumps(v)}" for k, v in spec["axes"].items()]
    lines += ["[set]"] + [f"{k} = {json.dumps(v)}" for k, v in spec["set"].items()]
    path = workdir / "segregation_reduced.toml"
    path.write_text("\n".join(lines) + "\n")
    # as `drum-case sweep` runs it: a Python of its own, from start-up to results.csv
    load0 = os.getloadavg()[0]
    tic, cpu = time.monotonic(), children_cpu()
    subprocess.run([sys.executable, "-m", "cases.cli", "sweep", str(path)], cwd=ROOT,
                   check=True)
    wall, cpu = time.monotonic() - tic, children_cpu() - cpu
    table = out / "results.csv"
    shutil.copy(table, RESULTS / "reduced_sweep.csv")
    rows = list(csv.DictReader(open(table)))
    finished = sum(r["status"] == "finished" for r in rows)
    runs = [float(r["wall_s"]) for r in rows if r["wall_s"]]
    return {"command": f"drum-case sweep {path.name} (cases/sweeps/segregation_reduced.toml,"
                       " its output in the work folder)",
            "measured_on": time.strftime("%Y-%m-%d"), "cases": len(rows), "finished": finished,
            "wall_s": wall, "cpu_s": cpu, "runs_wall_s": sum(runs),
            "rest_wall_s": wall - sum(runs),
            "load_average_start": load0, "load_average_end": os.getloadavg()[0],
            "cores": os.cpu_count(), "case_wall_s": runs}


def plot(rows: list[dict], path: Path) -> Path:
    """Wall time to the steady state against the c-map and Lacey errors, the full runs' costs."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    markers = {"analytic": "o", "case": "s"}
    reduced = [r for r in rows if r["level"] == "reduced"]
    colours = dict(zip(sorted({r["scene"] for r in reduced}), plt.cm.tab10.colors))
    for ax, key, label in ((axes[0], "l1_c", "L1 of c against the full run's snapshot"),
                           (axes[1], "lacey_error", "|Lacey - the full run's|")):
        for r in reduced:
            y = abs(float(r[key]))
            if not math.isfinite(y):
                continue
            # a user's wait: the drum-case run process, where measured
            x = float(r.get("process_wall_s") or r["wall_s"])
            ax.scatter(x, y, marker=markers[r["kinematics"]], color=colours[r["scene"]], s=30)
            ax.annotate(f"{float(r['cells_across_layer']):.0f}", (x, y),
                        fontsize=6, xytext=(3, 3), textcoords="offset points")
        for r in rows:
            if r["level"] == "multifluid":
                ax.axvline(float(r["wall_s"]), color=colours.get(r["scene"], "0.5"), lw=0.8,
                           ls="--")
        ax.set_xscale("log")
        ax.set_xlabel("wall time to the steady state [s]\n(reduced: its drum-case run process;"
                      " dashed: the full runs)", fontsize=8)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    handles = [plt.Line2D([], [], color=c, marker="o", ls="", label=s) for s, c in colours.items()]
    handles += [plt.Line2D([], [], color="k", marker=m, ls="", label=f"reduced, {k} kinematics")
                for k, m in markers.items()]
    axes[0].legend(handles=handles, fontsize=7, loc="center right")
    fig.suptitle("reduced level against the multi-fluid runs (numbers: solver cells across the"
                 " layer)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def maps(workdir: Path, path: Path, scene: str = "fill15") -> Path:
    """The full run's snapshot and the two reduced cases of a scene, in the study's layout."""
    from postprocess.core import study_montage

    # the run under the default where it was the reference, else the study's
    full = default_case(workdir, scene)
    if not (full / "scene.json").exists():
        full = workdir / f"full_{scene}"
    cases = [DrumCase(full), DrumCase(workdir / f"{scene}_analytic"),
             DrumCase(workdir / f"{scene}_from_run")]
    return study_montage(cases, path, labels=[f"{scene}: multi-fluid (KTGF), its last time",
                                              f"{scene}: reduced, analytic kinematics",
                                              f"{scene}: reduced, the full run's kinematics"])


def markdown(rows: list[dict], sweep: dict | None) -> str:
    """The table of docs/reduced.md."""
    def f(x, fmt):
        return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else fmt.format(x)

    out = ["| scene | level | kinematics | angle [deg] | cells across layer | wall s to steady:"
           " process (run, solver) | CPU s | rev | L1(c) | radial index (full) | Lacey (full) |",
           "|" + "---|" * 11]
    for r in rows:
        wall = f(r["wall_s"], "{:.1f}") if not r.get("solver_wall_s") else (
            f"{f(r.get('process_wall_s'), '{:.1f}')} ({float(r['wall_s']):.1f},"
            f" {float(r['solver_wall_s']):.1f})")
        cpu = f(float(r["process_cpu_s"]) if r.get("process_cpu_s") not in (None, "") else None,
                "{:.1f}")
        out.append(f"| {r['scene']} | {r['level']} | {r['kinematics']} |"
                   f" {f(r.get('angle_deg'), '{:.1f}')} | {f(r.get('cells_across_layer'), '{:.1f}')} |"
                   f" {wall} | {cpu} |"
                   f" {f(r['revolutions'], '{:.2f}')} |"
                   f" {'reference' if r['level'] in ('multifluid', 'DEM') and r['l1_c'] == 0 else f(r['l1_c'], '{:.3f}')} |"
                   f" {f(r['radial_index'], '{:+.3f}')} ({f(r.get('radial_index_reference'), '{:+.3f}')}) |"
                   f" {f(r['lacey'], '{:.3f}')} ({f(r.get('lacey_reference'), '{:.3f}')}) |")
    if sweep:
        out.append("")
        out.append(f"Segregation sweep at this level: {sweep['finished']} of {sweep['cases']} cases"
                   f" finished in {sweep['wall_s']:.0f} wall s ({sweep['cpu_s']:.0f} s of CPU),"
                   f" {sweep['runs_wall_s']:.0f} of it"
                   f" in the cases' runs ({min(sweep['case_wall_s']):.1f}-"
                   f"{max(sweep['case_wall_s']):.1f} s each), {sweep['rest_wall_s']:.0f} in"
                   " start-up, post-processing and the comparison; load average"
                   f" {sweep['load_average_start']:.1f} at its start,"
                   f" {sweep['load_average_end']:.1f} at its end.")
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workdir", type=Path, default=ROOT / "run" / "reduced_bench")
    parser.add_argument("--skip-sweep", action="store_true")
    parser.add_argument("--kinematics", action="store_true",
                        help="only compare the analytic kinematics with the full runs'"
                             " (docs/results/reduced_kinematics.csv)")
    parser.add_argument("--dem", action="store_true",
                        help="only the scaled scenes against their DEM runs"
                             " (docs/results/reduced_bench_dem.csv)")
    parser.add_argument("--maps-only", action="store_true",
                        help="only draw the fill15 maps and the plot, from the cases in"
                             " --workdir and the table")
    parser.add_argument("--reference", choices=REFERENCES, default="default",
                        help="the full runs the reduced level is measured against: those under"
                             " the bidisperse default where archived (docs/results/segregation/"
                             "*.tar.xz), else the study's (default: %(default)s); study: the"
                             " study's runs (docs/results/<scene>/), under the closures of"
                             " their day")
    parser.add_argument("-o", "--output", type=Path, default=RESULTS / "reduced_bench.csv")
    args = parser.parse_args(argv)
    args.workdir.mkdir(parents=True, exist_ok=True)
    os.environ.setdefault("MPLBACKEND", "Agg")
    if args.maps_only:
        print(maps(args.workdir, args.output.with_name("reduced_fill15_maps.png")))
        with open(args.output, newline="") as fh:
            print(plot(list(csv.DictReader(fh)), args.output.with_suffix(".png")))
        return 0
    log = open(args.workdir / "log.bench", "w")
    if args.kinematics:
        for scene in SCENES:
            full_reference(scene, args.workdir)     # restores the study's archived runs
        rows = kinematics_rows(args.workdir)
        out = args.output.with_name("reduced_kinematics.csv")
        write_table(out, rows)
        for r in rows:
            print(", ".join(f"{k} {v:.3g}" if isinstance(v, float) else f"{k} {v}"
                            for k, v in r.items()))
        print(f"-> {out}")
        return 0
    if args.dem:
        print(f"load average at the start: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
        rows = dem_rows(args.workdir, log)
        out = args.output.with_name("reduced_bench_dem.csv")
        write_table(out, rows, columns=list(COLUMNS))
        print(markdown(rows, None).replace("(full)", "(DEM)"))
        print(f"load average at the end: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
        print(f"-> {out}")
        return 0
    rows = []
    print(f"load average at the start: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    for scene in SCENES:
        full, ref, ref_text = full_reference(scene, args.workdir, args.reference)
        rows.append(full_row(scene, full, ref, ref_text))
        rows.append(run_one(f"{scene}_analytic", scene, {}, args.workdir, full, ref, ref_text, log))
        if full is not None:
            rows.append(run_one(f"{scene}_from_run", scene,
                                {"reduced_kinematics": "case",
                                 "reduced_kinematics_case": str(full.path)},
                                args.workdir, full, ref, ref_text, log))
        if scene == "fill15":
            for n in (3, 9, 12):
                rows.append(run_one(f"{scene}_analytic_n{n}", scene,
                                    {"reduced_cells_across_layer": n}, args.workdir, full, ref,
                                    ref_text, log))
    write_table(args.output, rows, columns=list(COLUMNS))
    plot(rows, args.output.with_suffix(".png"))
    maps(args.workdir, args.output.with_name("reduced_fill15_maps.png"))
    sweep = None if args.skip_sweep else sweep_time(args.workdir)
    if sweep:
        (args.output.with_name("reduced_bench_sweep.json")).write_text(
            json.dumps(sweep, indent=2) + "\n")
    print(markdown(rows, sweep))
    print(f"load average at the end: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    print(f"-> {args.output}, {args.output.with_suffix('.png')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
