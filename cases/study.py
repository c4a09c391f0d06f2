"""The study harness: named variants of a scene, run in one work folder, merged into one table.

Every study script (``scripts/angle_study.py``, ``stability.py``,
``slip_study.py``, ``bench_timestep.py``, ``speed_error.py``) is a
:class:`Study` and what it measures of a run. The harness holds what they
share:

- the variant spec: name -> scene overrides (:attr:`Study.variants`);
- ``--only`` validated against the known names (:meth:`Study.select`);
- the work folder: the one given, kept, so that a stopped call resumes its
  cases, or a temporary one (:meth:`Study.workdir`);
- each variant's case generated and meshed once, then resumed, a mesh shared
  between variants of one cell count (:meth:`Study.prepare`);
- the rows of an earlier call that are results, not run again
  (:meth:`Study.results`);
- the table, merged with the rows this call does not replace and written
  after every variant (:meth:`Study.write`);
- the loop over the variants, which stops at the first one a signal
  interrupted (:meth:`Study.run`);
- the README's markdown of a table (:func:`markdown`, through
  :func:`postprocess.tables.markdown_table`).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterator, TextIO

from cases.scene import Scene
from cases.variants import case_folder, prepare_case, select
from postprocess.tables import format_row, markdown_table, merge_table, read_table, write_table

#: ``run_one(name, workdir, mesh_from) -> (row, case)``: run and measure one
#: variant; a row of None: nothing to tabulate (a failed run, said by run_one)
RunOne = Callable[[str, Path, "Path | None"], "tuple[dict[str, Any] | None, Path]"]


@dataclass(frozen=True)
class Study:
    """A study's variants and the table it writes.

    Attributes
    ----------
    variants : dict
        Variant name -> scene overrides (on top of the scene table's values).
    key : str or callable
        The table's column naming a row's variant, or a function of a row
        giving the identity a new row replaces (several columns, say).
    what : str
        What a variant is called in messages ("variant", "hard case").
    prefix : str
        Prefix of the temporary work folder.
    """

    variants: dict[str, dict]
    key: "str | Callable[[dict], Any]" = "variant"
    what: str = "variant"
    prefix: str = "study_"

    def select(self, only: list[str] | None, option: str = "--only") -> list[str]:
        """The variants ``only`` names (all without it); an unknown name exits, listing the known."""
        return select(only, self.variants, self.what, option)

    @contextmanager
    def workdir(self, given: Path | None) -> Iterator[Path]:
        """The work folder: ``given`` (created, kept) or a temporary one, removed after."""
        if given is not None:
            given.mkdir(parents=True, exist_ok=True)
            yield given
            return
        with tempfile.TemporaryDirectory(prefix=self.prefix) as tmp:
            yield Path(tmp)

    def case(self, workdir: Path, name: str) -> Path:
        """The case folder of variant ``name``."""
        return case_folder(workdir, name)

    def prepare(self, scene: Scene, workdir: Path, name: str,
                mesh_from: Path | None = None, may_differ: tuple[str, ...] = ("end_time",)
                ) -> Path:
        """Generate, mesh and initialise variant ``name``'s case, or keep it to resume
        (:func:`cases.variants.prepare_case`)."""
        return prepare_case(scene, self.case(workdir, name), mesh_from, may_differ)

    def results(self, output: Path | None, redo: tuple[str, ...] = ("interrupted",)
                ) -> dict[str, dict]:
        """The rows of ``output`` that are results, by variant (a status in ``redo``: not).

        Only for a string :attr:`key`; none without an output.
        """
        if output is None or not output.exists() or not isinstance(self.key, str):
            return {}
        return {r[self.key]: r for r in read_table(output) if r.get("status") not in redo}

    def write(self, output: Path, rows: list[dict], merge: bool = True) -> Path:
        """Write ``rows`` to ``output``: merged with the rows they do not replace, or alone."""
        if not merge:
            return write_table(output, rows)
        return merge_table(output, rows, self.key, self.variants)

    def run(self, names: list[str], workdir: Path, run_one: RunOne, *,
            output: Path | None = None, done: dict[str, dict] | None = None,
            merge: bool = True, digits: int = 3, out: TextIO = sys.stdout
            ) -> tuple[list[dict], bool]:
        """Run and measure ``names`` in order; return the rows and whether a signal stopped it.

        The rows of ``done`` are taken as they are, not run again. The first
        run variant's case lends its mesh to the others. The table is
        written after every variant, so that a stopped call loses nothing;
        a variant interrupted by a signal ends the loop (the next call
        resumes it).
        """
        done = done or {}
        rows = [done[n] for n in names if n in done]
        mesh_from = None
        for name in names:
            if name in done:
                continue
            row, case = run_one(name, workdir, mesh_from)
            mesh_from = mesh_from or case
            if row is None:
                continue
            rows.append(row)
            print(format_row(row, digits), file=out, flush=True)
            if output is not None:
                self.write(output, rows, merge)
            if str(row.get("status", "")).startswith("interrupted"):
                print("stopped by a signal; run again to resume", file=sys.stderr)
                return rows, True
        return rows, False


def add_arguments(parser: argparse.ArgumentParser, *, output: Path | None = None,
                  workdir: Path | None = None) -> None:
    """The options every study takes: ``--only``, ``-o/--output``, ``--workdir``."""
    parser.add_argument("--only", nargs="*", metavar="NAME",
                        help="the variants to run (default: all); an unknown name is refused")
    parser.add_argument("-o", "--output", type=Path, default=output,
                        help="the table (CSV), written after every variant"
                             + (" (default: %(default)s)" if output else ""))
    parser.add_argument("--workdir", type=Path, default=workdir,
                        help="keep the cases here, so that a stopped call resumes them"
                             + (" (default: %(default)s)" if workdir else
                                " (default: a temporary folder)"))


def markdown(columns: list[str], rows: list[dict], cells: Callable[[dict], list[str]],
             names: list[str] | None = None, key: str = "variant") -> str:
    """The markdown table of a study's rows (for its page under docs/): ``cells(row)`` under ``columns``.

    Every row, or those whose ``key`` is in ``names``.
    """
    return markdown_table(columns, [cells(r) for r in rows if not names or r[key] in names])
