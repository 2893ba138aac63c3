#pragma once
// An effect is one module: it declares, in its own files, its scene parameters (NAME.hpp:
// the struct; NAME.cpp: reading it from its section of the scene's `effects`), the
// per-particle fields it owns (registered in the particles' field registry when the module
// is built), the output fields it publishes, the stages it joins (each with its place in
// the step and the fields it reads from neighbours, which a halo exchange has to send), its
// part of the plain-kernel pair pass, what it adds to the energy ledger and what it carries
// across a checkpoint. The table in table.hpp lists the effects; effects.cpp builds from it
// the modules a configuration calls for. An effect that is off has no module, so it adds
// no stage, no field and no output.

#include "anvil/passes.hpp"
#include "anvil/solver.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace anvil {

template <int Dim>
struct Stage {
  StageInfo info;
  std::function<void()> run;
  double seconds = 0.0;  // accumulated while timing is on
};

// What the stages share: the configuration, the particles, the neighbour list, the kernel
// correction, the clock, and what the effects report for the step.
template <int Dim>
struct StepState {
  StepState(const SimulationConfig& c, Particles<Dim>& particles, NeighbourList<Dim>& list,
            CorrectionCoefficients<Dim>& correction)
      : config(c), p(particles), nl(list), rk(correction) {}
  const SimulationConfig& config;
  Particles<Dim>& p;
  NeighbourList<Dim>& nl;
  CorrectionCoefficients<Dim>& rk;
  double time = 0, dt = 0;
  std::int64_t steps = 0;
  // Reported by the effects at each evaluation, of all ranks' particles.
  std::vector<TargetReaction> reactions;
  double max_penetration = 0;
  double friction_power = 0;   // W, sum f_t . (v_i - v_surface)
  double plastic_work_step = 0;  // J, of the last committed return map
  // In a distributed run: sends the ghosts the named fields, for a stage that reads from
  // neighbours what an earlier pass of the same stage wrote (null in one process).
  std::function<void(const std::vector<std::string>&)> exchange;
};

// The powers the energy ledger integrates (solver.cpp), W.
struct Powers {
  double contact = 0, internal = 0, viscous = 0, friction = 0, body_force = 0;
};

inline bool is_plastic(const Material& m) { return !std::holds_alternative<ElasticStrength>(m.strength); }
inline bool any_plastic(const SimulationConfig& c) {
  for (const auto& m : c.materials)
    if (is_plastic(m)) return true;
  return false;
}
// The force as the adjoint of the corrected velocity gradient (momentum.cpp): the viscosity
// then joins that pass over the pairs, the energy equation runs in a pass of its own.
inline bool consistent_momentum(const SimulationConfig& c) {
  return c.effects.correction && c.effects.correction->consistent_momentum;
}

// What the modules add to the step: stages of their own, parts of the plain-kernel pair
// pass and of the rates' pass, and what the leapfrog carries for them.
template <int Dim>
struct StagePlan {
  std::vector<Stage<Dim>> stages;
  PlainPairTerms<Dim> pair;                  // the pass's terms (the solver turns the force on)
  std::vector<std::string> pair_parts;       // the parts the modules added to it, in order
  std::vector<std::string> pair_reads;       // the fields they read from neighbours
  // The parts the modules add to the rates' pass over the pairs (velocity_gradient.cpp), each
  // particle's run just before its velocity gradient, not in passes of their own: the kernel
  // correction's coefficients (its condition limit) and the boundary detection; their names,
  // in order, and the fields they read from neighbours.
  std::optional<double> rates_correction;
  std::optional<BoundaryPart> rates_boundary;
  std::vector<std::string> rates_parts;
  std::vector<std::string> rates_reads;
  const StepStart<Dim>* step_start = nullptr;  // the energy equation's start values
  const std::vector<typename Particles<Dim>::Vec>* drift_velocity = nullptr;  // XSPH's

  void add(StageInfo info, std::function<void()> run) {
    if (info.parts.empty()) info.parts = {info.name};
    stages.push_back({std::move(info), std::move(run), 0.0});
  }
  void join_rates_pass(std::string part, const std::vector<std::string>& reads) {
    rates_parts.push_back(std::move(part));
    rates_reads.insert(rates_reads.end(), reads.begin(), reads.end());
  }
  void join_pair_pass(std::string part, const std::vector<std::string>& reads) {
    pair_parts.push_back(std::move(part));
    pair_reads.insert(pair_reads.end(), reads.begin(), reads.end());
  }
};

template <int Dim>
class Effect {
 public:
  virtual ~Effect() = default;
  // The effect's name as the scene calls it (effects.<name>).
  virtual std::string name() const = 0;
  // Called once every module has registered its fields: a module that reads another
  // effect's field looks it up here, by name (null: that effect is off).
  virtual void connect(Particles<Dim>&) {}
  virtual void add_outputs(Particles<Dim>&) {}
  virtual void add_stages(StagePlan<Dim>& plan) = 0;
  // Adds to the powers of the energy ledger what this effect does on the particles that
  // the ledger does not see in the particle arrays (a body force's work).
  virtual void add_powers(Powers&) const {}
  // A condition of the last evaluation the run should warn about (Solver::warnings), or
  // empty: a module whose result is known to lose accuracy in a situation says so.
  virtual std::string warning() const { return {}; }
  // Bytes the module holds outside the field registry (Solver::memory_use).
  virtual std::vector<std::pair<std::string, std::size_t>> memory() const { return {}; }
  // What the module carries from one step to the next outside the field registry,
  // as checkpoint entries named "solver.*".
  virtual void save(output::CheckpointWriter&) const {}
  virtual void load(output::CheckpointReader&) {}
};

// The modules that the configuration calls for, each with its fields registered in `p`,
// in the modules' order (table.hpp).
template <int Dim>
std::vector<std::unique_ptr<Effect<Dim>>> make_effects(StepState<Dim>& state, Particles<Dim>& p);

}  // namespace anvil
