"""The c_d fit of scripts/segregation_calibration.py against the force balance it inverts."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "scripts"))

import segregation_calibration as cal  # noqa: E402
from reduced.closures import Grains, segregation_length  # noqa: E402

G = 9.81
DEPTH, MU, KAPPA = 0.0066, 0.727, 1.0


def closures_flux(grains: Grains, c_d: float, *, phi: float, alpha: float, gamma_dot: float,
                  depth: float) -> float:
    """The fines' volume flux into the bed, alpha phi_s (w_s - w), from the forces and the drag."""
    rho_b = phi * grains.rho_s + (1 - phi) * grains.rho_l
    dp_dz = alpha * rho_b * G                      # the layer's contact pressure holds its weight
    f_s = phi / (phi + (grains.d_l / grains.d_s)**KAPPA * (1 - phi))
    down = alpha * phi * grains.rho_s * G - f_s * dp_dz   # weight less the fines' pressure share
    eta = MU * dp_dz * depth / gamma_dot
    k = 6 * c_d * eta * alpha * phi * (1 - phi) * (1 / grains.d_s**2 + 1 / grains.d_l**2)
    slip = down / k                                  # w_s - w_l
    return alpha * phi * (1 - phi) * slip


@pytest.mark.parametrize("pair", cal.GRAIN_PAIRS, ids=[p[0] for p in cal.GRAIN_PAIRS])
def test_the_fitted_cd_gives_the_dem_fits_flux(pair):
    """At the fitted c_d the closures' flux at the reference depth is S gammaDot phi (1 - phi)."""
    name, d_s, d_l, rho_s, rho_l = pair
    grains = Grains(d_s, d_l, rho_s, rho_l)
    c_d = cal.fitted_cd(grains, depth=DEPTH, kappa=KAPPA, mu=MU)
    assert c_d > 0, name
    for gamma_dot, alpha in ((5.0, 0.5), (20.0, 0.58)):
        flux = closures_flux(grains, c_d, phi=0.5, alpha=alpha, gamma_dot=gamma_dot, depth=DEPTH)
        assert flux == pytest.approx(segregation_length(grains) * gamma_dot * 0.25, rel=1e-12)


def test_equal_densities_keep_the_size_fit():
    """With one density G is phi_s - f_s: the size scene's c_d is the Schlick fit's 0.0183."""
    grains = Grains(175e-6, 1000e-6, 1760.0, 1760.0)
    f_s = 0.5 / (0.5 + 1000 / 175 * 0.5)
    assert cal.force_gap(grains, 0.5, 1.0) == pytest.approx(0.5 - f_s, rel=1e-14)
    assert cal.fitted_cd(grains, depth=DEPTH, kappa=1.0, mu=MU) == pytest.approx(0.01828, rel=1e-3)


def test_one_diameter_is_the_light_grains_buoyancy():
    """With one diameter G = -phi_s phi_l (rho_l - rho_s) / rho_b: the light grains rise."""
    grains = Grains(3e-3, 3e-3, 1760.0, 3000.0)
    rho_b = 0.5 * (1760.0 + 3000.0)
    assert cal.force_gap(grains, 0.5, 1.0) == pytest.approx(-0.25 * 1240.0 / rho_b, rel=1e-14)
    assert segregation_length(grains) < 0


def test_opposite_signs_give_no_fit():
    """Light fines at R = 2, rho_s/rho_l = 0.4: the closures lift them, the DEM fits sink them."""
    grains = Grains(0.5e-3, 1e-3, 800.0, 2000.0)
    assert cal.force_gap(grains, 0.5, 1.0) < 0 < segregation_length(grains)
    assert math.isnan(cal.fitted_cd(grains, depth=DEPTH, kappa=1.0, mu=MU))


def test_at_the_critical_support_the_push_vanishes():
    """The fill scenes' grains: with beta_c of the weight partitioned, G = 0; equal densities: 0."""
    grains = Grains(175e-6, 1000e-6, 1760.0, 3000.0)
    beta = cal.critical_support(grains, 0.5, 1.0)
    f_s = cal.stress_fraction(0.5, grains.size_ratio, 1.0)
    rho_b = 0.5 * (1760.0 + 3000.0)
    f_beta = beta * f_s + (1 - beta) * 0.5
    assert 0 < beta < 1
    assert 0.5 * 1760.0 - f_beta * rho_b == pytest.approx(0.0, abs=1e-9)
    assert cal.critical_support(Grains(175e-6, 1000e-6, 1760.0, 1760.0), 0.5, 1.0) == 0.0


@pytest.mark.parametrize("scene_name, pair", [("size", "size scene"), ("scaled_size", "scaled drum"),
                                              ("density", "density scene"),
                                              ("scaled_density", "scaled density"),
                                              ("scaled_fill", "scaled fill")])
def test_the_scene_table_runs_each_scene_at_its_grains_fit(scene_name, pair):
    """The scenes' c_d is their grains' fit to two figures (the fill scenes keep the size scene's)."""
    from cases.scene import load_scene

    name, d_s, d_l, rho_s, rho_l = next(p for p in cal.GRAIN_PAIRS if p[0] == pair)
    scene = load_scene(scene_name)
    light, heavy = sorted(scene.phases, key=lambda p: (p.diameter, p.density))
    assert (light.diameter, heavy.diameter, light.density, heavy.density) == (d_s, d_l, rho_s, rho_l)
    fit = cal.fitted_cd(Grains(d_s, d_l, rho_s, rho_l), depth=DEPTH, kappa=KAPPA, mu=MU)
    assert scene.solid_drag_cd == pytest.approx(fit, rel=0.1)
