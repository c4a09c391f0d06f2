"""Short, coarse OpenFOAM runs of the generated drum with the rebuilt solver."""

from __future__ import annotations

import json
import math
import shutil

import numpy as np
import pytest
from foamlib import FoamFile

from cases.generate import generate
from cases.run import run_case, written_times
from cases.scene import load_scene
from postprocess.io import DrumCase, _boundary, _faces
from postprocess.logscan import SOLVING

from conftest import requires_openfoam, run

pytestmark = [requires_openfoam, pytest.mark.openfoam]


def _initialised(scene, case, coarse_case):
    """``scene`` generated into ``case`` on the coarse case's mesh, its fields set (not run)."""
    generate(scene, case)
    shutil.copytree(coarse_case / "constant" / "polyMesh", case / "constant" / "polyMesh")
    run(["./Allrun", "-mesh"], case, "Allrun.mesh")
    return case



@pytest.mark.parametrize("solver, libs", [
    ("twoPhaseEulerFoam", ("libphaseCompressibleTurbulenceModels", "libcompressibleTwoPhaseSystem")),
    ("reactingMultiphaseEulerFoam", ("libreactingPhaseSystem", "libreactingMultiphaseSystem",
                                     "libmultiphaseReactingTurbulenceModels")),
])
def test_solvers_and_their_libraries_are_the_safe_flag_rebuild(solver, libs):
    import os
    import subprocess

    path = shutil.which(solver)
    assert path is not None and path.startswith(os.environ["FOAM_APPBIN"]), path
    ldd = subprocess.run(["ldd", path], capture_output=True, text=True, check=True).stdout
    for lib in libs:
        line = next(l for l in ldd.splitlines() if lib + ".so" in l)
        assert os.environ["FOAM_LIBBIN"] in line, line


def test_multi_solid_library_is_built_against_the_rebuild():
    import os
    import subprocess
    from pathlib import Path

    lib = Path(os.environ["FOAM_USER_LIBBIN"]) / "libmultiSolidKineticTheory.so"
    assert lib.exists(), f"{lib} missing: scripts/setup builds it (src/Allwmake)"
    ldd = subprocess.run(["ldd", str(lib)], capture_output=True, text=True, check=True).stdout
    for dep in ("libreactingPhaseSystem", "libmultiphaseReactingTurbulenceModels"):
        line = next(l for l in ldd.splitlines() if dep + ".so" in l)
        assert os.environ["FOAM_LIBBIN"] in line, line


@pytest.mark.slow
def test_empty_three_phase_drum_at_rest_stays_at_rest(coarse_case, tmp_path):
    """The same check for reactingMultiphaseEulerFoam with the multi-solid library."""
    scene = load_scene("size", cells=1400, adjust_time_step=False, delta_t=1e-3, end_time=0.01,
                       write_interval=0.01)
    case = generate(scene, tmp_path / "empty3")
    shutil.copytree(coarse_case / "constant" / "polyMesh", case / "constant" / "polyMesh")
    shutil.copytree(case / "0.orig", case / "0")
    for name in ("U.air", "U.small", "U.large"):
        with FoamFile(case / "0" / name) as f:
            f["boundaryField"]["wall"]["omega"] = 0.0
    run(["reactingMultiphaseEulerFoam"], case, "reactingMultiphaseEulerFoam")
    c = DrumCase(case)
    u = c.field("U.air", c.times()[-1])
    assert np.isfinite(u).all()
    assert np.abs(u).max() < 1e-3, f"U.air: max |U| = {np.abs(u).max()}"


@pytest.mark.slow
def test_empty_closed_drum_at_rest_stays_at_rest(coarse_case, tmp_path):
    """A miscompiled solver shows here: spurious m/s velocities in a still drum.

    twoPhaseEulerFoam is the solver Debian miscompiled (the N-phase solver's
    still drum is the test above).
    """
    case = generate(load_scene("monodisperse", cells=1400, solver="twoPhaseEulerFoam"),
                    tmp_path / "empty")
    shutil.copytree(coarse_case / "constant" / "polyMesh", case / "constant" / "polyMesh")
    shutil.copytree(case / "0.orig", case / "0")
    with FoamFile(case / "0" / "alpha.particles") as f:
        f["internalField"] = 0.0
    with FoamFile(case / "0" / "alpha.air") as f:
        f["internalField"] = 1.0
    for name in ("U.air", "U.particles"):
        with FoamFile(case / "0" / name) as f:
            f["boundaryField"]["wall"]["omega"] = 0.0
    with FoamFile(case / "system" / "controlDict") as f:
        f["adjustTimeStep"] = False
        f["deltaT"] = 1e-3
        f["endTime"] = 0.01
        f["writeInterval"] = 0.01
    run(["twoPhaseEulerFoam"], case, "twoPhaseEulerFoam")
    c = DrumCase(case)
    t = c.times()[-1]
    assert t == pytest.approx(0.01)
    # U.particles is the settling velocity of a phase that is not there
    # (alpha = 0); the air is what must stay still.
    assert np.isfinite(c.field("U.particles", t)).all()
    u = c.field("U.air", t)
    assert np.isfinite(u).all()
    assert np.abs(u).max() < 1e-3, f"U.air: max |U| = {np.abs(u).max()}"


@pytest.mark.parametrize("scene_name, reference, limit", [
    ("monodisperse", "mixture", None), ("monodisperse", "air", 0.5), ("size", "air", 0.5)])
@pytest.mark.slow
def test_bed_at_rest_drives_no_air_current_with_air_referenced_p_rgh(
        scene_name, reference, limit, coarse_case, tmp_path):
    """A packed bed at rest (the wall all but still), 0.1 s: the air over it.

    With p_rgh taken with the mixture density the bed surface's steps on the
    O-grid drive the air at more than 1 m/s within 0.1 s; taken with the
    air's (the solvers' buoyancyReference patch) it stays below 0.5 m/s.
    """
    scene = load_scene(scene_name, cells=1400, rpm=0.001, end_time=0.1, write_interval=0.1,
                       buoyancy_reference=reference)
    case = _initialised(scene, tmp_path / "rest", coarse_case)
    assert run_case(case, progress_every=600) == 0
    assert f"buoyancyReference {reference}" in (case / f"log.{scene.solver}").read_text()
    c = DrumCase(case)
    air = float(np.linalg.norm(c.field("U.air", 0.1), axis=1).max())
    if limit is None:
        assert air > 1.0, f"the mixture-referenced air current is gone: {air:.3f} m/s"
    else:
        assert air < limit, f"max |U.air| = {air:.3f} m/s"


def test_virtual_mass_is_selected_for_each_solid_in_the_air(coarse_case, tmp_path):
    """virtual_mass_coefficient > 0: the solver reads a virtual-mass model per solid."""
    scene = load_scene("size", cells=1400, end_time=0.02, write_interval=0.02,
                       stop_when_steady=False, virtual_mass_coefficient=0.5)
    case = _initialised(scene, tmp_path / "virtual_mass", coarse_case)
    assert run_case(case, progress_every=600) == 0
    log = (case / f"log.{scene.solver}").read_text()
    for phase in scene.phases:
        assert f"Selecting virtualMassModel for ({phase.name} in air): constantCoefficient" in log


def _p_rgh_solves(log: str) -> list[tuple[float, float, int]]:
    """(initial residual, final residual, iterations) of every p_rgh solve of a solver log."""
    return [(float(a), float(b), int(n)) for field, a, b, n in SOLVING.findall(log)
            if field == "p_rgh" and n]


def test_relaxed_outer_pressure_leaves_the_final_solve_to_the_last_outer_corrector(
        coarse_case, tmp_path):
    """v1912 solves p_rgh to the final tolerance at every outer corrector
    (one pressure corrector: each is a final inner one); with
    relaxed_outer_pressure (the finalPressureOnFinalIter patch) the first two
    of three stop at relTol 0.01 of their initial residual, in fewer
    iterations; the last still solves to the tolerance."""
    tolerance = 1e-7
    early: dict[bool, list[tuple[float, float, int]]] = {}
    for relaxed in (False, True):
        scene = load_scene("size", cells=1400, end_time=0.02, write_interval=0.02,
                           stop_when_steady=False, relaxed_outer_pressure=relaxed)
        case = _initialised(scene, tmp_path / str(relaxed), coarse_case)
        assert run_case(case, progress_every=600) == 0
        log = (case / f"log.{scene.solver}").read_text()
        assert ("the last outer corrector only" if relaxed else "every outer corrector") in log
        solves = _p_rgh_solves(log)
        assert solves and len(solves) % 3 == 0
        steps = [solves[i:i + 3] for i in range(0, len(solves), 3)]
        assert all(step[2][1] <= tolerance for step in steps)
        early[relaxed] = [solve for step in steps for solve in step[:2]]
    assert all(final <= tolerance for _, final, _ in early[False])
    # solves that start far above the tolerance stop at relTol, well above it
    far = [(initial, final) for initial, final, _ in early[True] if initial > 1e4 * tolerance]
    assert far and all(tolerance < final <= 0.01 * initial for initial, final in far)
    mean_iterations = {k: np.mean([n for _, _, n in v]) for k, v in early.items()}
    assert mean_iterations[True] < 0.5 * mean_iterations[False]


def test_progress_names_pressure_solves_stalled_at_the_iteration_cap(coarse_case, tmp_path):
    """A run whose p_rgh solves run to pressure_max_iterations says so on its
    progress lines, naming the cap and the tolerance; one that converges does not."""
    import io

    lines = {}
    for cap in (1, 200):
        scene = load_scene("size", cells=1400, end_time=0.02, write_interval=0.02,
                           stop_when_steady=False, pressure_max_iterations=cap)
        case = _initialised(scene, tmp_path / str(cap), coarse_case)
        out = io.StringIO()
        assert run_case(case, progress_every=0, out=out) == 0
        lines[cap] = [line for line in out.getvalue().splitlines() if "s/rev" in line]
    assert any("solves at the 1-iteration cap" in line and "pressure_tolerance 1e-07" in line
               for line in lines[1])
    assert not any("iteration cap" in line for line in lines[200])


@pytest.fixture(scope="module")
def short_run(coarse_case):
    """The coarse monodisperse case run for 0.3 s (written every 0.1 s)."""
    assert run_case(coarse_case, progress_every=30) == 0
    return coarse_case


def _wall_face_centres(case) -> np.ndarray:
    mesh_dir = case / "constant" / "polyMesh"
    points = np.asarray(FoamFile(mesh_dir / "points")[None])
    faces = _faces(mesh_dir)
    wall = _boundary(mesh_dir)["wall"]
    start, n = int(wall["startFace"]), int(wall["nFaces"])
    return np.array([points[faces[f]].mean(axis=0) for f in range(start, start + n)])


def test_short_run_is_bounded_and_conserves_mass(short_run):
    c = DrumCase(short_run)
    scene = c.scene
    times = c.times()
    assert times == pytest.approx([0.0, 0.1, 0.2, 0.3])
    m0 = None
    for t in times:
        alpha = c.field("alpha.particles", t)
        assert np.isfinite(alpha).all()
        assert alpha.min() >= -1e-6
        assert alpha.max() <= scene["alpha_max"] + 1e-3
        for name in ("U.particles", "U.air", "Theta.particles", "p"):
            assert np.isfinite(c.field(name, t)).all(), name
        assert (c.field("Theta.particles", t) >= 0).all()
        mass = float(np.sum(alpha * c.mesh.volumes))
        m0 = mass if m0 is None else m0
        assert abs(mass - m0) / m0 < 1e-6, f"solids mass drift {(mass - m0) / m0:.2e} at t={t}"
    status = json.loads((short_run / "postProcessing" / "run_status.json").read_text())
    assert status["status"] == "finished"


def test_monitors_and_log_see_every_step_of_the_short_run(short_run):
    """Between written times too: the monitored mass and the in-step fraction bounds."""
    from postprocess.logscan import case_bounds
    from postprocess.monitors import monitored_maxima, read_monitor, solids_volume_drift

    monitored = read_monitor(short_run, "solidsVolume")
    assert len(monitored) >= 3 and monitored.time[-1] > 0.2  # every 20 steps
    assert solids_volume_drift(short_run)["alpha.particles"] < 1e-6
    maxima = monitored_maxima(short_run)
    assert maxima["alpha.particles"] <= DrumCase(short_run).scene["alpha_max"] + 1e-3
    assert 0 < maxima["Theta.particles"] < 100
    summaries, out = case_bounds(short_run)
    assert summaries["alpha.particles"].steps > 10
    assert not out, f"fractions out of [0, 1] inside steps: {out[:3]}"


def test_wall_moves_with_the_drum(short_run):
    c = DrumCase(short_run)
    omega = c.scene["derived"]["omega"]
    centres = _wall_face_centres(short_run)
    expected = np.column_stack([-omega * centres[:, 1], omega * centres[:, 0],
                                np.zeros(len(centres))])
    for name in ("U.particles", "U.air"):
        wall = FoamFile(short_run / "0.3" / name)["boundaryField"]["wall"]["value"]
        assert np.asarray(wall) == pytest.approx(expected, abs=1e-9)


def test_run_resumes_from_latest_time(short_run):
    assert run_case(short_run, end_time=0.4, progress_every=30) == 0
    log = (short_run / f"log.{DrumCase(short_run).scene['solver']}").read_text()
    assert "resumed from t = 0.3" in log
    assert log.count("Starting time loop") == 2
    assert DrumCase(short_run).times()[-1] == pytest.approx(0.4)


def test_report_writes_csv_maps_and_plot(short_run):
    from postprocess.cli import main as drum_post

    assert drum_post(["report", str(short_run)]) == 0
    pp = short_run / "postProcessing"
    rows = (pp / "bed.csv").read_text().splitlines()
    assert len(rows) == 1 + len(DrumCase(short_run).times())
    # the bed at rest does not turn; once the wall has set it moving, it does
    import csv
    table = list(csv.DictReader(rows))
    rotation = [float(r["passive_rotation_particles"]) for r in table]
    assert rotation[0] == 0.0 and 0.0 < rotation[-1] < 1.2, rotation
    # ... and the run's summary carries its mean (scripts/summarize_run.py)
    from summarize_run import summarize

    summary = summarize(short_run, short_run / "summary")
    assert summary["passive_rotation_mean"]["particles"] == pytest.approx(
        sum(rotation) / len(rotation))
    assert (pp / "bed.png").stat().st_size > 0
    assert list((pp / "maps").glob("alpha_*.png"))
    assert drum_post(["map", str(short_run), "--field", "mag(U.air)"]) == 0
    assert list((pp / "maps").glob("mag_U.air_*.png"))
    assert drum_post(["map", str(short_run), "--field", "U.air"]) == 2


def test_diverging_run_stops_with_a_clear_message(coarse_case, tmp_path, capsys):
    case = tmp_path / "diverge"
    scene = load_scene("monodisperse", cells=1400, adjust_time_step=False, delta_t=0.2,
                       end_time=20.0, write_interval=0.2)
    generate(scene, case)
    # reuse the coarse mesh and initial fields
    shutil.copytree(coarse_case / "constant" / "polyMesh", case / "constant" / "polyMesh")
    shutil.copytree(coarse_case / "0", case / "0")
    assert run_case(case, progress_every=30) == 1
    status = json.loads((case / "postProcessing" / "run_status.json").read_text())
    assert status["status"] in ("diverged", "failed")
    assert "t = " in status["message"]
    assert "DIVERGED" in capsys.readouterr().err or status["status"] == "failed"
    assert (case / "0" / "alpha.particles").exists()


@pytest.mark.slow
def test_sigterm_to_the_driver_stops_the_solver(coarse_case, tmp_path):
    """A killed driver must not leave the solver running unattended."""
    import os
    import signal
    import subprocess
    import sys
    import time

    case = tmp_path / "term"
    shutil.copytree(coarse_case, case, ignore=shutil.ignore_patterns("log.*", "postProcessing",
                                                                     "0.[0-9]*"))
    with FoamFile(case / "system" / "controlDict") as f:
        f["endTime"] = 50.0
    proc = subprocess.Popen([sys.executable, "-m", "cases.cli", "run", str(case)],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    log = case / f"log.{DrumCase(case).scene['solver']}"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and (not log.exists() or "Time = " not in log.read_text()):
        time.sleep(0.5)
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=60) == 1
    time.sleep(1)
    for pid in os.listdir("/proc"):
        if pid.isdigit():
            try:
                assert os.readlink(f"/proc/{pid}/cwd") != str(case), "solver still running"
            except OSError:
                pass
    status = json.loads((case / "postProcessing" / "run_status.json").read_text())
    assert status["status"] == "interrupted"
    # the solver wrote the time it had reached before it stopped
    stopped = max(written_times(case))
    assert stopped > 0
    # ... and the run resumes from it, whatever digits its folder name has
    assert run_case(case, end_time=stopped + 0.01, progress_every=600) == 0
    status = json.loads((case / "postProcessing" / "run_status.json").read_text())
    assert status["status"] == "finished"
    assert status["start_time"] == pytest.approx(stopped)
    # it ran on from there (the driver's last parsed time can trail endTime
    # by a step, so the end is checked in the solver's own log)
    assert status["sim_time"] > stopped
    assert log.read_text().rstrip().endswith("End")
    # the end, off the write grid, was written; running on, the writes come
    # back to the grid (OpenFOAM alone would count them from the odd start)
    assert max(written_times(case)) == pytest.approx(stopped + 0.01)
    grid = float(json.loads((case / "scene.json").read_text())["write_interval"])
    end = (math.floor((stopped + 0.01) / grid) + 2) * grid
    assert run_case(case, end_time=end, progress_every=600) == 0
    later = [t for t in written_times(case) if t > stopped + 0.011]
    assert later and later[-1] == pytest.approx(end)
    assert all(abs(t / grid - round(t / grid)) < 1e-6 for t in later), later
    assert FoamFile(case / "system" / "controlDict")["writeInterval"] == pytest.approx(grid)


@pytest.mark.slow
def test_two_rank_run_matches_the_serial_run(coarse_case, tmp_path):
    """decomposePar, mpirun -np 2 ... -parallel, reconstructPar, as drum-case run does."""
    results = {}
    for n in (1, 2):
        case = tmp_path / f"np{n}"
        generate(load_scene("monodisperse", cells=1400, end_time=0.05, write_interval=0.05,
                            n_procs=n), case)
        shutil.copytree(coarse_case / "constant" / "polyMesh", case / "constant" / "polyMesh")
        shutil.copytree(coarse_case / "0", case / "0")
        assert run_case(case, progress_every=60) == 0
        results[n] = DrumCase(case)
    assert (tmp_path / "np2" / "processor1").is_dir()
    assert "End" in (tmp_path / "np2" / "log.reconstructPar").read_text()
    # Same fields within solver tolerance (GAMG on two ranks agglomerates
    # differently, so not to the bit).
    for name, tol in (("alpha.particles", 1e-5), ("U.particles", 1e-4), ("U.air", 1e-4)):
        a, b = (results[n].field(name, 0.05) for n in (1, 2))
        assert np.abs(a - b).max() < tol, name


@pytest.mark.slow
def test_two_rank_bidisperse_run_keeps_processor_fluxes_and_mass(coarse_case, tmp_path):
    """The bidisperse default on two ranks split through the bed (x = 0): each
    solid's face flux is the same, with the sign turned, on the two sides of
    the processor patch, and each solid keeps its volume. A solid-solid drag
    coefficient set cell by cell with stale processor-patch values broke both
    (in a hand-made restart of the rolling 5456-cell bed: fluxes apart by 3e-4
    of their size, 6e-7 of the fines lost a step)."""
    scene = load_scene("size", cells=1400, end_time=0.06, write_interval=0.06,
                       stop_when_steady=False, n_procs=2)
    case = _initialised(scene, tmp_path / "np2", coarse_case)
    decompose = FoamFile(case / "system" / "decomposeParDict")
    decompose["coeffs"]["n"] = [2, 1, 1]
    assert run_case(case, progress_every=600) == 0
    t = max(written_times(case))
    last = next(d.name for d in (case / "processor0").iterdir()
                if d.name[0].isdigit() and float(d.name) == t)
    for name in ("phi.small", "phi.large"):
        sides = [np.asarray(FoamFile(case / f"processor{i}" / last / name)
                            ["boundaryField"][f"procBoundary{i}to{1 - i}"]["value"])
                 for i in (0, 1)]
        assert sides[0].size > 10
        assert np.abs(sides[0] + sides[1]).max() <= 1e-10 * np.abs(sides[0]).max(), name
    c = DrumCase(case)
    for phase in ("small", "large"):
        mass = [float(np.sum(c.field(f"alpha.{phase}", s) * c.mesh.volumes)) for s in (0, t)]
        assert abs(mass[1] - mass[0]) / mass[0] < 1e-12, phase
