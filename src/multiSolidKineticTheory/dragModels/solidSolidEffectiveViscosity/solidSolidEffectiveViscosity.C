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

#include "solidSolidEffectiveViscosity.H"
#include "phasePair.H"
#include "multiSolidKineticTheoryModel.H"
#include "muIRheology.H"
#include "fvcGrad.H"
#include "mathematicalConstants.H"
#include "addToRunTimeSelectionTable.H"
#include "profiling.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
namespace dragModels
{
    defineTypeNameAndDebug(solidSolidEffectiveViscosity, 0);
    addToRunTimeSelectionTable
    (
        dragModel,
        solidSolidEffectiveViscosity,
        dictionary
    );
}
}


// * * * * * * * * * * * * * * * Local Functions * * * * * * * * * * * * * * //

namespace
{

//- A field set cell by cell gets its boundary values: on a wall the adjacent
//  cell's, on a coupled (processor) patch the neighbour's cells'. Without the
//  coupled update the face interpolation of the drag coefficient differs on
//  the two sides of a processor patch, the phases' face fluxes there do not
//  match, and a two-rank run loses solids mass.
void boundaryFromCells(Foam::volScalarField& f)
{
    Foam::volScalarField::Boundary& bf = f.boundaryFieldRef();
    forAll(bf, patchi)
    {
        if (!bf[patchi].coupled())
        {
            bf[patchi] == f.boundaryField()[patchi].patchInternalField();
        }
    }
    f.correctBoundaryConditions();
}


//- Write a field under a name of the pair, at the write times
void writeAs(const Foam::volScalarField& f, const Foam::word& name)
{
    if (f.mesh().time().writeTime())
    {
        Foam::volScalarField out(name, f);
        out.write();
    }
}

} // End anonymous namespace


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::dragModels::solidSolidEffectiveViscosity::solidSolidEffectiveViscosity
(
    const dictionary& dict,
    const phasePair& pair,
    const bool registerObject
)
:
    solidSolidSyamlal(dict, pair, registerObject),
    cd_(dict.lookupOrDefault<scalar>("cd", 3)),
    mus_(sin(dict.get<scalar>("phi")*constant::mathematical::pi/180)),
    mu2_(sin(dict.get<scalar>("phi2")*constant::mathematical::pi/180)),
    I0_(dict.get<scalar>("I0")),
    gammaDot0_(dict.lookupOrDefault<scalar>("gammaDot0", 0.1)),
    writeFields_(dict.lookupOrDefault<Switch>("writeFields", false))
{
    if (cd_ < 0 || I0_ <= 0 || gammaDot0_ <= 0 || mu2_ < mus_)
    {
        FatalIOErrorInFunction(dict)
            << typeName << " (pair " << pair.name() << "): needs cd >= 0,"
            << " I0 > 0, gammaDot0 > 0 and phi2 >= phi; got cd " << cd_
            << ", I0 " << I0_ << ", gammaDot0 " << gammaDot0_
            << exit(FatalIOError);
    }
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::tmp<Foam::volScalarField>
Foam::dragModels::solidSolidEffectiveViscosity::shearRate() const
{
    const phaseModel& p1 = pair_.phase1();
    const phaseModel& p2 = pair_.phase2();
    const volScalarField alpha1(max(p1, scalar(0)));
    const volScalarField alpha2(max(p2, scalar(0)));
    const volScalarField alpha(max(alpha1 + alpha2, p1.residualAlpha()));

    const volSymmTensorField D
    (
        symm(fvc::grad((alpha1*p1.U() + alpha2*p2.U())/alpha))
    );

    tmp<volScalarField> tg
    (
        volScalarField::New
        (
            IOobject::groupName("gammaDot", pair_.name()),
            p1.mesh(),
            dimensionedScalar(inv(dimTime), Zero)
        )
    );
    volScalarField& g = tg.ref();
    forAll(g, celli)
    {
        g[celli] = muIRheology::shearRate(D[celli]);
    }
    boundaryFromCells(g);
    return tg;
}


Foam::tmp<Foam::volScalarField>
Foam::dragModels::solidSolidEffectiveViscosity::viscousCoeff() const
{
    return viscousCoeff(shearRate());
}


Foam::tmp<Foam::volScalarField>
Foam::dragModels::solidSolidEffectiveViscosity::viscousCoeff
(
    const volScalarField& gammaDot
) const
{
    addProfiling(viscousCoeff, "solidSolidEffectiveViscosity::viscousCoeff");

    typedef RASModels::multiSolidKineticTheoryModel model;

    const phaseModel& p1 = pair_.phase1();
    const phaseModel& p2 = pair_.phase2();
    const model& kt1 = model::lookup(p1, typeName + " drag");

    const volScalarField alpha1(max(p1, scalar(0)));
    const volScalarField alpha2(max(p2, scalar(0)));
    const volScalarField alpha(max(alpha1 + alpha2, p1.residualAlpha()));
    tmp<volScalarField> td1(p1.d());
    tmp<volScalarField> td2(p2.d());
    const volScalarField& d1 = td1();
    const volScalarField& d2 = td2();
    const volScalarField& rho1 = p1.rho();
    const volScalarField& rho2 = p2.rho();

    const volScalarField p(kt1.contactPressure());

    tmp<volScalarField> tc
    (
        volScalarField::New
        (
            IOobject::groupName("KviscByPhi", pair_.name()),
            p1.mesh(),
            dimensionedScalar(dimDensity/dimTime, Zero)
        )
    );
    volScalarField& c = tc.ref();
    forAll(c, i)
    {
        // The pair's volume-weighted diameter and density; where it has no
        // solids (the freeboard, where p = 0) their plain means
        const scalar a = alpha1[i] + alpha2[i];
        const scalar w1 = a > 0 ? alpha1[i]/a : 0.5;
        const scalar dbar = w1*d1[i] + (1 - w1)*d2[i];
        const scalar rhobar = w1*rho1[i] + (1 - w1)*rho2[i];
        const scalar I =
            muIRheology::inertialNumber(gammaDot[i], dbar, p[i]/rhobar);
        const scalar eta =
            muIRheology::mu(I, mus_, mu2_, I0_)*max(p[i], scalar(0))
           /sqrt(sqr(gammaDot[i]) + sqr(gammaDot0_));
        c[i] = 6*cd_*eta*alpha[i]*(1/sqr(d1[i]) + 1/sqr(d2[i]));
    }
    boundaryFromCells(c);

    if (writeFields_)
    {
        writeAs(gammaDot, IOobject::groupName("gammaDot", pair_.name()));
        writeAs(p, IOobject::groupName("pContact", pair_.name()));
    }

    return tc;
}


Foam::tmp<Foam::volScalarField>
Foam::dragModels::solidSolidEffectiveViscosity::K() const
{
    addProfiling(K, "solidSolidEffectiveViscosity::K");

    const phaseModel& p1 = pair_.phase1();
    const phaseModel& p2 = pair_.phase2();
    const volScalarField alpha1(max(p1, scalar(0)));
    const volScalarField alpha2(max(p2, scalar(0)));
    const volScalarField alpha(max(alpha1 + alpha2, p1.residualAlpha()));

    const volScalarField Kvisc
    (
        IOobject::groupName("Kvisc", pair_.name()),
        viscousCoeff()*(alpha1/alpha)*(alpha2/alpha)
    );

    if (writeFields_)
    {
        writeAs(Kvisc, Kvisc.name());
    }

    return solidSolidSyamlal::K() + Kvisc;
}


Foam::tmp<Foam::surfaceScalarField>
Foam::dragModels::solidSolidEffectiveViscosity::Kf() const
{
    return fvc::interpolate(K());
}


// ************************************************************************* //
