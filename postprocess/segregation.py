"""Where the species are: centroids of each phase and a radial segregation measure.

Centroid of a phase (weights ``alpha * V``):
    ``x``, ``y`` [m]; ``r``, the mean distance of its solids from the drum
    axis [m]; ``depth``, the mean distance of its solids below the fitted free
    surface line [m] (positive into the bed).

Radial segregation (small particles in the core):
    the bed (total solids above the bed threshold) is split by area into the
    half nearest the bed's own solids centroid ("core") and the rest;
    ``radial_segregation = x_core - x_outer``, the difference of the mean
    small-phase compositions. Positive: the small grains gather in the core
    of the bed, as the reference study reports; 0 for a well-mixed bed.
"""

from __future__ import annotations

import math

import numpy as np

from postprocess.bed import Surface


def phase_centroid(alpha: np.ndarray, centres: np.ndarray, volumes: np.ndarray,
                   surface: Surface | None = None) -> dict[str, float]:
    """Solids-weighted centroid of one phase (see the module docstring)."""
    w = alpha * volumes
    total = w.sum()
    if total <= 0:
        return {"x": math.nan, "y": math.nan, "r": math.nan, "depth": math.nan}
    x = float(np.sum(w * centres[:, 0]) / total)
    y = float(np.sum(w * centres[:, 1]) / total)
    r = float(np.sum(w * np.hypot(centres[:, 0], centres[:, 1])) / total)
    depth = math.nan
    if surface is not None:
        # signed distance below the line y = a + b x
        d = (surface.intercept + surface.slope * centres[:, 0] - centres[:, 1]) \
            / math.hypot(1.0, surface.slope)
        depth = float(np.sum(w * d) / total)
    return {"x": x, "y": y, "r": r, "depth": depth}


def radial_segregation(alpha_a: np.ndarray, alpha_b: np.ndarray, centres: np.ndarray,
                       areas: np.ndarray, threshold: float) -> float:
    """``x_core - x_outer`` of the small phase a (see the module docstring)."""
    solids = alpha_a + alpha_b
    bed = solids > threshold
    if bed.sum() < 4:
        return math.nan
    w = solids[bed] * areas[bed]
    c = centres[bed]
    core_centre = (w[:, None] * c).sum(axis=0) / w.sum()
    order = np.argsort(np.hypot(*(c - core_centre).T))
    cum = np.cumsum(areas[bed][order])
    core = np.zeros(bed.sum(), dtype=bool)
    core[order[cum <= 0.5 * cum[-1]]] = True
    va, vb = (alpha_a[bed] * areas[bed]), (alpha_b[bed] * areas[bed])

    def composition(mask: np.ndarray) -> float:
        s = va[mask].sum() + vb[mask].sum()
        return float(va[mask].sum() / s) if s > 0 else math.nan

    return composition(core) - composition(~core)
