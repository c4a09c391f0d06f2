"""The speed study's table: one row per variant, its plot, its README markdown and verdict.

Part of the speed-against-error study (``scripts/speed_error.py``): the
variants, their reference and the study's own setting are passed in, so
that this module holds no study of its own.
"""

from __future__ import annotations

import json
import math
from datetime import datetime
from pathlib import Path

from cases.runstate import machine_boot
from postprocess.io import RUN_STATUS
from postprocess.tables import markdown_table, read_table, typed_row
from speed_measures import (ERROR_KEYS, LACEY_TOL, MAP_TOL, MEASURE_VERSION, SAME_MESH,
                            SAME_MESH_KEYS, ComparedRun, errors, measure, within_tolerance)


def boot_of(mtime: float) -> str:
    """The boot a run whose status was last written at ``mtime`` ran in: this one's id, or "".

    For runs whose status predates :attr:`cases.runstate.RunStatus.boot_id`,
    taken when the run is first measured and kept in its measures: "" for
    one first measured in a later boot (unknown).
    """
    boot_id, btime = machine_boot()
    return boot_id if mtime >= btime else ""


#: the boot of a run resumed across boots: its wall time is no one boot's
SEVERAL_BOOTS = "several"


def run_boot(record: dict) -> str:
    """The boot a run's record says it ran in: its ``boot_id``, or :data:`SEVERAL_BOOTS`.

    A record that lists more than one boot (:func:`cases.runstate.carried_boots`)
    ran in several; one that lists none gives its ``boot_id`` ("" if none).
    """
    boots = record.get("boots") or []
    return SEVERAL_BOOTS if len(boots) > 1 else record.get("boot_id", "")


def same_machine_state(a: dict, b: dict) -> bool:
    """Whether two measures' wall times compare: one date and, where either knows it, one boot.

    Two that know no boot (measured before boots were recorded, or first
    measured in a later boot) compare by their date alone, as the tables
    did before; one with a boot and one without do not, nor does one that
    ran in several boots with any.
    """
    if a.get("measured_on") != b.get("measured_on"):
        return False
    boots = (a.get("boot_id", ""), b.get("boot_id", ""))
    return SEVERAL_BOOTS not in boots and boots[0] == boots[1]


def pareto(rows: list[dict], x: str = "wall_s_per_rev", y: str = "map_l1_rel") -> set[str]:
    """Healthy variants no other healthy variant beats in both cost and error."""
    ok = [r for r in rows if math.isfinite(r.get(y, math.nan)) and math.isfinite(r[x])
          and r.get("healthy", True)]
    return {r["variant"] for r in ok
            if not any(o[x] <= r[x] and o[y] <= r[y] and (o[x] < r[x] or o[y] < r[y])
                       for o in ok)}


def plot(rows: list[dict], path: Path, reference: str) -> Path:
    """The speed-against-error plot of ``rows`` (Pareto front marked), to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    front = pareto(rows)
    fig, axes = plt.subplots(1, 3, figsize=(19, 5.5))
    for ax, key, label, tol in ((axes[0], "map_l1_rel", "alpha map L1 / mean alpha (window mean)",
                                 MAP_TOL),
                                (axes[1], "lacey_window_error", "Lacey index error (window mean)",
                                 LACEY_TOL),
                                (axes[2], "angle_error_deg", "angle of repose error [deg]", None)):
        pts = [r for r in rows if math.isfinite(r.get(key, math.nan)) and r["variant"] != reference]
        for r in pts:
            on_front = r["variant"] in front and key == "map_l1_rel"
            # an unhealthy run (mass drift, over-packing, NaN) is crossed out
            ax.plot(r["wall_s_per_rev"], r[key], "o" if r.get("healthy", True) else "x",
                    color="C3" if on_front else ("C0" if r.get("healthy", True) else "grey"))
            ax.annotate(r["variant"], (r["wall_s_per_rev"], r[key]), fontsize=7,
                        xytext=(3, 3), textcoords="offset points")
        # the same variants' errors without the mesh's, where the table has them
        same = [r for r in pts if math.isfinite(r.get(key + SAME_MESH, math.nan))]
        if same:
            ax.plot([r["wall_s_per_rev"] for r in same], [r[key + SAME_MESH] for r in same],
                    "o", mfc="none", color="C2", label="against the same mesh's finest step")
        if key == "map_l1_rel":
            line = sorted((r for r in pts if r["variant"] in front), key=lambda r: r["wall_s_per_rev"])
            ax.plot([r["wall_s_per_rev"] for r in line], [r[key] for r in line], "-", color="C3",
                    label="Pareto front")
        ref = next((r for r in rows if r["variant"] == reference), None)
        if ref is not None:
            ax.axvline(ref["wall_s_per_rev"], color="grey", ls=":", label="reference cost")
        if tol is not None:
            ax.axhline(tol, color="k", ls="--", label=f"tolerance {tol:g}")
        if pts:
            ax.set_xscale("log")
        ax.set_xlabel("wall seconds per simulated revolution (one core, or the variant's ranks)")
        ax.set_ylabel(label)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle(f"size scene: speed against error (measured against {reference!r})")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def table(names: list[str], cases: dict[str, Path], window_start: float, *,
          variants: dict[str, dict], reference: str, study_setting: str,
          archive: Path | None = None, previous: Path | None = None,
          same_mesh_reference: str | None = None) -> list[dict]:
    """One row per variant, in ``variants``' order (measures cached in each case).

    The speed-ups are over ``study_setting``'s run of the same day, in the
    same boot of the machine (:func:`same_machine_state`).

    A variant measured in ``cases`` gets a fresh row and, once finished, is
    archived in ``archive`` (:class:`ComparedRun`). One that is not (not
    run here, still running, or stopped part-way on a rerun) is taken from
    the archive, where it was measured with the same overrides and window,
    or else keeps its row of the ``previous`` table; so a study resumed in
    a new work folder loses nothing it measured before. The errors are
    against the reference, from its case or from the archive; with a
    ``same_mesh_reference`` (a finer-stepped run on a coarser mesh than the
    reference), the variants on its mesh also get their errors against it
    (columns ``*_same_mesh``): the error of the step, loop and model
    settings alone, without the mesh's.
    """
    measured, opened = _measure_cases(names, cases, window_start)
    if same_mesh_reference == reference:
        same_mesh_reference = None
    compared = _compared_runs(measured, opened, cases, window_start, variants, reference,
                              same_mesh_reference, archive)
    earlier = {r["variant"]: typed_row(r) for r in read_table(previous)} \
        if previous and previous.exists() else {}
    # the speed-up is over the study's setting run the same day, in the same
    # boot: this machine's wall times differ between days by up to a factor of 2
    study = (compared[study_setting].measured if study_setting in compared
             else measured.get(study_setting, earlier.get(study_setting)))
    rows = []
    for name in variants:
        live = measured.get(name)
        # a rerun stopped part-way (a resume pending) does not replace the
        # finished run it is rerunning
        rerun_pending = (live is not None and live["status"] == "interrupted"
                         and earlier.get(name, {}).get("status") == "finished")
        if name in compared:
            m = compared[name].measured
        elif live is not None and not rerun_pending:
            m = live
        else:
            if name in earlier:
                rows.append(_costs_only(earlier[name], reference))
            continue
        rows.append(_row(name, m, variants[name], reference, compared.get(name),
                         compared.get(reference), compared.get(same_mesh_reference), study))
    return rows


def _measure_cases(names: list[str], cases: dict[str, Path], window_start: float
                   ) -> tuple[dict[str, dict], dict]:
    """The measures of every variant run here (not running), and the cases kept open.

    Cached in each case's ``postProcessing/speed_error.json``; measured
    again when the run went on, the measures changed, or another averaging
    window is asked for. The finished runs' cases are returned open, with
    the solids fractions they read, for their comparison: a 21824-cell
    window is parsed once, not four times.
    """
    from postprocess.io import DrumCase

    measured: dict[str, dict] = {}
    opened: dict[str, DrumCase] = {}
    for name in names:
        case = cases[name]
        cache = case / "postProcessing" / "speed_error.json"
        status = case / RUN_STATUS
        if not status.exists():
            continue
        record, mtime = json.loads(status.read_text()), status.stat().st_mtime
        if record["status"] == "running":
            continue
        cached = json.loads(cache.read_text()) if cache.exists() else {}
        fresh = cached
        if (not cached or cache.stat().st_mtime < mtime
                or cached.get("version") != MEASURE_VERSION
                or cached.get("window_start", window_start) != window_start):
            try:
                opened[name] = DrumCase(case, keep=("alpha.",))
                fresh = measure(opened[name], window_start)
            except (ValueError, RuntimeError, OSError) as err:  # e.g. diverged before a write
                fresh = {"status": record["status"], "error": str(err), "healthy": False,
                         "wall_s_per_rev": math.nan, "version": MEASURE_VERSION,
                         "window_start": window_start}
        # the boot the run ran in: its status's, else the one it was first
        # measured in (kept in the measures), else this one if it ran in it
        boot = run_boot(record) or cached.get("boot_id") or boot_of(mtime)
        if fresh is not cached or cached.get("boot_id") != boot:
            fresh["boot_id"] = boot
            cache.write_text(json.dumps(fresh, indent=1) + "\n")
        measured[name] = fresh
        # the day the run last wrote its status: wall times measured on
        # other days (other loads of the machine) are not comparable
        measured[name]["measured_on"] = datetime.fromtimestamp(mtime).date().isoformat()
    finished = {n for n, m in measured.items() if m["status"] == "finished" and "error" not in m}
    # only a finished run is compared: the others' solids fractions go now
    return measured, {n: c for n, c in opened.items() if n in finished}


def _compared_runs(measured: dict[str, dict], opened: dict, cases: dict[str, Path],
                   window_start: float, variants: dict[str, dict], reference: str,
                   same_mesh_reference: str | None, archive: Path | None
                   ) -> dict[str, ComparedRun]:
    """The runs compared: the finished ones measured here (archived), else their archive."""
    finished = [n for n, m in measured.items() if m["status"] == "finished" and "error" not in m]
    compared: dict[str, ComparedRun] = {}

    def compare(name: str) -> None:
        record = {**measured[name], "overrides": variants[name]}
        # archived with these measures already (an earlier report of this
        # call of the script): read back rather than all its maps again
        saved = ComparedRun.load(archive, name) if archive is not None else None
        if saved is not None and (json.dumps(saved.measured, sort_keys=True)
                                  == json.dumps(record, sort_keys=True)):
            compared[name] = saved
            return
        compared[name] = ComparedRun.from_case(name, opened.pop(name, cases[name]), record)
        if archive is not None:
            compared[name].save(archive)

    for name in (reference, same_mesh_reference):
        if name in finished:
            compare(name)
    for name in variants:
        # the archived run stands in for one not run here or stopped part-way
        # on a rerun; a rerun that finished or failed replaces it
        if (name in compared or archive is None
                or measured.get(name, {}).get("status", "interrupted") != "interrupted"):
            continue
        run = ComparedRun.load(archive, name)
        if run is None or run.measured.get("overrides") != variants[name]:
            continue        # another variant under that name once: not compared
        if abs(run.window_start - window_start) <= 1e-9:
            compared[name] = run
        elif name == reference:
            raise ValueError(f"--window-start {window_start} differs from the archived"
                             f" reference's ({run.window_start}, {archive}): rerun the"
                             " reference or use its window")
    # the finished runs measured here: compared with the references, and archived
    have_ref = compared.get(reference) or compared.get(same_mesh_reference)
    for name in finished:
        if name not in compared and (have_ref or archive) is not None:
            compare(name)
    return compared


def _row(name: str, m: dict, overrides: dict, reference: str, run: ComparedRun | None,
         ref: ComparedRun | None, mesh_ref: ComparedRun | None, study: dict | None) -> dict:
    """A variant's row: its measures, its errors against the references, its speed-up."""
    row = {"variant": name, "reference": reference, "overrides": json.dumps(overrides),
           **{k: v for k, v in m.items() if k not in ("window", "centroid_small_mm",
                                                      "overrides")}}
    if ref is not None and run is not None:
        row.update(errors(run, ref))
        row["within_tolerance"] = within_tolerance(row)
    if mesh_ref is not None and run is not None and run.mesh.n_cells == mesh_ref.mesh.n_cells:
        same = errors(run, mesh_ref)
        row.update({k + SAME_MESH: same[k] for k in SAME_MESH_KEYS})
        row["within_tolerance" + SAME_MESH] = within_tolerance(row, SAME_MESH)
    if study is not None and "error" not in m:
        row["speed_up_vs_study"] = (study["wall_s_per_rev"] / m["wall_s_per_rev"]
                                    if same_machine_state(study, m) else math.nan)
    return row


def _costs_only(row: dict, reference: str) -> dict:
    """An earlier table's row, without its errors if they were against another reference.

    Its costs and health were measured and stand; its errors, against a
    run that is no longer the reference, would mislead beside the others.
    """
    if row.get("reference") == reference:
        return row
    dropped = (*ERROR_KEYS, "within_tolerance", *(k + SAME_MESH for k in SAME_MESH_KEYS),
               "within_tolerance" + SAME_MESH)
    return {**{k: v for k, v in row.items() if k not in dropped}, "reference": ""}


def _number(text: str, fmt: str) -> str:
    return format(float(text), fmt) if text not in ("", None) else "-"


#: the columns of the results page's table (docs/speed_error.md): (header, CSV column, format;
#: "" for text)
MARKDOWN_COLUMNS = (
    ("variant", "variant", ""), ("cells", "cells", ""), ("ranks", "ranks", ""),
    ("wall s / rev", "wall_s_per_rev", ".0f"), ("peak memory [MB]", "peak_memory_mb", ".0f"),
    ("speed-up over the study's dt", "speed_up_vs_study", ".1f"),
    ("Lacey error (window)", "lacey_window_error", ".3f"),
    ("Lacey error (horizon)", "lacey_error", ".3f"),
    ("small-phase centroid error (horizon) [mm]", "centroid_error_mm", ".2f"),
    ("map L1 (window)", "map_l1_rel", ".3f"),
    ("angle error [deg]", "angle_error_deg", ".2f"),
    ("active layer error [mm]", "active_layer_error_mm", ".2f"), ("healthy", "healthy", ""),
    ("within tolerance", "within_tolerance", ""),
)
#: and those of the errors against the same mesh's reference, where the table has them
SAME_MESH_COLUMNS = (
    ("Lacey error, same mesh", "lacey_window_error" + SAME_MESH, ".3f"),
    ("map L1, same mesh", "map_l1_rel" + SAME_MESH, ".3f"),
    ("angle error, same mesh [deg]", "angle_error_deg" + SAME_MESH, ".2f"),
    ("within tolerance, same mesh", "within_tolerance" + SAME_MESH, ""),
)


def cheapest(rows: list[dict], suffix: str = "", same_mesh_reference: str | None = None
             ) -> dict | None:
    """The cheapest finished row within the tolerance (``suffix``: against which reference).

    ``rows`` as :func:`postprocess.tables.read_table` reads them; the row
    returned is typed (:func:`postprocess.tables.typed_row`). The default's
    choice: lowest wall seconds per revolution among the finished rows
    whose ``within_tolerance<suffix>`` is true, the references themselves
    left out; None when no row is within.
    """
    ok = [r for r in map(typed_row, rows) if r.get("status") == "finished"
          and r.get("within_tolerance" + suffix) is True
          and r.get("variant") not in (r.get("reference"), same_mesh_reference)
          and math.isfinite(r.get("wall_s_per_rev", math.nan))]
    return min(ok, key=lambda r: r["wall_s_per_rev"], default=None)


def verdict(rows: list[dict], same_mesh_reference: str | None = None) -> str:
    """Which row the default takes, against the reference and on the same mesh, in words."""
    lines = []
    for suffix, against in (("", "the reference"),
                            (SAME_MESH, "the same mesh's finest step")):
        if not any(r.get("within_tolerance" + suffix) for r in rows):
            continue        # no row has errors against that reference
        best = cheapest(rows, suffix, same_mesh_reference)
        if best is None:
            lines.append(f"- against {against}: no variant is within the tolerance")
            continue
        up = best.get("speed_up_vs_study", math.nan)
        lines.append(f"- against {against}: the cheapest within the tolerance is"
                     f" {best['variant']!r}, {best['wall_s_per_rev']:.0f} wall s per"
                     f" revolution" + (f", {up:.1f} times the study's fixed step measured the"
                                       f" same day" if math.isfinite(up) else ""))
    return "\n".join(lines)


def markdown(table: Path, same_mesh_reference: str | None = None) -> str:
    """The results page's table of a study's CSV (docs/speed_error.md): costs, errors, health, verdict."""
    rows = read_table(table)
    columns = [*MARKDOWN_COLUMNS,
               *(SAME_MESH_COLUMNS if any(r.get("map_l1_rel" + SAME_MESH) for r in rows) else ()),
               ("measured on", "measured_on", "")]

    def cell(row: dict, key: str, fmt: str) -> str:
        if key == "ranks":
            return row.get(key) or "1"     # rows measured before ranks were recorded
        if key == "wall_s_per_rev" and row.get("status") in ("diverged", "failed"):
            return row["status"]           # a few steps scaled to a revolution: no cost
        return _number(row.get(key, ""), fmt) if fmt else (row.get(key, "") or "-")

    return (markdown_table([c[0] for c in columns],
                           [[cell(r, key, fmt) for _, key, fmt in columns] for r in rows])
            + "\n\n" + verdict(rows, same_mesh_reference) + "\n")


#: the measures :func:`diff` compares between two tables of the same variants
DIFF_KEYS = ("lacey", "lacey_window", "angle_deg", "active_layer_mm", "mass_drift", "theta_max",
             "steps", "wall_s_per_rev")


def diff(table: Path, other: Path, names: list[str] | None = None) -> str:
    """A Markdown table of each variant's measures in ``other`` against ``table``'s.

    For a rerun of the same settings (another day, a resumed run): what a
    rerun changes, the noise floor of the errors.
    """
    now = {r["variant"]: typed_row(r) for r in read_table(table)}
    then = {r["variant"]: typed_row(r) for r in read_table(other)}
    shared = [n for n in now if n in then and (not names or n in names)]
    rows = []
    for name in shared:
        for key in DIFF_KEYS:
            a, b = then[name].get(key, math.nan), now[name].get(key, math.nan)
            rows.append([name, key, f"{a:.6g}", f"{b:.6g}", f"{b - a:+.3g}"])
    return markdown_table(["variant", "measure", f"{other.name}", f"{table.name}", "change"],
                          rows)
