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


def solids_volume_drift(case: Path) -> dict[str, float]:
    """Per solid fraction: the largest |V(t)/V(first) - 1| over the monitored steps.

    The first monitored step is ``monitor_interval`` steps into the run; its
    change from the initial field is in the written-time check.
    """
    mon = read_monitor(case, "solidsVolume")
    drift = {}
    for column, v in mon.values.items():
        field = column[column.index("(") + 1:-1] if "(" in column else column
        drift[field] = float(np.max(np.abs(v / v[0] - 1))) if v[0] > 0 else float("nan")
    return drift


def monitored_maxima(case: Path) -> dict[str, float]:
    """Per field of ``solidsMax``: its largest value over the monitored steps (NaN if any)."""
    mon = read_monitor(case, "solidsMax")
    out = {}
    for column, v in mon.values.items():
        field = column[column.index("(") + 1:-1] if "(" in column else column
        out[field] = float("nan") if np.isnan(v).any() else float(np.max(v))
    return out
