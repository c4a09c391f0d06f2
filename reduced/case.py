"""Reduced case folders: generation, a run to the steady state, OpenFOAM-readable time folders.

A reduced case is a folder like a full one: ``scene.json`` (written by
:func:`cases.generate.generate`), an ``Allrun`` (run, then ``drum-post
report``, ``indices`` and ``core``), ``system/controlDict``, and, once
run, ``constant/polyMesh`` (the output raster, :mod:`reduced.grid`) and
time folders with ``alpha.<phase>``, ``U.<phase>``, ``alpha.air`` and
``U.air``: what :class:`postprocess.io.DrumCase` reads. Each time folder
also keeps the solver's state (``reduced.npz``: ``c`` on the solver
raster's bed cells), from which a stopped run resumes.

The run writes ``postProcessing/run_status.json`` as :mod:`cases.run`
does (status, times, wall seconds, ``stopped_because`` "steady" or
"cap"), prints a progress line every second or so, and stops once the
steady test of :class:`SteadyWatch` holds, ``end_time`` being the cap.
The Lacey-index stop of the full runs (``stop_when_steady``,
``min_revolutions``) does not apply here.
"""

from __future__ import annotations

import json
import math
import os
import signal
import sys
import time
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from cases.scene import ROOT, Scene, SceneError
from postprocess.indices import BED_THRESHOLD
from reduced import closures
from reduced.grid import Raster, coarsen, drum_rasters, write_poly_mesh
from reduced.kinematics import (Kinematics, analytic, from_case, run_surface_angle,
                                segment_geometry)
from reduced.transport import Problem, raster_problem

#: steady-state checks per revolution
CHECKS_PER_REVOLUTION = 40
#: share of the half chord L taken as delta0 when the scene sets none
LAYER_FRACTION = 0.1

ALLRUN = """#!/bin/bash
# Allrun -- scene {scene}, the reduced model (reduced/, docs/reduced.md): no OpenFOAM needed.
#   ./Allrun          run (resumes; stops at the steady state, end_time the cap), post-process
#   ./Allrun -norun   post-process what is there
cd "${{0%/*}}" || exit 1
DRUM_ROOT="${{DRUM_ROOT:-{root}}}"
[ -x "$DRUM_ROOT/.venv/bin/python" ] && export PATH="$DRUM_ROOT/.venv/bin:$PATH"
export MPLBACKEND=Agg
set -e
if [ "$1" != "-norun" ]; then
    drum-case run .
fi
drum-post report . --no-maps
drum-post indices .
drum-post core .
"""

ALLCLEAN = """#!/bin/bash
# Allclean -- remove the results of the reduced case (keeps scene.json, Allrun, system/)
cd "${0%/*}" || exit 1
for d in [0-9]*; do [ -d "$d" ] && rm -rf "$d"; done
rm -rf constant postProcessing log.*
"""

CONTROL_DICT = """FoamFile {{ version 2.0; format ascii; class dictionary; location "system"; object controlDict; }}
// Written for readers of OpenFOAM cases (ParaView, foamlib); the reduced model
// (reduced/) does not read it: its parameters are in scene.json.
application     drumReduced;
startFrom       latestTime;
startTime       0;
stopAt          endTime;
endTime         {end_time};
deltaT          {write_interval};
writeControl    runTime;
writeInterval   {write_interval};
writeFormat     binary;
timePrecision   10;
"""


#: minimal fvSchemes and fvSolution, so that OpenFOAM's utilities (checkMesh,
#: foamToVTK, postProcess) open the case
FV_SCHEMES = """FoamFile { version 2.0; format ascii; class dictionary; location "system"; object fvSchemes; }
ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes { default none; }
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
"""
FV_SOLUTION = """FoamFile { version 2.0; format ascii; class dictionary; location "system"; object fvSolution; }
"""


@dataclass(frozen=True)
class Settings:
    """A scene's reduced-model parameters, resolved.

    Attributes
    ----------
    grains : Grains
        The small and large phases (by :func:`postprocess.mixing.small_and_large`'s rule).
    small, large : str
        Their phase names.
    s : float
        Segregation length S [m].
    a : float
        Diffusion coefficient A [-].
    angle_deg, layer_depth : float
        Free-surface angle [deg] and delta0 [m] of the analytic kinematics.
    notes : list of str
        Where a value came from, and fit ranges left.
    """

    grains: closures.Grains
    small: str
    large: str
    fraction_small: float
    s: float
    a: float
    angle_deg: float
    layer_depth: float
    notes: list[str] = field(default_factory=list)


def settings(scene: Scene) -> Settings:
    """Resolve the ``reduced_*`` parameters of a scene (see :class:`cases.scene.Scene`)."""
    if len(scene.phases) != 2:
        raise SceneError(f"parameter 'model' = 'reduced' needs two granular phases, the scene"
                         f" has {len(scene.phases)}")
    small, large = sorted(scene.phases, key=lambda p: (p.diameter, p.density))
    grains = closures.Grains(d_s=small.diameter, d_l=large.diameter, rho_s=small.density,
                             rho_l=large.density)
    notes = closures.fit_warnings(grains)
    if scene.reduced_segregation_length:
        s = scene.reduced_segregation_length
        notes.append(f"S = {s:.3g} m from the scene (reduced_segregation_length)")
    else:
        s = closures.segregation_length(grains)
        notes.append(f"S = {s:.3g} m from d_s (C_d ln(d_l/d_s) + C_rho ln(rho_s/rho_l))")
    if scene.reduced_angle:
        angle = scene.reduced_angle
    else:
        # the scene's friction at rest, mu(0) = sin(friction_angle): a surface
        # slope tan(beta) = mu(0) is where its flowing layer starts
        angle = math.degrees(math.atan(math.sin(math.radians(scene.friction_angle))))
        if scene.reduced_kinematics == "analytic":
            notes.append(f"angle {angle:.1f} deg = atan(sin(friction_angle))")
    _, half, _ = segment_geometry(scene.drum_radius, scene.bed_depth)
    if scene.reduced_layer_depth:
        delta0 = scene.reduced_layer_depth
    else:
        delta0 = LAYER_FRACTION * half
        notes.append(f"delta0 = {delta0 * 1e3:.1f} mm = {LAYER_FRACTION:g} L"
                     + ("" if scene.reduced_kinematics == "analytic" else
                        " (sets the solver's cell size only)"))
    return Settings(grains=grains, small=small.name, large=large.name,
                    fraction_small=small.fraction, s=s, a=scene.reduced_diffusion_coefficient,
                    angle_deg=angle, layer_depth=delta0, notes=notes)


def write_case(scene: Scene, case: Path) -> None:
    """Write a reduced case's own files (``Allrun``, ``Allclean``, ``system/controlDict``)."""
    settings(scene)     # refuse a scene the level cannot run, before writing
    case = Path(case)
    (case / "system").mkdir(parents=True, exist_ok=True)
    for name, text in (("Allrun", ALLRUN.format(scene=scene.name, root=ROOT)),
                       ("Allclean", ALLCLEAN)):
        (case / name).write_text(text)
        (case / name).chmod(0o755)
    (case / "system" / "fvSchemes").write_text(FV_SCHEMES)
    (case / "system" / "fvSolution").write_text(FV_SOLUTION)
    (case / "system" / "controlDict").write_text(CONTROL_DICT.format(
        end_time=scene.end_time, write_interval=scene.period / scene.reduced_writes_per_revolution))


# ---------------------------------------------------------------- the model
@dataclass(frozen=True)
class Model:
    """A reduced case's rasters, kinematics and transport problem."""

    output: Raster
    solver: Raster
    k: int
    kinematics: Kinematics
    problem: Problem
    cells: np.ndarray          # (n, 2): the (j, i) of each bed cell on the solver raster
    settings: Settings

    @cached_property
    def bed_geometry(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The bed cells' centres (n, 2) in the solver raster's frame, areas (n,) and ``phi`` (n,).

        Fixed for a model: the steady test (:func:`radial`) takes them from
        here rather than building them 40 times a revolution.
        """
        jj, ii = self.cells[:, 0], self.cells[:, 1]
        xs = self.solver.centres_1d
        centres = np.stack([xs[ii], xs[jj]], axis=1)
        return centres, np.full(len(jj), self.solver.cell_area), self.kinematics.phi[jj, ii]


def build(scene: Scene, case: Path | None = None) -> Model:
    """The model of a scene: rasters, kinematics (analytic or a run's) and the problem."""
    st = settings(scene)
    r = scene.drum_radius
    target = st.layer_depth / scene.reduced_cells_across_layer
    # the rasters turned with the free surface: the layer runs along their rows
    if scene.reduced_kinematics == "analytic":
        output, solver, k = drum_rasters(r, scene.cells, target, math.radians(st.angle_deg))
        kin = analytic(solver, r, scene.bed_depth, scene.omega, st.angle_deg, st.layer_depth,
                       scene.alpha_initial)
    else:
        source = Path(scene.reduced_kinematics_case)
        source = source if source.is_absolute() else ROOT / source
        try:
            angle = run_surface_angle(source, scene.reduced_kinematics_revolutions)
            output, solver, k = drum_rasters(r, scene.cells, target, math.radians(angle))
            kin = from_case(solver, source, scene.reduced_kinematics_revolutions)
        except ValueError as err:
            raise SceneError(str(err)) from None
    fx, fy = kin.face_fluxes()
    problem, cells = raster_problem(kin.active, solver.h, kin.phi, fx, fy, kin.shear_rate,
                                    kin.normal_local, st.s, st.a, st.grains.d_s,
                                    st.grains.d_l)
    return Model(output, solver, k, kin, problem, cells, st)


def initial_concentration(scene: Scene, model: Model) -> np.ndarray:
    """``c`` at t = 0 on the bed cells: the small phase's share everywhere ("mixed"), or layered.

    "layered": the phases stacked from the drum's bottom in table order,
    each up to its :meth:`cases.scene.Scene.layer_depths` (depths of the
    flat bed at rest, applied to the bed as the kinematics tilt it).
    """
    n = len(model.problem.cap)
    if scene.initial_state == "mixed":
        return np.full(n, model.settings.fraction_small)
    xs = model.solver.centres_1d
    y = model.solver.world(xs[model.cells[:, 1]], xs[model.cells[:, 0]])[1] + scene.drum_radius
    tops = scene.layer_depths()
    c = np.zeros(n)
    bottom = 0.0
    for phase, top in zip(scene.phases, tops):
        if phase.name == model.settings.small:
            c[(y >= bottom) & (y < top)] = 1.0
        bottom = top
    if phase.name == model.settings.small:
        c[y >= bottom] = 1.0
    return c


def bed_fields(model: Model, c: np.ndarray) -> dict[str, np.ndarray]:
    """The output fields of a state: ``alpha.*`` (n_out,) and ``U.*`` (n_out, 3)."""
    st, kin = model.settings, model.kinematics
    n = model.solver.nx
    jj, ii = model.cells[:, 0], model.cells[:, 1]
    cf = np.zeros((n, n))
    # the state may stray below 0 or above 1 by round-off (1e-17); the
    # written fractions do not
    cf[jj, ii] = np.clip(c, 0.0, 1.0)
    phi = kin.phi
    u = kin.world_velocity()
    w = closures.segregation_velocity(cf, kin.shear_rate, st.s)     # the fines', into the bed
    normal = kin.normal
    u_s = u - (w[..., None] * normal)
    # the large grains carry the fines' segregation flux back: c w_s + (1 - c) w_l = 0
    u_l = u + ((w * cf / np.where(cf < 1, 1 - cf, 1.0))[..., None] * normal)
    inside = model.output.inside
    out: dict[str, np.ndarray] = {}
    for name, share, vel in ((st.small, cf, u_s), (st.large, 1 - cf, u_l)):
        alpha = np.where(kin.active, phi * share, 0.0)
        a_out = coarsen(alpha, model.k)[inside]
        flux = coarsen(alpha[..., None] * vel, model.k)[inside]
        velocity = np.zeros((len(a_out), 3))
        velocity[:, :2] = flux / np.where(a_out > 1e-12, a_out, 1.0)[:, None]
        out[f"alpha.{name}"] = a_out
        out[f"U.{name}"] = velocity
    out["alpha.air"] = 1.0 - out[f"alpha.{st.small}"] - out[f"alpha.{st.large}"]
    return out


def write_time(case: Path, t: float, model: Model, c: np.ndarray, steps: int) -> Path:
    """Write a time folder: the output fields and the solver state (``reduced.npz``)."""
    folder = Path(case) / time_name(t)
    partial = folder.with_name(folder.name + ".writing")
    partial.mkdir(parents=True, exist_ok=True)
    for name, values in bed_fields(model, c).items():
        write_field(partial / name, values, folder.name)
    write_field(partial / "U.air", np.zeros(3), folder.name)
    np.savez(partial / "reduced.npz", c=c, t=t, steps=steps)
    if folder.exists():
        import shutil

        shutil.rmtree(folder)
    partial.rename(folder)      # a time appears whole, or not at all
    return folder


_PATCHES = ("\nboundaryField\n{\n    wall\n    {\n        type zeroGradient;\n    }\n"
            "    front\n    {\n        type empty;\n    }\n    back\n    {\n"
            "        type empty;\n    }\n}\n")


def write_field(path: Path, values: np.ndarray, location: str) -> None:
    """A volScalarField (n,) or volVectorField (n, 3), or a uniform vector (3,), in binary.

    Written directly (OpenFOAM's binary list: ``N(`` then the raw doubles):
    foamlib takes a tenth of a second a field, this a millisecond; foamlib
    reads it back (:class:`postprocess.io.DrumCase`).
    """
    values = np.asarray(values, dtype="<f8")
    vector = values.ndim == 2 or values.shape == (3,)
    cls, kind = ("volVectorField", "vector") if vector else ("volScalarField", "scalar")
    dims = "[0 1 -1 0 0 0 0]" if vector else "[0 0 0 0 0 0 0]"
    head = (f'FoamFile\n{{\n    version 2.0;\n    format binary;\n'
            f'    arch "LSB;label=32;scalar=64";\n    class {cls};\n'
            f'    location "{location}";\n    object {path.name};\n}}\n\n'
            f"dimensions {dims};\n\n")
    with open(path, "wb") as fh:
        fh.write(head.encode())
        if values.ndim == 1 and vector:
            fh.write(f"internalField uniform ({values[0]:g} {values[1]:g} {values[2]:g});\n"
                     .encode())
        else:
            fh.write(f"internalField nonuniform List<{kind}> {len(values)}(".encode())
            fh.write(np.ascontiguousarray(values).tobytes())
            fh.write(b");\n")
        fh.write(_PATCHES.encode())


def time_name(t: float) -> str:
    """A time folder's name, as OpenFOAM writes it (``7.5``, ``15``, ``22.5``)."""
    return f"{t:.10g}"


# ------------------------------------------------------------ steady state
def intensity(problem: Problem, c: np.ndarray) -> float:
    """The intensity of segregation ``sqrt(<(c - <c>)^2> / (<c> (1 - <c>)))``: 0 mixed, 1 segregated.

    Means over the bed weighted by solids volume (Danckwerts 1952).
    """
    w = problem.cap / problem.cap.sum()
    mean = float(np.sum(w * c))
    if not 0 < mean < 1:
        return math.nan
    return math.sqrt(max(float(np.sum(w * (c - mean) ** 2)), 0.0) / (mean * (1 - mean)))


def radial(model: Model, c: np.ndarray) -> float:
    """The radial index about the bed's centroid (:func:`postprocess.core.radial_index`).

    Where every cell is bed (total solids above the bed threshold, as in the
    analytic kinematics), the centroid and the index are computed here with
    ``postprocess.core``'s own arithmetic, to the last bit (a test checks
    it), without its inner and outer shares, which the steady test does not
    use: that halves the cost of a check, 40 of which a revolution takes,
    and keeps ``drum-case run`` from importing the plotting modules. Else
    ``postprocess.core`` computes it.
    """
    centres, area, phi = model.bed_geometry
    a_s, a_l = phi * c, phi * (1 - c)
    total = a_s + a_l
    if not bool(np.all(total > BED_THRESHOLD)):
        from postprocess.core import bed_centroid, radial_index

        try:
            centre = bed_centroid(a_s, a_l, centres, area)
            return radial_index(a_s, a_l, centres, area, centre).radial_index
        except Exception:       # one phase only: no index
            return math.nan
    # postprocess.core.bed_centroid
    w = total * area
    x, y = (w[:, None] * centres).sum(axis=0) / w.sum()
    # postprocess.core.radial_index
    vs, vl = a_s * area, a_l * area
    if vs.sum() <= 0 or vl.sum() <= 0:     # one phase only: no index
        return math.nan
    d = np.hypot(*(centres - np.array([float(x), float(y)])).T)
    r_s, r_l = float((vs * d).sum() / vs.sum()), float((vl * d).sum() / vl.sum())
    r_all = float(((vs + vl) * d).sum() / (vs + vl).sum())
    return (r_l - r_s) / r_all if r_all > 0 else math.nan


class SteadyWatch:
    """Steady once each watched index has stayed within ``tol`` over the last revolution.

    The indices: the intensity of segregation and the radial index
    (:func:`intensity`, :func:`radial`), checked :data:`CHECKS_PER_REVOLUTION`
    times a revolution. ``tol`` 0 never calls a state steady.
    """

    def __init__(self, period: float, tol: float, start: float = 0.0):
        self.period, self.tol, self.start = period, tol, start
        self.history: list[tuple[float, float, float]] = []

    def add(self, t: float, *values: float) -> None:
        self.history.append((t, *values))

    def steady(self) -> bool:
        if self.tol <= 0 or not self.history:
            return False
        t = self.history[-1][0]
        if t < self.start + self.period - 1e-9:
            return False
        window = np.array([h[1:] for h in self.history if h[0] >= t - self.period - 1e-9])
        if not np.isfinite(window).all():
            return False
        return bool(np.all(np.ptp(window, axis=0) <= self.tol))


# ------------------------------------------------------------------- a run
def _latest_state(case: Path) -> tuple[float, np.ndarray, int] | None:
    best = None
    for child in Path(case).iterdir():
        try:
            t = float(child.name)
        except ValueError:
            continue
        if (child / "reduced.npz").is_file() and (best is None or t > best[0]):
            best = (t, child)
    if best is None:
        return None
    data = np.load(best[1] / "reduced.npz")
    return float(data["t"]), np.array(data["c"]), int(data["steps"])


def _status(case: Path, **values: Any) -> None:
    path = Path(case) / "postProcessing" / "run_status.json"
    path.parent.mkdir(exist_ok=True)
    record = json.loads(path.read_text()) if path.exists() else {}
    record.update(values)
    path.write_text(json.dumps(record, indent=2, default=float) + "\n")


def run_reduced(case: Path, scene: Scene, resume: bool = True, end_time: float | None = None,
                out: TextIO = sys.stdout, progress_every: float = 1.0) -> int:
    """Run (or resume) a reduced case to its steady state or its cap; 0 on success.

    Parameters
    ----------
    case : Path
        A case generated with ``model = "reduced"``.
    scene : Scene
        Its scene (:func:`cases.generate.read_scene` of the case).
    resume : bool
        Continue from the newest written state (default), else start at 0.
    end_time : float, optional
        The cap [s] instead of the scene's ``end_time``.
    progress_every : float
        Wall seconds between progress lines.
    """
    case = Path(case).resolve()
    if scene.model != "reduced":
        raise SceneError(f"{case}: parameter 'model' is {scene.model!r}, not 'reduced'")
    wall0 = time.monotonic()
    model = build(scene, case)
    problem = model.problem
    if not (case / "constant" / "polyMesh" / "owner").exists():
        write_poly_mesh(model.output, case)
    cap_time = scene.end_time if end_time is None else end_time
    period = scene.period
    state = _latest_state(case) if resume else None
    if state is not None and len(state[1]) != len(problem.cap):
        print(f"{case.name}: the written state does not fit the model (changed scene?);"
              " starting again from t = 0", file=out)
        state = None
    previous = json.loads((case / "postProcessing" / "run_status.json").read_text()) \
        if resume and (case / "postProcessing" / "run_status.json").exists() else {}
    if state is None:
        t, c, steps = 0.0, initial_concentration(scene, model), 0
        write_time(case, 0.0, model, c, 0)
    else:
        t, c, steps = state
        done = previous.get("status") == "finished" and abs(previous.get("sim_time", -1) - t) < 1e-9
        if done and (previous.get("stopped_because") == "steady"
                     or (previous.get("stopped_because") == "cap" and t >= cap_time - 1e-9)):
            print(f"{case.name}: already {previous['stopped_because']} at t = {t:g} s"
                  " (run with --no-resume to start again)", file=out)
            return 0
    fines0 = problem.fines(initial_concentration(scene, model))
    dt_max = problem.stable_dt(scene.reduced_cfl)
    writes = scene.reduced_writes_per_revolution
    write_every = period / writes
    checks_per_write = max(1, round(CHECKS_PER_REVOLUTION / writes))
    check_every = write_every / checks_per_write
    watch = SteadyWatch(period, scene.reduced_steady_tol, start=t)
    watch.add(t, intensity(problem, c), radial(model, c))
    kin = model.kinematics
    print(f"{case.name}: reduced model, kinematics {kin.source}, angle {kin.angle_deg:.1f} deg,"
          f" {len(problem.cap)} bed cells of {model.solver.h * 1e3:.2f} mm"
          f" (output {model.output.nx}^2 raster, {int(model.output.inside.sum())} cells),"
          f" dt {dt_max:.3g} s; from t = {t:g} s to the steady state or {cap_time:g} s"
          f" ({cap_time / period:.2f} rev)", file=out, flush=True)
    for note in model.settings.notes:
        print(f"  note: {note}", file=out)
    _status(case, status="running", solver="reduced", model="reduced", start_time=t,
            sim_time=t, end_time=cap_time, period=period, pid=os.getpid(),
            steps_total=steps, message="", stopped_because=None,
            wall_seconds_total=float(previous.get("wall_seconds_total", 0.0)) if state else 0.0)
    stop = {"signal": False}

    def _stop(signum, _frame):
        stop["signal"] = True

    handlers = {sig: signal.signal(sig, _stop) for sig in (signal.SIGTERM, signal.SIGINT,
                                                           signal.SIGHUP)}
    solver_wall, last_print, because = 0.0, 0.0, "cap"
    try:
        k = round(t / check_every)
        while t < cap_time - 1e-9:
            if stop["signal"]:
                because = "signal"
                break
            target = min((k + 1) * check_every, cap_time)
            n = max(1, math.ceil((target - t) / dt_max - 1e-9))
            tic = time.monotonic()
            c = problem.advance(c, (target - t) / n, n)
            solver_wall += time.monotonic() - tic
            t, steps, k = target, steps + n, k + 1
            watch.add(t, intensity(problem, c), radial(model, c))
            on_grid = abs(t / write_every - round(t / write_every)) < 1e-6
            if on_grid:
                write_time(case, t, model, c, steps)
            now = time.monotonic()
            if now - last_print >= progress_every:
                last_print = now
                _progress(out, t, period, dt_max, steps, now - wall0, cap_time, watch,
                          problem.fines(c) / fines0 - 1)
            if watch.steady():
                because = "steady"
                break
        if not (case / time_name(t)).is_dir():
            write_time(case, t, model, c, steps)
    finally:
        for sig, handler in handlers.items():
            signal.signal(sig, handler)
    wall = time.monotonic() - wall0
    drift = problem.fines(c) / fines0 - 1
    _progress(out, t, period, dt_max, steps, wall, cap_time, watch, drift)
    status = "interrupted" if because == "signal" else "finished"
    steady_time = max(t - period, 0.0) if because == "steady" else math.nan
    message = {"steady": f"indices steady within {scene.reduced_steady_tol:g} over the"
                         f" revolution to t = {t:g} s",
               "cap": f"cap of {cap_time:g} s reached; indices not yet steady",
               "signal": f"stopped by a signal at t = {t:g} s (time written)"}[because]
    _status(case, status=status, sim_time=t, steps=steps, steps_total=steps,
            wall_seconds=wall, solver_wall_seconds=solver_wall,
            wall_seconds_total=float(previous.get("wall_seconds_total", 0.0) if state else 0.0)
            + wall, sim_seconds_total=t, revolutions=t / period, message=message,
            stopped_because=None if because == "signal" else because,
            steady_state_time_s=steady_time, fines_drift=drift, pid=0)
    print(f"{case.name}: {message}; {wall:.1f} wall s ({solver_wall:.1f} in the solver),"
          f" fines kept to {abs(drift):.1e}", file=out, flush=True)
    return 1 if because == "signal" else 0


def _progress(out: TextIO, t: float, period: float, dt: float, steps: int, wall: float,
              cap: float, watch: SteadyWatch, drift: float) -> None:
    _, seg, rad = watch.history[-1]
    rate = wall / max(t, 1e-12) * period
    print(f"  t = {t:9.3f} s  rev {t / period:6.3f}  dt = {dt:.2e} s  steps {steps:7d}"
          f"  wall {wall:6.1f} s  {rate:6.1f} s/rev  cap in {max(cap - t, 0) / period:5.2f} rev"
          f"  intensity {seg:.4f}  radial {rad:+.4f}  fines drift {drift:+.1e}",
          file=out, flush=True)


# ------------------------------------------------- the Allrun, in a process
def post_process(case: Path, out: TextIO = sys.stdout, figures: bool = True) -> None:
    """The post-processing of a reduced case's ``Allrun``, in this process.

    What its ``drum-post report . --no-maps``, ``drum-post indices .`` and
    ``drum-post core .`` write (``bed.csv``, ``bed.png``, ``indices.*``,
    ``core*``, the ``c`` map), with those commands' parameters, from one
    :class:`postprocess.io.DrumCase` that keeps the fields it reads: the
    mesh is read once and each field of a time once, where the three
    commands read them three times, and no Python starts three times.
    ``tests/test_reduced.py`` checks that both write the same tables.

    ``figures`` False writes the tables alone (``bed.csv``, ``indices.csv``,
    ``indices_summary.json``, ``core.csv``, ``core_revolutions.csv``,
    ``core_summary.json``), not ``bed.png``, ``indices.png`` and the map:
    drawing them costs four times what measuring does on the sweep's mesh.
    ``CASE/Allrun -norun`` draws them afterwards.
    """
    from postprocess.core import Centre, core_map, core_report, summary_lines
    from postprocess.indices import WINDOW
    from postprocess.io import DrumCase
    from postprocess.mixing import Sampling, mixing_report, summary_line
    from postprocess.report import report

    drum = DrumCase(case, keep=("alpha.", "U."))
    rows = report(drum, map_every=0.5, maps=False, out=out, figures=figures)
    print(f"{case}: {len(rows)} times -> postProcessing/bed.csv" + (", bed.png" if figures
                                                                    else ""), file=out)
    sampling = Sampling(window=WINDOW, threshold=BED_THRESHOLD)
    print(sampling.describe(), file=out)
    print(summary_line(mixing_report(drum, sampling, None, tol=0.01, out=out,
                                     average_revolutions=1.0, figures=figures)), file=out)
    summary = core_report(drum, BED_THRESHOLD, 1.0, None, out=out)
    print("\n".join(summary_lines(summary)), file=out, flush=True)
    if figures:
        c = summary["circulation_centre"]
        centre = Centre("circulation", c["x"], c["y"], c["speed_over_omega_R"]) if c else None
        print(core_map(drum, threshold=BED_THRESHOLD, circulation=centre), file=out, flush=True)


def run_and_post_process(case: Path, scene: Scene, figures: bool = True) -> str | None:
    """What a reduced case's ``Allrun`` does, in this process: None, or what went wrong.

    :func:`run_reduced` (its lines to ``CASE/log.drum-case``, as ``drum-case
    run`` writes them), then :func:`post_process` (to ``CASE/log.drum-post``;
    ``figures`` as there) unless the run was stopped by a signal.
    """
    case = Path(case)
    try:
        with open(case / "log.drum-case", "a") as log:
            code = run_reduced(case, scene, out=log)
        if code != 0:
            return "interrupted: stopped by a signal at its written time"
        with open(case / "log.drum-post", "w") as log:
            post_process(case, out=log, figures=figures)
    except Exception as err:    # recorded; the batch goes on
        record = case / "postProcessing" / "run_status.json"
        if record.exists() and json.loads(record.read_text()).get("status") == "running":
            _status(case, status="failed", message=f"{type(err).__name__}: {err}", pid=0)
        return f"{type(err).__name__}: {err}"
    return None


def _worker_init() -> None:
    # a worker stops only inside run_reduced, whose handlers write the time
    # it has reached; a signal between runs must not cut a post-processing short
    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        signal.signal(sig, signal.SIG_IGN)


def run_cases(cases: list[tuple[Path, Scene]], max_parallel: int = 1,
              out: TextIO | None = None, figures: bool = True) -> dict[str, str]:
    """Run reduced cases as their ``Allrun`` would, ``max_parallel`` at once, in Python.

    The sweep's runner for ``model = "reduced"`` (:func:`cases.sweep.run_sweep`):
    one case at a time in this process, or ``max_parallel`` worker
    processes, each of which imports the suite and loads the compiled
    kernel once for all its cases, where a case's ``Allrun`` starts Python
    four times. A failed case is recorded and the others go on. A stop
    signal (SIGTERM, SIGINT, SIGHUP) starts no other case: a running one
    writes the time it has reached and stops (its ``drum-case run`` would),
    and one being post-processed is finished first. A line per case goes
    to ``out``; ``figures`` as in :func:`post_process`.

    Returns
    -------
    dict
        Case folder name -> error text, for the cases that failed, were
        stopped, or were not started (:data:`cases.batch.NOT_STARTED`).
    """
    from cases.batch import NOT_STARTED
    from postprocess.io import live_driver_pid

    errors: dict[str, str] = {}
    stopping = {"now": False}
    running: set[Path] = set()

    def stop(signum, _frame) -> None:
        stopping["now"] = True
        for case in list(running):      # the workers' runs, as cases.batch does
            pid = live_driver_pid(case)
            if pid is not None and pid != os.getpid():
                try:
                    os.kill(pid, signal.SIGTERM)
                except OSError:         # it has just ended
                    pass

    def done(case: Path, error: str | None, wall: float) -> None:
        if error is not None:
            errors[case.name] = error
        record = case / "postProcessing" / "run_status.json"
        status = json.loads(record.read_text()) if record.exists() else {}
        if status.get("status") == "interrupted":   # its run caught the signal
            stopping["now"] = True
        if out is not None:
            print(f"{case.name}: {error or status.get('message', 'done')}"
                  f" ({float(status.get('wall_seconds') or math.nan):.1f} s run,"
                  f" {wall:.1f} s with its post-processing)", file=out, flush=True)

    handlers = {sig: signal.signal(sig, stop) for sig in (signal.SIGTERM, signal.SIGINT,
                                                          signal.SIGHUP)}
    try:
        if max_parallel <= 1 or len(cases) <= 1:
            for case, scene in cases:
                if stopping["now"]:
                    errors[Path(case).name] = NOT_STARTED
                    continue
                tic = time.monotonic()
                done(Path(case), run_and_post_process(case, scene, figures),
                     time.monotonic() - tic)
        else:
            import concurrent.futures
            import multiprocessing

            with concurrent.futures.ProcessPoolExecutor(
                    max_workers=min(max_parallel, len(cases)), initializer=_worker_init,
                    mp_context=multiprocessing.get_context("fork")) as pool:
                futures = {}
                queue = [(Path(c), s) for c, s in cases]
                while queue or futures:
                    while queue and len(futures) < max_parallel and not stopping["now"]:
                        case, scene = queue.pop(0)
                        running.add(case)
                        futures[pool.submit(run_and_post_process, case, scene, figures)] = (
                            case, time.monotonic())
                    if stopping["now"]:
                        for case, _ in queue:
                            errors[case.name] = NOT_STARTED
                        queue = []
                    if not futures:
                        break
                    finished, _ = concurrent.futures.wait(
                        futures, timeout=0.5, return_when=concurrent.futures.FIRST_COMPLETED)
                    for future in finished:
                        case, tic = futures.pop(future)
                        running.discard(case)
                        try:
                            error = future.result()
                        except Exception as err:    # a worker that died
                            error = f"{type(err).__name__}: {err}"
                        done(case, error, time.monotonic() - tic)
    finally:
        for sig, handler in handlers.items():
            signal.signal(sig, handler)
    return errors
