/*---------------------------------------------------------------------------*\
  drum-ktgf | multi-solid kinetic theory of granular flow for
            | reactingMultiphaseEulerFoam (OpenFOAM v1912)
-------------------------------------------------------------------------------
License
    This file is part of drum-ktgf, which links OpenFOAM.

    drum-ktgf is free software: you can redistribute it and/or modify it
    under the terms of the GNU General Public License as published by the
    Free Software Foundation, either version 3 of the License, or (at your
    option) any later version.

    drum-ktgf is distributed in the hope that it will be useful, but WITHOUT
    ANY WARRANTY; without even the implied warranty of MERCHANTABILITY or
    FITNESS FOR A PARTICULAR PURPOSE.  See the GNU General Public License
    for more details.

    You should have received a copy of the GNU General Public License
    along with drum-ktgf.  If not, see <http://www.gnu.org/licenses/>.

\*---------------------------------------------------------------------------*/

#include "solidSolidSegregation.H"
#include "solidSolidEffectiveViscosity.H"
#include "multiSolidKineticTheoryModel.H"
#include "phasePair.H"
#include "fvcGrad.H"
#include "fvcSnGrad.H"
#include "surfaceInterpolate.H"
#include "addToRunTimeSelectionTable.H"
#include "profiling.H"
#include "uniformDimensionedFields.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
namespace liftModels
{
    defineTypeNameAndDebug(solidSolidSegregation, 0);
    addToRunTimeSelectionTable(liftModel, solidSolidSegregation, dictionary);
}
}


const Foam::Enum
<
    Foam::liftModels::solidSolidSegregation::partitionGradient
>
Foam::liftModels::solidSolidSegregation::partitionGradientNames
({
    { partitionGradient::contact, "contact" },
    { partitionGradient::weight, "weight" },
});


const Foam::Enum
<
    Foam::liftModels::solidSolidSegregation::sieveGate
>
Foam::liftModels::solidSolidSegregation::sieveGateNames
({
    { sieveGate::none, "none" },
    { sieveGate::frictional, "frictional" },
    { sieveGate::packing, "packing" },
});


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::liftModels::solidSolidSegregation::solidSolidSegregation
(
    const dictionary& dict,
    const phasePair& pair
)
:
    liftModel(dict, pair),
    stressFraction_(stressFractionModel::New(dict)),
    A_(dict.get<scalar>("A")),
    gammaDotSieve_(dict.lookupOrDefault<scalar>("gammaDotSieve", 0)),
    mixturePressure_(dict.lookupOrDefault<Switch>("mixturePressure", true)),
    gradient_
    (
        partitionGradientNames.getOrDefault
        (
            "pressureGradient", dict, partitionGradient::contact
        )
    ),
    gate_(sieveGateNames.getOrDefault("gate", dict, sieveGate::none)),
    writeFields_(dict.lookupOrDefault<Switch>("writeFields", false))
{
    if (A_ < 0)
    {
        FatalIOErrorInFunction(dict)
            << typeName << " (pair " << pair.name() << "): A must be >= 0,"
            << " got " << A_ << exit(FatalIOError);
    }
}


// * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::liftModels::solidSolidSegregation::coefficients
(
    tmp<volScalarField>& phi1,
    tmp<volScalarField>& p,
    tmp<volScalarField>& a1,
    tmp<volScalarField>& a2
) const
{
    typedef RASModels::multiSolidKineticTheoryModel model;

    const phaseModel& p1 = pair_.phase1();
    const phaseModel& p2 = pair_.phase2();
    const fvMesh& mesh = p1.mesh();

    // The drag of the same two phases, an unordered pair "(1 and 2)"
    typedef dragModels::solidSolidEffectiveViscosity viscousDrag;
    word dragName;
    for (label i = 0; i < 2; ++i)
    {
        word second(i == 0 ? p2.name() : p1.name());
        second[0] = toupper(second[0]);
        const word name
        (
            IOobject::groupName
            (
                "dragModel",
                (i == 0 ? p1.name() : p2.name()) + "And" + second
            )
        );
        if (mesh.foundObject<viscousDrag>(name))
        {
            dragName = name;
        }
    }
    if (dragName.empty())
    {
        FatalErrorInFunction
            << typeName << " (pair " << pair_.name() << ") needs the drag of "
            << "the pair (" << p1.name() << " and " << p2.name() << ") to be "
            << viscousDrag::typeName
            << exit(FatalError);
    }
    const viscousDrag& drag = mesh.lookupObject<viscousDrag>(dragName);

    const volScalarField alpha1(max(p1, scalar(0)));
    const volScalarField alpha2(max(p2, scalar(0)));
    const volScalarField alpha(max(alpha1 + alpha2, p1.residualAlpha()));
    tmp<volScalarField> td1(p1.d());
    tmp<volScalarField> td2(p2.d());

    phi1 = alpha1/alpha;
    p = model::lookup(p1, typeName).contactPressure();

    const volScalarField f1(stressFraction_->f(phi1(), td1(), td2()));
    const volScalarField gammaDot(drag.shearRate());
    // kinetic sieving needs shear: the partition acts where the bed shears
    // faster than gammaDotSieve (0: everywhere)
    if (gammaDotSieve_ > 0)
    {
        a1 = (f1 - phi1())*sqr(gammaDot)
           /(
                sqr(gammaDot)
              + dimensionedScalar
                (
                    "gammaDotSieve", sqr(inv(dimTime)), sqr(gammaDotSieve_)
                )
            );
    }
    else
    {
        // no gate: not gammaDot^2/gammaDot^2, which is 0/0 in a bed at rest
        a1 = f1 - phi1();
    }
    if (gate_ != sieveGate::none)
    {
        const model& kt = model::lookup(p1, typeName);
        tmp<volScalarField> tgate;
        if (gate_ == sieveGate::frictional)
        {
            // the share of the contact pressure that enduring contacts
            // carry: kinetic sieving needs them (pf <= p, so 0 where p = 0)
            tgate = min
            (
                kt.frictionalPressure()
               /max(p(), dimensionedScalar("small", p().dimensions(), VSMALL)),
                scalar(1)
            );
        }
        else
        {
            // packed to the onset of enduring contact: 1 from
            // alphaMinFriction up, 0 below half of it
            const dimensionedScalar half(0.5*kt.alphaMinFriction());
            tgate = min(max((alpha - half)/half, scalar(0)), scalar(1));
        }
        const volScalarField gate
        (
            IOobject::groupName("sieveGate", pair_.name()),
            tgate
        );
        a1.ref() *= gate;
        if (writeFields_ && mesh.time().writeTime())
        {
            gate.write();
        }
    }
    if (gradient_ == partitionGradient::weight)
    {
        // the lithostatic gradient alpha rho_b g in place of grad(p)
        a1.ref() *= alpha*(phi1()*p1.rho() + (1 - phi1())*p2.rho());
    }

    // the pair's volume-weighted diameter (the plain mean without solids)
    const volScalarField w1
    (
        pos(alpha1 + alpha2 - p1.residualAlpha())*phi1()
      + neg(alpha1 + alpha2 - p1.residualAlpha())*0.5
    );
    const volScalarField dbar(w1*td1() + (1 - w1)*td2());
    // Remixing, and the composition part of the solver's phase pressure
    // taken back: the solver applies p' grad(alpha_k) to phase k, which is
    // p' (phi_k grad(alpha) + alpha grad(phi_k)); mixture theory has
    // phi_k p' grad(alpha) (= phi_k grad(p)), so -alpha p' grad(phi_1) on
    // phase 1 (and its opposite on phase 2) removes the second term, a
    // composition diffusivity alpha p'/K far above the grains' own (p':
    // the composition-free part of pPrime, pf' and with collisionalPressure
    // mixture the mixture's collisional part)
    a2 = drag.viscousCoeff(gammaDot)*A_*gammaDot*sqr(dbar);
    if (mixturePressure_)
    {
        a2.ref() -= alpha*model::lookup(p1, typeName).mixturePressurePrime();
    }

    if (writeFields_ && mesh.time().writeTime())
    {
        volScalarField
            fOut(IOobject::groupName("stressFraction", pair_.name()), f1);
        fOut.write();
    }
}


Foam::tmp<Foam::volVectorField>
Foam::liftModels::solidSolidSegregation::pressureGradient
(
    const volScalarField& p
) const
{
    if (gradient_ == partitionGradient::contact)
    {
        return fvc::grad(p);
    }
    const uniformDimensionedVectorField& g =
        p.mesh().time().lookupObject<uniformDimensionedVectorField>("g");
    return volVectorField::New
    (
        "partitionedGradient",
        p.mesh(),
        dimensionedVector(g.name(), g.dimensions(), g.value())
    );
}


Foam::tmp<Foam::surfaceScalarField>
Foam::liftModels::solidSolidSegregation::pressureGradientf
(
    const volScalarField& p
) const
{
    const fvMesh& mesh = p.mesh();
    if (gradient_ == partitionGradient::contact)
    {
        return fvc::snGrad(p)*mesh.magSf();
    }
    const uniformDimensionedVectorField& g =
        mesh.time().lookupObject<uniformDimensionedVectorField>("g");
    return g & mesh.Sf();
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::tmp<Foam::volScalarField>
Foam::liftModels::solidSolidSegregation::Cl() const
{
    return volScalarField::New
    (
        "Cl",
        pair_.phase1().mesh(),
        dimensionedScalar(dimless, Zero)
    );
}


Foam::tmp<Foam::volVectorField>
Foam::liftModels::solidSolidSegregation::Fi() const
{
    FatalErrorInFunction
        << typeName << " gives the force per unit volume of the mixture"
        << " directly; it has no phase-intensive form"
        << exit(FatalError);

    return nullptr;
}


Foam::tmp<Foam::volVectorField>
Foam::liftModels::solidSolidSegregation::F() const
{
    addProfiling(F, "solidSolidSegregation::F");

    tmp<volScalarField> phi1, p, a1, a2;
    coefficients(phi1, p, a1, a2);

    tmp<volVectorField> tF
    (
        volVectorField::New
        (
            IOobject::groupName("segregationForce", pair_.name()),
            a1()*pressureGradient(p()) + a2()*fvc::grad(phi1())
        )
    );

    if (writeFields_ && pair_.phase1().mesh().time().writeTime())
    {
        tF().write();
    }

    return tF;
}


Foam::tmp<Foam::surfaceScalarField>
Foam::liftModels::solidSolidSegregation::Ff() const
{
    addProfiling(Ff, "solidSolidSegregation::Ff");

    tmp<volScalarField> phi1, p, a1, a2;
    coefficients(phi1, p, a1, a2);

    const surfaceScalarField& magSf = pair_.phase1().mesh().magSf();

    if (writeFields_ && pair_.phase1().mesh().time().writeTime())
    {
        volVectorField Fcell
        (
            IOobject::groupName("segregationForce", pair_.name()),
            a1()*pressureGradient(p()) + a2()*fvc::grad(phi1())
        );
        Fcell.write();
    }

    return
        fvc::interpolate(a1())*pressureGradientf(p())
      + fvc::interpolate(a2())*fvc::snGrad(phi1())*magSf;
}


// ************************************************************************* //
