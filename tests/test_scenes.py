"""Every scene of the table: generated dictionaries carry the table's values,
and a short coarse run stays bounded."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
from foamlib import FoamFile

from cases.generate import generate
from cases.scene import load_scene, load_table
from conftest import requires_openfoam, run

#: the continuum scenes (the DEM scenes, solver "lammps": tests/test_dem.py)
SCENES = [name for name, raw in load_table().items() if raw.get("solver") != "lammps"]


@pytest.mark.parametrize("name", SCENES)
def test_generated_dictionaries_carry_the_table_values(name, tmp_path):
    scene = load_scene(name)
    case = generate(scene, tmp_path / name)
    phases = FoamFile(case / "constant" / "phaseProperties")
    assert list(phases["phases"]) == (["air"] if scene.solver != "twoPhaseEulerFoam" else []) + [
        p.name for p in scene.phases] + (["air"] if scene.solver == "twoPhaseEulerFoam" else [])
    for p in scene.phases:
        assert phases[p.name]["constantCoeffs"]["d"] == pytest.approx(p.diameter)
        thermo = FoamFile(case / "constant" / f"thermophysicalProperties.{p.name}")
        assert thermo["mixture"]["equationOfState"]["rho"] == pytest.approx(p.density)
        ras = FoamFile(case / "constant" / f"turbulenceProperties.{p.name}")["RAS"]
        coeffs = ras[f"{ras['RASModel']}Coeffs"]
        assert coeffs["e"] == pytest.approx(scene.restitution)
        assert coeffs["alphaMax"] == pytest.approx(scene.alpha_max)
        assert coeffs["alphaMinFriction"] == pytest.approx(scene.alpha_min_friction)
        assert coeffs["radialModel"] == scene.radial_model
        assert coeffs["frictionalStressModel"] == scene.frictional_stress_model
        assert coeffs["muICoeffs"]["I0"] == pytest.approx(scene.friction_i0)
        assert coeffs["JohnsonJacksonSchaefferCoeffs"]["phi"] == pytest.approx(
            scene.friction_angle)
        if scene.solver == "reactingMultiphaseEulerFoam":
            assert coeffs["frictionPressure"] == scene.friction_pressure
            assert coeffs["frictionStress"] == scene.friction_stress
            assert coeffs["collisionalPressure"] == scene.collisional_pressure
            assert coeffs["alphaMixturePressure0"] == pytest.approx(scene.mixture_pressure_alpha0)
            assert coeffs["alphaMixturePressure1"] == pytest.approx(scene.mixture_pressure_alpha1)
            assert coeffs["pressureWork"] == scene.pressure_work
        wall = FoamFile(case / "0.orig" / f"U.{p.name}")["boundaryField"]["wall"]
        assert wall["omega"] == pytest.approx(scene.omega)
    control = FoamFile(case / "system" / "controlDict")
    assert control["endTime"] == pytest.approx(scene.end_time)
    assert control["application"] == scene.solver
    solvers = FoamFile(case / "system" / "fvSolution")["solvers"]
    assert solvers["p_rgh"]["tolerance"] == pytest.approx(scene.pressure_tolerance)
    if scene.solver == "reactingMultiphaseEulerFoam":
        assert phases["referencePhase"] == "air"
        assert "libmultiSolidKineticTheory.so" in str(control["libs"])
        pairs = [str(k) for k, _ in phases["drag"]] if isinstance(phases["drag"], list) else []
        assert len(pairs) == len(scene.phases) + len(scene.phases) * (len(scene.phases) - 1) // 2
        for key, model in phases["drag"]:
            if list(key)[1] == "and":     # a solid-solid pair
                assert model["type"] == scene.solid_drag_model
                assert model["Cfr"] == pytest.approx(scene.solid_friction_coefficient)
                assert model["Chind"] == pytest.approx(scene.solid_hindrance_coefficient)
                assert model["cd"] == pytest.approx(scene.solid_drag_cd)
        lift = phases["lift"] if isinstance(phases["lift"], list) else []
        if scene.segregation_stress_fraction == "none":
            assert lift == []
        else:
            (key, model), = lift   # the ordered pair (small in large)
            assert [str(k) for k in key] == [scene.phases[0].name, "in", scene.phases[1].name]
            assert model["type"] == "solidSolidSegregation"
            assert model["stressFraction"] == scene.segregation_stress_fraction
            assert model["kappa"] == pytest.approx(scene.segregation_kappa)
            assert model["A"] == pytest.approx(scene.remixing_coefficient)
            blending = phases["blending"]["lift"]
            assert blending["continuousPhase"] == scene.phases[1].name
    # the initial bed: the fractions of the table, at alpha_initial in total
    regions = FoamFile(case / "system" / "setFieldsDict")["regions"]
    text = str(regions)
    for p in scene.phases:
        assert f"alpha.{p.name}" in text


@requires_openfoam
@pytest.mark.openfoam
@pytest.mark.parametrize("name", SCENES)
@pytest.mark.slow
def test_every_scene_runs_a_short_coarse_version(name, tmp_path, coarse_case):
    from postprocess.io import DrumCase

    scene = load_scene(name, cells=1400, end_time=0.1, write_interval=0.05,
                       stop_when_steady=False)
    case = generate(scene, tmp_path / name)
    shutil.copytree(coarse_case / "constant" / "polyMesh", case / "constant" / "polyMesh")
    run(["./Allrun", "-mesh"], case, "Allrun.mesh")
    run(["drum-case", "run", "."], case, "drum-case.run")
    # the progress is in the case too, whoever reads the driver's output
    assert "  t = " in (case / "log.drum-case").read_text()
    c = DrumCase(case)
    times = c.times()
    assert times[-1] == pytest.approx(0.1)
    for t in times:
        total = sum(c.field(f"alpha.{p}", t) for p in c.solid_phases)
        assert np.isfinite(total).all()
        assert total.max() <= scene.alpha_max + 0.01
