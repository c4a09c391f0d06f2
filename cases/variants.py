"""Cases that are variants of a scene: prepared once, resumed when asked again.

The benchmark and study scripts (``scripts/stability.py``,
``scripts/speed_error.py``) run many variants of a scene in a work folder
that may outlive one call: a call stopped half-way (a signal, the end of a
day) is run again and must pick up each case where it stopped, not
regenerate it. :func:`prepare_case` does that, and shares a mesh between
variants of the same cell count instead of meshing each one.
"""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path
from typing import Iterable

from cases.generate import generate, read_scene
from cases.scene import Scene, scene_differences


#: The scene table's defaults until 2026-12-15 where they have changed since
#: (face momentum, the Schaeffer friction of 45 deg on the frictional
#: pressure alone): the studies measured under them
#: (``scripts/angle_study.py``, ``scripts/speed_error.py``) pin them, so that
#: their tables stay reproducible whatever the table says now.
SCHAEFFER_PF_DEFAULTS = {"frictional_stress_model": "JohnsonJacksonSchaeffer",
                         "friction_angle": 45.0, "friction_pressure": "frictional",
                         "friction_angle_fast": 60.0, "friction_i0": 0.279}

#: ... and the earlier ones: cell-centred momentum, 40 deg from 0.35. (The
#: monodisperse scene ran in twoPhaseEulerFoam then; the bidisperse scenes in
#: reactingMultiphaseEulerFoam.)
CELL_CENTRED_SCHAEFFER_DEFAULTS = {**SCHAEFFER_PF_DEFAULTS, "face_momentum": False,
                                   "friction_angle": 40.0, "alpha_min_friction": 0.35}

#: The bidisperse scenes' granular-temperature pressure work and drag
#: coupling until 2026-12-24: eq 14's own work, the drag lagged between outer
#: correctors. The studies measured under them pin them.
BEFORE_PRESSURE_WORK = {"pressure_work": "phase", "partial_elimination": False}


def select(only: list[str] | None, known: Iterable[str], what: str = "variant",
           option: str = "--only") -> list[str]:
    """The names of ``known`` that ``only`` asks for (all of them without ``only``), in known order.

    A name ``only`` gives that ``known`` does not hold is refused, before
    anything runs or is written, with a message naming ``option`` and
    listing the known names.

    Raises
    ------
    SystemExit
        Naming the unknown names and the known ones (exit status 1).
    """
    known = list(known)
    unknown = [n for n in only or [] if n not in known]
    if unknown:
        raise SystemExit(f"{option}: no {what} named {', '.join(repr(n) for n in unknown)};"
                         f" the known {what}s are: {', '.join(repr(n) for n in known)}")
    return [n for n in known if not only or n in only]


def case_folder(workdir: Path, name: str) -> Path:
    """A plain folder name for a variant called ``name``."""
    return workdir / "".join(ch if ch.isalnum() else "_" for ch in name)


def _mesh_cells(case: Path) -> int:
    return int(json.loads((case / "scene.json").read_text())["derived"]["mesh_cells"])


def prepare_case(scene: Scene, case: Path, mesh_from: Path | None = None,
                 may_differ: tuple[str, ...] = ("end_time",)) -> Path:
    """Generate, mesh and initialise ``case`` for ``scene``, or keep it to resume.

    Parameters
    ----------
    scene : Scene
        The variant's parameters.
    case : Path
        Its folder. A folder already generated for the same scene is kept as
        it is (its written times are resumed by :func:`cases.run.run_case`);
        one generated for another scene is an error, never overwritten.
        Parameters named in ``may_differ`` do not count (the end time: a
        kept case may be run further; pass the end to ``run_case``).
        :data:`cases.scene.RESUMABLE` adds the solver controls, for a
        result that may resume a case run under another default of them.
    mesh_from : Path, optional
        A meshed case whose mesh is copied when it has the same cell count
        and drum diameter (the initial fields are still set for this case).
    """
    if (case / "scene.json").exists() and (case / "0").is_dir():
        if scene_differences(read_scene(case), scene, may_differ):
            raise SystemExit(f"{case} holds another scene than '{scene.name}' asks for;"
                             " remove it or use another work folder")
        return case
    generate(scene, case)
    if (mesh_from is not None and (mesh_from / "constant" / "polyMesh" / "owner").exists()
            and _mesh_cells(mesh_from) == _mesh_cells(case)
            and read_scene(mesh_from).drum_diameter == scene.drum_diameter):
        shutil.copytree(mesh_from / "constant" / "polyMesh", case / "constant" / "polyMesh",
                        dirs_exist_ok=True)
    # meshes if there is no mesh yet, then sets the initial bed
    subprocess.run(["./Allrun", "-mesh"], cwd=case, check=True, capture_output=True)
    return case
