// Artificial viscosity (artificial_viscosity.hpp): joins the pass over the pairs of the force,
// the plain-kernel one or the consistent one (viscosity_lanes.hpp). Owns its heating per unit
// mass, which the energy ledger integrates as the viscous dissipation.

#include "anvil/effects/effect.hpp"
#include "anvil/rules.hpp"
#include "anvil/scene/strict_yaml.hpp"

#include <cmath>

namespace anvil {

namespace {

template <int Dim>
class ViscosityModule final : public Effect<Dim> {
 public:
  ViscosityModule(StepState<Dim>& s, Particles<Dim>& p)
      : s_(s), params_(*s.config.effects.viscosity), heating_(p.fields.add("viscous_heating", p.owned, 0.0)) {}
  std::string name() const override { return "viscosity"; }
  void add_stages(StagePlan<Dim>& plan) override {
    const bool energy = s_.config.effects.energy.has_value();
    // Pi_ij reads x, v, h, c and rho of j; the switch, the velocity gradient of j (its strain
    // rate and spin).
    std::vector<std::string> reads{"x", "v", "h", "c", "rho", "m"};
    if (params_.compression_switch) reads.push_back("L");
    plan.pair.viscosity = &params_;
    plan.pair.viscous_heating = &heating_;
    plan.pair.viscous_heating_to_energy = energy;
    plan.join_pair_pass("artificial_viscosity", reads);
  }

 private:
  StepState<Dim>& s_;
  const ArtificialViscosity& params_;
  std::vector<double>& heating_;
};

}  // namespace

template <int Dim>
std::unique_ptr<Effect<Dim>> make_viscosity(StepState<Dim>& s, Particles<Dim>& p) {
  if (!s.config.effects.viscosity) return nullptr;
  return std::make_unique<ViscosityModule<Dim>>(s, p);
}
template std::unique_ptr<Effect<2>> make_viscosity<2>(StepState<2>&, Particles<2>&);
template std::unique_ptr<Effect<3>> make_viscosity<3>(StepState<3>&, Particles<3>&);

void viscosity_read(scene::MapReader& r, int, Effects& effects) {
  ArtificialViscosity av;
  av.alpha = r.number("alpha", av.alpha, scene::Range::non_negative());
  av.beta = r.number("beta", av.beta, scene::Range::non_negative());
  const double eta = r.number("eta", std::sqrt(av.eta_squared), scene::Range::positive());
  av.eta_squared = eta * eta;
  av.compression_switch = r.choice("switch", {"none", "compression"}, "none") == "compression";
  effects.viscosity = av;
}

void viscosity_rules(const SimulationConfig&, std::size_t, std::vector<ConfigProblem>&) {}

}  // namespace anvil
