// `anvil check SCENE`: validates a scene and its meshes without running it, and that the
// run would fit the memory this process may use.
#include "anvil/scene/scene.hpp"
#include "commands.hpp"

#include <fmt/core.h>

#include <cstdio>
#include <memory>

namespace anvil::app {

void add_check_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("check", "Validate a scene and its meshes without running it");
  struct Args {
    std::string scene;
    double spacing_factor = 1.0;
    std::optional<double> memory_limit;
    bool low_memory = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("SCENE", args->scene, "Scene file (YAML)")->required();
  cmd->add_option("--spacing-factor", args->spacing_factor, "As for anvil run")->check(CLI::PositiveNumber);
  add_memory_limit_option(*cmd, args->memory_limit);
  add_low_memory_option(*cmd, args->low_memory);
  cmd->callback([args, &exit_code] {
    try {
      const scene::MeshReuse reuse;  // the estimate's samples and the scene read each mesh once
      scene::Overrides overrides{std::nullopt, args->spacing_factor};
      overrides.low_memory = args->low_memory;
      const run::MemoryBudget budget = memory_budget(args->memory_limit);
      // Before the particles are placed: a scene too large for the machine is refused
      // rather than let grow until the system runs out of memory.
      const run::Estimate e = run::estimate_scene(args->scene, overrides);
      if (!fits_memory(e, budget, args->spacing_factor)) {
        exit_code = exit_bad_input;
        return;
      }
      const scene::Scene s = scene::load_scene(args->scene, overrides);
      std::size_t particles = 0;
      for (const auto& b : s.config.bodies) particles += b.positions.size();
      fmt::print("{}: valid {}-D scene '{}', {} particles\n", args->scene, s.config.dimension, s.name, particles);
      for (const auto& line : s.reports) fmt::print("  {}\n", line);
      fmt::print("  memory: about {:.3g} MB at peak, {:.3g} GB available ({})\n", e.memory_bytes / 1e6,
                 budget.bytes / 1e9, budget.source);
      exit_code = exit_ok;
    } catch (const scene::InputError& e) {
      fmt::print(stderr, "{}\n", e.what());
      exit_code = exit_bad_input;
    }
  });
}

}  // namespace anvil::app
