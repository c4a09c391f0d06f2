"""scripts/percolation_column.py: the column at rest, and what carries its weight."""

from __future__ import annotations

import csv

import pytest

from conftest import requires_openfoam

pytestmark = [requires_openfoam, pytest.mark.openfoam]


@pytest.mark.slow
def test_the_frictional_viscosity_not_the_contact_pressure_holds_a_column_at_rest(tmp_path):
    """After settling, the contact pressure at the floor is far from the bed's
    weight under the scene's viscosity cap (1000 m2/s) and within a factor 2
    of it under a cap of 0.01 m2/s: at rest the frictional viscosity, not the
    contact pressure, holds the compacted column (docs/segregation.md)."""
    from percolation_column import main

    ratios = {}
    for cap in (1000.0, 0.01):
        out = tmp_path / f"column_{cap}.csv"
        assert main(["--max-nut", str(cap), "--settle", "1", "--sim-time", "0.1",
                     "--workdir", str(tmp_path / str(cap)), "-o", str(out)]) == 0
        rows = list(csv.DictReader(open(out)))
        assert len(rows) >= 10 and all(abs(float(r["gap_mm"])) < 24 for r in rows)
        ratios[cap] = float(rows[0]["floor_pressure_pa"]) / float(rows[0]["weight_pa"])
    assert ratios[1000.0] > 10, ratios
    assert 0.5 < ratios[0.01] < 2, ratios
