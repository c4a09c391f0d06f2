"""Shared fixtures: the OpenFOAM environment check and generated coarse cases."""

from __future__ import annotations

import shutil
import sys
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent

#: the Schaeffer friction on the frictional pressure alone: the closure and
#: settling tests written for it pin it (the table's default is mu(I) on the
#: total pressure since 2026-12-15)
SCHAEFFER_ON_PF = {"frictional_stress_model": "JohnsonJacksonSchaeffer",
                   "friction_pressure": "frictional"}
# scripts/ holds drivers that tests exercise too (stability, benchmarks)
sys.path.insert(0, str(ROOT / "scripts"))


def have_openfoam() -> bool:
    """Whether the rebuilt solvers are on the PATH (scripts/env.sh sourced).

    Debian's own binaries do not count: the driver refuses them
    (:func:`cases.run.check_solver`), so a test would fail, not skip.
    """
    from cases.run import RunError, check_solver

    try:
        for solver in ("twoPhaseEulerFoam", "reactingMultiphaseEulerFoam"):
            check_solver(solver)
    except RunError:
        return False
    return shutil.which("gmshToFoam") is not None


requires_openfoam = pytest.mark.skipif(
    not have_openfoam(), reason="OpenFOAM environment missing: run ./Alltest (sources scripts/env.sh)")
requires_lammps = pytest.mark.skipif(shutil.which("lmp") is None,
                                     reason="LAMMPS (lmp) missing: run scripts/setup")


def run(cmd: list[str], cwd: Path, log: str) -> subprocess.CompletedProcess:
    """Run a command in a case, output to log.<name>; fail the test with its tail."""
    with open(cwd / f"log.{log}", "w") as fh:
        proc = subprocess.run(cmd, cwd=cwd, stdout=fh, stderr=subprocess.STDOUT)
    if proc.returncode != 0:
        tail = (cwd / f"log.{log}").read_text().splitlines()[-25:]
        pytest.fail(f"{' '.join(cmd)} failed in {cwd}:\n" + "\n".join(tail))
    return proc


def stop_once_stepping(proc: subprocess.Popen, log: Path, steps: int = 5,
                       timeout: float = 300) -> tuple[str, str]:
    """SIGTERM ``proc`` once the solver log ``log`` shows ``steps`` time steps; its output.

    Fails the test if ``proc`` ends first or the steps take over ``timeout`` s.
    """
    import signal
    import time

    deadline = time.monotonic() + timeout
    while not (log.exists() and log.read_text().count("\nTime = ") > steps):
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(1)
    proc.send_signal(signal.SIGTERM)
    return proc.communicate(timeout=timeout)


def box_case(tmp: Path, name: str, *, nx: int, ny: int, length: float, height: float,
             scene_name: str = "size", **overrides) -> Path:
    """A case of a scene (default: the three-phase size scene) on a blockMesh box."""
    from cases.generate import generate
    from cases.scene import load_scene
    from mesh.box_mesh import box_block_mesh

    scene = load_scene(scene_name, **overrides)
    case = generate(scene, tmp / name)
    (case / "system" / "blockMeshDict").write_text(box_block_mesh(length, height, nx, ny))
    run(["blockMesh"], case, "blockMesh")
    run(["cp", "-r", "0.orig", "0"], case, "cp")
    return case


def one_step_box(tmp: Path, name: str, fields: dict, *, n: int, scene_name: str,
                 write_objects: list[str] | None = None, steps: int = 1, **overrides):
    """A ``n`` x ``n`` box of a scene after one 1e-10 s step from prescribed fields.

    ``fields`` maps a field name of ``0/`` to its internal values; the
    closures evaluated from them are then in the written time, at full
    precision, along with ``write_objects`` (registered fields the solver
    does not write itself). ``steps`` 2 or more runs that many steps, so
    that what a step takes from the previous one's ``correct()`` (the
    kinetic pressures) is set. Returns a reader ``field(name) -> ndarray``
    of the last step.
    """
    from foamlib import FoamFieldFile, FoamFile

    case = box_case(tmp, name, nx=n, ny=n, length=0.05, height=0.05, scene_name=scene_name,
                    write_format="ascii", n_outer_correctors=1, adjust_time_step=False,
                    delta_t=1e-10, end_time=steps * 1e-10, write_interval=1e-10, **overrides)
    for field, values in fields.items():
        with FoamFieldFile(case / "0" / field) as f:
            f.internal_field = values
    with FoamFile(case / "system" / "controlDict") as cd:
        cd["writeControl"] = "timeStep"
        cd["writeInterval"] = 1
        cd["writePrecision"] = 15
        solver = cd["application"]
        if write_objects:
            cd["functions"]["closures"] = {
                "type": "writeObjects", "libs": ["utilityFunctionObjects"],
                "objects": write_objects, "writeOption": "anyWrite", "writeControl": "writeTime"}
    run([solver], case, solver)
    times = [d for d in case.iterdir()
             if d.is_dir() and d.name[0].isdigit() and d.name not in ("0", "0.orig")]
    assert times, f"{solver} wrote no time in {case}"
    last = max(times, key=lambda d: float(d.name))
    return lambda field: np.asarray(FoamFieldFile(last / field).internal_field, dtype=float)


# "package": the tests folder's scope, made once for the whole run (tests/
# is not a Python package); the tests take its mesh and initial fields
@pytest.fixture(scope="package")
def coarse_case(tmp_path_factory) -> Path:
    """The monodisperse scene on the coarse mesh, meshed and initialised (not run)."""
    from cases.generate import generate
    from cases.scene import load_scene

    case = tmp_path_factory.mktemp("coarse") / "monodisperse"
    scene = load_scene("monodisperse", cells=1400, end_time=0.3, write_interval=0.1)
    generate(scene, case)
    run(["./Allrun", "-mesh"], case, "Allrun.mesh")
    return case
