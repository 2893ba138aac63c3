#pragma once
// Runs a scene to its end time and writes everything a user opens afterwards into one
// folder: series.pvd (the file to open in ParaView) with its frames, history.csv,
// summary.json and the resolved scene.

#include "anvil/run/checkpoint.hpp"
#include "anvil/scene/scene.hpp"

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>

namespace anvil::run {

struct Progress {
  double time;
  double end_time;
  std::int64_t step;
  double dt;
  double wall_seconds;
};

struct RunOptions {
  std::filesystem::path out_dir;
  // Checked every step; when it becomes true the run writes a last frame and the summary
  // and returns with interrupted = true.
  const std::atomic<bool>* stop = nullptr;
  // Called every step with the run's progress (may be empty).
  std::function<void(const Progress&)> on_progress;
  // Called with a line for the user as the run finds it: a note on the setup (the mass that
  // mass scaling added) or a warning about the results, which begins "warning:" (may be empty).
  std::function<void(const std::string&)> on_note;
  // Called once a resumed run has restored its checkpoint, with where it starts (may be empty).
  std::function<void(const Progress&)> on_resume;
  // Recorded in every checkpoint, for `anvil run --resume` (run/checkpoint.hpp). Checkpoints
  // are written when the scene's output.checkpoint asks for them.
  Invocation invocation;
  // Continue from the checkpoint in out_dir rather than start at t = 0. It is checked against
  // the scene before anything in out_dir is touched (CheckpointError if it does not match).
  bool resume = false;
};

struct RunResult {
  std::int64_t steps = 0;
  double end_time = 0;
  double wall_seconds = 0;
  std::size_t frames = 0;
  bool interrupted = false;
  std::size_t checkpoints = 0;                  // written by this session
  std::filesystem::path pvd;
  std::filesystem::path summary;
};

// The solver's configuration: `config`'s, the bodies' particle clouds moved into it, so that
// the caller keeps no copy of them (32 B a particle) while the solver runs. With mass
// scaling the volumes stay in `config` too: the run's summary reads them.
SimulationConfig hand_over_particles(SimulationConfig& config);

// Runs the scene to its end (or resumes it). The solver takes the bodies' particle clouds
// out of `scene`, so that the run does not hold them twice.
RunResult run_scene(scene::Scene scene, const RunOptions& options);

}  // namespace anvil::run
