// Penalty contact, eqs (22)-(27) (penalty_contact.cpp), on when the scene has targets. Owns
// the contact force and penetration, the broad phase's per-particle memory, the allowance of
// initial penetration and the friction traction (each with its option), and the broad
// phase's per-target travel; reports the reactions, the deepest penetration and the
// friction power. With boundary detection on, only boundary particles are queried.

#include "anvil/effects/effect.hpp"
#include "anvil/output/checkpoint_file.hpp"
#include "anvil/rules.hpp"
#include "anvil/scene/strict_yaml.hpp"

#include <fmt/format.h>

#include <limits>

namespace anvil {

namespace {

template <int Dim>
class ContactModule final : public Effect<Dim> {
  using Vec = typename Particles<Dim>::Vec;

 public:
  ContactModule(StepState<Dim>& s, Particles<Dim>& p)
      : s_(s),
        params_(*s.config.effects.contact),
        fields_{p.fields.add("contact_force", p.owned, Vec::Zero().eval()),
                p.fields.add("penetration", p.owned, 0.0),
                // Never queried: the first evaluation queries every particle.
                p.fields.add("contact_clearance", p.owned, -std::numeric_limits<double>::infinity()),
                p.fields.add("x_at_contact_query", p.owned, Vec::Zero().eval()),
                p.fields.add("travel_at_contact_query", p.owned, 0.0)} {
    if (params_.allow_initial_penetration) fields_.allowance = &p.fields.add("contact_allowance", p.owned, -1.0);
    if (params_.friction) fields_.friction_traction = &p.fields.add("friction_traction", p.owned, Vec::Zero().eval());
    if (params_.spread) {
      spread_scratch_.share = &p.fields.add("contact_spread_share", p.owned, Vec::Zero().eval());
      spread_scratch_.total = &p.fields.add("contact_spread_total", p.owned, 0.0);
      spread_scratch_.exchange = s.exchange;
    }
  }
  std::string name() const override { return "contact"; }
  void connect(Particles<Dim>& p) override { is_boundary_ = p.fields.template find<char>("is_boundary"); }
  void add_outputs(Particles<Dim>& p) override {
    p.add_output("contact_force", fields_.force);
    p.add_output("penetration", fields_.penetration);
    if (fields_.allowance) p.add_output("allowed_penetration", *fields_.allowance);
    if (fields_.friction_traction) p.add_output("friction_traction", *fields_.friction_traction);
  }
  void add_stages(StagePlan<Dim>& plan) override {
    plan.add({"penalty_contact", {}, Place::contact, true, {}}, [this] {
      // Evaluated at the end of the step, t^{n+1} (the time advances after the stages; the
      // evaluation at the start runs with dt = 0), with the velocity v^{n+1/2}.
      ContactOutcome o = penalty_contact(s_.p, fields_, is_boundary_, s_.config.targets, s_.config.materials,
                                         params_, s_.time + s_.dt, s_.dt, broad_);
      s_.reactions = std::move(o.reactions);
      s_.max_penetration = o.max_penetration;
      s_.friction_power = o.friction_power;
      if (params_.spread)
        spread_overlaps_ = spread_contact_forces(s_.p, s_.nl, consistent_momentum(s_.config) ? &s_.rk : nullptr,
                                                 fields_.force, spread_scratch_);
    });
  }
  std::string warning() const override {
    if (spread_overlaps_ == 0) return {};
    return fmt::format(
        "contact.spread: {} particles lie under two contacts that face each other (a part thinner than about "
        "4 smoothing lengths between them), where the spread counts each contact's share twice and the contact "
        "force comes out too large; refine the spacing (about 6 particles across the thickness) or use "
        "spread: none",
        spread_overlaps_);
  }
  void save(output::CheckpointWriter& out) const override { const_cast<ContactModule*>(this)->persist(out); }
  void load(output::CheckpointReader& in) override { persist(in); }

 private:
  template <class Archive>
  void persist(Archive& ar) {
    ar.array("solver.contact.travel", broad_.travel);
    ar.value("solver.contact.last_time", broad_.last_time);
    ar.value("solver.contact.queries", broad_.queries);
  }
  StepState<Dim>& s_;
  const PenaltyContact& params_;
  ContactFields<Dim> fields_;
  const std::vector<char>* is_boundary_ = nullptr;
  ContactBroadPhase broad_;
  ContactSpreadScratch<Dim> spread_scratch_;
  std::size_t spread_overlaps_ = 0;  // of the last evaluation
};

}  // namespace

template <int Dim>
std::unique_ptr<Effect<Dim>> make_contact(StepState<Dim>& s, Particles<Dim>& p) {
  if (!s.config.effects.contact || s.config.targets.empty()) return nullptr;
  return std::make_unique<ContactModule<Dim>>(s, p);
}
template std::unique_ptr<Effect<2>> make_contact<2>(StepState<2>&, Particles<2>&);
template std::unique_ptr<Effect<3>> make_contact<3>(StepState<3>&, Particles<3>&);

void contact_read(scene::MapReader& r, int, Effects& effects) {
  PenaltyContact pc;
  pc.rate_factor = r.number("rate_factor", pc.rate_factor, scene::Range::non_negative());
  pc.depth_factor = r.number("depth_factor", pc.depth_factor, scene::Range::positive());
  pc.allow_initial_penetration = r.choice("initial_penetration", {"allow", "penalise"}, "allow") == "allow";
  pc.spread = r.choice("spread", {"none", "kernel"}, "none") == "kernel";
  if (auto f = r.switch_section("friction")) {
    Friction fr{};
    fr.coefficient = f->number("coefficient", scene::Range::non_negative());
    fr.tangential_stiffness = f->number("tangential_stiffness", 1.0, scene::Range::positive());
    f->finish();
    pc.friction = fr;
  }
  effects.contact = pc;
}

void contact_rules(const SimulationConfig& c, std::size_t targets, std::vector<ConfigProblem>& problems) {
  if (c.effects.contact && targets == 0)
    problems.push_back({"effects.contact", "contact is on but the scene has no targets: add one under targets"});
  if (!c.effects.contact && targets > 0)
    problems.push_back({"effects.contact",
                        "the scene has targets but contact is off, so they would do nothing: turn on effects.contact"});
}

}  // namespace anvil
