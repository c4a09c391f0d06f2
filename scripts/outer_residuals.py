#!/usr/bin/env python3
"""What v1912's outer-loop control would see: p_rgh's initial residual by outer corrector.

``outer_residual_tolerance`` (a scene parameter) writes a PIMPLE
``residualControl`` on p_rgh: v1912's ``pimpleControl`` makes an outer
corrector the step's last when the previous corrector's last p_rgh solve
started below the tolerance, so with 3 correctors a step whose first
corrector starts below it runs 2. That saves work only where the residual
tells a converged step from one that is not. This script reads the solver
logs of run cases (``postprocess.logscan.case_residuals``) and prints, per
case and outer corrector, the median and the 10th and 90th percentiles of
the initial residual of its last p_rgh solve (the one v1912 checks),
its median ratio to the first corrector's and the median GAMG iterations; then, for each tolerance of ``--tolerances``,
the share of steps that would run one corrector fewer. Writes the table to
``-o`` (CSV).

Usage::

    python scripts/outer_residuals.py CASE [CASE ...] [--from 20] [--field p_rgh]
        [--tolerances 0.01 0.03 0.1] [-o docs/results/outer_residuals.csv]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from postprocess.logscan import StepResiduals, case_residuals
from postprocess.tables import markdown_table, write_table


def corrector_rows(steps: list[StepResiduals], case: str = "", field: str = "p_rgh"
                   ) -> list[dict]:
    """One row per outer corrector of ``steps`` (:func:`~postprocess.logscan.case_residuals`).

    The spread of the initial residual each corrector's last solve starts
    from, its ratio to the first corrector's, the median iterations. Steps
    that ran fewer correctors than the most (a residualControl at work)
    are left out, so that every corrector has the same steps.

    Raises
    ------
    ValueError
        If no step solved the field.
    """
    n = max((len(s.initial) for s in steps), default=0)
    steps = [s for s in steps if len(s.initial) == n]
    if not steps:
        raise ValueError(f"{case}: no step solves {field}")
    initial = np.array([s.initial for s in steps])
    iterations = np.array([s.iterations for s in steps])
    rows = []
    for k in range(n):
        p10, p50, p90 = np.percentile(initial[:, k], [10, 50, 90])
        rows.append({"case": case, "field": field, "corrector": k + 1,
                     "steps": len(steps), "initial_p10": p10, "initial_median": p50,
                     "initial_p90": p90,
                     "median_ratio_to_first": float(np.median(initial[:, k] / initial[:, 0])),
                     "median_iterations": float(np.median(iterations[:, k]))})
    return rows


def shorter_share(steps: list[StepResiduals], tolerance: float) -> float:
    """The share of ``steps`` whose first corrector ends below ``tolerance``.

    Under ``outer_residual_tolerance = tolerance`` those steps would run one
    outer corrector fewer (v1912 checks the previous corrector's last solve
    before every corrector but the first; the last runs anyway).
    """
    firsts = [s.initial[0] for s in steps if s.initial]
    return float(np.mean(np.array(firsts) < tolerance)) if firsts else float("nan")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cases", nargs="+", type=Path)
    parser.add_argument("--from", dest="start", type=float, default=0.0,
                        help="steps from this simulated time [s]")
    parser.add_argument("--field", default="p_rgh")
    parser.add_argument("--tolerances", nargs="*", type=float, default=[0.01, 0.03, 0.1])
    parser.add_argument("-o", "--output", type=Path)
    args = parser.parse_args(argv)
    rows = []
    for case in args.cases:
        try:
            steps = [s for s in case_residuals(case, args.field) if s.time >= args.start]
            found = corrector_rows(steps, case.name, args.field)
        except (ValueError, FileNotFoundError) as err:
            sys.exit(f"outer_residuals: {err} (from time {args.start})")
        shares = {f"shorter_below_{t:g}": shorter_share(steps, t) for t in args.tolerances}
        rows += [{**r, **shares} for r in found]
    keys = list(rows[0])
    print(markdown_table(keys, [[f"{r[k]:.3g}" if isinstance(r[k], float) else str(r[k])
                                 for k in keys] for r in rows]))
    if args.output:
        write_table(args.output, rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
