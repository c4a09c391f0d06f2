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
    Foam::multiSolidKineticTheoryModels::mixtureFrictionalStressModel

Description
    Frictional stress of a granular mixture, evaluated on the total solids
    fraction alpha_s = sum_k alpha_k with one packing limit.

    The frictional pressure pf(alpha_s) belongs to the mixture; phase k
    carries the share alpha_k/alpha_s of it, so that the shares add up to the
    mixture's pressure and rise without bound for every phase as the total
    approaches alphaMax. Per-phase evaluation (v1912) lets each phase pack to
    alphaMax on its own, and two solids together over-pack.

SourceFiles
    mixtureFrictionalStressModel.C

\*---------------------------------------------------------------------------*/

#ifndef multiSolidKineticTheoryModels_mixtureFrictionalStressModel_H
#define multiSolidKineticTheoryModels_mixtureFrictionalStressModel_H

#include "dictionary.H"
#include "volFields.H"
#include "dimensionedTypes.H"
#include "runTimeSelectionTables.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{
namespace multiSolidKineticTheoryModels
{

/*---------------------------------------------------------------------------*\
                 Class mixtureFrictionalStressModel Declaration
\*---------------------------------------------------------------------------*/

class mixtureFrictionalStressModel
{
protected:

    // Protected data

        const dictionary& dict_;


public:

    //- Runtime type information
    TypeName("mixtureFrictionalStressModel");

    // Declare runtime constructor selection table
    declareRunTimeSelectionTable
    (
        autoPtr,
        mixtureFrictionalStressModel,
        dictionary,
        (
            const dictionary& dict
        ),
        (dict)
    );


    // Constructors

        //- Construct from the kinetic-theory coefficients dictionary
        explicit mixtureFrictionalStressModel(const dictionary& dict);

        //- No copy construct
        mixtureFrictionalStressModel
        (
            const mixtureFrictionalStressModel&
        ) = delete;

        //- No copy assignment
        void operator=(const mixtureFrictionalStressModel&) = delete;


    // Selectors

        //- Select the model named by the keyword "frictionalStressModel"
        static autoPtr<mixtureFrictionalStressModel> New
        (
            const dictionary& dict
        );


    //- Destructor
    virtual ~mixtureFrictionalStressModel() = default;


    // Member Functions

        //- Frictional pressure of the mixture, pf(alpha_s) [Pa]
        virtual tmp<volScalarField> frictionalPressure
        (
            const volScalarField& alphas,
            const dimensionedScalar& alphaMinFriction,
            const dimensionedScalar& alphaMax
        ) const = 0;

        //- d pf / d alpha_s [Pa]
        virtual tmp<volScalarField> frictionalPressurePrime
        (
            const volScalarField& alphas,
            const dimensionedScalar& alphaMinFriction,
            const dimensionedScalar& alphaMax
        ) const = 0;

        //- Frictional kinematic viscosity of one phase [m2/s]
        //  pfByRho: the phase's share of pf over its density;
        //  pByRho: the mixture's pf over the phase's density (the pressure
        //  a rate-dependent friction scales the shear rate with);
        //  d: the phase's particle diameter;
        //  D, U: the phase's strain rate and velocity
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
        ) const = 0;

        //- Re-read coefficients
        virtual bool read() = 0;
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace multiSolidKineticTheoryModels
} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
