// Boundary detection, eq (25) (boundary_detection.cpp): flags the particles the contact
// queries. Owns the colour ratio and the flags; with contact on, it reads the contact's
// penetration of the neighbours (a rigid feature narrower than the kernel).

#include "anvil/effects/effect.hpp"
#include "anvil/rules.hpp"
#include "anvil/scene/strict_yaml.hpp"

namespace anvil {

namespace {

template <int Dim>
class BoundaryModule final : public Effect<Dim> {
 public:
  BoundaryModule(StepState<Dim>& s, Particles<Dim>& p)
      : s_(s),
        fields_{p.fields.add("colour_ratio", p.owned, 1.0), p.fields.add("is_boundary", p.owned, char{0})} {}
  std::string name() const override { return "boundary"; }
  void connect(Particles<Dim>& p) override { penetration_ = p.fields.template find<double>("penetration"); }
  void add_outputs(Particles<Dim>& p) override {
    p.add_output("colour_ratio", fields_.colour_ratio);
    p.add_output("boundary", 1, [this](std::vector<double>& out) {
      const auto owned = static_cast<std::ptrdiff_t>(s_.p.owned);  // not the ghosts of a distributed run
      out.assign(fields_.is_boundary.begin(), fields_.is_boundary.begin() + owned);
    });
  }
  void add_stages(StagePlan<Dim>& plan) override {
    std::vector<std::string> reads{"m", "rho", "body"};
    if (penetration_) reads.push_back("penetration");
    // In the rates' pass over the pairs (stage `rates`), each particle's before its rates.
    plan.rates_boundary.emplace(BoundaryPart{s_.config.effects.boundary->threshold, fields_, penetration_});
    plan.join_rates_pass("boundary_detection", reads);
  }

 private:
  StepState<Dim>& s_;
  BoundaryFields fields_;
  const std::vector<double>* penetration_ = nullptr;
};

}  // namespace

template <int Dim>
std::unique_ptr<Effect<Dim>> make_boundary(StepState<Dim>& s, Particles<Dim>& p) {
  if (!s.config.effects.boundary) return nullptr;
  return std::make_unique<BoundaryModule<Dim>>(s, p);
}
template std::unique_ptr<Effect<2>> make_boundary<2>(StepState<2>&, Particles<2>&);
template std::unique_ptr<Effect<3>> make_boundary<3>(StepState<3>&, Particles<3>&);

void boundary_read(scene::MapReader& r, int, Effects& effects) {
  BoundaryDetection bd;
  bd.threshold = r.number("threshold", bd.threshold, {0.0, 1.0, true, true});
  effects.boundary = bd;
}

void boundary_rules(const SimulationConfig&, std::size_t, std::vector<ConfigProblem>&) {}

}  // namespace anvil
