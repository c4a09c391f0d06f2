#!/usr/bin/env python3
"""The seed-004 time-scale of a drum's radial index against the span of its centred mean.

Seed 004 fits ``y0 + (y_inf - y0)(1 - exp(-t/tau))`` to the centre of mass of
thousands of grains, a smooth series. A multi-fluid drum's written radial
index (``postProcessing/core.csv``) also swings with the flowing layer; this
script prints the period of those swings (the largest peaks of the index's
spectrum after its first revolution) and the fit on the written series and
on its centred mean over each span, so the reader sees how far tau and R^2
depend on the smoothing (``scripts/segregation_study.py`` reports the fit at
its ``SMOOTH_REV``).

Usage::

    python scripts/tau_spans.py CASE [CASE ...] [--spans 0.1 0.2 0.3] [--column radial_index_centroid]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from postprocess.core import core_series, read_core  # noqa: E402
from postprocess.io import DrumCase  # noqa: E402
from postprocess.timeseries import fit_relaxation  # noqa: E402


def swing_periods(t: np.ndarray, y: np.ndarray, after: float, n: int = 3) -> list[float]:
    """The ``n`` periods of the largest peaks of the spectrum of ``y`` for ``t > after``.

    The series is taken as evenly written (its mean step); its linear
    trend is removed first, NaN values are left out, and periods longer than
    half the record are not counted (what is left of the relaxation falls
    there).

    Raises
    ------
    ValueError
        When fewer than 8 values lie after ``after``.
    """
    keep = (t > after) & np.isfinite(y)
    tt, yy = t[keep], y[keep]
    if len(tt) < 8:
        raise ValueError(f"fewer than 8 written times after t = {after:g}")
    yy = yy - np.polyval(np.polyfit(tt, yy, 1), tt)
    step = float(np.mean(np.diff(tt)))
    power = np.abs(np.fft.rfft(yy)) ** 2
    freq = np.fft.rfftfreq(len(yy), step)
    shortest = 2.0 / (tt[-1] - tt[0])
    order = [k for k in np.argsort(power)[::-1] if freq[k] > shortest][:n]
    return [float(1 / freq[k]) for k in order]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cases", nargs="+", type=Path)
    parser.add_argument("--spans", nargs="+", type=float, default=[0.1, 0.2, 0.3],
                        help="spans of the centred mean [revolutions]")
    parser.add_argument("--column", default="radial_index_centroid",
                        help="the column of core.csv to fit")
    args = parser.parse_args(argv)
    if any(s <= 0 for s in args.spans):
        parser.error(f"--spans must be positive, got {args.spans}")
    print("| case | swing periods [rev] | span [rev] | tau [rev] | R^2 |")
    print("|---|---|---|---|---|")
    for case in args.cases:
        period = DrumCase(case).period
        try:
            t, y = core_series(read_core(case), args.column)
            periods = ", ".join(f"{p:.2f}" for p in swing_periods(t / period, y, after=1.0))
        except (KeyError, ValueError) as err:
            parser.error(f"{case}: {err.args[0]}")
        t = t / period
        for span in (None, *args.spans):
            fit = fit_relaxation(t, y, smooth_over=span)
            tau = f"{fit.tau:.2f}" if fit.fitted else "-"
            print(f"| {case.name} | {periods} | {'written' if span is None else f'{span:g}'} "
                  f"| {tau} | {fit.r2:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
