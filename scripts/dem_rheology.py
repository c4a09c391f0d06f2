#!/usr/bin/env python3
"""mu(I) of a scene's grains, measured with DEM: steady flows down a rough inclined plane.

The standard route to a dense granular flow's friction law (GDR MiDi 2004,
Eur. Phys. J. E 14:341; Jop, Forterre & Pouliquen 2006, Nature 441:727):
in a steady, uniform flow down a plane at angle theta the momentum balance
gives the shear over the normal stress, tau/p = tan(theta), at every depth;
the flow picks the inertial number I = gammaDot d / sqrt(p / rho_s) at which
mu(I) = tan(theta). Flows at a few angles give points (I, mu) and the fit

    mu(I) = mu_s + (mu_2 - mu_s) / (1 + I0 / I)

gives mu_s, mu_2 and I0. The continuum scenes write mu(0) = sin(friction_angle)
and mu(inf) = sin(friction_angle_fast), so the fit is also reported as those
two angles.

Each flow (LAMMPS, the same contacts as the scene's DEM drum: Hertz-Mindlin,
``dem_friction``, Tsuji damping for ``restitution``, ``dem_youngs_modulus``,
a step of ``dem_time_step_fraction`` of the contact time):

- a box periodic along the flow (x, ``--length`` large diameters) and across
  it (z, ``--width`` large diameters), the scene's grains in its volume
  shares, a layer of about ``--depth`` mean diameters at a solids fraction
  of 0.6, placed at random above the base and left to fall;
- a rough base over a smooth plane: a square lattice of frozen large grains
  (their gaps hold the small grains), or with ``--base random`` a disordered
  monolayer of them, for grains of one size, which order on the lattice;
- gravity tilted by theta; ``--time`` s of flow, the profiles averaged over
  the last ``--window`` s from dumps every ``--dump-interval`` s.

From the dumps, in slices of one mean diameter across the layer: the solids
fraction, the flow speed (mass-weighted), the normal stress p(y) (the weight
of the grains above, times cos theta, per unit area: the steady balance),
the shear rate (centred differences of the speed) and I with the slice's
volume-weighted mean diameter. The flow's I is the median over the slices
more than ``--margin`` mean diameters from the base and from the surface
(where p and gammaDot are well defined). A flow is ``steady`` when its mean
speed changes by less than 5 % between the window's halves; ``stopped``
when it is below 1 mm/s; otherwise ``accelerating``. Only steady flows
enter the fit.

Writes ``--output`` (one row per angle: I, mu = tan theta, the state, the
layer's depth and speeds) and ``<output>.json`` (the fit, its residuals
and the angles), and prints both.

Usage::

    python scripts/dem_rheology.py [--scene scaled_size_dem] [--angles 22 24 26 28 30]
        [--workdir run/dem_rheology] [-o docs/results/dem_rheology.csv]
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cases.dem import LAMMPS, hertz_contact_time, tsuji_input
from cases.scene import Scene, load_scene
from postprocess.coarse_grain import Grains, read_dump
from postprocess.tables import markdown_table, require_positive, write_table

#: the solids fraction the layer's grain count is set for
PACKING = 0.6


def mean_diameter(scene: Scene) -> float:
    """The scene's grains' volume-weighted mean diameter."""
    total = sum(p.fraction for p in scene.phases)
    return sum(p.fraction * p.diameter for p in scene.phases) / total


@dataclass(frozen=True)
class Chute:
    """The geometry and grains of one inclined-plane flow."""

    scene: Scene
    length: float          # along the flow [m]
    width: float           # across it [m]
    depth: float           # the layer's depth at PACKING [m]
    #: the frozen base: "lattice" (a square lattice) or "random" (a disordered monolayer)
    base: str = "lattice"

    @property
    def d_large(self) -> float:
        return max(p.diameter for p in self.scene.phases)

    @property
    def d_mean(self) -> float:
        return mean_diameter(self.scene)

    def counts(self) -> list[int]:
        """Grains of each phase: the layer's solids volume in the phases' shares."""
        volume = PACKING * self.length * self.width * self.depth
        total = sum(p.fraction for p in self.scene.phases)
        return [max(1, round(volume * p.fraction / total / (math.pi * p.diameter**3 / 6)))
                for p in self.scene.phases]


#: the bases a chute can have (``--base``)
BASES = ("lattice", "random")


def _periodic_sq_distances(points: np.ndarray, p: np.ndarray, chute: Chute) -> np.ndarray:
    """Squared distances from ``p`` to ``points``, periodic along (x) and across (z) the flow."""
    dd = points - p
    dd[:, 0] -= chute.length * np.round(dd[:, 0] / chute.length)
    dd[:, 2] -= chute.width * np.round(dd[:, 2] / chute.width)
    return np.einsum("ij,ij->i", dd, dd)


def base_grains(chute: Chute, seed: int = 0) -> np.ndarray:
    """Centres of the frozen base of large grains.

    ``lattice``: a square lattice of touching grains at y = 0. Grains of one
    size can lock into its pockets in ordered layers that slide over each
    other: an ordered base orders a monodisperse flow (Silbert, Grest,
    Plimpton and Levine 2002, Phys. Fluids 14:2637), which is why Silbert et
    al. 2001 (Phys. Rev. E 64:051302) measure on a random base.
    ``random``: a disordered monolayer, random sequential addition of
    non-overlapping grains with centres at heights 0 to d/2, periodic along
    and across the flow, until 20000 tries in a row fail.
    """
    d = chute.d_large
    if chute.base not in BASES:
        raise ValueError(f"parameter 'base' must be one of {BASES}, got {chute.base!r}")
    if chute.base == "lattice":
        nx, nz = round(chute.length / d), round(chute.width / d)
        x, z = np.meshgrid((np.arange(nx) + 0.5) * chute.length / nx,
                           (np.arange(nz) + 0.5) * chute.width / nz, indexing="ij")
        return np.column_stack([x.ravel(), np.zeros(x.size), z.ravel()])
    rng = np.random.default_rng(seed + 1)
    # at most one grain per d^2 / (pi/4 ... ) of the base: a dense monolayer's count
    placed = np.empty((int(4 * chute.length * chute.width / (math.pi * d * d)) + 1, 3))
    n = failures = 0
    while failures < 20000 and n < len(placed):
        p = np.array([chute.length * rng.random(), 0.5 * d * rng.random(),
                      chute.width * rng.random()])
        if n and np.any(_periodic_sq_distances(placed[:n], p, chute) < d * d):
            failures += 1
            continue
        placed[n] = p
        n += 1
        failures = 0
    return placed[:n]


def base_top(chute: Chute, base: np.ndarray) -> float:
    """The mean height of the base grains' tops, where the layer's depth starts [m]."""
    return float(np.mean(base[:, 1])) + chute.d_large / 2 if len(base) else chute.d_large / 2


def random_layer(chute: Chute, seed: int) -> tuple[np.ndarray, np.ndarray, float]:
    """Non-overlapping random centres (n, 3), their phase indices, and the top of the fill.

    Random sequential addition in a box above the base three times the
    layer's depth (a loose fill at about PACKING / 3), large grains first.
    """
    rng = np.random.default_rng(seed)
    d_l = chute.d_large
    y0, top = d_l, d_l + 3 * chute.depth
    counts = chute.counts()
    placed = np.empty((sum(counts), 3))
    radii = np.empty(sum(counts))
    kinds = np.empty(sum(counts), dtype=int)
    n = 0
    order = sorted(range(len(chute.scene.phases)), key=lambda i: -chute.scene.phases[i].diameter)
    for k in order:
        r = 0.5 * chute.scene.phases[k].diameter
        for _ in range(counts[k]):
            for _try in range(100000):
                p = np.array([chute.length * rng.random(), y0 + r + (top - y0 - 2 * r) * rng.random(),
                              chute.width * rng.random()])
                if np.any(_periodic_sq_distances(placed[:n], p, chute) < (r + radii[:n]) ** 2):
                    continue
                placed[n], radii[n], kinds[n] = p, r, k
                n += 1
                break
            else:
                raise SystemExit(f"dem_rheology: cannot place {counts[k]} grains of"
                                 f" {chute.scene.phases[k].name}; give a larger --length")
    return placed, kinds, top


def write_input(chute: Chute, angle: float, folder: Path, time: float, dump_interval: float,
                seed: int) -> Path:
    """Write the LAMMPS data file and input of one flow at ``angle`` [deg] into ``folder``."""
    scene = chute.scene
    folder.mkdir(parents=True, exist_ok=True)
    centres, kinds, top = random_layer(chute, seed)
    base = base_grains(chute, seed)
    n_types = len(scene.phases) + 1
    rho_max = max(p.density for p in scene.phases)
    lines = [f"LAMMPS data file: an inclined-plane flow of scene {scene.name}"
             " (scripts/dem_rheology.py)", "", f"{len(centres) + len(base)} atoms",
             f"{n_types} atom types", "", f"0 {chute.length:.9g} xlo xhi",
             f"{-chute.d_large:.9g} {top + 2 * chute.depth:.9g} ylo yhi",
             f"0 {chute.width:.9g} zlo zhi", "", "Atoms # sphere", ""]
    for i, (p, k) in enumerate(zip(centres, kinds), 1):
        ph = scene.phases[k]
        lines.append(f"{i} {k + 1} {ph.diameter:.9g} {ph.density:.9g} {p[0]:.9g} {p[1]:.9g}"
                     f" {p[2]:.9g}")
    for i, p in enumerate(base, len(centres) + 1):
        lines.append(f"{i} {n_types} {chute.d_large:.9g} {rho_max:.9g} {p[0]:.9g} {p[1]:.9g}"
                     f" {p[2]:.9g}")
    (folder / "data.chute").write_text("\n".join(lines) + "\n")
    # the step: the shortest Hertz contact at the speed of a fall from the fill's top
    speed = math.sqrt(2 * scene.gravity * top)
    grains = [(p.diameter, p.density) for p in scene.phases]
    t_c = min(hertz_contact_time(a[0], a[1], b[0], b[1], scene.dem_youngs_modulus,
                                 scene.dem_poisson, speed) for a in grains for b in grains)
    dt = scene.dem_time_step_fraction * t_c
    n_dump = max(1, round(dump_interval / dt))
    n_end = n_dump * max(1, round(time / (n_dump * dt)))
    g, th = scene.gravity, math.radians(angle)
    e = tsuji_input(scene.restitution)
    contact = (f"hertz/material {scene.dem_youngs_modulus:.9g} {e:.6f} {scene.dem_poisson:.9g}"
               f" tangential mindlin NULL 1.0 {scene.dem_friction:.9g} damping tsuji")
    flow_types = " ".join(str(i + 1) for i in range(len(scene.phases)))
    (folder / "in.chute").write_text(f"""\
# in.chute: a steady flow of scene {scene.name}'s grains down a rough plane at
# {angle:g} deg (scripts/dem_rheology.py); contact time {t_c:.4e} s, step {dt:.4e} s
units           si
atom_style      sphere
atom_modify     map array
boundary        p f p
comm_modify     vel yes
newton          on
read_data       data.chute
group           flow type {flow_types}
group           base type {n_types}
pair_style      granular
pair_coeff      * * {contact}
neighbor        {0.5 * min(p.diameter for p in scene.phases):.9g} bin
neigh_modify    delay 0 every 1 check yes exclude type {n_types} {n_types}
timestep        {dt:.9g}
fix             integrate flow nve/sphere
fix             gravity flow gravity {g:.9g} vector {math.sin(th):.12g} {-math.cos(th):.12g} 0
# a smooth plane under the base (the lattice's centres' plane)
fix             floor flow wall/gran granular {contact} yplane 0.0 NULL
compute         ke flow ke
thermo_style    custom step time c_ke cpuremain
thermo_modify   lost error flush yes norm no
thermo          {max(1, n_end // 20)}
dump            grains flow custom {n_dump} dump.*.txt id type radius mass x y z vx vy vz
dump_modify     grains sort id format float %.9g
run             {n_end}
""")
    (folder / "chute.json").write_text(json.dumps(
        {"angle_deg": angle, "dt": dt, "contact_time": t_c, "n_dump": n_dump, "n_end": n_end,
         "grains": len(centres), "base_grains": len(base), "base": chute.base,
         "base_top": base_top(chute, base)}, indent=1) + "\n")
    return folder / "in.chute"


def dump_times(folder: Path, dt: float) -> list[tuple[float, Path]]:
    """(time, path) of the folder's dumps, by step."""
    found = [(int(p.name.split(".")[1]), p) for p in folder.glob("dump.*.txt")]
    return [(step * dt, p) for step, p in sorted(found)]


def profiles(chute: Chute, angle: float, dumps: list[Grains]) -> dict[str, np.ndarray]:
    """Time-averaged slice profiles of the dumps (slices of one mean diameter from y = 0)."""
    d = chute.d_mean
    area = chute.length * chute.width
    top = max(float(np.max(g.positions[:, 1])) for g in dumps) + d
    edges = np.arange(0.0, top + d, d)
    y = 0.5 * (edges[1:] + edges[:-1])
    n = len(y)
    vol, mass, mom, dvol, above = (np.zeros(n) for _ in range(5))
    for g in dumps:
        height = g.positions[:, 1]
        k = np.clip(np.digitize(height, edges) - 1, 0, n - 1)
        vol += np.bincount(k, g.volumes, n)
        dvol += np.bincount(k, g.volumes * 2 * g.radii, n)
        mass += np.bincount(k, g.masses, n)
        mom += np.bincount(k, g.masses * g.velocities[:, 0], n)
        # the mass of the grains above each slice's centre
        order = np.argsort(height)
        tail = np.append(g.masses[order][::-1].cumsum()[::-1], 0.0)
        above += tail[np.searchsorted(height[order], y)]
    m = len(dumps)
    phi = vol / (m * area * d)
    u = np.divide(mom, mass, out=np.zeros(n), where=mass > 0)
    p = above / m * chute.scene.gravity * math.cos(math.radians(angle)) / area
    d_slice = np.divide(dvol, vol, out=np.full(n, d), where=vol > 0)
    rho = np.divide(mass, vol, out=np.full(n, chute.scene.phases[0].density), where=vol > 0)
    gamma = np.gradient(u, y)
    inertial = np.divide(gamma * d_slice, np.sqrt(np.maximum(p, 1e-30) / rho),
                         out=np.full(n, np.nan), where=p > 0)
    return {"y": y, "phi": phi, "u": u, "p": p, "gamma_dot": gamma, "I": inertial,
            "d": d_slice}


def written_base(folder: Path, chute: Chute) -> np.ndarray:
    """The base grains' centres of a flow's data file (the last atom type)."""
    n_types = len(chute.scene.phases) + 1
    lines = (folder / "data.chute").read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("Atoms")) + 2
    rows = [line.split() for line in lines[start:] if line.strip()]
    return np.array([[float(r[4]), float(r[5]), float(r[6])] for r in rows
                     if int(r[1]) == n_types]).reshape(-1, 3)


def measure(chute: Chute, angle: float, folder: Path, dt: float, window: float,
            margin: float) -> dict:
    """The flow's row: its state, I over the bulk, the layer's depth and speeds.

    Depths are from the base's top (:func:`base_top` of the flow's own base).
    """
    base = written_base(folder, chute)
    # (a flow written before its chute.json named the base: a lattice lies at y = 0)
    recorded = json.loads((folder / "chute.json").read_text()).get(
        "base", "lattice" if not np.any(base[:, 1]) else "random")
    if recorded != chute.base:
        raise SystemExit(f"dem_rheology: {folder} ran on a {recorded} base; give --base"
                         f" {recorded}")
    bottom = base_top(chute, base)
    found = dump_times(folder, dt)
    if not found:
        raise SystemExit(f"dem_rheology: no dumps in {folder} (see log.lammps)")
    t_end = found[-1][0]
    kept = [(t, p) for t, p in found if t >= t_end - window - 1e-9]
    grains = [read_dump(p) for _, p in kept]
    half = len(grains) // 2
    speeds = [float(np.mean(g.velocities[:, 0])) for g in grains]
    first, second = np.mean(speeds[:half]), np.mean(speeds[half:])
    state = ("stopped" if abs(second) < 1e-3 else
             "steady" if abs(second - first) < 0.05 * abs(second) else "accelerating")
    prof = profiles(chute, angle, grains)
    solid = prof["phi"] > 0.5 * PACKING
    surface = float(prof["y"][solid].max()) if solid.any() else 0.0
    bulk = ((prof["y"] > bottom + margin * chute.d_mean)
            & (prof["y"] < surface - margin * chute.d_mean) & solid)
    inertial = float(np.median(prof["I"][bulk])) if bulk.any() else math.nan
    return {"angle_deg": angle, "mu": math.tan(math.radians(angle)), "state": state,
            "I": inertial, "I_min": float(np.min(prof["I"][bulk])) if bulk.any() else math.nan,
            "I_max": float(np.max(prof["I"][bulk])) if bulk.any() else math.nan,
            "bulk_slices": int(bulk.sum()), "depth_mm": 1e3 * (surface - bottom),
            "phi_bulk": float(np.mean(prof["phi"][bulk])) if bulk.any() else math.nan,
            "surface_speed_m_s": float(prof["u"][solid][-1]) if solid.any() else math.nan,
            "mean_speed_first_half": float(first), "mean_speed_second_half": float(second),
            "window_s": window, "t_end_s": t_end}


def mu_of_i(inertial: np.ndarray, mu_s: float, mu_2: float, i0: float) -> np.ndarray:
    """mu(I) = mu_s + (mu_2 - mu_s) / (1 + I0 / I) (Jop, Forterre & Pouliquen 2006)."""
    return mu_s + (mu_2 - mu_s) / (1 + i0 / np.asarray(inertial))


def fit_mu_i(rows: list[dict]) -> dict:
    """Least-squares mu_s, mu_2, I0 through the steady flows' (I, mu)."""
    from scipy.optimize import OptimizeWarning, curve_fit

    pts = [(r["I"], r["mu"]) for r in rows if r["state"] == "steady" and math.isfinite(r["I"])
           and r["I"] > 0]
    if len(pts) < 3:
        return {"fitted": False, "reason": f"{len(pts)} steady flows; the fit needs 3",
                "points": len(pts)}
    i, mu = map(np.array, zip(*pts))
    with warnings.catch_warnings():
        # three points: no covariance (reported as None below)
        warnings.simplefilter("ignore", OptimizeWarning)
        (mu_s, mu_2, i0), cov = curve_fit(mu_of_i, i, mu,
                                          p0=(mu.min() * 0.9, mu.max() * 1.2, 0.3),
                                          bounds=([0, 0, 1e-4], [2, 5, 10]))
    residual = mu - mu_of_i(i, mu_s, mu_2, i0)
    # standard deviations need more points than coefficients (None: not defined)
    sd = [float(v) for v in np.sqrt(np.diag(cov))] if len(pts) > 3 else [None] * 3
    out = {"fitted": True, "points": len(pts), "mu_s": float(mu_s), "mu_2": float(mu_2),
           "I0": float(i0), "sd_mu_s": sd[0], "sd_mu_2": sd[1], "sd_I0": sd[2],
           "rms_residual": float(np.sqrt(np.mean(residual**2)))}
    for key, value in (("friction_angle", mu_s), ("friction_angle_fast", mu_2)):
        out[key] = math.degrees(math.asin(value)) if value < 1 else math.nan
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", default="scaled_size_dem", help="the scene of the grains")
    parser.add_argument("--angles", type=float, nargs="+", default=[22, 24, 26, 28, 30],
                        help="the plane's inclinations [deg]")
    parser.add_argument("--length", type=float, default=12, help="along the flow [large d]")
    parser.add_argument("--width", type=float, default=3, help="across the flow [large d]")
    parser.add_argument("--depth", type=float, default=12, help="the layer [mean d]")
    parser.add_argument("--time", type=float, default=4.0, help="flow time [s]")
    parser.add_argument("--window", type=float, default=1.5, help="averaging window [s]")
    parser.add_argument("--dump-interval", type=float, default=0.05, help="[s]")
    parser.add_argument("--margin", type=float, default=2.0,
                        help="slices this many mean diameters from base and surface are left out")
    parser.add_argument("--seed", type=int, default=12345)
    parser.add_argument("--base", choices=BASES, default="lattice",
                        help="the frozen base (random for grains of one size, which"
                             " crystallize on the lattice)")
    parser.add_argument("--workdir", type=Path, default=Path("run/dem_rheology"))
    parser.add_argument("--measure-only", action="store_true",
                        help="run nothing: measure the flows of --workdir again")
    parser.add_argument("-o", "--output", type=Path, default=Path("docs/results/dem_rheology.csv"))
    args = parser.parse_args(argv)
    require_positive(parser, args, "length", "width", "depth", "time", "window",
                     "dump_interval")
    for key in ("length", "width"):
        if getattr(args, key) < 2:
            parser.error(f"parameter '{key}' ({getattr(args, key)} large diameters) must be 2 or"
                         " more: a grain would touch its own periodic image")
    if args.window >= args.time:
        parser.error(f"parameter 'window' ({args.window} s) must be shorter than 'time'"
                     f" ({args.time} s)")
    for a in args.angles:
        if not 0 < a < 60:
            parser.error(f"parameter 'angles': {a} deg is not in (0, 60)")
    scene = load_scene(args.scene)
    d_l = max(p.diameter for p in scene.phases)
    chute = Chute(scene, args.length * d_l, args.width * d_l, args.depth * mean_diameter(scene),
                  args.base)
    print(f"{args.scene}: {sum(chute.counts())} grains ({', '.join(f'{n} of {p.name}' for n, p in zip(chute.counts(), scene.phases))}),"
          f" a layer of {1e3 * chute.depth:.1f} mm on a {1e3 * chute.length:.0f} x"
          f" {1e3 * chute.width:.0f} mm {chute.base} base", flush=True)
    rows = []
    for angle in args.angles:
        folder = args.workdir / f"angle_{angle:g}"
        inp = folder / "in.chute"
        if not args.measure_only:
            write_input(chute, angle, folder, args.time, args.dump_interval, args.seed)
            for old in folder.glob("dump.*.txt"):
                old.unlink()
            with open(folder / "log.lmp", "w") as log:
                rc = subprocess.run([LAMMPS, "-in", inp.name, "-log", "log.lammps"], cwd=folder,
                                    stdout=log, stderr=subprocess.STDOUT).returncode
            if rc:
                print(f"angle {angle:g}: LAMMPS failed (exit {rc}), see {folder}/log.lmp",
                      file=sys.stderr, flush=True)
                continue
        dt = json.loads((folder / "chute.json").read_text())["dt"]
        row = measure(chute, angle, folder, dt, args.window, args.margin)
        rows.append(row)
        print(f"angle {angle:g} deg: {row['state']}, I {row['I']:.3g} (bulk {row['I_min']:.3g}"
              f"-{row['I_max']:.3g}), depth {row['depth_mm']:.1f} mm, solids {row['phi_bulk']:.3f},"
              f" surface speed {row['surface_speed_m_s']:.3f} m/s", flush=True)
    if not rows:
        return 1
    write_table(args.output, rows)
    fit = fit_mu_i(rows)
    fit.update(scene=args.scene, angles=args.angles, command=" ".join(sys.argv))
    args.output.with_suffix(".json").write_text(json.dumps(fit, indent=1) + "\n")
    print(markdown_table(["angle [deg]", "mu = tan", "state", "I (bulk median)", "depth [mm]",
                          "solids", "surface speed [m/s]"],
                         [[f"{r['angle_deg']:g}", f"{r['mu']:.3f}", r["state"], f"{r['I']:.3g}",
                           f"{r['depth_mm']:.1f}", f"{r['phi_bulk']:.3f}",
                           f"{r['surface_speed_m_s']:.3f}"] for r in rows]))
    print(json.dumps(fit, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
