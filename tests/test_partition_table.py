"""scripts/partition_table.py: the partitions' table from the study's and the spray's tables."""

from __future__ import annotations

import csv

import partition_table as pt
import segregation_study as study


def _write(path, rows):
    with path.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def test_every_variant_of_the_table_is_one_of_the_study():
    named = [v for variants, _ in pt.ROWS.values() for v in variants.values()]
    assert set(named) <= set(study.VARIANTS)
    assert all(set(variants) <= set(pt.PARTITIONS) for variants, _ in pt.ROWS.values())


def test_the_cells_come_from_the_study_the_spray_and_the_dem(tmp_path, monkeypatch):
    gated = pt.ROWS["scaled drum"][0]["weight, frictional gate"]
    packed = pt.ROWS["scaled drum"][0]["weight, packing gate"]
    _write(tmp_path / "segregation_study.csv",
           [{"variant": gated, "status": "finished", "revolutions": "5.0000001",
             "ri_first_rev": "0.085", "ri_last_rev": "0.365", "lacey_last_rev": "0.69"},
            {"variant": packed, "status": "diverged", "revolutions": "1.5",
             "ri_first_rev": "0.155", "ri_last_rev": "0.351", "lacey_last_rev": "0.66"}])
    _write(tmp_path / "dilute_share.csv", [{"variant": gated, "large_below_0.2": "0.06"}])
    dem = tmp_path / "dem" / pt.ROWS["scaled drum"][1]
    dem.mkdir(parents=True)
    _write(dem / "core_revolutions.csv",
           [{"revolution": k, "radial_index_centroid": v} for k, v in
            ((0, 0.0), (1, 0.16), (2, 0.39), (3, 0.41))])
    _write(dem / "indices.csv", [{"revolutions": r, "lacey": l} for r, l in
                                 ((0.5, 0.9), (1.0, 0.8), (1.5, 0.7), (2.5, 0.6), (3.0, 0.5))])
    monkeypatch.setattr(pt, "RESULTS", tmp_path)
    rows = {r["scene"]: r for r in pt.table()}
    ri = rows["scaled drum, RI (revolution)"]
    assert ri["weight, frictional gate"] == "+0.085 (1), +0.365 (5)"
    assert ri["contact partition"] == "-"
    assert ri["weight, packing gate"] == "+0.155 (1), +0.351 (0.50-1.50); diverged at 1.50 rev"
    assert ri["DEM"] == "+0.160 (1), +0.390 (2), +0.410 (3)"
    lacey = rows["scaled drum, Lacey (revolution)"]
    assert lacey["weight, frictional gate"] == "0.690 (5)"
    assert lacey["DEM"] == "0.850 (1), 0.700 (2), 0.550 (3)"
    assert rows["scaled drum, large grains below 0.2"]["weight, frictional gate"] == "6.0 %"
    assert rows["size, RI (revolution)"]["DEM"] == "none"
