#pragma once
// Watches a run for numerical failure: a NaN or infinity in any field, a density out of its
// band, or a time step that has collapsed. It stops the run with a diagnosis before a bad
// state reaches an output file, so the last frame on disk is the last good one.

#include "anvil/solver.hpp"

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace anvil::run {

class NumericalFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct GuardSettings {
  int every_steps = 10;  // the state is checked every this many steps (and before each frame)
  // rho/rho0 outside [low, high] is a failure. No metal under impact reaches 5x its reference
  // density (Mie-Gruneisen with s = 1.49 is singular near 3x); below 0.2x the continuity
  // equation has lost the particle's neighbourhood.
  double density_low = 0.2;
  double density_high = 5.0;
  // A step below this fraction of the first one has collapsed: the run would never end.
  double min_dt_fraction = 1e-4;
};

class StabilityGuard {
 public:
  StabilityGuard(const SimulationConfig& config, double first_dt, GuardSettings settings = {});
  bool due(std::int64_t step) const { return step % settings_.every_steps == 0; }
  // Throws NumericalFailure naming the quantity, the particle, its body and where it is.
  void check(const Solver& solver) const;

 private:
  // The first failure among this rank's particles, in the one-process order (field by
  // field, each field's test of finiteness before its density band, particles by id): its
  // place in that order and its message.
  struct Failure {
    std::uint64_t order;
    std::string what;
  };
  std::optional<Failure> first_failure(const Solver& solver) const;
  std::string message(const Solver& solver, const std::string& what) const;

  const SimulationConfig& config_;
  double first_dt_;
  GuardSettings settings_;
  std::vector<double> reference_density_;  // per body
};

}  // namespace anvil::run
