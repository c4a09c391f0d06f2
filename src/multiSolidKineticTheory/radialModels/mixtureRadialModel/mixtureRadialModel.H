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
    Foam::multiSolidKineticTheoryModels::mixtureRadialModel

Description
    Radial distribution function at contact, g0_ij, for a mixture of granular
    phases.

    Every model is evaluated on the total solids fraction alpha_s = sum_k
    alpha_k, with one packing limit shared by all phases: a per-phase g0 sees
    only its own fraction and lets two solids over-pack together.

    Arguments common to all functions:
    - alphas: total solids fraction [-]
    - xi:     sum_k alpha_k/d_k over the granular phases [1/m]
    - di, dj: diameters of the two phases of the pair [m]

    g0prime is the derivative of g0_ij with respect to alpha_s at fixed
    composition (every alpha_k scaled together, so that xi/alpha_s is fixed).
    That is the derivative the particle-pressure coefficient pPrime needs; see
    multiSolidKineticTheoryModel.

SourceFiles
    mixtureRadialModel.C
    newMixtureRadialModel.C

\*---------------------------------------------------------------------------*/

#ifndef multiSolidKineticTheoryModels_mixtureRadialModel_H
#define multiSolidKineticTheoryModels_mixtureRadialModel_H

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
                     Class mixtureRadialModel Declaration
\*---------------------------------------------------------------------------*/

class mixtureRadialModel
{
protected:

    // Protected data

        const dictionary& dict_;


public:

    //- Runtime type information
    TypeName("mixtureRadialModel");

    // Declare runtime constructor selection table
    declareRunTimeSelectionTable
    (
        autoPtr,
        mixtureRadialModel,
        dictionary,
        (
            const dictionary& dict
        ),
        (dict)
    );


    // Constructors

        //- Construct from the kinetic-theory coefficients dictionary
        explicit mixtureRadialModel(const dictionary& dict);

        //- No copy construct
        mixtureRadialModel(const mixtureRadialModel&) = delete;

        //- No copy assignment
        void operator=(const mixtureRadialModel&) = delete;


    // Selectors

        //- Select the model named by the keyword "radialModel"
        static autoPtr<mixtureRadialModel> New(const dictionary& dict);


    //- Destructor
    virtual ~mixtureRadialModel() = default;


    // Member Functions

        //- Radial distribution at contact between phases i and j
        virtual tmp<volScalarField> g0
        (
            const volScalarField& alphas,
            const volScalarField& xi,
            const volScalarField& di,
            const volScalarField& dj,
            const dimensionedScalar& alphaMinFriction,
            const dimensionedScalar& alphaMax
        ) const = 0;

        //- d g0_ij / d alpha_s at fixed composition
        virtual tmp<volScalarField> g0prime
        (
            const volScalarField& alphas,
            const volScalarField& xi,
            const volScalarField& di,
            const volScalarField& dj,
            const dimensionedScalar& alphaMinFriction,
            const dimensionedScalar& alphaMax
        ) const = 0;

        //- Re-read coefficients
        virtual bool read()
        {
            return true;
        }
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace multiSolidKineticTheoryModels
} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

//- Declare a mixture radial model class: every model has the same interface,
//  so each model's header only names it (one class per model, as in
//  OpenFOAM's radialModels, without repeating the declaration).
#define declareMixtureRadialModel(ModelName)                                   \
namespace Foam                                                                 \
{                                                                              \
namespace multiSolidKineticTheoryModels                                        \
{                                                                              \
namespace radialModels                                                         \
{                                                                              \
class ModelName                                                                \
:                                                                              \
    public mixtureRadialModel                                                  \
{                                                                              \
public:                                                                        \
                                                                               \
    TypeName(#ModelName);                                                      \
                                                                               \
    explicit ModelName(const dictionary& dict)                                 \
    :                                                                          \
        mixtureRadialModel(dict)                                               \
    {}                                                                         \
                                                                               \
    virtual ~ModelName() = default;                                            \
                                                                               \
    virtual tmp<volScalarField> g0                                             \
    (                                                                          \
        const volScalarField& alphas,                                          \
        const volScalarField& xi,                                              \
        const volScalarField& di,                                              \
        const volScalarField& dj,                                              \
        const dimensionedScalar& alphaMinFriction,                             \
        const dimensionedScalar& alphaMax                                      \
    ) const;                                                                   \
                                                                               \
    virtual tmp<volScalarField> g0prime                                        \
    (                                                                          \
        const volScalarField& alphas,                                          \
        const volScalarField& xi,                                              \
        const volScalarField& di,                                              \
        const volScalarField& dj,                                              \
        const dimensionedScalar& alphaMinFriction,                             \
        const dimensionedScalar& alphaMax                                      \
    ) const;                                                                   \
};                                                                             \
}                                                                              \
}                                                                              \
}

#endif

// ************************************************************************* //
