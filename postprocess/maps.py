"""Volume-fraction maps: the real cell polygons on a fixed colour scale."""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

from postprocess.io import PlaneMesh  # noqa: E402


def draw_map(ax, mesh: PlaneMesh, values: np.ndarray, vmax: float, radius: float,
             title: str = "", cmap: str = "viridis", vmin: float = 0.0):
    """Draw one field on the cell polygons with the drum outline; return the collection."""
    coll = PolyCollection(mesh.polygons, array=np.asarray(values), cmap=cmap,
                          edgecolors="face", linewidths=0.2)
    coll.set_clim(vmin, vmax)
    ax.add_collection(coll)
    ax.add_patch(Circle((0, 0), radius, fill=False, color="k", lw=1.0))
    ax.set_xlim(-1.03 * radius, 1.03 * radius)
    ax.set_ylim(-1.03 * radius, 1.03 * radius)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    if title:
        ax.set_title(title, fontsize=9)
    return coll


def volume_fraction_map(path: Path, mesh: PlaneMesh, fields: dict[str, np.ndarray],
                        alpha_max: float, radius: float, time: float, period: float,
                        scene: str = "", surface: tuple[np.ndarray, np.ndarray] | None = None,
                        label: str = "volume fraction") -> Path:
    """Write a PNG with one panel per field (same scale 0..alpha_max).

    ``alpha_max`` is the top of the colour scale; ``label`` names the scale.

    Parameters
    ----------
    fields : dict
        Panel label -> cell values (volume fractions).
    surface : (x, y), optional
        A fitted surface line to overlay.
    """
    n = len(fields)
    fig, axes = plt.subplots(1, n, figsize=(4.2 * n + 0.8, 4.4), squeeze=False)
    coll = None
    for ax, (name, values) in zip(axes[0], fields.items()):
        coll = draw_map(ax, mesh, values, alpha_max, radius, title=name)
        if surface is not None:
            ax.plot(*surface, "r-", lw=1.0)
    fig.suptitle(f"{scene}  t = {time:.2f} s  ({time / period:.2f} rev)", fontsize=10)
    fig.colorbar(coll, ax=axes[0].tolist(), shrink=0.85, label=label)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def time_series_plot(path: Path, x: np.ndarray, series: dict[str, np.ndarray],
                     xlabel: str, title: str = "") -> Path:
    """One panel per series against a common x axis."""
    n = len(series)
    fig, axes = plt.subplots(n, 1, figsize=(7, 1.9 * n + 0.6), sharex=True, squeeze=False)
    for ax, (label, y) in zip(axes[:, 0], series.items()):
        ax.plot(x, y, ".-", ms=3, lw=1)
        ax.set_ylabel(label, fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel(xlabel)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def select_times(times: Sequence[float], period: float, every: float = 0.5) -> list[float]:
    """The written times nearest to each ``every`` revolutions, and the last one."""
    if not times:
        return []
    times = np.asarray(times)
    marks = np.arange(0.0, times[-1] / period + 1e-9, every) * period
    chosen = {float(times[np.argmin(np.abs(times - m))]) for m in marks}
    chosen.add(float(times[-1]))
    return sorted(chosen)
