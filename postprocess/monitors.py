"""The solver's own monitors: ``postProcessing/<name>/<start>/volFieldValue.dat``.

Every generated case has two ``volFieldValue`` function objects that run
every ``monitor_interval`` time steps, written or not: ``solidsVolume``
(the volume integral of each solid fraction, i.e. its mass over its
density) and ``solidsMax`` (the largest solid fractions and granular
temperatures). They see what happens between written times, for example a
mass jump in a run that diverges before its first write.

A resumed run starts a new folder named by its start time; the steps it
redoes after the last written time replace those of the piece before.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class Monitor:
    """One monitor's time series: ``values[column]`` at ``time``."""

    time: np.ndarray
    values: dict[str, np.ndarray]

    def __len__(self) -> int:
        return len(self.time)


def _read_piece(path: Path) -> tuple[list[str], np.ndarray]:
    header: list[str] = []
    rows: list[list[float]] = []
    with open(path) as fh:
        for line in fh:
            if line.startswith("#"):
                words = line[1:].split()
                if words and words[0] == "Time":
                    header = words[1:]
                continue
            parts = line.split()
            if parts:
                try:
                    rows.append([float(v) for v in parts])
                except ValueError:
                    continue  # a line cut by a killed solver
    width = len(header) + 1
    data = np.array([r for r in rows if len(r) == width], dtype=float).reshape(-1, width)
    return header, data


def read_monitor(case: Path, name: str) -> Monitor:
    """The whole run's series of monitor ``name``, resumes joined.

    Raises
    ------
    FileNotFoundError
        If the case has no such monitor output (not run, or an older template).
    """
    folder = Path(case) / "postProcessing" / name
    pieces = [p for d in folder.glob("*") if d.is_dir()
              for p in sorted(d.glob("volFieldValue*.dat"))] if folder.is_dir() else []
    if not pieces:
        raise FileNotFoundError(f"{case}: no monitor output postProcessing/{name}/*/volFieldValue.dat")
    # Pieces in the order the run wrote them: by start time, then file name
    # (a restart at the same time writes volFieldValue_<time>.dat beside it).
    pieces.sort(key=lambda p: (float(p.parent.name), p.name))
    header: list[str] = []
    data = np.empty((0, 0))
    for piece in pieces:
        h, d = _read_piece(piece)
        if not len(d):
            continue
        if not header:
            header, data = h, d
            continue
        if h != header:
            raise ValueError(f"{piece}: columns {h} differ from the run's {header}")
        data = np.vstack([data[data[:, 0] < d[0, 0]], d])
    if not header:
        raise FileNotFoundError(f"{case}: monitor {name} has no data rows yet")
    return Monitor(data[:, 0], {h: data[:, i + 1] for i, h in enumerate(header)})


def _field_name(column: str) -> str:
    """``volIntegrate(alpha.small)`` -> ``alpha.small``."""
    return column[column.index("(") + 1:-1] if "(" in column else column


def solids_volume_drift(case: Path) -> dict[str, float]:
    """Per solid fraction: the largest |V(t)/V(first) - 1| over the monitored steps.

    The first monitored step is ``monitor_interval`` steps into the run; its
    change from the initial field is in the written-time check.
    """
    mon = read_monitor(case, "solidsVolume")
    return {_field_name(column): float(np.max(np.abs(v / v[0] - 1))) if v[0] > 0
            else float("nan") for column, v in mon.values.items()}


def monitored_maxima(case: Path) -> dict[str, float]:
    """Per field of ``solidsMax``: its largest value over the monitored steps (NaN if any)."""
    mon = read_monitor(case, "solidsMax")
    return {_field_name(column): float("nan") if np.isnan(v).any() else float(np.max(v))
            for column, v in mon.values.items()}


@dataclass(frozen=True)
class VolumeJump:
    """A change of a solid's volume between two monitored steps."""

    field: str
    t_from: float
    t_to: float
    change: float


def solids_volume_jumps(case: Path, threshold: float = 1e-6) -> list[VolumeJump]:
    """Each change of a solid's volume between consecutive monitor rows above ``threshold``.

    ``change`` is relative to the first monitored volume; ``t_from`` and
    ``t_to`` (the two monitored times) bracket the steps in which it happened.
    """
    mon = read_monitor(case, "solidsVolume")
    jumps = []
    for column, v in mon.values.items():
        if v[0] <= 0:
            continue
        rel = np.diff(v) / v[0]
        for i in np.flatnonzero(np.abs(rel) > threshold):
            jumps.append(VolumeJump(_field_name(column), float(mon.time[i]),
                                    float(mon.time[i + 1]), float(rel[i])))
    return sorted(jumps, key=lambda j: j.t_from)
