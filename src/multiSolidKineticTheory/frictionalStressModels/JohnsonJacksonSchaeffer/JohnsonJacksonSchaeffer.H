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
    Foam::multiSolidKineticTheoryModels::frictionalStressModels::
        JohnsonJacksonSchaeffer

Description
    Johnson and Jackson (1987) frictional pressure with Schaeffer's (1987)
    frictional viscosity, for a granular mixture:

        pf(alpha_s) = Fr (alpha_s - alphaMinFriction)^eta
                     /max(alphaMax - alpha_s, alphaDeltaMin)^p

        nu_k = pf_k/rho_k sin(phi)/(2 sqrt(II_D,k))     where alpha_s > alphaMinFriction

    with alpha_s the total solids fraction, pf_k = alpha_k/alpha_s pf the share
    of phase k and II_D,k the second invariant of the deviatoric strain rate
    of phase k. Coefficients (no defaults): Fr [Pa], eta, p, phi [deg],
    alphaDeltaMin, in JohnsonJacksonSchaefferCoeffs.

    With fluctuationStrainRate on (default off), the strain rate in nu also
    holds the velocity fluctuations' (Srivastava and Sundaresan 2003):

        nu_k = pf_k/rho_k sin(phi)/(2 sqrt(II_D,k + Theta_k/(2 d_k^2)))

    i.e. sqrt(S:S + Theta/d^2) in their notation: the viscosity stays finite
    where the mean flow stops.

    Changes from v1912's
    kineticTheoryModels::frictionalStressModels::JohnsonJacksonSchaeffer:
    pressure, its derivative and the friction switch use the total solids
    fraction instead of the phase's own; nu takes the phase's share of the
    pressure from the caller; the optional fluctuation strain rate. With one
    granular phase and fluctuationStrainRate off it is the stock model.

SourceFiles
    JohnsonJacksonSchaeffer.C

\*---------------------------------------------------------------------------*/

#ifndef multiSolidKineticTheoryModels_JohnsonJacksonSchaeffer_H
#define multiSolidKineticTheoryModels_JohnsonJacksonSchaeffer_H

#include "mixtureFrictionalStressModel.H"
#include "Switch.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{
namespace multiSolidKineticTheoryModels
{
namespace frictionalStressModels
{

/*---------------------------------------------------------------------------*\
                   Class JohnsonJacksonSchaeffer Declaration
\*---------------------------------------------------------------------------*/

class JohnsonJacksonSchaeffer
:
    public mixtureFrictionalStressModel
{
protected:

    // Protected data (muI adds a rate-dependent friction coefficient to
    // this pressure)

        dictionary coeffDict_;

        //- Material constant for frictional normal stress
        dimensionedScalar Fr_;

        //- Material constant for frictional normal stress
        dimensionedScalar eta_;

        //- Material constant for frictional normal stress
        dimensionedScalar p_;

        //- Angle of internal friction [rad]
        dimensionedScalar phi_;

        //- Lower limit of (alphaMax - alpha_s)
        dimensionedScalar alphaDeltaMin_;

        //- Add the fluctuations' strain rate Theta/d^2 to the mean one in
        //  the viscosity (Srivastava and Sundaresan 2003); default off
        Switch fluctuationStrainRate_;


public:

    //- Runtime type information
    TypeName("JohnsonJacksonSchaeffer");


    // Constructors

        //- Construct from the kinetic-theory coefficients dictionary
        explicit JohnsonJacksonSchaeffer(const dictionary& dict);


    //- Destructor
    virtual ~JohnsonJacksonSchaeffer() = default;


    // Member Functions

        virtual tmp<volScalarField> frictionalPressure
        (
            const volScalarField& alphas,
            const dimensionedScalar& alphaMinFriction,
            const dimensionedScalar& alphaMax
        ) const;

        virtual tmp<volScalarField> frictionalPressurePrime
        (
            const volScalarField& alphas,
            const dimensionedScalar& alphaMinFriction,
            const dimensionedScalar& alphaMax
        ) const;

        virtual tmp<volScalarField> nu
        (
            const volScalarField& alphas,
            const dimensionedScalar& alphaMinFriction,
            const volScalarField& pfByRho,
            const volScalarField& pByRho,
            const volScalarField& d,
            const volScalarField& Theta,
            const volSymmTensorField& D,
            const volVectorField& U
        ) const;

        virtual bool read();
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace frictionalStressModels
} // End namespace multiSolidKineticTheoryModels
} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
