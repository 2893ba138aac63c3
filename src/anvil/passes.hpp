#pragma once
// The per-particle passes the step is built from, one source file each, named after what
// it computes. A pass of an effect is handed the arrays that effect's module owns (its
// fields struct below, registered in the particles' field registry by the module,
// effects/); an array of another effect that it may read comes as a pointer, null when that
// effect is off. Every pass loops over the owned particles [0, p.owned) and gathers from their
// neighbours (full lists), writing only to particle i: no atomics, and a later halo of ghost
// particles changes no physics. Passes taking a kernel policy `K` (PlainKernel or
// CorrectedKernel, rk_correction.hpp) are compiled for both; the choice is made once.

#include "anvil/config.hpp"
#include "anvil/neighbour_search.hpp"
#include "anvil/particles.hpp"
#include "anvil/rk_correction.hpp"
#include "anvil/solver.hpp"

#include <functional>
#include <string>
#include <vector>

namespace anvil {

// boundary_detection.cpp (boundary_particle.hpp), eq (25): colour sum over the plain kernel;
// with contact on, a neighbour that penetrated a target (penetration, null without contact)
// marks i too. In a pass of its own (detect_boundary), or carried by the rates' pass.
struct BoundaryFields {
  std::vector<double>& colour_ratio;
  std::vector<char>& is_boundary;
};
struct BoundaryPart {
  double threshold;
  BoundaryFields out;
  const std::vector<double>* penetration;
};

// velocity_gradient.cpp, one pair loop: L (corrected: eq (20)) and eq (1) (corrected:
// eq (19)), drho_i/dt = sum_j m_j (v_i - v_j) . grad W_ij; with `boundary`, each particle's
// boundary detection in the same pass, the bits of detect_boundary().
template <int Dim, class K>
void velocity_gradient_and_continuity(Particles<Dim>& p, const K& kernel, const BoundaryPart* boundary = nullptr);
// The same with the corrected kernel, each particle's correction coefficients (eqs (5)-(8),
// into rk) computed in the same pass just before its rates: the result of
// compute_kernel_correction() and then the pass above, bit for bit.
template <int Dim>
void kernel_correction_and_rates(Particles<Dim>& p, const NeighbourList<Dim>& nl, double max_condition,
                                 CorrectionCoefficients<Dim>& rk, const BoundaryPart* boundary = nullptr);

// pressure.cpp: p and the bulk sound speed from each body's equation of state.
template <int Dim>
void update_pressure(Particles<Dim>& p, const std::vector<Material>& materials);

// stress_rate.cpp: the Jaumann rate of the deviatoric stress (plane strain carries S_zz).
template <int Dim>
void stress_rate(Particles<Dim>& p, const std::vector<Material>& materials);

// pair_forces.cpp: the plain-kernel pair terms of the step's end in one pass over the pairs,
// any of: eq (2)'s internal force (momentum.cpp), the viscosity's Pi_ij and its heating
// (viscosity_lanes.hpp; the heating goes to de too when viscous_heating_to_energy) and
// eq (3)'s pair work (energy_equation.cpp), and with the force XSPH's velocity correction
// (xsph.cpp; its sum in the scalar pass's order, so the same bits). The modules of the
// viscosity, the energy equation and XSPH join the pass (effects/); the solver runs the parts
// that are on together.
template <int Dim>
struct PlainPairTerms {
  bool momentum = false;
  const ArtificialViscosity* viscosity = nullptr;  // off when null
  std::vector<double>* viscous_heating = nullptr;  // with the viscosity: its heating per mass
  bool viscous_heating_to_energy = false;
  // With the energy equation: the step's start values it takes the mean stress from.
  const std::vector<double>* rho_start = nullptr;
  const std::vector<typename Particles<Dim>::Mat>* sigma_start = nullptr;
  bool energy_equation() const { return sigma_start != nullptr; }
  // With XSPH (and the force): its parameters and the correction it writes.
  const Xsph* xsph = nullptr;
  std::vector<typename Particles<Dim>::Vec>* xsph_velocity = nullptr;
};
template <int Dim>
void plain_pair_terms(Particles<Dim>& p, const NeighbourList<Dim>& nl, const PlainPairTerms<Dim>& terms);

// momentum.cpp, with correction.momentum: consistent, the internal force as the adjoint of
// the corrected velocity gradient. (The plain-kernel force is a part of plain_pair_terms.)
// The viscosity's terms of `joined` (its other parts must be off) run in the same pass.
template <int Dim>
void momentum_consistent(Particles<Dim>& p, const NeighbourList<Dim>& nl, const CorrectionCoefficients<Dim>& rk,
                         const PlainPairTerms<Dim>& joined = {});

// artificial_stress.cpp: Monaghan's (2000) anti-tensile-instability term, with W(dx, h) of
// each particle's initial spacing as the reference; R holds each particle's R_i.
template <int Dim>
void artificial_stress(Particles<Dim>& p, const NeighbourList<Dim>& nl,
                       const ArtificialStress& params, KernelType kernel,
                       std::vector<typename Particles<Dim>::Mat>& R);

// The energy equation's values at the step's start (integrator.cpp): e^n, rho^n, sigma^n.
template <int Dim>
struct StepStart {
  std::vector<double>& e;
  std::vector<double>& rho;
  std::vector<typename Particles<Dim>::Mat>& sigma;
};

// energy_equation.cpp, with correction.momentum: consistent: de_i/dt = sigma_i : L_i / rho_i
// (the corrected L), the step's mean stress. (The plain form is a part of plain_pair_terms.)
template <int Dim>
void energy_equation_consistent(Particles<Dim>& p, const StepStart<Dim>& start);

template <int Dim>
void detect_boundary(Particles<Dim>& p, const NeighbourList<Dim>& nl, const BoundaryPart& part);

// penalty_contact.cpp, eqs (22)-(27), with optional regularised Coulomb friction. The
// outcome is of all ranks' particles (a distributed run's ranks all call it), its sums exact
// (exact_sum.hpp): the same bits for any thread and rank count.
struct ContactOutcome {
  std::vector<TargetReaction> reactions;
  double max_penetration = 0;
  double friction_power = 0;  // sum f_t . (v_i - v_surface), W
};
// What the contact remembers between evaluations to skip the queries that cannot find a
// contact (with the arrays clearance, x_at_query and travel_at_query of ContactFields): per
// target, a bound on how far any point of it has moved since the first evaluation (the sum
// over evaluations of the largest displacement of its bounding box's corners), and the time
// of the last evaluation. A restart restores both.
struct ContactBroadPhase {
  std::vector<double> travel;
  double last_time = 0;
  std::size_t queries = 0;  // closest-point queries in the last evaluation (diagnostics)
};
// The contact's arrays. allowance (initial_penetration: allow; -1 until the particle's first
// evaluation) and friction_traction (with friction) are null when their option is off.
// clearance: at the particle's last query, the smallest signed distance to a target (or a
// lower bound of it); x_at_query: where the particle was; travel_at_query: the targets'
// accumulated travel then.
template <int Dim>
struct ContactFields {
  using Vec = typename Particles<Dim>::Vec;
  std::vector<Vec>& force;
  std::vector<double>& penetration;  // eq (26)
  std::vector<double>& clearance;
  std::vector<Vec>& x_at_query;
  std::vector<double>& travel_at_query;
  std::vector<double>* allowance = nullptr;
  std::vector<Vec>* friction_traction = nullptr;
};
// is_boundary: boundary detection's flags (null when it is off: every particle is queried).
template <int Dim>
ContactOutcome penalty_contact(Particles<Dim>& p, ContactFields<Dim> fields,
                               const std::vector<char>* is_boundary,
                               const std::vector<Target>& targets,
                               const std::vector<Material>& materials,
                               const PenaltyContact& params, double time, double dt,
                               ContactBroadPhase& broad);

// contact_spread.cpp (contact.spread: kernel): each contact particle's force shared out over
// the particles within its kernel in proportion to their share of the body's surface along
// its normal. rk: the correction's coefficients with the consistent force, null with the
// plain one. The scratch arrays are kept between calls; `share` and `total` are particle
// fields (the module registers them as contact_spread_share and contact_spread_total),
// because the passes read them from neighbours. `exchange`, in a distributed run, sends
// the ghosts the named fields (the contact force, then the shares, then the totals) between
// the passes; null in one process.
template <int Dim>
struct ContactSpreadScratch {
  std::vector<char> need;
  std::vector<typename Particles<Dim>::Vec> spread;
  std::vector<typename Particles<Dim>::Vec>* share = nullptr;
  std::vector<double>* total = nullptr;
  std::function<void(const std::vector<std::string>&)> exchange;
};
// Returns how many particles took shares from contacts facing each other (normals more than
// 120 degrees apart): a part thinner than about 4h between two contacts, where the layers the
// two surfaces cut overlap and each one's force is shared out as if the whole share were its.
template <int Dim>
std::size_t spread_contact_forces(Particles<Dim>& p, const NeighbourList<Dim>& nl,
                                  const CorrectionCoefficients<Dim>* rk,
                                  std::vector<typename Particles<Dim>::Vec>& force,
                                  ContactSpreadScratch<Dim>& scratch);

// xsph.cpp: the XSPH velocity correction used when particles drift.
template <int Dim>
void xsph(Particles<Dim>& p, const NeighbourList<Dim>& nl, const Xsph& params,
          std::vector<typename Particles<Dim>::Vec>& xsph_velocity);

// plasticity.cpp: the return map of each body's strength model; updates the plastic strain
// and its rate and returns the plastic work of the step. With heating on, the flow stress
// reads `temperature` (null: the material's initial temperature).
struct PlasticFields {
  std::vector<double>& strain;
  std::vector<double>& strain_rate;
};
template <int Dim>
double return_map(Particles<Dim>& p, const std::vector<Material>& materials, double dt,
                  PlasticFields plastic, const std::vector<double>* temperature);

// heating.cpp: the Taylor-Quinney temperature rise of the plastic increment just committed.
template <int Dim>
void heat_from_plastic_work(Particles<Dim>& p, const std::vector<Material>& materials, double dt,
                            const PlasticFields& plastic, std::vector<double>& temperature);

// time_step.cpp: the largest stable step: CFL on h / (c_L + |v|), c_L the longitudinal wave
// speed, and with contact the bound of the penalty spring and dashpot of eq (24).
// `mass_scale` (mass scaling's factor s_i on each particle's inertia; null: 1) slows the
// waves to c_L / sqrt(s_i) and the penalty oscillator to omega / sqrt(s_i).
template <int Dim>
double stable_time_step(const Particles<Dim>& p, const std::vector<Material>& materials,
                        double cfl, const PenaltyContact* contact,
                        const std::vector<double>* mass_scale = nullptr);

// The penalty spring and dashpot of eq (24) on particle i as an oscillator of its mass:
// omega^2 = k / m_i, zeta = d / (2 m_i omega). Its explicit central-difference limit is
// dt < 2 / omega (sqrt(1 + zeta^2) - zeta).
struct PenaltyOscillator {
  double omega, zeta;
};
template <int Dim>
PenaltyOscillator penalty_oscillator(const Particles<Dim>& p, std::size_t i, double youngs_modulus,
                                     const PenaltyContact& contact);

// integrator.cpp: the staggered leapfrog (kick-drift, advance rho, S and e, ... kick). The
// drift adds the XSPH correction (null when XSPH is off); with the energy equation
// (`start` non-null) e is advanced and the step's start values are kept.
template <int Dim>
void kick_drift(Particles<Dim>& p, double dt, const std::vector<typename Particles<Dim>::Vec>* xsph_velocity);
template <int Dim>
void advance_state(Particles<Dim>& p, double dt, const StepStart<Dim>* start);
template <int Dim>
void kick(Particles<Dim>& p, double dt, const StepStart<Dim>* start);

}  // namespace anvil
