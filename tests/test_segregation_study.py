"""scripts/segregation_study.py: its names, its scenes and its table (no solver run)."""

from __future__ import annotations

import math
import shutil
import tarfile
from pathlib import Path

import pytest

import segregation_study as study
from conftest import requires_openfoam

ROOT = Path(__file__).resolve().parent.parent
TABLE = ROOT / "docs" / "results" / "segregation_study.csv"


def test_an_unknown_variant_is_refused_before_anything_is_written(tmp_path):
    out = tmp_path / "table.csv"
    shutil.copy(TABLE, out)
    before = out.read_text()
    with pytest.raises(SystemExit) as err:
        study.main(["--only", "no such variant", "-o", str(out), "--workdir", str(tmp_path)])
    assert "no such variant" in str(err.value)
    assert out.read_text() == before
    assert not (tmp_path / "no_such_variant").exists()


def test_the_variants_scenes_carry_their_closures():
    dense = study.variant_scene("dense closures", 1400, 2.0)
    former = study.variant_scene("former default (hindrance 1e5)", 1400, 2.0)
    assert dense.solid_drag_model == "solidSolidEffectiveViscosity"
    assert dense.segregation_stress_fraction == "sizeRatioPower"
    assert dense.solid_hindrance_coefficient == 0.0 and dense.solid_drag_cd == 0.02
    assert former.solid_drag_model == "solidSolidSyamlal" and former.solid_hindrance_coefficient == 1e5
    assert dense.end_time == pytest.approx(2 * dense.period)
    assert study.variant_scene("dense closures, 5456 cells", 1400, 2.0).cells == 5500


def test_the_markdown_has_a_row_per_measured_variant():
    text = study.markdown(TABLE)
    lines = text.splitlines()
    assert lines[0].startswith("| variant |") and "RI rev 1" in lines[0]
    names = [line.split("|")[1].strip() for line in lines[2:]]
    assert "dense closures" in names and all(n in study.VARIANTS for n in names)


@pytest.mark.slow
@pytest.mark.openfoam
@requires_openfoam
def test_a_variant_is_packed_and_another_checkout_runs_it_on(tmp_path, monkeypatch, capsys):
    """The archive of a run (docs/results/segregation/) restores into an empty work folder."""
    monkeypatch.setattr(study, "FIGURES", tmp_path / "figures")
    table = tmp_path / "table.csv"
    common = ["--only", "default closures", "--cells", "700", "-o", str(table)]
    here, there = tmp_path / "here", tmp_path / "there"
    assert study.main([*common, "--revolutions", "0.005", "--workdir", str(here)]) == 0
    packed = tmp_path / "figures" / "default_closures.tar.xz"
    with tarfile.open(packed) as tar:   # the core series goes with it
        assert "postProcessing/core.csv" in tar.getnames()
    # elsewhere, asked for twice the revolutions: restored, then run on
    assert study.main([*common, "--revolutions", "0.01", "--workdir", str(there)]) == 0
    assert "default_closures: restored from" in capsys.readouterr().out
    times = sorted(float(p.name) for p in (there / "default_closures").iterdir()
                   if p.name.replace(".", "").isdigit())
    assert times == pytest.approx([0.0, 0.15, 0.3])     # the archived time, then on
    row = next(r for r in study.read_table(table) if r["variant"] == "default closures")
    assert float(row["revolutions"]) == pytest.approx(0.01)
    assert math.isfinite(float(row["ri_first_rev"]))


def test_a_core_series_with_missing_writes_is_told():
    """Writes every 0.5 s to 12.685 s (a stop off the grid): 26 regular ones."""
    import numpy as np

    from postprocess.io import series_gaps

    whole = np.append(np.arange(0, 12.51, 0.5), 12.685)
    assert series_gaps(whole, 0.5) == 0
    resumed = np.concatenate([[0.0], whole[whole >= 5.5]])      # an archive's last revolution
    assert series_gaps(resumed, 0.5) == 10


def test_a_run_restored_without_its_core_series_reports_no_first_revolution(tmp_path, monkeypatch):
    """An archive packed before the core series went with it (kappa 2): its last revolution only."""
    from cases.restart import restore

    monkeypatch.setattr(study, "FIGURES", tmp_path / "figures")
    name = "scaled drum, default closures, kappa 2"
    case = tmp_path / "case"
    restore(ROOT / "docs" / "results" / "segregation" / "scaled_drum__default_closures__kappa_2.tar.xz",
            case)
    assert not (case / "postProcessing" / "core.csv").exists()
    row = study.measure_variant(name, case, 4.0)
    kept = next(r for r in study.read_table(TABLE) if r["variant"] == name)
    assert math.isnan(row["ri_first_rev"]) and math.isnan(row["tau_rev"])
    assert math.isnan(row["tau_smoothed_rev"])
    # the last revolution is all there: as measured with every time on disk
    assert row["ri_last_rev"] == pytest.approx(float(kept["ri_last_rev"]), abs=1e-3)
