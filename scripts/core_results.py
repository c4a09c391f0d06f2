#!/usr/bin/env python3
"""The fines' core and the passive bed's flux balance of the archived runs: tables and figures.

1. Every scene under ``docs/results/<scene>/`` with a restart archive
   (``restart.tar.xz``) is restored into ``--work`` (once; a restored case is
   reused) and measured with ``drum-post core`` and ``drum-post flux``
   (:mod:`postprocess.core`, :mod:`postprocess.flux`) on its newest written
   time; its c map and flux figure are copied to ``--output``, and the
   three fill scenes drawn in the study's layout (``fill_study.png``).
2. The size scene's window means of the speed study
   (``docs/results/speed_error_compared/<variant>/fields.npz``: the solids
   fractions averaged over t = 4-10 s, on the variant's mesh) get the fines'
   share and the radial index about the bed's centroid: one row per variant
   (no velocities were kept: no circulation centre, no flux balance).

The archived runs' ``indices.csv`` (every written time of the whole run)
also gives the revolution means of its ``radial_segregation`` column.

Writes ``--output``/``archived.csv``, ``archived_history.csv``,
``size_window.csv`` and the figures
(``<scene>_core.png``, ``<scene>_flux.png``, ``fill_study.png``,
``size_window.png``); prints the tables as Markdown.

3. With ``--extend SECONDS``, fill15 is run on from its archived state
   (``<work>/extended/fill15``), written every 0.25 s: the flux balance and
   the radial index of each written second and of the mean over all the
   times written (``fill15_extended.csv``), to see how much one snapshot
   (all the archive holds) differs from a mean.

Usage::

    python scripts/core_results.py [--work /tmp/core_results] [-o docs/results/core] [--extend 3]
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

import numpy as np

from postprocess.bed import BedSampler
from postprocess.core import (Centre, bed_centroid, core_map, core_report, fines_share,
                              radial_index, study_montage)
from postprocess.flux import flux_report
from postprocess.io import DrumCase
from postprocess.tables import markdown_table, write_table

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "docs" / "results"
#: the study's fill scenes, drawn together in the layout of its Figs 6-7
FILLS = ("fill10", "fill15", "fill20")


def restored(scene: str, work: Path) -> DrumCase:
    """The archived run of ``scene``, restored into ``work`` (again when the archive changed)."""
    from cases.restart import restored_copy

    return DrumCase(restored_copy(RESULTS / scene / "restart.tar.xz", work / scene))


def measure_archived(case: DrumCase, out: Path) -> dict:
    """The core and flux measures of a restored case, and its figures copied to ``out``."""
    scene = case.scene["name"]
    core = core_report(case)
    flux = flux_report(case)
    c = core["circulation_centre"]
    centre = Centre("circulation", c["x"], c["y"]) if c else None
    shutil.copy(core_map(case, circulation=centre), out / f"{scene}_core.png")
    shutil.copy(case.path / "postProcessing" / "flux.png", out / f"{scene}_flux.png")
    last = core["last"]
    bed = (case.path / "postProcessing" / "bed.csv").read_text().splitlines()
    header, newest = bed[0].split(","), bed[-1].split(",")
    passive = [float(v) for k, v in zip(header, newest) if k.startswith("passive_rotation_")]
    return {
        "scene": scene, "time_s": last["time"], "revolutions": last["revolutions"],
        "c_bed": last["c_bed"],
        "radial_index_circulation": last.get("radial_index_circulation", float("nan")),
        "c_inner_circulation": last.get("c_inner_circulation", float("nan")),
        "c_outer_circulation": last.get("c_outer_circulation", float("nan")),
        "radial_index_centroid": last["radial_index_centroid"],
        "angle_deg": flux["angle_deg"], "alpha_p": flux["alpha_p"],
        "half_chord_mm": 1e3 * flux["half_chord"],
        "layer_mm": 1e3 * (flux["layer_base"] - flux["h_line"]),
        "up_ratio": flux["up_ratio"], "up_ratio_passive": flux["up_ratio_passive"],
        "down_ratio": flux["down_ratio"], "wall_rotation": flux["wall_rotation"],
        "line_rotation": flux["line_rotation"],
        "bed_passive_rotation": float(np.mean(passive)) if passive else float("nan"),
    }


def extended(scene: str, work: Path, seconds: float, every: float) -> DrumCase:
    """The archived run of ``scene`` run on for ``seconds``, written every ``every`` s.

    Restored into ``work/extended/<scene>`` and run with the solver built
    from this checkout (:func:`cases.run.run_case`) unless that folder
    already holds the run's end: the archive keeps one state, and a mean
    over several needs them written.
    """
    from foamlib import FoamFile

    from cases.run import run_case

    case = restored(scene, work / "extended")
    record = json.loads((case.path / "scene.json").read_text())
    if abs(record.get("write_interval", 0) - every) > 1e-12:     # not yet run on
        start = case.times()[-1]
        with FoamFile(case.path / "system" / "controlDict") as cd:
            cd["writeInterval"] = every
        record["write_interval"] = every
        (case.path / "scene.json").write_text(json.dumps(record, indent=1))
        print(f"{scene}: running on from {start:g} s to {start + seconds:g} s, written every"
              f" {every:g} s", flush=True)
        if run_case(case.path, end_time=start + seconds, progress_every=60.0) != 0:
            raise RuntimeError(f"{case.path}: the run on failed (see its log)")
    return DrumCase(case.path)


def snapshot_and_mean(case: DrumCase, seconds: float) -> list[dict]:
    """The flux balance and the index of each written second of the last ``seconds``, and their mean."""
    from postprocess.core import circulation_centre, mean_state, omega_of, window_times
    from postprocess.flux import flux_balance

    radius = case.scene["drum_diameter"] / 2
    times = window_times(case, seconds / case.period)
    rows = []
    for label, window in [*((f"{t:g} s", [t]) for t in times if abs(t - round(t)) < 1e-9),
                          (f"mean of {len(times)} times, {times[0]:g}-{times[-1]:g} s", times)]:
        state = mean_state(case, window)
        fb = flux_balance(case.mesh, state, omega_of(case), radius)
        a_s, a_l = state.alpha["caco3"], state.alpha["al2o3"]
        centre = circulation_centre(BedSampler(case.mesh.centres, radius), state.solids,
                                    state.velocity(), omega_of(case))
        ri = radial_index(a_s, a_l, case.mesh.centres, case.mesh.volumes,
                          centre or bed_centroid(a_s, a_l, case.mesh.centres, case.mesh.volumes))
        rows.append({"state": label, "angle_deg": fb.angle_deg, "up_ratio": fb.up_ratio,
                     "up_ratio_passive": fb.up_ratio_passive, "down_ratio": fb.down_ratio,
                     "wall_rotation": fb.wall_rotation, "line_rotation": fb.line_rotation,
                     "radial_index": ri.radial_index, "centre": ri.centre.kind})
    return rows


def history(scene: str, period: float) -> dict:
    """Revolution means of the archived ``indices.csv``'s ``radial_segregation`` of a scene.

    The column (:func:`postprocess.segregation.radial_segregation`) is the
    small phase's share in the nearer half of the bed's area about its
    centroid minus the rest's: the same sign as the radial index, measured
    every written time of the whole run.
    """
    from postprocess.tables import read_table

    rows = read_table(RESULTS / scene / "indices.csv")
    t = np.array([float(r["time"]) for r in rows])
    x = np.array([float(r["radial_segregation"] or "nan") for r in rows])
    out: dict = {"scene": scene}
    for n in range(1, int(t.max() / period + 1e-9) + 1):
        inside = (t > (n - 1) * period + 1e-9) & (t <= n * period + 1e-9)
        out[f"revolution_{n}"] = float(np.nanmean(x[inside])) if inside.any() else float("nan")
    return out


def size_windows() -> list[dict]:
    """The fines' share and radial index of each speed-study variant's window mean."""
    archive = RESULTS / "speed_error_compared"
    rows = []
    for record_path in sorted(archive.glob("*/compared.json")):
        record = json.loads(record_path.read_text())
        with np.load(archive / record["mesh"]) as mesh, \
                np.load(record_path.parent / "fields.npz") as fields:
            centres, areas = mesh["centres"].astype(float), mesh["areas"].astype(float)
            a_s = fields["window/alpha.small"].astype(float)
            a_l = fields["window/alpha.large"].astype(float)
        centroid = bed_centroid(a_s, a_l, centres, areas)
        ri = radial_index(a_s, a_l, centres, areas, centroid)
        window = record["measured"]["window"]
        rows.append({"variant": record["variant"], "cells": len(areas),
                     "window_s": f"{window[0]:g}-{window[-1]:g}", "c_bed": ri.c_bed,
                     "radial_index_centroid": ri.radial_index, "c_inner": ri.c_inner,
                     "c_outer": ri.c_outer,
                     "c_max": float(np.nanmax(fines_share(a_s, a_l)))})
    return rows


#: the speed study's variants whose window-mean c is drawn (``size_window.png``)
DRAWN = ("1400 cells", "maxCo 0.1", "22000 cells, maxCo 0.1", "equilibrium Theta",
         "no solid-solid drag")


def size_figure(path: Path) -> Path:
    """The window-mean c of the variants :data:`DRAWN`, side by side on one fixed scale.

    The archive keeps cell centres and areas, not the cells' polygons: c is
    drawn on the Delaunay triangles of the centres (linear shading), the
    triangles with a vertex outside the bed left blank.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle
    from matplotlib.tri import Triangulation

    from postprocess.maps import SHARE_CMAP

    archive = RESULTS / "speed_error_compared"
    records = {json.loads(p.read_text())["variant"]: p for p in archive.glob("*/compared.json")}
    chosen = [v for v in DRAWN if v in records]
    fig, axes = plt.subplots(1, len(chosen), figsize=(3.3 * len(chosen) + 1.0, 3.0),
                             squeeze=False)
    coll = None
    loaded = {}
    for variant in chosen:
        record = json.loads(records[variant].read_text())
        with np.load(archive / record["mesh"]) as mesh, \
                np.load(records[variant].parent / "fields.npz") as fields:
            loaded[variant] = (record, mesh["centres"].astype(float), mesh["areas"].astype(float),
                               fields["window/alpha.small"].astype(float),
                               fields["window/alpha.large"].astype(float))
    # one frame for every panel: the box of all their beds
    beds = np.concatenate([xy[np.isfinite(fines_share(a_s, a_l))]
                           for _, xy, _, a_s, a_l in loaded.values()])
    lo, hi = beds.min(axis=0) - 0.02, beds.max(axis=0) + 0.02
    for ax, variant in zip(axes[0], chosen):
        record, xy, areas, a_s, a_l = loaded[variant]
        c = fines_share(a_s, a_l)
        ri = radial_index(a_s, a_l, xy, areas, bed_centroid(a_s, a_l, xy, areas))
        tri = Triangulation(xy[:, 0], xy[:, 1])
        tri.set_mask(np.isnan(c[tri.triangles]).any(axis=1))
        coll = ax.tripcolor(tri, np.nan_to_num(c, nan=0.5), shading="gouraud",
                            cmap=SHARE_CMAP, vmin=0.0, vmax=1.0)
        ax.tricontour(tri, np.nan_to_num(c, nan=0.5), levels=[ri.c_bed], colors="k",
                      linewidths=0.7, linestyles="--")
        radius = record["scene"]["drum_diameter"] / 2
        ax.add_patch(Circle((0, 0), radius, fill=False, color="k", lw=1.0))
        ax.set_xlim(lo[0], min(hi[0], 1.03 * radius))
        ax.set_ylim(max(lo[1], -1.03 * radius), hi[1])
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(f"{variant} ({len(areas)} cells)\nRI about the centroid"
                     f" {ri.radial_index:+.3f}", fontsize=8)
    fig.colorbar(coll, ax=axes[0].tolist(), shrink=0.85, label="fines' share c")
    fig.suptitle("size scene: c of the solids fractions averaged over t = 4-10 s"
                 " (dashed: the bed mean)", fontsize=9)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def _fmt(rows: list[dict], columns: list[str]) -> list[list[str]]:
    return [[f"{r[c]:.3f}" if isinstance(r[c], float) else str(r[c]) for c in columns]
            for r in rows]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--work", type=Path, default=Path("/tmp/core_results"),
                        help="where the archives are restored (default: %(default)s)")
    parser.add_argument("-o", "--output", type=Path, default=RESULTS / "core")
    parser.add_argument("--extend", type=float, default=0.0, metavar="SECONDS",
                        help="also run fill15 on from its archived state for SECONDS, written"
                             " every 0.25 s, and measure each second and their mean (a solver"
                             " run: about 8 min for 3 s on a loaded 2-core machine); the"
                             " folder of a run already made is measured again, not rerun")
    args = parser.parse_args(argv)
    if args.extend < 0:
        parser.error(f"parameter '--extend' must not be negative, got {args.extend}")
    args.output.mkdir(parents=True, exist_ok=True)
    args.work.mkdir(parents=True, exist_ok=True)
    scenes = sorted(p.parent.name for p in RESULTS.glob("*/restart.tar.xz"))
    cases = {s: restored(s, args.work) for s in scenes}
    archived = [measure_archived(cases[s], args.output) for s in scenes]
    write_table(args.output / "archived.csv", archived)
    histories = [history(s, cases[s].period) for s in scenes]
    write_table(args.output / "archived_history.csv", histories)
    fills = [cases[s] for s in FILLS if s in cases]
    if fills:
        print(study_montage(fills, args.output / "fill_study.png",
                            labels=[f"{round(100 * c.scene['fill'])} % fill" for c in fills]))
    windows = size_windows()
    write_table(args.output / "size_window.csv", windows)
    print(size_figure(args.output / "size_window.png"))
    columns = ["scene", "revolutions", "c_bed", "radial_index_circulation",
               "c_inner_circulation", "c_outer_circulation", "radial_index_centroid"]
    print(markdown_table(columns, _fmt(archived, columns)) + "\n")
    columns = ["scene", "angle_deg", "alpha_p", "half_chord_mm", "layer_mm", "up_ratio",
               "up_ratio_passive", "down_ratio", "wall_rotation", "line_rotation",
               "bed_passive_rotation"]
    print(markdown_table(columns, _fmt(archived, columns)) + "\n")
    columns = list(histories[0]) if histories else []
    print(markdown_table(columns, _fmt(histories, columns)) + "\n")
    columns = ["variant", "cells", "window_s", "c_bed", "radial_index_centroid", "c_inner",
               "c_outer", "c_max"]
    print(markdown_table(columns, _fmt(windows, columns)))
    if args.extend > 0:
        rows = snapshot_and_mean(extended("fill15", args.work, args.extend, 0.25), args.extend)
        write_table(args.output / "fill15_extended.csv", rows)
        print("\n" + markdown_table(list(rows[0]), _fmt(rows, list(rows[0]))))
    return 0


if __name__ == "__main__":
    sys.exit(main())
