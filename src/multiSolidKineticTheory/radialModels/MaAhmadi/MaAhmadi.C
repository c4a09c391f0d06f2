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

#include "MaAhmadi.H"
#include "addToRunTimeSelectionTable.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
namespace multiSolidKineticTheoryModels
{
namespace radialModels
{
    defineTypeNameAndDebug(MaAhmadi, 0);
    addToRunTimeSelectionTable(mixtureRadialModel, MaAhmadi, dictionary);
}
}
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::tmp<Foam::volScalarField>
Foam::multiSolidKineticTheoryModels::radialModels::MaAhmadi::g0
(
    const volScalarField& alphas,
    const volScalarField& xi,
    const volScalarField& di,
    const volScalarField& dj,
    const dimensionedScalar& alphaMinFriction,
    const dimensionedScalar& alphaMax
) const
{
    const volScalarField a(min(alphas, alphaMinFriction));
    const volScalarField base
    (
        (1 + a*(2.5 + a*(4.59 + 4.52*a)))
       /pow(1 - pow3(a/alphaMax), 0.678)
    );

    // xi*a/alpha_s: the size term at the clipped fraction, same composition
    return base + di*dj/(di + dj)*xi*a/max(alphas, a + SMALL);
}


Foam::tmp<Foam::volScalarField>
Foam::multiSolidKineticTheoryModels::radialModels::MaAhmadi::g0prime
(
    const volScalarField& alphas,
    const volScalarField& xi,
    const volScalarField& di,
    const volScalarField& dj,
    const dimensionedScalar& alphaMinFriction,
    const dimensionedScalar& alphaMax
) const
{
    const volScalarField a(min(max(alphas, scalar(1e-3)), alphaMinFriction));
    const volScalarField c(1 - pow3(a/alphaMax));
    const volScalarField basePrime
    (
        (2.5 + a*(9.18 + 13.56*a))/pow(c, 0.678)
      + (1 + a*(2.5 + a*(4.59 + 4.52*a)))
       *0.678*3*sqr(a)/pow3(alphaMax)/pow(c, 1.678)
    );

    // d(xi)/d(alpha_s) at fixed composition is xi/alpha_s
    return basePrime + di*dj/(di + dj)*xi/max(alphas, scalar(1e-3));
}


// ************************************************************************* //
