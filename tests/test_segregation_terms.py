"""scripts/segregation_terms.py on the archived fill 10 % run: what holds the flowing layer up.

The fill scenes' fines (light) rise out of the flowing layer although their
stress partition pushes them in (docs/segregation.md, "The fill scenes"):
in the layer the contact pressure holds only a small part of the solids'
weight, so the partition, which acts on its gradient, is weaker than the
light grains' buoyancy, which acts on the weight. The test restarts the
archived run for a few steps with the closures' fields written and checks
those measures.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from cases.restart import restore
from conftest import requires_openfoam

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))

import segregation_terms as terms  # noqa: E402

ARCHIVE = ROOT / "docs" / "results" / "segregation" / "fill_10____default_closures.tar.xz"


@requires_openfoam
@pytest.mark.skipif(not ARCHIVE.exists(), reason="the fill 10 % archive is not in this checkout")
def test_the_layer_is_held_up_by_more_than_its_contact_pressure(tmp_path):
    case = tmp_path / "fill10"
    t = restore(ARCHIVE, case)
    pair, lift, sign = terms.pair_names(terms.DrumCase(case))
    assert (pair, lift, sign) == ("caco3AndAl2o3", "caco3InAl2o3", -1.0)
    row = terms.terms(terms.diagnostic_copy(case, t, 0.02, tmp_path / "copy"))
    # the passive bed: its contact pressure holds most of its weight
    assert 0.7 < row["passive_contact_support"] < 1.1
    # the flowing layer: it holds well under half
    assert 0 < row["layer_contact_support"] < 0.5
    # in the layer the partition pushes the light fines in, their buoyancy out, harder
    assert row["layer_partition_slip_normal_mm_s"] > 0 > row["layer_buoyancy_slip_normal_mm_s"]
    assert abs(row["layer_buoyancy_slip_normal_mm_s"]) > row["layer_partition_slip_normal_mm_s"]
    assert row["layer_slip_normal_mm_s"] < 0


GATED = (ROOT / "docs" / "results" / "segregation"
         / "default_closures__5456_cells__gated_weight_partition.tar.xz")


@requires_openfoam
@pytest.mark.skipif(not GATED.exists(), reason="the gated size-scene archive is not in this checkout")
def test_the_frictional_gate_fades_the_partition_in_the_layer_not_in_the_bed(tmp_path):
    """The size scene under the weight partition, gate frictional (pf/p).

    The passive bed is packed: the frictional pressure carries its contact
    pressure and the gate is near 1. The flowing layer dilates towards
    alphaMinFriction, the collisions carry part of its pressure, and the
    gate falls; the partition of the weight still pushes the fines in.
    """
    case = tmp_path / "size"
    t = restore(GATED, case)
    row = terms.terms(terms.diagnostic_copy(case, t, 0.02, tmp_path / "copy"))
    assert row["passive_sieve_gate"] > 0.9
    assert 0 < row["layer_sieve_gate"] < 0.8
    assert row["layer_alpha"] < row["passive_alpha"]
    assert row["layer_partition_slip_normal_mm_s"] > 0
