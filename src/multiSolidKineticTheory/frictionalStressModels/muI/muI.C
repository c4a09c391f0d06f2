/*---------------------------------------------------------------------------*\
  drum-ktgf | multi-solid kinetic theory of granular flow for
            | reactingMultiphaseEulerFoam (OpenFOAM v1912)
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
#include "mathematicalConstants.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
namespace multiSolidKineticTheoryModels
{
namespace frictionalStressModels
{
    defineTypeNameAndDebug(muI, 0);

    addToRunTimeSelectionTable
    (
        mixtureFrictionalStressModel,
        muI,
        dictionary
    );
}
}
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::multiSolidKineticTheoryModels::frictionalStressModels::muI::muI
(
    const dictionary& dict
)
:
    JohnsonJacksonSchaeffer(dict),
    muICoeffDict_(dict.subDict(typeName + "Coeffs")),
    phi2_("phi2", dimless, muICoeffDict_),
    I0_("I0", dimless, muICoeffDict_)
{
    phi2_ *= constant::mathematical::pi/180.0;
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::tmp<Foam::volScalarField>
Foam::multiSolidKineticTheoryModels::frictionalStressModels::muI::nu
(
    const volScalarField& alphas,
    const dimensionedScalar& alphaMinFriction,
    const volScalarField& pfByRho,
    const volScalarField& pByRho,
    const volScalarField& d,
    const volScalarField&,
    const volSymmTensorField& D,
    const volVectorField& U
) const
{
    return muIRheology::viscosity
    (
        "muI:nu",
        alphas,
        alphaMinFriction.value(),
        pfByRho,
        pByRho,
        d,
        D,
        U,
        sin(phi_.value()),
        sin(phi2_.value()),
        I0_.value()
    );
}


bool Foam::multiSolidKineticTheoryModels::frictionalStressModels::muI::read()
{
    JohnsonJacksonSchaeffer::read();

    muICoeffDict_ <<= dict_.subDict(typeName + "Coeffs");

    phi2_.read(muICoeffDict_);
    phi2_ *= constant::mathematical::pi/180.0;
    I0_.read(muICoeffDict_);

    return true;
}


// ************************************************************************* //
