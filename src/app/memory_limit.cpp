// --memory-limit and the memory check that check, estimate and run make before loading a scene.
#include "anvil/parallel/comm.hpp"
#include "commands.hpp"

#include <fmt/core.h>

#include <cstdio>
#include <string>

namespace anvil::app {

void add_memory_limit_option(CLI::App& cmd, std::optional<double>& limit) {
  cmd.add_option("--memory-limit", limit,
                 "Memory the run may use, e.g. 8G or 512M, instead of what the machine has available "
                 "(MemAvailable, a cgroup's limit)")
      ->transform(CLI::AsSizeValue(true))
      ->check(CLI::Validator(
          [](const std::string& bytes) {
            return std::stod(bytes) > 0 ? std::string() : std::string("must be more than 0 bytes, e.g. 8G");
          },
          "SIZE > 0"));
}

void add_low_memory_option(CLI::App& cmd, bool& low_memory) {
  cmd.add_flag("--low-memory", low_memory,
               "Evaluate the neighbour pairs' kernel in each pass instead of storing it: the same results "
               "with about a third of the memory in 3-D and half in 2-D, for 10-30 % more time per step");
}

run::MemoryBudget memory_budget(const std::optional<double>& limit) {
  if (limit) return {*limit, "--memory-limit"};
  return run::available_memory();
}

bool fits_memory(const run::Estimate& estimate, const run::MemoryBudget& budget, double spacing_factor) {
  const auto refusal = run::memory_refusal(estimate, budget, spacing_factor);
  if (refusal && parallel::world().root()) fmt::print(stderr, "{}\n", *refusal);
  return !refusal;
}

}  // namespace anvil::app
