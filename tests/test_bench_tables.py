"""The benchmark and study scripts' tables of their docs/ pages, from their CSVs (no OpenFOAM run)."""

from __future__ import annotations

from postprocess.tables import write_table


def test_timestep_markdown_names_each_setting_and_marks_the_default(tmp_path, capsys):
    from bench_timestep import main

    rows = [
        {"variant": "fixed dt 1e-3 (study)", "steps": 3000, "mean_dt_s": 1e-3,
         "wall_s_per_rev": 5394.8, "mass_drift": -4.1e-16, "max_solids": 0.55,
         "speed_up_vs_fixed": 1.0},
        {"variant": "maxCo 1", "steps": 616, "mean_dt_s": 4.87e-3, "wall_s_per_rev": 900.2,
         "mass_drift": -6.2e-16, "max_solids": 0.55, "speed_up_vs_fixed": 5.993},
    ]
    table = tmp_path / "bench.csv"
    write_table(table, rows)
    assert main(["--markdown", "-o", str(table)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[2] == ("| fixed dt 1e-3 (study) | 3000 | 1.0e-03 s | 5395 | 1.0 | -4.1e-16"
                        " | 0.550 |")
    assert lines[3].startswith("| maxCo 1, maxDeltaT 5e-3 (default) | 616 | 4.9e-03 s | 900 | 6.0 |")


def test_slip_markdown_gives_each_phase_s_rotation_and_the_gap(tmp_path, capsys):
    from slip_study import VARIANTS, main

    assert "C_hind 1e5 (table)" in VARIANTS and VARIANTS["C_hind 1e5 (table)"] == {}
    table = tmp_path / "slip.csv"
    write_table(table, [{"variant": "no hindrance", "rotation_small": 0.9462,
                         "rotation_large": 0.7288, "gap": 0.2174, "angle_deg": 21.19,
                         "active_layer_mm": 12.98}])
    assert main(["--markdown", "-o", str(table)]) == 0
    assert capsys.readouterr().out.splitlines()[2] == (
        "| no hindrance | 0.946 | 0.729 | +0.217 | 21.2 | 13.0 |")
    # a table with the segregation columns shows them
    write_table(table, [{"variant": "C_hind 1e5 (table)", "rotation_small": 0.896,
                         "rotation_large": 0.895, "gap": 0.001, "angle_deg": 21.9,
                         "active_layer_mm": 12.0, "lacey_window": 0.9312,
                         "radial_window": -0.0791, "depth_gap_mm": 3.07}])
    assert main(["--markdown", "-o", str(table)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].endswith("| Lacey (window) | radial (window) | depth gap [mm] |")
    assert lines[2].endswith("| 0.931 | -0.079 | +3.1 |")


def test_the_slip_study_s_table_variant_is_the_scene_table_s_size_scene():
    from cases.scene import load_scene
    from slip_study import variant_scene

    scene = variant_scene("C_hind 1e5 (table)", 1400, 10.0)
    assert scene.solid_hindrance_coefficient == load_scene("size").solid_hindrance_coefficient
    assert variant_scene("no hindrance", 1400, 10.0).solid_hindrance_coefficient == 0.0
    # the step it was measured with, whatever the table says now
    assert scene.max_delta_t == 5e-3



def test_scene_progress_rows(tmp_path):
    import json

    from scene_progress import progress_row

    assert progress_row("size", tmp_path / "size") == (
        "| size | - | - | - | not started | - | - |")
    pp = tmp_path / "size" / "postProcessing"
    pp.mkdir(parents=True)
    (pp / "run_status.json").write_text(json.dumps(
        {"status": "interrupted", "sim_time": 45.0, "wall_seconds_total": 3000.0,
         "sim_seconds_total": 45.0}))
    (pp / "indices.csv").write_text("time,revolutions,lacey\n45,1.5,0.9876\n")
    row = progress_row("size", tmp_path / "size")
    # 3000 wall s over 45 simulated s at 30 s a revolution; no velocities written
    assert row == "| size | 45.0 s | 1.50 | 2000 | interrupted | 0.988 at 1.50 rev | - |"


def test_a_scene_that_ran_elsewhere_is_read_from_its_summary(tmp_path):
    import json

    from scene_progress import progress_row

    results = tmp_path / "results"
    (results / "size").mkdir(parents=True)
    summary = {"simulated_time_s": 151.0, "revolutions": 5.03, "run_status": "interrupted",
               "wall_seconds_per_revolution": 2380.4,
               "passive_rotation_mean": {"small": 0.8381, "large": 0.8362},
               "indices": {"steady_state_time_s": {"lacey": 30.0}}}
    (results / "size" / "summary.json").write_text(json.dumps(summary))
    (results / "size" / "indices.csv").write_text("time,revolutions,lacey\n151,5.03,0.9291\n")
    # no case here: the summary's row; "steady" by the driver's test, as the
    # summary predates its stopped_because
    assert progress_row("size", tmp_path / "size", results) == (
        "| size | 151.0 s | 5.03 | 2380 | steady (summary) | 0.929 at 5.03 rev"
        " | small 0.838, large 0.836 (last-revolution mean) |")
    summary.update(stopped_because="cap", indices={})
    (results / "size" / "summary.json").write_text(json.dumps(summary))
    assert "| cap (summary) |" in progress_row("size", tmp_path / "size", results)
    assert "not started" in progress_row("density", tmp_path / "density", results)


def test_merge_table_replaces_by_key_and_keeps_the_rest_in_order(tmp_path):
    from postprocess.tables import merge_table, read_table, write_table

    path = write_table(tmp_path / "t.csv", [{"case": "b", "x": 1}, {"case": "z", "x": 2},
                                             {"case": "a", "x": 3}])
    merge_table(path, [{"case": "b", "x": 10}, {"case": "c", "x": 4}], "case",
                order=["a", "b", "c"])
    rows = read_table(path)
    # the named order first, then the rest as they came; "b" replaced, "z" kept
    assert [(r["case"], r["x"]) for r in rows] == [("a", "3"), ("b", "10"), ("c", "4"),
                                                   ("z", "2")]
    merge_table(tmp_path / "new.csv", [{"case": "q", "x": 0}], "case")
    assert read_table(tmp_path / "new.csv") == [{"case": "q", "x": "0"}]


def test_profile_groups_sum_the_outermost_sections_only(tmp_path, capsys):
    from bench_profile import grouped, main

    # a nested pair: the linear solver is inside the matrix solve, and a
    # granular-temperature solve inside the kinetic theory's correct
    rows = [
        {"section": "time.run()", "share": 1.0, "per_step_ms": 100.0},
        {"section": "fvMatrix::solve.p_rgh", "share": 0.2, "per_step_ms": 20.0},
        {"section": "lduMatrix::solver.p_rgh", "share": 0.19, "per_step_ms": 19.0},
        {"section": "multiSolidKineticTheory::correct", "share": 0.05, "per_step_ms": 5.0},
        {"section": "multiSolidKineticTheory::pPrime", "share": 0.04, "per_step_ms": 4.0},
        {"section": "fvMatrix::solve.Theta.small", "share": 0.01, "per_step_ms": 1.0},
        {"section": "fvMatrix::solve.e.air", "share": 0.03, "per_step_ms": 3.0},
        {"section": "fvMatrix::solve.e.small", "share": 0.02, "per_step_ms": 2.0},
        {"section": "time.run() (not in a section below)", "share": 0.66, "per_step_ms": 66.0},
    ]
    groups = {g["group"].split(" (")[0]: g for g in grouped(rows)}
    assert groups["pressure"]["share"] == 0.2                      # not 0.39
    assert abs(groups["kinetic theory"]["per_step_ms"] - 9.0) < 1e-12
    assert abs(groups["energy equations"]["share"] - 0.05) < 1e-12
    assert "solid-solid drag" not in groups                        # no such section
    assert groups["granular temperature solves"]["sections"] == "fvMatrix::solve.Theta.small"
    table = tmp_path / "profile.csv"
    write_table(table, rows)
    assert main(["--grouped", str(table)]) == 0
    assert "| pressure (p_rgh, GAMG) | 20.0 % | 20.0 |" in capsys.readouterr().out


def test_the_new_defaults_speed_tables_in_the_docs_are_their_csvs():
    """docs/speed_error.md pastes two tables from their CSVs: they must not drift apart."""
    from pathlib import Path

    import speed_error
    from bench_step_cost import markdown as cost_markdown
    from postprocess.tables import read_table

    root = Path(__file__).resolve().parent.parent
    page = (root / "docs" / "speed_error.md").read_text()
    speed = speed_error.markdown(root / "docs" / "results" / "speed_error_work.csv").strip()
    assert speed.splitlines()[2] in page
    # the study's own fixed step diverged at its second step: no cost a revolution
    assert speed.splitlines()[2].startswith("| fixed dt 1e-3 (study) | 5456 | 1 | diverged |")
    assert speed in page, "rerun: python scripts/speed_error.py --defaults work --markdown"
    cost = cost_markdown(read_table(root / "docs" / "results" / "step_cost_work.csv"))
    assert cost in page, "rerun bench_step_cost's markdown (docs/speed_error.md's command)"
    alpha1 = cost_markdown(read_table(root / "docs" / "results" / "step_cost_alpha1.csv"))
    assert alpha1 in page, "paste bench_step_cost's table of step_cost_alpha1.csv"
    ranks = cost_markdown(read_table(root / "docs" / "results" / "step_cost_ranks.csv"))
    assert "| side by side |" in ranks and "| 2 ranks |" in ranks
    assert ranks in page, "paste bench_step_cost's table of step_cost_ranks.csv"


def test_the_loop_levers_tables_in_stability_md_are_their_csvs():
    """docs/stability.md pastes the hard cases of one alpha sub-cycle and two outer correctors,
    and the bursts."""
    from pathlib import Path

    import stability
    import theta_bursts
    from postprocess.tables import read_table

    root = Path(__file__).resolve().parent.parent
    page = (root / "docs" / "stability.md").read_text()
    results = root / "docs" / "results"
    assert stability.markdown(results / "stability_2rev_outer2.csv", []) in page
    assert stability.markdown(results / "stability_2rev_alpha1.csv", []) in page
    bursts = theta_bursts.markdown(read_table(results / "theta_bursts.csv"))
    assert bursts in page, "rerun: python scripts/theta_bursts.py --markdown"
    # two outer correctors burst where three do not, with either alpha sub-cycles
    rows = {(r["n_outer_correctors"], r["n_alpha_subcycles"]): r
            for r in read_table(results / "theta_bursts.csv")}
    assert int(rows["2", "2"]["burst_writes"]) > 0
    assert int(rows["3", "2"]["burst_writes"]) == int(rows["3", "1"]["burst_writes"]) == 0
