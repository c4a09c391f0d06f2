#!/usr/bin/env python3
"""The CPU cost of finished runs' steps, measured back to back, and what it makes a revolution.

Wall seconds a revolution from runs made at different times do not compare
well: this machine's speed varies from boot to boot, and with what runs on
its other core. This script takes finished run cases (one rank each) and, for
each in turn, runs its own set-up for ``--steps`` steps from its newest whole
written time in a scratch copy (the case is not touched;
``profile_step.scratch_case``). The cases take turns, ``--rounds`` times,
so that a drift of the machine's speed falls on all of them alike. A step's
CPU time comes from the solver's ``ExecutionTime`` (its CPU seconds since
start): from the first step's to the last's, so the start-up is left out.

Each case's row multiplies the median CPU time of a step by the steps of a
revolution of its own run (its run record: steps over simulated time,
times the period), which gives the CPU seconds a revolution of every case
under the same conditions. The steps at the horizon cost what a rolling
bed's do; the spin-up's smaller steps are counted in the steps a
revolution, at the rolling bed's cost. The last step measured writes the
fields, a small share of ``--steps`` steps. The CSV's ``steps`` is the
steps of a measurement, ``steps_per_rev`` the run's.

``--side-by-side`` also measures each case, in each round right after its
own turn, as two copies at once, one on each core (column ``mode``): what a
step costs while a sweep runs another case beside it. ``--two-ranks``
measures it decomposed over both cores (the template's slabs,
``decomposePar``, ``mpirun``): rank 0's CPU time, which under Open MPI's
polling is its wall time. Together they say whether one case should take
both cores or a sweep one case a core.

Usage::

    python scripts/bench_step_cost.py CASE [CASE ...] [--steps 100] [--rounds 2]
        [--side-by-side] [--two-ranks] [-o docs/results/step_cost.csv]
"""

from __future__ import annotations

import argparse
import datetime
import json
import re
import statistics
import subprocess
import sys
import tempfile
import threading
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from foamlib import FoamFile

from cases.run import solver_commands
from cases.runstate import machine_boot
from postprocess.io import run_status
from postprocess.tables import markdown_table, require_positive, write_table
from profile_step import scratch_case

OUTPUT = Path("docs/results/step_cost.csv")
_EXECUTION = re.compile(r"^ExecutionTime = ([0-9.eE+-]+) s", re.M)


class StepCostError(RuntimeError):
    """A case that cannot be measured (not run, decomposed, or its solver failed)."""


def steps_per_revolution(case: Path) -> float:
    """The steps of a revolution of ``case``'s finished one-rank run: its steps over its time.

    Refuses a case that is not a finished one-rank run of this suite.
    """
    scene = case / "scene.json"
    if not scene.exists():
        raise StepCostError(f"{case}: no scene.json (not a case of this suite)")
    n_procs = int(json.loads(scene.read_text()).get("n_procs", 1))
    if n_procs > 1:
        raise StepCostError(f"{case}: runs on {n_procs} ranks; this measures one")
    status = run_status(case)
    if status.get("status") != "finished":
        raise StepCostError(f"{case}: its run is {status.get('status') or 'not recorded'},"
                            " not finished (run it to its end first)")
    steps = int(status.get("steps_total") or status.get("steps") or 0)
    sim = float(status.get("sim_seconds_total") or 0.0)
    period = float(status.get("period") or 0.0)
    if steps <= 0 or sim <= 0 or period <= 0:
        raise StepCostError(f"{case}: its run record has no steps, simulated time or period")
    return steps / sim * period


def cpu_ms_per_step(log_text: str) -> float:
    """A step's CPU time [ms] from a solver log's ExecutionTime lines, without the start-up.

    Examples
    --------
    >>> cpu_ms_per_step("ExecutionTime = 2 s\\nExecutionTime = 2.5 s\\nExecutionTime = 3 s\\n")
    500.0
    """
    cpu = [float(x) for x in _EXECUTION.findall(log_text)]
    if len(cpu) < 2:
        raise StepCostError("the solver logged fewer than 2 steps")
    return 1e3 * (cpu[-1] - cpu[0]) / (len(cpu) - 1)


def measure_once(case: Path, steps: int, ranks: int = 1,
                 ready: threading.Barrier | None = None) -> float:
    """CPU ms a step (rank 0's) of ``steps`` steps of ``case`` from its newest whole time, in scratch.

    With ``ready``, the solver starts once every party of it has its scratch case.
    """
    with tempfile.TemporaryDirectory(prefix="step_cost_") as tmp:
        work, solver, _ = scratch_case(case, Path(tmp), steps)
        if ranks > 1:
            with FoamFile(work / "system" / "decomposeParDict") as decompose:
                decompose["numberOfSubdomains"] = ranks
                decompose["coeffs"] = {"n": [1, ranks, 1]}
        prep, command = solver_commands(work, solver, ranks)
        log = work / f"log.{solver}"
        try:
            for step in prep:
                subprocess.run(step, cwd=work, check=True, capture_output=True)
            if ready is not None:
                try:
                    ready.wait(timeout=600)
                except threading.BrokenBarrierError:
                    raise StepCostError(f"{case}: its other copy failed first") from None
            with open(log, "w") as out:
                rc = subprocess.run(command, cwd=work, stdout=out,
                                    stderr=subprocess.STDOUT).returncode
        except FileNotFoundError as err:
            raise StepCostError(f"{case}: {err.filename} is not on PATH"
                                " (source scripts/env.sh)") from None
        except subprocess.CalledProcessError as err:
            raise StepCostError(f"{case}: {' '.join(err.cmd)} failed:\n"
                                + (err.stdout + err.stderr).decode(errors="replace")[-800:]
                                ) from None
        text = log.read_text()
    if rc:
        raise StepCostError(f"{case}: {' '.join(command)} failed (exit {rc}):\n"
                            + "\n".join(text.splitlines()[-10:]))
    return cpu_ms_per_step(text)


ALONE, SIDE_BY_SIDE, TWO_RANKS = "alone", "side by side", "2 ranks"


def measure_pair(case: Path, steps: int) -> list[float]:
    """CPU ms a step of two copies of ``case``'s steps run at once (:func:`measure_once`)."""
    ready = threading.Barrier(2)

    def copy(_: int) -> float:
        try:
            return measure_once(case, steps, ready=ready)
        except BaseException:
            ready.abort()        # the other copy stops waiting for this one
            raise

    with ThreadPoolExecutor(max_workers=2) as pool:
        return list(pool.map(copy, range(2)))


def measure(cases: list[Path], steps: int, rounds: int,
            side_by_side: bool = False, two_ranks: bool = False) -> list[dict]:
    """One row per case (and mode): its steps a revolution, CPU ms a step (median), CPU s a rev.

    Every case is checked before the first one runs. With ``side_by_side``,
    a row per case holds the steps of two copies run at once; with
    ``two_ranks``, one holds them decomposed over two ranks.
    """
    if len(set(cases)) < len(cases):
        raise StepCostError("a case is given twice")
    per_rev = {case: steps_per_revolution(case) for case in cases}
    today, boot = datetime.date.today().isoformat(), machine_boot()[0]
    modes = [ALONE] + [SIDE_BY_SIDE] * side_by_side + [TWO_RANKS] * two_ranks
    samples: dict[tuple[Path, str], list[float]] = {(c, m): [] for c in cases for m in modes}
    for r in range(rounds):
        for case in cases:
            for mode in modes:
                got = (measure_pair(case, steps) if mode == SIDE_BY_SIDE
                       else [measure_once(case, steps, 2 if mode == TWO_RANKS else 1)])
                samples[case, mode] += got
                print(f"round {r + 1}/{rounds}: {case.name} ({mode}): "
                      + ", ".join(f"{ms:.1f}" for ms in got) + " CPU ms a step", flush=True)
    first: float | None = None
    rows = []
    for case in cases:
        for mode in modes:
            got = samples[case, mode]
            ms = statistics.median(got)
            cpu_rev = ms / 1e3 * per_rev[case]
            if first is None:
                first = cpu_rev
            rows.append({"case": str(case), **({"mode": mode} if len(modes) > 1 else {}),
                         "steps": steps, "rounds": rounds,
                         "steps_per_rev": per_rev[case], "cpu_ms_per_step": ms,
                         "cpu_ms_per_step_spread": max(got) - min(got),
                         "cpu_s_per_rev": cpu_rev, "relative_to_first": cpu_rev / first,
                         "measured_on": today, "boot_id": boot})
    return rows


def markdown(rows: list[dict]) -> str:
    """The docs' table of the rows (with their ``mode`` where they were measured side by side)."""
    modes = any(r.get("mode") for r in rows)
    return markdown_table(
        ["case"] + ["mode"] * modes
        + ["steps a revolution", "CPU ms a step", "CPU s a revolution", "relative"],
        [[f"`{Path(r['case']).name}`"] + [r.get("mode", ALONE)] * modes
         + [f"{float(r['steps_per_rev']):.0f}",
            f"{float(r['cpu_ms_per_step']):.1f}", f"{float(r['cpu_s_per_rev']):.0f}",
            f"{float(r['relative_to_first']):.2f}"] for r in rows])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cases", type=Path, nargs="+", help="finished one-rank run cases; the"
                        " first is the one the others are relative to")
    parser.add_argument("--steps", type=int, default=100, help="steps a measurement")
    parser.add_argument("--rounds", type=int, default=2, help="turns each case takes")
    parser.add_argument("--side-by-side", action="store_true",
                        help="also measure two copies of each case at once, one a core")
    parser.add_argument("--two-ranks", action="store_true",
                        help="also measure each case decomposed over two ranks")
    parser.add_argument("-o", "--output", type=Path, default=OUTPUT)
    args = parser.parse_args(argv)
    require_positive(parser, args, "steps", "rounds")
    if args.steps < 2:
        parser.error("--steps must be at least 2 (a step's cost is taken between steps)")
    try:
        rows = measure(args.cases, args.steps, args.rounds, args.side_by_side, args.two_ranks)
    except StepCostError as err:
        sys.exit(f"bench_step_cost: {err}")
    write_table(args.output, rows)
    print(markdown(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
