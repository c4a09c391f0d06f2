"""Case generator: a scene's parameters + the solver's template -> an OpenFOAM case.

The template is ``cases/template/common/`` (the files every solver shares)
overlaid by ``cases/template/<solver>/`` (the files that differ: the phase
system and the granular model); both hold real OpenFOAM files with
``@name@`` placeholders. Files with ``SOLID`` in their name are written once
per granular phase (``alpha.SOLID`` -> ``alpha.small``, ``alpha.large``).
Nothing is written until the scene has been validated, and an existing case
is only replaced with ``force=True``; a case that already holds results
(time directories other than 0) is never replaced.

The command line (``drum-case``) is :mod:`cases.cli`.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

# the helpers every kind of case shares, re-exported: callers import them from here
from cases.casefiles import (ROOT, TEMPLATES, check_target, foam_text, has_results, read_scene,
                             render, scene_record, write_rendered)
from cases.scene import Scene, SceneError, load_scene, scene_differences
from mesh.drum_mesh import GEO_FILE, cell_count

__all__ = ["ROOT", "TEMPLATES", "foam_text", "generate", "has_results", "parse_overrides",
           "read_scene", "render", "scene_record", "scene_values", "table_differences"]
_foam = foam_text


def scene_values(scene: Scene) -> dict[str, str]:
    """Every placeholder value of the case-wide template files."""
    values = {k: _foam(getattr(scene, k)) for k in scene.__dataclass_fields__
              if k not in ("phases", "notes")}
    nc, nr = scene.mesh_counts
    r = scene.drum_radius
    bed_top = -r + scene.bed_depth
    solids = scene.phases
    values.update(
        template=scene.solver,
        scene=scene.name,
        drum_root=str(ROOT),
        drum_radius=_foam(r),
        omega=_foam(scene.omega),
        mesh_nc=str(nc),
        mesh_nr=str(nr),
        mesh_cells=str(cell_count(nc, nr)),
        h_ref=_foam(bed_top),
        alpha_air_bed=_foam(1.0 - scene.alpha_initial),
        solid_alpha_fields=" ".join(f"alpha.{p.name}" for p in solids),
        solid_theta_fields=" ".join(f"Theta.{p.name}" for p in solids),
        default_solid_values="\n".join(
            f"    volScalarFieldValue alpha.{p.name} 0" for p in solids),
        bed_regions=bed_regions(scene),
        outer_residual_control=outer_residual_control(scene),
        indices_step=("# mixing and segregation indices of every written time\ndrum-post indices ."
                      if len(solids) == 2 else "# (one solid: no mixing indices)"),
    )
    if scene.solver == "reactingMultiphaseEulerFoam":
        values["libs_entry"] = ('// the multi-solid kinetic theory of src/ (on LD_LIBRARY_PATH)\n'
                                'libs            ("libmultiSolidKineticTheory.so");')
        values.update(multiphase_values(scene))
    else:
        values["libs_entry"] = ('// the mu(I) friction of src/ (on LD_LIBRARY_PATH)\n'
                                'libs            ("libtwoPhaseKineticTheory.so");')
    if len(solids) == 1:
        # Two-phase templates name their one solid in case-wide files.
        values.update(phase_values(scene, 0))
    return values


def common_block(name: str, values: dict[str, str]) -> str:
    """The block ``common/_blocks/<name>`` of the template, rendered with ``values``."""
    src = TEMPLATES / "common" / "_blocks" / name
    return render(src.read_text(), values, src)


def outer_residual_control(scene: Scene) -> str:
    """The PIMPLE ``residualControl`` of ``fvSolution``, or a comment where every corrector runs."""
    if scene.outer_residual_tolerance <= 0:
        return "// no residualControl: every outer corrector runs"
    return common_block("residualControl", {
        "outer_residual_tolerance": _foam(scene.outer_residual_tolerance)}).rstrip("\n")


def bed_regions(scene: Scene) -> str:
    """The ``regions`` of ``setFieldsDict``: the initial bed, mixed or layered."""
    r = scene.drum_radius
    if scene.initial_state == "mixed":
        layers = [(0.0, scene.bed_depth, {p.name: scene.alpha_initial * p.fraction
                                          for p in scene.phases})]
    else:
        tops = scene.layer_depths()
        bottoms = [0.0] + tops[:-1]
        layers = [(lo, hi, {q.name: scene.alpha_initial if q is p else 0.0 for q in scene.phases})
                  for lo, hi, p in zip(bottoms, tops, scene.phases)]
    blocks = []
    for lo, hi, alphas in layers:
        # depth 0 is the drum's bottom; the lowest box reaches below it
        y_lo = -2 * r if lo == 0.0 else -r + lo
        blocks.append(common_block("bedRegion", {
            "box_min": f"{_foam(-2 * r)} {_foam(y_lo)} -1",
            "box_max": f"{_foam(2 * r)} {_foam(-r + hi)} 1",
            "alpha_air_bed": _foam(1.0 - scene.alpha_initial),
            "region_values": "\n".join(f"            volScalarFieldValue alpha.{n} {_foam(a)}"
                                        for n, a in alphas.items()),
        }))
    return "".join(blocks).rstrip("\n")


def multiphase_values(scene: Scene) -> dict[str, str]:
    """The per-phase and per-pair blocks of an N-phase ``phaseProperties``.

    Each block is a template file of ``<solver>/_blocks/`` rendered once per
    granular phase (or pair of granular phases) and joined.
    """
    blocks = TEMPLATES / scene.solver / "_blocks"
    base = {k: _foam(getattr(scene, k)) for k in (
        "alpha_max", "solid_friction_coefficient", "solid_hindrance_coefficient",
        "virtual_mass_coefficient", "solid_drag_model", "solid_drag_cd", "friction_angle",
        "friction_angle_fast", "friction_i0", "solid_drag_shear_rate_floor",
        "closure_diagnostics", "segregation_stress_fraction", "segregation_b",
        "segregation_kappa", "remixing_coefficient", "segregation_mixture_pressure",
        "segregation_shear_rate", "segregation_pressure_gradient", "segregation_gate")}
    # v1912's phase models (phaseModel/phaseModel/phaseModels.C): the same
    # pure, inert, moving phase with or without its energy equation
    base["phase_model"] = "pureIsothermalPhaseModel" if scene.isothermal else "purePhaseModel"

    def each(block: str, values: list[dict[str, str]]) -> str:
        src = blocks / block
        text = src.read_text()
        return "".join(render(text, {**base, **v}, src) for v in values).rstrip("\n")

    phases = [phase_values(scene, i) for i in range(len(scene.phases))]
    names = [p.name for p in scene.phases]
    pairs = [{"phase_a": a, "phase_b": b} for i, a in enumerate(names) for b in names[i + 1:]]
    return {
        "n_solids": str(len(names)),
        "solid_names": " ".join(names),
        "solid_phase_dicts": each("solidPhase", phases) + "\n",
        "gas_solid_drag": each("gasSolidDrag", phases),
        "solid_solid_drag": each("solidSolidDrag", pairs) if scene.solid_solid_drag else "",
        "solid_solid_segregation": (each("solidSolidSegregation", pairs)
                                    if scene.segregation_stress_fraction != "none" else ""),
        # the segregation force is a lift model of the ordered pair (a in b):
        # full weight where b counts as the continuous phase
        "segregation_blending": (
            f"    lift\n    {{\n        type            none;\n"
            f"        continuousPhase {names[-1]};\n    }}"
            if scene.segregation_stress_fraction != "none" else ""),
        "phase_model": base["phase_model"],
        # an isothermal phase solves no energy equation: the heat-transfer
        # models' K would be computed each outer corrector for nothing
        "heat_transfer": "" if scene.isothermal else each("heatTransfer", phases),
        "virtual_mass": each("virtualMass", phases) if scene.virtual_mass_coefficient else "",
    }


def phase_values(scene: Scene, index: int) -> dict[str, str]:
    """Placeholder values of a per-phase (``SOLID``) file."""
    p = scene.phases[index]
    return {"phase": p.name, "d": _foam(p.diameter), "rho": _foam(p.density),
            "fraction": _foam(p.fraction)}


def generate(scene: Scene, case: Path, force: bool = False) -> Path:
    """Write the case for a scene into ``case``.

    Parameters
    ----------
    scene : Scene
        A validated scene.
    case : Path
        Target directory; created if missing.
    force : bool
        Replace the files of an existing case that has no results yet.

    Returns
    -------
    Path
        The case directory.
    """
    case = Path(case)
    if scene.solver == "lammps":
        from cases.dem import generate_dem

        return generate_dem(scene, case, force=force)
    if scene.model == "reduced":
        return _generate_reduced(scene, case, force)
    layers = [TEMPLATES / "common", TEMPLATES / scene.solver]
    if not layers[1].is_dir():
        raise SceneError(f"parameter 'solver': no template {layers[1]}")
    check_target(case, force)
    values = scene_values(scene)
    rendered: dict[Path, str] = {}
    # The solver's layer replaces a common file of the same path.
    sources = {src.relative_to(layer): src for layer in layers
               for src in sorted(layer.rglob("*"))
               if src.is_file() and not src.relative_to(layer).parts[0].startswith("_")}
    for rel, src in sorted(sources.items()):
        text = src.read_text()
        if "SOLID" in rel.name:
            for i in range(len(scene.phases)):
                pv = {**values, **phase_values(scene, i)}
                out = rel.with_name(rel.name.replace("SOLID", scene.phases[i].name))
                rendered[out] = render(text, pv, src)
        else:
            rendered[rel] = render(text, values, src)
    # Everything rendered without error: only now touch the disk.
    case.mkdir(parents=True, exist_ok=True)
    for stale in ("0.orig", "0"):
        if (case / stale).is_dir():
            shutil.rmtree(case / stale)
    write_rendered(case, rendered)
    shutil.copy(GEO_FILE, case / "drum.geo")
    (case / "scene.json").write_text(json.dumps(scene_record(scene), indent=2) + "\n")
    return case


def _generate_reduced(scene: Scene, case: Path, force: bool) -> Path:
    """A reduced-model case (reduced/): its own Allrun, no OpenFOAM template."""
    from reduced.case import write_case

    check_target(case, force)
    write_case(scene, case)
    (case / "scene.json").write_text(json.dumps(scene_record(scene), indent=2) + "\n")
    return case


def _parse_value(text: str) -> Any:
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


def parse_overrides(pairs: list[str]) -> dict[str, Any]:
    """``["fill=0.2", "rpm=5"]`` -> ``{"fill": 0.2, "rpm": 5}``."""
    out: dict[str, Any] = {}
    for pair in pairs:
        if "=" not in pair:
            raise SceneError(f"--set takes key=value, got {pair!r}")
        key, value = pair.split("=", 1)
        out[key.strip()] = _parse_value(value.strip())
    return out


def table_differences(scene: Scene, may_differ: tuple[str, ...] = ("end_time",)) -> list[str]:
    """How a case's scene differs from the scene table's of the same name.

    A case keeps the values it was generated with; after the table changes
    (a new default, say) the user should know that the case runs with its
    old ones. Empty when the table has no such scene or they agree.
    """
    try:
        current = load_scene(scene.name)
    except SceneError:
        return []
    keys = scene_differences(scene, current, may_differ)
    if not keys:
        return []
    diffs = ", ".join(f"{k} (case {getattr(scene, k)!r}, table {getattr(current, k)!r})"
                      for k in keys)
    return [f"the case was generated from an older '{scene.name}' of the scene table;"
            f" it runs with its own values, which differ in: {diffs}."
            " Regenerate it (a new folder) to take the table's."]
