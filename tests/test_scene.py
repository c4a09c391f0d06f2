"""Scene table, validation of bad input, and what the generator writes."""

from __future__ import annotations

import json
import math
import re

import pytest
from foamlib import FoamFile

from cases.cli import main as drum_case
from cases.generate import generate
from cases.scene import SceneError, load_scene, load_table


def test_every_scene_of_the_table_is_valid():
    table = load_table()
    assert "monodisperse" in table
    for name in table:
        load_scene(name)


@pytest.mark.parametrize("override, names", [
    ({"fill": 0.0}, "'fill'"),
    ({"fill": 1.2}, "'fill'"),
    ({"fill": -0.1}, "'fill'"),
    ({"rpm": 0.0}, "'rpm'"),
    ({"rpm": -2.0}, "'rpm'"),
    ({"drum_diameter": -0.4}, "'drum_diameter'"),
    ({"phases": [{"name": "p", "diameter": -1e-3, "density": 3000.0}]}, "'phases[0].diameter'"),
    ({"phases": [{"name": "p", "diameter": 1e-3, "density": 0.0}]}, "'phases[0].density'"),
    ({"phases": [{"name": "p", "diameter": 1e-3}]}, "'phases[0].density'"),
    ({"phases": [{"name": "p", "diameter": 1e-3, "density": 1.0, "colour": 1}]}, "'phases[0].colour'"),
    ({"cells": 300}, "'cells'"),
    ({"pressure_tolerance": 0.0}, "'pressure_tolerance'"),
    ({"cells": 5500.5}, "'cells'"),
    ({"fil": 0.2}, "'fil'"),
    ({"fill_definition": "weight"}, "'fill_definition'"),
    ({"restitution": 1.5}, "'restitution'"),
    ({"alpha_initial": 0.7}, "'alpha_initial'"),
    ({"friction_angle_fast": 20.0}, "'friction_angle_fast'"),
    ({"friction_i0": 0.0}, "'friction_i0'"),
    ({"friction_pressure": "kinetic"}, "'friction_pressure'"),
    ({"friction_stress": "shared"}, "'friction_stress'"),
    ({"collisional_pressure": "kinetic"}, "'collisional_pressure'"),
    ({"mixture_pressure_alpha0": 0.1}, "'mixture_pressure_alpha0'"),
    ({"pressure_work": "own"}, "'pressure_work'"),
    ({"mixture_pressure_alpha1": 0.7}, "'mixture_pressure_alpha1'"),
    ({"segregation_pressure_gradient": "wieght"}, "'segregation_pressure_gradient'"),
    ({"segregation_gate": "dilute"}, "'segregation_gate'"),
    ({"friction_pressure": "total", "solver": "twoPhaseEulerFoam",
      "frictional_stress_model": "JohnsonJacksonSchaeffer"}, "'friction_pressure'"),
    ({"friction_fluctuation_strain_rate": True, "frictional_stress_model": "muI"},
     "'friction_fluctuation_strain_rate'"),
])
def test_bad_input_names_the_parameter(override, names):
    with pytest.raises(SceneError, match=re.escape(names)):
        load_scene("monodisperse", **override)


def test_fill_definitions():
    by_height = load_scene("monodisperse", fill=0.15)
    assert by_height.bed_depth == pytest.approx(0.06)
    by_volume = load_scene("monodisperse", fill=0.15, fill_definition="volume")
    assert by_volume.fill_area_fraction == pytest.approx(0.15, rel=1e-9)
    half = load_scene("monodisperse", fill=0.5, fill_definition="volume")
    assert half.bed_depth == pytest.approx(half.drum_radius, rel=1e-9)


def test_generated_dictionaries_carry_the_scene_values(tmp_path):
    # the two-phase solver's layout (the N-phase one: tests/test_scenes.py)
    scene = load_scene("monodisperse", rpm=3.0, restitution=0.8, fill=0.2,
                       solver="twoPhaseEulerFoam")
    case = generate(scene, tmp_path / "c")
    phase = scene.phases[0]
    props = FoamFile(case / "constant" / "phaseProperties")
    assert props["phases"] == [phase.name, "air"]
    assert props[phase.name]["constantCoeffs"]["d"] == pytest.approx(phase.diameter)
    assert props[phase.name]["alphaMax"] == pytest.approx(scene.alpha_max)
    assert props["drag"][0][1]["type"] == "GidaspowErgunWenYu"
    thermo = FoamFile(case / "constant" / f"thermophysicalProperties.{phase.name}")
    assert thermo["mixture"]["equationOfState"]["rho"] == pytest.approx(phase.density)
    assert FoamFile(case / "constant" / "thermophysicalProperties.air")["thermoType"][
        "equationOfState"] == "adiabaticPerfectFluid"
    kt = FoamFile(case / "constant" / f"turbulenceProperties.{phase.name}")["RAS"]
    assert kt["RASModel"] == "kineticTheory"
    coeffs = kt["kineticTheoryCoeffs"]
    assert coeffs["equilibrium"] is False
    assert coeffs["e"] == pytest.approx(0.8)
    assert coeffs["frictionalStressModel"] == scene.frictional_stress_model == "muI"
    assert coeffs["JohnsonJacksonSchaefferCoeffs"]["phi"] == pytest.approx(scene.friction_angle)
    mu_i = coeffs["muICoeffs"]
    assert mu_i["phi2"] == pytest.approx(scene.friction_angle_fast)
    assert mu_i["I0"] == pytest.approx(scene.friction_i0)
    assert mu_i["pressure"] == scene.friction_pressure == "total"
    for field in (f"U.{phase.name}", "U.air"):
        wall = FoamFile(case / "0.orig" / field)["boundaryField"]["wall"]
        assert wall["type"] == "rotatingWallVelocity"
        assert wall["omega"] == pytest.approx(3.0 * 2 * math.pi / 60)
    g = FoamFile(case / "constant" / "g")["value"]
    assert list(g) == pytest.approx([0, -9.81, 0])
    fv = FoamFile(case / "system" / "fvSolution")["PIMPLE"]
    assert fv["pRefValue"] == pytest.approx(1e5)
    box = FoamFile(case / "system" / "setFieldsDict")["regions"][0][1]["box"]
    assert box[1][1] == pytest.approx(-0.2 + 0.2 * 0.4)
    assert (case / "Allrun").stat().st_mode & 0o111
    assert (case / "drum.geo").exists()


def test_generator_refuses_to_overwrite_results(tmp_path):
    scene = load_scene("monodisperse")
    case = generate(scene, tmp_path / "c")
    with pytest.raises(SceneError, match="--force"):
        generate(scene, case)
    generate(scene, case, force=True)
    (case / "1.5").mkdir()
    (case / "1.5" / "alpha.particles").write_text("x")
    with pytest.raises(SceneError, match="results"):
        generate(scene, case, force=True)
    assert (case / "1.5" / "alpha.particles").read_text() == "x"


def test_cli_reports_bad_input_without_writing(tmp_path, capsys):
    out = tmp_path / "never"
    assert drum_case(["generate", "monodisperse", "-o", str(out), "--set", "fill=1.2"]) == 2
    assert "'fill'" in capsys.readouterr().err
    assert not out.exists()



def test_allclean_returns_a_case_to_its_generated_state(tmp_path):
    import subprocess

    case = generate(load_scene("monodisperse"), tmp_path / "c")
    for d in ("0", "0.5", "12", "processor0", "postProcessing", "constant/polyMesh"):
        (case / d).mkdir(parents=True)
        (case / d / "x").write_text("1")
    (case / "log.twoPhaseEulerFoam").write_text("log")
    subprocess.run(["./Allclean"], cwd=case, check=True)
    left = sorted(p.name for p in case.iterdir())
    assert left == ["0.orig", "Allclean", "Allrun", "constant", "drum.geo", "scene.json", "system"]
    assert (case / "constant" / "phaseProperties").exists()


def test_layered_bed_splits_the_segment_area_by_fraction():
    from cases.scene import _segment_area

    scene = load_scene("size", initial_state="layered", phases=[
        {"name": "small", "diameter": 175e-6, "density": 1760.0, "fraction": 0.3},
        {"name": "large", "diameter": 1e-3, "density": 1760.0, "fraction": 0.7}])
    depths = scene.layer_depths()
    total = _segment_area(scene.drum_radius, scene.bed_depth)
    assert depths[-1] == scene.bed_depth
    assert _segment_area(scene.drum_radius, depths[0]) / total == pytest.approx(0.3, rel=1e-9)


def test_unknown_initial_state_is_named():
    with pytest.raises(SceneError, match="initial_state"):
        load_scene("size", initial_state="stirred")


@pytest.mark.parametrize("scenes, message", [
    ('[scenes.a]\ninherits = "b"\n', "unknown scene 'b'"),
    ('[scenes.a]\ninherits = "b"\n[scenes.b]\ninherits = "a"\n', "loops"),
])
def test_bad_inherits_is_named(tmp_path, scenes, message):
    path = tmp_path / "table.toml"
    path.write_text(scenes)
    with pytest.raises(SceneError, match=message):
        load_table(path)


def test_a_scene_of_these_grains_takes_their_fit_and_names_what_is_wrong(tmp_path):
    """``grains_rheology`` sets the three mu(I) parameters from the fit's JSON,
    rounded, in the table and as an override; setting one of them beside it
    is refused (a child must drop the key first); a missing, unreadable or
    unfitted fit is refused by name, for that scene alone."""
    fit = tmp_path / "fit.json"
    fit.write_text(json.dumps({"fitted": True, "friction_angle": 21.137,
                               "friction_angle_fast": 85.541, "I0": 1.11993}))
    table = tmp_path / "table.toml"
    base = ('[scenes.a]\nphases = [{ name = "s", diameter = 1e-3, density = 2500.0,'
            ' fraction = 1.0 }]\nfriction_angle = 40.0\n'
            f'[scenes.b]\ninherits = "a"\ngrains_rheology = "{fit}"\n')

    def mu(scene):
        return scene.friction_angle, scene.friction_angle_fast, scene.friction_i0

    table.write_text(base + '[scenes.d]\ninherits = "b"\ngrains_rheology = ""\nfriction_i0 = 0.5\n')
    assert mu(load_scene("b", table)) == (21.14, 85.54, 1.12)
    assert mu(load_scene("d", table)) == (36.0, 60.0, 0.5)
    assert mu(load_scene("a", table, grains_rheology=str(fit))) == (21.14, 85.54, 1.12)
    assert mu(load_scene("b", table, grains_rheology="", friction_angle=30.0))[0] == 30.0
    with pytest.raises(SceneError, match="'friction_angle' but inherits 'grains_rheology'"):
        load_scene("b", table, friction_angle=30.0)
    for extra, message in (
            ('[scenes.c]\ninherits = "b"\nfriction_i0 = 0.5\n', "inherits 'grains_rheology'"),
            (f'[scenes.c]\ninherits = "a"\ngrains_rheology = "{fit}"\nfriction_angle = 30.0\n',
             "'grains_rheology' and 'friction_angle'")):
        table.write_text(base + extra)
        with pytest.raises(SceneError, match=message):
            load_table(table)
    table.write_text(base)
    for content, message in ((None, "no fit"), ("{", "fit.json: Expecting"),
                             (json.dumps({"fitted": False}), "holds no mu"),
                             (json.dumps([1, 2]), "holds no mu"),
                             (json.dumps({"fitted": True, "friction_angle": None,
                                          "friction_angle_fast": 80.0, "I0": 1.0}),
                              "holds no mu")):
        fit.unlink(missing_ok=True)
        if content is not None:
            fit.write_text(content)
        assert load_scene("a", table).friction_angle == 40.0
        with pytest.raises(SceneError, match=f"parameter 'grains_rheology'.*{message}"):
            load_scene("b", table)


def test_virtual_mass_is_off_by_default_and_named_where_unavailable(tmp_path):
    from cases.generate import generate

    plain = generate(load_scene("size", cells=700), tmp_path / "plain")
    assert "constantCoefficient" not in (plain / "constant" / "phaseProperties").read_text()
    with_vm = generate(load_scene("size", cells=700, virtual_mass_coefficient=0.5),
                       tmp_path / "vm")
    text = (with_vm / "constant" / "phaseProperties").read_text()
    assert text.count("Cvm             0.5;") == 2
    with pytest.raises(SceneError, match="virtual_mass_coefficient"):
        load_scene("size", virtual_mass_coefficient=-0.5)
    with pytest.raises(SceneError, match="virtual_mass_coefficient.*reactingMultiphaseEulerFoam"):
        load_scene("monodisperse", solver="twoPhaseEulerFoam", virtual_mass_coefficient=0.5)


def test_pressure_solver_and_outer_loop_settings_reach_fvsolution(tmp_path):
    """The GAMG settings and residualControl of issue 25's levers, as generated."""
    default = FoamFile(generate(load_scene("size", cells=1400), tmp_path / "a")
                       / "system" / "fvSolution")
    p = default["solvers"]["p_rgh"]
    assert (p["smoother"], p["nCellsInCoarsestLevel"], p["relTol"]) == ("DIC", 10, 0.01)
    assert p["maxIter"] == 200
    final = default["solvers"]["p_rghFinal"]
    assert "$p_rgh" in final and "maxIter" not in final  # the final solve takes the cap too
    assert "residualControl" not in default["PIMPLE"]
    # the bidisperse scenes' default: the final solve on the last outer corrector only
    assert default["PIMPLE"]["finalPressureOnFinalIter"] is True
    tuned = FoamFile(generate(load_scene("size", cells=1400, pressure_smoother="GaussSeidel",
                                         pressure_coarsest_cells=50, pressure_rel_tol=0.05,
                                         outer_residual_tolerance=1e-3,
                                         relaxed_outer_pressure=False), tmp_path / "b")
                     / "system" / "fvSolution")
    p = tuned["solvers"]["p_rgh"]
    assert (p["smoother"], p["nCellsInCoarsestLevel"], p["relTol"]) == ("GaussSeidel", 50, 0.05)
    assert tuned["PIMPLE"]["residualControl"]["p_rgh"]["tolerance"] == pytest.approx(1e-3)
    assert tuned["PIMPLE"]["finalPressureOnFinalIter"] is False
    with pytest.raises(SceneError, match="relaxed_outer_pressure"):
        load_scene("monodisperse", solver="twoPhaseEulerFoam", relaxed_outer_pressure=True)
    for key, bad in (("pressure_smoother", "ILU"), ("pressure_rel_tol", 1.5),
                     ("outer_residual_tolerance", -1.0), ("pressure_max_iterations", 0),
                     ("pressure_max_iterations", 200.5)):
        with pytest.raises(SceneError, match=key):
            load_scene("size", **{key: bad})
