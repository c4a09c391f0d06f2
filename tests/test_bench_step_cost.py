"""scripts/bench_step_cost.py: a step's CPU cost of finished runs, measured back to back."""

from __future__ import annotations

import csv
import json
import subprocess

import pytest

from conftest import requires_openfoam


def test_a_steps_cost_leaves_out_the_start_up():
    from bench_step_cost import StepCostError, cpu_ms_per_step

    log = "ExecutionTime = 4.0 s\nTime = 1\nExecutionTime = 4.2 s\nExecutionTime = 4.6 s\n"
    assert cpu_ms_per_step(log) == pytest.approx(300.0)
    with pytest.raises(StepCostError, match="fewer than 2"):
        cpu_ms_per_step("ExecutionTime = 4.0 s\n")


def test_a_case_not_run_is_refused_by_name(tmp_path, capsys):
    from bench_step_cost import main

    case = tmp_path / "case"
    case.mkdir()
    with pytest.raises(SystemExit, match="case: no scene.json"):
        main([str(case), "-o", str(tmp_path / "out.csv")])
    (case / "scene.json").write_text(json.dumps({"n_procs": 2}))
    with pytest.raises(SystemExit, match="runs on 2 ranks"):
        main([str(case), "-o", str(tmp_path / "out.csv")])
    (case / "scene.json").write_text(json.dumps({"n_procs": 1}))
    with pytest.raises(SystemExit, match="not recorded, not finished"):
        main([str(case), "-o", str(tmp_path / "out.csv")])
    with pytest.raises(SystemExit, match="given twice"):
        main([str(case), str(case), "-o", str(tmp_path / "out.csv")])
    with pytest.raises(SystemExit) as err:
        main([str(case), "--steps", "1"])
    assert err.value.code == 2 and "at least 2" in capsys.readouterr().err
    assert not (tmp_path / "out.csv").exists()


@requires_openfoam
@pytest.mark.openfoam
@pytest.mark.slow
def test_two_runs_measured_back_to_back_leave_the_cases_as_they_were(tmp_path):
    from cases.generate import generate
    from cases.scene import load_scene
    from bench_step_cost import main

    cases = []
    for name, outer in (("three", 3), ("one", 1)):
        case = generate(load_scene("size", cells=700, end_time=0.02, write_interval=0.02,
                                   stop_when_steady=False, n_outer_correctors=outer),
                        tmp_path / name)
        subprocess.run(["./Allrun"], cwd=case, check=True, capture_output=True)
        cases.append(case)
    before = [sorted(p.name for p in c.iterdir()) for c in cases]
    out = tmp_path / "cost.csv"
    assert main([*map(str, cases), "--steps", "6", "--rounds", "1", "-o", str(out)]) == 0
    assert [sorted(p.name for p in c.iterdir()) for c in cases] == before
    with open(out) as f:
        rows = list(csv.DictReader(f))
    assert [r["case"] for r in rows] == [str(c) for c in cases]
    status = json.loads((cases[0] / "postProcessing" / "run_status.json").read_text())
    expected = status["steps_total"] / status["sim_seconds_total"] * status["period"]
    assert float(rows[0]["steps_per_rev"]) == pytest.approx(expected)
    assert float(rows[0]["relative_to_first"]) == 1.0
    # one outer corrector a step costs less than three
    assert float(rows[1]["cpu_ms_per_step"]) < float(rows[0]["cpu_ms_per_step"])
    for r in rows:
        assert float(r["cpu_s_per_rev"]) == pytest.approx(
            float(r["cpu_ms_per_step"]) / 1e3 * float(r["steps_per_rev"]))
    # side by side: the same steps as two copies at once; and decomposed on two ranks
    pair = tmp_path / "pair.csv"
    assert main([str(cases[1]), "--steps", "6", "--rounds", "1", "--side-by-side",
                 "--two-ranks", "-o", str(pair)]) == 0
    with open(pair) as f:
        rows = list(csv.DictReader(f))
    assert [r["mode"] for r in rows] == ["alone", "side by side", "2 ranks"]
    assert float(rows[0]["relative_to_first"]) == 1.0
    for r in rows:
        assert float(r["relative_to_first"]) == pytest.approx(
            float(r["cpu_ms_per_step"]) / float(rows[0]["cpu_ms_per_step"]))
    assert [sorted(p.name for p in c.iterdir()) for c in cases] == before


def test_the_table_names_the_mode_only_where_cases_ran_side_by_side():
    from bench_step_cost import markdown

    row = {"case": "run/x/a", "steps_per_rev": 6000.0, "cpu_ms_per_step": 170.0,
           "cpu_s_per_rev": 1020.0, "relative_to_first": 1.0}
    assert markdown([row]).splitlines()[2] == "| `a` | 6000 | 170.0 | 1020 | 1.00 |"
    paired = markdown([{**row, "mode": "alone"},
                       {**row, "mode": "side by side", "relative_to_first": 1.02}])
    assert paired.splitlines()[0].startswith("| case | mode | steps a revolution |")
    assert paired.splitlines()[3] == "| `a` | side by side | 6000 | 170.0 | 1020 | 1.02 |"
