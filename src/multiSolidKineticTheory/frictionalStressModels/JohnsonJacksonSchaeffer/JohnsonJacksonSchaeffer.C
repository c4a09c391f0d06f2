/*---------------------------------------------------------------------------*\
  =========                 |
  \\      /  F ield         | OpenFOAM: The Open Source CFD Toolbox
   \\    /   O peration     |
    \\  /    A nd           | www.openfoam.com
     \\/     M anipulation  |
-------------------------------------------------------------------------------
    Copyright (C) 2011-2018 OpenFOAM Foundation
    Modified for drum-ktgf (2026): see "Changes" below.
-------------------------------------------------------------------------------
License
    This file is part of OpenFOAM, adapted for drum-ktgf.

    OpenFOAM is free software: you can redistribute it and/or modify it
    under the terms of the GNU General Public License as published by
    the Free Software Foundation, either version 3 of the License, or
    (at your option) any later version.

    OpenFOAM is distributed in the hope that it will be useful, but WITHOUT
    ANY WARRANTY; without even the implied warranty of MERCHANTABILITY or
    FITNESS FOR A PARTICULAR PURPOSE.  See the GNU General Public License
    for more details.

    You should have received a copy of the GNU General Public License
    along with OpenFOAM.  If not, see <http://www.gnu.org/licenses/>.

\*---------------------------------------------------------------------------*/

#include "JohnsonJacksonSchaeffer.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
namespace multiSolidKineticTheoryModels
{
namespace frictionalStressModels
{
    defineTypeNameAndDebug(JohnsonJacksonSchaeffer, 0);

    addToRunTimeSelectionTable
    (
        mixtureFrictionalStressModel,
        JohnsonJacksonSchaeffer,
        dictionary
    );
}
}
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::multiSolidKineticTheoryModels::frictionalStressModels::
JohnsonJacksonSchaeffer::JohnsonJacksonSchaeffer
(
    const dictionary& dict
)
:
    mixtureFrictionalStressModel(dict),
    coeffDict_(dict.optionalSubDict(typeName + "Coeffs")),
    Fr_("Fr", dimensionSet(1, -1, -2, 0, 0), coeffDict_),
    eta_("eta", dimless, coeffDict_),
    p_("p", dimless, coeffDict_),
    phi_("phi", dimless, coeffDict_),
    alphaDeltaMin_("alphaDeltaMin", dimless, coeffDict_),
    fluctuationStrainRate_
    (
        coeffDict_.lookupOrDefault<Switch>("fluctuationStrainRate", false)
    )
{
    phi_ *= constant::mathematical::pi/180.0;
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::tmp<Foam::volScalarField>
Foam::multiSolidKineticTheoryModels::frictionalStressModels::
JohnsonJacksonSchaeffer::frictionalPressure
(
    const volScalarField& alphas,
    const dimensionedScalar& alphaMinFriction,
    const dimensionedScalar& alphaMax
) const
{
    return
        Fr_*pow(max(alphas - alphaMinFriction, scalar(0)), eta_)
       /pow(max(alphaMax - alphas, alphaDeltaMin_), p_);
}


Foam::tmp<Foam::volScalarField>
Foam::multiSolidKineticTheoryModels::frictionalStressModels::
JohnsonJacksonSchaeffer::frictionalPressurePrime
(
    const volScalarField& alphas,
    const dimensionedScalar& alphaMinFriction,
    const dimensionedScalar& alphaMax
) const
{
    return Fr_*
    (
        eta_*pow(max(alphas - alphaMinFriction, scalar(0)), eta_ - 1)
       *(alphaMax - alphas)
      + p_*pow(max(alphas - alphaMinFriction, scalar(0)), eta_)
    )/pow(max(alphaMax - alphas, alphaDeltaMin_), p_ + 1);
}


Foam::tmp<Foam::volScalarField>
Foam::multiSolidKineticTheoryModels::frictionalStressModels::
JohnsonJacksonSchaeffer::nu
(
    const volScalarField& alphas,
    const dimensionedScalar& alphaMinFriction,
    const volScalarField& pfByRho,
    const volScalarField&,
    const volScalarField& d,
    const volScalarField& Theta,
    const volSymmTensorField& D,
    const volVectorField& U
) const
{
    tmp<volScalarField> tnu
    (
        volScalarField::New
        (
            "JohnsonJacksonSchaeffer:nu",
            U.mesh(),
            dimensionedScalar(dimViscosity, Zero)
        )
    );
    volScalarField& nuf = tnu.ref();

    const scalar sinPhi = sin(phi_.value());

    // Srivastava and Sundaresan (2003): the velocity fluctuations strain the
    // material too, Theta/d^2 next to the mean strain rate's invariant.
    // Where the mean flow stops the viscosity stays finite, and it follows
    // Theta, which diffuses: the friction's response gets a length scale
    const scalar fluctuation = fluctuationStrainRate_ ? 0.5 : 0.0;

    forAll(D, celli)
    {
        if (alphas[celli] > alphaMinFriction.value())
        {
            nuf[celli] =
                0.5*pfByRho[celli]*sinPhi
               /(
                    sqrt
                    (
                        (1.0/3.0)*sqr(tr(D[celli])) - invariantII(D[celli])
                      + fluctuation*Theta[celli]/sqr(d[celli])
                    )
                  + SMALL
                );
        }
    }

    // On walls, the strain rate from the normal gradient of the velocity
    volScalarField::Boundary& nufBf = nuf.boundaryFieldRef();
    forAll(nufBf, patchi)
    {
        if (!nufBf[patchi].coupled())
        {
            nufBf[patchi] =
                pfByRho.boundaryField()[patchi]*sinPhi
               /(mag(U.boundaryField()[patchi].snGrad()) + SMALL);
        }
    }

    nuf.correctBoundaryConditions();

    return tnu;
}


bool Foam::multiSolidKineticTheoryModels::frictionalStressModels::
JohnsonJacksonSchaeffer::read()
{
    coeffDict_ <<= dict_.optionalSubDict(typeName + "Coeffs");

    Fr_.read(coeffDict_);
    eta_.read(coeffDict_);
    p_.read(coeffDict_);
    phi_.read(coeffDict_);
    phi_ *= constant::mathematical::pi/180.0;
    alphaDeltaMin_.read(coeffDict_);
    fluctuationStrainRate_ =
        coeffDict_.lookupOrDefault<Switch>("fluctuationStrainRate", false);

    return true;
}


// ************************************************************************* //
