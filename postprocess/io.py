"""Reading a drum case through foamlib: the plane mesh once, fields per time.

A drum case is one cell thick, so each cell is a prism over one face of the
``back`` patch; that face, seen in the x-y plane, is the cell's polygon.
Fields are read with foamlib, in ASCII or binary, and a ``uniform`` value is
broadcast to every cell.

Examples
--------
>>> case = DrumCase("cases/monodisperse")          # doctest: +SKIP
>>> t = case.times()[-1]                           # doctest: +SKIP
>>> alpha = case.field("alpha.particles", t)       # doctest: +SKIP
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np
from foamlib import FoamFile


class CaseError(RuntimeError):
    """The case, a time or a field is missing or unreadable."""


@dataclass(frozen=True)
class PlaneMesh:
    """The drum's cells seen in the x-y plane.

    Attributes
    ----------
    polygons : list of ndarray
        Vertices (k, 2) of each cell's polygon [m], in cell order.
    centres : ndarray (n, 2)
        Polygon centroids [m].
    areas : ndarray (n,)
        Polygon areas [m2].
    depth : float
        Thickness of the single cell layer [m].
    wall_points : ndarray (m, 2)
        Vertices on the wall patch, for the drum outline.
    """

    polygons: list[np.ndarray]
    centres: np.ndarray
    areas: np.ndarray
    depth: float
    wall_points: np.ndarray

    @property
    def volumes(self) -> np.ndarray:
        """Cell volumes [m3]."""
        return self.areas * self.depth

    @property
    def n_cells(self) -> int:
        return len(self.areas)


def _boundary(mesh_dir: Path) -> dict[str, dict]:
    raw = FoamFile(mesh_dir / "boundary")[None]
    if isinstance(raw, dict):
        return {k: dict(v) for k, v in raw.items()}
    # foamlib gives a list of (name, dict) pairs for the boundary list
    return {name: dict(entry) for name, entry in raw}


def _faces(mesh_dir: Path) -> list[np.ndarray]:
    raw = FoamFile(mesh_dir / "faces")[None]
    if isinstance(raw, tuple) and len(raw) == 2:      # faceCompactList: offsets, labels
        offsets, labels = (np.asarray(r) for r in raw)
        return [labels[offsets[i]:offsets[i + 1]] for i in range(len(offsets) - 1)]
    return [np.asarray(f) for f in raw]


def read_plane_mesh(case: Path, patch: str = "back") -> PlaneMesh:
    """Build the plane mesh of a one-cell-thick case from ``constant/polyMesh``."""
    mesh_dir = Path(case) / "constant" / "polyMesh"
    if not (mesh_dir / "owner").exists():
        raise CaseError(f"{case}: no mesh in constant/polyMesh (run the case's Allrun -mesh)")
    points = np.asarray(FoamFile(mesh_dir / "points")[None], dtype=float)
    owner = np.asarray(FoamFile(mesh_dir / "owner")[None])
    faces = _faces(mesh_dir)
    bnd = _boundary(mesh_dir)
    if patch not in bnd:
        raise CaseError(f"{case}: no patch '{patch}' in the mesh (patches: {sorted(bnd)})")
    start, n = int(bnd[patch]["startFace"]), int(bnd[patch]["nFaces"])
    n_cells = int(owner.max()) + 1
    if n != n_cells:
        raise CaseError(f"{case}: patch '{patch}' has {n} faces for {n_cells} cells;"
                        " not a one-cell-thick mesh")
    polygons: list[np.ndarray] = [np.empty((0, 2))] * n_cells
    for face in range(start, start + n):
        polygons[owner[face]] = points[faces[face], :2]
    areas = np.empty(n_cells)
    centres = np.empty((n_cells, 2))
    for i, poly in enumerate(polygons):
        x, y = poly[:, 0], poly[:, 1]
        xn, yn = np.roll(x, -1), np.roll(y, -1)
        cross = x * yn - xn * y
        a = 0.5 * cross.sum()
        areas[i] = abs(a)
        centres[i] = [((x + xn) * cross).sum() / (6 * a), ((y + yn) * cross).sum() / (6 * a)]
    depth = float(np.ptp(points[:, 2]))
    wall = bnd.get("wall")
    if wall is not None:
        ws, wn = int(wall["startFace"]), int(wall["nFaces"])
        ids = np.unique(np.concatenate([faces[f] for f in range(ws, ws + wn)]))
        wall_points = points[ids, :2]
    else:
        wall_points = np.empty((0, 2))
    return PlaneMesh(polygons=polygons, centres=centres, areas=areas, depth=depth,
                     wall_points=wall_points)


def rows_not_on_disk(table: Path, on_disk: list[float]) -> list[dict[str, str]]:
    """Rows of a per-time CSV whose times are earlier than the newest on disk but not on it.

    A case restored from its restart archive (:mod:`cases.restart`) holds
    only its first and newest times; the rows its reports measured before
    are kept from their CSV rather than lost. A time still on disk is
    measured again; a row later than the newest time (a run started over)
    is dropped.
    """
    table = Path(table)
    if not table.exists() or not on_disk:
        return []
    import csv

    with open(table, newline="") as fh:
        rows = list(csv.DictReader(fh))
    newest = max(on_disk)
    return [r for r in rows if not on_times(float(r["time"]), on_disk)
            and float(r["time"]) < newest]


def on_times(t: float, times: list[float]) -> bool:
    """Whether ``t`` is one of ``times`` (the CSVs round times to 8-10 significant digits)."""
    return any(abs(t - d) <= 1e-6 * max(1.0, abs(d)) for d in times)


def on_write_grid(times: list[float], interval: float | None) -> list[float]:
    """The ``times`` that are whole multiples of the write ``interval``.

    A run stopped by a signal writes the time it stopped at, off the grid
    of its regular writes; after it resumes, that time sits among the
    regular ones. Averages over a window, and comparisons of two runs'
    windows, take the regular times alone. ``interval`` None (or not
    positive) keeps every time.
    """
    if not interval or interval <= 0:
        return list(times)
    return [t for t in times if on_grid(t, interval)]


def on_grid(t: float, every: float) -> bool:
    """Whether ``t`` is a whole multiple of ``every`` (to round-off of the count)."""
    return abs(t / every - round(t / every)) <= 1e-6 * max(1.0, t / every)


def series_gaps(times, interval: float) -> int:
    """How many regular writes (every ``interval`` [s]) from 0 to the last of ``times`` it misses.

    A run restored from an archive that keeps its newest revolution alone
    misses the writes before it: its series cannot give a first revolution,
    a fit or a time to steady state.
    """
    if not len(times):
        return 0
    regular = {round(t / interval) for t in times if on_grid(t, interval)}
    return math.floor(times[-1] / interval + 1e-6) + 1 - len(regular)


def time_folders(case: Path | str) -> list[tuple[float, Path]]:
    """Every time folder of a case, ``0`` included, ascending: ``(time, folder)``.

    As foamlib lists them (a folder whose name is a number); the one
    listing of time folders of the suite. A missing case has none.
    """
    from foamlib import FoamCaseBase

    case = Path(case)
    if not case.is_dir():
        return []
    return [(t.time, t.path) for t in FoamCaseBase(case)]


def time_folder(case: Path | str, time: float) -> Path:
    """The folder of the written ``time`` of a case (its name read as that number).

    Raises
    ------
    CaseError
        When the case has no such time.
    """
    for t, folder in time_folders(case):
        if t == time:
            return folder
    raise CaseError(f"{case}: no written time {time:g}")


#: where ``drum-case run`` keeps the state of a case's last run
RUN_STATUS = Path("postProcessing") / "run_status.json"


def run_status(case: Path | str) -> dict:
    """The state of a case's last run (``postProcessing/run_status.json``); empty before any.

    An unreadable record (a run killed while writing it) counts as none.
    The one reader of that record: :mod:`cases.run` writes it.
    """
    try:
        return json.loads((Path(case) / RUN_STATUS).read_text())
    except (OSError, ValueError):
        return {}


def live_driver_pid(case: Path | str) -> int | None:
    """The process of a live ``drum-case run`` of a case, else None.

    Read from ``postProcessing/run_status.json``; a driver that died leaves
    "running" behind, so the process must also exist.
    """
    record = run_status(case)
    try:
        pid = int(record.get("pid", 0))
    except (ValueError, TypeError):
        return None
    if record.get("status") != "running" or pid <= 0:
        return None
    try:
        os.kill(pid, 0)
    except OSError:
        return None
    return pid


class DrumCase:
    """A generated drum case on disk: its scene, mesh, times and fields.

    Parameters
    ----------
    path : Path or str
        The case folder.
    keep : tuple of str, optional
        Prefixes of the field names to keep in memory once read (e.g.
        ``("alpha.",)``), for a caller that hands one case to several
        measures reading the same fields: a 22000-cell case's window is
        then parsed once rather than once per measure.
    """

    def __init__(self, path: Path | str, keep: tuple[str, ...] = ()):
        self.path = Path(path).resolve()
        if not self.path.is_dir():
            raise CaseError(f"no case directory {self.path}")
        self.keep = tuple(keep)
        self._kept: dict[tuple[str, float], np.ndarray] = {}

    @cached_property
    def scene(self) -> dict:
        """The case's ``scene.json`` (parameters and derived values)."""
        p = self.path / "scene.json"
        if not p.exists():
            raise CaseError(f"{self.path}: no scene.json (not a generated drum case)")
        return json.loads(p.read_text())

    @property
    def solid_phases(self) -> list[str]:
        return [p["name"] for p in self.scene["phases"]]

    @property
    def densities(self) -> dict[str, float]:
        return {p["name"]: float(p["density"]) for p in self.scene["phases"]}

    @property
    def period(self) -> float:
        return 60.0 / float(self.scene["rpm"])

    @cached_property
    def mesh(self) -> PlaneMesh:
        return read_plane_mesh(self.path)

    def times(self, complete_for: tuple[str, ...] | None = None) -> list[float]:
        """Written times, ascending, that hold every field in ``complete_for``.

        A time the solver is still writing lacks some fields (or has empty
        files), so listing only complete times lets a running case be read.
        """
        need = complete_for if complete_for is not None else tuple(
            f"{f}.{p}" for p in self.solid_phases for f in ("alpha", "U"))
        out = [(t, folder.name) for t, folder in time_folders(self.path)
               if all((folder / f).is_file() and (folder / f).stat().st_size > 0 for f in need)]
        self._time_names = {t: name for t, name in out}
        if out and self.is_running():
            # The newest time of a running case may be half written.
            out = out[:-1]
        return [t for t, _ in out]

    def is_running(self) -> bool:
        """Whether ``drum-case run`` reports the case as running."""
        return live_driver_pid(self.path) is not None

    def _time_dir(self, time: float) -> Path:
        names = getattr(self, "_time_names", None)
        if names is None or time not in names:
            self.times(complete_for=())
            names = self._time_names
        if time not in names:
            # a time read back from a table written before its times kept
            # full precision (8 digits); remembered, not looked up again
            near = [t for t in names if abs(t - time) <= 1e-7 * max(1.0, abs(t))]
            if not near:
                raise CaseError(f"{self.path}: no written time {time:g}")
            names[time] = names[near[0]]
        return self.path / names[time]

    def has_field(self, name: str, time: float) -> bool:
        """Whether the written ``time`` holds the field ``name`` (a thinned time lacks its velocities)."""
        return (self._time_dir(time) / name).is_file()

    def field(self, name: str, time: float) -> np.ndarray:
        """Internal values of a field at a written time: (n,) or (n, 3).

        A field named by :attr:`keep` is read once; its array is shared, so
        callers must not modify it in place.
        """
        if (name, time) in self._kept:
            return self._kept[name, time]
        arr = self._read_field(name, time)
        if name.startswith(self.keep):      # never, for keep=()
            arr.setflags(write=False)
            self._kept[name, time] = arr
        return arr

    def _read_field(self, name: str, time: float) -> np.ndarray:
        path = self._time_dir(time) / name
        if not path.exists():
            raise CaseError(f"{self.path}: field '{name}' missing at t = {time:g}")
        try:
            value = FoamFile(path)["internalField"]
        except Exception as err:   # foamlib raises several parse errors
            raise CaseError(f"{path}: cannot read field '{name}': {err}") from err
        arr = np.asarray(value, dtype=float)
        n = self.mesh.n_cells
        if arr.ndim == 0:
            return np.full(n, float(arr))
        if arr.ndim == 1 and arr.shape[0] == 3 and n != 3:
            return np.tile(arr, (n, 1))
        if arr.shape[0] != n:
            raise CaseError(f"{path}: {arr.shape[0]} values for {n} cells")
        return arr


def as_case(case: "DrumCase | Path | str") -> DrumCase:
    """``case`` itself when a :class:`DrumCase` (with what it keeps read), else the case there."""
    return case if isinstance(case, DrumCase) else DrumCase(case)
