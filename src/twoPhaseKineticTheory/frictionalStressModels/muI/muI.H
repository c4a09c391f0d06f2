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

Class
    Foam::kineticTheoryModels::frictionalStressModels::muI

Description
    v1912's JohnsonJacksonSchaeffer frictional pressure with the mu(I)
    friction coefficient of Jop, Forterre and Pouliquen (2006) in place of
    Schaeffer's rate-independent sin(phi) (see muIRheology.H):

        nu = pf/rho mu(I)/gammaDot,   I = gammaDot d/sqrt(pf/rho),
        mu(I) = sin(phi) + (sin(phi2) - sin(phi)) I/(I0 + I)

    The granular phase of twoPhaseEulerFoam selects it with
    "frictionalStressModel muI;" once controlDict loads
    libtwoPhaseKineticTheory.so. At I -> 0, and for phi2 = phi at every
    rate, it is JohnsonJacksonSchaeffer. The counterpart for the mixtures of
    reactingMultiphaseEulerFoam is
    multiSolidKineticTheoryModels::frictionalStressModels::muI.

    Coefficients: the JohnsonJacksonSchaefferCoeffs (Fr, eta, p, phi,
    alphaDeltaMin) and, in muICoeffs, phi2 [deg], I0 and the optional
    "pressure" the friction acts on:

    - frictional (default): pf, as above;
    - total: pf + Ps, with Ps = rho alpha (1 + 2(1 + e) alpha g0) Theta the
      kinetic-collisional pressure (Lun et al. 1984, the granularPressureModel
      Lun it requires). Where the kinetic theory carries part of the load,
      as in a sheared surface layer, the frictional pressure alone drops and
      with it the friction; with the total pressure the stress ratio stays
      at mu(I) however the load is shared (an added viscosity on top of the
      kinetic one, where alpha > alphaMinFriction).

SourceFiles
    muI.C

\*---------------------------------------------------------------------------*/

#ifndef kineticTheoryModels_muI_H
#define kineticTheoryModels_muI_H

#include "JohnsonJacksonSchaefferFrictionalStress.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{
namespace kineticTheoryModels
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

        //- Static friction angle [rad] (JohnsonJacksonSchaefferCoeffs' phi:
        //  the base class keeps its own copy private)
        dimensionedScalar phi_;

        //- Friction angle of fast flow [rad]
        dimensionedScalar phi2_;

        //- Inertial number where mu is half-way from sin(phi) to sin(phi2)
        dimensionedScalar I0_;

        //- Whether the friction acts on pf + Ps rather than pf
        bool totalPressure_;


        //- Read the coefficients
        void readCoeffs();

        //- The pressure the friction acts on, over the particle density
        tmp<volScalarField> pressureByRho
        (
            const phaseModel& phase,
            const volScalarField& pfByRho
        ) const;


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
            const phaseModel& phase,
            const dimensionedScalar& alphaMinFriction,
            const dimensionedScalar& alphaMax,
            const volScalarField& pf,
            const volSymmTensorField& D
        ) const;

        virtual bool read();
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace frictionalStressModels
} // End namespace kineticTheoryModels
} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
