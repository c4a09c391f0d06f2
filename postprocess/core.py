"""The fines' core: their share of the solids, and a radial index about the bed's centre.

Definitions (two solid phases; cell-centre fields; ``V`` the cell volumes):

fines and large phase
    Of the two solid phases, the fines ``s`` are the one with the smaller
    diameter; at equal diameters, the lighter one (the rule of
    :func:`postprocess.mixing.small_and_large`: sorted by diameter, then
    density). ``l`` is the other.
bed
    The cells whose total solids fraction ``alpha_s + alpha_l`` exceeds
    ``threshold``: by default :data:`postprocess.indices.BED_THRESHOLD` =
    0.3, about half the packed fraction (0.62), the threshold of the
    mixing indices and of the free surface. The dilute skin and the
    freeboard's dust are left out.
fines' share
    ``c = alpha_s / (alpha_s + alpha_l)`` in the bed, NaN elsewhere; its
    bed mean ``c_bed = sum(alpha_s V) / sum((alpha_s + alpha_l) V)``.
centre of the bed ``x0``, one of
    ``circulation``: the point of the bed where the time-mean solids
    velocity vanishes, the eye of the bed's circulation (the passive bed
    goes up with the wall, the flowing layer down the surface; the
    streamlines close around this point, near the base of the flowing layer
    at mid-chord). Found as the zero of the linear interpolant of the mean
    solids velocity ``sum_k <alpha_k U_k> / sum_k <alpha_k>`` (Newton steps
    from its smallest sampled speeds) inside the bed, about which the flow
    turns (the velocity gradient's determinant above :data:`TURNING`
    ``omega^2``: not a saddle); none when no such point has a mean speed
    below :data:`STILL` ``omega R`` (a bed that turns as a solid body, or a
    bed at rest);
    ``centroid``: the solids-volume-weighted centroid of the bed.
radial index
    ``r_k = sum(alpha_k V |x - x0|) / sum(alpha_k V)`` over the bed cells,
    the mean distance of phase ``k``'s solids from ``x0``, and ``r_all``
    the same for all solids; ``RI = (r_l - r_s) / r_all``. Positive: the
    fines sit nearer the centre than the large grains (a core); negative:
    the fines at the periphery; exactly 0 where ``c`` is uniform. It lies
    in ``[-1 / c_bed, 1 / (1 - c_bed)]``, the ends reached when one phase
    sits at the centre point itself.
inner and outer shares
    The bed cells ordered by distance from ``x0`` and split where half the
    bed's solids volume is reached; ``c_inner`` and ``c_outer`` are the
    fines' shares of the solids of each half. A core: ``c_inner > c_bed >
    c_outer``.

``core_report(case)`` writes, beside ``indices.csv`` under
``CASE/postProcessing/``: ``core.csv`` (one row per written time),
``core_revolutions.csv`` (means over each whole revolution) and
``core_summary.json`` (the centre, the window it was found over, the rules).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

import numpy as np

from postprocess.bed import BedSampler
from postprocess.indices import BED_THRESHOLD
from postprocess.io import CaseError, DrumCase, as_case, on_write_grid, rows_not_on_disk
from postprocess.tables import read_table, typed_row, write_table

#: a point of the bed is still when the mean solids speed there is below
#: this share of the wall's speed omega R
STILL = 0.02
#: ... and the eye of the circulation when the mean flow turns about it:
#: the determinant of its velocity gradient above this share of omega^2
#: (omega^2 for a solid-body rotation about the point)
TURNING = 0.01
#: the centres :func:`bed_centre` finds
CENTRES = ("circulation", "centroid")
#: the per-time columns of ``core.csv`` after ``time`` and ``revolutions``
CORE_COLUMNS = ("c_bed", "centroid_x", "centroid_y",
                *(f"{key}_{centre}" for centre in CENTRES
                  for key in ("radial_index", "r_small", "r_large", "c_inner", "c_outer")))


@dataclass(frozen=True)
class Centre:
    """The centre the radial index is measured from.

    Attributes
    ----------
    kind : str
        ``"circulation"`` or ``"centroid"`` (see the module docstring).
    x, y : float
        Its position [m].
    speed : float
        The mean solids speed there over the wall's, ``|u| / (omega R)`` (NaN
        for a centroid).
    """

    kind: str
    x: float
    y: float
    speed: float = math.nan

    @property
    def point(self) -> np.ndarray:
        return np.array([self.x, self.y])


def fines_share(alpha_s: np.ndarray, alpha_l: np.ndarray,
                threshold: float = BED_THRESHOLD) -> np.ndarray:
    """``c = alpha_s / (alpha_s + alpha_l)`` where the total exceeds ``threshold``, else NaN."""
    if not 0 <= threshold < 1:
        raise ValueError(f"parameter 'threshold' must lie in [0, 1), got {threshold}")
    total = np.asarray(alpha_s) + np.asarray(alpha_l)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(total > threshold, alpha_s / np.where(total > 0, total, 1.0), np.nan)


def bed_centroid(alpha_s: np.ndarray, alpha_l: np.ndarray, centres: np.ndarray,
                 volumes: np.ndarray, threshold: float = BED_THRESHOLD) -> Centre:
    """The solids-volume-weighted centroid of the bed cells."""
    total = alpha_s + alpha_l
    bed = total > threshold
    if not bed.any():
        raise CaseError(f"no bed: the total solids fraction never exceeds {threshold:g}")
    w = total[bed] * volumes[bed]
    x, y = (w[:, None] * np.asarray(centres)[bed, :2]).sum(axis=0) / w.sum()
    return Centre("centroid", float(x), float(y))


def _velocity_at(ux, uy, x: float, y: float) -> tuple[np.ndarray, np.ndarray]:
    """The interpolated velocity and its Jacobian at one point (NaN outside the hull)."""
    px, py = np.array([x]), np.array([y])
    u = np.array([np.ma.filled(f(px, py), np.nan)[0] for f in (ux, uy)], dtype=float)
    jac = np.array([[np.ma.filled(d, np.nan)[0] for d in f.gradient(px, py)] for f in (ux, uy)],
                   dtype=float)
    return u, jac


def _newton_zero(ux, uy, x: float, y: float, radius: float) -> tuple[float, float]:
    """Newton steps towards a zero of the interpolated velocity from (x, y).

    The interpolant is linear on each triangle, so a step that stays in its
    triangle lands on the zero; steps are capped at a tenth of the radius to
    keep them in the bed. Stops where the interpolant is undefined or flat.
    """
    for _ in range(30):
        u, jac = _velocity_at(ux, uy, x, y)
        if not (np.isfinite(u).all() and np.isfinite(jac).all()) or abs(np.linalg.det(jac)) < 1e-30:
            break
        step = np.linalg.solve(jac, -u)
        step *= min(1.0, 0.1 * radius / max(float(np.hypot(*step)), 1e-300))
        x, y = x + float(step[0]), y + float(step[1])
        if float(np.hypot(*step)) < 1e-7 * radius:
            break
    return x, y


def circulation_centre(sampler: BedSampler, solids: np.ndarray, velocity: np.ndarray,
                       omega: float, threshold: float = BED_THRESHOLD,
                       n_grid: int = 121) -> Centre | None:
    """The still point of the bed's mean circulation, or None (see the module docstring).

    Parameters
    ----------
    sampler : BedSampler
        The interpolation on the case's cell centres.
    solids : ndarray (n,)
        Time-mean total solids fraction.
    velocity : ndarray (n, 2 or 3)
        Time-mean solids velocity [m/s].
    omega : float
        The drum's angular speed [rad/s].
    """
    from matplotlib.tri import LinearTriInterpolator

    r = sampler.radius
    scale = abs(omega) * r
    if scale <= 0:
        raise ValueError(f"parameter 'omega' must not be 0, got {omega}")
    tri = sampler.triangulation
    ux = LinearTriInterpolator(tri, np.asarray(velocity[:, 0], dtype=float))
    uy = LinearTriInterpolator(tri, np.asarray(velocity[:, 1], dtype=float))
    g = np.linspace(-r, r, n_grid)
    X, Y = (a.ravel() for a in np.meshgrid(g, g))
    inside = X * X + Y * Y < (0.97 * r) ** 2
    X, Y = X[inside], Y[inside]
    a = np.nan_to_num(sampler.sample(solids, X, Y), nan=0.0)
    bed = a > threshold
    if not bed.any():
        return None
    X, Y = X[bed], Y[bed]
    speed = np.hypot(np.ma.filled(ux(X, Y), np.nan), np.ma.filled(uy(X, Y), np.nan))
    best: tuple[float, float, float] | None = None
    # Newton from the 8 slowest points of the raster: the zero nearest is kept
    for k in np.argsort(np.nan_to_num(speed, nan=np.inf))[:8]:
        x, y = _newton_zero(ux, uy, float(X[k]), float(Y[k]), r)
        u, jac = _velocity_at(ux, uy, x, y)
        s = float(np.hypot(*u))
        in_bed = float(np.nan_to_num(sampler.sample(solids, np.array([x]), np.array([y]))[0]))
        # the eye of a circulation: the flow turns about it (det J > 0, not a
        # saddle), at a rate of the drum's order (not a bed at rest)
        turning = np.isfinite(jac).all() and np.linalg.det(jac) > TURNING * omega**2
        if np.isfinite(s) and in_bed > threshold and turning and (best is None or s < best[2]):
            best = (x, y, s)
    if best is None or best[2] > STILL * scale:
        return None
    return Centre("circulation", best[0], best[1], best[2] / scale)


@dataclass(frozen=True)
class RadialIndex:
    """The radial index about one centre, with what it is made of (module docstring)."""

    centre: Centre
    radial_index: float
    r_small: float
    r_large: float
    r_all: float
    c_bed: float
    c_inner: float
    c_outer: float


def radial_index(alpha_s: np.ndarray, alpha_l: np.ndarray, centres: np.ndarray,
                 volumes: np.ndarray, centre: Centre,
                 threshold: float = BED_THRESHOLD) -> RadialIndex:
    """``RI = (r_l - r_s) / r_all`` about ``centre``, and the inner and outer shares.

    Parameters
    ----------
    alpha_s, alpha_l : ndarray (n,)
        Fines' and large grains' volume fractions.
    centres : ndarray (n, 2 or 3)
        Cell centres [m].
    volumes : ndarray (n,)
        Cell volumes (or areas).
    centre : Centre
        The point the distances are measured from.
    threshold : float
        Total solids fraction above which a cell is bed.

    Raises
    ------
    CaseError
        When there is no bed, or the bed holds one phase only.
    """
    alpha_s, alpha_l = np.asarray(alpha_s, dtype=float), np.asarray(alpha_l, dtype=float)
    bed = alpha_s + alpha_l > threshold
    if not bed.any():
        raise CaseError(f"no bed: the total solids fraction never exceeds {threshold:g}")
    vs, vl = alpha_s[bed] * volumes[bed], alpha_l[bed] * volumes[bed]
    if vs.sum() <= 0 or vl.sum() <= 0:
        raise CaseError("the bed holds one solid phase only: no radial index")
    d = np.hypot(*(np.asarray(centres)[bed, :2] - centre.point).T)
    r_s, r_l = float((vs * d).sum() / vs.sum()), float((vl * d).sum() / vl.sum())
    r_all = float(((vs + vl) * d).sum() / (vs + vl).sum())
    order = np.argsort(d, kind="stable")
    cum = np.cumsum((vs + vl)[order])
    inner = np.zeros(len(d), dtype=bool)
    inner[order[cum <= 0.5 * cum[-1]]] = True
    inner[order[0]] = True

    def share(mask: np.ndarray) -> float:
        total = vs[mask].sum() + vl[mask].sum()
        return float(vs[mask].sum() / total) if total > 0 else math.nan

    return RadialIndex(centre=centre, radial_index=(r_l - r_s) / r_all if r_all > 0 else math.nan,
                       r_small=r_s, r_large=r_l, r_all=r_all,
                       c_bed=float(vs.sum() / (vs + vl).sum()),
                       c_inner=share(inner), c_outer=share(~inner))


# ------------------------------------------------------------------ a case
def fines_and_large(case: DrumCase, phases: tuple[str, str] | None = None) -> tuple[str, str]:
    """The names of the fines and the large phase (module docstring; or ``phases`` as given)."""
    from postprocess.mixing import small_and_large

    if phases is None and len(case.solid_phases) != 2:
        raise CaseError(f"{case.path}: the fines' share needs two solid phases, the case has"
                        f" {len(case.solid_phases)} ({', '.join(case.solid_phases)}):"
                        " name them with --phases SMALL LARGE")
    a, b = small_and_large(case, phases)
    return a["name"], b["name"]


def window_times(case: DrumCase, revolutions: float = 1.0,
                 need: tuple[str, ...] | None = None) -> list[float]:
    """The written times of the last ``revolutions`` that hold the fields ``need``.

    Only the times on the scene's write grid (:func:`postprocess.io.on_write_grid`);
    without any in the window, the newest time that holds the fields.
    ``need`` defaults to every solid phase's ``alpha`` and ``U``.
    """
    if revolutions < 0:
        raise ValueError(f"parameter 'revolutions' must not be negative, got {revolutions}")
    need = need if need is not None else tuple(
        f"{f}.{p}" for p in case.solid_phases for f in ("alpha", "U"))
    times = case.times(complete_for=need)
    if not times:
        raise CaseError(f"{case.path}: no written time holds {', '.join(need)}")
    start = times[-1] - revolutions * case.period
    window = on_write_grid([t for t in times if t >= start - 1e-9],
                           case.scene.get("write_interval"))
    return window or [times[-1]]


@dataclass(frozen=True)
class MeanState:
    """Time means of a case's solids over a window of written times.

    Attributes
    ----------
    times : list of float
        The times averaged.
    alpha : dict of str to ndarray (n,)
        Each solid phase's mean volume fraction.
    flux : dict of str to ndarray (n, 2)
        Each phase's mean ``alpha U`` [m/s] (in the x-y plane).
    """

    times: list[float]
    alpha: dict[str, np.ndarray]
    flux: dict[str, np.ndarray]

    @property
    def solids(self) -> np.ndarray:
        return sum(self.alpha.values())

    def velocity(self, phase: str | None = None) -> np.ndarray:
        """Mean velocity ``<alpha U> / <alpha>`` of a phase, or of all solids (None) [m/s]."""
        if phase is None:
            flux, alpha = sum(self.flux.values()), self.solids
        else:
            flux, alpha = self.flux[phase], self.alpha[phase]
        return flux / np.maximum(alpha, 1e-12)[:, None]


def mean_state(case: DrumCase, times: list[float]) -> MeanState:
    """The solids' mean fractions and fluxes over ``times`` (each needs ``alpha`` and ``U``)."""
    if not times:
        raise CaseError(f"{case.path}: no time to average")
    alpha, flux = {}, {}
    for p in case.solid_phases:
        a = [case.field(f"alpha.{p}", t) for t in times]
        alpha[p] = np.mean(a, axis=0)
        flux[p] = np.mean([ak[:, None] * case.field(f"U.{p}", t)[:, :2]
                           for ak, t in zip(a, times)], axis=0)
    return MeanState(list(times), alpha, flux)


def omega_of(case: DrumCase) -> float:
    """The drum's angular speed [rad/s], counter-clockwise positive (the scenes turn that way)."""
    return 2 * math.pi / case.period


def _row(case: DrumCase, t: float, s: str, l: str, circulation: Centre | None,
         threshold: float) -> dict:
    mesh = case.mesh
    a_s, a_l = case.field(f"alpha.{s}", t), case.field(f"alpha.{l}", t)
    row: dict = {"time": t, "revolutions": t / case.period}
    try:
        centroid = bed_centroid(a_s, a_l, mesh.centres, mesh.volumes, threshold)
    except CaseError as err:
        return {**row, "error": str(err)}
    row.update(centroid_x=centroid.x, centroid_y=centroid.y)
    for kind, centre in (("centroid", centroid), ("circulation", circulation)):
        if centre is None:
            continue
        try:
            ri = radial_index(a_s, a_l, mesh.centres, mesh.volumes, centre, threshold)
        except CaseError as err:
            row["error"] = str(err)
            continue
        row.update({f"radial_index_{kind}": ri.radial_index, f"r_small_{kind}": ri.r_small,
                    f"r_large_{kind}": ri.r_large, f"c_inner_{kind}": ri.c_inner,
                    f"c_outer_{kind}": ri.c_outer, "c_bed": ri.c_bed})
    return row


def revolution_means(rows: list[dict], period: float,
                     interval: float | None = None) -> list[dict]:
    """Means of the columns of ``core.csv`` over each whole revolution ``(n - 1, n]``.

    Revolution 0 is the initial time alone. Only the times on the write
    grid of ``interval`` count; NaN values are left out of a mean; a
    revolution without a time has no row.
    """
    times = on_write_grid([r["time"] for r in rows], interval)
    regular = [r for r in rows if r["time"] in set(times)]
    out = []
    for n in range(0, int(math.floor(max([r["time"] for r in regular], default=0) / period
                                      + 1e-9)) + 1):
        lo, hi = (n - 1) * period, n * period
        inside = [r for r in regular if lo + 1e-9 < r["time"] <= hi + 1e-9] if n else \
            [r for r in regular if r["time"] <= 1e-9]
        if not inside:
            continue
        mean = {"revolution": n, "t_from": max(lo, 0.0), "t_to": hi, "n_times": len(inside)}
        for k in CORE_COLUMNS:
            values = [float(r[k]) for r in inside if k in r and math.isfinite(float(r[k]))]
            mean[k] = float(np.mean(values)) if values else math.nan
        out.append(mean)
    return out


def core_report(case_path: "Path | DrumCase", threshold: float = BED_THRESHOLD,
                window_revolutions: float = 1.0, phases: tuple[str, str] | None = None,
                out: TextIO | None = None) -> dict:
    """Measure every written time of a case; write the CSVs and the summary; return the summary.

    The circulation centre is found once, from the mean solids velocity over
    the last ``window_revolutions`` (:func:`window_times`), and the radial
    index of every time is measured about it and about that time's own bed
    centroid. Rows of ``core.csv`` for times no longer on disk (a case
    restored from its restart archive) are kept.
    """
    case = as_case(case_path)
    s, l = fines_and_large(case, phases)
    times = case.times(complete_for=(f"alpha.{s}", f"alpha.{l}"))
    if not times:
        raise CaseError(f"{case.path}: no complete written time with alpha.{s}, alpha.{l}")
    radius = case.scene["drum_diameter"] / 2
    sampler = BedSampler(case.mesh.centres, radius)
    circulation, why, window = None, "", []
    try:
        window = window_times(case, window_revolutions)
        state = mean_state(case, window)
        circulation = circulation_centre(sampler, state.solids, state.velocity(), omega_of(case),
                                         threshold)
        if circulation is None:
            why = ("no point of the bed where the mean solids velocity vanishes and the flow"
                   " turns about it (a bed turning as a solid body, or at rest)")
    except CaseError as err:
        why = str(err)
    pp = case.path / "postProcessing"
    kept = [typed_row(r) for r in rows_not_on_disk(pp / "core.csv", times)]
    rows = []
    for k, t in enumerate(times):
        row = _row(case, t, s, l, circulation, threshold)
        rows.append(row)
        if out is not None:
            ri_c = row.get("radial_index_circulation", math.nan)
            print(f"  [{k + 1}/{len(times)}] t = {t:8.3f} s rev {t / case.period:5.2f}"
                  f"  c_bed {row.get('c_bed', math.nan):.3f}"
                  f"  RI(centroid) {row.get('radial_index_centroid', math.nan):+.4f}"
                  f"  RI(circulation) {ri_c:+.4f}", file=out, flush=True)
    rows = sorted(kept + rows, key=lambda r: r["time"])
    pp.mkdir(exist_ok=True)
    write_table(pp / "core.csv", [_formatted(r) for r in rows],
                columns=("time", "revolutions", *CORE_COLUMNS))
    means = revolution_means(rows, case.period, case.scene.get("write_interval"))
    write_table(pp / "core_revolutions.csv", [_formatted(r) for r in means],
                columns=("revolution", "t_from", "t_to", "n_times", *CORE_COLUMNS))
    summary = {
        "case": case.scene["name"], "fines": s, "large": l,
        "rule": "fines: the smaller diameter; at equal diameters the lighter phase",
        "threshold": threshold,
        "bed": f"cells whose total solids fraction exceeds {threshold:g}",
        "radial_index": "(r_large - r_small) / r_all, solids-volume-weighted mean distances"
                        " from the centre over the bed cells; > 0: the fines nearer the centre",
        "circulation_centre": None if circulation is None else
        {"x": circulation.x, "y": circulation.y, "speed_over_omega_R": circulation.speed},
        "circulation_centre_missing": why or None,
        "circulation_window_s": window,
        "last": rows[-1],
        "last_revolution": means[-1] if means else None,
    }
    (pp / "core_summary.json").write_text(json.dumps(summary, indent=2, default=float) + "\n")
    return summary


def _formatted(row: dict) -> dict:
    """A row for CSV: the time at full precision, the measures to 8 digits."""
    return {k: (repr(v) if k in ("time", "t_from", "t_to") else f"{v:.8g}")
            if isinstance(v, float) else v for k, v in row.items()}


def read_core(case_path: Path | str) -> list[dict]:
    """The rows of a case's ``core.csv`` (or of a ``core.csv`` itself), typed."""
    path = Path(case_path)
    path = path if path.suffix == ".csv" else path / "postProcessing" / "core.csv"
    return [typed_row(r) for r in read_table(path)] if path.exists() else []


def fraction_window(case: DrumCase, revolutions: float = 1.0) -> list[float]:
    """:func:`window_times` of the times that hold every solid's fraction (thinned ones too)."""
    return window_times(case, revolutions, need=tuple(f"alpha.{p}" for p in case.solid_phases))


def core_series(rows: list[dict], column: str) -> tuple[np.ndarray, np.ndarray]:
    """The times and one column of :func:`read_core`'s rows; NaN where a time had no bed.

    Raises
    ------
    KeyError
        When no row holds ``column``.
    """
    if not any(column in r for r in rows):
        raise KeyError(f"no row of core.csv holds {column!r}")
    return (np.array([float(r["time"]) for r in rows]),
            np.array([float(r.get(column, math.nan)) for r in rows]))


def summary_lines(summary: dict) -> list[str]:
    """The summary as console lines: the centre, the last time's and last revolution's index."""
    c = summary["circulation_centre"]
    lines = [f"{summary['case']}: fines {summary['fines']}, large {summary['large']}"
             f" ({summary['rule']}); bed: {summary['bed']}"]
    if c:
        lines.append(f"circulation centre at ({1e3 * c['x']:.1f}, {1e3 * c['y']:.1f}) mm"
                     f" (mean solids speed there {c['speed_over_omega_R']:.1e} omega R), from"
                     f" {len(summary['circulation_window_s'])} time(s)"
                     f" {summary['circulation_window_s'][0]:g}-"
                     f"{summary['circulation_window_s'][-1]:g} s")
    else:
        lines.append(f"no circulation centre: {summary['circulation_centre_missing']};"
                     " the index is about the bed's centroid alone")
    for label, row in (("last time", summary["last"]),
                       ("last revolution", summary["last_revolution"])):
        if not row:
            continue
        when = (f"t = {row['time']:g} s" if "time" in row
                else f"revolution {row['revolution']} ({row['n_times']} times)")
        parts = [f"{label} ({when}): c_bed {row.get('c_bed', math.nan):.3f}"]
        for kind in ("circulation", "centroid"):
            ri = row.get(f"radial_index_{kind}", math.nan)
            if math.isfinite(ri):
                parts.append(f"RI about the {kind} {ri:+.4f} (c inner"
                             f" {row[f'c_inner_{kind}']:.3f}, outer {row[f'c_outer_{kind}']:.3f})")
        lines.append("; ".join(parts))
    return lines


# ------------------------------------------------------------------ maps
def share_fields(case: DrumCase, time: float, threshold: float = BED_THRESHOLD,
                 phases: tuple[str, str] | None = None
                 ) -> tuple[tuple[str, str], np.ndarray, np.ndarray, np.ndarray]:
    """The fines' and large names, their fractions and c at one written time."""
    s, l = fines_and_large(case, phases)
    a_s, a_l = case.field(f"alpha.{s}", time), case.field(f"alpha.{l}", time)
    return (s, l), a_s, a_l, fines_share(a_s, a_l, threshold)


def core_map(case_path: "Path | DrumCase", time: float | None = None, path: Path | None = None,
             threshold: float = BED_THRESHOLD, circulation: Centre | None = None,
             phases: tuple[str, str] | None = None,
             surface: tuple[np.ndarray, np.ndarray] | None = None) -> Path:
    """Each phase's alpha beside c at one time (default: the latest), zoomed to the bed.

    The dashed line is the bed mean of c; ``x`` marks the circulation centre
    (when given) and ``+`` the bed's centroid; ``surface`` (x, y), a fitted
    surface line, is drawn over the alphas. Written to ``path`` (default
    ``CASE/postProcessing/maps/core_<time>.png``).
    """
    from postprocess.maps import bed_view, panel_figure, share_panels

    case = as_case(case_path)
    t = _pick_time(case, time)
    names, a_s, a_l, c = share_fields(case, t, threshold, phases)
    mesh, radius = case.mesh, case.scene["drum_diameter"] / 2
    centroid = bed_centroid(a_s, a_l, mesh.centres, mesh.volumes, threshold)
    marks = {}
    if circulation is not None:
        marks["circulation centre"] = (circulation.x, circulation.y)
    marks["bed centroid"] = (centroid.x, centroid.y)
    ri = radial_index(a_s, a_l, mesh.centres, mesh.volumes, circulation or centroid, threshold)
    panels = share_panels(a_s, a_l, c, float(case.scene["alpha_max"]), names, ri.c_bed, marks,
                          surface)
    path = path or case.path / "postProcessing" / "maps" / f"core_{t:09.3f}.png"
    return panel_figure(path, mesh, [panels], radius, view=bed_view(mesh, a_s + a_l, radius),
                        title=f"{case.scene['name']}  t = {t:.2f} s ({t / case.period:.2f} rev);"
                              f" radial index about the {ri.centre.kind}"
                              f" {ri.radial_index:+.3f} (> 0: fines nearer the centre)")


def _pick_time(case: DrumCase, time: float | None) -> float:
    """The written time nearest ``time`` (default: the latest) that holds the solids fractions."""
    times = case.times(complete_for=tuple(f"alpha.{p}" for p in case.solid_phases))
    if not times:
        raise CaseError(f"{case.path}: no complete written time")
    return times[-1] if time is None else min(times, key=lambda x: abs(x - time))


def study_montage(cases: list[DrumCase], path: Path, time: float | None = None,
                  labels: list[str] | None = None, threshold: float = BED_THRESHOLD) -> Path:
    """The study's layout (seed 003, Figs 2-7) with c added, zoomed to the beds, fixed scales.

    One case (Figs 2-3, the size scene; 4-5, density): one row, the fines'
    alpha, the large phase's, and c. Several cases (Figs 6-7, the fill
    scenes): a row per field in the study's order (Fig 6 the large grains,
    Fig 7 the fines), then c; a column per case, titled (a), (b), (c) and
    its label.
    """
    from postprocess.maps import Panel, SHARE_CMAP, bed_view, panel_figure, union_view

    if not cases:
        raise CaseError("a montage needs at least one case")
    labels = labels or [c.scene["name"] for c in cases]
    alpha_max = max(float(c.scene["alpha_max"]) for c in cases)
    radius = cases[0].scene["drum_diameter"] / 2
    columns, views = [], []
    for k, (case, label) in enumerate(zip(cases, labels)):
        t = _pick_time(case, time)
        (s, l), a_s, a_l, c = share_fields(case, t, threshold)
        grains = {p["name"]: p for p in case.scene["phases"]}
        head = (f"({chr(97 + k)}) {label}, " if len(cases) > 1 else "") + f"t = {t:g} s"

        def grain(p: str) -> str:
            return f"{1e6 * grains[p]['diameter']:.0f} um, {grains[p]['density']:.0f} kg/m3"

        centroid = bed_centroid(a_s, a_l, case.mesh.centres, case.mesh.volumes, threshold)
        c_bed = radial_index(a_s, a_l, case.mesh.centres, case.mesh.volumes, centroid,
                             threshold).c_bed
        columns.append({
            "fines": Panel(a_s, f"{head}\nalpha.{s} ({grain(s)})", alpha_max, mesh=case.mesh),
            "large": Panel(a_l, f"{head}\nalpha.{l} ({grain(l)})", alpha_max, mesh=case.mesh),
            "c": Panel(c, f"{head}\nfines' share c (dashed: bed mean {c_bed:.3f})", 1.0,
                       cmap=SHARE_CMAP, scale="fines' share c", contour=c_bed, mesh=case.mesh)})
        views.append(bed_view(case.mesh, a_s + a_l, radius))
    if len(cases) == 1:
        rows = [[columns[0]["fines"], columns[0]["large"], columns[0]["c"]]]
        row_labels: list[str] = []
    else:
        rows = [[col[key] for col in columns] for key in ("large", "fines", "c")]
        row_labels = ["large grains (study Fig 6)", "fines (study Fig 7)", "fines' share c"]
    return panel_figure(path, None, rows, radius, view=union_view(views), row_labels=row_labels)
