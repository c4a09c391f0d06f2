"""Writing result tables: a list of row dictionaries to CSV."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any, Iterable


def write_table(path: Path, rows: Iterable[dict[str, Any]]) -> Path:
    """Write rows as CSV; the columns are the union of the rows' keys, in first-seen order."""
    rows = list(rows)
    keys: list[str] = []
    for row in rows:
        keys += [k for k in row if k not in keys]
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=keys)
        writer.writeheader()
        writer.writerows(rows)
    return path
