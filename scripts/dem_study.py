"""DEM reference runs of the scaled scenes: run or resume, coarse-grain, measure, tabulate.

For each DEM scene (default: the scene table's, ``solver = "lammps"``), one
at a time: generate ``cases/<scene>`` if missing, build its mesh
(``Allrun -mesh``), run or resume LAMMPS (``drum-case run``: a run killed
resumes from its newest restart file), coarse-grain the dumps
(:mod:`postprocess.coarse_grain`), then ``drum-post report``, ``indices``
and ``core``. The table (``docs/results/dem_study.csv``, printed as
markdown) gives per scene: grains, step and its ratio to the contact time,
the measured cost per revolution (LAMMPS's own loop times of the turning
stages, over their steps, times the steps of a revolution) and the share of
a core LAMMPS had meanwhile (its "% CPU use"; the machine is shared), the revolutions
done, the settled bed's packing (time 0: the mean solids fraction of the
cells two large diameters from the wall and the surface) and surface
angle, the largest and mean overlap of the grains in contact at the newest
dump (over the smaller diameter), and over the last revolution the dynamic angle of repose, the
flowing-layer thickness at mid-chord, the passive bed's speed over the
wall's (and, over the whole turning after its first 0.5 s, the mean and
spread of in.drum's no-slip check), the Lacey index and the radial index (``drum-post core``, about the
bed's centroid), and each species' mean distance from the bed's centroid.
Each case's measures, figures and newest restart file are copied to
``docs/results/dem/<scene>/``.

    python scripts/dem_study.py [SCENE ...] [--end-time T] [--no-run] [--table-only]
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from cases.dem import dem_steps, describe, wall_grains  # noqa: E402
from cases.scene import dem_grain_counts, dem_references, dem_slab_depth, load_scene  # noqa: E402
from postprocess.tables import merge_table, read_table  # noqa: E402

SCENES = tuple(dem_references().values())
TABLE = ROOT / "docs" / "results" / "dem_study.csv"
ARCHIVE = ROOT / "docs" / "results" / "dem"
#: a DEM case's coarse-grained fields of every written time, in its archive folder
FIELDS = "fields.tar.xz"
_LOOP = re.compile(r"^Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps")
_CPU = re.compile(r"^([0-9.]+)% CPU use")


def turning_cost(case: Path) -> tuple[float, int, float]:
    """(LAMMPS loop wall seconds, steps, CPU share) of the turning stages in log.lmp.

    A loop belongs to the turning stage when the last ``drum:`` line before
    it says ``turning`` (a resumed run's log starts over, appended). The
    CPU share is LAMMPS's "% CPU use" of each loop, weighted by its wall
    time: below 1 when the machine's other work took part of the core.
    """
    seconds, steps, cpu, stage, last = 0.0, 0, 0.0, "", 0.0
    log = case / "log.lmp"
    for line in log.read_text().splitlines() if log.exists() else ():
        if line.startswith("drum: turning"):
            stage = "turning"
        elif line.startswith("drum: settling"):
            stage = "settling"
        m = _LOOP.match(line)
        if m and stage == "turning":
            last = float(m.group(1))
            seconds += last
            steps += int(m.group(2))
        m = _CPU.match(line)
        if m and stage == "turning" and last:
            cpu += last * float(m.group(1)) / 100.0
            last = 0.0
    return seconds, steps, (cpu / seconds if seconds else math.nan)


def wall_speed_ratio(case: Path, after: float) -> tuple[float, float]:
    """Mean and standard deviation of in.drum's no-slip check over the turning
    (thermo rows after ``after`` s of turning): the near-wall grains' speed in
    the bottom of the drum over the wall's."""
    from cases.dem import thermo_row

    log = case / "log.lmp"
    values = []
    for line in log.read_text().splitlines() if log.exists() else ():
        row = thermo_row(line)
        if row is not None and row["v_t_rot"] > after:
            values.append(row["v_wall_ratio"])
    return (float(np.mean(values)), float(np.std(values))) if values else (math.nan, math.nan)


def _py(*args: str) -> list[str]:
    return [sys.executable, *args]


def run_scene(name: str, run: bool = True, end_time: float | None = None) -> Path:
    """Generate, mesh, run (or resume), coarse-grain and measure one scene."""
    case = ROOT / "cases" / name
    if not (case / "scene.json").exists():
        subprocess.run(_py("-m", "cases.cli", "generate", name), cwd=ROOT, check=True)
    if not (case / "constant" / "polyMesh" / "owner").exists():
        subprocess.run(["bash", "-c", "source scripts/env.sh && cases/" + name + "/Allrun -mesh"],
                       cwd=ROOT, check=True)
    if run:
        extra = [] if end_time is None else ["--end-time", repr(end_time)]
        rc = subprocess.run(_py("-m", "cases.cli", "run", str(case), *extra),
                            cwd=ROOT).returncode
        if rc:
            print(f"{name}: the run stopped (code {rc}); rerun this script to resume",
                  file=sys.stderr)
    subprocess.run(_py("-m", "postprocess.coarse_grain", str(case)), cwd=ROOT, check=True)
    for command in (["report", str(case), "--map-every", "1"], ["indices", str(case)],
                    ["core", str(case)]):
        subprocess.run(_py("-m", "postprocess.cli", *command), cwd=ROOT, check=True,
                       stdout=subprocess.DEVNULL)
    return case


def archive(case: Path) -> Path:
    """Copy a case's measures, figures and newest restart to docs/results/dem/<case>/.

    The restart, put back in ``restart/`` of a freshly generated case, lets
    ``drum-case run`` resume the run in another checkout (the dumps, tens of
    MB, stay in the case). The coarse-grained fields of every written time
    go to ``fields.tar.xz`` (:data:`FIELDS`), from which
    ``scripts/dem_compare.py`` measures the case in a checkout without it.
    """
    import shutil

    from cases.dem import restart_files
    from cases.restart import pack

    out = ARCHIVE / case.name
    out.mkdir(parents=True, exist_ok=True)
    pp = case / "postProcessing"
    for name in ("bed.csv", "bed.png", "indices.csv", "indices.png", "indices_summary.json",
                 "core.csv", "core_revolutions.csv", "core_summary.json", "run_status.json",
                 "coarse_grain.json"):
        if (pp / name).exists():
            shutil.copy(pp / name, out / name)
    maps = sorted((pp / "maps").glob("alpha_*.png"))
    if maps:
        shutil.copy(maps[-1], out / "map_last.png")
    cores = sorted((pp / "maps").glob("core_*.png"))
    if cores:
        shutil.copy(cores[-1], out / "core_last.png")
    restarts = restart_files(case)
    for old in out.glob("drum.*.restart"):
        old.unlink()
    if restarts:
        shutil.copy(restarts[-1][1], out / restarts[-1][1].name)
    pack(case, out / FIELDS, thinned_from=0.0, keep=("alpha.*", "U.*"))
    return out


def _rows(path: Path) -> list[dict[str, float]]:
    if not path.exists():
        return []
    with open(path, newline="") as fh:
        return [{k: float(v) if v not in ("", None) else math.nan for k, v in r.items()}
                for r in csv.DictReader(fh)]


def _last_revolution(rows: list[dict[str, float]], key: str, period: float) -> float:
    """Mean of a column over the last revolution's times (after t_end - period)."""
    if not rows:
        return math.nan
    t_end = max(r["time"] for r in rows)
    values = [r[key] for r in rows if r["time"] > t_end - period + 1e-9 and key in r
              and math.isfinite(r[key])]
    return float(np.mean(values)) if values else math.nan


def settled_packing(case: Path, inset: float) -> float:
    """Mean solids fraction of the settled bed (time 0) in its cells farther than
    ``inset`` from the wall and from the surface (the highest bed cell)."""
    from postprocess.io import DrumCase

    c = DrumCase(case)
    solids = sum(c.field(f"alpha.{p}", 0.0) for p in c.solid_phases)
    x, y = c.mesh.centres.T
    radius = c.scene["drum_diameter"] / 2
    top = y[solids > 0.3].max()
    inner = (np.hypot(x, y) < radius - inset) & (y < top - inset) & (solids > 0.3)
    return float(np.sum(solids[inner] * c.mesh.areas[inner]) / np.sum(c.mesh.areas[inner]))


def overlaps(case: Path, depth: float) -> tuple[float, float]:
    """(largest, mean) overlap of the grains in contact at the newest dump, over the
    smaller diameter of each pair (periodic along z; wall grains are not dumped)."""
    from scipy.spatial import cKDTree

    from cases.dem import dump_files
    from postprocess.coarse_grain import read_dump

    dumps = dump_files(case)
    if not dumps:
        return math.nan, math.nan
    g = read_dump(dumps[-1][1])
    p = g.positions.copy()
    p[:, :2] -= p[:, :2].min(axis=0)
    p[:, 2] %= depth
    tree = cKDTree(p, boxsize=[p[:, 0].max() + 1.0, p[:, 1].max() + 1.0, depth])
    pairs = tree.query_pairs(2 * g.radii.max(), output_type="ndarray")
    d = p[pairs[:, 0]] - p[pairs[:, 1]]
    d[:, 2] -= depth * np.round(d[:, 2] / depth)
    gap = np.linalg.norm(d, axis=1) - g.radii[pairs[:, 0]] - g.radii[pairs[:, 1]]
    smaller = 2 * np.minimum(g.radii[pairs[:, 0]], g.radii[pairs[:, 1]])
    touching = gap < 0
    if not touching.any():
        return 0.0, 0.0
    rel = -gap[touching] / smaller[touching]
    return float(rel.max()), float(rel.mean())


def row_of(name: str) -> dict[str, str]:
    """The table row of one scene's case."""
    scene = load_scene(name)
    case = ROOT / "cases" / name
    steps = dem_steps(scene)
    counts = dem_grain_counts(scene)
    status = json.loads((case / "postProcessing" / "run_status.json").read_text()) \
        if (case / "postProcessing" / "run_status.json").exists() else {}
    seconds, n, cpu = turning_cost(case)
    steps_per_rev = scene.period / steps.dt
    cost = seconds / n * steps_per_rev if n else math.nan
    pp = case / "postProcessing"
    bed, ix, core = _rows(pp / "bed.csv"), _rows(pp / "indices.csv"), _rows(pp / "core.csv")
    period = scene.period
    revs = max((r["time"] for r in bed), default=0.0) / period
    return {
        "scene": name,
        "grains": " + ".join(f"{c} {p.name}" for c, p in zip(counts, scene.phases)),
        "wall_grains": str(len(wall_grains(scene))),
        "slab_mm": f"{dem_slab_depth(scene) * 1e3:.3g}",
        "dt_s": f"{steps.dt:.3e}", "dt_over_contact": f"{steps.ratio:.3f}",
        "steps_per_rev": f"{steps_per_rev:.0f}",
        "cost_s_per_rev": f"{cost:.0f}",
        "cpu_share": f"{cpu:.2f}",
        "wall_s_total": f"{status.get('wall_seconds_total', math.nan):.0f}",
        "revolutions": f"{revs:.2f}",
        "settled_packing": f"{settled_packing(case, 2 * max(p.diameter for p in scene.phases)):.3f}"
        if (case / "0").is_dir() else "",
        "settled_angle_deg": f"{bed[0]['angle_deg']:.1f}" if bed else "",
        "overlap_max_mean_pct": "{:.2f}/{:.3f}".format(
            *(100 * x for x in overlaps(case, dem_slab_depth(scene)))),
        "angle_deg": f"{_last_revolution(bed, 'angle_deg', period):.1f}",
        "layer_mm": f"{_last_revolution(bed, 'active_layer_mm', period):.1f}",
        "passive_rotation": "/".join(f"{_last_revolution(bed, f'passive_rotation_{p.name}', period):.3f}"
                                     for p in scene.phases),
        "near_wall_speed_ratio": "{:.3f} +- {:.3f}".format(*wall_speed_ratio(case, 0.5)),
        "lacey": f"{_last_revolution(ix, 'lacey', period):.3f}",
        "radial_index_centroid": f"{_last_revolution(core, 'radial_index_centroid', period):+.4f}",
        "r_fines_mm": f"{_last_revolution(core, 'r_small_centroid', period) * 1e3:.2f}"
        if core and "r_small_centroid" in core[0] else "",
        "r_large_mm": f"{_last_revolution(core, 'r_large_centroid', period) * 1e3:.2f}"
        if core and "r_large_centroid" in core[0] else "",
    }


def markdown(rows: list[dict[str, str]]) -> str:
    keys = list(rows[0])
    lines = ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
    lines += ["| " + " | ".join(r[k] for k in keys) + " |" for r in rows]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenes", nargs="*", default=list(SCENES))
    parser.add_argument("--no-run", action="store_true",
                        help="coarse-grain and measure what the cases hold, run nothing")
    parser.add_argument("--table-only", action="store_true", help="only rebuild the table")
    parser.add_argument("--end-time", type=float,
                        help="run (or extend) the scenes to this time of turning [s] instead"
                             " of their end_time")
    args = parser.parse_args(argv)
    for name in args.scenes:
        print(f"{name}: {describe(load_scene(name))}", flush=True)
        if not args.table_only:
            archive(run_scene(name, run=not args.no_run, end_time=args.end_time))  # one at a time
    measured = [row_of(n) for n in args.scenes if (ROOT / "cases" / n / "scene.json").exists()]
    if not measured and not TABLE.exists():
        print("no DEM case on disk and no table: nothing to tabulate", file=sys.stderr)
        return 1
    # a call for one scene, or a checkout without the other's case, keeps its row
    rows = read_table(merge_table(TABLE, measured, "scene"))
    print(markdown(rows))
    print(f"-> {TABLE.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
