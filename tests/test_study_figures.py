"""scripts/study_figures.py on a short real run of the size scene."""

from __future__ import annotations

import csv
import math
import shutil

import pytest

from conftest import requires_openfoam, run

pytestmark = [requires_openfoam, pytest.mark.openfoam]


def test_figures_and_table_from_what_has_run(tmp_path, coarse_case):
    from cases.generate import generate
    from cases.scene import load_scene
    from study_figures import study_figures

    scene = load_scene("size", cells=1400, end_time=0.2, write_interval=0.1,
                       stop_when_steady=False)
    cases = tmp_path / "cases"
    case = generate(scene, cases / "size")
    shutil.copytree(coarse_case / "constant" / "polyMesh", case / "constant" / "polyMesh")
    run(["./Allrun"], case, "Allrun")  # run, report, indices

    out = tmp_path / "study"
    rows = {r["scene"]: r for r in study_figures(cases, out)}
    assert (out / "fig2-3_size.png").stat().st_size > 10_000
    assert not (out / "fig6-7_fill.png").exists()
    assert rows["size"]["revolutions"] == pytest.approx(0.2 / 30, rel=1e-6)
    assert 0.9 < rows["size"]["lacey"] <= 1.05  # a well-mixed start
    assert rows["density"]["run"] == "not run" and math.isnan(rows["density"]["lacey"])
    table = list(csv.DictReader(open(out / "study_vs_ours.csv")))
    assert [r["scene"] for r in table] == ["size", "density", "fill10", "fill15", "fill20"]
