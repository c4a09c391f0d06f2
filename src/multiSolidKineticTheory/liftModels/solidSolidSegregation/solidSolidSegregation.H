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
    Foam::liftModels::solidSolidSegregation

Description
    Segregation and remixing forces between two granular phases in the dense
    regime, applied through the phase system's lift table (a force on phase
    1 of the pair, the opposite on phase 2; on the faces with faceMomentum):

        F_1 = - (f_1 - phi_1) grad(p)  -  C D grad(phi_1)  +  alpha p' grad(phi_1)

    1. Gravity-driven size segregation (kinetic sieving) by stress partition
       (Gray and Thornton 2005, Proc. R. Soc. A 461:1447; seed 001, eqs 13-19):
       phase 1 carries the share f_1 of the contact pressure p instead of
       its volume share phi_1 = alpha_1/(alpha_1 + alpha_2); f_1 from a
       run-time selected stressFractionModel. In a bed whose pressure
       gradient holds up its weight the small grains, with f_s < phi_s, are
       then pushed along gravity relative to the large ones, and the pair's
       drag K sets the percolation velocity
           phi_s (w_s - w) = (phi_s - f_s) phi_l |grad p| / K .
       (Gray and Thornton's interaction force sigma grad f cancels the
       term -p grad(f - phi) of -grad((f - phi) p), which is why the force
       is -(f - phi) grad p.)
    2. Shear-induced diffusive remixing (Utter and Behringer 2004, Phys.
       Rev. E 69:031308; Fan et al. 2014, J. Fluid Mech. 741:252):
           D = A gammaDot dbar^2 ,
       applied as the force whose drift K (u_1 - u_2) gives the fines' flux
       -D alpha grad(phi_1) relative to the pair's mean, with K = C phi_1
       phi_2 the pair's dense-regime exchange: C = K_visc/(phi_1 phi_2) of
       the pair's solidSolidEffectiveViscosity drag, which must be the
       pair's drag model.

    3. The solver's phase pressure made a mixture theory's. The solver
       applies the frictional pressure to phase k as pf'(alpha) grad(alpha_k)
       = pf' (phi_k grad(alpha) + alpha grad(phi_k)): besides phase k's share
       phi_k grad(pf) it pushes each phase down its own composition
       gradient with alpha pf', a composition diffusivity alpha pf'/K that
       in a dense bed (pf' ~ p_exp pf/(alphaMax - alpha)) exceeds the grains'
       shear-induced one by orders of magnitude and erases any segregation.
       The term alpha pf' grad(phi_1) on phase 1 (and its opposite on phase
       2) takes it back, so that with f = phi each phase carries phi_k
       grad(pf), the standard mixture theory the stress fractions depart from
       (Gray and Thornton 2005, whose interaction force likewise removes
       p grad(f)). p' is pf' plus, where the kinetic theory's pPrime takes
       the mixture's collisional part (collisionalPressure mixture), that
       part too: the composition-free part of every phase's pPrime
       (multiSolidKineticTheoryModel::mixturePressurePrime()).

    p is the mixture's contact pressure (frictional plus every phase's
    kinetic-collisional P_s), gammaDot and dbar the shear rate and the
    volume-weighted diameter of the pair's mean velocity, as in the drag.
    With pressureGradient weight, term 1 partitions the pair's weight
    instead, grad(p) -> alpha rho_b g (rho_b = phi_1 rho_1 + phi_2 rho_2):
    the lithostatic pressure of shallow-flow theory (Gray and Thornton
    2005), which holds the bed up wherever it is at rest or in steady
    shear. It differs from the contact pressure's gradient where something
    else holds the bed up: in the drums' flowing layer the contact pressure
    holds a small part of the weight (docs/segregation.md, "Why the heavy
    large grains form the core").

    With gate frictional, term 1 acts in proportion to the share of the
    contact pressure that enduring contacts carry:
        term 1 times pf/p   (0 where p = 0),
    pf the mixture's frictional pressure. Kinetic sieving is a mechanism of
    enduring contacts, and shallow-flow theory's partition assumes a dense,
    contact-bound flow (Gray and Thornton 2005; Savage and Lun 1988, J.
    Fluid Mech. 189:311). Below alphaMinFriction (pf = 0) the grains fly
    and collide: there the partition of the weight would lift the large
    grains out of the layer into the air, and the kinetic theory's own
    drivers are what remains. The gate has no coefficient: pf/p is 0
    below alphaMinFriction and tends to 1 towards packing. Where the
    model's flowing layer dilates towards alphaMinFriction, the collisions
    carry most of its pressure and this gate fades the partition there too.

    With gate packing, term 1 acts where the grains are packed to the
    model's onset of enduring contact, by the solids fraction alone:
        term 1 times min(1, max(0, (alpha - alpha_c/2)/(alpha_c/2))) ,
    alpha_c = alphaMinFriction: 1 wherever the frictional stress acts,
    falling linearly to 0 at half its onset (the half: a ramp, not a fit).

    Coefficients (the pair's entry in the lift table of phaseProperties):
        type            solidSolidSegregation;
        stressFraction  sizeRatioPower;  // or GrayThornton, volumeFraction
        kappa           1;               // sizeRatioPower's coefficient
        A               0.04;            // remixing; 0: none
        mixturePressure yes;             // term 3 (default yes)
        gammaDotSieve   0;               // term 1 times gammaDot^2/(gammaDot^2
                                         // + gammaDotSieve^2) (default 0)
        pressureGradient contact;        // or weight: what term 1 partitions
        gate            none;            // frictional: term 1 times pf/p;
                                         // packing: times the ramp in alpha
        writeFields     no;              // write f_1 and the force

    A = 0.04 is the order of the shear-induced self-diffusion coefficient
    D/(gammaDot d^2) measured by Utter and Behringer (2004) in a Couette cell
    (0.02 to 0.05 across the flowing layer; Fan et al. 2014 find about 0.04
    in DEM of heaps).

SourceFiles
    solidSolidSegregation.C

\*---------------------------------------------------------------------------*/

#ifndef liftModels_solidSolidSegregation_H
#define liftModels_solidSolidSegregation_H

#include "liftModel.H"
#include "stressFractionModel.H"
#include "Enum.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{
namespace liftModels
{

/*---------------------------------------------------------------------------*                   Class solidSolidSegregation Declaration
\*---------------------------------------------------------------------------*/

class solidSolidSegregation
:
    public liftModel
{
public:

    //- What term 1 partitions (pressureGradient)
    enum class partitionGradient { contact, weight };

    //- Where term 1 acts (gate)
    enum class sieveGate { none, frictional, packing };

    static const Enum<partitionGradient> partitionGradientNames;
    static const Enum<sieveGate> sieveGateNames;


private:

    // Private data

        //- The pair's stress partition
        autoPtr<stressFractionModel> stressFraction_;

        //- Remixing coefficient A of D = A gammaDot dbar^2
        const scalar A_;

        //- Shear rate below which the partition fades [1/s] (0: none)
        const scalar gammaDotSieve_;

        //- Take back the composition part of the solver's phase pressure
        const bool mixturePressure_;

        //- What term 1 partitions: the contact pressure or the pair's weight
        const partitionGradient gradient_;

        //- Where term 1 acts: everywhere, times pf/p, or times a ramp in
        //  the solids fraction
        const sieveGate gate_;

        //- Write f_1 and the force at the write times
        const bool writeFields_;


    // Private Member Functions

        //- The pair's share phi_1 of phase 1 and the force's two
        //  coefficients: minus the force is a1 grad(p) + a2 grad(phi_1)
        //  (with the weight partition, a1 carries alpha rho_b and grad(p) is g)
        void coefficients
        (
            tmp<volScalarField>& phi1,
            tmp<volScalarField>& p,
            tmp<volScalarField>& a1,
            tmp<volScalarField>& a2
        ) const;

        //- Term 1's gradient at the cells: grad(p), or g
        tmp<volVectorField> pressureGradient(const volScalarField& p) const;

        //- Term 1's gradient normal to the faces, times their area
        tmp<surfaceScalarField> pressureGradientf(const volScalarField& p) const;


public:

    //- Runtime type information
    TypeName("solidSolidSegregation");


    // Constructors

        //- Construct from a dictionary and a phase pair
        solidSolidSegregation
        (
            const dictionary& dict,
            const phasePair& pair
        );


    //- Destructor
    virtual ~solidSolidSegregation() = default;


    // Member Functions

        //- Not a lift-coefficient law: zero
        virtual tmp<volScalarField> Cl() const;

        //- Not used: fails if called
        virtual tmp<volVectorField> Fi() const;

        //- Minus the force on phase 1 [N/m3] (the phase system's sign)
        virtual tmp<volVectorField> F() const;

        //- The same on the faces, dotted with the face area vectors
        virtual tmp<surfaceScalarField> Ff() const;
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace liftModels
} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
