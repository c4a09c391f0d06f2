"""Comparing cases: L1/L2 differences of the solids fractions, difference maps, montages.

Differences of a field ``a`` against ``b`` over the drum's area ``A``:

- ``L1 = (1/A) sum |a - b| dA``, ``L2 = sqrt((1/A) sum (a - b)^2 dA)``;
- on the same mesh the sums run over the cells (weights: cell areas); on
  different meshes both fields are first interpolated linearly onto a common
  square raster (``n`` x ``n`` points over the drum, those inside it kept,
  equal weights).

Compared fields: ``alpha.<phase>`` of every solid phase the two cases share
and, for two solid phases, the small-phase composition ``x = a_s / (a_s + a_l)``
where both cases hold bed (total solids above 0.3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from postprocess.bed import BedSampler  # noqa: E402
from postprocess.indices import BED_THRESHOLD  # noqa: E402
from postprocess.io import CaseError, DrumCase  # noqa: E402
from postprocess.maps import draw_map  # noqa: E402


@dataclass(frozen=True)
class Difference:
    field: str
    l1: float
    l2: float
    on: str          # "cells" or "raster NxN"


def norms(a: np.ndarray, b: np.ndarray, weights: np.ndarray) -> tuple[float, float]:
    """Weighted L1 and L2 of ``a - b`` (NaN entries left out)."""
    ok = np.isfinite(a) & np.isfinite(b)
    if not ok.any():
        return math.nan, math.nan
    w = weights[ok] / weights[ok].sum()
    d = a[ok] - b[ok]
    return float(np.sum(w * np.abs(d))), float(np.sqrt(np.sum(w * d * d)))


def same_mesh(a: DrumCase, b: DrumCase) -> bool:
    ma, mb = a.mesh, b.mesh
    return ma.n_cells == mb.n_cells and np.allclose(ma.centres, mb.centres, atol=1e-9)


def raster_points(radius: float, n: int = 200) -> np.ndarray:
    """Points of an n x n raster over the drum that lie inside it."""
    g = (np.arange(n) + 0.5) / n * 2 * radius - radius
    x, y = np.meshgrid(g, g)
    inside = x * x + y * y < (0.98 * radius) ** 2
    return np.column_stack([x[inside], y[inside]])


def phase_fields(case: DrumCase, time: float | list[float]) -> dict[str, np.ndarray]:
    """The compared fields of ``case``: ``alpha.<phase>`` and ``x``.

    At one written ``time``, or averaged over a list of times (``x`` then
    comes from the averaged fractions).
    """
    times = time if isinstance(time, list) else [time]
    out = {f"alpha.{p}": np.mean([case.field(f"alpha.{p}", t) for t in times], axis=0)
           for p in case.solid_phases}
    if len(case.solid_phases) == 2:
        from postprocess.core import fines_and_large, fines_share

        s, l = fines_and_large(case)
        out["x"] = fines_share(out[f"alpha.{s}"], out[f"alpha.{l}"], BED_THRESHOLD)
    return out


def compare(a: DrumCase, b: DrumCase, time_a: float | list[float], time_b: float | list[float],
            n_raster: int = 200) -> list[Difference]:
    """L1 and L2 of every shared field (see the module docstring)."""
    return compare_fields(a, b, phase_fields(a, time_a), phase_fields(b, time_b), n_raster)


def compare_fields(a: DrumCase, b: DrumCase, fa: dict[str, np.ndarray],
                   fb: dict[str, np.ndarray], n_raster: int = 200) -> list[Difference]:
    """L1 and L2 of fields ``fa`` of case ``a`` against ``fb`` of case ``b``.

    The fields are cell values on each case's mesh, keyed as in
    :func:`compare` (``alpha.<phase>``, ``x``): for example time averages.
    """
    shared = [k for k in fa if k in fb]
    if not shared:
        raise CaseError(f"{a.path.name} and {b.path.name} share no solid phase"
                        f" ({sorted(fa)} against {sorted(fb)})")
    if same_mesh(a, b):
        return [Difference(k, *norms(fa[k], fb[k], a.mesh.areas), "cells") for k in shared]
    radius = a.scene["drum_diameter"] / 2
    if abs(radius - b.scene["drum_diameter"] / 2) > 1e-9:
        raise CaseError("cases with different drum diameters are not compared")
    pts = raster_points(radius, n_raster)
    sa, sb = BedSampler(a.mesh.centres, radius), BedSampler(b.mesh.centres, radius)
    out = []
    for k in shared:
        # x is NaN outside the bed; interpolate its pieces, not the NaNs.
        va = sa.sample(np.nan_to_num(fa[k], nan=-1.0), pts[:, 0], pts[:, 1])
        vb = sb.sample(np.nan_to_num(fb[k], nan=-1.0), pts[:, 0], pts[:, 1])
        if k == "x":
            va, vb = np.where(va < 0, np.nan, va), np.where(vb < 0, np.nan, vb)
        out.append(Difference(k, *norms(va, vb, np.ones(len(pts))), f"raster {n_raster}x{n_raster}"))
    return out


def case_label(case: DrumCase, keys: list[str]) -> str:
    """A title of a case: its scene parameters ``keys`` (``d_<phase>``, ``rho_<phase>``: its grains)."""
    scene = case.scene
    parts = []
    for key in keys:
        if key.startswith(("d_", "rho_")):
            prefix, phase = key.split("_", 1)
            attr = "diameter" if prefix == "d" else "density"
            value = next((p[attr] for p in scene["phases"] if p["name"] == phase), None)
        else:
            value = scene.get(key)
        parts.append(f"{key} = {value:g}" if isinstance(value, (int, float)) else f"{key} = {value}")
    return ", ".join(parts) if parts else scene["name"]


def varying_keys(cases: list[DrumCase]) -> list[str]:
    """Scene parameters (and phase diameters/densities) that differ between cases."""
    keys = []
    scenes = [c.scene for c in cases]
    for key, value in scenes[0].items():
        if key in ("name", "phases", "derived", "notes"):
            continue
        if any(s.get(key) != value for s in scenes[1:]):
            keys.append(key)
    for i, p in enumerate(scenes[0]["phases"]):
        for attr, prefix in (("diameter", "d_"), ("density", "rho_")):
            if any(len(s["phases"]) <= i or s["phases"][i][attr] != p[attr] for s in scenes[1:]):
                keys.append(prefix + p["name"])
    return keys


def montage(cases: list[DrumCase], path: Path, time: float | None = None,
            label_keys: list[str] | None = None, by_position: bool = False) -> Path:
    """Maps of every case (rows) and solid phase (columns) on one colour scale.

    A column is a phase name, or with ``by_position`` a phase's place in its
    scene (first solid, second solid): cases whose phases have different
    names (the study's scenes) then share two columns.
    """
    if not cases:
        raise CaseError("montage needs at least one case")
    keys = label_keys if label_keys is not None else varying_keys(cases)
    if by_position:
        columns = list(range(max(len(c.solid_phases) for c in cases)))
    else:
        columns = sorted({p for c in cases for p in c.solid_phases},
                         key=lambda p: min(c.solid_phases.index(p) for c in cases
                                           if p in c.solid_phases))
    vmax = max(float(c.scene["alpha_max"]) for c in cases)
    fig, axes = plt.subplots(len(cases), len(columns),
                             figsize=(3.4 * len(columns) + 1.2, 4.0 * len(cases)), squeeze=False)
    coll = None
    for row, case in zip(axes, cases):
        times = case.times()
        if not times:
            raise CaseError(f"{case.path}: no complete written time")
        t = times[-1] if time is None else min(times, key=lambda x: abs(x - time))
        names = case.solid_phases
        for ax, column in zip(row, columns):
            phase = (names[column] if column < len(names) else None) if by_position else column
            if phase in names:
                grain = next(p for p in case.scene["phases"] if p["name"] == phase)
                coll = draw_map(ax, case.mesh, case.field(f"alpha.{phase}", t), vmax,
                                case.scene["drum_diameter"] / 2,
                                title=f"alpha.{phase} ({1e6 * grain['diameter']:.0f} um,"
                                      f" {grain['density']:.0f} kg/m3)\n{case_label(case, keys)}"
                                      f"\nt = {t:g} s ({t / case.period:.2f} rev)")
            else:
                ax.axis("off")
    fig.colorbar(coll, ax=axes.ravel().tolist(), shrink=0.6, label="volume fraction")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def difference_map(a: DrumCase, b: DrumCase, time_a: float, time_b: float, path: Path) -> Path:
    """Map of alpha_a - alpha_b per shared phase (same mesh only)."""
    if not same_mesh(a, b):
        raise CaseError("difference maps need the same mesh (the L1/L2 use a raster)")
    fa, fb = phase_fields(a, time_a), phase_fields(b, time_b)
    shared = [k for k in fa if k in fb and k.startswith("alpha.")]
    fig, axes = plt.subplots(1, len(shared), figsize=(4.2 * len(shared) + 0.8, 4.4), squeeze=False)
    for ax, k in zip(axes[0], shared):
        d = fa[k] - fb[k]
        m = float(np.nanmax(np.abs(d))) or 1.0
        coll = draw_map(ax, a.mesh, d, m, a.scene["drum_diameter"] / 2, title=k,
                        cmap="RdBu_r", vmin=-m)
        fig.colorbar(coll, ax=ax, shrink=0.8)
    fig.suptitle(f"{a.path.name} (t = {time_a:g} s) minus {b.path.name} (t = {time_b:g} s)",
                 fontsize=9)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
