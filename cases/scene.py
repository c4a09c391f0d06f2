"""Scene parameters: the one description of a drum case, and their checks.

A scene is read from ``cases/scenes.toml`` (a ``[defaults]`` table and one
``[scenes.NAME]`` table per scene, overriding the defaults) and validated
before anything is written, so that a bad value stops with a message that
names the parameter.

Units are SI throughout: metres, kg/m3, seconds; ``rpm`` in revolutions per
minute, ``friction_angle`` in degrees.
"""

from __future__ import annotations

import dataclasses
import json
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

SCENES_FILE = Path(__file__).with_name("scenes.toml")
#: the root that paths in the scene table start from
ROOT = Path(__file__).resolve().parent.parent
#: parameters that bound a solver's work, not the model: p_rgh's iteration
#: cap, and whether the outer correctors before the last stop at p_rgh's
#: relative tolerance (the fields change, within the speed study's
#: tolerances: a kept run resumes with its own, so a study's table may hold
#: runs of both; docs/speed_error.md)
SOLVER_CONTROLS = ("pressure_max_iterations", "relaxed_outer_pressure")
#: what a kept or restored case may differ in from its scene and still be
#: resumed for a result (a study's, a sweep's): the end (it runs further)
#: and the solver controls (it runs with its own, so a run resumes when
#: their default changes). A benchmark, which measures cost, resumes none
#: that differ (cases.variants.prepare_case's default).
RESUMABLE = ("end_time", *SOLVER_CONTROLS)

#: "lammps": a DEM reference run of the scene's grains (cases/dem.py)
SOLVERS = ("twoPhaseEulerFoam", "reactingMultiphaseEulerFoam", "lammps")
#: model levels: the solver's full run, or the reduced transport model (reduced/)
MODELS = ("multifluid", "reduced")
REDUCED_KINEMATICS = ("analytic", "case")
#: Grain diameters a DEM scene takes [m]: scaled drums of millimetre grains.
DEM_DIAMETER_RANGE = (0.5e-3, 20e-3)
#: Closures each solver's kinetic theory offers (v1912's own for the
#: two-phase solver; src/multiSolidKineticTheory for the N-phase one).
SOLVER_MODELS = {
    "twoPhaseEulerFoam": {
        "radial_model": ("SinclairJackson", "CarnahanStarling", "LunSavage"),
        "viscosity_model": ("Gidaspow", "Syamlal", "HrenyaSinclair", "none"),
        "conductivity_model": ("Gidaspow", "Syamlal", "HrenyaSinclair"),
        "granular_pressure_model": ("Lun", "SyamlalRogersOBrien"),
        # muI: src/twoPhaseKineticTheory
        "frictional_stress_model": ("JohnsonJacksonSchaeffer", "JohnsonJackson", "Schaeffer",
                                    "muI"),
    },
    "reactingMultiphaseEulerFoam": {
        "radial_model": ("SinclairJackson", "CarnahanStarling", "MaAhmadi"),
        "viscosity_model": ("Gidaspow",),
        "conductivity_model": ("Gidaspow",),
        "granular_pressure_model": ("Lun",),
        "frictional_stress_model": ("JohnsonJacksonSchaeffer", "muI"),
    },
}
FILL_DEFINITIONS = ("height", "volume")
#: what the mu(I) friction acts on (src/twoPhaseKineticTheory: muI)
FRICTION_PRESSURES = ("frictional", "total")
#: GAMG smoothers of v1912 for the symmetric p_rgh matrix
PRESSURE_SMOOTHERS = ("DIC", "DICGaussSeidel", "GaussSeidel", "symGaussSeidel")
#: each solid's own closure, or the mixture's: friction_stress, collisional_pressure
CLOSURE_SHARES = ("phase", "mixture")
#: "mixed": every phase at its share of alpha_initial everywhere in the bed;
#: "layered": the phases stacked from the bottom in table order, each at
#: alpha_initial over its share of the bed's area.
INITIAL_STATES = ("mixed", "layered")
AIR_EQUATIONS_OF_STATE = ("adiabaticPerfectFluid", "perfectGas")
#: the density p_rgh is taken with: the mixture's, or the air phase's
BUOYANCY_REFERENCES = ("mixture", "air")
#: Cells across the bed depth below which the bed is not resolved.
MIN_CELLS_ACROSS_BED = 4


class SceneError(ValueError):
    """A scene parameter is missing, unknown or out of range."""


@dataclass(frozen=True)
class SolidPhase:
    """One granular phase.

    Attributes
    ----------
    name : str
        OpenFOAM phase name (``alpha.<name>``, ``U.<name>``, ...).
    diameter : float
        Particle diameter [m].
    density : float
        Material density [kg/m3].
    fraction : float
        Share of the total solids volume in the initial bed [-].
    """

    name: str
    diameter: float
    density: float
    fraction: float = 1.0


@dataclass(frozen=True)
class Scene:
    """All parameters of one generated case, with their defaults.

    These defaults are the only ones: the ``[defaults]`` table of
    ``cases/scenes.toml`` restates some of them beside the physics that
    chose them, and must equal them (:func:`table_default_drift`, checked
    by tests/test_scene_defaults.py). A scene of the table overrides them.
    """

    name: str
    phases: tuple[SolidPhase, ...]
    #: the multi-solid library conserves each solid's mass to round-off
    solver: str = "reactingMultiphaseEulerFoam"
    # geometry and mesh
    drum_diameter: float = 0.4
    cells: int = 5500
    mesh_ring_progression: float = 1.0
    # operation
    rpm: float = 2.0
    fill: float = 0.15
    fill_definition: str = "height"
    gravity: float = 9.81
    # initial state
    alpha_initial: float = 0.55
    initial_state: str = "mixed"
    theta_initial: float = 1e-6
    # granular model
    alpha_max: float = 0.62
    alpha_min_friction: float = 0.25
    restitution: float = 0.9
    equilibrium: bool = False
    viscosity_model: str = "Gidaspow"
    conductivity_model: str = "Gidaspow"
    granular_pressure_model: str = "Lun"
    radial_model: str = "SinclairJackson"
    frictional_stress_model: str = "muI"
    friction_fr: float = 0.05
    friction_eta: float = 2.0
    friction_p: float = 5.0
    #: deg; with muI the angle at rest, mu(0) = sin(friction_angle)
    friction_angle: float = 36.0
    friction_alpha_delta_min: float = 0.05
    #: muI only: friction angle of fast flow (mu2 = sin), and the inertial
    #: number half-way between sin(friction_angle) and mu2
    friction_angle_fast: float = 60.0
    friction_i0: float = 0.1
    #: "these grains": a DEM fit of the scene's grains' mu(I), the JSON that
    #: scripts/dem_rheology.py writes (a path from the repository root). The
    #: table reader sets friction_angle, friction_angle_fast and friction_i0
    #: from it, so the fit is written in one place.
    grains_rheology: str = ""
    #: the pressure the friction acts on, "frictional" (pf) or "total" (pf +
    #: the kinetic-collisional pressure; in twoPhaseEulerFoam muI only)
    friction_pressure: str = "total"
    #: multi-solid library only: each solid's frictional shear stress from
    #: its share of the pressure and its own diameter in mu(I) ("phase"), or
    #: from the mixture's pressure and volume-mean diameter ("mixture": every
    #: solid resists shear alike per unit volume; src/ multiSolidKineticTheory)
    friction_stress: str = "phase"
    #: multi-solid library only: the collisional part of each solid's phase
    #: pressure derivative pPrime, its own (eq 7 of the reference study,
    #: "phase") or the mixture's ("mixture": eq 7's cross term, which
    #: weights the smaller solid by (d_ns/d_s)^3, then drives no
    #: segregation; src/ multiSolidKineticTheory)
    collisional_pressure: str = "phase"
    #: multi-solid library, collisional_pressure "mixture" only: the total
    #: solids fractions where the mixture's collisional part of pPrime starts
    #: (weight 0) and takes over (weight 1), linear between; the phase's own
    #: in the dilute spray below
    #: multi-solid library only: the granular temperature's pressure work
    #: from each solid's own collisional pressure (eq 14, "phase") or from
    #: its share of the mixture's where collisional_pressure's mixture part
    #: applies ("mixture": the work agrees with the force; under
    #: collisional_pressure "phase" the same as "phase"; src/
    #: multiSolidKineticTheory)
    pressure_work: str = "phase"
    mixture_pressure_alpha0: float = 0.05
    mixture_pressure_alpha1: float = 0.1
    max_nut: float = 1000.0
    #: multi-solid JohnsonJacksonSchaeffer only: the velocity fluctuations'
    #: strain rate Theta/d^2 in the frictional viscosity (Srivastava and
    #: Sundaresan 2003), which keeps it finite where the mean flow stops
    friction_fluctuation_strain_rate: bool = False
    # multi-solid library only (reactingMultiphaseEulerFoam)
    dilatation_dissipation: bool = True
    solid_solid_drag: bool = True
    solid_friction_coefficient: float = 0.0
    #: C_hind [s/m2] of the solid-solid exchange's hindrance term C_hind p_f
    #: (Gera et al. 2004): locks the solids together where the bed is packed
    solid_hindrance_coefficient: float = 0.0
    #: the solid-solid exchange: "solidSolidSyamlal" (collisional, Syamlal
    #: 1987) or "solidSolidEffectiveViscosity" (the same plus a Stokes-like
    #: drag c_d pi eta d u in the mixture's effective viscosity eta = mu(I)
    #: p/gammaDot; Tripathi and Khakhar 2013; src/: the dense-regime drag)
    solid_drag_model: str = "solidSolidSyamlal"
    #: c_d of the effective-viscosity drag [-] (3: Stokes)
    solid_drag_cd: float = 3.0
    #: shear-rate floor gammaDot0 of its viscosity eta = mu p/sqrt(gammaDot^2
    #: + gammaDot0^2) [1/s]: bounds the exchange where the bed barely shears
    solid_drag_shear_rate_floor: float = 0.1
    #: size-segregation force between two solids by stress partition (Gray
    #: and Thornton 2005), src/ liftModels/solidSolidSegregation: "none" (no
    #: force), "volumeFraction" (f = phi: no segregation, remixing only),
    #: "GrayThornton" (coefficient segregation_b) or "sizeRatioPower"
    #: (f ~ phi d^kappa, coefficient segregation_kappa); needs
    #: solid_drag_model = "solidSolidEffectiveViscosity"
    segregation_stress_fraction: str = "none"
    segregation_b: float = 1.0
    segregation_kappa: float = 1.0
    #: A of the shear-induced remixing D = A gammaDot dbar^2 (Utter and
    #: Behringer 2004), with the segregation force
    remixing_coefficient: float = 0.04
    #: with the segregation force: apply the frictional pressure to phase k
    #: as phi_k grad(pf) (mixture theory) instead of the solver's pf'
    #: grad(alpha_k), whose composition part diffuses the mixture far faster
    #: than the grains do (src/ solidSolidSegregation, term 3)
    segregation_mixture_pressure: bool = True
    #: gammaDot_c [1/s]: the stress-partition force times gammaDot^2 /
    #: (gammaDot^2 + gammaDot_c^2), so that kinetic sieving, which needs
    #: shear, spares a passive bed that barely shears; 0: everywhere
    segregation_shear_rate: float = 0.0
    #: what the stress partition acts on: "contact", the contact pressure's
    #: gradient, or "weight", the pair's weight alpha rho_b g (the
    #: lithostatic pressure of shallow-flow theory; src/ solidSolidSegregation)
    segregation_pressure_gradient: str = "contact"
    #: where the stress partition acts: "none", everywhere; "frictional", in
    #: proportion to the frictional share pf/p of the contact pressure; or
    #: "packing", by the solids fraction: 1 from alpha_min_friction up, 0
    #: below half of it; either way grains in flight are not sieved
    segregation_gate: str = "none"
    #: write the solid pair's closure fields (gammaDot, pContact, Kvisc,
    #: stressFraction, segregationForce) at the write times
    closure_diagnostics: bool = False
    #: keep the solids' pressure derivatives and contact pressure between the
    #: calls of a corrector (src/ cachePressurePrime): the same bits, fewer
    #: evaluations; false recomputes them at every call (for benchmarks)
    pressure_caches: bool = True
    #: C_vm of each solid in the air (reactingMultiphaseEulerFoam); 0: no
    #: virtual mass (the default: the air is 1/1500 of the grains' density)
    virtual_mass_coefficient: float = 0.0
    air_viscosity: float = 1.84e-5
    air_equation_of_state: str = "adiabaticPerfectFluid"
    # numerics
    end_time: float = 90.0
    # two solids: stop once the Lacey index is steady (end_time is the cap)
    stop_when_steady: bool = False
    #: ... but not before this many revolutions: a well-mixed start keeps
    #: Lacey near 1 until segregation sets in, which is "steady" too early
    min_revolutions: float = 5.0
    #: the fixed step, or with adjust_time_step the first one: the solvers
    #: grow the step by at most 20 % a step, so 1e-4 s lets the start of a
    #: packed bed be resolved (from 1e-3 s, a bed packed at alphaMax threw
    #: its first steps to Courant 6.7 and gained 0.14 % mass; stability table)
    delta_t: float = 1e-4
    adjust_time_step: bool = True
    max_co: float = 1.0
    max_delta_t: float = 5e-3
    write_interval: float = 1.0
    write_format: str = "binary"
    n_outer_correctors: int = 3
    #: PIMPLE residualControl on p_rgh (v1912's pimpleControl): above 0, an
    #: outer corrector whose p_rgh solve starts below this initial residual
    #: makes the next one the step's last; the last is never checked, so with
    #: 3 correctors a step runs 2 or 3. 0: every step runs all
    outer_residual_tolerance: float = 0.0
    n_correctors: int = 1
    n_alpha_subcycles: int = 2
    #: MULES extremaCoeff of the alpha equations: 0 keeps each cell's phase
    #: fraction within its neighbours' old range, which also holds back a
    #: segregation flux where the mixture's own flux is small (a sheared
    #: cell's fines sink less far than their fluxes carry them;
    #: docs/segregation.md); 1 lets the global bounds alone limit it
    mules_extrema_coeff: float = 0.0
    #: absolute tolerance of the final p_rgh solve: GAMG stalls at a round-off
    #: floor that grows with the cell count (pressure_max_iterations a solve
    #: below it)
    pressure_tolerance: float = 1e-7
    #: p_rgh's GAMG iterations at most (v1912's: 1000). A converging solve
    #: takes 15-60; one that stalls at the round-off floor above
    #: pressure_tolerance (1.3e-7 in a scaled drum, 2.2e-7 on 21824 cells)
    #: gains nothing after it: with 200 the solids fractions after 10-20
    #: steps are those of 1000 to 1e-10, at a quarter of the cost
    #: (docs/benchmarks.md)
    pressure_max_iterations: int = 200
    #: p_rgh's GAMG: the relative tolerance of the solves that are not a
    #: final one (with one pressure corrector v1912 makes every outer
    #: corrector's solve final, unless relaxed_outer_pressure), the smoother
    #: and the coarsest level's cells (v1912's default 10)
    pressure_rel_tol: float = 0.01
    #: reactingMultiphaseEulerFoam: p_rgh's final solver (relTol 0) on the
    #: last outer corrector only, so that the earlier ones stop at
    #: pressure_rel_tol (scripts/patches, finalPressureOnFinalIter). v1912
    #: takes the final solver at every outer corrector's last pressure
    #: corrector: with n_correctors 1, pressure_rel_tol then never acts
    relaxed_outer_pressure: bool = False
    pressure_smoother: str = "DIC"
    pressure_coarsest_cells: int = 10
    #: written to PIMPLE, but neither v1912 multiphase Euler solver reads it
    #: (the speed study measured bit-identical fields): no effect
    momentum_predictor: bool = False
    #: PIMPLE faceMomentum: momentum on the cell faces (with the cell-centred
    #: form the bed slumps; cases/scenes.toml)
    face_momentum: bool = True
    partial_elimination: bool = False
    #: reactingMultiphaseEulerFoam: every phase (air and solids) a
    #: pureIsothermalPhaseModel, whose temperature stays at its initial field,
    #: instead of a purePhaseModel with an energy equation; no heat-transfer
    #: models then (nothing solves the heat they exchange). The drum has no
    #: heat source, so the energy equations only cost (docs/benchmarks.md)
    isothermal: bool = False
    #: density of p_rgh = p - rho g h: "air" (the solvers' buoyancyReference
    #: patch, scripts/patches: no spurious air current over the bed) or
    #: "mixture" (OpenFOAM's own choice); README, "Spurious air velocity"
    buoyancy_reference: str = "air"
    implicit_phase_pressure: bool = True
    alpha_scheme: str = "vanLeer"
    u_scheme: str = "limitedLinearV 1"
    theta_scheme: str = "limitedLinear 1"
    n_procs: int = 1
    monitor_interval: int = 20
    # DEM only (solver = "lammps"; cases/dem.py). The grains' restitution is
    # ``restitution``, the run's end ``end_time`` (after the settling), the
    # restart files and coarse-grained times every ``write_interval``.
    #: thickness of the periodic slab along the drum axis, in large diameters
    dem_slab_thickness: float = 3.0
    #: Young's modulus of the grains and wall grains [Pa] (softened: the
    #: contact time, hence the step, grows as E^-2/5; the overlap under a
    #: bed's weight as E^-2/3)
    dem_youngs_modulus: float = 2e6
    dem_poisson: float = 0.3
    #: Coulomb sliding friction, grain-grain and grain-wall grain
    dem_friction: float = 0.5
    dem_wall_friction: float = 0.8
    #: time step as a fraction of the shortest Hertz contact time
    dem_time_step_fraction: float = 0.05
    #: settling time under gravity before the drum turns [s]
    dem_settle_time: float = 0.5
    #: interval of the particle dumps [s]
    dem_dump_interval: float = 0.1
    #: the generator refuses a DEM scene with more grains than this
    dem_max_grains: int = 20000
    dem_seed: int = 12345
    # Model level (reduced/, docs/reduced.md): "multifluid", the OpenFOAM
    # KTGF run of ``solver``; "reduced", the advection-segregation-diffusion
    # of the fines' share on given kinematics, two solids, seconds a scene.
    model: str = "multifluid"
    #: reduced: the bed's flow, "analytic" (flowing layer over a rigidly
    #: turning bed) or "case" (the time mean of reduced_kinematics_case)
    reduced_kinematics: str = "analytic"
    #: reduced, "case": a full run's folder (absolute, or from the repository
    #: root), multi-fluid or DEM, averaged over its last revolutions
    reduced_kinematics_case: str = ""
    reduced_kinematics_revolutions: float = 1.0
    #: reduced, analytic: free-surface angle [deg]; 0: atan(sin(friction_angle))
    reduced_angle: float = 0.0
    #: reduced, analytic: layer depth at mid-chord delta0 [m]; 0: a tenth of the half chord
    reduced_layer_depth: float = 0.0
    #: reduced: S of w = S gammaDot (1 - c) [m]; 0: from the grains (reduced.closures)
    reduced_segregation_length: float = 0.0
    #: reduced: A of D = A gammaDot dbar^2 [-] (Fan et al. 2014)
    reduced_diffusion_coefficient: float = 0.042
    #: reduced: solver cells across delta0 (the output mesh has about ``cells``)
    reduced_cells_across_layer: int = 6
    #: reduced: steady once the segregation intensity and the radial index each
    #: stay within this over a revolution; 0: run to end_time
    reduced_steady_tol: float = 0.002
    #: reduced: written times a revolution (what drum-post reads; the steady
    #: test checks 40 times a revolution whatever this is)
    reduced_writes_per_revolution: int = 2
    #: reduced: the step as a share of the bounded scheme's limit
    reduced_cfl: float = 0.9
    notes: str = ""

    # ------------------------------------------------------------ derived
    @property
    def drum_radius(self) -> float:
        """Drum radius R [m]."""
        return 0.5 * self.drum_diameter

    @property
    def omega(self) -> float:
        """Angular speed of the wall [rad/s], positive counter-clockwise."""
        return self.rpm * 2.0 * math.pi / 60.0

    @property
    def period(self) -> float:
        """Time of one revolution [s]."""
        return 60.0 / self.rpm

    @property
    def froude(self) -> float:
        """Froude number omega^2 R / g [-]."""
        return self.omega**2 * self.drum_radius / self.gravity

    @property
    def bed_depth(self) -> float:
        """Depth h of the initial bed at its deepest point [m].

        ``fill_definition = "height"``: h = fill * D (the reference study's
        "percent of the drum height"). ``"volume"``: h is such that the
        circular segment below the chord holds ``fill`` of the drum's area.
        """
        if self.fill_definition == "height":
            return self.fill * self.drum_diameter
        return self.drum_radius * (1.0 - math.cos(0.5 * _segment_angle(self.fill)))

    @property
    def fill_area_fraction(self) -> float:
        """Share of the drum's cross-section below the initial chord [-]."""
        r = self.drum_radius
        c = math.acos(1.0 - self.bed_depth / r)  # half-angle of the chord
        return (c - math.sin(c) * math.cos(c)) / math.pi

    def layer_depths(self) -> list[float]:
        """Upper depth of each phase's layer above the drum's bottom [m].

        The phases are stacked in table order; layer k holds ``fraction`` of
        the bed's segment area (``initial_state = "layered"``).
        """
        r, total = self.drum_radius, _segment_area(self.drum_radius, self.bed_depth)
        depths, cumulative = [], 0.0
        for phase in self.phases:
            cumulative += phase.fraction
            lo, hi = 0.0, self.bed_depth
            for _ in range(80):
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if _segment_area(r, mid) < cumulative * total else (lo, mid)
            depths.append(0.5 * (lo + hi))
        depths[-1] = self.bed_depth
        return depths

    @property
    def mesh_counts(self) -> tuple[int, int]:
        """O-grid counts (Nc, Nr) for the target cell count; see ``mesh.drum_mesh``."""
        from mesh.drum_mesh import grid_counts

        return grid_counts(self.cells)



def _segment_area(radius: float, depth: float) -> float:
    """Area of the circular segment of a given depth below a chord [m2]."""
    d = min(max(depth, 0.0), 2 * radius)
    return radius**2 * math.acos(1 - d / radius) - (radius - d) * math.sqrt(2 * radius * d - d * d)


def _segment_angle(area_fraction: float) -> float:
    """Central angle theta of a circular segment of the given area fraction.

    Solves (theta - sin theta) / (2 pi) = area_fraction by bisection.
    """
    lo, hi = 0.0, 2.0 * math.pi
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if (mid - math.sin(mid)) / (2.0 * math.pi) < area_fraction:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def _as_mapping(scene: Scene) -> dict[str, Any]:
    values = {f.name: getattr(scene, f.name) for f in dataclasses.fields(scene)}
    values["phases"] = [dataclasses.asdict(p) for p in scene.phases]
    values.pop("name")
    return values


_FIELDS = {f.name: f for f in dataclasses.fields(Scene)}
_PHASE_KEYS = {f.name for f in dataclasses.fields(SolidPhase)}


def _check_type(key: str, value: Any, default: Any) -> Any:
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise SceneError(f"parameter '{key}' must be true or false, got {value!r}")
        return value
    if isinstance(default, int):
        if isinstance(value, bool) or not isinstance(value, int):
            raise SceneError(f"parameter '{key}' must be a whole number, got {value!r}")
        return value
    if isinstance(default, float):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise SceneError(f"parameter '{key}' must be a number, got {value!r}")
        if not math.isfinite(value):
            raise SceneError(f"parameter '{key}' must be finite, got {value!r}")
        return float(value)
    if isinstance(default, str) and not isinstance(value, str):
        raise SceneError(f"parameter '{key}' must be a string, got {value!r}")
    return value


def _phase(index: int, raw: Any) -> SolidPhase:
    where = f"phases[{index}]"
    if not isinstance(raw, dict):
        raise SceneError(f"'{where}' must be a table with name, diameter, density")
    unknown = set(raw) - _PHASE_KEYS
    if unknown:
        raise SceneError(f"unknown parameter '{where}.{sorted(unknown)[0]}'"
                         f" (known: {', '.join(sorted(_PHASE_KEYS))})")
    for key in ("name", "diameter", "density"):
        if key not in raw:
            raise SceneError(f"missing parameter '{where}.{key}'")
    name = raw["name"]
    if not isinstance(name, str) or not name.isidentifier() or name == "air":
        raise SceneError(f"parameter '{where}.name' must be a plain word other than"
                         f" 'air', got {name!r}")
    values = {}
    for key in ("diameter", "density", "fraction"):
        if key in raw:
            v = raw[key]
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise SceneError(f"parameter '{where}.{key}' must be a number, got {v!r}")
            if v <= 0:
                raise SceneError(f"parameter '{where}.{key}' must be positive, got {v!r}")
            values[key] = float(v)
    if values["diameter"] > 0.05:
        raise SceneError(f"parameter '{where}.diameter' is in metres: {values['diameter']}"
                         " m is not a powder grain (1000 um = 1e-3)")
    return SolidPhase(name=name, **values)


def from_mapping(name: str, raw: dict[str, Any]) -> Scene:
    """Build and validate a scene from a plain mapping (a TOML table).

    Raises
    ------
    SceneError
        Naming the first parameter that is unknown, missing, of the wrong
        type or out of range.
    """
    unknown = sorted(set(raw) - set(_FIELDS) - {"name"})
    if unknown:
        raise SceneError(f"unknown parameter '{unknown[0]}' in scene '{name}'")
    if "phases" not in raw or not raw["phases"]:
        raise SceneError(f"missing parameter 'phases' in scene '{name}'")
    phases = tuple(_phase(i, p) for i, p in enumerate(raw["phases"]))
    values: dict[str, Any] = {}
    for key, value in raw.items():
        if key in ("phases", "name"):
            continue
        values[key] = _check_type(key, value, _FIELDS[key].default)
    scene = Scene(name=name, phases=phases, **values)
    validate(scene)
    return scene


def scene_differences(a: Scene, b: Scene, may_differ: tuple[str, ...] = ()) -> list[str]:
    """The parameters in which two scenes differ, those named in ``may_differ`` aside."""
    return [k for k in a.__dataclass_fields__
            if k not in may_differ and getattr(a, k) != getattr(b, k)]


def _positive(scene: Scene, *keys: str) -> None:
    for key in keys:
        if getattr(scene, key) <= 0:
            raise SceneError(f"parameter '{key}' must be positive, got {getattr(scene, key)!r}")


SOLID_DRAG_MODELS = ("solidSolidSyamlal", "solidSolidEffectiveViscosity")
STRESS_FRACTIONS = ("none", "volumeFraction", "GrayThornton", "sizeRatioPower")
#: what the stress partition acts on (segregation_pressure_gradient)
PARTITION_GRADIENTS = ("contact", "weight")
#: where the stress partition acts (segregation_gate)
PARTITION_GATES = ("none", "frictional", "packing")


def _validate_segregation(scene: Scene) -> None:
    """The solid-solid drag and segregation closures of src/ (N-phase solver)."""
    if scene.solid_drag_model not in SOLID_DRAG_MODELS:
        raise SceneError(f"parameter 'solid_drag_model' must be one of {SOLID_DRAG_MODELS},"
                         f" got {scene.solid_drag_model!r}")
    if scene.segregation_stress_fraction not in STRESS_FRACTIONS:
        raise SceneError("parameter 'segregation_stress_fraction' must be one of"
                         f" {STRESS_FRACTIONS}, got {scene.segregation_stress_fraction!r}")
    segregating = scene.segregation_stress_fraction != "none"
    if segregating and scene.solid_drag_model != "solidSolidEffectiveViscosity":
        raise SceneError(f"parameter 'segregation_stress_fraction' ="
                         f" {scene.segregation_stress_fraction!r} needs solid_drag_model ="
                         " 'solidSolidEffectiveViscosity' (its drag sets the percolation speed)")
    if segregating and len(scene.phases) != 2:
        raise SceneError("parameter 'segregation_stress_fraction' needs exactly two solid phases,"
                         f" got {len(scene.phases)}")
    if segregating and not scene.solid_solid_drag:
        raise SceneError("parameter 'segregation_stress_fraction' needs solid_solid_drag = true")
    if scene.segregation_pressure_gradient not in PARTITION_GRADIENTS:
        raise SceneError(f"parameter 'segregation_pressure_gradient' must be one of"
                         f" {PARTITION_GRADIENTS}, got {scene.segregation_pressure_gradient!r}")
    if scene.segregation_gate not in PARTITION_GATES:
        raise SceneError(f"parameter 'segregation_gate' must be one of {PARTITION_GATES},"
                         f" got {scene.segregation_gate!r}")
    if not 0.0 <= scene.segregation_b <= 1.0:
        raise SceneError(f"parameter 'segregation_b' must lie in [0, 1], got {scene.segregation_b}")
    for key in ("segregation_kappa", "remixing_coefficient", "solid_drag_cd",
                "segregation_shear_rate"):
        if getattr(scene, key) < 0:
            raise SceneError(f"parameter '{key}' must not be negative, got {getattr(scene, key)}")
    if scene.solid_drag_shear_rate_floor <= 0:
        raise SceneError("parameter 'solid_drag_shear_rate_floor' must be positive, got"
                         f" {scene.solid_drag_shear_rate_floor}")


def _validate_model(scene: Scene) -> None:
    """The model level and, for the reduced one, its parameters."""
    if scene.model not in MODELS:
        raise SceneError(f"parameter 'model' must be one of {MODELS}, got {scene.model!r}")
    if scene.reduced_kinematics not in REDUCED_KINEMATICS:
        raise SceneError(f"parameter 'reduced_kinematics' must be one of {REDUCED_KINEMATICS},"
                         f" got {scene.reduced_kinematics!r}")
    if scene.model != "reduced":
        return
    if len(scene.phases) != 2:
        raise SceneError(f"parameter 'model' = 'reduced' needs two granular phases, the scene"
                         f" has {len(scene.phases)}")
    if scene.reduced_kinematics == "case" and not scene.reduced_kinematics_case:
        raise SceneError("parameter 'reduced_kinematics_case' must name a full run's folder"
                         " when reduced_kinematics = 'case'")
    for key in ("reduced_kinematics_revolutions", "reduced_diffusion_coefficient",
                "reduced_cells_across_layer", "reduced_writes_per_revolution"):
        if not getattr(scene, key) > 0:
            raise SceneError(f"parameter '{key}' must be positive, got {getattr(scene, key)}")
    for key in ("reduced_angle", "reduced_layer_depth", "reduced_steady_tol"):
        if getattr(scene, key) < 0:
            raise SceneError(f"parameter '{key}' must not be negative, got {getattr(scene, key)}")
    if not 0 < scene.reduced_cfl <= 1:
        raise SceneError(f"parameter 'reduced_cfl' must lie in (0, 1], got {scene.reduced_cfl}")
    if not scene.reduced_angle < 60:
        raise SceneError(f"parameter 'reduced_angle' is in degrees, below 60, got"
                         f" {scene.reduced_angle}")
    if not scene.reduced_layer_depth < scene.bed_depth:
        raise SceneError(f"parameter 'reduced_layer_depth' = {scene.reduced_layer_depth} m must"
                         f" be below the bed depth {scene.bed_depth} m")


def validate(scene: Scene) -> None:
    """Check a scene's values; raise :class:`SceneError` naming the culprit."""
    if not scene.name.replace("-", "_").isidentifier():
        raise SceneError(f"scene name {scene.name!r} must be a plain word")
    if scene.solver not in SOLVERS:
        raise SceneError(f"parameter 'solver' must be one of {SOLVERS}, got {scene.solver!r}")
    _validate_model(scene)
    if scene.solver == "lammps":
        _validate_dem(scene)
    if scene.solver == "twoPhaseEulerFoam" and len(scene.phases) != 1:
        raise SceneError("parameter 'phases': twoPhaseEulerFoam takes exactly one solid"
                         f" phase, got {len(scene.phases)}")
    for key, allowed in SOLVER_MODELS.get(scene.solver, {}).items():
        if getattr(scene, key) not in allowed:
            raise SceneError(f"parameter '{key}' = {getattr(scene, key)!r} is not available"
                             f" with {scene.solver}; choose one of {allowed}")
    # (a DEM scene inherits it from its continuum scene and ignores it)
    if scene.isothermal and scene.solver == "twoPhaseEulerFoam":
        raise SceneError("parameter 'isothermal' = true is available with"
                         f" reactingMultiphaseEulerFoam only (pureIsothermalPhaseModel), not"
                         f" {scene.solver}")
    if scene.relaxed_outer_pressure and scene.solver == "twoPhaseEulerFoam":
        raise SceneError("parameter 'relaxed_outer_pressure' = true is available with"
                         " reactingMultiphaseEulerFoam only (the patched solver)")
    if scene.virtual_mass_coefficient and scene.solver != "reactingMultiphaseEulerFoam":
        raise SceneError("parameter 'virtual_mass_coefficient' is available with"
                         f" reactingMultiphaseEulerFoam only, not {scene.solver}")
    _validate_segregation(scene)
    for key in ("solid_friction_coefficient", "solid_hindrance_coefficient",
                "virtual_mass_coefficient", "mules_extrema_coeff", "outer_residual_tolerance"):
        if getattr(scene, key) < 0:
            raise SceneError(f"parameter '{key}' must not be negative, got"
                             f" {getattr(scene, key)}")
    names = [p.name for p in scene.phases]
    if len(set(names)) != len(names):
        raise SceneError(f"parameter 'phases': phase names repeat: {names}")
    total = sum(p.fraction for p in scene.phases)
    if abs(total - 1.0) > 1e-9:
        raise SceneError(f"parameter 'phases[].fraction' must add up to 1, got {total}")
    if not 0.0 < scene.fill < 1.0:
        raise SceneError(f"parameter 'fill' must lie strictly between 0 and 1, got {scene.fill!r}")
    if scene.fill_definition not in FILL_DEFINITIONS:
        raise SceneError(f"parameter 'fill_definition' must be one of {FILL_DEFINITIONS},"
                         f" got {scene.fill_definition!r}")
    if scene.fill_definition == "height" and scene.fill >= 0.5:
        raise SceneError(f"parameter 'fill' by height must be below 0.5 (the axis) for a"
                         f" segment bed, got {scene.fill!r}")
    _positive(scene, "drum_diameter", "rpm", "gravity", "alpha_max", "end_time", "delta_t",
              "max_co", "max_delta_t", "write_interval", "air_viscosity", "cells",
              "n_procs", "n_outer_correctors", "n_correctors", "n_alpha_subcycles",
              "monitor_interval", "mesh_ring_progression", "theta_initial", "max_nut",
              "pressure_tolerance", "pressure_coarsest_cells", "pressure_max_iterations")
    if not 0.0 <= scene.pressure_rel_tol < 1.0:
        raise SceneError(f"parameter 'pressure_rel_tol' must lie in [0, 1), got"
                         f" {scene.pressure_rel_tol}")
    if scene.pressure_smoother not in PRESSURE_SMOOTHERS:
        raise SceneError(f"parameter 'pressure_smoother' must be one of {PRESSURE_SMOOTHERS},"
                         f" got {scene.pressure_smoother!r}")
    if not 0.0 < scene.alpha_initial < scene.alpha_max < 1.0:
        raise SceneError("parameters 'alpha_initial' < 'alpha_max' < 1 are required, got"
                         f" {scene.alpha_initial} and {scene.alpha_max}")
    if not 0.0 <= scene.alpha_min_friction < scene.alpha_max:
        raise SceneError(f"parameter 'alpha_min_friction' must lie in [0, alpha_max), got"
                         f" {scene.alpha_min_friction}")
    if not 0.0 < scene.restitution <= 1.0:
        raise SceneError(f"parameter 'restitution' must lie in (0, 1], got {scene.restitution}")
    if not 0.0 < scene.friction_angle < 90.0:
        raise SceneError(f"parameter 'friction_angle' is in degrees, in (0, 90), got"
                         f" {scene.friction_angle}")
    if not scene.friction_angle <= scene.friction_angle_fast < 90.0:
        raise SceneError(f"parameter 'friction_angle_fast' is in degrees, in [friction_angle,"
                         f" 90), got {scene.friction_angle_fast}")
    if scene.friction_pressure not in FRICTION_PRESSURES:
        raise SceneError(f"parameter 'friction_pressure' must be one of {FRICTION_PRESSURES},"
                         f" got {scene.friction_pressure!r}")
    if not 0.0 <= scene.mixture_pressure_alpha0 < scene.mixture_pressure_alpha1 <= scene.alpha_max:
        raise SceneError("parameters 'mixture_pressure_alpha0' and 'mixture_pressure_alpha1' must"
                         " satisfy 0 <= mixture_pressure_alpha0 < mixture_pressure_alpha1 <="
                         f" alpha_max ({scene.alpha_max}), got {scene.mixture_pressure_alpha0}"
                         f" and {scene.mixture_pressure_alpha1}")
    for key in ("friction_stress", "collisional_pressure", "pressure_work"):
        if getattr(scene, key) not in CLOSURE_SHARES:
            raise SceneError(f"parameter '{key}' must be one of {CLOSURE_SHARES},"
                             f" got {getattr(scene, key)!r}")
        # (a DEM scene inherits it from its continuum scene and ignores it)
        if getattr(scene, key) != "phase" and scene.solver == "twoPhaseEulerFoam":
            raise SceneError(f"parameter '{key}' = 'mixture' needs solver"
                             " 'reactingMultiphaseEulerFoam' (the multi-solid library)")
    if scene.friction_pressure == "total" and scene.solver == "twoPhaseEulerFoam" and (
            scene.frictional_stress_model != "muI" or scene.granular_pressure_model != "Lun"):
        raise SceneError("parameter 'friction_pressure' = 'total' needs, in twoPhaseEulerFoam,"
                         " frictional_stress_model 'muI' and granular_pressure_model 'Lun'")
    if scene.friction_fluctuation_strain_rate and (
            scene.solver != "reactingMultiphaseEulerFoam"
            or scene.frictional_stress_model != "JohnsonJacksonSchaeffer"):
        raise SceneError("parameter 'friction_fluctuation_strain_rate' needs solver"
                         " 'reactingMultiphaseEulerFoam' and frictional_stress_model"
                         " 'JohnsonJacksonSchaeffer'")
    if not scene.friction_i0 > 0.0:
        raise SceneError(f"parameter 'friction_i0' must be positive, got {scene.friction_i0}")
    if scene.min_revolutions < 0:
        raise SceneError(f"parameter 'min_revolutions' must not be negative, got"
                         f" {scene.min_revolutions}")
    if scene.stop_when_steady and len(scene.phases) != 2:
        raise SceneError("parameter 'stop_when_steady' needs two granular phases (the Lacey"
                         f" index), the scene has {len(scene.phases)}")
    if scene.initial_state not in INITIAL_STATES:
        raise SceneError(f"parameter 'initial_state' must be one of {INITIAL_STATES}, got"
                         f" {scene.initial_state!r}")
    if scene.air_equation_of_state not in AIR_EQUATIONS_OF_STATE:
        raise SceneError(f"parameter 'air_equation_of_state' must be one of"
                         f" {AIR_EQUATIONS_OF_STATE}, got {scene.air_equation_of_state!r}")
    if scene.buoyancy_reference not in BUOYANCY_REFERENCES:
        raise SceneError(f"parameter 'buoyancy_reference' must be one of {BUOYANCY_REFERENCES},"
                         f" got {scene.buoyancy_reference!r}")
    if scene.write_format not in ("ascii", "binary"):
        raise SceneError(f"parameter 'write_format' must be ascii or binary, got"
                         f" {scene.write_format!r}")
    if scene.cells < 200:
        raise SceneError(f"parameter 'cells' = {scene.cells} is too few for a drum (200 at least)")
    from mesh.drum_mesh import CORE_RATIO

    nc, nr = scene.mesh_counts
    # Radial cell size in the ring (core corner to wall); the bed must span several.
    dr = scene.drum_radius * (1.0 - CORE_RATIO) / nr
    if scene.bed_depth / dr < MIN_CELLS_ACROSS_BED:
        raise SceneError(
            f"parameter 'cells' = {scene.cells} cannot resolve the bed: its depth"
            f" {scene.bed_depth * 1e3:.1f} mm spans {scene.bed_depth / dr:.1f} cells,"
            f" fewer than {MIN_CELLS_ACROSS_BED}")


def _validate_dem(scene: Scene) -> None:
    """The checks of a DEM scene (``solver = "lammps"``), grain count included."""
    if len(scene.phases) not in (1, 2):
        raise SceneError("parameter 'phases': a DEM scene (solver 'lammps') takes one or two"
                         f" solid phases, got {len(scene.phases)}")
    lo, hi = DEM_DIAMETER_RANGE
    for i, p in enumerate(scene.phases):
        if not lo <= p.diameter <= hi:
            raise SceneError(f"parameter 'phases[{i}].diameter' = {p.diameter * 1e3:g} mm: a DEM"
                             f" scene takes grains of {lo * 1e3:g} to {hi * 1e3:g} mm (scale"
                             " the drum, not the grains)")
    if scene.stop_when_steady:
        raise SceneError("parameter 'stop_when_steady' is not available with solver 'lammps':"
                         " a DEM run goes to its end_time")
    if scene.n_procs != 1:
        raise SceneError(f"parameter 'n_procs' must be 1 with solver 'lammps', got {scene.n_procs}")
    _positive(scene, "dem_slab_thickness", "dem_youngs_modulus", "dem_time_step_fraction",
              "dem_settle_time", "dem_dump_interval", "dem_max_grains", "write_interval",
              "end_time")
    if not 0.0 <= scene.dem_poisson < 0.5:
        raise SceneError(f"parameter 'dem_poisson' must lie in [0, 0.5), got {scene.dem_poisson}")
    for key in ("dem_friction", "dem_wall_friction"):
        if getattr(scene, key) < 0:
            raise SceneError(f"parameter '{key}' must not be negative, got {getattr(scene, key)}")
    if scene.dem_time_step_fraction > 0.2:
        raise SceneError(f"parameter 'dem_time_step_fraction' = {scene.dem_time_step_fraction}:"
                         " the step must stay well under the contact time (at most 0.2 of it)")
    if scene.dem_slab_thickness < 1.0:
        raise SceneError(f"parameter 'dem_slab_thickness' = {scene.dem_slab_thickness} large"
                         " diameters: the periodic slab must hold at least one large grain")
    if scene.dem_dump_interval > scene.write_interval:
        raise SceneError(f"parameter 'dem_dump_interval' = {scene.dem_dump_interval} s exceeds"
                         f" 'write_interval' = {scene.write_interval} s: every coarse-grained"
                         " time averages the dumps of its write interval")
    counts = dem_grain_counts(scene)
    total = sum(counts)
    if total > scene.dem_max_grains:
        raise SceneError(
            f"scene '{scene.name}' needs {total} grains ({', '.join(f'{n} {p.name}' for n, p in zip(counts, scene.phases))})"
            f" in its {scene.dem_slab_thickness:g}-diameter slab, more than dem_max_grains ="
            f" {scene.dem_max_grains}: use larger grains (phases[].diameter), a smaller"
            " drum_diameter or fill, a thinner dem_slab_thickness, or raise dem_max_grains")


def dem_slab_depth(scene: Scene) -> float:
    """Thickness of a DEM scene's periodic slab along the axis [m]."""
    return scene.dem_slab_thickness * max(p.diameter for p in scene.phases)


def dem_grain_counts(scene: Scene) -> list[int]:
    """Grains of each phase in a DEM scene's slab.

    The solids volume is the continuum scenes': ``alpha_initial`` over the
    bed's area (``fill_area_fraction`` of the drum), times the slab depth;
    each phase takes its ``fraction`` of it, in spheres of its diameter.
    """
    area = scene.fill_area_fraction * math.pi * scene.drum_radius**2
    solids = scene.alpha_initial * area * dem_slab_depth(scene)
    return [max(1, round(p.fraction * solids / (math.pi * p.diameter**3 / 6)))
            for p in scene.phases]


def table_default_drift(path: Path = SCENES_FILE) -> list[str]:
    """Where a table's ``[defaults]`` differ from :class:`Scene`'s defaults (none: agreed).

    Each entry names the field and both values; a key that is no field of
    :class:`Scene`, or one without a default (``phases``), counts too.
    """
    with open(path, "rb") as fh:
        defaults = tomllib.load(fh).get("defaults", {})
    drift = []
    for key, value in defaults.items():
        field = _FIELDS.get(key)
        if field is None or field.default is dataclasses.MISSING:
            drift.append(f"{key}: in [defaults] but no field of Scene with a default")
        elif value != field.default or type(value) is not type(field.default) and not (
                isinstance(value, int) and isinstance(field.default, float)):
            drift.append(f"{key}: [defaults] {value!r}, Scene {field.default!r}")
    return drift


#: the scene parameters a DEM fit of the grains' mu(I) sets, and their rounding
MU_I_KEYS = {"friction_angle": ("friction_angle", 2), "friction_angle_fast": ("friction_angle_fast", 2),
             "friction_i0": ("I0", 3)}


def grains_mu_i(name: str, source: str) -> dict[str, float]:
    """The mu(I) parameters of the fit at ``source`` (``grains_rheology``), rounded.

    Raises
    ------
    SceneError
        Naming ``grains_rheology`` when the fit is missing, unreadable,
        unfitted or lacks a parameter.
    """
    path = Path(source) if Path(source).is_absolute() else ROOT / source
    where = f"parameter 'grains_rheology' of scene '{name}'"
    try:
        fit = json.loads(path.read_text())
    except FileNotFoundError:
        raise SceneError(f"{where}: no fit at {path} (scripts/dem_rheology.py --scene <its DEM"
                         " scene> -o <csv> writes it beside the csv)") from None
    except (OSError, ValueError) as err:
        raise SceneError(f"{where}: {path}: {err}") from None
    try:
        if not isinstance(fit, dict) or not fit.get("fitted"):
            raise ValueError
        return {key: round(float(fit[source_key]), digits)
                for key, (source_key, digits) in MU_I_KEYS.items()}
    except (KeyError, TypeError, ValueError):
        raise SceneError(f"{where}: {path} holds no mu(I) fit (too few steady flows?)") from None


def _grains_keys(name: str, inherited: dict[str, Any], own: dict[str, Any]) -> dict[str, Any]:
    """A scene's own values over its parent's, with the rule of ``grains_rheology``.

    A scene that sets ``grains_rheology`` takes the three mu(I) parameters
    from the fit (:func:`load_scene` reads it), so it may not set them too,
    and those it inherits are dropped; a scene that inherits the key may set
    them only after setting ``grains_rheology = ""``.
    """
    mu_keys = sorted(set(own) & set(MU_I_KEYS))
    if own.get("grains_rheology") and mu_keys:
        raise SceneError(f"scene '{name}' sets both 'grains_rheology' and '{mu_keys[0]}': the"
                         f" fit sets {', '.join(MU_I_KEYS)}; drop one")
    if mu_keys and inherited.get("grains_rheology") and "grains_rheology" not in own:
        raise SceneError(f"scene '{name}' sets '{mu_keys[0]}' but inherits 'grains_rheology'"
                         " (its mu(I) from a fit): set grains_rheology = \"\" with it")
    if own.get("grains_rheology"):
        inherited = {k: v for k, v in inherited.items() if k not in MU_I_KEYS}
    return {**inherited, **own}


def _read_table(path: Path) -> dict[str, Any]:
    """A scene table's TOML, its top-level tables checked."""
    try:
        with open(path, "rb") as fh:
            table = tomllib.load(fh)
    except FileNotFoundError:
        raise SceneError(f"scene table {path} not found") from None
    except tomllib.TOMLDecodeError as err:
        raise SceneError(f"scene table {path}: {err}") from None
    unknown = set(table) - {"defaults", "scenes"}
    if unknown:
        raise SceneError(f"scene table {path}: unknown table '{sorted(unknown)[0]}'"
                         " (only [defaults] and [scenes.NAME])")
    return table


def load_table(path: Path = SCENES_FILE, table: dict[str, Any] | None = None
               ) -> dict[str, dict[str, Any]]:
    """Read a scene table: ``{scene name: merged raw parameters}``.

    ``table``, if given, is the table's TOML already read from ``path``.
    """
    if table is None:
        table = _read_table(path)
    defaults = table.get("defaults", {})
    scenes = table.get("scenes", {})

    def resolve(name: str, seen: tuple[str, ...]) -> dict[str, Any]:
        """A scene's own values over those of the scene it ``inherits`` from."""
        values = dict(scenes[name])
        parent = values.pop("inherits", None)
        if parent is None:
            return _grains_keys(name, {}, values)
        if parent not in scenes:
            raise SceneError(f"scene table {path}: scene '{name}' inherits from unknown"
                             f" scene '{parent}'")
        if parent in seen:
            raise SceneError(f"scene table {path}: 'inherits' loops: {' -> '.join(seen)}"
                             f" -> {parent}")
        return _grains_keys(name, resolve(parent, (*seen, parent)), values)

    return {name: {**defaults, **resolve(name, (name,))} for name in scenes}


def _derived(path: Path, marks: Callable[[dict[str, Any], dict[str, Any]], bool]
             ) -> dict[str, str]:
    """``{scene: the scene that inherits from it}`` for the inheriting scenes
    that ``marks(own values, merged values)``, in the table's order."""
    table = _read_table(path)
    raw = table.get("scenes", {})
    derived: dict[str, str] = {}
    for name, values in load_table(path, table).items():
        if "inherits" not in raw[name] or not marks(raw[name], values):
            continue
        parent = raw[name]["inherits"]
        if parent in derived:
            raise SceneError(f"scene table {path}: scenes '{derived[parent]}' and '{name}' both"
                             f" derive from '{parent}' in the same way; keep one")
        derived[parent] = name
    return derived


def dem_references(path: Path = SCENES_FILE) -> dict[str, str]:
    """``{continuum scene: its DEM scene}``, in the table's order.

    A DEM scene is one of ``solver = "lammps"``; the scene it ``inherits``
    from gives it its drum, grains, fill and speed, and is the continuum
    scene it judges.
    """
    return _derived(path, lambda own, merged: merged.get("solver") == "lammps")


def grains_scenes(path: Path = SCENES_FILE) -> dict[str, str]:
    """``{scene: the same scene with its grains' measured mu(I)}``: the scenes
    that inherit from it and set ``grains_rheology`` themselves."""
    return _derived(path, lambda own, merged: bool(own.get("grains_rheology")))


def judged_as(scene: str, path: Path = SCENES_FILE) -> str:
    """The scene whose DEM judges ``scene``: a grains scene's parent, else itself."""
    return {grains: parent for parent, grains in grains_scenes(path).items()}.get(scene, scene)


def load_scene(name: str, path: Path = SCENES_FILE, **overrides: Any) -> Scene:
    """The validated scene ``name`` of a table, with optional overrides."""
    table = load_table(path)
    if name not in table:
        raise SceneError(f"no scene '{name}' in {path} (known: {', '.join(sorted(table))})")
    values = _grains_keys(name, table[name], overrides)
    if values.get("grains_rheology"):
        values.update(grains_mu_i(name, values["grains_rheology"]))
    return from_mapping(name, values)
