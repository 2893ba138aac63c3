// The kernel correction, eqs (5)-(8) (rk_correction.hpp): its coefficients give the corrected
// velocity gradient and continuity of eqs (19)-(20) (and, with momentum: consistent, the
// force). The coefficients are the solver's; this module has them computed in the core rate
// stage's pass, each particle's just before its rates (stage `rates`, part
// kernel_correction), and publishes where the correction fell back to the plain kernel.

#include "anvil/effects/effect.hpp"
#include "anvil/output/checkpoint_file.hpp"
#include "anvil/rules.hpp"
#include "anvil/scene/strict_yaml.hpp"

namespace anvil {

namespace {

template <int Dim>
class CorrectionModule final : public Effect<Dim> {
 public:
  explicit CorrectionModule(StepState<Dim>& s) : s_(s) {}
  std::string name() const override { return "correction"; }
  void add_outputs(Particles<Dim>& p) override {
    p.add_output("correction_fallback", 1, [this](std::vector<double>& out) {
      out.assign(s_.rk.fallback.begin(), s_.rk.fallback.end());
    });
  }
  void add_stages(StagePlan<Dim>& plan) override {
    plan.rates_correction = s_.config.effects.correction->max_condition;
    plan.join_rates_pass("kernel_correction", {"x", "m", "rho", "h"});
  }
  std::vector<std::pair<std::string, std::size_t>> memory() const override {
    return {{"kernel correction", s_.rk.bytes()}};
  }
  // The fallback flags are an output, so they carry across a restart; the coefficients are
  // recomputed every step. In a distributed run the solver gathers the flags with the
  // particle arrays (solver.cpp, write_distributed) under the same entry.
  void save(output::CheckpointWriter& out) const override { persist(out); }
  void load(output::CheckpointReader& in) override { persist(in); }

 private:
  template <class Archive>
  void persist(Archive& ar) const {
    auto& rk = const_cast<CorrectionCoefficients<Dim>&>(s_.rk);  // a writer only reads
    if (!s_.exchange) ar.fixed_array("solver.correction_fallback", rk.fallback);
    ar.value("solver.correction_fallbacks", rk.fallbacks);
  }
  StepState<Dim>& s_;
};

}  // namespace

template <int Dim>
std::unique_ptr<Effect<Dim>> make_correction(StepState<Dim>& s, Particles<Dim>&) {
  if (!s.config.effects.correction) return nullptr;
  return std::make_unique<CorrectionModule<Dim>>(s);
}
template std::unique_ptr<Effect<2>> make_correction<2>(StepState<2>&, Particles<2>&);
template std::unique_ptr<Effect<3>> make_correction<3>(StepState<3>&, Particles<3>&);

void correction_read(scene::MapReader& r, int, Effects& effects) {
  KernelCorrection kc;
  kc.max_condition = r.number("max_condition", kc.max_condition, {1.0, 1e16, true, false});
  kc.consistent_momentum = r.choice("momentum", {"plain", "consistent"}, "plain") == "consistent";
  effects.correction = kc;
}

void correction_rules(const SimulationConfig&, std::size_t, std::vector<ConfigProblem>&) {}

}  // namespace anvil
