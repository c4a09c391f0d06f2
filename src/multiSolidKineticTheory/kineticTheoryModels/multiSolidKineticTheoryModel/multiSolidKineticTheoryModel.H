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
    Foam::RASModels::multiSolidKineticTheoryModel

Description
    Kinetic theory of granular flow for one granular phase of a mixture of
    granular phases in reactingMultiphaseEulerFoam. Every granular phase
    selects this model; together they form the mixture.

    Continuous phase: named by "continuousPhase" in the coefficients. Every
    other phase of the system is a granular phase and must select this model
    too; its instance is found in the registry (turbulenceProperties.<phase>).

    Closures (reference study, seeds/003, eq numbers there):
    - radial distribution g0_ij on the total solids fraction alpha_s with one
      packing limit alphaMax: run-time selected (mixtureRadialModel);
    - collisional pressure, eq 7,
          P_s = alpha_s rho_s Theta_s
              + sum_n 2 (d_ns/d_s)^3 (1 + e_ns) g0_ns alpha_n alpha_s rho_s Theta_s
      with d_ns = (d_n + d_s)/2 and e_ns = (e_n + e_s)/2;
    - bulk viscosity, eq 8, with g0_ss;
    - shear viscosity: Gidaspow (1994) with g0_ss. The study's eq 9 prints the
      collisional term with alpha_s^2 but the kinetic term without the alpha_s
      that makes it a phase-weighted viscosity; the form here is Gidaspow's as
      in Fluent and v1912 (the study's eq 9 times alpha_s in its kinetic part);
    - conductivity of granular energy: Gidaspow (1994) with g0_ss;
    - dissipation, eq 15, with its dilatation term (switch
      "dilatationDissipation", default on; v1912 omits it);
    - exchange with the continuous phase: eq 18, Phi = -3 K_gs Theta, and the
      Gidaspow production 0.25 K_gs^2 d |U_g - U_s|^2/(alpha rho sqrt(pi Theta))
      (eq 19 is its Stokes-drag form), with K_gs the phase system's drag
      coefficient (registered field Kd.<pair>);
    - frictional stress on alpha_s, shared by alpha_s-fraction: run-time
      selected (mixtureFrictionalStressModel).
      Its viscosity takes the frictional pressure (frictionPressure
      frictional, default) or the frictional plus the kinetic-collisional
      pressure (total; Schneiderbauer et al. 2012), so that a dilating
      flowing layer, whose load the collisions carry, keeps its friction.
      The phase pressure in the momentum equations is the same either way.
      frictionStress sets each phase's share of the frictional shear stress.
      phase (default): nu_s = mu(I_s) p_s/(rho_s gammaDot), p_s = phi_s pf
      (+ P_s with total), I_s on the phase's own diameter; the solver's
      stress alpha_s rho_s nu_s 2D is then alpha phi_s^2 mu p, so a phase
      carries a share phi_s^2/sum phi_n^2 of the mixture's shear stress, and
      the finer phase (lower I) a lower friction coefficient: per unit
      volume the phases resist shear unequally and slip along the flow.
      mixture: nu_s = mu(I) p/(rho_s gammaDot), p the mixture's pressure
      (pf, or pf + sum P_n with total), I on the volume-mean diameter
      dbar = sum alpha_n d_n/alpha_s,tot (Tripathi and Khakhar 2011, Phys.
      Fluids 23:113302: a binary mixture's mu(I) collapses on the
      single-size curve with the local volume-mean diameter); the stress
      alpha_s mu(I) p is the phase's volume share of the mixture's, which
      with one granular phase is v1912's alpha mu pf.

    Particle pressure in the momentum equations. reactingMultiphaseEulerFoam
    applies the phase pressure as pPrime_s grad(alpha_s) on the faces. pPrime_s
    here is the derivative of P_s (plus its frictional share) along a change of
    alpha_s at fixed composition:
        pPrime_s = rho_s Theta_s [1 + 4 sum_n c_ns alpha_n g0_ns
                                    + 2 alpha_s,tot sum_n c_ns alpha_n g0'_ns]
                 + pf'(alpha_s,tot),            c_ns = (d_ns/d_s)^3 (1 + e_ns)
    For a bed of uniform composition this gives grad(P_s) exactly, and the
    frictional forces of all phases add up to grad(pf); with one granular
    phase it is v1912's Lun pressure derivative.
    collisionalPressure mixture replaces each phase's collisional part by
    the mixture's, sum_n phi_n pPrime_n,coll (phi_n = alpha_n/alpha_s,tot),
    so that phase s receives phi_s grad(sum_n P_n) plus a composition
    diffusion, as with the frictional part. Why: eq 7's cross term weights
    the small phase by (d_ns/d_s)^3 (38 for 175 um among 1000 um grains):
    per unit volume the fines carry far more of the collisional pressure
    than the large grains, and its gradient drives them out of a flowing
    layer towards the free surface, against kinetic sieving. With mixture,
    the share of the contact pressure is left to the segregation closure
    (liftModels/solidSolidSegregation). The mixture's part applies where
    the grains form a bed: its weight w rises linearly from 0 at a total
    solids fraction alphaMixturePressure0 (default 0.05) to 1 at
    alphaMixturePressure1 (default 0.1), the phase's own taking the rest,
        pPrime_s,coll = w sum_n phi_n pPrime_n,coll + (1 - w) pPrime_s,coll;
    in the dilute spray
    an algebraic (equilibrium) Theta can reach its cap in one phase, and
    the mixture's part spread it to the other (the equilibrium-Theta hard
    cases at a fixed step diverged). Default: phase (eq 7 as it is).
    pressureWork mixture makes the granular temperature equation's
    pressure work agree with that force (under collisionalPressure phase
    the force, and so the work, is the phase's own):
    phase s's compression work is that of its share of the mixture's
    collisional pressure where the mixture's part applies,
        -[w phi_s sum_n P_n + (1 - w) P_s] div(U_s),
    instead of eq 14's -P_s div(U_s). Why: under collisionalPressure
    mixture the fines' momentum no longer feels eq 7's cross term, yet
    their granular temperature still gained its work, (d_ns/d_s)^3 times
    the large grains': a compression that the force does not resist heats
    the fines without bound (the size scene's Theta ran away at the study's
    fixed 1e-3 s step; docs/speed_error.md). The part of the other solids'
    pressure is explicit. Default: phase (eq 14 as it is).

    Coefficients (kineticTheoryCoeffs / multiSolidKineticTheoryCoeffs):
        continuousPhase     air;     // required
        equilibrium         off;     // algebraic Theta if on
        e                   0.9;     // restitution of like particles
        alphaMax            0.62;    // same for every granular phase
        alphaMinFriction    0.35;    // same for every granular phase
        residualAlpha       1e-4;
        maxNut              1000;    // default
        frictionPressure    frictional; // default; or total
        frictionStress      phase;   // default; or mixture
        collisionalPressure phase;   // default; or mixture (pPrime)
        pressureWork        phase;   // default; or mixture (Theta eqn)
        alphaMixturePressure0 0.05;  // default; mixture's weight 0 below
        alphaMixturePressure1 0.1;   // default; mixture's weight 1 above
        writeFields         off;     // default; on: pPrime.<phase>,
                                     // pressureWork.<phase> written
        dilatationDissipation on;    // default
        radialModel         MaAhmadi;
        frictionalStressModel JohnsonJacksonSchaeffer;

    Changes from v1912's reactingTwoPhaseEulerFoam kineticTheoryModel:
    the continuous phase is named instead of twoPhaseSystem::otherPhase(); the
    drag coefficient comes from the phase system's Kd.<pair> field instead of
    twoPhaseSystem::Kd(); radial distribution, pressure, its derivative and
    friction see every granular phase (above); viscosity, conductivity and
    granular pressure are the Gidaspow/Lun forms only (the scenes need no
    others), written in place; the dilatation term of the dissipation is
    added; the frictional viscosity may act on the total pressure
    (frictionPressure total), which v1912 has not. The pressure derivatives'
    collisional parts, the mixture's pPrime part and the contact pressure are
    kept between calls while the fields they are made of are unchanged
    (cachePressurePrime, default on): every solid's pPrime and the solid
    pairs' drag and lift models ask for them each corrector, and under
    collisionalPressure mixture each solid's pPrime needs every solid's
    collisional derivative. The fields are unchanged when the eventNo of
    every solid's alpha, Theta and P_s is (OpenFOAM stamps a field at every
    modification; the solids' density is constant, rhoConst); off, every
    call recomputes, to the same bits.

SourceFiles
    multiSolidKineticTheoryModel.C

\*---------------------------------------------------------------------------*/

#ifndef multiSolidKineticTheoryModel_H
#define multiSolidKineticTheoryModel_H

#include "RASModel.H"
#include "eddyViscosity.H"
#include "phaseCompressibleTurbulenceModel.H"
#include "EddyDiffusivity.H"
#include "phaseModel.H"
#include "UPtrList.H"
#include "mixtureRadialModel.H"
#include "mixtureFrictionalStressModel.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{
namespace RASModels
{

/*---------------------------------------------------------------------------*\
                 Class multiSolidKineticTheoryModel Declaration
\*---------------------------------------------------------------------------*/

class multiSolidKineticTheoryModel
:
    public eddyViscosity
    <
        RASModel<EddyDiffusivity<phaseCompressibleTurbulenceModel>>
    >
{
    // Private data

        //- The granular phase of this model
        const phaseModel& phase_;

        //- Name of the continuous (gas) phase
        word continuousPhaseName_;

        // Sub-models

            autoPtr<multiSolidKineticTheoryModels::mixtureRadialModel>
                radialModel_;

            autoPtr<multiSolidKineticTheoryModels::mixtureFrictionalStressModel>
                frictionalStressModel_;

        // Kinetic theory model coefficients

            //- Use the algebraic equilibrium granular temperature
            Switch equilibrium_;

            //- Include the dilatation term of the dissipation (study eq 15)
            Switch dilatationDissipation_;

            //- Coefficient of restitution of like particles
            dimensionedScalar e_;

            //- Packing limit, shared by all granular phases
            dimensionedScalar alphaMax_;

            //- Total solids fraction where friction starts
            dimensionedScalar alphaMinFriction_;

            //- Residual phase fraction
            dimensionedScalar residualAlpha_;

            //- Upper limit of the kinetic viscosity
            dimensionedScalar maxNut_;

            //- The frictional viscosity acts on pf + P_s instead of pf
            bool totalFrictionPressure_;

            //- The frictional viscosity from the mixture's pressure and
            //  mean diameter (frictionStress mixture) instead of the
            //  phase's pressure share and own diameter (phase)
            bool mixtureFrictionStress_;

            //- pPrime's collisional part is the mixture's (collisionalPressure
            //  mixture) instead of the phase's own (phase)
            bool mixtureCollisionalPressure_;

            //- The granular temperature's pressure work from the phase's
            //  share of the mixture's collisional pressure (pressureWork
            //  mixture) instead of its own (phase)
            bool mixturePressureWork_;

            //- Total solids fractions where the mixture's collisional part
            //  starts (weight 0) and takes over (weight 1)
            scalar alphaMixturePressure0_;
            scalar alphaMixturePressure1_;

            //- Read the two-word choice keyword (default off): whether it
            //  is on; a fatal error naming it for any other word
            static bool readChoice
            (
                const dictionary& dict,
                const word& keyword,
                const word& off,
                const word& on
            );

            //- Read frictionPressure (frictional or total), frictionStress
            //  collisionalPressure and pressureWork (phase or mixture), and
            //  the mixture weight's ramp (0 <= alphaMixturePressure0 <
            //  alphaMixturePressure1 <= alphaMax)
            void readChoices(const dictionary& dict);

            //- Write pPrime.<phase> and pressureWork.<phase> at write times
            //  (writeFields, default off)
            Switch writeFields_;

        // Caches of the pressure derivatives and the contact pressure

            //- Keep them between calls (cachePressurePrime, default on)
            Switch cachePressurePrime_;

            //- A cached field and the fields' stamp when it was filled
            struct pressureCache
            {
                autoPtr<volScalarField> field;
                labelList stamp;
            };

            mutable pressureCache collisionalPPrime_;
            mutable pressureCache mixturePPrime_;
            mutable pressureCache contactPressure_;

            //- The eventNo of every solid's alpha, Theta and P_s
            labelList fieldStamp() const;

            //- A copy of the cache, refilled by compute when its stamp is old
            tmp<volScalarField> cached
            (
                pressureCache& cache,
                const word& name,
                tmp<volScalarField>
                    (multiSolidKineticTheoryModel::*compute)() const
            ) const;

            //- The uncached forms
            tmp<volScalarField> calcCollisionalPressurePrime() const;
            tmp<volScalarField> calcMixturePressurePrime() const;
            tmp<volScalarField> calcContactPressure() const;

            //- d P_s/d alpha_s of this phase's collisional pressure, eq 7,
            //  along a change of alpha_s at fixed composition
            tmp<volScalarField> collisionalPressurePrime() const;

            //- Weight of the mixture's collisional part in pPrime under
            //  collisionalPressure mixture: 0 below a solids fraction of
            //  alphaMixturePressure0, 1 above alphaMixturePressure1, linear
            //  between
            tmp<volScalarField> mixtureWeight() const;

        // Kinetic theory model fields

            //- Granular temperature [m2/s2]
            volScalarField Theta_;

            //- Bulk viscosity, alpha-weighted [m2/s]
            volScalarField lambda_;

            //- Radial distribution at contact of like particles g0_ss
            volScalarField gs0_;

            //- Conductivity of granular energy [kg/m/s]
            volScalarField kappa_;

            //- Frictional viscosity [m2/s]
            volScalarField nuFric_;

            //- Collisional (kinetic) pressure of the phase, eq 7 [Pa]
            volScalarField Ps_;

            //- Frictional pressure share of the phase [Pa]
            volScalarField pf_;


    // Private Member Functions

        void correctNut()
        {}

        //- The model of another granular phase, with a clear error if absent
        const multiSolidKineticTheoryModel& solidModel
        (
            const phaseModel& phase
        ) const;

        //- The shared settings must agree across the granular phases
        void checkConsistent
        (
            const UPtrList<const multiSolidKineticTheoryModel>& solids
        ) const;

        //- Coefficient of pair n in the pressure: (d_ns/d_s)^3 (1 + e_ns)
        tmp<volScalarField> pressurePairCoeff
        (
            const multiSolidKineticTheoryModel& other
        ) const;

        //- Pressure coefficient P_s/Theta_s of eq 7 [kg/m3]
        tmp<volScalarField> granularPressureCoeff
        (
            const UPtrList<const multiSolidKineticTheoryModel>& solids
        ) const;

        //- Gidaspow shear viscosity, alpha-weighted [m2/s]
        tmp<volScalarField> kineticViscosity
        (
            const volScalarField& alpha,
            const volScalarField& da
        ) const;

        //- Gidaspow conductivity of granular energy [kg/m/s]
        tmp<volScalarField> conductivity
        (
            const volScalarField& alpha,
            const volScalarField& da
        ) const;

        //- Drag coefficient with the continuous phase [kg/m3/s]
        const volScalarField& continuousDrag() const;


public:

    //- Runtime type information
    TypeName("multiSolidKineticTheory");


    // Constructors

        //- Construct from components
        multiSolidKineticTheoryModel
        (
            const volScalarField& alpha,
            const volScalarField& rho,
            const volVectorField& U,
            const surfaceScalarField& alphaRhoPhi,
            const surfaceScalarField& phi,
            const phaseModel& transport,
            const word& propertiesName = turbulenceModel::propertiesName,
            const word& type = typeName
        );

        //- No copy construct
        multiSolidKineticTheoryModel
        (
            const multiSolidKineticTheoryModel&
        ) = delete;

        //- No copy assignment
        void operator=(const multiSolidKineticTheoryModel&) = delete;


    //- Destructor
    virtual ~multiSolidKineticTheoryModel() = default;


    // Member Functions

        // Mixture, shared with the other granular phases and the solid-solid
        // drag

            //- The granular phase
            const phaseModel& phase() const
            {
                return phase_;
            }

            //- The solids fraction where the frictional stress starts
            const dimensionedScalar& alphaMinFriction() const
            {
                return alphaMinFriction_;
            }

            //- Granular temperature
            const volScalarField& Theta() const
            {
                return Theta_;
            }

            //- The mixture's frictional pressure, from the current solids
            //  fractions (its share by fraction is each phase's pf)
            tmp<volScalarField> frictionalPressure() const;

            //- d pf / d alpha_s of the mixture's frictional pressure, from
            //  the current solids fractions
            tmp<volScalarField> frictionalPressurePrime() const;

            //- The composition-free part of every phase's pPrime: pf' plus,
            //  with collisionalPressure mixture, the mixture's collisional
            //  part (the coefficient of the composition diffusion that the
            //  solver's pPrime grad(alpha_s) carries)
            tmp<volScalarField> mixturePressurePrime() const;

            //- Collisional (kinetic) pressure of this phase, eq 7, from its
            //  last correct()
            const volScalarField& Ps() const
            {
                return Ps_;
            }

            //- The mixture's contact pressure: the frictional pressure plus
            //  every granular phase's P_s (the pressure the dense-regime
            //  drag and the segregation force of the solid pairs act with)
            tmp<volScalarField> contactPressure() const;

            //- The model of a granular phase, found in the registry, with a
            //  clear error naming the phase where it selects another model
            static const multiSolidKineticTheoryModel& lookup
            (
                const phaseModel& phase,
                const word& caller
            );

            //- Restitution of like particles
            const dimensionedScalar& e() const
            {
                return e_;
            }

            //- Pair restitution e_ns = (e_n + e_s)/2
            dimensionedScalar ePair
            (
                const multiSolidKineticTheoryModel& other
            ) const;

            //- The models of all granular phases, in phase-system order
            UPtrList<const multiSolidKineticTheoryModel> solids() const;

            //- Total solids fraction sum_k max(alpha_k, 0)
            tmp<volScalarField> alphas() const;

            //- sum_k max(alpha_k, 0)/d_k [1/m]
            tmp<volScalarField> xi() const;

            //- Radial distribution at contact with another granular phase
            tmp<volScalarField> g0
            (
                const multiSolidKineticTheoryModel& other
            ) const;

            //- The same, given the mixture's alphas() and xi()
            //  (computed once by a caller that needs every pair)
            tmp<volScalarField> g0
            (
                const multiSolidKineticTheoryModel& other,
                const volScalarField& alphasTot,
                const volScalarField& xiTot
            ) const;

            //- d g0 / d alpha_s at fixed composition, given alphas() and xi()
            tmp<volScalarField> g0prime
            (
                const multiSolidKineticTheoryModel& other,
                const volScalarField& alphasTot,
                const volScalarField& xiTot
            ) const;


        // Turbulence-model interface

            //- Re-read model coefficients if they have changed
            virtual bool read();

            //- Return the effective viscosity
            virtual tmp<volScalarField> nuEff() const
            {
                return this->nut();
            }

            //- Return the effective viscosity on patch
            virtual tmp<scalarField> nuEff(const label patchi) const
            {
                return this->nut(patchi);
            }

            //- Not defined for kinetic theory
            virtual tmp<volScalarField> k() const;

            //- Not defined for kinetic theory
            virtual tmp<volScalarField> epsilon() const;

            //- Return the Reynolds stress tensor
            virtual tmp<volSymmTensorField> R() const;

            //- Return the phase-pressure' (derivative of phase-pressure w.r.t.
            //  phase-fraction at fixed composition)
            virtual tmp<volScalarField> pPrime() const;

            //- Return the face-phase-pressure'
            virtual tmp<surfaceScalarField> pPrimef() const;

            //- Return the effective stress tensor
            virtual tmp<volSymmTensorField> devRhoReff() const;

            //- Return the source term for the momentum equation
            virtual tmp<fvVectorMatrix> divDevRhoReff(volVectorField& U) const;

            //- Solve the granular temperature and update the viscosities
            virtual void correct();
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace RASModels
} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
