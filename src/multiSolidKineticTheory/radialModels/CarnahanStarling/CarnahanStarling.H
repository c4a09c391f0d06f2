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
    Foam::multiSolidKineticTheoryModels::radialModels::CarnahanStarling

Description
    Carnahan and Starling (1969) radial distribution on the total solids
    fraction, the same value for every pair:

        g0 = 1/(1 - a) + 3a/(2(1 - a)^2) + a^2/(2(1 - a)^3),  a = alpha_s

    Changes from v1912's kineticTheoryModels::radialModels::CarnahanStarling:
    evaluated on the total solids fraction alpha_s instead of the phase's own
    fraction; with one granular phase it is the stock model.

SourceFiles
    CarnahanStarling.C

\*---------------------------------------------------------------------------*/

#ifndef multiSolidKineticTheoryModels_radialModels_CarnahanStarling_H
#define multiSolidKineticTheoryModels_radialModels_CarnahanStarling_H

#include "mixtureRadialModel.H"

declareMixtureRadialModel(CarnahanStarling)

#endif

// ************************************************************************* //
