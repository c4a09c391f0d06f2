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

Class
    Foam::multiSolidKineticTheoryModels::radialModels::SinclairJackson

Description
    Sinclair and Jackson (1989) radial distribution on the total solids
    fraction, the same value for every pair:

        g0 = 1/(1 - (min(alpha_s, alphaMinFriction)/alphaMax)^(1/3))

    Changes from v1912's kineticTheoryModels::radialModels::SinclairJackson:
    evaluated on the total solids fraction alpha_s instead of the phase's own
    fraction, so that two solids share one packing limit; with one granular
    phase it is the stock model, term for term (including its clipping at
    alphaMinFriction and its derivative evaluated at the clipped fraction).

SourceFiles
    SinclairJackson.C

\*---------------------------------------------------------------------------*/

#ifndef multiSolidKineticTheoryModels_radialModels_SinclairJackson_H
#define multiSolidKineticTheoryModels_radialModels_SinclairJackson_H

#include "mixtureRadialModel.H"

declareMixtureRadialModel(SinclairJackson)

#endif

// ************************************************************************* //
