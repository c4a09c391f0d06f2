"""scripts/dem_rheology.py: mu(I) of a scene's grains from DEM flows down a rough plane."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest

from cases.scene import grains_scenes, load_scene, scene_differences
from conftest import requires_lammps
from postprocess.coarse_grain import Grains



def test_the_fit_recovers_a_mu_i_law_and_declines_with_too_few_steady_flows():
    from dem_rheology import fit_mu_i, mu_of_i

    inertial = np.array([0.02, 0.05, 0.1, 0.2, 0.4])
    mu = mu_of_i(inertial, 0.38, 0.64, 0.28)
    rows = [{"I": i, "mu": m, "state": "steady"} for i, m in zip(inertial, mu)]
    rows.append({"I": 1.0, "mu": 5.0, "state": "accelerating"})      # left out
    fit = fit_mu_i(rows)
    assert fit["fitted"] and fit["points"] == 5
    assert fit["mu_s"] == pytest.approx(0.38, abs=1e-6)
    assert fit["mu_2"] == pytest.approx(0.64, abs=1e-6)
    assert fit["I0"] == pytest.approx(0.28, rel=1e-5)
    assert fit["friction_angle"] == pytest.approx(math.degrees(math.asin(0.38)), abs=1e-4)
    assert fit["sd_mu_s"] < 1e-6
    three = fit_mu_i(rows[:3])
    assert three["fitted"] and three["sd_I0"] is None     # as many points as coefficients
    few = fit_mu_i(rows[:2] + [{"I": 0.1, "mu": 0.5, "state": "stopped"}])
    assert not few["fitted"] and "2 steady flows" in few["reason"]


def test_profiles_of_a_sheared_lattice_give_its_packing_shear_rate_weight_and_I():
    """A simple cubic lattice of 3 mm grains, 10 layers a quarter diameter
    below the slices' centres, u = G y: the slices of one mean diameter hold
    one layer each; phi = pi/6, gammaDot = G, p the weight of the layers
    above a slice's centre times cos(theta), I from both."""
    from dem_rheology import Chute, profiles

    scene = load_scene("scaled_size_dem")
    d, nx, ny, nz, shear, angle = 3e-3, 6, 10, 4, 20.0, 25.0
    chute = Chute(scene, nx * d, nz * d, 10 * d)
    assert chute.d_mean == pytest.approx(d)
    i, j, k = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    pos = np.column_stack([(i.ravel() + 0.5) * d, (j.ravel() + 0.25) * d, (k.ravel() + 0.5) * d])
    rho = 2500.0
    n = len(pos)
    vel = np.zeros((n, 3))
    vel[:, 0] = shear * pos[:, 1]
    grains = Grains(step=0, types=np.ones(n, int), radii=np.full(n, d / 2),
                    masses=np.full(n, rho * math.pi * d**3 / 6), positions=pos, velocities=vel)
    prof = profiles(chute, angle, [grains, grains])
    layers = slice(0, ny)
    assert prof["phi"][layers] == pytest.approx(np.full(ny, math.pi / 6))
    assert prof["u"][layers] == pytest.approx(shear * (np.arange(ny) + 0.25) * d)
    assert prof["gamma_dot"][1:ny - 1] == pytest.approx(np.full(ny - 2, shear))
    weight = rho * math.pi / 6 * d * 9.81 * math.cos(math.radians(angle))   # one layer's, per area
    p = weight * (ny - 1 - np.arange(ny))
    assert prof["p"][layers] == pytest.approx(p)
    assert prof["I"][1:ny - 1] == pytest.approx(shear * d / np.sqrt(p[1:ny - 1] / rho))


def test_bad_input_names_the_parameter(capsys):
    from dem_rheology import main

    with pytest.raises(SystemExit):
        main(["--angles", "75"])
    assert "angles" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["--time", "1", "--window", "2"])
    assert "window" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["--width", "1.5"])
    assert "'width'" in capsys.readouterr().err


def test_a_random_base_is_a_disordered_monolayer_without_overlaps():
    """--base random: frozen grains that do not overlap (across the periodic
    sides too), centred at 0 to d/2, covering the base more than a jammed
    random disk packing's half; the lattice is one grain per d x d."""
    from dem_rheology import Chute, base_grains, base_top

    scene = load_scene("scaled_density_dem")
    d = max(p.diameter for p in scene.phases)
    chute = Chute(scene, 12 * d, 6 * d, 12 * d, "random")
    base = base_grains(chute, seed=7)
    assert np.all((base[:, 1] >= 0) & (base[:, 1] <= 0.5 * d))
    dd = base[:, None, :] - base[None, :, :]
    dd[..., 0] -= chute.length * np.round(dd[..., 0] / chute.length)
    dd[..., 2] -= chute.width * np.round(dd[..., 2] / chute.width)
    gaps = np.sqrt(np.einsum("ijk,ijk->ij", dd, dd))[np.triu_indices(len(base), 1)]
    assert gaps.min() >= d * (1 - 1e-12)
    coverage = len(base) * math.pi * d**2 / 4 / (chute.length * chute.width)
    assert coverage > 0.5
    assert len({round(y / d, 3) for y in base[:, 1]}) > len(base) // 2
    lattice = base_grains(Chute(scene, 12 * d, 6 * d, 12 * d))
    assert len(lattice) == 72 and np.all(lattice[:, 1] == 0)
    # depths start at the base's mean top: half a diameter up for the lattice
    assert base_top(chute, lattice) == pytest.approx(d / 2)
    assert base_top(chute, base) == pytest.approx(np.mean(base[:, 1]) + d / 2)
    assert d / 2 < base_top(chute, base) < d
    with pytest.raises(ValueError, match="base"):
        base_grains(Chute(scene, 12 * d, 6 * d, 12 * d, "rough"))


@pytest.mark.parametrize("variant, scene_name, parent, fit_file, dem", [
    ("calibrated drum, default closures", "scaled_size_calibrated", "scaled_size",
     "dem_rheology.json", "scaled_size_dem"),
    ("calibrated density, default closures", "scaled_density_calibrated", "scaled_density",
     "dem_rheology_density.json", "scaled_density_dem"),
])
def test_the_calibrated_drum_takes_the_written_fit(variant, scene_name, parent, fit_file, dem):
    """The scenes scaled_size_calibrated and scaled_density_calibrated (and
    segregation_study's "calibrated" variants, which run them) have the
    mu(I) of their grains' fit, rounded, the one place it is written; all
    else but their smaller step is their parent scene's."""
    from pathlib import Path

    from segregation_study import variant_scene

    fit = json.loads((Path(__file__).resolve().parent.parent / "docs" / "results"
                      / fit_file).read_text())
    scene = variant_scene(variant, 1400, 1.0)
    assert fit["fitted"] and fit["scene"] == dem
    assert scene.name == scene_name
    assert scene.friction_angle == pytest.approx(fit["friction_angle"], abs=0.01)
    assert scene.friction_angle_fast == pytest.approx(fit["friction_angle_fast"], abs=0.01)
    assert scene.friction_i0 == pytest.approx(fit["I0"], abs=0.001)
    assert scene_differences(load_scene(scene_name), load_scene(parent), ("name",)) == [
        "friction_angle", "friction_angle_fast", "friction_i0", "grains_rheology", "max_co",
        "max_delta_t", "notes"]
    assert grains_scenes()[parent] == scene_name


@requires_lammps
@pytest.mark.lammps
@pytest.mark.slow
def test_a_short_flow_down_the_plane_runs_and_is_measured(tmp_path):
    from dem_rheology import main

    out = tmp_path / "rheology.csv"
    assert main(["--angles", "28", "--time", "0.3", "--window", "0.1", "--length", "6",
                 "--width", "2", "--depth", "6", "--workdir", str(tmp_path), "-o", str(out)]) == 0
    (row,) = list(csv.DictReader(open(out)))
    assert row["state"] in ("steady", "accelerating", "stopped")
    assert float(row["I"]) > 0 and float(row["mu"]) == pytest.approx(math.tan(math.radians(28)))
    # the grains moved down the slope and the layer is dense
    assert float(row["mean_speed_second_half"]) > 0.01
    assert 0.4 < float(row["phi_bulk"]) < 0.7
    facts = json.loads((tmp_path / "angle_28" / "chute.json").read_text())
    assert facts["dt"] < 0.1 * facts["contact_time"]
    assert not json.loads(out.with_suffix(".json").read_text())["fitted"]
