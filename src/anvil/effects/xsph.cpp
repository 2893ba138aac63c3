// XSPH (xsph.cpp): the velocity correction the next drift adds (integrator.cpp). Owns it.
// With the plain-kernel force it joins that pass over the pairs (pair_forces.cpp, the same
// bits): v, m and rho do not change between the force and the drift velocity's place; with
// the consistent force it runs in a pass of its own.

#include "anvil/effects/effect.hpp"
#include "anvil/rules.hpp"
#include "anvil/scene/strict_yaml.hpp"

namespace anvil {

namespace {

template <int Dim>
class XsphModule final : public Effect<Dim> {
 public:
  XsphModule(StepState<Dim>& s, Particles<Dim>& p)
      : s_(s),
        params_(*s.config.effects.xsph),
        velocity_(p.fields.add("xsph_velocity", p.owned, Particles<Dim>::Vec::Zero().eval())) {}
  std::string name() const override { return "xsph"; }
  void add_stages(StagePlan<Dim>& plan) override {
    plan.drift_velocity = &velocity_;
    if (!consistent_momentum(s_.config)) {
      plan.pair.xsph = &params_;
      plan.pair.xsph_velocity = &velocity_;
      plan.join_pair_pass("xsph", {"v", "m", "rho"});
      return;
    }
    plan.add({"xsph", {}, Place::drift_velocity, true, {"v", "m", "rho"}},
             [this] { xsph(s_.p, s_.nl, params_, velocity_); });
  }

 private:
  StepState<Dim>& s_;
  const Xsph& params_;
  std::vector<typename Particles<Dim>::Vec>& velocity_;
};

}  // namespace

template <int Dim>
std::unique_ptr<Effect<Dim>> make_xsph(StepState<Dim>& s, Particles<Dim>& p) {
  if (!s.config.effects.xsph) return nullptr;
  return std::make_unique<XsphModule<Dim>>(s, p);
}
template std::unique_ptr<Effect<2>> make_xsph<2>(StepState<2>&, Particles<2>&);
template std::unique_ptr<Effect<3>> make_xsph<3>(StepState<3>&, Particles<3>&);

void xsph_read(scene::MapReader& r, int, Effects& effects) {
  Xsph x;
  x.epsilon = r.number("epsilon", x.epsilon, {0.0, 1.0});
  effects.xsph = x;
}

void xsph_rules(const SimulationConfig&, std::size_t, std::vector<ConfigProblem>&) {}

}  // namespace anvil
