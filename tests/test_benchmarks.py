"""The benchmark scripts run and report what they measured (no timing asserted)."""

from __future__ import annotations

import csv

import pytest

from conftest import requires_openfoam

pytestmark = [requires_openfoam, pytest.mark.openfoam]


@pytest.mark.slow
def test_bench_scaling_reports_every_cell_and_rank_count(tmp_path, capsys):
    from bench_scaling import main

    out = tmp_path / "scaling.csv"
    assert main(["--scene", "monodisperse", "--cells", "700", "1400", "--ranks", "1", "2",
                 "--dt", "1e-3", "--sim-time", "0.003", "-o", str(out)]) == 0
    rows = list(csv.DictReader(open(out)))
    assert [(int(r["ranks"])) for r in rows] == [1, 2, 1, 2]
    assert all(r["status"] == "finished" and int(r["steps"]) == 3 for r in rows)
    assert rows[0]["cells"] != rows[2]["cells"]      # two meshes
    assert all(float(r["wall_s_per_step"]) > 0 for r in rows)
    assert rows[0]["speed_up"] in ("", "None") and float(rows[1]["speed_up"]) > 0
    assert "speed-up" in capsys.readouterr().out


def test_bench_scaling_refuses_a_bad_count():
    from bench_scaling import main

    with pytest.raises(SystemExit):
        main(["--cells", "0"])


@pytest.mark.slow
def test_angle_study_measures_a_stopped_study_again(tmp_path):
    """--measure-only rebuilds a variant's row from its case, as the run wrote it."""
    from angle_study import main

    work, first, again = tmp_path / "w", tmp_path / "a.csv", tmp_path / "b.csv"
    assert main(["--sim-time", "1.0", "--cells", "700", "--only", "table defaults",
                 "--workdir", str(work), "-o", str(first)]) == 0
    row = next(csv.DictReader(open(first)))
    assert row["status"] == "finished" and float(row["sim_time_s"]) == pytest.approx(1.0)
    assert abs(float(row["mass_drift"])) < 1e-6
    assert main(["--measure-only", "--only", "table defaults", "--workdir", str(work),
                 "-o", str(again)]) == 0
    assert next(csv.DictReader(open(again))) == row


def test_every_angle_study_variant_is_a_valid_scene():
    from angle_study import VARIANTS
    from cases.scene import load_scene

    for name, overrides in VARIANTS.items():
        scene = "size" if len(overrides.get("phases", [None])) == 2 else "monodisperse"
        load_scene(scene, **overrides)  # a bad value raises SceneError, naming it


@pytest.mark.slow
def test_bench_profile_times_the_solver_s_sections_without_touching_the_case(tmp_path, capsys):
    import subprocess

    from bench_profile import main
    from cases.generate import generate
    from cases.scene import load_scene

    case = generate(load_scene("size", cells=700, end_time=0.1, write_interval=0.1,
                               stop_when_steady=False), tmp_path / "size")
    subprocess.run(["./Allrun"], cwd=case, check=True, capture_output=True)
    before = sorted(p.name for p in case.iterdir())
    out = tmp_path / "profile.csv"
    assert main([str(case), "--sim-time", "0.02", "-o", str(out)]) == 0
    assert sorted(p.name for p in case.iterdir()) == before
    rows = {r["section"]: r for r in csv.DictReader(open(out))}
    run = rows["time.run()"]
    assert float(run["share"]) == 1.0 and int(run["calls"]) > 1       # the steps
    pressure = rows["fvMatrix::solve.p_rgh"]
    assert 0 < float(pressure["share"]) < 1
    # its own (unprofiled) time is a part of it
    own = float(rows["time.run() (not in a section below)"]["total_s"])
    assert 0 <= own <= float(run["total_s"])
    out = capsys.readouterr().out
    assert "| fvMatrix::solve.p_rgh |" in out
    assert "| pressure (p_rgh, GAMG) |" in out         # the README's grouped table
    with pytest.raises(SystemExit):
        main([str(case), "--sim-time", "0"])


@pytest.mark.slow
def test_bench_closures_costs_every_setting_from_one_start(tmp_path, capsys):
    """scripts/bench_closures.py on the coarse mesh: each setting from the same
    start, its CPU cost a revolution, and the ratios to the first setting's."""
    from bench_closures import VARIANTS, main

    out = tmp_path / "closures.csv"
    assert main(["--cells", "1400", "--start", "0.02", "--sim-time", "0.02", "--repeats", "1",
                 "--workdir", str(tmp_path / "work"), "-o", str(out)]) == 0
    rows = list(csv.DictReader(open(out)))
    assert [r["variant"] for r in rows] == list(VARIANTS)
    assert all(int(r["steps"]) > 2 and float(r["cpu_s_per_rev"]) > 0 for r in rows)
    assert float(rows[0]["cost_ratio"]) == pytest.approx(1.0)
    # every setting started from the start case's written time
    assert all((tmp_path / "work" / f"setting{k}_1" / "0.02").is_dir()
               for k in range(len(VARIANTS)))
    assert "cost / the first's" in capsys.readouterr().out


def test_bench_closures_refuses_a_bad_repeat_count():
    from bench_closures import main

    with pytest.raises(SystemExit):
        main(["--repeats", "0"])
