#!/usr/bin/env python3
"""The continuum levels against the DEM on the scaled drum: a table and a figure (issue 22, item 3).

Each model case of a scene with a DEM reference (:data:`SCENES`:
``scaled_size``, ``scaled_density``, ``scaled_fill``) is compared with the
DEM case of the same scene, ``cases/<scene>_dem`` (coarse-grained
onto the same 2025-cell mesh, docs/dem.md). The default model cases are the
multi-fluid runs of :data:`MULTIFLUID` (a case not on disk is restored
from ``segregation_study.py``'s archive into ``--workdir``, whose last
revolution is then the window; without either it is reported as
missing) and two reduced runs a scene the script makes (or
extends, or finds done) in ``--workdir`` (default ``run/dem_compare``):
each scene with the analytic kinematics and with the DEM case's own (its
last revolution's mean flow), 8 writes a revolution, to the first of them
at or after the DEM's last written time, without the reduced level's
steady stop. ``--model
"LABEL=PATH"`` adds a case (its scene from its ``scene.json``, or from its
folder's name when it does not exist yet).

Measures, at each case's written times on its own write grid (``write_interval``;
the reduced level's: a period over ``reduced_writes_per_revolution``):

- dynamic angle of repose and flowing-layer thickness at mid-chord:
  :func:`postprocess.report.measure` (:mod:`postprocess.bed`);
- surface speed at mid-chord: the solids' fastest downhill speed in the bed
  on the normal through the middle of the surface
  (:meth:`postprocess.bed.BedSampler.surface_speed`);
- Lacey index on 10 mm windows, as ``drum-post indices`` (:mod:`postprocess.indices`);
- radial index about the bed's centroid, as ``drum-post core``
  (:func:`postprocess.core.radial_index`; > 0: the fines nearer the centre);
- revolutions to the steady state: :func:`postprocess.timeseries.steady_state_time`
  of the Lacey index with ``drum-post indices``'s rule (the trailing mean over a
  revolution stays within 0.01 for a revolution), or "not steady after N";
- L1 of the fines' share c over the bed against the DEM: ``drum-post
  compare``'s ``x`` (:func:`postprocess.compare.compare_fields`) of the time-mean
  fractions; cells where both hold bed, on the cells when the meshes are the
  same, else on a common raster; ``l1_c_mixed`` is the L1 of a bed of uniform c
  (the DEM's bed mean) against the same DEM window, the score of no segregation;
- wall seconds per revolution: ``run_status.json``'s wall seconds over its
  simulated seconds, times the period (for the DEM the settling is in both).

A model row's measures are means over the last revolution the model and
the DEM both cover (the window ``(t_end - T, t_end]``, ``t_end`` the
earlier of their last written times); its ``*_dem`` columns are the DEM's
over the same window. A DEM row holds the DEM's own last revolution.

Writes ``docs/results/dem_compare.csv`` and ``docs/results/dem_compare.png``
(per scene: the time-mean c maps of the DEM's last revolution and of each
model's window, and the radial index against revolutions), and prints the
table as markdown.

Usage::

    python scripts/dem_compare.py
    python scripts/dem_compare.py --model "multi-fluid dense closures=run/scaled_size_dense"
    python scripts/dem_compare.py --no-reduced          # the cases on disk alone, nothing run
"""

from __future__ import annotations

import argparse
import itertools
import math
import os
import shutil
import sys
import time as clock
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from cases.scene import dem_references, grains_scenes, judged_as  # noqa: E402
from postprocess.bed import BedSampler  # noqa: E402
from postprocess.compare import compare_fields, phase_fields  # noqa: E402
from postprocess.core import bed_centroid, fines_and_large, radial_index  # noqa: E402
from postprocess.indices import WINDOW, MixingError, WindowMap, bed_samples, mixing_indices  # noqa: E402
from postprocess.io import CaseError, DrumCase, on_write_grid, run_status, series_gaps  # noqa: E402
from postprocess.mixing import small_and_large  # noqa: E402
from postprocess.report import measure  # noqa: E402
from postprocess.tables import markdown_table, read_table, write_table  # noqa: E402
from postprocess.timeseries import steady_state_time  # noqa: E402

#: the continuum scenes with a DEM reference (the scene table's lammps scenes)
SCENES = tuple(dem_references())
RESULTS = ROOT / "docs" / "results"
#: the table's columns, in order
COLUMNS = ("scene", "level", "label", "case", "status", "revolutions", "window_rev",
           "n_times", "wall_s_per_rev", "steady_rev", "angle_deg", "angle_deg_dem",
           "layer_mm", "layer_mm_dem", "surface_speed_mps", "surface_speed_mps_dem",
           "radial_index", "radial_index_dem", "lacey", "lacey_dem", "l1_c", "l1_c_mixed",
           "note")
#: the per-time measures, averaged over a window
MEASURES = ("angle_deg", "layer_mm", "surface_speed_mps", "radial_index", "lacey")
#: Lacey's steady band, as drum-post indices
STEADY_TOL = 0.01
#: the reduced runs' writes per revolution
REDUCED_WRITES = 8


@dataclass(frozen=True)
class ModelCase:
    """A case compared with the DEM: its label, folder, scene (``scaled_size`` ...) and level.

    ``level`` is what a case not on disk is reported as; a case on disk
    says its own (:func:`level_of`).
    """

    label: str
    path: Path
    scene: str
    level: str = ""
    #: the scene a run made here is generated from, when not ``scene`` (the
    #: scene with its grains' mu(I), compared with ``scene``'s DEM)
    source: str = ""


#: the multi-fluid cases compared by default: (label, path under the
#: repository, scene); the scaled_size default is segregation_study's run of
#: the scene's closures (the partition of the contact pressure's gradient),
#: the former closures' run is run/scaled_size
MULTIFLUID = [
    ("multi-fluid, default closures",
     "run/segregation_study/scaled_drum__default_closures__sieving_above_1_s",
     "scaled_size"),
    # the partition of the weight, gated to enduring contacts (the default for a day)
    ("multi-fluid, gated weight partition",
     "run/segregation_study/scaled_drum__default_closures__gated_weight_partition",
     "scaled_size"),
    ("multi-fluid, default closures without the shear gate",
     "run/segregation_study/scaled_drum__dense_closures__mixture_collisional_pressure",
     "scaled_size"),
    ("multi-fluid, former closures (hindrance lock)", "run/scaled_size", "scaled_size"),
    # the default with the grains' own mu(I), at its scene's smaller step
    # (scaled_size_calibrated)
    ("multi-fluid, default closures, the grains' mu(I)",
     "run/segregation_study/calibrated_drum__default_closures__maxCo_0_5", "scaled_size"),
    # the density scenes' default: the size scenes' closures, which at one
    # diameter are the mixture-theory variant, at their grains' fitted c_d
    # (0.63), and at the scaled size drum's (0.2)
    ("multi-fluid, default closures",
     "run/segregation_study/scaled_density__mixture_theory__c_d_0_63", "scaled_density"),
    ("multi-fluid, default closures, c_d 0.2",
     "run/segregation_study/scaled_density__mixture_theory", "scaled_density"),
    # the density default with its grains' own mu(I) (scaled_density_calibrated)
    ("multi-fluid, default closures, the grains' mu(I)",
     "run/segregation_study/calibrated_density__default_closures", "scaled_density"),
    ("multi-fluid, former closures (hindrance lock)",
     "run/segregation_study/scaled_density__former_closures", "scaled_density"),
    # the fill scenes' materials at size ratio 3: the default, the gated
    # partition of the weight and its packing gate
    ("multi-fluid, default closures",
     "run/segregation_study/scaled_fill__default_closures", "scaled_fill"),
    ("multi-fluid, gated weight partition",
     "run/segregation_study/scaled_fill__default_closures__gated_weight_partition", "scaled_fill"),
    ("multi-fluid, weight partition, packing gate",
     "run/segregation_study/scaled_fill__default_closures__weight_partition__packing_gate",
     "scaled_fill"),
]

def parse_model(text: str) -> ModelCase:
    """``"LABEL=PATH"`` as a :class:`ModelCase`.

    The scene is the case's ``scene.json`` name when it exists, else the
    longest of :data:`SCENES` that the folder's name starts with.

    Raises
    ------
    ValueError
        When the text has no ``=`` or no scene can be told.
    """
    label, sep, path = text.rpartition("=")
    if not sep or not label.strip() or not path.strip():
        raise ValueError(f"--model takes LABEL=PATH, got {text!r}")
    folder = Path(path.strip())
    folder = folder if folder.is_absolute() else ROOT / folder
    if (folder / "scene.json").exists():
        scene = DrumCase(folder).scene["name"]
        scene = judged_as(scene)
    else:
        scene = max((s for s in SCENES if folder.name.startswith(s)), key=len, default="")
    if scene not in SCENES:
        raise ValueError(f"{folder}: its scene {scene or '(none found)'!r} is not one of"
                         f" {', '.join(SCENES)}")
    return ModelCase(label.strip(), folder, scene)


def level_of(case: DrumCase) -> str:
    """``DEM``, ``reduced`` or ``multi-fluid``, from the case's scene."""
    if case.scene.get("solver") == "lammps":
        return "DEM"
    return "reduced" if case.scene.get("model") == "reduced" else "multi-fluid"


def write_interval(case: DrumCase) -> float | None:
    """The case's regular write interval [s] (the reduced level's own grid)."""
    if case.scene.get("model") == "reduced":
        return case.period / float(case.scene["reduced_writes_per_revolution"])
    return case.scene.get("write_interval")


def written_times(case: DrumCase) -> list[float]:
    """The written times holding every solid's alpha, on the case's write grid.

    An archived multi-fluid run may hold its velocities at the newest time
    alone: the surface speed is then NaN at the others.
    """
    need = tuple(f"alpha.{p}" for p in case.solid_phases)
    return on_write_grid(case.times(complete_for=need), write_interval(case))


def window(times: list[float], t_end: float, period: float) -> list[float]:
    """The ``times`` of the revolution ``(t_end - period, t_end]``."""
    return [t for t in times if t_end - period + 1e-9 < t <= t_end + 1e-9]


def window_text(t_end: float, period: float) -> str:
    """The window ``(t_end - period, t_end]`` in revolutions, as ``"a-b"``."""
    return f"{t_end / period - 1:.2f}-{t_end / period:.2f}"


@dataclass
class Measured:
    """One case, its written times and its per-time measures (:data:`MEASURES`)."""

    case: DrumCase
    times: list[float]
    values: dict[float, dict[str, float]] = field(default_factory=dict)

    @property
    def revolutions(self) -> float:
        return self.times[-1] / self.case.period if self.times else 0.0

    def series(self, key: str) -> np.ndarray:
        return np.array([self.values[t][key] for t in self.times])

    def mean(self, key: str, times: list[float]) -> float:
        v = np.array([self.values[t][key] for t in times], dtype=float)
        return float(np.nanmean(v)) if np.isfinite(v).any() else math.nan


def measure_case(path: Path) -> Measured:
    """Every measure of :data:`MEASURES` at every written time of a case.

    Raises
    ------
    CaseError
        When the case has no written time with every solid's alpha.
    """
    case = DrumCase(path, keep=("alpha.", "U."))
    times = written_times(case)
    if not times:
        raise CaseError(f"{case.path}: no written time with every solid's alpha")
    mesh, radius = case.mesh, case.scene["drum_diameter"] / 2
    sampler = BedSampler(mesh.centres, radius)
    windows = WindowMap.build(mesh.polygons, WINDOW)
    a, b = small_and_large(case)             # the fines first, as postprocess.core takes them
    s, l = a["name"], b["name"]
    # the times with every solid's velocity (an archive's newest time alone)
    moving = set(case.times(complete_for=tuple(f"U.{p}" for p in case.solid_phases)))
    out = Measured(case, times)
    for t in times:
        row, (alphas, surface) = measure(case, sampler, t)
        speed = math.nan
        if surface is not None and t in moving:
            solids = sum(alphas.values())
            u = sum(alphas[p][:, None] * case.field(f"U.{p}", t) for p in alphas)
            speed = sampler.surface_speed(surface, u / np.maximum(solids, 1e-12)[:, None],
                                          solids)
        try:
            lacey = mixing_indices(bed_samples(alphas[s], alphas[l], mesh.areas,
                                               mesh.depth, a["diameter"], b["diameter"],
                                               windows)).lacey
        except MixingError:
            lacey = math.nan
        try:
            centre = bed_centroid(alphas[s], alphas[l], mesh.centres, mesh.volumes)
            ri = radial_index(alphas[s], alphas[l], mesh.centres, mesh.volumes,
                              centre).radial_index
        except CaseError:
            ri = math.nan
        out.values[t] = {"angle_deg": row.angle_deg, "layer_mm": row.active_layer_mm,
                         "surface_speed_mps": speed, "radial_index": ri, "lacey": lacey}
    return out


def steady_text(m: Measured) -> str:
    """Revolutions to Lacey's steady state (``drum-post indices``'s rule), or "not steady after N".

    A run restored from an archive, whose series misses the writes before
    its last revolution (:func:`postprocess.io.series_gaps`), has none to
    judge: "archive: last revolution".
    """
    period, every = m.case.period, write_interval(m.case)
    if every and series_gaps(m.times, every):
        return "archive: last revolution"
    t_ss = steady_state_time(np.array(m.times), m.series("lacey"), period, STEADY_TOL,
                             average_over=period)
    if math.isfinite(t_ss):
        return f"{t_ss / period:.2f}"
    return f"not steady after {m.revolutions:.2f}"


def wall_per_revolution(case: DrumCase) -> float:
    """Wall seconds per revolution over the case's whole run (``run_status.json``)."""
    status = run_status(case.path)
    wall = status.get("wall_seconds_total", math.nan)
    sim = status.get("sim_seconds_total") or status.get("sim_time") or math.nan
    return float(wall) / float(sim) * case.period if sim else math.nan


def l1_c(model: DrumCase, dem: DrumCase, times_model: list[float],
         times_dem: list[float]) -> tuple[float, float]:
    """L1 of the time-mean c of ``model`` against the DEM's, and of the DEM's bed mean c.

    The second number is the L1 of a bed of uniform c, the DEM window's
    bed mean, against the same DEM window: what no segregation scores.
    """
    fm, fd = phase_fields(model, times_model), phase_fields(dem, times_dem)
    l1 = next(d.l1 for d in compare_fields(model, dem, {"x": fm["x"]}, {"x": fd["x"]})
              if d.field == "x")
    s, l = fines_and_large(dem)
    bed = np.isfinite(fd["x"])
    vols = dem.mesh.areas
    mean = float(np.sum(fd[f"alpha.{s}"][bed] * vols[bed])
                 / np.sum((fd[f"alpha.{s}"] + fd[f"alpha.{l}"])[bed] * vols[bed]))
    mixed = np.where(bed, mean, np.nan)
    l1_mixed = next(d.l1 for d in compare_fields(dem, dem, {"x": mixed}, {"x": fd["x"]}))
    return l1, l1_mixed


def _fmt(value: float, spec: str) -> str:
    return "" if value is None or not math.isfinite(value) else format(value, spec)


def _rel(path: Path) -> str:
    try:
        return str(Path(path).resolve().relative_to(ROOT))
    except ValueError:
        return str(path)


def dem_row(scene: str, dem: Measured) -> dict[str, str]:
    """The DEM's own row: its last revolution."""
    times = window(dem.times, dem.times[-1], dem.case.period)
    row = dict.fromkeys(COLUMNS, "")
    row.update({"scene": scene, "level": "DEM", "label": "DEM (LAMMPS, coarse-grained)",
           "case": _rel(dem.case.path), "status": "reference",
           "revolutions": _fmt(dem.revolutions, ".2f"),
           "window_rev": window_text(dem.times[-1], dem.case.period),
           "n_times": str(len(times)),
           "wall_s_per_rev": _fmt(wall_per_revolution(dem.case), ".1f"),
           "steady_rev": steady_text(dem), "l1_c": "0",
           "l1_c_mixed": _fmt(l1_c(dem.case, dem.case, times, times)[1], ".3f")})
    row.update(_measure_cells(dem, times, None, []))
    return row


def _measure_cells(m: Measured, times: list[float], dem: Measured | None,
                   dem_times: list[float]) -> dict[str, str]:
    formats = {"angle_deg": ".1f", "layer_mm": ".1f", "surface_speed_mps": ".3f",
               "radial_index": "+.3f", "lacey": ".3f"}
    out = {}
    for key, spec in formats.items():
        out[key] = _fmt(m.mean(key, times), spec)
        out[f"{key}_dem"] = _fmt(dem.mean(key, dem_times), spec) if dem is not None else ""
    return out


def model_row(model: ModelCase, m: Measured | None, dem: Measured, why: str = "") -> dict[str, str]:
    """A model case's row against the DEM over their last common revolution.

    ``m`` None: the case is reported as ``missing`` (``why`` says what is).
    """
    row = dict.fromkeys(COLUMNS, "")
    row.update(scene=model.scene, label=model.label, case=_rel(model.path))
    if m is None:
        row.update(status="missing", level=model.level, note=why)
        return row
    period = dem.case.period
    t_end = min(m.times[-1], dem.times[-1])
    times, dem_times = window(m.times, t_end, period), window(dem.times, t_end, period)
    if not times or not dem_times:
        row.update(status="no common revolution", level=level_of(m.case))
        return row
    l1, l1_mixed = l1_c(m.case, dem.case, times, dem_times)
    status = run_status(m.case.path).get("status", "")
    row.update(level=level_of(m.case), status=status or "on disk",
               revolutions=_fmt(m.revolutions, ".2f"),
               window_rev=window_text(t_end, period),
               n_times=f"{len(times)}/{len(dem_times)}",
               wall_s_per_rev=_fmt(wall_per_revolution(m.case), ".1f"),
               steady_rev=steady_text(m), l1_c=_fmt(l1, ".3f"),
               l1_c_mixed=_fmt(l1_mixed, ".3f"))
    row.update(_measure_cells(m, times, dem, dem_times))
    return row


# ------------------------------------------------------------ reduced runs
def reduced_cases(workdir: Path) -> list[ModelCase]:
    """The default reduced cases: each scene, analytic and the DEM's kinematics,
    and, analytic, the scene with its grains' mu(I) where the table has one."""
    cases = [ModelCase(f"reduced, {kind} kinematics", workdir / f"{scene}_{tag}", scene,
                       "reduced")
             for scene in SCENES
             for kind, tag in (("analytic", "analytic"), ("DEM", "from_dem"))]
    return cases + [ModelCase("reduced, analytic kinematics, the grains' mu(I)",
                              workdir / f"{grains}_analytic", scene, "reduced", grains)
                    for scene, grains in grains_scenes().items() if scene in SCENES]


def run_reduced_case(model: ModelCase, dem: Path, end_time: float, log, rerun: bool = False
                     ) -> None:
    """Generate (if new) and run a reduced case of ``model`` to ``end_time`` (resumed or done).

    Its kinematics: analytic, or the DEM case's (folder names ending
    ``_from_dem``). The reduced level's steady stop is off (``reduced_steady_tol``
    0): the run covers the DEM's revolutions.
    """
    from cases.casefiles import read_scene
    from cases.generate import generate
    from cases.scene import load_scene
    from reduced.case import run_reduced

    if rerun and model.path.exists():
        shutil.rmtree(model.path)
    if not (model.path / "scene.json").exists():
        kinematics = ({"reduced_kinematics": "case", "reduced_kinematics_case": _rel(dem)}
                      if model.path.name.endswith("_from_dem") else {})
        generate(load_scene(model.source or model.scene, model="reduced",
                            end_time=end_time, reduced_steady_tol=0.0,
                            reduced_writes_per_revolution=REDUCED_WRITES, **kinematics),
                 model.path)
    tic = clock.monotonic()
    run_reduced(model.path, read_scene(model.path), end_time=end_time, out=log)
    print(f"  {_rel(model.path)}: run to {end_time:g} s in {clock.monotonic() - tic:.1f} wall s",
          flush=True)


# ------------------------------------------------------------------ figure
def figure(path: Path, pairs: dict[str, tuple[Measured, list[tuple[ModelCase, Measured | None]]]]
           ) -> Path:
    """Per scene a row: the DEM's and each model's time-mean c map, then the radial index.

    The DEM's map is its last revolution's mean, a model's the mean over
    its window of the table (its last revolution in common with the DEM).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from postprocess.maps import SHARE_CMAP, bed_view, draw_map, union_view

    n_maps = 1 + max(len(models) for _, models in pairs.values())
    fig, axes = plt.subplots(len(pairs), n_maps + 1, figsize=(3.2 * n_maps + 5.5, 3.9 * len(pairs)),
                             squeeze=False, gridspec_kw={"width_ratios": [1] * n_maps + [1.7]})
    labels = list(dict.fromkeys(model.label for _, models in pairs.values() for model, _ in models))
    # tab10's ten colours, again from the first past the tenth label
    colours = dict(zip(labels, itertools.cycle(plt.cm.tab10.colors)))
    coll = None
    for row, (scene, (dem, models)) in zip(axes, pairs.items()):
        period = dem.case.period
        radius = dem.case.scene["drum_diameter"] / 2
        maps = []            # (axis, case, c, title)
        last = window(dem.times, dem.times[-1], period)
        maps.append((row[0], dem.case, phase_fields(dem.case, last),
                     f"{scene}: DEM\nrev {window_text(dem.times[-1], period)}"))
        ax_ri = row[-1]
        ax_ri.plot(np.array(dem.times) / period, dem.series("radial_index"), "k-", lw=2,
                   label="DEM")
        for k, ax in enumerate(row[1:-1]):
            if k >= len(models):
                ax.axis("off")
                continue
            model, m = models[k]
            if m is None:
                ax.axis("off")
                ax.text(0.5, 0.5, f"{model.label}\n{_rel(model.path)}:\nmissing", ha="center",
                        va="center", fontsize=8, transform=ax.transAxes)
                continue
            t_end = min(m.times[-1], dem.times[-1])
            times = window(m.times, t_end, period)
            l1, _ = l1_c(m.case, dem.case, times, window(dem.times, t_end, period))
            maps.append((ax, m.case, phase_fields(m.case, times),
                         f"{model.label}\nrev {window_text(t_end, period)},"
                         f" L1(c) {l1:.3f}"))
            ax_ri.plot(np.array(m.times) / period, m.series("radial_index"), "-", lw=1.2,
                       color=colours[model.label], label=model.label)
        view = union_view([bed_view(case.mesh, sum(f[f"alpha.{p}"] for p in case.solid_phases),
                                    radius, margin=0.08) for _, case, f, _ in maps])
        for ax, case, f, title in maps:
            coll = draw_map(ax, case.mesh, f["x"], 1.0, radius, cmap=SHARE_CMAP, view=view,
                            title=title)
            ax.title.set_fontsize(8)
        ax_ri.axhline(0.0, color="0.6", lw=0.8)
        ax_ri.set_xlabel("revolutions")
        ax_ri.set_ylabel("radial index about the centroid")
        ax_ri.set_title(f"{scene}: radial index (> 0: fines nearer the centre)", fontsize=9)
        ax_ri.grid(alpha=0.3)
        ax_ri.legend(fontsize=7)
    fig.subplots_adjust(hspace=0.35)
    fig.colorbar(coll, ax=axes[:, :n_maps].ravel().tolist(), shrink=0.6, pad=0.02,
                 label="fines' share c (time mean)")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100, bbox_inches="tight")
    plt.close(fig)
    return path


def multifluid_case_or_archive(case: Path, workdir: Path) -> Path:
    """A multi-fluid case on disk, or else restored from ``segregation_study.py``'s archive.

    The archive holds the run's last revolution (fractions, and for the
    DEM-judged scenes the velocities), which is the window compared.
    """
    from cases.restart import on_disk_or_restored

    from segregation_study import archive_of

    return on_disk_or_restored(case, archive_of(Path(case)), workdir)


def dem_case_or_archive(case: Path, workdir: Path) -> Path:
    """A DEM case on disk, or else its coarse-grained fields restored from their archive.

    ``scripts/dem_study.py`` packs every written time's fields into
    ``docs/results/dem/<case>/fields.tar.xz``; a checkout without the case
    measures that (restored once into ``workdir/<case>``). Without either,
    ``case`` itself (reported as missing).
    """
    from cases.restart import on_disk_or_restored

    from dem_study import ARCHIVE, FIELDS

    return on_disk_or_restored(case, ARCHIVE / case.name / FIELDS, workdir)


# -------------------------------------------------------------------- main
def compare_all(models: list[ModelCase], dem_cases: dict[str, Path]
                ) -> tuple[list[dict[str, str]], dict]:
    """The table's rows and the figure's data for every scene with a DEM case on disk."""
    rows, pairs = [], {}
    for scene in SCENES:
        mine = [m for m in models if m.scene == scene]
        if not mine:
            continue
        try:
            dem = measure_case(dem_cases[scene])
        except CaseError as err:
            print(f"{scene}: no DEM reference ({err}); its cases are not compared")
            continue
        rows.append(dem_row(scene, dem))
        measured = []
        for model in mine:
            try:
                m = measure_case(model.path)
                rows.append(model_row(model, m, dem))
            except CaseError as err:
                m = None
                rows.append(model_row(model, None, dem,
                                      why=str(err).replace(f"{ROOT}/", "")))
            measured.append((model, m))
        pairs[scene] = (dem, measured)
    return rows, pairs


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", action="append", default=[], metavar="LABEL=PATH",
                        help="a model case to add (repeatable)")
    parser.add_argument("--only", action="store_true",
                        help="only the --model cases, not the default ones")
    parser.add_argument("--no-reduced", action="store_true",
                        help="run no reduced case; compare those already in --workdir")
    parser.add_argument("--rerun-reduced", action="store_true",
                        help="make the reduced runs again from t = 0")
    parser.add_argument("--workdir", type=Path, default=ROOT / "run" / "dem_compare")
    parser.add_argument("--dem-root", type=Path, default=ROOT / "cases",
                        help="the folder of the DEM cases <scene>_dem")
    parser.add_argument("-o", "--output", type=Path, default=RESULTS / "dem_compare.csv")
    args = parser.parse_args(argv)
    os.environ.setdefault("MPLBACKEND", "Agg")
    dem_cases = {s: dem_case_or_archive(args.dem_root / f"{s}_dem", args.workdir)
                 for s in SCENES}
    print(f"load average at the start: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores",
          flush=True)
    models: list[ModelCase] = []
    if not args.only:
        models += [ModelCase(label, multifluid_case_or_archive(ROOT / path, args.workdir),
                             scene, "multi-fluid")
                   for label, path, scene in MULTIFLUID]
        reduced = reduced_cases(args.workdir)
        if not args.no_reduced:
            args.workdir.mkdir(parents=True, exist_ok=True)
            with open(args.workdir / "log.reduced", "a") as log:
                for model in reduced:
                    dem = dem_cases[model.scene]
                    try:
                        dem_case = DrumCase(dem)
                        end = written_times(dem_case)[-1]
                    except (CaseError, IndexError):
                        print(f"{model.scene}: no DEM case at {dem}; no reduced run")
                        continue
                    # to the first of the reduced level's writes at or after the DEM's end
                    every = dem_case.period / REDUCED_WRITES
                    run_reduced_case(model, dem, math.ceil(end / every - 1e-6) * every, log,
                                     args.rerun_reduced)
        models += reduced
    models += [parse_model(text) for text in args.model]
    rows, pairs = compare_all(models, dem_cases)
    # a scene without its DEM case on disk (a fresh checkout) keeps its rows
    kept = [r for r in (read_table(args.output) if args.output.exists() else [])
            if r["scene"] not in pairs]
    if kept:
        print(f"kept from {_rel(args.output)}: the rows of"
              f" {', '.join(sorted({r['scene'] for r in kept}))} (no DEM case on disk);"
              " the figure, which would lose them, is not drawn again")
    rows = sorted(kept + rows, key=lambda r: SCENES.index(r["scene"]))   # stable within a scene
    write_table(args.output, rows, columns=COLUMNS)
    if pairs and not kept:
        figure(args.output.with_suffix(".png"), pairs)
    shown = ("scene", "level", "label", "status", "revolutions", "window_rev", "wall_s_per_rev",
             "steady_rev", "angle_deg", "layer_mm", "surface_speed_mps", "radial_index",
             "lacey", "l1_c")
    print(markdown_table(list(shown), [[r[k] for k in shown] for r in rows]))
    print(f"load average at the end: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    print(f"-> {_rel(args.output)}" + (f", {_rel(args.output.with_suffix('.png'))}"
                                       if pairs and not kept else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
