"""The run driver's pieces that need no solver."""

from __future__ import annotations

import gzip

import pytest

from cases.run import RotatingLog, _diagnose
from conftest import requires_openfoam


def test_rotating_log_gzips_whole_time_steps(tmp_path):
    path = tmp_path / "log.solver"
    with RotatingLog(path, "w", limit=100) as log:
        for step in range(10):
            log.write(f"Time = {step}\n")
            log.write("x" * 60 + "\n")
    parts = sorted(tmp_path.glob("log.solver.*.gz"))
    assert len(parts) >= 3
    text = "".join(gzip.open(p, "rt").read() for p in parts) + path.read_text()
    assert text.count("Time = ") == 10
    assert all(gzip.open(p, "rt").read().startswith("Time = ") for p in parts[1:])


def test_divergence_markers_name_the_field_and_time():
    line = "smoothSolver:  Solving for alpha.particles, Initial residual = nan, Final residual = nan, No Iterations 1000"
    msg = _diagnose(line, 12.5)
    assert "alpha.particles" in msg and "t = 12.5" in msg
    assert _diagnose("trapFpe: Floating point exception trapping enabled (FOAM_SIGFPE).", 0) is None
    assert "FOAM FATAL" in _diagnose("--> FOAM FATAL ERROR: ", 3.0)
    assert _diagnose("smoothSolver:  Solving for Ux, Initial residual = 0.1, Final residual = 1e-6", 1) is None


def test_a_crash_names_the_fractions_out_of_bounds_and_the_last_field():
    from cases.run import _crash_context

    tail = ["MULES: Solving for alpha.large",
            "air fraction, min, max = 0.94 -5.78 7.75",
            "small fraction, min, max = 0.026 1e-30 0.27",
            "DILUPBiCGStab:  Solving for e.small, Initial residual = 0.7, Final residual = 2e-7,"
            " No Iterations 8",
            "#1  Foam::sigFpe::sigHandler(int) at ??"]
    text = _crash_context(tail)
    assert "alpha.air left [0, 1] (min -5.78, max 7.75)" in text
    assert "alpha.small" not in text
    assert text.endswith("last field solved: e.small")
    two_phase = ["alpha.particles volume fraction = 0.05  Min(alpha.particles) = -0.2"
                 "  Max(alpha.particles) = 0.61"]
    assert "alpha.particles left [0, 1] (min -0.2" in _crash_context(two_phase)


def test_debian_solver_binary_is_refused(monkeypatch, tmp_path):
    import pytest

    from cases.run import RunError, check_solver

    fake = tmp_path / "bin"
    fake.mkdir()
    (fake / "twoPhaseEulerFoam").write_text("#!/bin/sh\n")
    (fake / "twoPhaseEulerFoam").chmod(0o755)
    monkeypatch.setenv("PATH", str(fake))
    monkeypatch.setenv("FOAM_APPBIN", str(tmp_path / "elsewhere"))
    with pytest.raises(RunError, match="miscompiled"):
        check_solver("twoPhaseEulerFoam")
    monkeypatch.setenv("FOAM_APPBIN", str(fake))
    assert check_solver("twoPhaseEulerFoam") == str(fake / "twoPhaseEulerFoam")


def test_results_table_lists_every_committed_summary(capsys):
    from pathlib import Path

    import results_table

    root = Path(__file__).resolve().parent.parent / "docs" / "results"
    summaries = list(root.glob("*/summary.json"))
    assert summaries
    assert results_table.main([str(root)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 2 + len(summaries)
    assert all(line.count("|") == lines[0].count("|") for line in lines)


def test_results_table_names_the_friction_law():
    import results_table

    old = {"friction_angle": 40.0, "alpha_min_friction": 0.35}  # before the model was recorded
    assert results_table.friction_label(old) == "40 deg from 0.35"
    mu_i = {"frictional_stress_model": "muI", "friction_angle": 36.0, "friction_angle_fast": 60.0,
            "friction_i0": 0.1, "friction_pressure": "total", "alpha_min_friction": 0.25}
    assert results_table.friction_label(mu_i) == "mu(I) 36-60 deg, I0 0.1, on pf+Ps from 0.25"


def test_an_incompletely_written_time_is_set_aside(tmp_path):
    from cases.run import set_aside_incomplete, written_times

    case = tmp_path / "c"
    # "alphat.air" of 0/ is never written again (a laminar air), not a sign
    for t, fields in (("0", ["U.a", "p", "alpha.a", "alphat.air"]),
                      ("1", ["U.a", "p", "alpha.a", "extra"]),
                      ("2", ["U.a", "p", "alpha.a", "extra"]), ("3", ["U.a", "alpha.a"])):
        (case / t).mkdir(parents=True)
        for f in fields:
            (case / t / f).write_text("x")
    moved = set_aside_incomplete(case)
    assert [m.name for m in moved] == ["3.incomplete"]
    assert written_times(case) == [0.0, 1.0, 2.0]
    assert set_aside_incomplete(case) == []


def test_resumed_stretches_keep_writes_on_the_grid(tmp_path):
    import pytest

    from cases.run import _aligned_stretches

    (tmp_path / "system").mkdir()
    (tmp_path / "system" / "controlDict").write_text(
        "FoamFile { version 2.0; format ascii; class dictionary; object controlDict; }\n"
        "writeControl adjustableRunTime;\nwriteInterval 0.02;\n")

    def stretches(start, end):
        return [(pytest.approx(t), None if dt is None else pytest.approx(dt))
                for t, dt in _aligned_stretches(tmp_path, start, end, 0.02)]

    assert _aligned_stretches(tmp_path, 0.0, 0.06, 0.02) == [(0.06, None)]
    assert _aligned_stretches(tmp_path, 0.04, 0.1, 0.02) == [(0.1, None)]
    # a time written on a stop signal: first back to the grid
    assert stretches(0.048, 0.1) == [(0.06, 0.012), (0.1, None)]
    # an end off the grid gets its own last stretch, so it is written
    assert stretches(0.013, 0.105) == [(0.02, 0.007), (0.1, None), (0.105, 0.005)]
    assert stretches(0.048, 0.06) == [(0.06, 0.012)]
    assert stretches(0.0, 0.01) == [(0.01, 0.01)]
    (tmp_path / "system" / "controlDict").write_text(
        "FoamFile { version 2.0; format ascii; class dictionary; object controlDict; }\n"
        "writeControl timeStep;\nwriteInterval 20;\n")
    assert _aligned_stretches(tmp_path, 0.048, 0.1, 0.02) == [(0.1, None)]


def test_a_kept_variant_case_is_resumed_not_regenerated(tmp_path):
    import pytest

    from cases.generate import generate
    from cases.scene import load_scene
    from foamlib import FoamFile

    from cases.scene import RESUMABLE
    from cases.variants import case_folder, prepare_case

    scene = load_scene("size", cells=1400, end_time=1.0)
    case = case_folder(tmp_path, "maxCo 2, upwind (a)")
    assert case.name == "maxCo_2__upwind__a_"
    generate(scene, case)
    (case / "0").mkdir(exist_ok=True)
    (case / "0" / "marker").write_text("kept")
    # a longer run of the same scene: kept as it is
    assert prepare_case(load_scene("size", cells=1400, end_time=5.0), case) == case
    assert (case / "0" / "marker").read_text() == "kept"
    # another bound on the solver's work (a solver control): kept for a result
    # (RESUMABLE), where it runs with its own; refused for a benchmark (the default)
    other_cap = load_scene("size", cells=1400, end_time=5.0, pressure_max_iterations=1000)
    assert prepare_case(other_cap, case, may_differ=RESUMABLE) == case
    assert FoamFile(case / "system" / "fvSolution")["solvers"]["p_rgh"]["maxIter"] == 200
    with pytest.raises(SystemExit, match="another scene"):
        prepare_case(other_cap, case)
    # another scene: refused, nothing overwritten
    with pytest.raises(SystemExit, match="another scene"):
        prepare_case(load_scene("size", cells=1400, end_time=1.0, max_co=2.0), case)
    assert (case / "0" / "marker").exists()


def test_a_case_from_an_older_table_is_noted():
    from dataclasses import replace

    from cases.generate import table_differences
    from cases.scene import load_scene

    scene = load_scene("size")
    assert table_differences(scene) == []
    assert table_differences(replace(scene, end_time=30.0)) == []     # runs may go further
    (note,) = table_differences(replace(scene, buoyancy_reference="mixture"))
    assert "buoyancy_reference (case 'mixture', table 'air')" in note
    assert table_differences(replace(scene, name="not_in_the_table")) == []


def test_a_second_driver_on_a_running_case_is_refused(tmp_path):
    import json
    import subprocess

    import pytest

    from cases.generate import generate
    from cases.run import RunError, run_case
    from cases.scene import load_scene

    case = generate(load_scene("monodisperse", cells=1400), tmp_path / "busy")
    (case / "postProcessing").mkdir(exist_ok=True)
    status = case / "postProcessing" / "run_status.json"
    other = subprocess.Popen(["sleep", "30"])
    try:
        status.write_text(json.dumps({"status": "running", "pid": other.pid}))
        with pytest.raises(RunError, match=f"being run by process {other.pid}"):
            run_case(case)
    finally:
        other.kill()
        other.wait()
    # a driver that died leaves "running" behind: not a live driver any more
    with pytest.raises(RunError, match="no mesh"):
        run_case(case)


@requires_openfoam
@pytest.mark.openfoam
def test_a_stop_requested_before_the_solver_starts_runs_nothing(tmp_path, monkeypatch):
    """A pool worker's stop between two solver runs: the run is interrupted, not started."""
    import json
    import subprocess

    import cases.run as run
    from cases.generate import generate
    from cases.scene import load_scene

    case = generate(load_scene("size", cells=700, end_time=0.1, write_interval=0.05,
                               stop_when_steady=False), tmp_path / "size")
    subprocess.run(["./Allrun", "-mesh"], cwd=case, check=True, capture_output=True)
    monkeypatch.setattr(run, "_STOP_REQUESTED", False)
    run.request_stop()
    assert run.run_case(case) == 1
    status = json.loads((case / "postProcessing" / "run_status.json").read_text())
    assert status["status"] == "interrupted" and "before the solver started" in status["message"]
    assert not (case / "log.reactingMultiphaseEulerFoam").exists()
    # a fresh run's record lists the one boot it ran in
    assert status["boots"] == [status["boot_id"]]


def test_a_parallel_run_s_peak_memory_is_its_ranks_summed():
    """mpirun's own memory is not the solver's: the ranks below it are found and summed.

    Measured only once both ranks are settled: exec'd (named ``sleep``) and
    asleep in their timer (the kernel's wait channel a nanosleep, or state S
    where the channel is hidden), so that no peak grows between the two
    readings compared (a rank still starting did: 0.230 against 0.348 MB).
    """
    import math
    import subprocess
    import time

    from cases.run import _peak_memory_mb

    def settled(pid: int) -> bool:
        try:
            stat = open(f"/proc/{pid}/stat").read()
        except OSError:
            return False
        if stat[stat.index("(") + 1:stat.rindex(")")] != "sleep":
            return False
        try:
            wchan = open(f"/proc/{pid}/wchan").read().strip()
        except OSError:
            wchan = "0"
        return "nanosleep" in wchan if wchan != "0" else stat[stat.rindex(")") + 2] == "S"

    # a stand-in for mpirun with two ranks: a shell with two children
    launcher = subprocess.Popen(["sh", "-c", "sleep 30 & sleep 30 & wait"])
    try:
        deadline = time.monotonic() + 10
        while True:
            sleeps = [int(p) for p in open(f"/proc/{launcher.pid}/task/{launcher.pid}/children")
                      .read().split()]
            if len(sleeps) == 2 and all(settled(p) for p in sleeps):
                break
            assert time.monotonic() < deadline, f"the ranks did not settle: {sleeps}"
            time.sleep(0.05)
        ranks = _peak_memory_mb(launcher.pid, ranks_of="sleep")
        one = _peak_memory_mb(launcher.pid)
        assert ranks > 0 and one > 0
        assert ranks == pytest.approx(sum(_peak_memory_mb(p) for p in sleeps))
        assert math.isnan(_peak_memory_mb(launcher.pid, ranks_of="noSuchSolver"))  # no rank
    finally:
        subprocess.run(["pkill", "-P", str(launcher.pid)])     # the children first
        launcher.kill()
        launcher.wait()


def test_a_resumed_run_lists_each_boot_it_ran_in_once():
    from cases.runstate import carried_boots

    assert carried_boots({"boots": ["a"], "boot_id": "a"}, "a") == ["a"]
    assert carried_boots({"boots": ["a", "b"], "boot_id": "b"}, "a") == ["a", "b"]
    # a record from before boots were listed: its own boot, or one unknown
    assert carried_boots({"boot_id": "a"}, "b") == ["a", "b"]
    assert carried_boots({"status": "interrupted"}, "b") == ["", "b"]
