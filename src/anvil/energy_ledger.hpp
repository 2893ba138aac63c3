#pragma once
// The energy ledger of a solver. All energies are integrated from t = 0 by the trapezoidal
// rule on the powers at the step ends, the same rule the leapfrog applies to the kinetic
// energy, so the balance
//   kinetic + internal - E_0 - contact_work - friction_work - body_force_work = 0
// holds up to the physics' own inconsistencies and O(dt^2). With the energy equation,
// internal = sum m e (eq (3): elastic, viscous and plastic heat); without it, internal is the
// work of the internal forces, -integral sum m v.(a - f_contact/m - g). contact_work is the
// work of the contact forces on the bodies except the friction part, friction_work
// = integral sum f_t.(v - v_surface), body_force_work = integral sum m g.v. balance_error is
// relative to the largest of E_0, the current total and the external work, so a body at
// rest pushed by a moving target still has a meaningful scale.

#include "anvil/effects/effect.hpp"
#include "anvil/exact_sum.hpp"
#include "anvil/parallel/comm.hpp"
#include "anvil/solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

namespace anvil {

template <int Dim>
class EnergyLedger {
 public:
  // `contact_force`, `viscous_heating` and `mass_scale`: the contact's, the viscosity's and
  // mass scaling's fields (null when off; with mass scaling the kinetic energy and the work
  // of the forces are those of the inertia m s); `internal_from_e`: with the energy equation.
  // `body_forces`: some module adds a body force (its work is then reported).
  // In a distributed run every sum is over all ranks' particles (`comm`).
  EnergyLedger(const Particles<Dim>& p, const std::vector<std::unique_ptr<Effect<Dim>>>& modules,
               bool internal_from_e, bool body_forces, const parallel::Comm& comm)
      : p_(p),
        comm_(comm),
        modules_(modules),
        contact_force_(p.fields.template find<typename Particles<Dim>::Vec>("contact_force")),
        viscous_heating_(p.fields.template find<double>("viscous_heating")),
        mass_scale_(p.fields.template find<double>("mass_scale")),
        internal_from_e_(internal_from_e),
        body_forces_(body_forces) {}

  void start(double friction_power) {
    energy_ = {};
    if (body_forces_) energy_.body_force_work = 0.0;
    energy_.kinetic = kinetic();
    energy_.internal = internal_from_e_ ? internal_from_e() : 0.0;
    initial_total_ = energy_.kinetic + energy_.internal;
    last_ = powers(friction_power);
  }

  void update(double dt, double friction_power, double plastic_work_step) {
    const Powers now = powers(friction_power);
    const double half = 0.5 * dt;
    contact_work_total_ += half * (last_.contact + now.contact);
    energy_.friction_work += half * (last_.friction + now.friction);
    energy_.contact_work = contact_work_total_ - energy_.friction_work;
    energy_.viscous_dissipation += half * (last_.viscous + now.viscous);
    body_force_work_ += half * (last_.body_force + now.body_force);
    if (body_forces_) energy_.body_force_work = body_force_work_;
    energy_.plastic_work += plastic_work_step;
    internal_work_ += half * (last_.internal + now.internal);
    last_ = now;
    energy_.kinetic = kinetic();
    energy_.internal = internal_from_e_ ? internal_from_e() : internal_work_;
    const double total = energy_.kinetic + energy_.internal;
    const double external = contact_work_total_ + body_force_work_;
    const double scale = std::max({initial_total_, std::abs(total), std::abs(external),
                                   std::numeric_limits<double>::min()});
    energy_.balance_error = std::abs(total - initial_total_ - external) / scale;
  }

  const EnergyBalance& energy() const { return energy_; }

  template <class Archive>
  void persist(Archive& ar) {
    const std::pair<const char*, double*> ledger[] = {
        {"kinetic", &energy_.kinetic},
        {"internal", &energy_.internal},
        {"plastic_work", &energy_.plastic_work},
        {"viscous_dissipation", &energy_.viscous_dissipation},
        {"contact_work", &energy_.contact_work},
        {"friction_work", &energy_.friction_work},
        {"body_force_work", &body_force_work_},
        {"balance_error", &energy_.balance_error},
        {"initial_total", &initial_total_},
        {"contact_work_total", &contact_work_total_},
        {"internal_work", &internal_work_},
        {"last_contact_power", &last_.contact},
        {"last_internal_power", &last_.internal},
        {"last_viscous_power", &last_.viscous},
        {"last_friction_power", &last_.friction},
        {"last_body_force_power", &last_.body_force}};
    for (const auto& [name, v] : ledger) ar.value(fmt::format("solver.energy.{}", name), *v);
    if (body_forces_) energy_.body_force_work = body_force_work_;
  }

 private:
  // The sums over the particles are exact (exact_sum.hpp) and over all ranks: the same bits
  // for any thread and rank count. `friction_power` and the modules' powers are so already.
  Powers powers(double friction_power) const {
    const auto& p = p_;
    ExactSum contact, accel, viscous;
    const auto* force = contact_force_;
    const auto* heating = viscous_heating_;
    const auto* scale = mass_scale_;
#pragma omp parallel for schedule(static) reduction(exact : contact, accel, viscous) if (threaded(p.owned))
    for (std::size_t i = 0; i < p.owned; ++i) {
      accel.add((scale ? p.m[i] * (*scale)[i] : p.m[i]) * p.v[i].dot(p.a[i]));
      if (force) contact.add((*force)[i].dot(p.v[i]));
      if (heating) viscous.add(p.m[i] * (*heating)[i]);
    }
    for (auto* s : {&contact, &accel, &viscous}) s->add_over_ranks(comm_);
    Powers out{.contact = contact.value(), .viscous = viscous.value(), .friction = friction_power};
    for (const auto& m : modules_) m->add_powers(out);
    out.internal = -(accel.value() - out.contact - out.body_force);
    return out;
  }

  double kinetic() const {
    ExactSum k;
    const auto* scale = mass_scale_;
#pragma omp parallel for schedule(static) reduction(exact : k) if (threaded(p_.owned))
    for (std::size_t i = 0; i < p_.owned; ++i)
      k.add(0.5 * (scale ? p_.m[i] * (*scale)[i] : p_.m[i]) * p_.v[i].squaredNorm());
    k.add_over_ranks(comm_);
    return k.value();
  }
  double internal_from_e() const {
    ExactSum u;
#pragma omp parallel for schedule(static) reduction(exact : u) if (threaded(p_.owned))
    for (std::size_t i = 0; i < p_.owned; ++i) u.add(p_.m[i] * p_.e[i]);
    u.add_over_ranks(comm_);
    return u.value();
  }

  const Particles<Dim>& p_;
  const parallel::Comm& comm_;
  const std::vector<std::unique_ptr<Effect<Dim>>>& modules_;
  const std::vector<typename Particles<Dim>::Vec>* contact_force_;
  const std::vector<double>* viscous_heating_;
  const std::vector<double>* mass_scale_;
  bool internal_from_e_;
  bool body_forces_;
  EnergyBalance energy_;
  double initial_total_ = 0, contact_work_total_ = 0, internal_work_ = 0, body_force_work_ = 0;
  Powers last_;
};

}  // namespace anvil
