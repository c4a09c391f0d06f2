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

    const word pressure
    (
        muICoeffDict_.getOrDefault<word>("pressure", "frictional")
    );
    if (pressure != "frictional" && pressure != "total")
    {
        FatalIOErrorInFunction(muICoeffDict_)
            << "pressure " << pressure << " is not one of (frictional total)"
            << exit(FatalIOError);
    }
    totalPressure_ = (pressure == "total");

    if
    (
        totalPressure_
     && dict_.get<word>("granularPressureModel") != "Lun"
    )
    {
        FatalIOErrorInFunction(dict_)
            << "muI with pressure total computes the Lun granular pressure:"
            << " it needs granularPressureModel Lun"
            << exit(FatalIOError);
    }
}


Foam::tmp<Foam::volScalarField>
Foam::kineticTheoryModels::frictionalStressModels::muI::pressureByRho
(
    const phaseModel& phase,
    const volScalarField& pfByRho
) const
{
    if (!totalPressure_)
    {
        return tmp<volScalarField>(new volScalarField(pfByRho));
    }

    // Theta and g0 of this step: kineticTheoryModel::correct() updates both
    // before it asks for the frictional viscosity
    const fvMesh& mesh = phase.mesh();
    const volScalarField& Theta = mesh.lookupObject<volScalarField>
    (
        IOobject::groupName("Theta", phase.name())
    );
    const volScalarField& g0 = mesh.lookupObject<volScalarField>
    (
        IOobject::groupName("gs0", phase.name())
    );
    const volScalarField& alpha = phase;
    const scalar e = dict_.get<scalar>("e");

    return pfByRho + alpha*(1.0 + 2.0*(1.0 + e)*alpha*g0)*Theta;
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
    I0_("I0", dimless, Zero),
    totalPressure_(false)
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
    tmp<volScalarField> td(phase.d());

    // pf arrives divided by the particle density (kineticTheoryModel.C),
    // which is what the inertial number needs
    tmp<volScalarField> tp(pressureByRho(phase, pf));

    return muIRheology::viscosity
    (
        "muI:nu",
        phase,
        alphaMinFriction.value(),
        tp(),
        tp(),
        td(),
        D,
        phase.U(),
        sin(phi_.value()),
        sin(phi2_.value()),
        I0_.value()
    );
}


bool Foam::kineticTheoryModels::frictionalStressModels::muI::read()
{
    JohnsonJacksonSchaeffer::read();

    muICoeffDict_ <<= dict_.subDict(typeName + "Coeffs");
    readCoeffs();

    return true;
}


// ************************************************************************* //
