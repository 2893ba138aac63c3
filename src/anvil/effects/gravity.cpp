// Gravity: a uniform body force, a_i += g on every particle, after the other forces of the
// step's end (effects.gravity.acceleration). It owns no field; the energy ledger counts its
// power sum m_i g . v_i as the work of the body forces (EnergyBalance::body_force_work), so
// the balance holds for a falling body.

#include "anvil/effects/effect.hpp"
#include "anvil/exact_sum.hpp"
#include "anvil/parallel/comm.hpp"
#include "anvil/rules.hpp"
#include "anvil/scene/strict_yaml.hpp"

namespace anvil {

namespace {

template <int Dim>
class GravityModule final : public Effect<Dim> {
  using Vec = typename Particles<Dim>::Vec;

 public:
  explicit GravityModule(StepState<Dim>& s) : s_(s), g_(s.config.effects.gravity->acceleration.template head<Dim>()) {}
  std::string name() const override { return "gravity"; }
  void add_stages(StagePlan<Dim>& plan) override {
    plan.add({"gravity", {}, Place::forces, true, {}}, [this] {
      Particles<Dim>& p = s_.p;
#pragma omp parallel for schedule(static) if (threaded(p.owned))
      for (std::size_t i = 0; i < p.owned; ++i) p.a[i] += g_;
    });
  }
  void add_powers(Powers& powers) const override {
    const Particles<Dim>& p = s_.p;
    ExactSum power;  // over all ranks, in any order the same bits (exact_sum.hpp)
#pragma omp parallel for schedule(static) reduction(exact : power) if (threaded(p.owned))
    for (std::size_t i = 0; i < p.owned; ++i) power.add(p.m[i] * g_.dot(p.v[i]));
    power.add_over_ranks(parallel::world());
    powers.body_force += power.value();
  }

 private:
  StepState<Dim>& s_;
  Vec g_;
};

}  // namespace

template <int Dim>
std::unique_ptr<Effect<Dim>> make_gravity(StepState<Dim>& s, Particles<Dim>&) {
  if (!s.config.effects.gravity) return nullptr;
  return std::make_unique<GravityModule<Dim>>(s);
}
template std::unique_ptr<Effect<2>> make_gravity<2>(StepState<2>&, Particles<2>&);
template std::unique_ptr<Effect<3>> make_gravity<3>(StepState<3>&, Particles<3>&);

// An acceleration, not a length: the scene's `units` do not scale it.
void gravity_read(scene::MapReader& r, int dimension, Effects& effects) {
  Gravity g;
  g.acceleration = r.vector("acceleration", dimension);
  effects.gravity = g;
}

void gravity_rules(const SimulationConfig& c, std::size_t, std::vector<ConfigProblem>& problems) {
  if (c.effects.gravity && c.dimension == 2 && c.effects.gravity->acceleration.z() != 0.0)
    problems.push_back({"effects.gravity.acceleration", "a 2-D scene's gravity lies in the x-y plane: give 2 components"});
}

}  // namespace anvil
