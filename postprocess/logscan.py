"""Phase-fraction bounds and linear solves read from a solver log, time step by time step.

A written time shows the fields after the solver has bounded them; the log
shows what happened inside a step. Both multiphase solvers print each
phase's extremes after every phase-fraction solution (inner PIMPLE
iterations included): reactingMultiphaseEulerFoam as ``<phase> fraction,
min, max = <mean> <min> <max>``, twoPhaseEulerFoam as ``Min(alpha.<phase>)
= <min>  Max(alpha.<phase>) = <max>``. A fraction that leaves [0, 1] there
and is clipped afterwards changes the mass, or precedes a divergence, long
before any written field shows it.

    drum-post bounds CASE [--tol 0.01] [-o CSV]

Examples
--------
>>> parse_bounds("large fraction, min, max = 0.0258 -0.18 0.275")
('alpha.large', -0.18, 0.275)
>>> parse_bounds("Min(alpha.particles) = 0  Max(alpha.particles) = 0.62")
('alpha.particles', 0.0, 0.62)
"""

from __future__ import annotations

import gzip
import math
import re
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path

FRACTION_N = re.compile(r"^(\w+) fraction, min, max = \S+ (\S+) (\S+)")
FRACTION_2 = re.compile(r"Min\((alpha\.\w+)\) = (\S+)\s+Max\(alpha\.\w+\) = (\S+)")
#: the line that opens a time step
TIME = re.compile(r"^Time = ([0-9.eE+-]+)\s*$")
_COURANT = re.compile(r"^Courant Number mean: \S+ max: (\S+)")


def parse_bounds(line: str) -> tuple[str, float, float] | None:
    """``(field, min, max)`` of a solver's phase-fraction report line, else None.

    A value the solver printed as ``nan`` (or garbled) is returned as NaN.
    """
    m = FRACTION_N.search(line)
    name = f"alpha.{m.group(1)}" if m else None
    if not m:
        m = FRACTION_2.search(line)
        name = m.group(1) if m else None
    if not m:
        return None
    try:
        return name, float(m.group(2)), float(m.group(3))
    except ValueError:
        return name, math.nan, math.nan


def out_of_bounds(lo: float, hi: float, tol: float = 0.01) -> bool:
    """Whether a fraction's extremes leave [-tol, 1 + tol] (NaN counts as out)."""
    return not (-tol <= lo and hi <= 1 + tol)


@dataclass(frozen=True)
class StepBounds:
    """The extremes of one phase fraction over all solutions of one time step.

    ``courant`` is the largest Courant number the solver printed in the
    step's block of the log: the one computed from the step's final fluxes,
    before it sets the next time step (NaN where none was printed).
    """

    time: float
    field: str
    min: float
    max: float
    courant: float = math.nan


def solver_logs(case: Path) -> list[Path]:
    """The case's solver log pieces in the order written: ``log.<solver>.<k>.gz``, then the log.

    ``drum-case run`` gzips a log past a size (``cases/run.py``); the pieces
    are numbered from 1.
    """
    logs = [p for p in case.glob("log.*Foam") if p.is_file()]
    pieces = []
    for log in logs:
        numbered = sorted(case.glob(f"{log.name}.*.gz"),
                          key=lambda p: int(p.name[len(log.name) + 1:-3]))
        pieces += numbered + [log]
    return pieces


def case_log_lines(case: Path) -> Iterator[str]:
    """The lines of all a case's solver log pieces, in the order written (:func:`solver_logs`).

    Raises
    ------
    FileNotFoundError
        If the case has no solver log (raised here, not when the lines are read).
    """
    logs = solver_logs(case)
    if not logs:
        raise FileNotFoundError(f"{case}: no solver log (log.<solver>): has it run?")
    return _lines(logs)


def _lines(paths: Iterable[Path]) -> Iterator[str]:
    for path in paths:
        opener = gzip.open if path.suffix == ".gz" else open
        with opener(path, "rt", errors="replace") as fh:
            yield from fh


def step_bounds(lines: Iterable[str]) -> Iterator[StepBounds]:
    """Each phase fraction's extremes per time step of a solver log."""
    time = math.nan
    courant = math.nan
    current: dict[str, tuple[float, float]] = {}

    def flush() -> Iterator[StepBounds]:
        for name, (lo, hi) in current.items():
            yield StepBounds(time, name, lo, hi, courant)
        current.clear()

    for line in lines:
        m = TIME.match(line)
        if m:
            yield from flush()
            time, courant = float(m.group(1)), math.nan
            continue
        m = _COURANT.match(line)
        if m:
            try:
                value = float(m.group(1))
            except ValueError:
                value = math.inf
            courant = value if math.isnan(courant) else max(courant, value)
            continue
        parsed = parse_bounds(line)
        if parsed:
            name, lo, hi = parsed
            current[name] = _widen(current.get(name), (lo, hi))
    yield from flush()


_OUTER = re.compile(r"^PIMPLE: iteration (\d+)")
#: a linear solve's report line: field, initial and final residual, iterations
SOLVING = re.compile(r"Solving for (\S+), Initial residual = ([^,]+), Final residual = ([^,]+)"
                     r"(?:, No Iterations (\d+))?")


@dataclass(frozen=True)
class StepResiduals:
    """One field's solves in each outer corrector of one time step.

    ``initial[k]`` is the initial residual of corrector ``k + 1``'s last
    solve of the field: what v1912's ``pimpleControl`` compares with a
    ``residualControl`` tolerance before the next corrector (the latest
    solve's, ``residuals.last()``); ``iterations[k]`` the iterations of
    all that corrector's solves of it (its pressure correctors').
    """

    time: float
    initial: tuple[float, ...]
    iterations: tuple[int, ...]


def step_residuals(lines: Iterable[str], field: str = "p_rgh") -> Iterator[StepResiduals]:
    """Per time step of a solver log, ``field``'s solves in each outer corrector.

    Examples
    --------
    >>> log = ["Time = 1", "PIMPLE: iteration 1",
    ...        "GAMG:  Solving for p_rgh, Initial residual = 0.06, Final residual = 9e-08,"
    ...        " No Iterations 29", "PIMPLE: iteration 2",
    ...        "GAMG:  Solving for p_rgh, Initial residual = 0.1, Final residual = 9e-08,"
    ...        " No Iterations 30", "Time = 1.01"]
    >>> next(step_residuals(log))
    StepResiduals(time=1.0, initial=(0.06, 0.1), iterations=(29, 30))
    """
    time = math.nan
    outer = 0
    initial: dict[int, float] = {}
    iterations: dict[int, int] = {}

    def flush() -> Iterator[StepResiduals]:
        if initial:
            keys = sorted(initial)
            yield StepResiduals(time, tuple(initial[k] for k in keys),
                                tuple(iterations[k] for k in keys))
        initial.clear()
        iterations.clear()

    for line in lines:
        m = TIME.match(line)
        if m:
            yield from flush()
            time, outer = float(m.group(1)), 0
            continue
        m = _OUTER.match(line)
        if m:
            outer = int(m.group(1))
            continue
        m = SOLVING.search(line)
        if m and m.group(1) == field:
            try:
                initial[outer] = float(m.group(2))
            except ValueError:
                initial[outer] = math.nan
            iterations[outer] = iterations.get(outer, 0) + int(m.group(4) or 0)
    yield from flush()


def case_residuals(case: Path, field: str = "p_rgh") -> list[StepResiduals]:
    """:func:`step_residuals` over all solver log pieces of a case (:func:`case_log_lines`)."""
    return list(step_residuals(case_log_lines(case), field))


def _widen(old: tuple[float, float] | None, new: tuple[float, float]) -> tuple[float, float]:
    """The range covering both; NaN once either had a NaN (it stays visible)."""
    values = new if old is None else (*old, *new)
    if any(math.isnan(v) for v in values):
        return math.nan, math.nan
    return min(values[::2]), max(values[1::2])


@dataclass(frozen=True)
class BoundsSummary:
    """What a log says about one phase fraction's bounds over a run."""

    field: str
    steps: int
    steps_out: int
    first_out_time: float
    worst_min: float
    worst_min_time: float
    worst_max: float
    worst_max_time: float


def summarize(records: Iterable[StepBounds], tol: float = 0.01
              ) -> tuple[dict[str, BoundsSummary], list[StepBounds]]:
    """Per field: steps, steps out of [-tol, 1 + tol], the first such time and the extremes.

    Returns the summaries and the out-of-bounds steps themselves.
    """
    acc: dict[str, dict] = {}
    out: list[StepBounds] = []
    for r in records:
        a = acc.setdefault(r.field, {"steps": 0, "steps_out": 0, "first": math.nan,
                                     "lo": math.inf, "lo_t": math.nan,
                                     "hi": -math.inf, "hi_t": math.nan})
        a["steps"] += 1
        if out_of_bounds(r.min, r.max, tol):
            a["steps_out"] += 1
            out.append(r)
            if math.isnan(a["first"]):
                a["first"] = r.time
        if r.min < a["lo"]:
            a["lo"], a["lo_t"] = r.min, r.time
        if r.max > a["hi"]:
            a["hi"], a["hi_t"] = r.max, r.time
    summaries = {f: BoundsSummary(f, a["steps"], a["steps_out"], a["first"], a["lo"], a["lo_t"],
                                  a["hi"], a["hi_t"]) for f, a in acc.items()}
    return summaries, out


def case_bounds(case: Path, tol: float = 0.01
                ) -> tuple[dict[str, BoundsSummary], list[StepBounds]]:
    """:func:`summarize` over all solver log pieces of a case (:func:`case_log_lines`)."""
    return summarize(step_bounds(case_log_lines(case)), tol)
