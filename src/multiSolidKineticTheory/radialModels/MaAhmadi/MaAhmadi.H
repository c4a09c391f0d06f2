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

Class
    Foam::multiSolidKineticTheoryModels::radialModels::MaAhmadi

Description
    Mixture radial distribution of the reference study (its eq 16, after
    Ahmadi and Ma 1990):

        g0_ii = (1 + 2.5a + 4.59a^2 + 4.52a^3)/(1 - (a/alphaMax)^3)^0.678
              + (d_i/2) sum_k alpha_k/d_k

    with a = min(alpha_s, alphaMinFriction) the total solids fraction, clipped
    where friction takes over (as v1912's SinclairJackson is) because the
    denominator vanishes at alphaMax. The pair value is the diameter-weighted
    mean used by Fluent and MFiX,

        g0_ij = (d_j g0_ii + d_i g0_jj)/(d_i + d_j)
              = base(a) + d_i d_j/(d_i + d_j) sum_k alpha_k/d_k,

    which reduces to g0_ii for i = j. Above the clip the sum is scaled by
    a/alpha_s, so that g0_ij stays bounded as the bed packs.

SourceFiles
    MaAhmadi.C

\*---------------------------------------------------------------------------*/

#ifndef multiSolidKineticTheoryModels_radialModels_MaAhmadi_H
#define multiSolidKineticTheoryModels_radialModels_MaAhmadi_H

#include "mixtureRadialModel.H"

declareMixtureRadialModel(MaAhmadi)

#endif

// ************************************************************************* //
