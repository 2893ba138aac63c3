// `anvil estimate SCENE`: what a run will cost, from the scene's shapes and a short
// calibration on samples of it.
#include "anvil/run/estimate.hpp"
#include "anvil/scene/scene.hpp"
#include "commands.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <memory>

namespace anvil::app {

void add_estimate_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "estimate", "Predict particles, steps, memory, output and wall time of a scene without running it");
  struct Args {
    std::string scene;
    int threads = 0;
    int ranks = 1;
    double spacing_factor = 1.0;
    double calibration = 0.5;
    bool json = false;
    std::string out;
    std::optional<double> memory_limit;
    bool low_memory = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("SCENE", args->scene, "Scene file (YAML)")->required();
  cmd->add_option("--threads", args->threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_option("--ranks", args->ranks,
                  "MPI ranks of the run (each with --threads): particles, ghosts, memory and time per rank")
      ->check(CLI::Range(1, 1 << 20));
  cmd->add_option("--spacing-factor", args->spacing_factor, "As for anvil run")->check(CLI::PositiveNumber);
  cmd->add_option("--calibration", args->calibration, "Wall seconds of timed steps on the sample (default 0.5)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--json", args->json, "Print one JSON object instead of a table");
  cmd->add_option("--out", args->out,
                  "Folder the run will write to: the cost of a frame is measured there, in a "
                  "temporary subfolder (default: the system's temporary folder)");
  add_memory_limit_option(*cmd, args->memory_limit);
  add_low_memory_option(*cmd, args->low_memory);
  cmd->callback([args, &exit_code] {
    if (args->threads > 0) omp_set_num_threads(args->threads);
    const run::MemoryBudget budget = memory_budget(args->memory_limit);
    run::Estimate e;
    try {
      const scene::MeshReuse reuse;  // the samples read each mesh once
      scene::Overrides overrides{std::nullopt, args->spacing_factor};
      overrides.low_memory = args->low_memory;
      e = run::estimate_scene(args->scene, overrides, run::EstimateOptions{args->calibration, args->out});
    } catch (const scene::InputError& err) {
      fmt::print(stderr, "{}\n", err.what());
      exit_code = exit_bad_input;
      return;
    }
    if (args->json) {
      const nlohmann::json j = {{"scene", e.scene_name},
                                {"particles", e.particles},
                                {"sample_particles", e.sample_particles},
                                {"sample_spacing_factor", e.sample_spacing_factor},
                                {"neighbours_per_particle", e.neighbours_per_particle},
                                {"first_dt", e.first_dt},
                                {"steps", e.steps},
                                {"steps_without_mass_scaling", e.steps_without_mass_scaling},
                                {"memory_bytes", e.memory_bytes},
                                {"memory_bytes_per_particle", e.memory_per_particle},
                                {"memory_available_bytes", budget.bytes},
                                {"memory_bytes_low_memory", run::low_memory_bytes(e)},
                                {"low_memory", args->low_memory},
                                {"calibration_steps", e.calibration_steps},
                                {"seconds_per_step", e.seconds_per_step},
                                {"setup_seconds", e.setup_seconds},
                                {"frames", e.frames},
                                {"seconds_per_frame", e.seconds_per_frame},
                                {"frame_bytes", e.frame_bytes},
                                {"output_bytes", e.output_bytes},
                                {"output_bytes_uncompressed", e.output_bytes_uncompressed},
                                {"predicted_wall_seconds", e.predicted_wall_seconds}};
      nlohmann::json out = j;
      if (args->ranks > 1) {
        const run::RankEstimate r = run::estimate_ranks(e, args->ranks);
        out["ranks"] = {{"ranks", r.ranks},
                        {"particles_per_rank", r.particles_per_rank},
                        {"ghosts_per_rank", r.ghosts_per_rank},
                        {"halo_share", r.halo_share},
                        {"memory_bytes_per_rank", r.memory_bytes_per_rank},
                        {"seconds_per_step", r.seconds_per_step},
                        {"predicted_wall_seconds", r.predicted_wall_seconds}};
      }
      fmt::print("{}\n", out.dump());
    } else {
      fmt::print("scene                    {}\n", e.scene_name);
      fmt::print("particles                {:.4g} (shape volumes over spacing^{})\n", e.particles, e.dimension);
      fmt::print("calibrated on            {:.4g} particles at {:.3g} x the spacing\n", e.sample_particles,
                 e.sample_spacing_factor);
      fmt::print("neighbours per particle  {:.0f} (interior, initial lattice)\n", e.neighbours_per_particle);
      fmt::print("first time step          {:.4g} s\n", e.first_dt);
      fmt::print("steps                    {} to t = {:.4g} s\n", e.steps, e.end_time);
      if (e.steps_without_mass_scaling > 0)
        fmt::print("                         {} without mass scaling ({:.3g} x as many)\n",
                   e.steps_without_mass_scaling,
                   static_cast<double>(e.steps_without_mass_scaling) / static_cast<double>(std::max<std::int64_t>(e.steps, 1)));
      fmt::print("peak memory              {:.4g} MB ({:.0f} bytes per particle{}); {:.4g} GB available ({})\n",
                 e.memory_bytes / 1e6, e.memory_per_particle, args->low_memory ? ", --low-memory" : "",
                 budget.bytes / 1e9, budget.source);
      fmt::print("                         (-11 % to +23 % of the measured peak on the scenes of docs/performance.md)\n");
      if (e.pair_bytes_per_particle > 0)
        fmt::print("                         about {:.4g} MB with --low-memory (the same results; the stored pairs "
                   "take {:.0f} bytes per particle)\n",
                   run::low_memory_bytes(e) / 1e6, e.pair_bytes_per_particle);
      fmt::print("cost per step            {:.4g} s ({} calibration steps)\n", e.seconds_per_step,
                 e.calibration_steps);
      fmt::print("setup                    {:.3g} s\n", e.setup_seconds);
      fmt::print("output                   {} frames, {:.3g} s and {:.3g}-{:.3g} MB each; {:.3g}-{:.3g} GB in all\n",
                 e.frames, e.seconds_per_frame, e.frame_bytes / 1e6, e.frame_bytes_uncompressed / 1e6,
                 e.output_bytes / 1e9, e.output_bytes_uncompressed / 1e9);
      fmt::print("predicted wall time      {:.1f} s\n", e.predicted_wall_seconds);
      if (args->ranks > 1) {
        const run::RankEstimate r = run::estimate_ranks(e, args->ranks);
        fmt::print("over {} ranks (each with these threads; docs/distributed.md):\n", r.ranks);
        fmt::print("  particles per rank     {:.4g}, and {:.4g} ghosts ({:.1f} % halo)\n", r.particles_per_rank,
                   r.ghosts_per_rank, 100 * r.halo_share);
        fmt::print("  peak memory per rank   {:.4g} MB\n", r.memory_bytes_per_rank / 1e6);
        fmt::print("  cost per step          {:.4g} s\n", r.seconds_per_step);
        fmt::print("  predicted wall time    {:.1f} s\n", r.predicted_wall_seconds);
      }
    }
    // Over several ranks: whether one rank fits in this machine's memory.
    run::Estimate per_rank = e;
    if (args->ranks > 1) per_rank.memory_bytes = run::estimate_ranks(e, args->ranks).memory_bytes_per_rank;
    exit_code = fits_memory(per_rank, budget, args->spacing_factor) ? exit_ok : exit_bad_input;
  });
}

}  // namespace anvil::app
