#!/usr/bin/env python3
"""How much of each solid sits where the solids are dilute: the spray over the bed.

The segregation closures hold for dense flow. A closure that acts where the
grains are not in contact (the weight partition, ``pressureGradient
weight``) can lift one solid into the air over the flowing layer. This
script measures it: for each variant of ``scripts/segregation_study.py``
named (its case in ``--study-workdir``, or else restored from its archive
``docs/results/segregation/<case>.tar.xz`` into ``--workdir``), each solid's
share of its volume in the cells whose total solids fraction is below
``--threshold`` (columns ``fines_below_T``, ``large_below_T``: by diameter,
then density, as ``postprocess.core``), averaged over the written times of the last revolution
that hold every solid's fraction.

Usage::

    python scripts/dilute_share.py NAME [NAME ...] [--threshold 0.2 0.05]
        [-o docs/results/dilute_share.csv]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from cases.restart import on_disk_or_restored
from cases.variants import case_folder
from postprocess.core import fines_and_large, fraction_window
from postprocess.io import DrumCase
from postprocess.tables import merge_table
from segregation_study import archive_of


def dilute_share(alphas: dict[str, np.ndarray], volumes: np.ndarray, threshold: float
                 ) -> dict[str, float]:
    """Each solid's share of its volume in the cells whose total solids fraction is below ``threshold``.

    Parameters
    ----------
    alphas : dict of name -> ndarray (n,)
        Every solid's volume fraction in each cell.
    volumes : ndarray (n,)
        The cells' volumes.
    threshold : float
        The total solids fraction below which a cell counts as dilute.
    """
    if not 0 < threshold < 1:
        raise ValueError(f"parameter 'threshold' must lie in (0, 1), got {threshold}")
    total = sum(alphas.values())
    dilute = total < threshold
    return {name: float(np.sum((a * volumes)[dilute]) / np.sum(a * volumes))
            for name, a in alphas.items()}


def case_of(name: str, study_workdir: Path, workdir: Path) -> Path:
    """The variant's case on disk, or restored from its archive; a clear error without either."""
    case = case_folder(study_workdir, name)
    found = on_disk_or_restored(case, archive_of(case), workdir)
    if not (found / "scene.json").exists():
        raise SystemExit(f"{name}: no case {case} and no archive {archive_of(case)}")
    return found


def measure(case_path: Path, thresholds: list[float]) -> dict[str, float]:
    """The last revolution's mean :func:`dilute_share` of the fines and the large grains at each threshold."""
    case = DrumCase(case_path)
    times = fraction_window(case)
    volumes = case.mesh.volumes
    row: dict[str, float] = {"revolutions_from": times[0] / case.period,
                             "revolutions_to": times[-1] / case.period, "n_times": len(times)}
    roles = dict(zip(fines_and_large(case), ("fines", "large")))
    for threshold in thresholds:
        shares = [dilute_share({p: case.field(f"alpha.{p}", t) for p in roles}, volumes,
                               threshold) for t in times]
        for p, role in roles.items():
            row[f"{role}_below_{threshold:g}"] = float(np.mean([s[p] for s in shares]))
    return row


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="+", help="variants of scripts/segregation_study.py")
    parser.add_argument("--threshold", type=float, nargs="+", default=[0.2, 0.05])
    parser.add_argument("--study-workdir", type=Path, default=Path("run/segregation_study"))
    parser.add_argument("--workdir", type=Path, default=Path("run/dilute_share"))
    parser.add_argument("-o", "--output", type=Path, default=Path("docs/results/dilute_share.csv"))
    args = parser.parse_args(argv)
    for t in args.threshold:
        if not 0 < t < 1:
            parser.error(f"parameter '--threshold' must lie in (0, 1), got {t}")
    rows = []
    for name in args.names:
        row = {"variant": name, **measure(case_of(name, args.study_workdir, args.workdir),
                                          args.threshold)}
        rows.append(row)
        print(" | ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}"
                         for k, v in row.items()), flush=True)
    merge_table(args.output, rows, "variant")
    return 0


if __name__ == "__main__":
    sys.exit(main())
