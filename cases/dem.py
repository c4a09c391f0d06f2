"""DEM reference runs of a scene (``solver = "lammps"``): the case, the fill, the run.

A DEM case holds the LAMMPS input ``in.drum`` (from
``cases/template/lammps/in.drum``), the random mixed fill ``data.fill`` (bed
grains and the ring of wall grains), an ``Allrun``/``Allclean``, the gmsh
script of the same drum (the mesh the coarse-grained fields live on,
:mod:`postprocess.coarse_grain`) and ``scene.json``.

The grains (:func:`cases.scene.dem_grain_counts`) hold the continuum scene's
solids volume in a slab periodic along the axis. Contacts are Hertz-Mindlin
(LAMMPS ``pair granular``: ``hertz/material`` E, e, nu; ``tangential
mindlin``; ``damping tsuji``, in which the damping is set by the normal
restitution e). The step is ``dem_time_step_fraction`` of the Hertz contact
time of two small grains meeting at the free-fall speed over the drum's
diameter, sqrt(2 g D), the fastest impact in a rolling drum (the contact
time falls as v^-1/5)::

    t_c = 2.87 (m*^2 / (R* E*^2 v))^(1/5),   1/E* = 2 (1 - nu^2) / E

(Hertz 1882; Johnson, Contact Mechanics, Cambridge University Press 1985,
section 11.4), with m* and R* the reduced mass and radius.

Restitution. LAMMPS's ``damping tsuji`` sets the normal damping
eta_n = alpha(e) sqrt(m* k_n a), k_n = 4/3 E*, a = sqrt(R* delta), with
Tsuji's polynomial alpha(e) = 1.2728 - 4.2783 e + 11.087 e^2 - 22.348 e^3
+ 27.467 e^4 - 18.022 e^5 + 4.8218 e^6 (Tsuji, Tanaka & Ishida, Powder
Technology 71, 1992; LAMMPS pair granular docs). With this Hertz force the
collision's restitution is not e (0.928 for e = 0.9), though it is the same
at every impact speed (the equation m* x'' = -k_n sqrt(R*) x^3/2 - eta_n x'
scales to one with alpha alone). :func:`tsuji_input` integrates that
equation and returns the e to give LAMMPS for the scene's restitution.

:func:`run_dem` runs LAMMPS with progress, resumes from the newest restart
file and stops on a signal by creating ``STOP`` (LAMMPS then writes a
restart and ends); it is what ``drum-case run`` calls for a DEM case.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from cases.scene import Scene, SceneError, dem_grain_counts, dem_slab_depth

TEMPLATE = Path(__file__).resolve().parent / "template" / "lammps"
#: the wall grains' density over the heaviest bed grain's: a wall grain then
#: counts as infinitely heavy in a contact's reduced mass (it moves with the
#: drum, fix move, whatever the forces)
WALL_DENSITY_FACTOR = 1000.0
#: thermo output every this many steps
THERMO_EVERY = 1000
LAMMPS = "lmp"


@dataclass(frozen=True)
class DemSteps:
    """A DEM scene's step and its step counts (all from the scene)."""

    dt: float              # time step [s]
    contact_time: float    # shortest Hertz contact time [s]
    impact_speed: float    # the impact speed it is taken at [m/s]
    n_dump: int            # steps between dumps
    n_write: int           # steps between restart files (a multiple of n_dump)
    n_settle: int          # settling steps (a multiple of n_write)
    n_end: int             # last step (n_settle + a multiple of n_write)

    @property
    def ratio(self) -> float:
        """Step over contact time."""
        return self.dt / self.contact_time

    def rotation_time(self, step: int) -> float:
        """Time since the drum started turning at a step [s] (negative while settling)."""
        return (step - self.n_settle) * self.dt


def hertz_contact_time(d1: float, rho1: float, d2: float, rho2: float, youngs: float,
                       poisson: float, speed: float) -> float:
    """Duration of an elastic Hertz impact of two spheres [s].

    t_c = 2.87 (m*^2 / (R* E*^2 v))^(1/5) (Johnson 1985, section 11.4), with
    1/m* = 1/m1 + 1/m2, 1/R* = 1/R1 + 1/R2 and, for one material,
    E* = E / (2 (1 - nu^2)). ``rho2`` infinite: a wall grain (m* = m1).
    """
    m1 = rho1 * math.pi * d1**3 / 6
    m2 = rho2 * math.pi * d2**3 / 6
    m_red = m1 if math.isinf(m2) else m1 * m2 / (m1 + m2)
    r_red = 0.5 * d1 * d2 / (d1 + d2)
    e_red = youngs / (2.0 * (1.0 - poisson**2))
    return 2.87 * (m_red**2 / (r_red * e_red**2 * speed)) ** 0.2


def tsuji_alpha(e: float) -> float:
    """Tsuji et al.'s (1992) damping factor alpha(e), as LAMMPS's ``damping tsuji``."""
    return (1.2728 - 4.2783 * e + 11.087 * e**2 - 22.348 * e**3 + 27.467 * e**4
            - 18.022 * e**5 + 4.8218 * e**6)


def hertz_restitution(alpha: float) -> float:
    """Restitution of a Hertz impact with damping alpha sqrt(m k) x^1/4 x'.

    Integrates x'' = -x^3/2 - alpha x^1/4 x' (units m* = k = v0 = 1) from
    x = 0, x' = 1 until x returns to 0 (no clamping of an attractive force
    at the end, as LAMMPS); the restitution is -x' then.
    """
    from scipy.integrate import solve_ivp

    def rhs(_t, y):
        x = max(y[0], 0.0)
        return [y[1], -x**1.5 - alpha * x**0.25 * y[1]]

    def leaves(_t, y):
        return y[0]
    leaves.terminal, leaves.direction = True, -1
    sol = solve_ivp(rhs, [0.0, 100.0], [0.0, 1.0], events=leaves, rtol=1e-10, atol=1e-12,
                    first_step=1e-6, max_step=1e-2)
    return float(-sol.y_events[0][0][1])


@functools.lru_cache(maxsize=None)
def tsuji_input(restitution: float) -> float:
    """The e to give ``damping tsuji`` for a Hertz collision of this restitution.

    Bisection on alpha (restitution falls with it), then on Tsuji's
    polynomial (alpha falls with e on (0, 1]).
    """
    if restitution >= 1.0:
        return 1.0
    lo, hi = 0.0, 2.0
    for _ in range(36):          # alpha to 3e-11
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if hertz_restitution(mid) > restitution else (lo, mid)
    alpha = 0.5 * (lo + hi)
    lo, hi = 0.01, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if tsuji_alpha(mid) > alpha else (lo, mid)
    return 0.5 * (lo + hi)


def dem_steps(scene: Scene) -> DemSteps:
    """The step (a fraction of the shortest contact time) and the step counts."""
    speed = math.sqrt(2.0 * scene.gravity * scene.drum_diameter)
    grains = [(p.diameter, p.density) for p in scene.phases]
    wall = (wall_diameter(scene), math.inf)
    pairs = [(a, b) for i, a in enumerate(grains) for b in grains[i:]] + [(a, wall) for a in grains]
    t_c = min(hertz_contact_time(a[0], a[1], b[0], b[1], scene.dem_youngs_modulus,
                                 scene.dem_poisson, speed) for a, b in pairs)
    dt = scene.dem_time_step_fraction * t_c
    n_dump = max(1, round(scene.dem_dump_interval / dt))
    n_write = n_dump * max(1, round(scene.write_interval / (n_dump * dt)))
    # settling and end: whole numbers of write intervals (restarts and dumps
    # fall on multiples of n_write from step 0, so on the rotation's grid too)
    n_settle = n_write * max(1, round(scene.dem_settle_time / (n_write * dt)))
    n_end = n_settle + n_write * max(1, round(scene.end_time / (n_write * dt)))
    return DemSteps(dt=dt, contact_time=t_c, impact_speed=speed, n_dump=n_dump,
                    n_write=n_write, n_settle=n_settle, n_end=n_end)


def wall_diameter(scene: Scene) -> float:
    """Diameter of the wall grains: the large grains', fitted to a whole number across the slab."""
    return dem_slab_depth(scene) / wall_rows(scene)


def wall_rows(scene: Scene) -> int:
    """Rows of wall grains across the slab."""
    d_large = max(p.diameter for p in scene.phases)
    return max(1, math.ceil(dem_slab_depth(scene) / d_large - 1e-9))


def wall_count_around(scene: Scene) -> int:
    """Wall grains in one row around the drum (as many as fit without overlap)."""
    d_w = wall_diameter(scene)
    return int(math.floor(2 * math.pi * (scene.drum_radius + 0.5 * d_w) / d_w))


def wall_grains(scene: Scene) -> np.ndarray:
    """Centres (n, 3) of the wall grains: rows around a circle of radius R + d_w / 2.

    Their inner tips lie on the drum's radius R; along the axis the rows
    touch, around the drum they are as close as a whole number allows.
    """
    d_w = wall_diameter(scene)
    r_c = scene.drum_radius + 0.5 * d_w
    n_theta = wall_count_around(scene)
    theta = 2 * math.pi * np.arange(n_theta) / n_theta
    z = d_w * (np.arange(wall_rows(scene)) + 0.5)
    tt, zz = np.meshgrid(theta, z, indexing="ij")
    return np.column_stack([r_c * np.cos(tt.ravel()), r_c * np.sin(tt.ravel()), zz.ravel()])


def random_fill(scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """A random mixed fill of the drum: centres (n, 3) and phase indices (n,).

    Random sequential addition without overlaps over the whole drum's
    cross-section (the bed's solids take about a fifth of it), large grains
    first; the grains then settle under gravity in LAMMPS. The seed is
    ``dem_seed``.
    """
    rng = np.random.default_rng(scene.dem_seed)
    counts = dem_grain_counts(scene)
    depth = dem_slab_depth(scene)
    order = sorted(range(len(scene.phases)), key=lambda i: -scene.phases[i].diameter)
    d_max = max(p.diameter for p in scene.phases)
    cell = d_max
    grid: dict[tuple[int, int, int], list[int]] = {}
    nz = max(1, int(depth // cell))
    centres: list[np.ndarray] = []
    radii: list[float] = []
    kinds: list[int] = []
    for k in order:
        r = 0.5 * scene.phases[k].diameter
        r_max = scene.drum_radius - r - 1e-4
        placed, tries = 0, 0
        while placed < counts[k]:
            tries += 1
            if tries > 200 * counts[k] + 10000:
                raise SceneError(f"scene '{scene.name}': cannot place {counts[k]} grains of"
                                 f" {scene.phases[k].name} in the drum without overlaps")
            rho, phi = r_max * math.sqrt(rng.random()), 2 * math.pi * rng.random()
            p = np.array([rho * math.cos(phi), rho * math.sin(phi), depth * rng.random()])
            key = (int(p[0] // cell), int(p[1] // cell), int(p[2] // cell) % nz)
            ok = True
            for dx in (-1, 0, 1):
                for dy in (-1, 0, 1):
                    for dz in (-1, 0, 1):
                        for j in grid.get((key[0] + dx, key[1] + dy, (key[2] + dz) % nz), ()):
                            d = centres[j] - p
                            d[2] -= depth * round(d[2] / depth)      # periodic along z
                            if d @ d < (r + radii[j]) ** 2:
                                ok = False
                                break
                        if not ok:
                            break
                    if not ok:
                        break
                if not ok:
                    break
            if not ok:
                continue
            grid.setdefault(key, []).append(len(centres))
            centres.append(p)
            radii.append(r)
            kinds.append(k)
            placed += 1
    return np.array(centres), np.array(kinds, dtype=int)


def write_data(scene: Scene, path: Path) -> tuple[int, int]:
    """Write the LAMMPS data file of the fill: (bed grains, wall grains)."""
    centres, kinds = random_fill(scene)
    wall = wall_grains(scene)
    n_types = len(scene.phases) + 1
    d_w = wall_diameter(scene)
    rho_w = WALL_DENSITY_FACTOR * max(p.density for p in scene.phases)
    half = scene.drum_radius + 2.5 * d_w
    lines = [f"LAMMPS data file: random mixed fill of scene {scene.name} (cases/dem.py)", "",
             f"{len(centres) + len(wall)} atoms", f"{n_types} atom types", "",
             f"{-half:.9g} {half:.9g} xlo xhi", f"{-half:.9g} {half:.9g} ylo yhi",
             f"0 {dem_slab_depth(scene):.9g} zlo zhi", "", "Atoms # sphere", ""]
    atom = 0
    for p, k in zip(centres, kinds):
        atom += 1
        ph = scene.phases[k]
        lines.append(f"{atom} {k + 1} {ph.diameter:.9g} {ph.density:.9g}"
                     f" {p[0]:.9g} {p[1]:.9g} {p[2]:.9g}")
    for p in wall:
        atom += 1
        lines.append(f"{atom} {n_types} {d_w:.9g} {rho_w:.9g} {p[0]:.9g} {p[1]:.9g} {p[2]:.9g}")
    Path(path).write_text("\n".join(lines) + "\n")
    return len(centres), len(wall)


def backstop(scene: Scene) -> str:
    """in.drum's smooth wall behind the wall grains, where a small grain could pass them.

    Four touching wall grains leave a hole of (sqrt 2 - 1) d_w (a little
    more, for the spacing around the drum); a grain larger than 1.1 times
    that cannot pass, and the wall (a region test on every grain at every
    step) is left out.
    """
    d_w = wall_diameter(scene)
    spacing = 2 * math.pi * (scene.drum_radius + 0.5 * d_w) / wall_count_around(scene)
    hole = math.hypot(spacing, d_w) - d_w
    if min(p.diameter for p in scene.phases) > 1.1 * hole:
        return (f"# no smooth wall behind the wall grains: their holes ({hole * 1e3:.3g} mm)"
                " hold the smallest grains")
    return "\n".join([
        "# the smooth wall behind the wall grains (small grains could pass between them),",
        "# turning with them once the drum turns",
        "variable        theta equal v_omega*(step>v_n_settle)*(step-v_n_settle)*v_dt_step",
        f"region          backstop cylinder z 0 0 {scene.drum_radius + 0.5 * d_w:.9g} INF INF"
        " side in rotate v_theta 0 0 0 0 0 1",
        f"fix             backstop flow wall/gran/region granular hertz/material"
        f" {scene.dem_youngs_modulus:.9g} {tsuji_input(scene.restitution):.6f} {scene.dem_poisson:.9g}"
        f" tangential mindlin NULL 1.0 {scene.dem_wall_friction:.9g} damping tsuji"
        " region backstop"])


def dem_values(scene: Scene) -> dict[str, str]:
    """Placeholder values of the DEM template's files."""
    from cases.casefiles import ROOT, foam_text as _foam
    from mesh.drum_mesh import cell_count

    steps = dem_steps(scene)
    n = len(scene.phases)
    d_w = wall_diameter(scene)
    d_small = min(p.diameter for p in scene.phases)
    nc, nr = scene.mesh_counts
    return {
        "scene": scene.name, "template": "lammps", "drum_root": str(ROOT),
        "slab_mm": f"{dem_slab_depth(scene) * 1e3:.4g}",
        "slab_thickness": _foam(scene.dem_slab_thickness),
        "n_wall": str(len(wall_grains(scene))), "wall_d_mm": f"{d_w * 1e3:.4g}",
        "v_impact": f"{steps.impact_speed:.3g}", "contact_time": f"{steps.contact_time:.4e}",
        "dt": f"{steps.dt:.6e}", "dt_ratio": f"{steps.ratio:.4f}",
        "settle_time": _foam(steps.n_settle * steps.dt), "n_settle": str(steps.n_settle),
        "omega": _foam(scene.omega), "period": _foam(scene.period),
        "end_time": _foam((steps.n_end - steps.n_settle) * steps.dt), "n_end": str(steps.n_end),
        "n_write": str(steps.n_write), "n_dump": str(steps.n_dump),
        "n_thermo": str(min(THERMO_EVERY, steps.n_dump)),
        "flow_types": " ".join(str(i + 1) for i in range(n)), "wall_type": str(n + 1),
        "youngs": _foam(scene.dem_youngs_modulus), "restitution": _foam(scene.restitution),
        "tsuji_e": f"{tsuji_input(scene.restitution):.6f}",
        "poisson": _foam(scene.dem_poisson), "friction": _foam(scene.dem_friction),
        "wall_friction": _foam(scene.dem_wall_friction),
        "skin": _foam(0.5 * d_small), "gravity": _foam(scene.gravity),
        "backstop": backstop(scene),
        "near_wall": _foam(scene.drum_radius - max(p.diameter for p in scene.phases)),
        "near_bottom": _foam(-0.7 * scene.drum_radius),
        "drum_radius": _foam(scene.drum_radius), "mesh_nc": str(nc), "mesh_nr": str(nr),
        "mesh_cells": str(cell_count(nc, nr)),
        "mesh_ring_progression": _foam(scene.mesh_ring_progression),
        "write_interval": _foam(scene.write_interval),
        "indices_step": ("# mixing and segregation indices of every coarse-grained time\n"
                         "drum-post indices ." if n == 2 else "# (one solid: no mixing indices)"),
    }


def generate_dem(scene: Scene, case: Path, force: bool = False) -> Path:
    """Write the DEM case of a scene into ``case`` (see :func:`cases.generate.generate`)."""
    from cases.casefiles import TEMPLATES, check_target, render, scene_record, write_rendered
    from mesh.drum_mesh import GEO_FILE

    case = Path(case)
    check_target(case, force, has_output=bool(restart_files(case)))
    values = dem_values(scene)
    sources = {src.relative_to(TEMPLATE): src for src in sorted(TEMPLATE.rglob("*"))
               if src.is_file()}
    # the mesh's patch types: the continuum cases' dictionary
    shared = TEMPLATES / "common" / "system" / "changeDictionaryDict"
    sources[shared.relative_to(TEMPLATES / "common")] = shared
    rendered = {rel: render(src.read_text(), values, src) for rel, src in sources.items()}
    case.mkdir(parents=True, exist_ok=True)
    write_rendered(case, rendered)
    write_data(scene, case / "data.fill")
    shutil.copy(GEO_FILE, case / "drum.geo")
    record = scene_record(scene)
    steps = dem_steps(scene)
    counts = dem_grain_counts(scene)
    record["derived"]["dem"] = {
        **asdict(steps), "ratio": steps.ratio,
        "grains": {p.name: n for p, n in zip(scene.phases, counts)},
        "wall_grains": int(len(wall_grains(scene))), "wall_diameter": wall_diameter(scene),
        "slab_depth": dem_slab_depth(scene),
    }
    (case / "scene.json").write_text(json.dumps(record, indent=2) + "\n")
    return case


# ------------------------------------------------------------------ running
#: columns of the thermo line (in.drum's thermo_style)
THERMO_COLUMNS = ("Step", "Time", "v_t_rot", "v_rev", "c_ke_flow", "c_nnear", "v_wall_ratio",
                  "Atoms", "CPULeft")
_RESTART = re.compile(r"^drum\.(\d+)\.restart$")


def restart_files(case: Path) -> list[tuple[int, Path]]:
    """The case's restart files, ``(step, path)``, oldest first."""
    out = []
    for f in (Path(case) / "restart").glob("drum.*.restart"):
        m = _RESTART.match(f.name)
        if m and f.stat().st_size > 0:
            out.append((int(m.group(1)), f))
    return sorted(out)


def prune_restarts(case: Path, keep: int = 2) -> None:
    """Delete all but the ``keep`` newest restart files."""
    for _, f in restart_files(case)[:-keep]:
        f.unlink(missing_ok=True)


def dump_files(case: Path) -> list[tuple[int, Path]]:
    """The case's particle dumps, ``(step, path)``, oldest first."""
    out = []
    for f in (Path(case) / "dump").glob("dump.*.txt"):
        try:
            out.append((int(f.name.split(".")[1]), f))
        except ValueError:
            continue
    return sorted(out)


def run_dem(case: Path, resume: bool = True, end_time: float | None = None,
            progress_every: float = 10.0, out=sys.stdout, _retried: bool = False) -> int:
    """Run (or resume) LAMMPS on a DEM case; 0 when it reached its end.

    Progress (rotation time, revolutions, wall time, s/rev, ETA, the near-wall
    grains' speed over the wall's) is printed every ``progress_every`` s;
    the state goes to ``postProcessing/run_status.json`` as for the
    continuum runs (:class:`cases.run.RunStatus`). A SIGTERM, SIGHUP or
    Ctrl-C creates ``STOP``: LAMMPS writes a restart at its next check
    (every 100 steps) and ends. A newest restart that LAMMPS cannot read (a
    run killed while writing it) is set aside and the run resumes from the
    one before (two are kept). ``end_time`` (rotation time) replaces the
    scene's end, to a whole number of write intervals: a finished run is
    extended by resuming it with a later one.
    """
    from cases.casefiles import read_scene
    from cases.runstate import RunError, RunStatus
    from postprocess.io import live_driver_pid

    case = Path(case).resolve()
    scene = read_scene(case)
    driver = live_driver_pid(case)
    if driver is not None and driver != os.getpid():
        raise RunError(f"{case} is being run by process {driver}"
                       " (postProcessing/run_status.json): stop it or wait for it")
    lmp = shutil.which(LAMMPS)
    if lmp is None:
        raise RunError("lmp (LAMMPS) is not on the PATH: run scripts/setup")
    steps = dem_steps(scene)
    if end_time is not None:
        # another end: a whole number of write intervals of turning
        if end_time <= 0:
            raise RunError(f"--end-time must be positive, got {end_time}")
        steps = dataclasses.replace(steps, n_end=steps.n_settle + steps.n_write * max(
            1, round(end_time / (steps.n_write * steps.dt))))
    status_path = case / "postProcessing" / "run_status.json"
    status_path.parent.mkdir(exist_ok=True)
    previous = json.loads(status_path.read_text()) if status_path.exists() else {}
    (case / "STOP").unlink(missing_ok=True)
    if not resume:
        for d in ("restart", "dump"):
            shutil.rmtree(case / d, ignore_errors=True)
    (case / "restart").mkdir(exist_ok=True)
    (case / "dump").mkdir(exist_ok=True)
    restarts = restart_files(case)
    start_step = restarts[-1][0] if restarts else 0
    target = steps.rotation_time(steps.n_end)
    if start_step >= steps.n_end:
        print(f"{case.name}: already at t = {steps.rotation_time(start_step):g} s >="
              f" end {target:g} s", file=out)
        return 0
    cmd = [lmp, "-in", "in.drum", "-log", "none", "-nocite", "-var", "n_end", str(steps.n_end)]
    if restarts:
        cmd += ["-var", "resume", "1", "-var", "restart_file",
                str(restarts[-1][1].relative_to(case))]
    resumed = bool(restarts) and resume
    status = RunStatus(solver="lammps", start_time=steps.rotation_time(start_step),
                       sim_time=steps.rotation_time(start_step), end_time=target,
                       period=scene.period, pid=os.getpid())
    if resumed:
        status.carry(previous)
    status_path.write_text(json.dumps(asdict(status), indent=2) + "\n")
    log_path = case / "log.lmp"
    mode = "a" if resumed and log_path.exists() else "w"
    t0 = time.monotonic()
    last_print, last_step, wall_ratio = 0.0, start_step, math.nan
    tail: list[str] = []
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    with open(log_path, mode) as log:
        if mode == "a":
            log.write(f"\n# ---- drum-case run: resumed from step {start_step} ----\n")
        print(f"{case.name}: lammps from step {start_step} (t = {status.sim_time:g} s) to step"
              f" {steps.n_end} (t = {target:g} s, {target / scene.period:.2f} rev), step"
              f" {steps.dt:.3e} s = {steps.ratio:.3f} of the contact time, log in log.lmp",
              file=out, flush=True)
        proc = subprocess.Popen(cmd, cwd=case, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True, bufsize=1, start_new_session=True, env=env)

        def _stop(signum, _frame):
            (case / "STOP").touch()       # LAMMPS: restart at its next check, then ends
        handlers = {sig: signal.signal(sig, _stop) for sig in (signal.SIGTERM, signal.SIGHUP,
                                                                 signal.SIGINT)}
        try:
            assert proc.stdout is not None
            for line in proc.stdout:
                log.write(line)
                tail.append(line.rstrip())
                del tail[:-40]
                row = thermo_row(line)
                if row is not None:
                    step = int(row["Step"])
                    status.steps += step - last_step
                    status.steps_total += step - last_step
                    last_step = step
                    status.sim_time = row["v_t_rot"]
                    wall_ratio = row["v_wall_ratio"]
                    now = time.monotonic()
                    if now - last_print >= progress_every:
                        last_print = now
                        _progress(status, steps, step, now - t0, wall_ratio, out)
                    if step % steps.n_write == 0:
                        prune_restarts(case)
                elif line.startswith("ERROR"):
                    status.status, status.message = "failed", line.strip()
            rc = proc.wait()
        finally:
            for sig, h in handlers.items():
                signal.signal(sig, h)
    stopped = (case / "STOP").exists()
    (case / "STOP").unlink(missing_ok=True)
    prune_restarts(case)
    status.wall_seconds = time.monotonic() - t0
    status.wall_seconds_total += status.wall_seconds
    status.sim_seconds_total += status.sim_time - status.start_time
    status.log_tail = tail[-20:]
    final = restart_files(case)
    reached = bool(final) and final[-1][0] >= steps.n_end
    if status.status == "running":
        if reached and rc == 0:
            status.status = "finished"
        elif stopped:
            status.status = "interrupted"
            status.message = (f"stopped by a signal at t = {status.sim_time:g} s"
                              " (restart written)")
        else:
            status.status = "failed"
            status.message = f"lmp exited with code {rc} at t = {status.sim_time:g} s"
    record = {**asdict(status), "revolutions": status.revolutions, "wall_ratio": wall_ratio,
              "step": last_step}
    status_path.write_text(json.dumps(record, indent=2) + "\n")
    _progress(status, steps, last_step, status.wall_seconds, wall_ratio, out)
    if (status.status == "failed" and restarts and last_step == start_step
            and len(restarts) > 1 and not _retried):
        # the newest restart unreadable (a run killed while writing it): set
        # it aside and resume from the one before
        bad = restarts[-1][1]
        bad.rename(bad.with_name(bad.name + ".unreadable"))
        print(f"{case.name}: {bad.name} could not be read ({status.message}); set aside,"
              f" resuming from {restarts[-2][1].name}", file=out, flush=True)
        return run_dem(case, resume, end_time, progress_every, out, _retried=True)
    if status.status != "finished":
        print(f"{case.name}: {status.status.upper()}: {status.message}\n  restart files kept"
              f" ({[f.name for _, f in final]}); see {log_path}", file=sys.stderr)
        return 1
    return 0


def thermo_row(line: str) -> dict[str, float] | None:
    """A thermo line of in.drum as ``{column: value}``, else None."""
    parts = line.split()
    if len(parts) != len(THERMO_COLUMNS) or not parts[0].isdigit():
        return None
    try:
        return dict(zip(THERMO_COLUMNS, (float(p) for p in parts)))
    except ValueError:
        return None


def _progress(status, steps: DemSteps, step: int, wall: float, wall_ratio: float, out) -> None:
    from cases.runstate import format_seconds

    done = status.sim_time - status.start_time
    stage = "settling" if step < steps.n_settle else "turning"
    # wall s per simulated s, settling included in the steps done
    done_steps = step - (status.start_time / steps.dt + steps.n_settle)
    rate = wall / (done_steps * steps.dt) if done_steps > 0 else math.nan
    eta = rate * max(status.end_time - status.sim_time, 0.0)
    print(f"  t = {status.sim_time:9.4f} s  rev {status.revolutions:6.3f}  {stage}"
          f"  step {step:9d}/{steps.n_end}  wall {format_seconds(wall)}"
          f"  {rate * status.period:8.0f} s/rev  ETA {format_seconds(eta)}"
          f"  wall grains/wall speed {wall_ratio:.3f}", file=out, flush=True)


def describe(scene: Scene) -> str:
    """One line on a DEM scene: grains, slab, step and its ratio to the contact time."""
    steps = dem_steps(scene)
    counts = dem_grain_counts(scene)
    grains = ", ".join(f"{n} {p.name} ({p.diameter * 1e3:g} mm)"
                       for n, p in zip(counts, scene.phases))
    return (f"lammps, {sum(counts)} grains ({grains}) + {len(wall_grains(scene))} wall grains"
            f" in a {dem_slab_depth(scene) * 1e3:.3g} mm slab; step {steps.dt:.3e} s ="
            f" {steps.ratio:.3f} of the contact time {steps.contact_time:.3e} s;"
            f" {steps.n_end} steps ({steps.n_settle} settling), {scene.rpm:g} rpm,"
            f" Fr = {scene.froude:.2e}")
