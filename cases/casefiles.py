"""What every kind of case shares: template rendering and the scene record.

:mod:`cases.generate` (OpenFOAM cases), :mod:`cases.dem` (LAMMPS cases)
and the reduced model's writer all fill ``@name@`` placeholders, record the
scene in ``scene.json`` and refuse to overwrite results; these helpers live
below all of them, so that none imports another in a circle.
"""

from __future__ import annotations

import json
import re
from dataclasses import asdict
from pathlib import Path
from typing import Any

from cases.scene import ROOT, Scene, SceneError, from_mapping
from mesh.drum_mesh import cell_count
from postprocess.io import time_folders

TEMPLATES = Path(__file__).resolve().parent / "template"
_PLACEHOLDER = re.compile(r"@([a-z_][a-z0-9_]*)@")

#: what a field missing from an older scene.json meant, where it differs from
#: today's default: Scene's defaults until 2026-12-17 (today's are the scene
#: table's), and the GAMG iteration cap until 2026-12-24 (v1912's own)
_DEFAULTS_OF_OLDER_RECORDS = {
    "solver": "twoPhaseEulerFoam", "alpha_min_friction": 0.5, "friction_angle": 28.5,
    "face_momentum": False, "frictional_stress_model": "JohnsonJacksonSchaeffer",
    "friction_i0": 0.279, "friction_pressure": "frictional", "pressure_max_iterations": 1000}


def foam_text(value: Any) -> str:
    """A Python value as OpenFOAM dictionary text."""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.12g}"
    return str(value)


def render(text: str, values: dict[str, str], source: Path) -> str:
    """Fill ``@name@`` placeholders; an unknown name is an error, not a blank."""
    def fill(match: re.Match[str]) -> str:
        key = match.group(1)
        if key not in values:
            raise SceneError(f"template {source}: no value for placeholder '@{key}@'")
        return values[key]

    return _PLACEHOLDER.sub(fill, text)


def has_results(case: Path) -> bool:
    """Whether a case directory holds written times beyond 0 (or processor dirs)."""
    if any(t > 0 for t, _ in time_folders(case)):
        return True
    return any(child.is_dir() and child.name.startswith("processor")
               for child in (case.iterdir() if case.is_dir() else ()))


def check_target(case: Path, force: bool, has_output: bool = False) -> None:
    """Refuse to generate into a case folder that holds results, or exists without ``force``.

    ``has_output``: the caller's own test for results beyond written times
    (a DEM case's restart files).
    """
    if case.exists() and any(case.iterdir()):
        if has_results(case) or has_output:
            raise SceneError(f"{case} already holds results; not overwriting them"
                             " (run its Allclean, or generate elsewhere)")
        if not force and (case / "scene.json").exists():
            raise SceneError(f"{case} exists; use --force to regenerate it")


def write_rendered(case: Path, rendered: dict[Path, str]) -> None:
    """Write rendered template files below ``case``; ``Allrun`` and ``Allclean`` executable."""
    for rel, text in rendered.items():
        out = case / rel
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text)
        if rel.name in ("Allrun", "Allclean"):
            out.chmod(0o755)


def scene_record(scene: Scene) -> dict[str, Any]:
    """The scene's parameters and derived values, as written to ``scene.json``."""
    record = asdict(scene)
    record["derived"] = {
        "drum_radius": scene.drum_radius, "omega": scene.omega, "period": scene.period,
        "froude": scene.froude, "bed_depth": scene.bed_depth,
        "fill_area_fraction": scene.fill_area_fraction,
        "mesh_counts": list(scene.mesh_counts), "mesh_cells": cell_count(*scene.mesh_counts),
    }
    return record


def scene_from_record(record: dict[str, Any]) -> Scene:
    """The scene of a ``scene.json`` record (a case's, or an archive's)."""
    record = {k: v for k, v in record.items() if k != "derived"}
    # a record written before a field existed ran with that field's default
    # of the time, not today's
    record = {**_DEFAULTS_OF_OLDER_RECORDS, **record}
    return from_mapping(record.pop("name"), record)


def read_scene(case: Path) -> Scene:
    """The scene a case was generated from (its ``scene.json``)."""
    path = Path(case) / "scene.json"
    if not path.exists():
        raise SceneError(f"{case} has no scene.json: not a generated drum case")
    return scene_from_record(json.loads(path.read_text()))
