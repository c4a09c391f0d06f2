#!/usr/bin/env python3
"""The stress partitions side by side: the core's build-up, the spray and the DEM.

For each scene of :data:`ROWS` and each partition of the segregation force
(the contact pressure's gradient, and the weight ungated, under the
frictional gate and under the packing gate; ``src/ solidSolidSegregation``,
docs/segregation.md), the variant of ``scripts/segregation_study.py`` that
runs it gives, from the study's table (``docs/results/segregation_study.csv``):

- ``RI``: the radial index about the bed's centroid over the first and over
  the last revolution run (its number in brackets, or its span where the
  run stopped part-way), and the run's status
  when it did not finish (diverged, interrupted);
- ``Lacey``: the Lacey index over the last revolution run;
- ``large grains below 0.2``: the large grains' share of their volume where
  the solids fraction is below 0.2, from ``docs/results/dilute_share.csv``
  (``scripts/dilute_share.py``, its last revolution).

A variant in neither table is ``-``. A scene with a DEM reference has its
grains' revolution means (``docs/results/dem/<scene>/core_revolutions.csv``,
``indices.csv``) over revolutions 1, 2 and the last in the last column.

Usage::

    python scripts/partition_table.py [-o docs/results/partition_table.csv]
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from postprocess.tables import markdown_table, write_table  # noqa: E402
from segregation_study import VARIANTS  # noqa: E402

RESULTS = ROOT / "docs" / "results"
#: partition -> what its variants' names add to a scene's contact-partition variant
SUFFIXES = {"contact partition": "", "weight, ungated": ", weight partition",
            "weight, frictional gate": ", gated weight partition",
            "weight, packing gate": ", weight partition, packing gate"}
PARTITIONS = tuple(SUFFIXES)
#: scene -> (its contact-partition variant, the DEM scene that judges it or ""; the
#: scaled drum's contact variant is its own, the others' variants add the suffix to
#: "<scene's prefix>, default closures")
SCENES = {"size": ("default closures, 5456 cells", ""),
          "scaled drum": ("scaled drum, default closures", "scaled_size_dem"),
          "fill 10 %": ("fill 10 %, default closures", ""),
          "scaled fill": ("scaled fill, default closures", "scaled_fill_dem")}
#: the contact-partition variant where it is not the base name's
CONTACT_VARIANTS = {"scaled drum": "scaled drum, default closures, sieving above 1/s"}


def _variants(scene: str) -> dict[str, str]:
    """``{partition: its variant}`` of a scene, those that the study has."""
    base = SCENES[scene][0]
    named = {partition: base + suffix for partition, suffix in SUFFIXES.items()}
    if scene in CONTACT_VARIANTS:
        named["contact partition"] = CONTACT_VARIANTS[scene]
    return {partition: name for partition, name in named.items() if name in VARIANTS}


#: scene -> ({partition: its variant}, the DEM scene that judges it or "")
ROWS: dict[str, tuple[dict[str, str], str]] = {
    scene: (_variants(scene), dem) for scene, (_, dem) in SCENES.items()}


def study_rows(path: Path | None = None) -> dict[str, dict[str, str]]:
    """``{variant: its row}`` of the segregation study's table."""
    path = path or RESULTS / "segregation_study.csv"
    return {r["variant"]: r for r in csv.DictReader(path.open())} if path.exists() else {}


def dem_means(folder: Path) -> tuple[dict[int, float], dict[int, float]]:
    """A DEM case's radial index and Lacey index by revolution (their revolution means)."""
    ri: dict[int, float] = {}
    if (folder / "core_revolutions.csv").exists():
        ri = {int(r["revolution"]): float(r["radial_index_centroid"])
              for r in csv.DictReader((folder / "core_revolutions.csv").open())
              if int(r["revolution"]) > 0}
    lacey: dict[int, float] = {}
    if (folder / "indices.csv").exists():
        rows = list(csv.DictReader((folder / "indices.csv").open()))
        rev = np.array([float(r["revolutions"]) for r in rows])
        values = np.array([float(r["lacey"]) for r in rows])
        for k in ri:
            inside = (rev > k - 1 + 1e-6) & (rev <= k + 1e-6)
            if inside.any():
                lacey[k] = float(values[inside].mean())
    return ri, lacey


def _revolution_label(run: float) -> str:
    """The last revolution of a run of ``run`` revolutions: its number, or the span of a part one."""
    whole = round(run)
    return str(whole) if abs(run - whole) < 0.01 else f"{run - 1:.2f}-{run:.2f}"


def _by_revolution(values: dict[int, float], fmt: str) -> str:
    """Revolutions 1, 2 and the last of ``values``, as ``value (revolution)``."""
    if not values:
        return "-"
    keys = sorted({k for k in (1, 2, max(values)) if k in values})
    return ", ".join(f"{values[k]:{fmt}} ({k})" for k in keys)


def dilute_shares(path: Path | None = None) -> dict[str, float]:
    """``{variant: the large grains' share below a solids fraction of 0.2}``."""
    path = path or RESULTS / "dilute_share.csv"
    if not path.exists():
        return {}
    return {r["variant"]: float(r["large_below_0.2"]) for r in csv.DictReader(path.open())}


def table() -> list[dict[str, str]]:
    """One row per scene and measure, one column per partition and the DEM."""
    study, spray = study_rows(), dilute_shares()
    rows = []
    for scene, (variants, dem) in ROWS.items():
        ri: dict[str, str] = {"scene": f"{scene}, RI (revolution)"}
        lacey: dict[str, str] = {"scene": f"{scene}, Lacey (revolution)"}
        below: dict[str, str] = {"scene": f"{scene}, large grains below 0.2"}
        for partition in PARTITIONS:
            row = study.get(variants.get(partition, ""))
            if row is None:
                ri[partition] = lacey[partition] = "-"
            else:
                run = float(row["revolutions"])
                last = _revolution_label(run)
                first = float(row["ri_first_rev"])      # NaN: a run resumed without its first
                ri[partition] = "- (1)" if math.isnan(first) else f"{first:+.3f} (1)"
                if run > 1.01:
                    ri[partition] += f", {float(row['ri_last_rev']):+.3f} ({last})"
                if row.get("status", "finished") != "finished":
                    ri[partition] += f"; {row['status']} at {run:.2f} rev"
                lacey[partition] = f"{float(row['lacey_last_rev']):.3f} ({last})"
            share = spray.get(variants.get(partition, ""))
            below[partition] = "-" if share is None else f"{100 * share:.1f} %"
        dem_ri, dem_lacey = dem_means(RESULTS / "dem" / dem) if dem else ({}, {})
        ri["DEM"] = _by_revolution(dem_ri, "+.3f") if dem else "none"
        lacey["DEM"] = _by_revolution(dem_lacey, ".3f") if dem else "none"
        below["DEM"] = ""
        rows += [ri, lacey, below]
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", type=Path, default=RESULTS / "partition_table.csv")
    args = parser.parse_args(argv)
    rows = table()
    write_table(args.output, rows)
    columns = ["scene", *PARTITIONS, "DEM"]
    print(markdown_table(columns, [[r[c] for c in columns] for r in rows]))
    print(f"-> {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
