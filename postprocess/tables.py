"""Result tables: lists of row dictionaries, to and from CSV, and as a console line."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any, Callable, Iterable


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


def merge_table(path: Path, rows: Iterable[dict[str, Any]],
                key: "str | Callable[[dict[str, Any]], Any]",
                order: Iterable[str] = ()) -> Path:
    """Write ``rows`` to ``path``, keeping the rows already there that they do not replace.

    A row replaces the existing one with the same ``key`` value (a column,
    or a function of the row: several columns, say); the others are kept as
    they were (a call that ran some cases loses nothing of the rest). With a
    column key, rows follow ``order`` (key values), then the rest as they
    came; with a function, as they came.
    """
    path = Path(path)
    ident = (lambda r: r[key]) if isinstance(key, str) else key
    merged = {ident(r): r for r in (read_table(path) if path.exists() else [])}
    merged.update({ident(r): r for r in rows})
    rank = {k: i for i, k in enumerate(order)} if isinstance(key, str) else {}
    keys = list(merged)
    return write_table(path, [merged[k] for k in sorted(
        keys, key=lambda k: (rank.get(k, len(rank)), keys.index(k)))])


def read_table(path: Path) -> list[dict[str, str]]:
    """The rows of a CSV written by :func:`write_table` (values as text)."""
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def typed_row(row: dict[str, str]) -> dict[str, Any]:
    """A row read back by :func:`read_table` with its numbers and flags typed, its blanks left out.

    ``"True"``/``"False"`` become booleans, integers and floats numbers
    (``"nan"`` a float); other text stays text. Written again by
    :func:`write_table`, the row reads as it did.
    """
    out: dict[str, Any] = {}
    for key, text in row.items():
        if text in ("True", "False"):
            out[key] = text == "True"
        elif text != "":
            for kind in (int, float, str):
                try:
                    out[key] = kind(text)
                    break
                except ValueError:
                    pass
    return out


def format_row(row: dict[str, Any], digits: int = 3) -> str:
    """One row as a console line: values joined by `` | ``, floats to ``digits``."""
    return " | ".join(f"{v:.{digits}g}" if isinstance(v, float) else str(v)
                      for v in row.values())


def markdown_table(columns: list[str], rows: list[list[str]]) -> str:
    """A Markdown table of ``rows`` (cells already formatted) under ``columns``."""
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines)



def read_table_option(parser: "argparse.ArgumentParser", path: Path,
                      option: str = "--output") -> list[dict[str, str]]:
    """The rows of the table a command-line ``option`` names; a parser error if it is missing."""
    if not Path(path).exists():
        parser.error(f"parameter '{option}': no such table {path}")
    return read_table(path)


def require_positive(parser: "argparse.ArgumentParser", args: Any, *keys: str) -> None:
    """A parser error naming the first of the options ``keys`` (attribute names) not above 0."""
    for key in keys:
        value = getattr(args, key)
        if not value > 0:
            parser.error(f"parameter '--{key.replace('_', '-')}' must be positive, got {value}")
