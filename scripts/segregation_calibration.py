"""The drag coefficient c_d of the multi-fluid segregation closures, fitted to the DEM fits of Lueptow's group.

The closures of src/ (solidSolidEffectiveViscosity drag, solidSolidSegregation
force with the sizeRatioPower stress fraction, the solver's phase pressure
made a mixture theory's) give, in a steady simple-shear layer of bulk density
rho_b = phi_s rho_s + phi_l rho_l at depth z (contact pressure p = alpha
rho_b g z), a net force on the fines (s) relative to the large grains (l)

    F_s = f_s dp/dz - alpha phi_s rho_s g = -alpha g (phi_s rho_s - f_s rho_b)

(each phase carries its share f_k of the pressure and its own weight; with
equal densities this is the partition force (phi_s - f_s) dp/dz; with one
diameter f_s = phi_s and it is the light grains' buoyancy in the mixture,
-alpha g phi_s phi_l (rho_s - rho_l)). Against the drag K = 6 c_d eta alpha
phi_s phi_l (1/d_s^2 + 1/d_l^2), eta = mu p / gammaDot, the fines' flux into
the bed relative to the bulk is

    alpha phi_s (w_s - w) = G gammaDot / (6 c_d mu z (1/d_s^2 + 1/d_l^2)),
    G = (phi_s rho_s - f_s rho_b) / rho_b ,

positive when the fines sink. The DEM fits of the same flux are
S gammaDot phi_s (1 - phi_s) with S = d_s (C_d ln(d_l/d_s) + C_rho
ln(rho_s/rho_l)): C_d = 0.26 (Schlick, Fan, Isner, Umbanhowar, Ottino and
Lueptow 2015, size), C_rho = 0.081 (Xiao, Umbanhowar, Ottino and Lueptow
2016, Proc. R. Soc. A 472, density), summed as in Duan, Umbanhowar, Ottino
and Lueptow (2021, J. Fluid Mech. 918) (``reduced.closures``, which states
what of these is confirmed). Equating the two at phi_s = 1/2 and a reference
depth gives

    c_d = G / (phi_s phi_l 6 mu z S (1/d_s^2 + 1/d_l^2)),

which depends on d_s/z: the closures' flux falls as 1/z with depth, the DEM
fits' does not, so c_d is a fit at one depth, not a material constant. Where
G and S have opposite signs the closures move the fines the other way from
the DEM fits at every c_d: no fit (NaN, said in the table). ``beta_c`` is the
share of the weight the contact pressure must hold for the fines to sink
(``critical_support``; in the drums' flowing layer it holds much less,
``scripts/segregation_terms.py``).

    python scripts/segregation_calibration.py [--depth 0.0066] [--kappa 1] [--mu 0.727]
        [-o docs/results/segregation_calibration.csv]
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from reduced.closures import Grains, segregation_length  # noqa: E402

#: (name, d_s, d_l, rho_s, rho_l): the scenes' and the scaled drums' grains, and a sweep in R
#: at d_l = 1 mm (the small phase first; with one diameter, the light one)
GRAIN_PAIRS = [("size scene", 175e-6, 1000e-6, 1760.0, 1760.0),
               ("scaled drum", 2e-3, 4e-3, 2500.0, 2500.0),
               ("density scene", 1e-3, 1e-3, 1760.0, 3000.0),
               ("scaled density", 3e-3, 3e-3, 1760.0, 3000.0),
               ("scaled fill", 1.33e-3, 4e-3, 1760.0, 3000.0),
               ("fill scenes", 175e-6, 1000e-6, 1760.0, 3000.0)] + [
    (f"R = {r:g}", 1e-3 / r, 1e-3, 1760.0, 1760.0) for r in (1.5, 2.0, 3.0, 4.0)]


def stress_fraction(phi: float, size_ratio: float, kappa: float) -> float:
    """f_s of the sizeRatioPower partition, ``phi / (phi + R^kappa (1 - phi))``."""
    return phi / (phi + size_ratio**kappa * (1 - phi))


def mixture(grains: Grains, phi: float, kappa: float) -> tuple[float, float]:
    """The mixture's density rho_b and the fines' stress fraction f_s at fines' share ``phi``."""
    return (phi * grains.rho_s + (1 - phi) * grains.rho_l,
            stress_fraction(phi, grains.size_ratio, kappa))


def force_gap(grains: Grains, phi: float, kappa: float) -> float:
    """G = (phi_s rho_s - f_s rho_b) / rho_b: the fines' net push into the bed, over alpha rho_b g."""
    rho_b, f_s = mixture(grains, phi, kappa)
    return (phi * grains.rho_s - f_s * rho_b) / rho_b


def critical_support(grains: Grains, phi: float, kappa: float) -> float:
    """The share beta of the weight the contact pressure must hold for the fines to sink.

    With beta of it partitioned (stress fraction ``beta f_s + (1 - beta)
    phi_s``) and the rest held in proportion to volume, G(beta) = 0 at
    ``beta = (phi_s rho_s - phi_s rho_b) / ((f_s - phi_s) rho_b)``: 0 where
    the fines are not lighter than the mixture (they sink at any beta), and
    above 1 where they rise even at beta = 1.
    """
    rho_b, f_s = mixture(grains, phi, kappa)
    if grains.rho_s >= rho_b:
        return 0.0
    if f_s >= phi:
        return math.inf
    return phi * (grains.rho_s - rho_b) / ((f_s - phi) * rho_b)


def fitted_cd(grains: Grains, *, depth: float, kappa: float, mu: float,
              phi: float = 0.5) -> float:
    """c_d at which the closures' flux equals the DEM fits' at ``depth`` [m]; NaN if they disagree in sign."""
    s = segregation_length(grains)
    gap = force_gap(grains, phi, kappa)
    cd = gap / (phi * (1 - phi) * 6 * mu * depth * s * (1 / grains.d_s**2 + 1 / grains.d_l**2))
    return cd if cd > 0 else math.nan


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--depth", type=float, default=0.0066,
                        help="reference depth z [m] (default: half the 13.2 mm active layer"
                             " of the monodisperse default)")
    parser.add_argument("--kappa", type=float, default=1.0, help="sizeRatioPower exponent")
    parser.add_argument("--mu", type=float, default=0.5 * (math.sin(math.radians(36))
                                                          + math.sin(math.radians(60))),
                        help="friction coefficient mu(I) (default: mu(I0) of the scenes)")
    parser.add_argument("-o", "--output", type=Path)
    args = parser.parse_args(argv)
    rows = []
    for name, d_s, d_l, rho_s, rho_l in GRAIN_PAIRS:
        grains = Grains(d_s, d_l, rho_s, rho_l)
        rows.append({"grains": name, "d_s_um": d_s * 1e6, "d_l_um": d_l * 1e6,
                     "rho_s": rho_s, "rho_l": rho_l, "size_ratio": grains.size_ratio,
                     "force_gap": force_gap(grains, 0.5, args.kappa),
                     "critical_support": critical_support(grains, 0.5, args.kappa),
                     "S_um": segregation_length(grains) * 1e6,
                     "fitted_cd": fitted_cd(grains, depth=args.depth, kappa=args.kappa,
                                            mu=args.mu)})
    print(f"depth {args.depth} m, kappa {args.kappa}, mu {args.mu:.3f}")
    print("| grains | d_s [um] | d_l [um] | rho_s [kg/m3] | rho_l [kg/m3] | R | G | beta_c | S [um]"
          " | fitted c_d |\n|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        cd = "no fit (opposite signs)" if math.isnan(r["fitted_cd"]) else f"{r['fitted_cd']:.3g}"
        print(f"| {r['grains']} | {r['d_s_um']:.0f} | {r['d_l_um']:.0f} | {r['rho_s']:.0f}"
              f" | {r['rho_l']:.0f} | {r['size_ratio']:.2f} | {r['force_gap']:+.3f}"
              f" | {r['critical_support']:.2f}"
              f" | {r['S_um']:+.1f} | {cd} |")
    if args.output:
        with open(args.output, "w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
