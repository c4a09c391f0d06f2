"""The dense-regime solid-solid closures of src/multiSolidKineticTheory.

- the effective-viscosity drag (solidSolidEffectiveViscosity) and the stress
  fractions of the segregation force (solidSolidSegregation) against the
  independent numpy transcription of tests/ktgf_reference.py, to 1e-6, on
  the fields of one 1e-10 s step of a 25-cell box from prescribed fields;
"""

from __future__ import annotations

import math
import numpy as np
import pytest

import ktgf_reference as ref
from conftest import requires_openfoam
from test_multisolid import (ALPHA_MIN_FRICTION, PHI, PHI2, I0, FRICTION_CFR, _close, _g0,  # noqa: F401
                             closure_case, closure_run)

pytestmark = [requires_openfoam, pytest.mark.openfoam]

CD, GAMMA_DOT0 = 0.7, 0.3
DENSE = dict(solid_drag_model="solidSolidEffectiveViscosity", solid_drag_cd=CD,
             solid_drag_shear_rate_floor=GAMMA_DOT0, closure_diagnostics=True,
             frictional_stress_model="muI", friction_angle=PHI, friction_angle_fast=PHI2,
             friction_i0=I0)
PAIR = "smallAndLarge"
#: the segregation force is a lift model of the ordered pair (small in large)
LIFT_PAIR = "smallInLarge"
#: the partition term of the weight alone: no shear gate, remixing or phase-pressure correction
WEIGHT_PARTITION = dict(DENSE, segregation_stress_fraction="sizeRatioPower", segregation_kappa=1.3,
                        segregation_shear_rate=0.0, remixing_coefficient=0.0,
                        segregation_mixture_pressure=False, segregation_pressure_gradient="weight")


@pytest.fixture(scope="module")
def dense_case(tmp_path_factory):
    """One step with the effective-viscosity drag and the size-ratio-power partition."""
    return closure_run(tmp_path_factory.mktemp("dense"), "dense", **DENSE,
                       segregation_stress_fraction="sizeRatioPower", segregation_kappa=1.3)


@pytest.fixture(scope="module")
def gray_thornton_case(tmp_path_factory):
    """The same step with the Gray-Thornton partition."""
    return closure_run(tmp_path_factory.mktemp("gt"), "gt", **DENSE,
                       segregation_stress_fraction="GrayThornton", segregation_b=0.7)


def _sines():
    return math.sin(math.radians(PHI)), math.sin(math.radians(PHI2))


def test_effective_viscosity_drag(dense_case):
    solids, field = dense_case
    small, large = solids
    mus, mu2 = _sines()
    pressure = field(f"pContact.{PAIR}")
    assert (pressure > 0).sum() >= 3 and (pressure == 0).sum() >= 3, "the box spans friction"
    expected = ref.effective_viscosity_exchange(
        small.alpha, large.alpha, small.diameter, large.diameter, small.density, large.density,
        field(f"gammaDot.{PAIR}"), pressure, cd=CD, mus=mus, mu2=mu2, i0=I0,
        gamma_dot0=GAMMA_DOT0)
    _close(field(f"Kvisc.{PAIR}"), expected, "K_visc")
    # the pair's exchange is the collisional one plus K_visc
    base = ref.syamlal_exchange(small, large, _g0(solids)(0, 1), FRICTION_CFR)
    _close(field(f"Kd.{PAIR}"), base + expected, "K_ls + K_visc")
    # it dominates the collisional exchange where the box is packed
    assert np.max(expected[pressure > 0] / base[pressure > 0]) > 10


def test_contact_pressure_holds_the_frictional_pressure(dense_case, closure_case):
    """pContact = pf(alpha_s) + sum P_s; in the first step the P_s of the
    last correct() are zero, so it is the mixture's frictional pressure."""
    _, field = dense_case
    _, field_ref = closure_case
    pf_mixture = field_ref("pf.small") + field_ref("pf.large")
    _close(field(f"pContact.{PAIR}")[pf_mixture > 0], pf_mixture[pf_mixture > 0], "pContact")


def test_size_ratio_power_stress_fraction(dense_case):
    solids, field = dense_case
    small, large = solids
    phi = small.alpha / (small.alpha + large.alpha)
    expected = ref.stress_fraction_size_ratio_power(phi, small.diameter, large.diameter, 1.3)
    _close(field(f"stressFraction.{LIFT_PAIR}"), expected, "f_small (kappa 1.3)")
    assert np.all(expected < phi), "the small grains carry less than their share"


def test_gray_thornton_stress_fraction(gray_thornton_case):
    solids, field = gray_thornton_case
    small, large = solids
    phi = small.alpha / (small.alpha + large.alpha)
    expected = ref.stress_fraction_gray_thornton(phi, small.diameter, large.diameter, 0.7)
    _close(field(f"stressFraction.{LIFT_PAIR}"), expected, "f_small (b 0.7)")



def test_partition_of_the_weight(tmp_path):
    """pressureGradient weight: the force on the fines is (f_s - phi_s) alpha rho_b g.

    Without remixing and the phase pressure's correction the written field
    (minus the force on the fines) is the partition term alone, ungated.
    """
    solids, field = closure_run(tmp_path, "weight", **WEIGHT_PARTITION, segregation_gate="none")
    small, large = solids
    alpha = small.alpha + large.alpha
    phi = small.alpha / alpha
    f = ref.stress_fraction_size_ratio_power(phi, small.diameter, large.diameter, 1.3)
    rho_b = phi * small.density + (1 - phi) * large.density
    force = field(f"segregationForce.{LIFT_PAIR}")
    _close(force[:, 1], (f - phi) * alpha * rho_b * -9.81, "weight partition, y")
    assert np.all(force[:, 0] == 0) and np.all(force[:, 2] == 0)


@pytest.mark.parametrize("gate", ["frictional", "packing"])
def test_a_gate_sieves_only_under_enduring_contact(tmp_path, closure_case, gate):
    """The weight partition times the gate, 0 where the box has no contact.

    frictional: the written gate is pf/pContact of the same step (pf from
    the reference box's written pf fields); packing: the ramp from 0 at
    alphaMinFriction/2 to 1 at alphaMinFriction in the solids fraction.
    The force is the gate times the ungated one.
    """
    solids, field = closure_run(tmp_path, gate, **WEIGHT_PARTITION, segregation_gate=gate)
    small, large = solids
    alpha = small.alpha + large.alpha
    if gate == "frictional":
        _, field_ref = closure_case
        pf = field_ref("pf.small") + field_ref("pf.large")
        pressure = field(f"pContact.{PAIR}")
        expected_gate = np.where(pressure > 0, pf / np.where(pressure > 0, pressure, 1.0), 0.0)
    else:
        half = ALPHA_MIN_FRICTION / 2
        expected_gate = np.clip((alpha - half) / half, 0.0, 1.0)
        assert np.any((expected_gate > 0) & (expected_gate < 1)), "the box spans the ramp"
    written = field(f"sieveGate.{LIFT_PAIR}")
    _close(written, expected_gate, f"{gate} gate")
    assert (written == 0).sum() >= 3 and (written > 0.99).sum() >= 3, "the box spans the gate"
    phi = small.alpha / alpha
    f = ref.stress_fraction_size_ratio_power(phi, small.diameter, large.diameter, 1.3)
    rho_b = phi * small.density + (1 - phi) * large.density
    force = field(f"segregationForce.{LIFT_PAIR}")
    _close(force[:, 1], expected_gate * (f - phi) * alpha * rho_b * -9.81, f"{gate}-gated partition")
    assert np.all(force[written == 0] == 0)


def test_the_frictional_gate_is_the_frictional_share_of_the_contact_pressure(tmp_path):
    """Two steps, so that the contact pressure holds the kinetic pressures
    P_s of the first step's correct() (the prescribed Theta): the gate
    pf/(pf + sum P_s) then takes values between 0 and 1, as in a flowing
    layer, and the written gate is that share, to 1e-6."""
    _, field = closure_run(tmp_path, "frictional2", steps=2, **WEIGHT_PARTITION,
                           segregation_gate="frictional")
    pf = field("pf.small") + field("pf.large")
    kinetic = field("Ps.small") + field("Ps.large")
    pressure = field(f"pContact.{PAIR}")
    _close(pressure, pf + kinetic, "pContact = pf + sum P_s")
    expected = np.where(pressure > 0, pf / np.where(pressure > 0, pressure, 1.0), 0.0)
    written = field(f"sieveGate.{LIFT_PAIR}")
    _close(written, expected, "frictional gate")
    assert ((written > 0.05) & (written < 0.95)).sum() >= 3, "the gate takes values between 0 and 1"


def test_a_drum_from_rest_starts_under_the_segregation_force(tmp_path):
    """The scaled drum from rest, 0.01 s, with the partition force ungated.

    At rest the pair's shear rate is 0; a gate gammaDot^2/(gammaDot^2 +
    gammaDot_c^2) with gammaDot_c = 0 was 0/0 there, and the first step NaN.
    """
    from cases.generate import generate
    from cases.run import run_case
    from cases.scene import load_scene
    from conftest import run
    from postprocess.io import DrumCase

    scene = load_scene("scaled_size", cells=500, end_time=0.01, write_interval=0.01,
                       stop_when_steady=False, solid_drag_model="solidSolidEffectiveViscosity",
                       solid_hindrance_coefficient=0.0, solid_drag_cd=0.2,
                       segregation_stress_fraction="sizeRatioPower", segregation_shear_rate=0.0,
                       closure_diagnostics=True)
    case = generate(scene, tmp_path / "rest")
    run(["./Allrun", "-mesh"], case, "Allrun.mesh")
    assert run_case(case, progress_every=600) == 0
    c = DrumCase(case)
    force = c.field(f"segregationForce.{LIFT_PAIR}", 0.01)
    assert np.all(np.isfinite(force)) and np.max(np.abs(force)) > 0
    assert np.all(np.isfinite(c.field("alpha.small", 0.01)))
