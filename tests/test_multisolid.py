"""The multi-solid kinetic theory library (src/multiSolidKineticTheory).

- closures: a 25-cell box with prescribed fractions, granular temperatures
  and velocities runs one step of 1e-10 s in reactingMultiphaseEulerFoam and
  writes its closure fields; they must match an independent numpy
  implementation (tests/ktgf_reference.py) to 1e-6 relative;
- packing: a three-phase bed settling in a closed box, and the coarse
  three-phase drum, stay within sum(alpha_s) <= alphaMax + 0.01, without NaN,
  and conserve each solid's mass to 1e-6.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from foamlib import FoamFieldFile

import ktgf_reference as ref
from conftest import SCHAEFFER_ON_PF, box_case, one_step_box, requires_openfoam, run

pytestmark = [requires_openfoam, pytest.mark.openfoam]

N = 5  # cells per side of the closure box
def _write(case: Path, name: str, values: np.ndarray) -> None:
    f = FoamFieldFile(case / "0" / name)
    with f:
        f.internal_field = values


# ------------------------------------------------------------------ closures
E = 0.9
FR, ETA, P_EXP, DELTA_MIN = 0.05, 2.0, 5.0, 0.05
ALPHA_MAX, ALPHA_MIN_FRICTION, RESIDUAL = 0.62, 0.35, 1e-4
FRICTION_CFR = 0.1


#: the pair's closures the box tests start from, whatever the size scene's
#: (Syamlal's exchange alone, no segregation force, eq 7's own pPrime)
FORMER_PAIR = {"solid_drag_model": "solidSolidSyamlal", "solid_hindrance_coefficient": 0.0,
               "segregation_stress_fraction": "none", "collisional_pressure": "phase"}


def closure_run(tmp: Path, name: str, steps: int = 1, **overrides):
    """``steps`` 1e-10 s steps from prescribed fields; returns (solids, field)."""
    n = N * N
    rng = np.random.default_rng(7)
    # Total solids from dilute to past alphaMinFriction; compositions 10-90 %.
    total = np.linspace(0.02, 0.60, n)
    share = rng.uniform(0.1, 0.9, n)
    a_small, a_large = total * share, total * (1 - share)
    u_small, u_large = rng.uniform(-0.2, 0.2, (n, 3)), rng.uniform(-0.2, 0.2, (n, 3))
    u_small[:, 2] = u_large[:, 2] = 0.0
    fields = {"alpha.small": a_small, "alpha.large": a_large,
              "alpha.air": 1 - a_small - a_large, "Theta.small": rng.uniform(1e-4, 1e-2, n),
              "Theta.large": rng.uniform(1e-4, 1e-2, n), "U.small": u_small, "U.large": u_large}
    # Different densities, so that a denominator with rho_l twice shows.
    field = one_step_box(
        tmp, name, fields, n=N, scene_name="size", steps=steps,
        write_objects=[f"{q}.{p}" for q in ("gs0", "Ps", "pf", "lambda", "kappa")
                       for p in ("small", "large")] + ["Kd.smallAndLarge"],
        phases=[{"name": "small", "diameter": 175e-6, "density": 1760.0, "fraction": 0.5},
                {"name": "large", "diameter": 1000e-6, "density": 3000.0, "fraction": 0.5}],
        restitution=E, alpha_max=ALPHA_MAX, alpha_min_friction=ALPHA_MIN_FRICTION,
        friction_fr=FR, friction_eta=ETA, friction_p=P_EXP, friction_alpha_delta_min=DELTA_MIN,
        solid_friction_coefficient=FRICTION_CFR,
        **{**SCHAEFFER_ON_PF, **FORMER_PAIR, **overrides})

    # The exchange coefficient is evaluated before the step's pressure
    # correction has made the random velocities solenoidal: the prescribed
    # velocities are its input. Everything else is evaluated at the end.
    velocity = {"small": u_small, "large": u_large}
    solids = [ref.Solid(field(f"alpha.{p}"), field(f"Theta.{p}"), velocity[p], d, rho, E)
              for p, d, rho in (("small", 175e-6, 1760.0), ("large", 1000e-6, 3000.0))]
    return solids, field


#: friction angle of the closure box, and the mu(I) coefficients: a small
#: I0, so that mu(I) is far from sin(phi) at the box's inertial numbers and
#: a wrong I shows
PHI, PHI2, I0 = 40.0, 60.0, 0.002


@pytest.fixture(scope="module")
def closure_case(tmp_path_factory):
    """The closures of the table's models, one step from prescribed fields."""
    return closure_run(tmp_path_factory.mktemp("closures"), "closures", friction_angle=PHI)


@pytest.fixture(scope="module")
def closure_case_mu_i(tmp_path_factory):
    """The same step with the mu(I) friction (src/.../frictionalStressModels/muI)."""
    return closure_run(tmp_path_factory.mktemp("closures_mu_i"), "closures_mu_i",
                       frictional_stress_model="muI", friction_angle=PHI,
                       friction_angle_fast=PHI2, friction_i0=I0)


@pytest.fixture(scope="module")
def closure_case_mu_i_mixture(tmp_path_factory):
    """The mu(I) step with the mixture's frictional shear stress (frictionStress mixture)."""
    return closure_run(tmp_path_factory.mktemp("closures_mu_i_mix"), "closures_mu_i_mix",
                       frictional_stress_model="muI", friction_angle=PHI,
                       friction_angle_fast=PHI2, friction_i0=I0, friction_stress="mixture")


@pytest.fixture(scope="module")
def closure_case_pprime(tmp_path_factory):
    """The table's closures with pPrime.<phase> written (closure diagnostics)."""
    return closure_run(tmp_path_factory.mktemp("closures_pp"), "closures_pp",
                       friction_angle=PHI, closure_diagnostics=True)


#: the mixture weight's ramp of the pPrime box, not the default (0.05, 0.1),
#: so that the test shows the coefficients are read
MIXTURE_RAMP = (0.1, 0.3)


@pytest.fixture(scope="module")
def closure_case_pprime_mixture(tmp_path_factory):
    """The same with the mixture's collisional part in pPrime and in the pressure work."""
    return closure_run(tmp_path_factory.mktemp("closures_pp_mix"), "closures_pp_mix",
                       friction_angle=PHI, closure_diagnostics=True,
                       collisional_pressure="mixture", pressure_work="mixture",
                       mixture_pressure_alpha0=MIXTURE_RAMP[0],
                       mixture_pressure_alpha1=MIXTURE_RAMP[1])


@pytest.fixture(scope="module")
def closure_case_fluctuation(tmp_path_factory):
    """The same step with Theta/d^2 in the frictional strain rate (Srivastava-Sundaresan)."""
    return closure_run(tmp_path_factory.mktemp("closures_fsr"), "closures_fsr",
                       friction_angle=PHI, friction_fluctuation_strain_rate=True)


#: the hindrance coefficient of the closure box [s/m2]: large, so that it
#: dominates K_ls where the box is packed
C_HIND = 1e5


@pytest.fixture(scope="module")
def closure_case_hindrance(tmp_path_factory):
    """The same step with the solid-solid hindrance term (Gera et al. 2004)."""
    return closure_run(tmp_path_factory.mktemp("closures_hind"), "closures_hind",
                       friction_angle=PHI, solid_hindrance_coefficient=C_HIND)


@pytest.fixture(scope="module")
def closure_case_total_pressure(tmp_path_factory):
    """The same step with the friction on pf + P_s (frictionPressure total)."""
    return closure_run(tmp_path_factory.mktemp("closures_total"), "closures_total",
                       friction_angle=PHI, friction_pressure="total")


def _close(actual, expected, what):
    expected = np.broadcast_to(expected, np.shape(actual))
    scale = np.maximum(np.abs(expected), 1e-300)
    worst = np.max(np.abs(actual - expected) / scale)
    assert worst < 1e-6, f"{what}: worst relative error {worst:.2e}"


def _g0(solids):
    return lambda i, j: ref.radial_ma_ahmadi(solids, i, j, ALPHA_MAX, ALPHA_MIN_FRICTION)


def test_inputs_survive_the_step(closure_case):
    """The tiny step leaves the prescribed state as it was (else the comparison is moot)."""
    solids, field = closure_case
    assert solids[0].alpha.max() > 0.2 and (solids[0].alpha + solids[1].alpha).max() > 0.55


def test_radial_distribution(closure_case):
    solids, field = closure_case
    g0 = _g0(solids)
    _close(field("gs0.small"), g0(0, 0), "g0_ss of small")
    _close(field("gs0.large"), g0(1, 1), "g0_ss of large")


def test_granular_pressure_eq7(closure_case):
    solids, field = closure_case
    g0 = _g0(solids)
    _close(field("Ps.small"), ref.collisional_pressure(solids, 0, g0), "P_s of small")
    _close(field("Ps.large"), ref.collisional_pressure(solids, 1, g0), "P_s of large")


def test_frictional_pressure_on_total_solids(closure_case):
    solids, field = closure_case
    kw = dict(fr=FR, eta=ETA, p=P_EXP, alpha_max=ALPHA_MAX, alpha_min_friction=ALPHA_MIN_FRICTION,
              alpha_delta_min=DELTA_MIN, residual_alpha=RESIDUAL)
    pf = [ref.frictional_pressure_share(solids, s, **kw) for s in (0, 1)]
    assert (pf[0] > 0).sum() >= 3, "the box must have cells above alphaMinFriction"
    _close(field("pf.small"), pf[0], "frictional pressure share of small")
    _close(field("pf.large"), pf[1], "frictional pressure share of large")


def test_viscosities_and_conductivity(closure_case):
    solids, field = closure_case
    g0 = _g0(solids)
    for s, name in enumerate(("small", "large")):
        g = g0(s, s)
        kinetic = field(f"nut.{name}") - field(f"nuFric.{name}")
        _close(kinetic, np.minimum(ref.shear_viscosity(solids[s], g), 1000.0), f"nu_s of {name}")
        _close(field(f"lambda.{name}"), ref.bulk_viscosity(solids[s], g), f"lambda of {name}")
        _close(field(f"kappa.{name}"), ref.conductivity(solids[s], g), f"kappa of {name}")


def test_mu_i_friction_is_schaeffer_times_mu_of_i_over_sin_phi(closure_case,
                                                                closure_case_mu_i):
    """nu_mu(I) = nu_Schaeffer mu(I)/sin(phi), with I from the mixture's pressure.

    The shear rate is recovered from the Schaeffer run (nu = pf/rho sin(phi)
    / gammaDot); the two runs start from the same fields and take the same
    1e-10 s step.
    """
    solids, field = closure_case
    _, field_mu_i = closure_case_mu_i
    alphas = ref.total_solids(solids)
    mus, mu2 = np.sin(np.radians(PHI)), np.sin(np.radians(PHI2))
    for s, name in enumerate(("small", "large")):
        solid = solids[s]
        nu_s, nu_i = field(f"nuFric.{name}"), field_mu_i(f"nuFric.{name}")
        pf_by_rho = field(f"pf.{name}") / solid.density
        # cells with friction, below the maxNut cap in both runs
        cells = ((nu_s > 0) & (field(f"nut.{name}") < 999.0)
                 & (field_mu_i(f"nut.{name}") < 999.0))
        assert cells.sum() >= 3, f"{name}: too few frictional cells below the cap"
        gamma_dot = pf_by_rho[cells] * mus / nu_s[cells]
        p_mixture_by_rho = pf_by_rho[cells] * alphas[cells] / solid.alpha[cells]
        inertial = ref.inertial_number(gamma_dot, solid.diameter, p_mixture_by_rho)
        expected = pf_by_rho[cells] * ref.mu_of_i(inertial, mus, mu2, I0) / gamma_dot
        assert np.max(expected / nu_s[cells]) > 1.05, "mu(I) must differ from sin(phi) here"
        worst = np.max(np.abs(nu_i[cells] / expected - 1))
        assert worst < 1e-4, f"{name}: mu(I) viscosity off by {worst:.2e} relative"
        # ... and I from the phase's share of the pressure would fail here
        wrong = pf_by_rho[cells] * ref.mu_of_i(
            ref.inertial_number(gamma_dot, solid.diameter, pf_by_rho[cells]),
            mus, mu2, I0) / gamma_dot
        assert np.max(np.abs(wrong / expected - 1)) > 1e-3


def test_mixture_friction_stress(closure_case, closure_case_mu_i_mixture):
    """frictionStress mixture: nu_k = pf mu(I)/(rho_k gammaDot_k), with the
    mixture's pf and I on the volume-mean diameter sum alpha_n d_n/alpha_s.

    The shear rate is recovered from the Schaeffer run, as above.
    """
    solids, field = closure_case
    _, field_mix = closure_case_mu_i_mixture
    alphas = ref.total_solids(solids)
    d_bar = sum(s.alpha * s.diameter for s in solids) / alphas
    mus, mu2 = np.sin(np.radians(PHI)), np.sin(np.radians(PHI2))
    pf_mixture = field("pf.small") + field("pf.large")
    for s, name in enumerate(("small", "large")):
        solid = solids[s]
        nu_s, nu_m = field(f"nuFric.{name}"), field_mix(f"nuFric.{name}")
        cells = ((nu_s > 0) & (field(f"nut.{name}") < 999.0)
                 & (field_mix(f"nut.{name}") < 999.0))
        assert cells.sum() >= 3, f"{name}: too few frictional cells below the cap"
        gamma_dot = field(f"pf.{name}")[cells] / solid.density * mus / nu_s[cells]
        p_by_rho = pf_mixture[cells] / solid.density
        inertial = ref.inertial_number(gamma_dot, d_bar[cells], p_by_rho)
        expected = p_by_rho * ref.mu_of_i(inertial, mus, mu2, I0) / gamma_dot
        worst = np.max(np.abs(nu_m[cells] / expected - 1))
        assert worst < 1e-4, f"{name}: mixture friction off by {worst:.2e} relative"
        # the phase's own share and diameter (the default) would fail here
        own = field(f"pf.{name}")[cells] / solid.density * ref.mu_of_i(
            ref.inertial_number(gamma_dot, solid.diameter, p_by_rho), mus, mu2, I0) / gamma_dot
        assert np.max(np.abs(own / expected - 1)) > 0.1


def _collisional_pprime(solids, s, step=1e-6):
    """d P_s/d alpha_s along a change of every alpha at fixed composition (eq 7, numpy)."""
    def pressure(scale):
        scaled = [ref.Solid(x.alpha * scale, x.theta, x.velocity, x.diameter, x.density,
                            x.restitution) for x in solids]
        return ref.collisional_pressure(scaled, s, _g0(scaled))
    return (pressure(1 + step) - pressure(1 - step)) / (2 * step * solids[s].alpha)


def test_phase_pressure_derivative(closure_case_pprime, closure_case_pprime_mixture):
    """pPrime_s: its collisional part is dP_s/dalpha_s of eq 7 at fixed
    composition (phase); under collisionalPressure mixture the mixture's
    sum_n phi_n of those takes its place with the weight w, 0 below a
    solids fraction of alphaMixturePressure0, 1 above alphaMixturePressure1
    (here MIXTURE_RAMP, not the defaults); the frictional part pf' is the
    same for every solid and cancels in the differences used here."""
    solids, field = closure_case_pprime
    _, field_mix = closure_case_pprime_mixture
    alphas = ref.total_solids(solids)
    phi = [s.alpha / alphas for s in solids]
    own_c = [field(f"pPrime.{n}") for n in ("small", "large")]
    mix_c = [field_mix(f"pPrime.{n}") for n in ("small", "large")]
    # eq 7's derivative, where g0's packing term is not held at
    # alphaMinFriction (above it the C++ takes g0' of the unclipped form,
    # the numpy the clipped one's 0)
    cells = alphas < ALPHA_MIN_FRICTION
    assert cells.sum() >= 5
    own = [_collisional_pprime(solids, s) for s in range(2)]
    expected = (own[0] - own[1])[cells]
    worst = np.max(np.abs((own_c[0] - own_c[1])[cells] - expected)) / np.max(np.abs(expected))
    assert worst < 1e-5, f"pPrime_small - pPrime_large off by {worst:.2e} of its largest"
    # the mixture's part, weighted: 0 below the ramp, 1 above it, linear in it
    lo, hi = MIXTURE_RAMP
    w = np.clip((alphas - lo) / (hi - lo), 0.0, 1.0)
    assert (w == 0).sum() >= 2 and (w == 1).sum() >= 3 and ((w > 0) & (w < 1)).sum() >= 1
    mean = sum(p * c for p, c in zip(phi, own_c))
    for k, name in enumerate(("small", "large")):
        expected = w * (own_c[k] - mean)
        scale = np.max(np.abs(own_c[k] - mean))
        worst = np.max(np.abs(own_c[k] - mix_c[k] - expected)) / scale
        assert worst < 1e-6, f"{name}: mixture pPrime off by {worst:.2e} of its largest"
    packed = w == 1
    _close(mix_c[0][packed], mix_c[1][packed], "mixture pPrime where packed")


def test_pressure_work(closure_case_pprime, closure_case_pprime_mixture):
    """The granular temperature's pressure work acts with eq 7's own P_s
    (pressureWork phase); under pressureWork mixture with the phase's share
    of the mixture's collisional pressure, w phi_s sum_n P_n + (1 - w) P_s,
    w the mixture weight of pPrime."""
    solids, field = closure_case_pprime
    _, field_mix = closure_case_pprime_mixture
    g0 = _g0(solids)
    own = [ref.collisional_pressure(solids, s, g0) for s in range(2)]
    alphas = ref.total_solids(solids)
    lo, hi = MIXTURE_RAMP
    w = np.clip((alphas - lo) / (hi - lo), 0.0, 1.0)
    for k, name in enumerate(("small", "large")):
        _close(field(f"pressureWork.{name}"), own[k], f"pressure work of {name}, phase")
        share = w * solids[k].alpha / alphas * (own[0] + own[1]) + (1 - w) * own[k]
        _close(field_mix(f"pressureWork.{name}"), share, f"pressure work of {name}, mixture")
        # the fines' share differs from their own P_s (the test can fail)
        assert np.max(np.abs(share - own[k]) / own[k]) > 0.1


def test_solid_solid_exchange(closure_case):
    solids, field = closure_case
    g_ls = _g0(solids)(0, 1)
    expected = ref.syamlal_exchange(solids[0], solids[1], g_ls, FRICTION_CFR)
    _close(field("Kd.smallAndLarge"), expected, "K_ls")
    # The pair is symmetric ...
    _close(ref.syamlal_exchange(solids[1], solids[0], g_ls, FRICTION_CFR), expected, "K_sl")
    # ... and the rho_l-twice denominator of a public implementation would fail here.
    l, s = solids
    wrong = expected * (l.density * l.diameter**3 + s.density * s.diameter**3) / (
        l.density * (l.diameter**3 + s.diameter**3))
    assert np.max(np.abs(wrong / expected - 1)) > 1e-3


def test_solid_solid_hindrance_adds_c_times_the_mixture_frictional_pressure(
        closure_case, closure_case_hindrance):
    """K_ls = Syamlal + C_hind p_f(alpha_s), p_f of the total solids fraction.

    From the first step on: the term takes the fractions the exchange is
    assembled with, not the phases' pf of the last correct() (zero then).
    """
    solids, field = closure_case
    _, field_hind = closure_case_hindrance
    kw = dict(fr=FR, eta=ETA, p=P_EXP, alpha_max=ALPHA_MAX, alpha_min_friction=ALPHA_MIN_FRICTION,
              alpha_delta_min=DELTA_MIN, residual_alpha=RESIDUAL)
    pf_mixture = sum(ref.frictional_pressure_share(solids, s, **kw) for s in (0, 1))
    packed = pf_mixture > 0
    assert packed.sum() >= 3 and (~packed).sum() >= 3
    base = ref.syamlal_exchange(solids[0], solids[1], _g0(solids)(0, 1), FRICTION_CFR)
    _close(field_hind("Kd.smallAndLarge"), base + C_HIND * pf_mixture, "K_ls with hindrance")
    # it dominates where the box is packed, and is absent where it is not
    assert np.max(C_HIND * pf_mixture[packed] / base[packed]) > 10
    _close(field_hind("Kd.smallAndLarge")[~packed], field("Kd.smallAndLarge")[~packed],
           "K_ls below alphaMinFriction")


# ------------------------------------------------------------------- packing
TOL_PACKING = 0.01
TOL_MASS = 1e-6


def _times(case: Path) -> list[Path]:
    dirs = [d for d in case.iterdir() if d.is_dir() and d.name[0].isdigit() and d.name != "0.orig"]
    return sorted(dirs, key=lambda d: float(d.name))


def _solids(time: Path, names=("small", "large")) -> dict[str, np.ndarray]:
    return {n: np.asarray(FoamFieldFile(time / f"alpha.{n}").internal_field, dtype=float)
            for n in names}


@pytest.mark.slow
def test_three_phase_bed_settles_without_overpacking(tmp_path):
    """A well-mixed bed of 175 and 1000 um settling in a closed box for 1 s."""
    nx, ny, w, h = 8, 16, 0.04, 0.08
    # friction from 0.35 (the table's value when this test was written): each
    # phase alone (0.25-0.27) stays below it, the total (0.5) above. The
    # Schaeffer viscosity on pf alone, as then: on the total pressure the
    # viscosity is larger and the bed compacts more slowly (0.5200 in 1 s);
    # and the pair's closures of then (the dense-regime drag, large where the
    # bed does not shear, slows the compaction too: 0.509 in 1 s)
    case = box_case(tmp_path, "settle", nx=nx, ny=ny, length=w, height=h,
                    end_time=1.0, write_interval=0.1, max_delta_t=2e-3,
                    alpha_min_friction=ALPHA_MIN_FRICTION, **SCHAEFFER_ON_PF, **FORMER_PAIR)
    y = (np.arange(nx * ny) // nx + 0.5) * h / ny
    total = np.where(y < 0.5 * h, 0.5, 0.0)
    _write(case, "alpha.small", 0.5 * total)
    _write(case, "alpha.large", 0.5 * total)
    _write(case, "alpha.air", 1 - total)
    for phase in ("air", "small", "large"):  # a still box, not a drum wall
        with FoamFieldFile(case / "0" / f"U.{phase}") as f:
            f.boundary_field["wall"] = {"type": "noSlip"}
    run(["reactingMultiphaseEulerFoam"], case, "reactingMultiphaseEulerFoam")

    times = _times(case)
    assert float(times[-1].name) == pytest.approx(1.0)
    initial = _solids(times[0])
    for t in times:
        a = _solids(t)
        total_t = a["small"] + a["large"]
        assert np.all(np.isfinite(total_t)), f"NaN at t = {t.name}"
        assert total_t.max() <= ALPHA_MAX + TOL_PACKING, (
            f"over-packed at t = {t.name}: max sum alpha_s = {total_t.max():.4f}")
        for n in a:  # uniform cells: the mass is proportional to the sum
            drift = abs(a[n].sum() / initial[n].sum() - 1)
            assert drift < TOL_MASS, f"mass of {n} drifted by {drift:.1e} at t = {t.name}"
    # The bed did compact under its weight (from 0.5): each phase alone stays
    # at about 0.27, below alphaMinFriction, so only friction on the total
    # solids fraction holds it (per-phase friction let a bed reach 0.68).
    assert total_t.max() > 0.52


def test_outer_residual_control_ends_the_outer_loop_once_p_rgh_has_converged(tmp_path):
    """outer_residual_tolerance: a step whose p_rgh starts converged runs 2 outer correctors, not 3."""
    import re

    from postprocess.logscan import case_residuals

    counts = {}
    cases = {}
    # v1912's pimpleControl checks before each outer corrector but the last:
    # the previous corrector's p_rgh initial residual below the tolerance makes
    # this one the last. 10: every residual is below it; 1: the first
    # corrector's reaches 1 in this box on some steps
    for tol in (0.0, 1.0, 10.0):
        case = box_case(tmp_path, f"tol{tol:g}", nx=4, ny=8, length=0.02, height=0.04,
                        end_time=2e-3, delta_t=1e-4, adjust_time_step=False,
                        write_interval=2e-3, outer_residual_tolerance=tol)
        run(["reactingMultiphaseEulerFoam"], case, "reactingMultiphaseEulerFoam")
        cases[tol] = case
        log = (case / "log.reactingMultiphaseEulerFoam").read_text()
        steps = len(re.findall(r"^Time = ", log, re.M))
        counts[tol] = (steps, len(re.findall(r"^PIMPLE: iteration \d+", log, re.M)),
                       len(re.findall(r"^PIMPLE: converged in 2 iterations", log, re.M)))
    assert counts[0.0][0] == counts[10.0][0] == 20
    assert counts[0.0][1:] == (60, 0)          # 3 outer correctors every step
    assert counts[10.0][1:] == (40, 20)        # 2, and the loop says why
    # the rule scripts/outer_residuals.py counts by: a step runs 2 correctors
    # exactly when its first corrector's p_rgh solve started below the tolerance
    steps = case_residuals(cases[1.0])
    assert len(steps) == 20
    # (a residual printed within round-off of the tolerance could go either way)
    assert all(len(s.initial) == (2 if s.initial[0] < 1.0 else 3) for s in steps
               if abs(s.initial[0] - 1.0) > 1e-5)
    assert 0 < counts[1.0][2] < 20


def _coarse_drum(tmp: Path, name: str, coarse_case: Path, scene_name: str, **overrides) -> Path:
    """A scene on the coarse drum, reusing the test run's coarse mesh."""
    import shutil

    from cases.generate import generate
    from cases.scene import load_scene

    case = generate(load_scene(scene_name, cells=1400, **overrides), tmp / name)
    shutil.copytree(coarse_case / "constant" / "polyMesh", case / "constant" / "polyMesh")
    return case


@pytest.mark.slow
def test_three_phase_drum_half_revolution(tmp_path, coarse_case):
    """The size scene on the coarse drum for half a revolution (15 s)."""
    case = _coarse_drum(tmp_path, "size", coarse_case, "size", end_time=15.0,
                        write_interval=1.0, stop_when_steady=False)
    run(["./Allrun"], case, "Allrun")
    import csv

    rows = list(csv.DictReader(open(case / "postProcessing" / "bed.csv")))
    assert float(rows[-1]["time"]) == pytest.approx(15.0)
    for row in rows:
        assert float(row["max_solids"]) <= ALPHA_MAX + TOL_PACKING, row
        for n in ("small", "large"):
            assert abs(float(row[f"mass_drift_{n}"])) < TOL_MASS, row
    # Theta bounded and finite at the end
    for n in ("small", "large"):
        theta = np.asarray(FoamFieldFile(case / "15" / f"Theta.{n}").internal_field, dtype=float)
        assert np.all(np.isfinite(theta)) and theta.max() < 1.0
    # Inside every step, every outer corrector included, no fraction leaves
    # [0, 1] before the solver's clip (the clip to 0 would add mass), and the
    # monitored solids volume holds to the acceptance's 1e-8: with 3 outer
    # correctors both failed until every corrector restarted the fractions
    # from the old time (scripts/patches/*alphaOuterCorrectorRestart.patch).
    from postprocess.logscan import case_bounds
    from postprocess.monitors import solids_volume_drift

    summaries, out = case_bounds(case, tol=1e-12)
    assert summaries["alpha.small"].steps > 100
    assert not out, f"fractions out of [0, 1] inside steps: {out[:3]}"
    for field, drift in solids_volume_drift(case).items():
        assert drift < 1e-8, f"{field} drifted by {drift:.1e}"


# --------------------------------------------------------------- consistency
def _bed(case: Path, t0: float) -> dict[str, float]:
    import csv

    rows = [r for r in csv.DictReader(open(case / "postProcessing" / "bed.csv"))
            if float(r["time"]) >= t0]
    return {k: float(np.mean([float(r[k]) for r in rows]))
            for k in ("angle_deg", "max_solids", "solids_bed_mean")}


@pytest.mark.slow
def test_one_solid_reproduces_the_two_phase_solver(tmp_path, coarse_case):
    """Monodisperse drum, coarse mesh, 6 s: the library in the N-phase solver
    against v1912's kinetic theory in twoPhaseEulerFoam.

    The closures are the same (SinclairJackson g0, Lun pressure, Gidaspow
    viscosity and conductivity, JohnsonJacksonSchaeffer friction, the
    dilatation term of the dissipation off as in v1912), the algorithms are
    not: twoPhaseEulerFoam solves the solids fraction with an implicit
    particle pressure and partial elimination of the drag, the N-phase
    solver transports every phase with MULES and applies the particle
    pressure explicitly. Both beds avalanche intermittently, the dynamic
    angle moving by 2-3 degrees between written times (docs/results: std 1.8
    deg over a revolution). Tolerances, on means over 3-6 s: angle within
    5 deg (about twice the avalanche amplitude), largest packed fraction
    within 0.01, mean solids speed in the bed within 25 %.
    """
    results = {}
    for solver, extra in (("twoPhaseEulerFoam", {}),
                          ("reactingMultiphaseEulerFoam", {"dilatation_dissipation": False})):
        case = _coarse_drum(tmp_path, solver, coarse_case, "monodisperse", end_time=6.0,
                            write_interval=1.0, solver=solver, **extra)
        run(["./Allrun"], case, "Allrun")
        results[solver] = _bed(case, 3.0)
    two, multi = results["twoPhaseEulerFoam"], results["reactingMultiphaseEulerFoam"]
    assert abs(multi["angle_deg"] - two["angle_deg"]) < 5.0, results
    assert abs(multi["max_solids"] - two["max_solids"]) < 0.01, results
    assert abs(multi["solids_bed_mean"] / two["solids_bed_mean"] - 1) < 0.25, results


def test_fluctuation_strain_rate_in_schaeffer_viscosity(closure_case, closure_case_fluctuation):
    """nu = pf/rho sin(phi)/sqrt(gammaDot^2 + 2 Theta/d^2) with the option on.

    gammaDot = 2 sqrt(II_D) is recovered from the plain Schaeffer run, which
    starts from the same fields and takes the same 1e-10 s step.
    """
    solids, field = closure_case
    _, field_fsr = closure_case_fluctuation
    sin_phi = np.sin(np.radians(PHI))
    for s, name in enumerate(("small", "large")):
        solid = solids[s]
        nu_s, nu_f = field(f"nuFric.{name}"), field_fsr(f"nuFric.{name}")
        pf_by_rho = field(f"pf.{name}") / solid.density
        cells = (nu_s > 0) & (field(f"nut.{name}") < 999.0)
        assert cells.sum() >= 3, f"{name}: too few frictional cells below the cap"
        gamma_dot = pf_by_rho[cells] * sin_phi / nu_s[cells]
        theta = field_fsr(f"Theta.{name}")[cells]
        expected = pf_by_rho[cells] * sin_phi / np.sqrt(
            gamma_dot**2 + 2 * theta / solid.diameter**2)
        assert np.min(nu_s[cells] / expected) > 1.5, "the fluctuations must matter here"
        worst = np.max(np.abs(nu_f[cells] / expected - 1))
        assert worst < 1e-4, f"{name}: viscosity off by {worst:.2e} relative"


def test_friction_on_the_total_pressure(closure_case, closure_case_total_pressure):
    """nu = (pf_k + P_s,k)/rho sin(phi)/gammaDot with frictionPressure total.

    The phase pressure itself stays pf_k: only the viscosity changes.
    """
    solids, field = closure_case
    _, field_total = closure_case_total_pressure
    sin_phi = np.sin(np.radians(PHI))
    for s, name in enumerate(("small", "large")):
        rho = solids[s].density
        nu_s, nu_t = field(f"nuFric.{name}"), field_total(f"nuFric.{name}")
        cells = (nu_s > 0) & (field(f"nut.{name}") < 999.0) & (field_total(f"nut.{name}") < 999.0)
        assert cells.sum() >= 3, f"{name}: too few frictional cells below the cap"
        gamma_dot = field(f"pf.{name}")[cells] / rho * sin_phi / nu_s[cells]
        p_total = field_total(f"pf.{name}")[cells] + field_total(f"Ps.{name}")[cells]
        expected = p_total / rho * sin_phi / gamma_dot
        assert np.max(expected / nu_s[cells]) > 1.1, "P_s must matter here"
        worst = np.max(np.abs(nu_t[cells] / expected - 1))
        assert worst < 1e-4, f"{name}: viscosity off by {worst:.2e} relative"
        _close(field_total(f"pf.{name}"), field(f"pf.{name}"), f"pf of {name}")


@pytest.mark.slow
def test_pressure_caches_change_no_bit(tmp_path, coarse_case):
    """The size scene on the coarse drum for 1 s from rest, with the pressure
    caches (pressure_caches, cachePressurePrime: the default) and without: every written field,
    pPrime and the contact pressure among them, the same to the bit."""
    ends = {}
    for cache in (True, False):
        case = _coarse_drum(tmp_path, f"cache_{cache}", coarse_case, "size", end_time=1.0,
                            write_interval=1.0, write_format="binary", closure_diagnostics=True,
                            stop_when_steady=False, pressure_caches=cache)
        run(["./Allrun"], case, "Allrun")
        ends[cache] = case / "1"
    names = sorted(p.name for p in ends[True].iterdir() if p.is_file())
    assert {"pPrime.small", "pContact.smallAndLarge", "alpha.small", "Theta.large"} <= set(names)
    differ = [n for n in names if (ends[True] / n).read_bytes() != (ends[False] / n).read_bytes()]
    assert not differ, f"the caches changed {differ}"


@pytest.mark.parametrize("keyword", ["frictionPressure", "frictionStress", "collisionalPressure"])
def test_a_bad_choice_keyword_stops_the_solver_naming_it(tmp_path, coarse_case, keyword):
    """A hand-edited turbulenceProperties with a word that is neither choice:
    the solver stops at start-up with the keyword, the word and the choices."""
    import subprocess

    from foamlib import FoamFile

    case = _coarse_drum(tmp_path, keyword, coarse_case, "size", end_time=1e-3)
    run(["cp", "-r", "0.orig", "0"], case, "cp")
    with FoamFile(case / "constant" / "turbulenceProperties.small") as f:
        f["RAS"]["multiSolidKineticTheoryCoeffs"][keyword] = "sideways"
    proc = subprocess.run(["reactingMultiphaseEulerFoam"], cwd=case, capture_output=True,
                          text=True)
    assert proc.returncode != 0
    assert f"{keyword} sideways is not one of (" in proc.stdout + proc.stderr
