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

Class
    Foam::multiSolidKineticTheoryModels::frictionalStressModels::muI

Description
    Johnson and Jackson's frictional pressure of the mixture (as
    JohnsonJacksonSchaeffer) with the mu(I) friction coefficient of Jop,
    Forterre and Pouliquen (2006) in place of Schaeffer's rate-independent
    sin(phi) (see muIRheology.H):

        nu_k = pf_k/rho_k mu(I_k)/gammaDot_k,
        I_k  = gammaDot_k d_k/sqrt(pf/rho_k),
        mu(I) = sin(phi) + (sin(phi2) - sin(phi)) I/(I0 + I)

    with pf the mixture's frictional pressure and pf_k phase k's share. At
    I -> 0 it is JohnsonJacksonSchaeffer; phi2 = phi gives that model at
    every rate. The friction angles follow Schaeffer's convention (the
    stress ratio in simple shear is sin(phi)).

    Coefficients: the JohnsonJacksonSchaefferCoeffs (Fr, eta, p, phi,
    alphaDeltaMin) and, in muICoeffs, phi2 [deg] and I0.

SourceFiles
    muI.C

\*---------------------------------------------------------------------------*/

#ifndef multiSolidKineticTheoryModels_muI_H
#define multiSolidKineticTheoryModels_muI_H

#include "JohnsonJacksonSchaeffer.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{
namespace multiSolidKineticTheoryModels
{
namespace frictionalStressModels
{

/*---------------------------------------------------------------------------*\
                             Class muI Declaration
\*---------------------------------------------------------------------------*/

class muI
:
    public JohnsonJacksonSchaeffer
{
    // Private data

        dictionary muICoeffDict_;

        //- Friction angle of fast flow [rad]
        dimensionedScalar phi2_;

        //- Inertial number where mu is half-way from sin(phi) to sin(phi2)
        dimensionedScalar I0_;


public:

    //- Runtime type information
    TypeName("muI");


    // Constructors

        //- Construct from the kinetic-theory coefficients dictionary
        explicit muI(const dictionary& dict);


    //- Destructor
    virtual ~muI() = default;


    // Member Functions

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
