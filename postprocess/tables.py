"""Writing result tables: a list of row dictionaries to CSV."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any, Iterable


def write_table(path: Path, rows: Iterable[dict[str, Any]],
                columns: Iterable[str] = ()) -> Path:
    """Write rows as CSV; the columns are ``columns``, then the rows' other keys, in first-seen order.

    Without rows, the file has the header of ``columns`` alone.
    """
    rows = list(rows)
    keys: list[str] = list(columns)
    for row in rows:
        keys += [k for k in row if k not in keys]
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=keys)
        writer.writeheader()
        writer.writerows(rows)
    return path
