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
    Foam::dragModels::solidSolidSyamlal

Description
    Momentum exchange between two granular phases l and s (Syamlal 1987, as
    in Fluent's and MFiX's multi-solid models):

        K_ls = 3 (1 + e_ls) (pi/2 + C_fr pi^2/8) alpha_s rho_s alpha_l rho_l
               (d_l + d_s)^2 g0_ls |U_l - U_s|
             / (2 pi (rho_l d_l^3 + rho_s d_s^3))

    The denominator has each phase's own density; a public implementation has
    rho_l twice, which makes the exchange asymmetric in l and s.

    e_ls and g0_ls come from the phases' multiSolidKineticTheory models (the
    pair restitution and the mixture radial distribution), so the exchange
    and the particle pressure see the same mixture. The phase system applies
    K_ls to both phases as an equal and opposite, implicit exchange: give the
    pair as segregated, "(small and large)", with a blending method that
    gives it full weight (none with the gas as continuous phase).

    Optionally, the hindrance term of Gera, Syamlal and O'Brien (2004, Int.
    J. Multiphase Flow 30:419) for packed regions, where the collisional
    exchange alone lets the phases slide through each other:

        K_ls += C_hind p_f

    with p_f the mixture's frictional pressure (of the total solids
    fraction, whose shares are the phases' pf) and C_hind [s/m2] a
    coefficient (MFiX's SEGREGATION_SLOPE_COEFFICIENT). In the drum's packed bed without it the
    1000 um phase of a 175 + 1000 um mixture turned at 0.73 of the drum's
    speed, the 175 um phase at 0.95 (coarse mesh; README, "Relative motion
    of the solids in the packed bed").

    Coefficients:
        Cfr     0;      // friction coefficient between the two solids [-]
        Chind   0;      // hindrance coefficient [s/m2] (optional, default 0)

SourceFiles
    solidSolidSyamlal.C

\*---------------------------------------------------------------------------*/

#ifndef solidSolidSyamlal_H
#define solidSolidSyamlal_H

#include "dragModel.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{

class phasePair;

namespace dragModels
{

/*---------------------------------------------------------------------------*\
                      Class solidSolidSyamlal Declaration
\*---------------------------------------------------------------------------*/

class solidSolidSyamlal
:
    public dragModel
{
    // Private data

        //- Friction coefficient between the particles of the two phases
        const dimensionedScalar Cfr_;

        //- Hindrance coefficient of the packed mixture (Gera et al. 2004)
        const dimensionedScalar Chind_;


public:

    //- Runtime type information
    TypeName("solidSolidSyamlal");


    // Constructors

        //- Construct from a dictionary and a phase pair
        solidSolidSyamlal
        (
            const dictionary& dict,
            const phasePair& pair,
            const bool registerObject
        );


    //- Destructor
    virtual ~solidSolidSyamlal() = default;


    // Member Functions

        //- Not a drag-coefficient law: fails if called
        virtual tmp<volScalarField> CdRe() const;

        //- The momentum exchange coefficient K_ls [kg/m3/s]
        virtual tmp<volScalarField> K() const;

        //- The momentum exchange coefficient on the faces
        virtual tmp<surfaceScalarField> Kf() const;
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace dragModels
} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
