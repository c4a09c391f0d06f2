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

#include "multiSolidKineticTheoryModel.H"
#include "mathematicalConstants.H"
#include "phaseSystem.H"
#include "fvOptions.H"
#include "profiling.H"

// * * * * * * * * * * * * * * * Local Functions * * * * * * * * * * * * * * //

namespace
{

//- The name phasePair::name() gives the pair (first, second)
Foam::word pairName(const Foam::word& first, const Foam::word& second)
{
    Foam::word name2(second);
    name2[0] = toupper(name2[0]);
    return first + "And" + name2;
}

} // End anonymous namespace


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::RASModels::multiSolidKineticTheoryModel::multiSolidKineticTheoryModel
(
    const volScalarField& alpha,
    const volScalarField& rho,
    const volVectorField& U,
    const surfaceScalarField& alphaRhoPhi,
    const surfaceScalarField& phi,
    const transportModel& phase,
    const word& propertiesName,
    const word& type
)
:
    eddyViscosity
    <
        RASModel<EddyDiffusivity<phaseCompressibleTurbulenceModel>>
    >
    (
        type,
        alpha,
        rho,
        U,
        alphaRhoPhi,
        phi,
        phase,
        propertiesName
    ),

    phase_(phase),
    continuousPhaseName_(coeffDict_.get<word>("continuousPhase")),

    radialModel_
    (
        multiSolidKineticTheoryModels::mixtureRadialModel::New(coeffDict_)
    ),
    frictionalStressModel_
    (
        multiSolidKineticTheoryModels::mixtureFrictionalStressModel::New
        (
            coeffDict_
        )
    ),

    equilibrium_(coeffDict_.lookup("equilibrium")),
    dilatationDissipation_
    (
        coeffDict_.lookupOrDefault<Switch>("dilatationDissipation", true)
    ),
    e_("e", dimless, coeffDict_),
    alphaMax_("alphaMax", dimless, coeffDict_),
    alphaMinFriction_("alphaMinFriction", dimless, coeffDict_),
    residualAlpha_("residualAlpha", dimless, coeffDict_),
    maxNut_("maxNut", dimViscosity, 1000, coeffDict_),
    totalFrictionPressure_(false),
    mixtureFrictionStress_(false),
    mixtureCollisionalPressure_(false),
    mixturePressureWork_(false),
    alphaMixturePressure0_(0.05),
    alphaMixturePressure1_(0.1),
    writeFields_(coeffDict_.lookupOrDefault<Switch>("writeFields", false)),
    cachePressurePrime_
    (
        coeffDict_.lookupOrDefault<Switch>("cachePressurePrime", true)
    ),

    Theta_
    (
        IOobject
        (
            IOobject::groupName("Theta", phase.name()),
            U.time().timeName(),
            U.mesh(),
            IOobject::MUST_READ,
            IOobject::AUTO_WRITE
        ),
        U.mesh()
    ),

    lambda_
    (
        IOobject
        (
            IOobject::groupName("lambda", phase.name()),
            U.time().timeName(),
            U.mesh(),
            IOobject::NO_READ,
            IOobject::NO_WRITE
        ),
        U.mesh(),
        dimensionedScalar(dimViscosity, Zero)
    ),

    gs0_
    (
        IOobject
        (
            IOobject::groupName("gs0", phase.name()),
            U.time().timeName(),
            U.mesh(),
            IOobject::NO_READ,
            IOobject::NO_WRITE
        ),
        U.mesh(),
        dimensionedScalar(dimless, Zero)
    ),

    kappa_
    (
        IOobject
        (
            IOobject::groupName("kappa", phase.name()),
            U.time().timeName(),
            U.mesh(),
            IOobject::NO_READ,
            IOobject::NO_WRITE
        ),
        U.mesh(),
        dimensionedScalar(dimDynamicViscosity, Zero)
    ),

    nuFric_
    (
        IOobject
        (
            IOobject::groupName("nuFric", phase.name()),
            U.time().timeName(),
            U.mesh(),
            IOobject::NO_READ,
            IOobject::AUTO_WRITE
        ),
        U.mesh(),
        dimensionedScalar(dimViscosity, Zero)
    ),

    Ps_
    (
        IOobject
        (
            IOobject::groupName("Ps", phase.name()),
            U.time().timeName(),
            U.mesh(),
            IOobject::NO_READ,
            IOobject::NO_WRITE
        ),
        U.mesh(),
        dimensionedScalar(dimPressure, Zero)
    ),

    pf_
    (
        IOobject
        (
            IOobject::groupName("pf", phase.name()),
            U.time().timeName(),
            U.mesh(),
            IOobject::NO_READ,
            IOobject::NO_WRITE
        ),
        U.mesh(),
        dimensionedScalar(dimPressure, Zero)
    )
{
    readChoices(coeffDict_);

    if (continuousPhaseName_ == phase_.name())
    {
        FatalIOErrorInFunction(coeffDict_)
            << "continuousPhase " << continuousPhaseName_
            << " is the granular phase of this model itself"
            << exit(FatalIOError);
    }

    // The other phases are checked in correct(): the phase system is still
    // constructing its phase list here.

    if (type == typeName)
    {
        printCoeffs(type);
    }
}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

const Foam::RASModels::multiSolidKineticTheoryModel&
Foam::RASModels::multiSolidKineticTheoryModel::solidModel
(
    const phaseModel& phase
) const
{
    if (&phase == &phase_)
    {
        return *this;
    }

    const word name
    (
        IOobject::groupName(turbulenceModel::propertiesName, phase.name())
    );

    if (!mesh_.foundObject<multiSolidKineticTheoryModel>(name))
    {
        FatalErrorInFunction
            << "Phase " << phase.name() << " is granular (phase "
            << phase_.name() << " names " << continuousPhaseName_
            << " as the continuous phase) but does not select RASModel "
            << typeName << " in " << name
            << exit(FatalError);
    }

    return mesh_.lookupObject<multiSolidKineticTheoryModel>(name);
}


void Foam::RASModels::multiSolidKineticTheoryModel::checkConsistent
(
    const UPtrList<const multiSolidKineticTheoryModel>& solids
) const
{
    forAll(solids, i)
    {
        const multiSolidKineticTheoryModel& other = solids[i];

        if
        (
            other.continuousPhaseName_ != continuousPhaseName_
         || mag(other.alphaMax_.value() - alphaMax_.value()) > SMALL
         || mag(other.alphaMinFriction_.value() - alphaMinFriction_.value())
          > SMALL
         || other.radialModel_->type() != radialModel_->type()
         || other.frictionalStressModel_->type()
         != frictionalStressModel_->type()
         || other.totalFrictionPressure_ != totalFrictionPressure_
         || other.mixtureFrictionStress_ != mixtureFrictionStress_
         || other.mixtureCollisionalPressure_ != mixtureCollisionalPressure_
         || other.mixturePressureWork_ != mixturePressureWork_
         || other.alphaMixturePressure0_ != alphaMixturePressure0_
         || other.alphaMixturePressure1_ != alphaMixturePressure1_
        )
        {
            FatalErrorInFunction
                << "Granular phases " << phase_.name() << " and "
                << other.phase_.name() << " must share continuousPhase, "
                << "alphaMax, alphaMinFriction, radialModel, "
                << "frictionalStressModel, frictionPressure, "
                << "frictionStress, collisionalPressure, pressureWork and "
                << "alphaMixturePressure0/1: they are one mixture"
                << exit(FatalError);
        }
    }
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::pressurePairCoeff
(
    const multiSolidKineticTheoryModel& other
) const
{
    tmp<volScalarField> tds(phase_.d());
    tmp<volScalarField> tdn(other.phase_.d());

    return pow3(0.5*(tdn() + tds())/tds())*(1 + ePair(other));
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::granularPressureCoeff
(
    const UPtrList<const multiSolidKineticTheoryModel>& solids
) const
{
    const volScalarField alpha(max(alpha_, scalar(0)));
    const volScalarField& rho = phase_.rho();
    const volScalarField alphasTot(alphas());
    const volScalarField xiTot(xi());

    volScalarField sum
    (
        IOobject::groupName("PsCoeffSum", phase_.name()),
        0*alpha
    );
    forAll(solids, n)
    {
        sum +=
            pressurePairCoeff(solids[n])
           *max(solids[n].alpha_, scalar(0))
           *g0(solids[n], alphasTot, xiTot);
    }

    return rho*alpha*(1 + 2*sum);
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::kineticViscosity
(
    const volScalarField& alpha,
    const volScalarField& da
) const
{
    // Gidaspow (1994), as v1912's viscosityModels::Gidaspow
    const scalar sqrtPi = sqrt(constant::mathematical::pi);

    return da*sqrt(Theta_)*
    (
        (4.0/5.0)*sqr(alpha)*gs0_*(1.0 + e_)/sqrtPi
      + (1.0/15.0)*sqrtPi*gs0_*(1.0 + e_)*sqr(alpha)
      + (1.0/6.0)*sqrtPi*alpha
      + (10.0/96.0)*sqrtPi/((1.0 + e_)*gs0_)
    );
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::conductivity
(
    const volScalarField& alpha,
    const volScalarField& da
) const
{
    // Gidaspow (1994), as v1912's conductivityModels::Gidaspow
    const scalar sqrtPi = sqrt(constant::mathematical::pi);
    const volScalarField& rho = phase_.rho();

    return rho*da*sqrt(Theta_)*
    (
        2*sqr(alpha)*gs0_*(1 + e_)/sqrtPi
      + (9.0/8.0)*sqrtPi*gs0_*0.5*(1 + e_)*sqr(alpha)
      + (15.0/16.0)*sqrtPi*alpha
      + (25.0/64.0)*sqrtPi/((1 + e_)*gs0_)
    );
}


const Foam::volScalarField&
Foam::RASModels::multiSolidKineticTheoryModel::continuousDrag() const
{
    const word& c = continuousPhaseName_;
    const word& s = phase_.name();

    const word name1(IOobject::groupName("Kd", pairName(s, c)));
    const word name2(IOobject::groupName("Kd", pairName(c, s)));

    if (mesh_.foundObject<volScalarField>(name1))
    {
        return mesh_.lookupObject<volScalarField>(name1);
    }
    if (!mesh_.foundObject<volScalarField>(name2))
    {
        FatalErrorInFunction
            << "No drag between granular phase " << s
            << " and continuous phase " << c << " (neither " << name1
            << " nor " << name2 << " is registered): add the pair to the"
            << " drag table of phaseProperties"
            << exit(FatalError);
    }
    return mesh_.lookupObject<volScalarField>(name2);
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::dimensionedScalar Foam::RASModels::multiSolidKineticTheoryModel::ePair
(
    const multiSolidKineticTheoryModel& other
) const
{
    return 0.5*(e_ + other.e_);
}


bool Foam::RASModels::multiSolidKineticTheoryModel::readChoice
(
    const dictionary& dict,
    const word& keyword,
    const word& off,
    const word& on
)
{
    const word choice(dict.lookupOrDefault<word>(keyword, off));
    if (choice != off && choice != on)
    {
        FatalIOErrorInFunction(dict)
            << keyword << " " << choice << " is not one of ("
            << off << " " << on << ")" << exit(FatalIOError);
    }
    return choice == on;
}


void Foam::RASModels::multiSolidKineticTheoryModel::readChoices
(
    const dictionary& dict
)
{
    totalFrictionPressure_ =
        readChoice(dict, "frictionPressure", "frictional", "total");
    mixtureFrictionStress_ =
        readChoice(dict, "frictionStress", "phase", "mixture");
    mixtureCollisionalPressure_ =
        readChoice(dict, "collisionalPressure", "phase", "mixture");
    mixturePressureWork_ =
        readChoice(dict, "pressureWork", "phase", "mixture");

    alphaMixturePressure0_ =
        dict.lookupOrDefault<scalar>("alphaMixturePressure0", 0.05);
    alphaMixturePressure1_ =
        dict.lookupOrDefault<scalar>("alphaMixturePressure1", 0.1);
    if
    (
        alphaMixturePressure0_ < 0
     || alphaMixturePressure1_ <= alphaMixturePressure0_
     || alphaMixturePressure1_ > alphaMax_.value()
    )
    {
        FatalIOErrorInFunction(dict)
            << "alphaMixturePressure0 " << alphaMixturePressure0_
            << " and alphaMixturePressure1 " << alphaMixturePressure1_
            << " must satisfy 0 <= alphaMixturePressure0 < "
            << "alphaMixturePressure1 <= alphaMax " << alphaMax_.value()
            << exit(FatalIOError);
    }
}


Foam::UPtrList<const Foam::RASModels::multiSolidKineticTheoryModel>
Foam::RASModels::multiSolidKineticTheoryModel::solids() const
{
    const phaseSystem::phaseModelList& phases = phase_.fluid().phases();

    UPtrList<const multiSolidKineticTheoryModel> models(phases.size() - 1);

    label n = 0;
    forAll(phases, phasei)
    {
        if (phases[phasei].name() != continuousPhaseName_)
        {
            models.set(n++, &solidModel(phases[phasei]));
        }
    }

    return models;
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::alphas() const
{
    const UPtrList<const multiSolidKineticTheoryModel> solids(this->solids());

    tmp<volScalarField> tsum
    (
        volScalarField::New
        (
            "alphas",
            mesh_,
            dimensionedScalar(dimless, Zero)
        )
    );
    forAll(solids, n)
    {
        tsum.ref() += max(solids[n].alpha_, scalar(0));
    }

    return tsum;
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::xi() const
{
    const UPtrList<const multiSolidKineticTheoryModel> solids(this->solids());

    tmp<volScalarField> tsum
    (
        volScalarField::New
        (
            "xi",
            mesh_,
            dimensionedScalar(dimless/dimLength, Zero)
        )
    );
    forAll(solids, n)
    {
        tsum.ref() += max(solids[n].alpha_, scalar(0))/solids[n].phase_.d();
    }

    return tsum;
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::g0
(
    const multiSolidKineticTheoryModel& other
) const
{
    return g0(other, alphas(), xi());
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::g0
(
    const multiSolidKineticTheoryModel& other,
    const volScalarField& alphasTot,
    const volScalarField& xiTot
) const
{
    return radialModel_->g0
    (
        alphasTot,
        xiTot,
        phase_.d(),
        other.phase_.d(),
        alphaMinFriction_,
        alphaMax_
    );
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::g0prime
(
    const multiSolidKineticTheoryModel& other,
    const volScalarField& alphasTot,
    const volScalarField& xiTot
) const
{
    return radialModel_->g0prime
    (
        alphasTot,
        xiTot,
        phase_.d(),
        other.phase_.d(),
        alphaMinFriction_,
        alphaMax_
    );
}


bool Foam::RASModels::multiSolidKineticTheoryModel::read()
{
    if
    (
        eddyViscosity
        <
            RASModel<EddyDiffusivity<phaseCompressibleTurbulenceModel>>
        >::read()
    )
    {
        coeffDict().lookup("equilibrium") >> equilibrium_;
        dilatationDissipation_ =
            coeffDict().lookupOrDefault<Switch>("dilatationDissipation", true);
        e_.readIfPresent(coeffDict());
        alphaMax_.readIfPresent(coeffDict());
        alphaMinFriction_.readIfPresent(coeffDict());
        readChoices(coeffDict());

        radialModel_->read();
        frictionalStressModel_->read();

        return true;
    }

    return false;
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::k() const
{
    NotImplemented;
    return nut_;
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::epsilon() const
{
    NotImplemented;
    return nut_;
}


Foam::tmp<Foam::volSymmTensorField>
Foam::RASModels::multiSolidKineticTheoryModel::R() const
{
    return tmp<volSymmTensorField>
    (
        new volSymmTensorField
        (
            IOobject
            (
                IOobject::groupName("R", U_.group()),
                runTime_.timeName(),
                mesh_,
                IOobject::NO_READ,
                IOobject::NO_WRITE
            ),
          - (nut_)*dev(twoSymm(fvc::grad(U_)))
          - (lambda_*fvc::div(phi_))*symmTensor::I
        )
    );
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::frictionalPressure() const
{
    return frictionalStressModel_->frictionalPressure
    (
        alphas(),
        alphaMinFriction_,
        alphaMax_
    );
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::frictionalPressurePrime() const
{
    return frictionalStressModel_->frictionalPressurePrime
    (
        alphas(),
        alphaMinFriction_,
        alphaMax_
    );
}


Foam::labelList
Foam::RASModels::multiSolidKineticTheoryModel::fieldStamp() const
{
    const UPtrList<const multiSolidKineticTheoryModel> solids(this->solids());
    labelList stamp(3*solids.size());
    forAll(solids, n)
    {
        stamp[3*n] = solids[n].alpha_.eventNo();
        stamp[3*n + 1] = solids[n].Theta_.eventNo();
        stamp[3*n + 2] = solids[n].Ps_.eventNo();
    }
    return stamp;
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::cached
(
    pressureCache& cache,
    const word& name,
    tmp<volScalarField> (multiSolidKineticTheoryModel::*compute)() const
) const
{
    if (!cachePressurePrime_)
    {
        return (this->*compute)();
    }

    labelList now(fieldStamp());
    if (!cache.field.valid() || cache.stamp != now)
    {
        cache.field.reset
        (
            new volScalarField
            (
                IOobject
                (
                    IOobject::groupName(name + "Cache", phase_.name()),
                    mesh_.time().timeName(),
                    mesh_,
                    IOobject::NO_READ,
                    IOobject::NO_WRITE,
                    false
                ),
                (this->*compute)()
            )
        );
        cache.stamp.transfer(now);
    }

    return tmp<volScalarField>
    (
        new volScalarField
        (
            IOobject
            (
                IOobject::groupName(name, phase_.name()),
                mesh_.time().timeName(),
                mesh_,
                IOobject::NO_READ,
                IOobject::NO_WRITE,
                false
            ),
            cache.field()
        )
    );
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::contactPressure() const
{
    return cached
    (
        contactPressure_,
        "pContact",
        &multiSolidKineticTheoryModel::calcContactPressure
    );
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::collisionalPressurePrime() const
{
    return cached
    (
        collisionalPPrime_,
        "collisionalPPrime",
        &multiSolidKineticTheoryModel::calcCollisionalPressurePrime
    );
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::mixturePressurePrime() const
{
    return cached
    (
        mixturePPrime_,
        "mixturePPrime",
        &multiSolidKineticTheoryModel::calcMixturePressurePrime
    );
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::calcContactPressure() const
{
    tmp<volScalarField> tp(frictionalPressure());
    const UPtrList<const multiSolidKineticTheoryModel> solids(this->solids());
    forAll(solids, n)
    {
        tp.ref() += solids[n].Ps_;
    }
    return tp;
}


const Foam::RASModels::multiSolidKineticTheoryModel&
Foam::RASModels::multiSolidKineticTheoryModel::lookup
(
    const phaseModel& phase,
    const word& caller
)
{
    const word name
    (
        IOobject::groupName(turbulenceModel::propertiesName, phase.name())
    );

    if (!phase.mesh().foundObject<multiSolidKineticTheoryModel>(name))
    {
        FatalErrorInFunction
            << caller << " needs phase " << phase.name()
            << " to select RASModel " << typeName << " in " << name
            << exit(FatalError);
    }

    return phase.mesh().lookupObject<multiSolidKineticTheoryModel>(name);
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::calcCollisionalPressurePrime() const
{
    const UPtrList<const multiSolidKineticTheoryModel> solids(this->solids());
    const volScalarField& rho = phase_.rho();
    const volScalarField alphasTot(alphas());
    const volScalarField xiTot(xi());

    volScalarField sumG0(0*alphasTot);
    volScalarField sumG0prime(0*alphasTot);
    forAll(solids, n)
    {
        const volScalarField cAlpha
        (
            pressurePairCoeff(solids[n])*max(solids[n].alpha_, scalar(0))
        );
        sumG0 += cAlpha*g0(solids[n], alphasTot, xiTot);
        sumG0prime += cAlpha*g0prime(solids[n], alphasTot, xiTot);
    }

    return Theta_*rho*(1 + 4*sumG0 + 2*alphasTot*sumG0prime);
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::calcMixturePressurePrime() const
{
    const volScalarField alphasTot(alphas());
    tmp<volScalarField> tp
    (
        frictionalStressModel_->frictionalPressurePrime
        (
            alphasTot,
            alphaMinFriction_,
            alphaMax_
        )
    );
    if (mixtureCollisionalPressure_)
    {
        const UPtrList<const multiSolidKineticTheoryModel> solids
        (
            this->solids()
        );
        const volScalarField alphasPos(max(alphasTot, residualAlpha_));
        const volScalarField w(mixtureWeight());
        forAll(solids, n)
        {
            tp.ref() +=
                w*max(solids[n].alpha_, scalar(0))/alphasPos
               *solids[n].collisionalPressurePrime();
        }
    }
    return tp;
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::mixtureWeight() const
{
    // 0 below alphaMixturePressure0, 1 above alphaMixturePressure1, linear
    // between: the mixture's collisional part wherever the grains form a
    // bed, the phase's own in the dilute spray over it
    const dimensionedScalar a0
    (
        "alphaMixturePressure0", dimless, alphaMixturePressure0_
    );
    const dimensionedScalar da
    (
        "alphaMixturePressureWidth",
        dimless,
        alphaMixturePressure1_ - alphaMixturePressure0_
    );
    return min(max((alphas() - a0)/da, scalar(0)), scalar(1));
}


Foam::tmp<Foam::volScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::pPrime() const
{
    addProfiling(pPrime, "multiSolidKineticTheory::pPrime");

    tmp<volScalarField> tpPrime(mixturePressurePrime());
    if (mixtureCollisionalPressure_)
    {
        tpPrime.ref() += (1 - mixtureWeight())*collisionalPressurePrime();
    }
    else
    {
        tpPrime.ref() += collisionalPressurePrime();
    }

    volScalarField::Boundary& bpPrime = tpPrime.ref().boundaryFieldRef();

    forAll(bpPrime, patchi)
    {
        if (!bpPrime[patchi].coupled())
        {
            bpPrime[patchi] == 0;
        }
    }

    if (writeFields_ && phase_.mesh().time().writeTime())
    {
        volScalarField
            out(IOobject::groupName("pPrime", phase_.name()), tpPrime());
        out.write();
    }

    return tpPrime;
}


Foam::tmp<Foam::surfaceScalarField>
Foam::RASModels::multiSolidKineticTheoryModel::pPrimef() const
{
    return fvc::interpolate(pPrime());
}


Foam::tmp<Foam::volSymmTensorField>
Foam::RASModels::multiSolidKineticTheoryModel::devRhoReff() const
{
    return tmp<volSymmTensorField>
    (
        new volSymmTensorField
        (
            IOobject
            (
                IOobject::groupName("devRhoReff", U_.group()),
                runTime_.timeName(),
                mesh_,
                IOobject::NO_READ,
                IOobject::NO_WRITE
            ),
          - (rho_*nut_)
           *dev(twoSymm(fvc::grad(U_)))
          - ((rho_*lambda_)*fvc::div(phi_))*symmTensor::I
        )
    );
}


Foam::tmp<Foam::fvVectorMatrix>
Foam::RASModels::multiSolidKineticTheoryModel::divDevRhoReff
(
    volVectorField& U
) const
{
    return
    (
      - fvm::laplacian(rho_*nut_, U)
      - fvc::div
        (
            (rho_*nut_)*dev2(T(fvc::grad(U)))
          + ((rho_*lambda_)*fvc::div(phi_))
           *dimensioned<symmTensor>("I", dimless, symmTensor::I)
        )
    );
}


void Foam::RASModels::multiSolidKineticTheoryModel::correct()
{
    addProfiling(correct, "multiSolidKineticTheory::correct");

    if (!phase_.fluid().phases().found(continuousPhaseName_))
    {
        FatalIOErrorInFunction(coeffDict_)
            << "continuousPhase " << continuousPhaseName_
            << " is not a phase of the system; phases are "
            << phase_.fluid().phases().toc()
            << exit(FatalIOError);
    }

    const UPtrList<const multiSolidKineticTheoryModel> solids(this->solids());
    checkConsistent(solids);

    // Local references
    volScalarField alpha(max(alpha_, scalar(0)));
    const volScalarField& rho = phase_.rho();
    const surfaceScalarField& alphaRhoPhi = alphaRhoPhi_;
    const volVectorField& U = U_;
    const volVectorField& Uc =
        phase_.fluid().phases()[continuousPhaseName_].U();

    const scalar sqrtPi = sqrt(constant::mathematical::pi);
    dimensionedScalar ThetaSmall("ThetaSmall", Theta_.dimensions(), 1e-6);
    dimensionedScalar ThetaSmallSqrt(sqrt(ThetaSmall));

    tmp<volScalarField> tda(phase_.d());
    const volScalarField& da = tda();

    tmp<volTensorField> tgradU(fvc::grad(U_));
    const volTensorField& gradU(tgradU());
    volSymmTensorField D(symm(gradU));

    // Radial distribution of like particles, on the total solids fraction
    gs0_ = g0(*this);

    // Collisional pressure coefficient P_s/Theta_s, eq 7
    const volScalarField PsCoeff(granularPressureCoeff(solids));

    // The pressure work's coefficient of Theta_s and the other solids'
    // explicit part: eq 14's P_s, or under pressureWork mixture the
    // phase's share of the mixture's, w phi_s sum_n P_n + (1 - w) P_s
    volScalarField workCoeff("workCoeff", PsCoeff);
    volScalarField workOthers("workOthers", 0*PsCoeff*Theta_);
    // (under collisionalPressure phase the force is the phase's own, and
    // so is its work)
    if (mixturePressureWork_ && mixtureCollisionalPressure_)
    {
        const volScalarField w(mixtureWeight());
        const volScalarField phi
        (
            alpha/max(alphas(), residualAlpha_)
        );
        workCoeff = (w*phi + 1 - w)*PsCoeff;
        forAll(solids, n)
        {
            if (&solids[n] != this)
            {
                workOthers +=
                    w*phi*solids[n].granularPressureCoeff(solids)
                   *solids[n].Theta_;
            }
        }
    }

    if (!equilibrium_)
    {
        // Particle viscosity (Gidaspow)
        nut_ = kineticViscosity(alpha, da);

        volScalarField ThetaSqrt("sqrtTheta", sqrt(Theta_));

        // Bulk viscosity, eq 8 (Lun et al. 1984)
        lambda_ = (4.0/3.0)*sqr(alpha)*da*gs0_*(1 + e_)*ThetaSqrt/sqrtPi;

        // Stress tensor
        volSymmTensorField tau
        (
            rho*(2*nut_*D + (lambda_ - (2.0/3.0)*nut_)*tr(D)*I)
        );

        // Dissipation, eq 15: the collisional part, implicit in Theta
        volScalarField gammaCoeff
        (
            "gammaCoeff",
            12*(1 - sqr(e_))
           *max(sqr(alpha), residualAlpha_)
           *rho*gs0_*(1.0/da)*ThetaSqrt/sqrtPi
        );

        // ... and its dilatation part, 3 (1 - e^2) alpha^2 rho g0 Theta div(U)
        volScalarField dilatationCoeff
        (
            "dilatationCoeff",
            3*(1 - sqr(e_))*sqr(alpha)*rho*gs0_*fvc::div(phi_)
           *(dilatationDissipation_ ? 1.0 : 0.0)
        );

        // Drag with the continuous phase
        const volScalarField& beta = continuousDrag();

        // Eq 18 (J1) and the Gidaspow production by gas fluctuations (J2)
        volScalarField J1("J1", 3*beta);
        volScalarField J2
        (
            "J2",
            0.25*sqr(beta)*da*magSqr(U - Uc)
           /(
               max(alpha, residualAlpha_)*rho
              *sqrtPi*(ThetaSqrt + ThetaSmallSqrt)
            )
        );

        kappa_ = conductivity(alpha, da);

        fv::options& fvOptions(fv::options::New(mesh_));

        // Granular temperature equation, eq 14
        fvScalarMatrix ThetaEqn
        (
            1.5*
            (
                fvm::ddt(alpha, rho, Theta_)
              + fvm::div(alphaRhoPhi, Theta_)
              - fvc::Sp(fvc::ddt(alpha, rho) + fvc::div(alphaRhoPhi), Theta_)
            )
          - fvm::laplacian(kappa_, Theta_, "laplacian(kappa,Theta)")
         ==
          - fvm::SuSp((workCoeff*I) && gradU, Theta_)
          - workOthers*tr(gradU)
          + (tau && gradU)
          + fvm::Sp(-gammaCoeff, Theta_)
          + fvm::SuSp(dilatationCoeff, Theta_)
          + fvm::Sp(-J1, Theta_)
          + fvm::Sp(J2/(Theta_ + ThetaSmall), Theta_)
          + fvOptions(alpha, rho, Theta_)
        );

        ThetaEqn.relax();
        fvOptions.constrain(ThetaEqn);
        ThetaEqn.solve();
        fvOptions.correct(Theta_);

        if (writeFields_ && phase_.mesh().time().writeTime())
        {
            volScalarField out
            (
                IOobject::groupName("pressureWork", phase_.name()),
                workCoeff*Theta_ + workOthers
            );
            out.write();
        }
    }
    else
    {
        // Equilibrium => dissipation == production (van Wachem 2000, 4.14)
        volScalarField K1("K1", 2*(1 + e_)*rho*gs0_);
        volScalarField K3
        (
            "K3",
            0.5*da*rho*
            (
                (sqrtPi/(3*(3.0 - e_)))
               *(1 + 0.4*(1 + e_)*(3*e_ - 1)*alpha*gs0_)
               +1.6*alpha*gs0_*(1 + e_)/sqrtPi
            )
        );

        volScalarField K2
        (
            "K2",
            4*da*rho*(1 + e_)*alpha*gs0_/(3*sqrtPi) - 2*K3/3.0
        );

        volScalarField K4("K4", 12*(1 - sqr(e_))*rho*gs0_/(da*sqrtPi));

        volScalarField trD
        (
            "trD",
            alpha/(alpha + residualAlpha_)
           *fvc::div(phi_)
        );
        volScalarField tr2D("tr2D", sqr(trD));
        volScalarField trD2("trD2", tr(D & D));

        volScalarField t1("t1", K1*alpha + rho);
        volScalarField l1("l1", -t1*trD);
        volScalarField l2("l2", sqr(t1)*tr2D);
        volScalarField l3
        (
            "l3",
            4.0
           *K4
           *alpha
           *(2*K3*trD2 + K2*tr2D)
        );

        Theta_ = sqr
        (
            (l1 + sqrt(l2 + l3))
           /(2*max(alpha, residualAlpha_)*K4)
        );

        kappa_ = conductivity(alpha, da);
    }

    Theta_.max(0);
    Theta_.min(100);

    {
        // Particle viscosity
        nut_ = kineticViscosity(alpha, da);

        volScalarField ThetaSqrt("sqrtTheta", sqrt(Theta_));

        // Bulk viscosity, eq 8
        lambda_ = (4.0/3.0)*sqr(alpha)*da*gs0_*(1 + e_)*ThetaSqrt/sqrtPi;

        // Collisional pressure, eq 7 (for output; the momentum equation
        // takes the phase pressure through pPrime)
        Ps_ = PsCoeff*Theta_;

        // Frictional pressure: the mixture's, shared by solids fraction
        const volScalarField alphasTot(alphas());
        const volScalarField pfMixture
        (
            frictionalStressModel_->frictionalPressure
            (
                alphasTot,
                alphaMinFriction_,
                alphaMax_
            )
        );
        pf_ = alpha/max(alphasTot, residualAlpha_)*pfMixture;

        // The pressure the friction acts on: the phase's share and the
        // mixture's. With the total pressure the other phases' P_s are those
        // of their last correct() (lagged by at most one call); this
        // phase's is the one just computed.
        volScalarField pFriction("pFriction", pf_);
        volScalarField pFrictionMixture("pFrictionMixture", pfMixture);
        if (totalFrictionPressure_)
        {
            pFriction += Ps_;
            const UPtrList<const multiSolidKineticTheoryModel> solids
            (
                this->solids()
            );
            forAll(solids, n)
            {
                pFrictionMixture += solids[n].Ps_;
            }
        }

        if (mixtureFrictionStress_)
        {
            // The mixture's pressure and volume-mean diameter: every phase
            // resists shear alike per unit volume
            const UPtrList<const multiSolidKineticTheoryModel> solids
            (
                this->solids()
            );
            volScalarField dbar("dbar", 0*da);
            forAll(solids, n)
            {
                dbar += max(solids[n].alpha_, scalar(0))*solids[n].phase_.d();
            }
            dbar /= max(alphasTot, residualAlpha_);

            nuFric_ = frictionalStressModel_->nu
            (
                alphasTot,
                alphaMinFriction_,
                pFrictionMixture/rho,
                pFrictionMixture/rho,
                dbar,
                Theta_,
                D,
                U_
            );
        }
        else
        {
            nuFric_ = frictionalStressModel_->nu
            (
                alphasTot,
                alphaMinFriction_,
                pFriction/rho,
                pFrictionMixture/rho,
                da,
                Theta_,
                D,
                U_
            );
        }

        // Limit viscosity and add frictional viscosity
        nut_.min(maxNut_);
        nuFric_ = min(nuFric_, maxNut_ - nut_);
        nut_ += nuFric_;
    }

    if (debug)
    {
        Info<< typeName << ':' << nl
            << "    max(Theta) = " << max(Theta_).value() << nl
            << "    max(nut) = " << max(nut_).value() << endl;
    }
}


// ************************************************************************* //
