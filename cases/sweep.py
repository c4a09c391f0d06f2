"""Parameter sweeps: a TOML spec -> generated cases -> runs -> one results table.

Spec (TOML)::

    base = "monodisperse"          # a scene of cases/scenes.toml
    mode = "grid"                  # every combination of the axes; "list": i-th values together
    output = "fill_rpm"            # where the cases go, relative to the spec file
                                   # (default: the spec's name beside it)
    max_parallel = 2               # cases running at once (cores)

    [axes]                         # scene parameters, or d_<phase> / rho_<phase>
    fill = [0.10, 0.15, 0.20]
    rpm = [2.0, 5.0]

    [set]                          # fixed overrides for every case
    end_time = 30.0

Each case is named from its axis values (``fill0.1_rpm2``), so a name means
the same parameters in every invocation; a folder holding a case run with
other parameters (another ``[set]`` or ``--set``) stops the sweep before it
runs anything (:func:`foreign_cases`). ``--set key=value`` sets a parameter
of every case on top of ``[set]``, ``--output`` another folder. Cases are
generated with :func:`cases.generate.generate` (the scene table stays the
one source of truth) and run through their own ``Allrun`` by foamlib's
:class:`~foamlib.AsyncFoamCase` (``max_parallel`` cores at once) or, with
``--slurm``, :class:`~foamlib.AsyncSlurmFoamCase`
(:func:`cases.batch.run_cases`: a stop signal makes the running cases write
their time and stop, and starts no other). Reduced cases (``model =
"reduced"``) run in Python without their ``Allrun``
(:func:`reduced.case.run_cases`: the same run and tables, the per-case
figures only with ``--figures``), unless under ``--slurm``. A failed
case is recorded with its log tail and the others go on; a second invocation
skips the cases that finished (and those that failed, unless asked to retry
them) and resumes the interrupted ones. ``results.csv`` has a row per case
(axis values, status, wall time, final angle and, for two solids, final
indices, steady-state time and tau); ``comparison/`` the montage of the
finished cases' maps and the L1/L2 differences of every pair.

Command line::

    drum-case sweep SPEC.toml [--set key=value ...] [-o DIR] [--dry-run] [--slurm]
                    [--retry-failed] [--figures]
"""

from __future__ import annotations

import asyncio
import csv
import dataclasses
import itertools
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from cases.batch import NOT_STARTED, run_cases
from cases.generate import generate, has_results, read_scene
from cases.scene import RESUMABLE, Scene, SceneError, from_mapping, load_scene
from postprocess.io import run_status
from postprocess.mixing import final_indices
from postprocess.tables import write_table

SPEC_KEYS = {"base", "mode", "output", "max_parallel", "axes", "set", "table"}


@dataclass(frozen=True)
class SweepCase:
    """One point of a sweep."""

    name: str
    values: dict[str, Any]
    scene: Scene


@dataclass
class Sweep:
    """An expanded, validated sweep spec."""

    spec_path: Path
    output: Path
    max_parallel: int
    axes: dict[str, list[Any]]
    cases: list[SweepCase] = field(default_factory=list)


def _format(value: Any) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def case_name(values: dict[str, Any]) -> str:
    """Stable name of a sweep point: its axis values, in axis order.

    Characters other than letters, digits, ``.``, ``-`` and ``_`` become
    ``_`` (``"limitedLinear 1"`` -> ``limitedLinear_1``), so that the name is
    a plain directory name.
    """
    # a key ending in a digit (d_caco3) gets a "-" before its value
    name = "_".join(f"{k}{'-' if k[-1].isdigit() else ''}{_format(v)}"
                    for k, v in values.items()).replace("/", "-")
    return re.sub(r"[^A-Za-z0-9._-]", "_", name)


def _apply(base: dict[str, Any], key: str, value: Any, phase_names: list[str]) -> None:
    """Set a scene parameter, or a phase's diameter (d_<phase>) or density (rho_<phase>)."""
    for prefix, attr in (("d_", "diameter"), ("rho_", "density")):
        if key.startswith(prefix) and key[len(prefix):] in phase_names:
            phases = [dict(p) for p in base["phases"]]
            phases[phase_names.index(key[len(prefix):])][attr] = value
            base["phases"] = phases
            return
    base[key] = value


def load_sweep(spec_path: Path, overrides: dict[str, Any] | None = None,
               output: Path | None = None) -> Sweep:
    """Read, expand and validate a sweep spec; every case's scene is checked.

    Parameters
    ----------
    spec_path : Path
        The TOML spec (module docstring).
    overrides : dict, optional
        Parameters set for every case on top of the spec's ``[set]``
        (``drum-case sweep --set key=value``): a scene parameter or
        ``d_<phase>`` / ``rho_<phase>``, not an axis of the spec.
    output : Path, optional
        The cases' folder instead of the spec's ``output``.
    """
    spec_path = Path(spec_path)
    overrides = dict(overrides or {})
    try:
        spec = tomllib.loads(spec_path.read_text())
    except FileNotFoundError:
        raise SceneError(f"sweep spec {spec_path} not found") from None
    except tomllib.TOMLDecodeError as err:
        raise SceneError(f"sweep spec {spec_path}: {err}") from None
    unknown = set(spec) - SPEC_KEYS
    if unknown:
        raise SceneError(f"sweep spec {spec_path}: unknown key '{sorted(unknown)[0]}'")
    if "base" not in spec:
        raise SceneError(f"sweep spec {spec_path}: missing key 'base' (a scene name)")
    axes = spec.get("axes", {})
    if not axes:
        raise SceneError(f"sweep spec {spec_path}: no [axes] to sweep")
    for key, values in axes.items():
        if not isinstance(values, list) or not values:
            raise SceneError(f"sweep axis '{key}' must be a non-empty list of values")
    mode = spec.get("mode", "grid")
    if mode == "grid":
        points = [dict(zip(axes, combo)) for combo in itertools.product(*axes.values())]
    elif mode == "list":
        lengths = {len(v) for v in axes.values()}
        if len(lengths) != 1:
            raise SceneError("sweep mode 'list' needs axes of equal length, got"
                             f" {', '.join(f'{k}: {len(v)}' for k, v in axes.items())}")
        points = [dict(zip(axes, combo)) for combo in zip(*axes.values())]
    else:
        raise SceneError(f"sweep key 'mode' must be 'grid' or 'list', got {mode!r}")
    max_parallel = spec.get("max_parallel", 1)
    if not isinstance(max_parallel, int) or max_parallel < 1:
        raise SceneError(f"sweep key 'max_parallel' must be a positive whole number,"
                         f" got {max_parallel!r}")
    table = Path(spec["table"]) if "table" in spec else None
    base_scene = load_scene(spec["base"], **({"path": table} if table else {}))
    base = {k: getattr(base_scene, k) for k in base_scene.__dataclass_fields__ if k != "name"}
    base["phases"] = [dataclasses.asdict(p) for p in base_scene.phases]
    phase_names = [p["name"] for p in base["phases"]]
    for key in overrides:
        if key in axes:
            raise SceneError(f"--set {key}: parameter '{key}' is an axis of the sweep"
                             f" {spec_path.name}; edit its [axes] instead")
        if key not in base and not any(key.startswith(prefix) and key[len(prefix):]
                                       in phase_names for prefix in ("d_", "rho_")):
            raise SceneError(f"--set {key}: unknown parameter '{key}' (a scene parameter,"
                             f" or d_<phase> / rho_<phase> of {', '.join(phase_names)})")
    output = (Path(output).resolve() if output is not None
              else (spec_path.parent / spec.get("output", spec_path.stem)).resolve())
    sweep = Sweep(spec_path=spec_path, output=output, max_parallel=max_parallel, axes=axes)
    for values in points:
        raw = dict(base)
        for key, value in {**spec.get("set", {}), **overrides, **values}.items():
            _apply(raw, key, value, phase_names)
        name = case_name(values)
        try:
            scene = from_mapping(f"{spec['base']}_{name}".replace(".", "p"), raw)
        except SceneError as err:
            set_by = [k for k in overrides if f"'{k}'" in str(err)]
            where = f" (--set {set_by[0]})" if set_by else ""
            raise SceneError(f"sweep case '{name}'{where}: {err}") from None
        sweep.cases.append(SweepCase(name=name, values=values, scene=scene))
    return sweep


def case_status(case: Path) -> dict[str, Any]:
    """The run status a case recorded, or ``{"status": "new"}`` (none, or unreadable)."""
    return run_status(case) or {"status": "new"}


def _log_tail(case: Path, solver: str, lines: int = 15) -> str:
    for name in (f"log.{solver}", "log.Allrun"):
        path = case / name
        if path.exists():
            return "\n".join(path.read_text(errors="replace").splitlines()[-lines:])
    return ""


#: Statuses a new invocation leaves alone (``retry_failed`` re-runs the latter two).
DONE, FAILED = ("finished",), ("failed", "diverged")


#: parameters a case may have been run with other values of and still count as the
#: sweep's (a longer end_time resumes it; a solver control is the case's own)
MAY_DIFFER = (*RESUMABLE, "notes")


def foreign_cases(sweep: Sweep) -> list[str]:
    """The cases whose folder holds results of other parameters than the sweep's, described.

    A case folder is reused by name, and a name holds only the axis values:
    a sweep run again with another ``[set]`` or ``--set`` (``model =
    "reduced"`` into the multi-fluid sweep's folder, say) would otherwise
    skip, resume or tabulate the other run's cases as its own.
    """
    out = []
    for point in sweep.cases:
        path = sweep.output / point.name
        if not (path / "scene.json").exists() or not has_results(path):
            continue
        try:
            held = read_scene(path)
        except SceneError as err:
            out.append(f"{point.name} ({err})")
            continue
        keys = [k for k in point.scene.__dataclass_fields__ if k not in MAY_DIFFER
                and k != "name" and getattr(held, k) != getattr(point.scene, k)]
        if keys:
            out.append(point.name + " (" + ", ".join(
                f"{k}: {getattr(held, k)!r} there, {getattr(point.scene, k)!r} here"
                for k in keys[:3]) + (", ..." if len(keys) > 3 else "") + ")")
    return out


def run_sweep(sweep: Sweep, slurm: bool = False, retry_failed: bool = False, out=None,
              figures: bool = False) -> Path:
    """Generate what is missing, run what has not finished, write results.csv.

    Then the comparison of the finished cases (:func:`write_comparison`).
    Finished cases are skipped; failed or diverged ones too unless
    ``retry_failed``; interrupted ones resume from their latest time. A
    case folder that holds results of other parameters stops the sweep
    before anything runs (:func:`foreign_cases`). Reduced cases
    (``model = "reduced"``, not under ``slurm``) run in this Python
    (:func:`reduced.case.run_cases`), writing their post-processing's
    tables, and their figures only with ``figures``.
    """
    foreign = foreign_cases(sweep)
    if foreign:
        raise SceneError(f"{sweep.output} holds results of other parameters than this sweep's"
                         f" for {len(foreign)} case(s): {'; '.join(foreign[:3])}"
                         f"{'; ...' if len(foreign) > 3 else ''}. Give the sweep its own folder"
                         " (--output DIR, or the spec's output) or remove those cases")
    sweep.output.mkdir(parents=True, exist_ok=True)
    todo = []
    for point in sweep.cases:
        path = sweep.output / point.name
        status = case_status(path)
        if status["status"] in DONE or (status["status"] in FAILED and not retry_failed):
            continue
        if not (path / "scene.json").exists() or not has_results(path):
            generate(point.scene, path, force=True)
        todo.append(point)
    if out is not None:
        print(f"sweep {sweep.spec_path.name}: {len(sweep.cases)} cases, {len(todo)} to run,"
              f" {sweep.max_parallel} at once, in {sweep.output}", file=out, flush=True)
    # reduced cases run in Python here (reduced.case.run_cases: no Allrun, no
    # Python started four times a case); the others, and all under SLURM,
    # through their Allrun
    here = [p for p in todo if p.scene.model == "reduced" and not slurm]
    errors: dict[str, str] = {}
    if here:
        from reduced.case import run_cases as run_reduced_cases

        errors.update(run_reduced_cases([(sweep.output / p.name, p.scene) for p in here],
                                        sweep.max_parallel, out=out, figures=figures))
    rest = [p for p in todo if p not in here]
    if rest and any(e == NOT_STARTED or e.startswith("interrupted")   # the batch was stopped
                    for e in errors.values()):
        errors.update({p.name: NOT_STARTED for p in rest})
    elif rest:
        cpus = {sweep.output / p.name: p.scene.n_procs for p in rest}
        errors.update(asyncio.run(run_cases(list(cpus), sweep.max_parallel, slurm=slurm,
                                            cpus=cpus)))
    table = write_results(sweep, errors)
    write_comparison(sweep, out)
    return table


def write_results(sweep: Sweep, errors: dict[str, str] | None = None) -> Path:
    """One row per case: axis values, status, wall time, final bed measures and indices."""
    errors = errors or {}
    rows = []
    for point in sweep.cases:
        path = sweep.output / point.name
        status = case_status(path)
        row: dict[str, Any] = {"case": point.name, **point.values,
                               "status": status.get("status"),
                               "sim_time_s": status.get("sim_time"),
                               "wall_s": status.get("wall_seconds_total"),
                               "slurm_job": status.get("slurm_job", ""),
                               "message": status.get("message", "")}
        if point.name in errors or row["status"] != "finished":
            row["message"] = (row["message"] or errors.get(point.name, "")).strip()
            row["log_tail"] = _log_tail(path, point.scene.solver)
        bed = path / "postProcessing" / "bed.csv"
        if bed.exists():
            last = list(csv.DictReader(open(bed)))[-1:]
            if last:
                row.update(angle_deg=last[0]["angle_deg"], max_solids=last[0]["max_solids"])
        final = final_indices(path)
        row.update({k: final[k] for k in ("lacey", "poole", "radial_segregation",
                                          "steady_state_time_s", "tau_s")})
        rows.append(row)
    return write_table(sweep.output / "results.csv", rows)


def write_comparison(sweep: Sweep, out=None) -> Path | None:
    """The finished cases' maps side by side, and the differences of every pair.

    Writes ``comparison/montage.png`` (a row per case in the sweep's order,
    a column per solid phase, one colour scale, the axis values in the
    panel titles) and ``comparison/pairs.csv`` (L1 and L2 of each solid's
    alpha and of the composition x for every pair, at each case's latest
    time: :func:`postprocess.compare.compare`). Returns the folder, or None
    while no case has finished.
    """
    from postprocess.compare import compare, montage
    from postprocess.io import CaseError, DrumCase

    done = [p for p in sweep.cases
            if case_status(sweep.output / p.name)["status"] in DONE]
    if not done:
        return None
    folder = sweep.output / "comparison"
    # each case's solids fractions read once for the montage and all its pairs
    cases = {p.name: DrumCase(sweep.output / p.name, keep=("alpha.",)) for p in done}
    try:
        montage(list(cases.values()), folder / "montage.png", label_keys=list(sweep.axes))
    except CaseError as err:
        print(f"sweep {sweep.spec_path.name}: no montage ({err})", file=out)
    rows = []
    for a, b in itertools.combinations(cases, 2):
        ta, tb = cases[a].times()[-1], cases[b].times()[-1]
        try:
            differences = compare(cases[a], cases[b], ta, tb)
        except CaseError as err:    # e.g. no shared solid phase
            print(f"sweep {sweep.spec_path.name}: {a} against {b} not compared ({err})", file=out)
            continue
        rows.extend({"case_a": a, "case_b": b, "time_a": ta, "time_b": tb, "field": d.field,
                     "l1": d.l1, "l2": d.l2, "on": d.on} for d in differences)
    if rows:
        write_table(folder / "pairs.csv", rows)
    return folder
