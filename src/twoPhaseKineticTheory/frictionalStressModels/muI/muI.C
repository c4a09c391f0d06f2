/*---------------------------------------------------------------------------*\
  drum-ktgf | the mu(I) frictional stress for twoPhaseEulerFoam's kinetic
            | theory (OpenFOAM v1912)
-------------------------------------------------------------------------------
License
    This file is part of drum-ktgf.

    drum-ktgf is free software: you can redistribute it and/or modify it
    under the terms of the GNU General Public License as published by the
    Free Software Foundation, either version 3 of the License, or (at your
    option) any later version. See <http://www.gnu.org/licenses/>.

\*---------------------------------------------------------------------------*/

#include "muI.H"
#include "muIRheology.H"
#include "addToRunTimeSelectionTable.H"
#include "unitConversion.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
namespace kineticTheoryModels
{
namespace frictionalStressModels
{
    defineTypeNameAndDebug(muI, 0);

    addToRunTimeSelectionTable
    (
        frictionalStressModel,
        muI,
        dictionary
    );
}
}
}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::kineticTheoryModels::frictionalStressModels::muI::readCoeffs()
{
    phi_.read(dict_.subDict("JohnsonJacksonSchaefferCoeffs"));
    phi_ *= degToRad();

    phi2_.read(muICoeffDict_);
    phi2_ *= degToRad();

    I0_.read(muICoeffDict_);
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::kineticTheoryModels::frictionalStressModels::muI::muI
(
    const dictionary& dict
)
:
    JohnsonJacksonSchaeffer(dict),
    muICoeffDict_(dict.subDict(typeName + "Coeffs")),
    phi_("phi", dimless, Zero),
    phi2_("phi2", dimless, Zero),
    I0_("I0", dimless, Zero)
{
    readCoeffs();
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::tmp<Foam::volScalarField>
Foam::kineticTheoryModels::frictionalStressModels::muI::nu
(
    const phaseModel& phase,
    const dimensionedScalar& alphaMinFriction,
    const dimensionedScalar& alphaMax,
    const volScalarField& pf,
    const volSymmTensorField& D
) const
{
    const volScalarField& alpha = phase;
    const volVectorField& U = phase.U();
    tmp<volScalarField> td(phase.d());
    const volScalarField& d = td();

    tmp<volScalarField> tnu
    (
        volScalarField::New
        (
            "muI:nu",
            phase.mesh(),
            dimensionedScalar(dimViscosity, Zero)
        )
    );
    volScalarField& nuf = tnu.ref();

    const scalar mus = sin(phi_.value());
    const scalar mu2 = sin(phi2_.value());
    const scalar I0 = I0_.value();

    // pf arrives divided by the particle density (kineticTheoryModel.C),
    // which is what the inertial number needs
    forAll(D, celli)
    {
        if (alpha[celli] > alphaMinFriction.value())
        {
            const scalar gammaDot = muIRheology::shearRate(D[celli]);
            const scalar I =
                muIRheology::inertialNumber(gammaDot, d[celli], pf[celli]);
            nuf[celli] =
                pf[celli]*muIRheology::mu(I, mus, mu2, I0)
               /(gammaDot + 2*SMALL);
        }
    }

    // On walls, the shear rate from the normal gradient of the velocity
    volScalarField::Boundary& nufBf = nuf.boundaryFieldRef();
    forAll(nufBf, patchi)
    {
        if (!nufBf[patchi].coupled())
        {
            const scalarField gammaDot
            (
                mag(U.boundaryField()[patchi].snGrad())
            );
            const scalarField& pfp = pf.boundaryField()[patchi];
            const scalarField& dp = d.boundaryField()[patchi];
            scalarField& nufp = nufBf[patchi];

            forAll(nufp, facei)
            {
                const scalar I = muIRheology::inertialNumber
                (
                    gammaDot[facei], dp[facei], pfp[facei]
                );
                nufp[facei] =
                    pfp[facei]*muIRheology::mu(I, mus, mu2, I0)
                   /(gammaDot[facei] + SMALL);
            }
        }
    }

    nuf.correctBoundaryConditions();

    return tnu;
}


bool Foam::kineticTheoryModels::frictionalStressModels::muI::read()
{
    JohnsonJacksonSchaeffer::read();

    muICoeffDict_ <<= dict_.subDict(typeName + "Coeffs");
    readCoeffs();

    return true;
}


// ************************************************************************* //
