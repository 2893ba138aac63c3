#pragma once
// The per-particle passes the step is built from, one source file each, named after what
// it computes. Every pass loops over the owned particles [0, p.owned) and gathers from their
// neighbours (full lists), writing only to particle i: no atomics, and a later halo of ghost
// particles changes no physics. Passes taking a kernel policy `K` (PlainKernel or
// CorrectedKernel, rk_correction.hpp) are compiled for both; the choice is made once.

#include "anvil/config.hpp"
#include "anvil/neighbour_search.hpp"
#include "anvil/particles.hpp"
#include "anvil/rk_correction.hpp"
#include "anvil/solver.hpp"

#include <vector>

namespace anvil {

// velocity_gradient.cpp, one pair loop: L (corrected: eq (20)), strain rate (L + L^T)/2,
// spin (L - L^T)/2, and eq (1) (corrected: eq (19)), drho_i/dt = sum_j m_j (v_i - v_j) . grad W_ij.
template <int Dim, class K>
void velocity_gradient_and_continuity(Particles<Dim>& p, const K& kernel);

// pressure.cpp: p and the bulk sound speed from each body's equation of state.
template <int Dim>
void update_pressure(Particles<Dim>& p, const std::vector<Material>& materials);

// stress_rate.cpp: the Jaumann rate of the deviatoric stress (plane strain carries S_zz).
template <int Dim>
void stress_rate(Particles<Dim>& p, const std::vector<Material>& materials);

// pair_forces.cpp: the plain-kernel pair terms of the step's end in one pass over the pairs,
// any of: eq (2)'s internal force (momentum.cpp), the viscosity's Pi_ij and its heating
// (artificial_viscosity.cpp; the heating goes to de too when viscous_heating_to_energy) and
// eq (3)'s pair work (energy_equation.cpp). momentum(), artificial_viscosity() and
// energy_equation() are this with one part on; the solver runs the parts that are on together.
struct PlainPairTerms {
  bool momentum = false;
  const ArtificialViscosity* viscosity = nullptr;  // off when null
  bool viscous_heating_to_energy = false;
  bool energy_equation = false;
};
template <int Dim>
void plain_pair_terms(Particles<Dim>& p, const NeighbourList<Dim>& nl, const PlainPairTerms& terms);

// momentum.cpp, eq (2) without Pi: the internal force with the plain kernel.
template <int Dim>
void momentum(Particles<Dim>& p, const NeighbourList<Dim>& nl);
// With correction.momentum: consistent, the adjoint of the corrected velocity gradient.
template <int Dim>
void momentum_consistent(Particles<Dim>& p, const NeighbourList<Dim>& nl,
                         const CorrectionCoefficients<Dim>& rk);

// artificial_viscosity.cpp: the Pi_ij terms of eqs (2) and (3). Adds to a; the heating
// (1/2 sum_j m_j Pi_ij v_ij . grad W_ij) goes to viscous_heating and, with the energy
// equation on, to de.
template <int Dim>
void artificial_viscosity(Particles<Dim>& p, const NeighbourList<Dim>& nl,
                          const ArtificialViscosity& params, bool energy_equation);

// artificial_stress.cpp: Monaghan's (2000) anti-tensile-instability term, with W(dx, h) of
// each particle's initial spacing as the reference.
template <int Dim>
void artificial_stress(Particles<Dim>& p, const NeighbourList<Dim>& nl,
                       const ArtificialStress& params, KernelType kernel);

// energy_equation.cpp, eq (3) without Pi: de_i/dt from pressure work and S:epsdot / rho.
template <int Dim>
void energy_equation(Particles<Dim>& p, const NeighbourList<Dim>& nl);
// With correction.momentum: consistent, de_i/dt = sigma_i : L_i / rho_i (the corrected L).
template <int Dim>
void energy_equation_consistent(Particles<Dim>& p);

// boundary_detection.cpp, eq (25): colour sum over the plain kernel.
template <int Dim>
void detect_boundary(Particles<Dim>& p, const NeighbourList<Dim>& nl, double threshold);

// penalty_contact.cpp, eqs (22)-(27), with optional regularised Coulomb friction.
struct ContactOutcome {
  std::vector<TargetReaction> reactions;
  double max_penetration = 0;
  double friction_power = 0;  // sum f_t . (v_i - v_surface), W
};
// What the contact remembers between evaluations to skip the queries that cannot find a
// contact (with the particle arrays contact_clearance, x_at_contact_query and
// travel_at_contact_query): per target, a bound on how far any point of it has moved since
// the first evaluation (the sum over evaluations of the largest displacement of its bounding
// box's corners), and the time of the last evaluation. A restart restores both.
struct ContactBroadPhase {
  std::vector<double> travel;
  double last_time = 0;
  std::size_t queries = 0;  // closest-point queries in the last evaluation (diagnostics)
};
template <int Dim>
ContactOutcome penalty_contact(Particles<Dim>& p, const std::vector<Target>& targets,
                               const std::vector<Material>& materials,
                               const PenaltyContact& params, double time, double dt,
                               ContactBroadPhase& broad);

// xsph.cpp: the XSPH velocity correction used when particles drift.
template <int Dim>
void xsph(Particles<Dim>& p, const NeighbourList<Dim>& nl, const Xsph& params);

// plasticity.cpp: the return map of each body's strength model. With `commit`, the plastic
// strain and its rate are updated and the plastic work of the step is returned; without, the
// predicted stress is only brought back to the yield surface. `heating`: the flow stress
// reads the temperature field (else the material's initial temperature).
template <int Dim>
double return_map(Particles<Dim>& p, const std::vector<Material>& materials, double dt,
                  bool commit, bool heating);

// heating.cpp: the Taylor-Quinney temperature rise of the committed plastic increment.
template <int Dim>
void heat_from_plastic_work(Particles<Dim>& p, const std::vector<Material>& materials, double dt);

// time_step.cpp: the largest stable step: CFL on h / (c_L + |v|), c_L the longitudinal wave
// speed, and with contact the bound of the penalty spring and dashpot of eq (24).
template <int Dim>
double stable_time_step(const Particles<Dim>& p, const std::vector<Material>& materials,
                        double cfl, const PenaltyContact* contact);

// integrator.cpp: the staggered leapfrog (kick-drift, advance rho, S and e, ... kick).
template <int Dim>
void kick_drift(Particles<Dim>& p, double dt);
template <int Dim>
void advance_state(Particles<Dim>& p, double dt);
template <int Dim>
void kick(Particles<Dim>& p, double dt);

}  // namespace anvil
