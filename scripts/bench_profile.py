#!/usr/bin/env python3
"""Where a step's time goes: OpenFOAM's own profiling of a short run from a case's newest time.

Copies a run case's set-up and its newest whole written time to a scratch
folder, switches on OpenFOAM's profiling (``controlDict``: ``profiling {
active true; }``), runs the case's solver for ``--sim-time`` seconds and
reads the solver's timings (``<time>/uniform/profiling``): per profiled
section, its calls, its total wall seconds and its share of the run. What
the solver does not profile (the assembly of the phases' equations, MULES,
the interfacial models) is the "time.run() (not in a section below)" row.
The case itself is not touched.

Usage::

    python scripts/bench_profile.py CASE [--sim-time 2] [-o docs/results/profile.csv]
    python scripts/bench_profile.py --grouped docs/results/profile.csv

Besides every section, it prints the table of docs/speed_error.md: the sections grouped
by what they compute (:data:`GROUPS`). ``--grouped CSV`` prints that table
from a CSV written before, running nothing.
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from foamlib import FoamFile

from postprocess.io import time_folders
from postprocess.tables import read_table_option, require_positive, write_table

#: the case's own files a run needs, besides its newest time (it starts
#: from that time, so 0/ is not among them)
SET_UP = ("system", "constant", "scene.json")

#: the README's groups: a title, and the pattern of the outermost sections
#: it sums (a section's children are in its total, so only the outermost
#: match). The granular-temperature solves are a part of the kinetic
#: theory's own rows and are shown apart, not added to it.
GROUPS: tuple[tuple[str, str], ...] = (
    ("pressure (p_rgh, GAMG)", r"fvMatrix::solve\.p_rgh"),
    ("kinetic theory (correct and pPrime)", r"\w*[kK]ineticTheory\w*::(correct|pPrime)"),
    ("energy equations", r"fvMatrix::solve\.e\..*"),
    ("solid-solid drag", r"solidSolid\w*::K"),
    ("granular temperature solves (within the kinetic theory)", r"fvMatrix::solve\.Theta\..*"),
    ("not in a profiled section: the phases' momentum and face-flux assembly, MULES,"
     " the interfacial models", r"time\.run\(\) \(not in a section below\)"),
)


def copy_set_up(case: Path, start: Path, work: Path) -> None:
    """Copy ``case``'s set-up (:data:`SET_UP`) and its time folder ``start`` into ``work``."""
    for name in SET_UP:
        src = case / name
        if src.is_dir():
            shutil.copytree(src, work / name)
        elif src.exists():
            shutil.copy2(src, work / name)
    shutil.copytree(start, work / start.name)


def scratch_copy(case: Path, start: Path, work: Path, control: dict) -> None:
    """Copy ``case``'s set-up and time folder ``start`` into ``work`` (unless it holds them) and
    set the entries ``control`` of its controlDict: a scratch case to run beside ``case``."""
    if not (work / "system" / "controlDict").exists():
        copy_set_up(case, start, work)
    with FoamFile(work / "system" / "controlDict") as dictionary:
        for key, value in control.items():
            dictionary[key] = value


def is_whole(folder: Path) -> bool:
    """Whether a written time holds the velocities (thinned times hold alpha alone)."""
    return any(f.name.startswith("U.") for f in folder.iterdir())


def newest_whole(case: Path) -> Path:
    """The newest written time holding the velocities (:func:`is_whole`)."""
    times = [(t, path) for t, path in time_folders(case) if t > 0]
    for _, path in reversed(times):
        if is_whole(path):
            return path
    raise SystemExit(f"bench_profile: {case} has no written time beyond 0 with velocities:"
                     " run it first")


def parse_profiling(path: Path) -> list[dict]:
    """The sections of an OpenFOAM ``uniform/profiling`` file, longest first.

    Each row: ``section``, ``calls``, ``total_s`` (wall seconds, children
    included), ``self_s`` (without its profiled children) and ``parent``.
    """
    text = path.read_text()
    rows = []
    for body in re.findall(r"trigger\d+\s*\{([^}]*)\}", text):
        d = {k: v.strip() for k, v in re.findall(r"(\w+)\s+([^;]+);", body)}
        rows.append({"id": int(d["id"]), "parent": int(d["parentId"]) if "parentId" in d else None,
                     "section": d["description"].strip('"'), "calls": int(d["calls"]),
                     "total_s": float(d["totalTime"]),
                     "self_s": float(d["totalTime"]) - float(d.get("childTime", 0.0))})
    return sorted(rows, key=lambda r: -r["total_s"])


def profile(case: Path, sim_time: float, solver: str | None = None) -> list[dict]:
    """Run ``case`` from its newest whole time for ``sim_time`` s with profiling; the sections.

    Rows as :func:`parse_profiling`, with ``share`` of the run's ``time.run()``
    and a row for the run's own unprofiled time.
    """
    case = Path(case)
    start = newest_whole(case)
    solver = solver or json.loads((case / "scene.json").read_text())["solver"]
    with tempfile.TemporaryDirectory(prefix="profile_") as tmp:
        work = Path(tmp)
        t0 = float(start.name)
        # one write: the end, with the timings
        scratch_copy(case, start, work, {
            "startFrom": "latestTime", "endTime": t0 + sim_time,
            "writeControl": "adjustableRunTime", "writeInterval": sim_time,
            "profiling": {"active": True, "cpuInfo": False, "memInfo": False,
                          "sysInfo": False}})
        with open(work / f"log.{solver}", "w") as log:
            if subprocess.run([solver], cwd=work, stdout=log, stderr=subprocess.STDOUT).returncode:
                raise SystemExit(f"bench_profile: {solver} failed; see its log:\n"
                                 + "\n".join((work / f"log.{solver}").read_text()
                                             .splitlines()[-15:]))
        written = [p for _, p in time_folders(work) if (p / "uniform" / "profiling").exists()]
        if not written:
            raise SystemExit("bench_profile: the run wrote no profiling")
        rows = parse_profiling(written[-1] / "uniform" / "profiling")
    run = next(r for r in rows if r["section"].startswith("time.run()"))
    run["section"] = "time.run()"      # not the scratch folder's name after it
    steps = run["calls"]
    out = [{**r, "share": r["total_s"] / run["total_s"], "per_step_ms": 1e3 * r["total_s"] / steps}
           for r in rows if r["parent"] == run["id"] or _under(rows, r, run["id"])]
    out.append({"section": "time.run() (not in a section below)", "calls": steps,
                "total_s": run["self_s"], "self_s": run["self_s"], "parent": None, "id": None,
                "share": run["self_s"] / run["total_s"],
                "per_step_ms": 1e3 * run["self_s"] / steps})
    out.insert(0, {**run, "share": 1.0, "per_step_ms": 1e3 * run["total_s"] / steps})
    return out


def _under(rows: list[dict], row: dict, ancestor: int) -> bool:
    by_id = {r["id"]: r for r in rows}
    parent = row["parent"]
    while parent is not None:
        if parent == ancestor:
            return True
        parent = by_id.get(parent, {}).get("parent")
    return False


def grouped(rows: list[dict]) -> list[dict]:
    """The sections summed by :data:`GROUPS`: ``group``, ``sections``, ``share``, ``per_step_ms``.

    ``rows`` as :func:`profile` returns them or as read back from its CSV
    (strings); a group no section matches is left out.
    """
    out = []
    for title, pattern in GROUPS:
        hits = [r for r in rows if re.fullmatch(pattern, r["section"])]
        if hits:
            out.append({"group": title, "sections": ", ".join(r["section"] for r in hits),
                        "share": sum(float(r["share"]) for r in hits),
                        "per_step_ms": sum(float(r["per_step_ms"]) for r in hits)})
    return out


def grouped_markdown(rows: list[dict]) -> str:
    """The table of docs/speed_error.md from :func:`grouped`."""
    lines = ["| section | share of the run | ms per step |", "|---|---|---|"]
    lines += [f"| {g['group']} | {100 * g['share']:.1f} % | {g['per_step_ms']:.1f} |"
              for g in grouped(rows)]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("case", type=Path, nargs="?", help="the run case to profile")
    parser.add_argument("--sim-time", type=float, default=2.0, help="simulated seconds")
    parser.add_argument("-o", "--output", type=Path, help="write the sections as CSV")
    parser.add_argument("--grouped", type=Path, metavar="CSV",
                        help="print the grouped table of a CSV written before; run nothing")
    args = parser.parse_args(argv)
    if args.grouped:
        print(grouped_markdown(read_table_option(parser, args.grouped, "--grouped")))
        return 0
    if args.case is None:
        parser.error("give the run CASE to profile, or --grouped CSV")
    require_positive(parser, args, "sim_time")
    rows = profile(args.case, args.sim_time)
    keys = ("section", "calls", "total_s", "self_s", "share", "per_step_ms")
    if args.output:
        write_table(args.output, [{k: r[k] for k in keys} for r in rows])
    print("| section | calls | wall s | own wall s | share of the run | ms per step |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['section']} | {r['calls']} | {r['total_s']:.2f} | {r['self_s']:.2f}"
              f" | {100 * r['share']:.1f} % | {r['per_step_ms']:.1f} |")
    print()
    print(grouped_markdown(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
