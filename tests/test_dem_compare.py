"""scripts/dem_compare.py on synthetic cases: a case against itself, against its phases swapped,
and against a case that does not exist.

The cases are reduced-level case folders of ``scaled_size`` (its output
raster as the mesh) with a layered bed written at 8 times a revolution,
no run and no OpenFOAM: the layered fines' share c is 0 or 1 (fractional
in the cells the interface cuts), so that swapping the phases gives
1 - c, whose L1 against c is known cell by cell.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from dem_compare import (COLUMNS, Measured, ModelCase, compare_all, figure, l1_c, measure_case,
                         parse_model, steady_text, window)

#: writes per revolution of the synthetic cases
WRITES = 8


def _write_case(folder: Path, revolutions: float) -> Path:
    """A layered scaled_size bed, the same at every write over ``revolutions``."""
    from cases.generate import generate
    from cases.scene import load_scene
    from reduced.case import build, initial_concentration, write_time
    from reduced.grid import write_poly_mesh

    scene = load_scene("scaled_size", model="reduced", initial_state="layered", cells=600,
                       reduced_cells_across_layer=2, reduced_writes_per_revolution=WRITES)
    generate(scene, folder)
    model = build(scene)
    write_poly_mesh(model.output, folder)
    c = initial_concentration(scene, model)
    for k in range(int(round(revolutions * WRITES)) + 1):
        write_time(folder, k * scene.period / WRITES, model, c, 0)
    return folder


def _swapped(src: Path, dst: Path) -> Path:
    """A copy of ``src`` with the two solids' fields exchanged at every time."""
    shutil.copytree(src, dst)
    for folder in dst.iterdir():
        if (folder / "alpha.small").is_file():
            for field in ("alpha", "U"):
                small, large = folder / f"{field}.small", folder / f"{field}.large"
                small.rename(folder / "tmp")
                large.rename(small)
                (folder / "tmp").rename(large)
    return dst


@pytest.fixture(scope="module")
def cases(tmp_path_factory) -> dict[str, Path]:
    root = tmp_path_factory.mktemp("dem_compare")
    reference = _write_case(root / "reference", 2.0)
    return {"reference": reference, "swapped": _swapped(reference, root / "swapped"),
            "short": _write_case(root / "short", 1.5)}


@pytest.fixture(scope="module")
def measured(cases) -> dict[str, Measured]:
    return {name: measure_case(path) for name, path in cases.items()}


def test_a_case_against_itself_scores_zero_and_its_swapped_phases_the_known_l1(cases, measured):
    ref, swapped = measured["reference"], measured["swapped"]
    times = window(ref.times, ref.times[-1], ref.case.period)
    assert len(times) == WRITES
    same, mixed = l1_c(ref.case, ref.case, times, times)
    assert same == 0.0
    assert mixed > 0.3                      # a layered bed is far from a uniform one
    l1, _ = l1_c(swapped.case, ref.case, times, times)
    # c against 1 - c: the area-weighted mean of |2c - 1| over the bed cells
    t = times[-1]
    a_s, a_l = (ref.case.field(f"alpha.{p}", t) for p in ("small", "large"))
    bed = a_s + a_l > 0.3
    c = a_s[bed] / (a_s + a_l)[bed]
    areas = ref.case.mesh.areas[bed]
    assert l1 == pytest.approx(float(np.sum(areas * np.abs(2 * c - 1)) / areas.sum()), rel=1e-9)
    assert l1 > 0.5


def test_swapping_the_phases_flips_the_radial_index_and_keeps_the_bed(measured):
    ref, swapped = measured["reference"], measured["swapped"]
    for t in ref.times:
        a, b = ref.values[t], swapped.values[t]
        assert b["radial_index"] == pytest.approx(-a["radial_index"], abs=1e-12)
        assert b["angle_deg"] == pytest.approx(a["angle_deg"], abs=1e-9)
    assert math.isfinite(ref.values[ref.times[-1]]["lacey"])
    # the reduced raster's analytic surface (30.4 deg), the bed flowing downhill at its top
    assert ref.mean("angle_deg", ref.times) == pytest.approx(30.4, abs=2.0)
    assert ref.mean("surface_speed_mps", ref.times) > 0


def test_steady_state_needs_a_revolution_of_the_revolution_mean(measured):
    assert steady_text(measured["reference"]) == "1.00"       # constant from the start
    assert steady_text(measured["short"]) == "not steady after 1.50"


def test_the_table_has_its_columns_and_reports_a_missing_case(cases, tmp_path):
    models = [ModelCase("swapped", cases["swapped"], "scaled_size"),
              ModelCase("shorter", cases["short"], "scaled_size"),
              ModelCase("not run", tmp_path / "scaled_size_absent", "scaled_size", "multi-fluid")]
    rows, pairs = compare_all(models, {"scaled_size": cases["reference"]})
    assert [r["label"] for r in rows] == ["DEM (LAMMPS, coarse-grained)", "swapped", "shorter",
                                          "not run"]
    for r in rows:
        assert tuple(r) == COLUMNS
    dem, swapped, short, missing = rows
    assert dem["l1_c"] == "0" and dem["revolutions"] == "2.00"
    assert float(swapped["l1_c"]) > 0.5 and swapped["window_rev"] == "1.00-2.00"
    assert float(swapped["radial_index"]) == pytest.approx(-float(swapped["radial_index_dem"]),
                                                           abs=2e-3)
    # the shorter case is compared over the last revolution both cover
    assert short["window_rev"] == "0.50-1.50" and float(short["l1_c"]) == 0.0
    assert missing["status"] == "missing" and missing["level"] == "multi-fluid"
    assert "no case directory" in missing["note"] and missing["angle_deg"] == ""
    path = figure(tmp_path / "compare.png", pairs)
    assert path.stat().st_size > 10_000


def test_a_model_argument_names_its_scene_from_its_folder(tmp_path):
    model = parse_model(f"dense closures={tmp_path / 'scaled_density_dense'}")
    assert (model.label, model.scene) == ("dense closures", "scaled_density")
    with pytest.raises(ValueError, match="LABEL=PATH"):
        parse_model("no-equals-sign")
    with pytest.raises(ValueError, match="not one of"):
        parse_model(f"x={tmp_path / 'fill15'}")


def test_a_checkout_without_the_dem_cases_keeps_the_table(tmp_path, monkeypatch):
    """No DEM case on disk and no archive of its fields: every scene's rows stay as they were."""
    import dem_study
    from dem_compare import RESULTS, main
    from postprocess.tables import read_table

    monkeypatch.setattr(dem_study, "ARCHIVE", tmp_path / "no archives")

    table = tmp_path / "dem_compare.csv"
    shutil.copy(RESULTS / "dem_compare.csv", table)
    before = read_table(table)
    assert main(["--no-reduced", "--dem-root", str(tmp_path / "none"), "-o", str(table),
                 "--workdir", str(tmp_path / "work")]) == 0
    assert read_table(table) == before and len(before) > 4


def test_a_dem_case_not_on_disk_is_measured_from_its_fields_archive(cases, measured, tmp_path,
                                                                     monkeypatch):
    """dem_study packs every time's fields; dem_compare restores and measures them the same."""
    import dem_study
    from cases.restart import pack
    from dem_compare import dem_case_or_archive

    monkeypatch.setattr(dem_study, "ARCHIVE", tmp_path / "dem")
    pack(cases["reference"], tmp_path / "dem" / "scaled_size_dem" / dem_study.FIELDS,
         thinned_from=0.0, keep=("alpha.*", "U.*"))
    absent = tmp_path / "cases" / "scaled_size_dem"
    restored = dem_case_or_archive(absent, tmp_path / "work")
    assert restored == tmp_path / "work" / "scaled_size_dem"
    again = measure_case(restored)
    assert again.times == pytest.approx(measured["reference"].times)
    for key in ("radial_index", "lacey"):
        assert np.allclose(again.series(key), measured["reference"].series(key), equal_nan=True)
    # a case on disk is used as it is
    assert dem_case_or_archive(cases["reference"], tmp_path / "work") == cases["reference"]


def test_a_multifluid_run_not_on_disk_is_measured_from_its_archive(cases, measured, tmp_path,
                                                                   monkeypatch):
    """segregation_study packs a run's last revolution (the fractions alone, as
    before its DEM-judged scenes kept the velocities); dem_compare restores it
    and measures that revolution as on disk, with no steady-state verdict."""
    import segregation_study
    from cases.restart import pack
    from dem_compare import multifluid_case_or_archive

    monkeypatch.setattr(segregation_study, "FIGURES", tmp_path / "segregation")
    reference, full = cases["reference"], measured["reference"]
    period = full.case.period
    pack(reference, segregation_study.archive_of(reference), thinned_from=full.times[-1] - period)
    restored = multifluid_case_or_archive(tmp_path / "run" / reference.name, tmp_path / "work")
    assert restored == tmp_path / "work" / reference.name
    again = measure_case(restored)
    # the initial state, then the last revolution
    last = [0.0] + window(full.times, full.times[-1], period + 1e-6)
    assert again.times == pytest.approx(last) and len(last) == WRITES + 2
    for key in ("radial_index", "lacey", "angle_deg"):
        assert np.allclose(again.series(key), [full.values[t][key] for t in last],
                           equal_nan=True)
    assert steady_text(again) == "archive: last revolution"
    assert steady_text(full) != "archive: last revolution"


def test_a_call_for_one_dem_scene_keeps_the_other_s_row(tmp_path, monkeypatch):
    """dem_study.py SCENE (or a checkout without a case) replaces that row alone, in place."""
    import dem_study
    from postprocess.tables import read_table, write_table

    kept = [{"scene": "scaled_size_dem", "lacey": "0.695"},
            {"scene": "scaled_density_dem", "lacey": "0.800"}]
    monkeypatch.setattr(dem_study, "TABLE", write_table(tmp_path / "dem_study.csv", kept))
    monkeypatch.setattr(dem_study, "ROOT", tmp_path)
    (tmp_path / "cases" / "scaled_density_dem").mkdir(parents=True)
    (tmp_path / "cases" / "scaled_density_dem" / "scene.json").write_text("{}")
    monkeypatch.setattr(dem_study, "row_of", lambda name: {"scene": name, "lacey": "0.884"})
    assert dem_study.main(["scaled_density_dem", "--table-only"]) == 0
    rows = read_table(dem_study.TABLE)
    assert rows == [kept[0], {"scene": "scaled_density_dem", "lacey": "0.884"}]
    dem_study.TABLE.unlink()        # no table yet: the measured row alone
    assert dem_study.main(["scaled_density_dem", "--table-only"]) == 0
    assert read_table(dem_study.TABLE) == [{"scene": "scaled_density_dem", "lacey": "0.884"}]
