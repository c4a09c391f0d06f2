"""scripts/percolation_column.py: the column at rest, what carries its weight, and the shear cell's percolation."""

from __future__ import annotations

import csv

import pytest

from conftest import requires_openfoam

pytestmark = [requires_openfoam, pytest.mark.openfoam]


@pytest.mark.slow
def test_the_frictional_viscosity_not_the_contact_pressure_holds_a_column_at_rest(tmp_path):
    """After settling, the contact pressure at the floor is several times the
    bed's weight under the scene's viscosity cap (1000 m2/s) and within a factor 2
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
    assert ratios[1000.0] > 3, ratios
    assert 0.5 < ratios[0.01] < 2, ratios


SHEAR_CELL = ["--lid-speed", "0.1", "--alpha", "0.56", "--cells", "24", "--height", "0.024",
              "--settle", "0.5", "--sim-time", "0.5", "--max-nut", "0.01",
              "--shear-rate-floor", "0.1", "--max-delta-t", "2e-4"]


def _percolation_rows(tmp_path, name: str, *extra: str) -> list[dict]:
    from percolation_column import main

    out = tmp_path / f"{name}.csv"
    assert main([*SHEAR_CELL, *extra, "--workdir", str(tmp_path / name), "-o", str(out)]) == 0
    return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(open(out))][1:]


@pytest.mark.slow
def test_a_sheared_cells_fines_sink_through_the_large_at_the_closures_speed(tmp_path):
    """In a shear cell (a lid at 0.1 m/s over a 24 mm bed of the size scene's
    mixture) the contact pressure carries the weight and the fines sink
    through the large grains at the partition force's speed over the pair's
    drag, (phi_s - f_s) alpha rho g / K, to 2 % in the bed's middle half.
    With MULES's extremaCoeff 1 the two centroids part at the rate the
    solids' fluxes carry them, to 2 % (before
    scripts/patches/reactingMultiphaseSystem-alphaSubCycleOldTime.patch,
    3 times that rate under 2 alpha sub-cycles and 3 outer correctors).
    Under the scenes' extremaCoeff 0 MULES holds the parting back, to at
    least half the fluxes' rate and never beyond it."""
    free = _percolation_rows(tmp_path, "extrema1", "--mules-extrema-coeff", "1")
    for r in free:
        assert r["w_interior_mm_s"] < 0
        assert r["w_interior_mm_s"] == pytest.approx(r["w_predicted_mm_s"], rel=0.02)
        assert r["rate_mm_s"] < 0
        assert r["rate_mm_s"] == pytest.approx(r["flux_rate_mm_s"], rel=0.02)
    held = _percolation_rows(tmp_path, "extrema0")
    for r in held[1:]:
        assert 0.5 < r["rate_mm_s"] / r["flux_rate_mm_s"] < 1.0, r
