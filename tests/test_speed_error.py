"""The speed-against-error study (scripts/speed_error.py) on tiny variants."""

from __future__ import annotations

import csv
import datetime
import json
import math
import sys
from pathlib import Path

import pytest

import speed_error
from cases.variants import case_folder
from conftest import requires_openfoam

#: the reference's case and archive folder name
REF_FOLDER = case_folder(Path(), speed_error.REFERENCE).name


def test_pareto_front_keeps_only_undominated_variants():
    rows = [
        {"variant": "cheap, bad", "wall_s_per_rev": 10.0, "map_l1_rel": 0.5},
        {"variant": "dear, good", "wall_s_per_rev": 100.0, "map_l1_rel": 0.01},
        {"variant": "dominated", "wall_s_per_rev": 120.0, "map_l1_rel": 0.2},
        {"variant": "middle", "wall_s_per_rev": 40.0, "map_l1_rel": 0.1},
        {"variant": "not measured", "wall_s_per_rev": 5.0, "map_l1_rel": math.nan},
    ]
    assert speed_error.pareto(rows) == {"cheap, bad", "dear, good", "middle"}


def _measured_case(case, status: str, wall_s_per_rev: float, **record):
    """A variant's folder with the run status (``record`` added) and cached measures a run
    leaves (no fields)."""
    (case / "postProcessing").mkdir(parents=True, exist_ok=True)
    (case / "postProcessing" / "run_status.json").write_text(
        json.dumps({"status": status, **record}))
    # cached, so that table() reads no case
    (case / "postProcessing" / "speed_error.json").write_text(json.dumps(
        {"status": status, "healthy": status != "diverged", "wall_s_per_rev": wall_s_per_rev,
         "version": speed_error.MEASURE_VERSION, "window_start": 4.0}))
    return case


def test_a_rerun_stopped_part_way_keeps_the_finished_row_it_reruns(tmp_path):
    """An interrupted rerun (a resume pending) does not replace a finished row; a failure does."""
    from postprocess.tables import write_table

    name = "maxCo 0.5"
    earlier = {"variant": name, "status": "finished", "wall_s_per_rev": 4153.0,
               "map_l1_rel": 0.028}
    previous = tmp_path / "table.csv"
    write_table(previous, [earlier])

    def rerun(status: str) -> dict:
        case = _measured_case(tmp_path / "work" / "maxCo_0_5", status, 9.0)
        rows = speed_error.table([name], {name: case}, 4.0, previous=previous)
        return next(r for r in rows if r["variant"] == name)

    kept = rerun("interrupted")
    assert kept["status"] == "finished" and kept["wall_s_per_rev"] == 4153.0
    failed = rerun("diverged")
    assert failed["status"] == "diverged" and failed["wall_s_per_rev"] == 9.0


def test_rows_measured_against_another_reference_keep_their_costs_not_their_errors(tmp_path):
    """A new reference: a row not yet compared with it loses the old reference's errors."""
    from postprocess.tables import write_table

    previous = tmp_path / "table.csv"
    measured = {"status": "finished", "wall_s_per_rev": 975.6, "healthy": True}
    write_table(previous, [
        {"variant": "maxCo 0.5", "reference": "an older reference", **measured,
         "map_l1_rel": 0.028, "lacey_window_error": 0.004, "within_tolerance": True},
        {"variant": "maxCo 0.25", "reference": speed_error.REFERENCE, **measured,
         "map_l1_rel": 0.011}])
    rows = {r["variant"]: r for r in speed_error.table([], {}, 4.0, previous=previous)}
    old, current = rows["maxCo 0.5"], rows["maxCo 0.25"]
    assert old["wall_s_per_rev"] == 975.6 and old["status"] == "finished"
    assert "map_l1_rel" not in old and "within_tolerance" not in old and old["reference"] == ""
    assert current["map_l1_rel"] == 0.011 and current["reference"] == speed_error.REFERENCE


def test_the_speed_up_is_over_the_study_s_setting_run_the_same_day(tmp_path):
    from postprocess.tables import write_table

    name = "maxCo 0.5"
    case = _measured_case(tmp_path / "work" / "maxCo_0_5", "finished", 1000.0)
    previous = tmp_path / "table.csv"
    today = datetime.date.today().isoformat()

    from cases.runstate import machine_boot

    this_boot = machine_boot()[0]
    if not this_boot:
        pytest.skip("no /proc/sys/kernel/random/boot_id on this machine")

    def speed_up(study_day: str, boot: str | None = this_boot,
                 setting: str = speed_error.STUDY, over: str = "") -> float:
        study = {"variant": setting, "status": "finished",
                 "wall_s_per_rev": 4000.0, "measured_on": study_day}
        write_table(previous, [study if boot is None else {**study, "boot_id": boot}])
        rows = speed_error.table([name], {name: case}, 4.0, previous=previous, study=over)
        return next(r for r in rows if r["variant"] == name).get("speed_up_vs_study",
                                                                   math.nan)

    assert speed_up(today) == 4.0
    # --study: over another fixed-step run (the new default's, where the
    # study's own diverges), and only over that one
    other = "fixed dt 1e-3, no partial elimination"
    assert speed_up(today, setting=other, over=other) == 4.0
    assert math.isnan(speed_up(today, setting=other))
    assert math.isnan(speed_up("2026-01-01"))     # another day's wall time: not compared
    # the same date in another boot of the machine (another working day's
    # machine), or a study measured before boots were recorded: not compared
    assert math.isnan(speed_up(today, "another-boot"))
    assert math.isnan(speed_up(today, None))
    # a run resumed within this boot keeps its speed-up; one resumed across
    # boots (its last invocation in this one) has a wall time that is no one
    # boot's, so it is not compared with the study's either
    _measured_case(case, "finished", 1000.0, boot_id=this_boot, boots=[this_boot])
    assert speed_up(today) == 4.0
    _measured_case(case, "finished", 1000.0, boot_id=this_boot, boots=["", this_boot])
    assert math.isnan(speed_up(today))


def test_the_default_is_the_cheapest_finished_variant_within_the_tolerance():
    """Neither a reference, nor an unfinished or out-of-tolerance row, is the default's choice."""
    ref = speed_error.REFERENCE
    rows = [{"variant": ref, "reference": ref, "status": "finished", "wall_s_per_rev": "9000",
             "within_tolerance": "True"},
            {"variant": "stopped", "reference": ref, "status": "interrupted",
             "wall_s_per_rev": "10", "within_tolerance": "True"},
            {"variant": "cheap, out", "reference": ref, "status": "finished",
             "wall_s_per_rev": "100", "within_tolerance": "False",
             "within_tolerance_same_mesh": "True"},
            {"variant": "dear, within", "reference": ref, "status": "finished",
             "wall_s_per_rev": "800", "within_tolerance": "True", "speed_up_vs_study": "4.75",
             "within_tolerance_same_mesh": "True"}]
    assert speed_error.cheapest(rows)["variant"] == "dear, within"
    assert speed_error.cheapest(rows, speed_error.SAME_MESH)["variant"] == "cheap, out"
    words = speed_error.verdict(rows)
    assert "'dear, within', 800 wall s per revolution, 4.8 times the study's" in words
    assert speed_error.cheapest(rows[:3]) is None
    assert "no variant is within the tolerance" in speed_error.verdict(rows[:3])


def test_variants_change_the_named_defaults_only():
    """--defaults cell-centred-schaeffer pins those scene defaults under every variant."""
    from cases.scene import load_scene

    now = speed_error.variant_scene("maxCo 1, maxDeltaT 5e-3", 10.0, 0.25)
    assert now == load_scene("size", end_time=10.0, write_interval=0.25, stop_when_steady=False,
                             max_delta_t=5e-3, relaxed_outer_pressure=False,
                             pressure_work="phase", partial_elimination=False)
    # pinned against later defaults
    table = load_scene("size")
    assert table.relaxed_outer_pressure and table.partial_elimination
    assert table.pressure_work == "mixture"
    old = speed_error.variant_scene("maxCo 0.5", 10.0, 0.25, "cell-centred-schaeffer")
    assert (old.face_momentum, old.friction_angle, old.delta_t, old.max_co) == (False, 40.0, 1e-3, 0.5)
    assert old.frictional_stress_model == "JohnsonJacksonSchaeffer"
    schaeffer = speed_error.variant_scene("Schaeffer 45 deg on pf", 10.0, 0.25)
    assert (schaeffer.friction_angle, schaeffer.friction_pressure) == (45.0, "frictional")
    assert schaeffer.face_momentum is True


def test_the_new_defaults_levers_change_only_what_they_name():
    """Under --defaults work: the levers keep the mixture's work and partial elimination."""
    default = speed_error.variant_scene("maxCo 1, maxDeltaT 1e-2", 30.0, 0.25, "work")
    assert (default.pressure_work, default.partial_elimination,
            default.relaxed_outer_pressure) == ("mixture", True, True)
    combo = speed_error.variant_scene("2 outer correctors, 1 alpha sub-cycle", 30.0, 0.25, "work")
    assert (combo.n_outer_correctors, combo.n_alpha_subcycles, combo.n_procs) == (2, 1, 1)
    assert (combo.max_co, combo.max_delta_t, combo.pressure_work) == (
        default.max_co, default.max_delta_t, "mixture")
    ranks = speed_error.variant_scene("maxCo 1.5, maxDeltaT 2e-2, 2 ranks", 30.0, 0.25, "work")
    assert (ranks.max_co, ranks.max_delta_t, ranks.n_procs) == (1.5, 2e-2, 2)
    fixed = speed_error.variant_scene("fixed dt 1e-3, no partial elimination", 30.0, 0.25, "work")
    assert (fixed.adjust_time_step, fixed.delta_t, fixed.partial_elimination) == (
        False, 1e-3, False)


def test_the_step_and_closure_variants_are_valid_scenes_under_the_segregation_defaults():
    """Their overrides name scene parameters with valid values (the scene's checks)."""
    names = [n for n in speed_error.VARIANTS
             if n.startswith(("1400 cells", "fixed dt 1e-3", "maxDeltaT 1e-2", "maxCo"))]
    assert "fixed dt 1e-3, phase collisional pressure" in names
    for name in names:
        scene = speed_error.variant_scene(name, 2.0, 0.25, "segregation")
        assert scene.relaxed_outer_pressure is bool(speed_error.VARIANTS[name].get(
            "relaxed_outer_pressure", False))
    toggled = speed_error.variant_scene("fixed dt 1e-3, earlier closures", 2.0, 0.25,
                                        "segregation")
    assert (toggled.solid_drag_model, toggled.segregation_stress_fraction,
            toggled.collisional_pressure, toggled.delta_t, toggled.adjust_time_step) == (
        "solidSolidSyamlal", "none", "phase", 1e-3, False)


@requires_openfoam
@pytest.mark.openfoam
@pytest.mark.slow
def test_study_tabulates_errors_and_records_a_failed_variant(tmp_path, monkeypatch):
    """Reference and a cheaper variant on the coarse mesh, plus one that fails."""
    coarse = {"cells": 1400}
    monkeypatch.setattr(speed_error, "VARIANTS", {
        speed_error.REFERENCE: {**coarse, "max_co": 0.25},
        "fixed dt 2e-3": {**coarse, "adjust_time_step": False, "delta_t": 2e-3},
        "unknown scheme": {**coarse, "alpha_scheme": "noSuchScheme"},
    })
    monkeypatch.setattr(speed_error, "STUDY", "fixed dt 2e-3")
    monkeypatch.setattr(speed_error, "SAME_MESH_REFERENCE", None)
    out = tmp_path / "table.csv"
    argv = ["--workdir", str(tmp_path / "work"), "--horizon", "0.06", "--window-start",
            "0.02", "--write-interval", "0.02", "-o", str(out)]
    assert speed_error.main(argv) == 1          # one variant failed
    rows = {r["variant"]: r for r in csv.DictReader(open(out))}
    assert set(rows) == {speed_error.REFERENCE, "fixed dt 2e-3", "unknown scheme"}
    ref, cheap, broken = rows[speed_error.REFERENCE], rows["fixed dt 2e-3"], rows["unknown scheme"]
    assert ref["status"] == cheap["status"] == "finished"
    assert float(ref["map_l1_rel"]) == 0.0 and float(ref["lacey_error"]) == 0.0
    assert float(ref["lacey_window_error"]) == 0.0
    assert math.isfinite(float(cheap["lacey_window_error"]))
    # the cheaper run (its steps are not the reference's: at rest both
    # adjustable runs would grow the same steps) differs from the reference
    assert cheap["healthy"] == "True"
    assert 0.0 < float(cheap["map_l1_rel"]) < 1.0
    assert math.isfinite(float(cheap["angle_error_deg"]))
    assert float(cheap["wall_s_per_rev"]) > 0 and float(cheap["speed_up_vs_study"]) == 1.0
    assert broken["status"] in ("diverged", "failed") and broken["map_l1_rel"] == ""
    assert out.with_suffix(".png").stat().st_size > 0
    # docs/speed_error.md's table from the CSV: one row per variant, "-" where unmeasured
    table = [line for line in speed_error.markdown(out).splitlines() if line.startswith("|")]
    assert len(table) == 2 + 3
    assert table[0].startswith("| variant | cells | ranks | wall s / rev | peak memory [MB] |")
    # each measured row says the day it ran: wall times of other days are not comparable
    assert table[0].endswith("| measured on |")
    ran = datetime.date.fromisoformat(ref["measured_on"])
    assert abs((datetime.date.today() - ran).days) <= 1
    broken_row = next(line for line in table if line.startswith("| unknown scheme |"))
    assert "| - |" in broken_row
    # against a second reference on the same mesh as well: the columns of
    # the errors without the mesh's (here every variant is on one mesh)
    names = list(speed_error.VARIANTS)
    work = {n: case_folder(tmp_path / "work", n) for n in names}
    both = {r["variant"]: r for r in speed_error.table(
        names, work, 0.02, same_mesh_reference="fixed dt 2e-3")}
    assert both["fixed dt 2e-3"]["map_l1_rel_same_mesh"] == 0.0
    assert both[speed_error.REFERENCE]["lacey_window_error_same_mesh"] == pytest.approx(
        float(cheap["lacey_window_error"]))
    assert "map_l1_rel_same_mesh" not in both["unknown scheme"]
    assert "map L1, same mesh" not in speed_error.markdown(out)    # not in that CSV
    # run again: nothing is re-run, the table is the same
    before = (tmp_path / "work" / "fixed_dt_2e_3" / "postProcessing" / "run_status.json").read_text()
    speed_error.main(argv)
    after = (tmp_path / "work" / "fixed_dt_2e_3" / "postProcessing" / "run_status.json").read_text()
    assert before == after
    rows = {r["variant"]: r for r in csv.DictReader(open(out))}   # the failed one ran again
    # a new work folder (as in a new checkout, which has no run/):
    # the finished variants are not rerun but read from their archive
    # beside the table, a variant rerun there gets the same errors, the
    # failed one keeps its row
    archive = tmp_path / "table_compared"
    for folder in (REF_FOLDER, "fixed_dt_2e_3"):
        assert (archive / folder / "compared.json").exists()
        assert (archive / folder / "fields.npz").exists()
    assert not (archive / "unknown_scheme").exists()
    assert len(list(archive.glob("mesh_*.npz"))) == 1      # one mesh, kept once
    speed_error.main(["--workdir", str(tmp_path / "work2"), *argv[2:],
                      "--only", "fixed dt 2e-3"])
    assert not (tmp_path / "work2" / REF_FOLDER).exists()
    assert not (tmp_path / "work2" / "fixed_dt_2e_3" / "postProcessing").exists()
    assert {r["variant"]: r for r in csv.DictReader(open(out))} == rows
    again = ["--workdir", str(tmp_path / "work2"), *argv[2:], "--only", "fixed dt 2e-3",
             "--rerun", "fixed dt 2e-3"]
    speed_error.main(again)
    assert not (tmp_path / "work2" / REF_FOLDER).exists()
    rows2 = {r["variant"]: r for r in csv.DictReader(open(out))}
    assert list(rows2) == list(rows)
    assert rows2["unknown scheme"] == rows["unknown scheme"]
    # the reference's row is the archived run's; its speed-up is over the
    # study's setting, which has just run again
    same = [k for k in rows[speed_error.REFERENCE] if k != "speed_up_vs_study"]
    assert ({k: rows2[speed_error.REFERENCE][k] for k in same}
            == {k: rows[speed_error.REFERENCE][k] for k in same})
    for key in ("lacey_window_error", "map_l1_rel", "snapshot_map_l1_rel", "angle_error_deg"):
        assert float(rows2["fixed dt 2e-3"][key]) == pytest.approx(float(cheap[key]), abs=1e-12)
    assert rows2["fixed dt 2e-3"]["within_tolerance"] == cheap["within_tolerance"]
    # the archive holds one measuring window: another is refused, by name
    with pytest.raises(SystemExit, match="--window-start 0.04 differs"):
        speed_error.main([*again, "--window-start", "0.04", "--report-only"])
    # where the reference's case is at hand, another window measures again
    # (the cached measures of the first window are not reused)
    cache = tmp_path / "work" / "fixed_dt_2e_3" / "postProcessing" / "speed_error.json"
    assert json.loads(cache.read_text())["window_start"] == 0.02
    assert speed_error.main([*argv[:4], "--window-start", "0.04", *argv[6:],
                             "--report-only"]) == 0
    assert json.loads(cache.read_text())["window_start"] == 0.04
    assert json.loads(cache.read_text())["window"] == pytest.approx([0.04, 0.06])


STOPPED_STUDY = """
import sys
sys.path.insert(0, {scripts!r})
import speed_error
speed_error.VARIANTS = {{speed_error.REFERENCE: {{"cells": 1400, "max_co": 0.25, "n_procs": 2}},
                        "second": {{"cells": 1400}}}}
speed_error.SAME_MESH_REFERENCE = None
sys.exit(speed_error.main(["--jobs", "1", "--workdir", {work!r}, "--horizon", "5",
                           "--write-interval", "0.02", "-o", {out!r}]))
"""


@requires_openfoam
@pytest.mark.openfoam
@pytest.mark.slow
def test_a_stopped_study_writes_the_running_variant_and_starts_no_other(tmp_path):
    """SIGTERM to the study alone: its worker writes a time and stops, no pipe breaks."""
    import subprocess

    from conftest import ROOT, stop_once_stepping

    work = tmp_path / "work"
    script = STOPPED_STUDY.format(scripts=str(ROOT / "scripts"), work=str(work),
                                  out=str(tmp_path / "table.csv"))
    proc = subprocess.Popen([sys.executable, "-c", script], cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    log = work / REF_FOLDER / "log.reactingMultiphaseEulerFoam"
    stdout, stderr = stop_once_stepping(proc, log)
    assert proc.returncode == 1
    assert "Traceback" not in stderr, stderr
    assert "stopped by a signal" in stdout
    status = json.loads((log.parent / "postProcessing" / "run_status.json").read_text())
    assert status["status"] == "interrupted" and status["sim_time"] > 0
    # the time it stopped at is written, for the rerun to resume from
    assert any(p.name != "0" and p.name.replace(".", "").isdigit() for p in log.parent.iterdir())
    assert not (work / "second" / "postProcessing" / "run_status.json").exists()
    # measured once packed: the 2-rank run's newest times reconstructed
    row = next(r for r in csv.DictReader(open(tmp_path / "table.csv"))
               if r["variant"] == speed_error.REFERENCE)
    assert row["status"] == "interrupted" and row["ranks"] == "2"
    assert float(row["peak_memory_mb"]) > 20          # its two ranks' peaks
    assert float(row["horizon_s"]) == pytest.approx(status["sim_time"], abs=1e-6)
    # packed, to resume in another checkout: restored there and run on
    packed = tmp_path / "table_runs" / f"{REF_FOLDER}.tar.xz"
    assert packed.exists() and "commit it to resume" in stdout
    stopped_at, steps_before = status["sim_time"], status["steps_total"]
    script = STOPPED_STUDY.format(scripts=str(ROOT / "scripts"), work=str(tmp_path / "work2"),
                                  out=str(tmp_path / "table.csv"))
    proc = subprocess.Popen([sys.executable, "-c", script], cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    log = tmp_path / "work2" / REF_FOLDER / "log.reactingMultiphaseEulerFoam"
    stdout, stderr = stop_once_stepping(proc, log)
    assert f"restored from {packed}, resumes from t = {stopped_at:g} s" in stdout, stdout
    status = json.loads((log.parent / "postProcessing" / "run_status.json").read_text())
    # run on from there (first to the write grid, as any resume)
    assert status["sim_time"] > stopped_at and status["steps_total"] > steps_before


def test_diff_prints_each_measure_s_change_between_two_runs_of_a_table(tmp_path):
    from postprocess.tables import write_table

    then, now = tmp_path / "earlier.csv", tmp_path / "speed_error.csv"
    write_table(then, [{"variant": "a", "lacey_window": 0.9487, "angle_deg": 26.56},
                       {"variant": "gone", "lacey_window": 0.5}])
    write_table(now, [{"variant": "a", "lacey_window": 0.9487, "angle_deg": 26.54},
                      {"variant": "new", "lacey_window": 0.7}])
    lines = speed_error.diff(now, then).splitlines()
    assert lines[0] == "| variant | measure | earlier.csv | speed_error.csv | change |"
    assert "| a | angle_deg | 26.56 | 26.54 | -0.02 |" in lines
    assert "| a | lacey_window | 0.9487 | 0.9487 | +0 |" in lines
    assert not any(line.startswith(("| gone", "| new")) for line in lines)   # in one table only
    assert speed_error.diff(now, then, ["b"]).count("\n") == 1                # header alone
