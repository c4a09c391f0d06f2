/*---------------------------------------------------------------------------*\
  drum-ktgf | the mu(I) rheology of dense granular flow, shared by the
            | frictional stress models of both kinetic-theory libraries
-------------------------------------------------------------------------------
License
    This file is part of drum-ktgf.

    drum-ktgf is free software: you can redistribute it and/or modify it
    under the terms of the GNU General Public License as published by the
    Free Software Foundation, either version 3 of the License, or (at your
    option) any later version. See <http://www.gnu.org/licenses/>.

Namespace
    Foam::muIRheology

Description
    Jop, Forterre and Pouliquen (2006, Nature 441:727) local rheology:

        I     = gammaDot d / sqrt(p/rho_p)              inertial number
        mu(I) = mus + (mu2 - mus) I/(I0 + I)            friction coefficient

    with gammaDot = 2 sqrt(II_D') the shear rate (II_D' the second
    invariant of the deviatoric strain rate, gammaDot in simple shear),
    p the frictional pressure and rho_p the particle density. The stress
    ratio rises from mus at rest to mu2 in fast flow: a rate-strengthening
    friction, where Schaeffer's model (mu = sin(phi) at every rate) is
    rate-independent and ill-posed (Barker et al. 2015, J. Fluid Mech.
    779:794). (In the suite's drum it does not remove the periodic
    avalanches: README, "Friction and the dynamic angle of repose".)

    The viscosity function serves both libraries' muI models, on their own
    fields.

\*---------------------------------------------------------------------------*/

#ifndef muIRheology_H
#define muIRheology_H

#include "volFields.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{
namespace muIRheology
{

//- Shear rate 2 sqrt(II_D') of a strain-rate tensor D: gammaDot in simple
//  shear (the Schaeffer models divide by sqrt(II_D') = gammaDot/2)
inline scalar shearRate(const symmTensor& D)
{
    return 2*sqrt(max((1.0/3.0)*sqr(tr(D)) - invariantII(D), scalar(0)));
}

//- Inertial number from the shear rate, the particle diameter and the
//  pressure over the particle density
inline scalar inertialNumber
(
    const scalar gammaDot,
    const scalar d,
    const scalar pByRho
)
{
    return gammaDot*d/sqrt(max(pByRho, VSMALL));
}

//- Friction coefficient mu(I)
inline scalar mu
(
    const scalar I,
    const scalar mus,
    const scalar mu2,
    const scalar I0
)
{
    return mus + (mu2 - mus)*I/(I0 + I);
}

//- Frictional kinematic viscosity nu = pShare/rho mu(I)/gammaDot where the
//  solids fraction alphas exceeds alphaMinFriction (zero elsewhere), and on
//  walls with the shear rate of the velocity's normal gradient.
//  pShareByRho: the phase's share of the pressure the friction acts on;
//  pByRho: the pressure that sets the inertial number; both over rho_p.
inline tmp<volScalarField> viscosity
(
    const word& name,
    const volScalarField& alphas,
    const scalar alphaMinFriction,
    const volScalarField& pShareByRho,
    const volScalarField& pByRho,
    const volScalarField& d,
    const volSymmTensorField& D,
    const volVectorField& U,
    const scalar mus,
    const scalar mu2,
    const scalar I0
)
{
    tmp<volScalarField> tnu
    (
        volScalarField::New(name, U.mesh(), dimensionedScalar(dimViscosity, Zero))
    );
    volScalarField& nuf = tnu.ref();

    forAll(D, celli)
    {
        if (alphas[celli] > alphaMinFriction)
        {
            const scalar gammaDot = shearRate(D[celli]);
            const scalar I = inertialNumber(gammaDot, d[celli], pByRho[celli]);
            // 2 SMALL: the Schaeffer models' sqrt(II_D') + SMALL
            nuf[celli] =
                pShareByRho[celli]*mu(I, mus, mu2, I0)/(gammaDot + 2*SMALL);
        }
    }

    volScalarField::Boundary& nufBf = nuf.boundaryFieldRef();
    forAll(nufBf, patchi)
    {
        if (!nufBf[patchi].coupled())
        {
            const scalarField gammaDot(mag(U.boundaryField()[patchi].snGrad()));
            const scalarField& pSharep = pShareByRho.boundaryField()[patchi];
            const scalarField& pp = pByRho.boundaryField()[patchi];
            const scalarField& dp = d.boundaryField()[patchi];
            scalarField& nufp = nufBf[patchi];

            forAll(nufp, facei)
            {
                const scalar I =
                    inertialNumber(gammaDot[facei], dp[facei], pp[facei]);
                nufp[facei] =
                    pSharep[facei]*mu(I, mus, mu2, I0)/(gammaDot[facei] + SMALL);
            }
        }
    }

    nuf.correctBoundaryConditions();

    return tnu;
}

} // End namespace muIRheology
} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
