#include "anvil/run/checkpoint.hpp"

#include "anvil/parallel/comm.hpp"

#include "anvil/output/atomic_file.hpp"

#include <fmt/format.h>

#include <sstream>
#include <omp.h>

#include <fstream>
#include <optional>

namespace anvil::run {
namespace fs = std::filesystem;
namespace {

// An optional number as an array of none or one.
template <class Archive>
void optional_value(Archive& ar, std::string_view name, std::optional<double>& v) {
  std::vector<double> stored;
  if (v) stored.push_back(*v);
  ar.array(name, stored);
  if (stored.size() > 1)
    throw output::CheckpointError(fmt::format("checkpoint '{}': entry '{}' holds {} values, at most 1 "
                                              "expected; start the run again without --resume",
                                              ar.file().string(), name, stored.size()));
  v = stored.empty() ? std::nullopt : std::optional<double>(stored.front());
}

// One list of the loop's state for writing and reading.
template <class Archive>
void persist(Archive& ar, LoopState& loop, const SimulationConfig& config) {
  ar.value("run.next_output", loop.next_output);
  ar.value("run.max_penetration", loop.max_penetration);
  ar.value("run.step_penetration", loop.step_penetration);
  ar.value("run.first_dt", loop.first_dt);
  ar.value("run.wall_seconds", loop.wall_seconds);
  ar.array("run.frame_times", loop.frame_times);
  std::uint64_t rows = loop.history_rows;
  ar.value("run.history_rows", rows);
  loop.history_rows = static_cast<std::size_t>(rows);
  if (config.effects.mass_scaling) ar.value("run.max_kinetic_to_internal_pressing", loop.max_kinetic_to_internal_pressing);
}

template <class Archive>
void persist_overrides(Archive& ar, scene::Overrides& o) {
  optional_value(ar, "invocation.end_time", o.end_time);
  ar.value("invocation.spacing_factor", o.spacing_factor);
  optional_value(ar, "invocation.checkpoint_interval", o.checkpoint_interval);
  optional_value(ar, "invocation.checkpoint_wall_interval", o.checkpoint_wall_interval);
}

}  // namespace

fs::path checkpoint_path(const fs::path& out_dir) { return out_dir / "checkpoint.bin"; }

void write_checkpoint(const fs::path& out_dir, const scene::Scene& scene, const Invocation& invocation,
                      const Solver& solver, const LoopState& loop) {
  const fs::path path = checkpoint_path(out_dir);
  const output::CheckpointHeader header{output::checkpoint_format_version,
                                        static_cast<std::uint32_t>(scene.config.dimension),
                                        solver.particle_count(), scene.hash};
  // A distributed run's other ranks take part in gathering the solver's state on rank 0,
  // which writes the file: theirs goes nowhere.
  if (!parallel::world().root()) {
    std::ostringstream nowhere;
    output::CheckpointWriter w(nowhere, header, path);
    solver.write_state(w);
    return;
  }
  output::write_atomically(path, [&](const fs::path& temp) {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    output::CheckpointWriter w(out, header, path);
    const fs::path& scene_file = invocation.scene_file.empty() ? scene.file : invocation.scene_file;
    w.text("invocation.scene_file", fs::absolute(scene_file).string());
    scene::Overrides overrides = invocation.overrides;
    persist_overrides(w, overrides);
    const std::int32_t threads = omp_get_max_threads();
    w.value("invocation.threads", threads);
    solver.write_state(w);
    LoopState copy = loop;
    persist(w, copy, scene.config);
    w.finish();
  });
}

namespace {
Invocation read_invocation(output::CheckpointReader& r) {
  Invocation inv;
  inv.scene_file = r.text("invocation.scene_file");
  persist_overrides(r, inv.overrides);
  std::int32_t threads = 0;
  r.value("invocation.threads", threads);
  inv.threads = threads;
  return inv;
}
}  // namespace

Invocation read_invocation(const fs::path& out_dir) {
  output::CheckpointReader r(checkpoint_path(out_dir));
  return read_invocation(r);
}

LoopState read_checkpoint(const fs::path& out_dir, const scene::Scene& scene, Solver& solver) {
  output::CheckpointReader r(checkpoint_path(out_dir));
  const output::CheckpointHeader& h = r.header();
  const std::string file = r.file().string();
  if (h.scene_hash != scene.hash)
    throw output::CheckpointError(fmt::format(
        "checkpoint '{}' is of another scene: '{}' (or --end-time / --spacing-factor) has changed "
        "since the run started (scene hash {:016x}, now {:016x}). Resume with the scene and options "
        "as they were, or start a new run without --resume (into another --out folder to keep "
        "these results)",
        file, scene.file.string(), h.scene_hash, scene.hash));
  if (h.dimension != static_cast<std::uint32_t>(scene.config.dimension) ||
      h.particles != solver.particle_count())
    throw output::CheckpointError(fmt::format(
        "checkpoint '{}' holds {} particles in {}-D, the scene '{}' gives {} in {}-D: it is of "
        "another scene or mesh; start the run again without --resume",
        file, h.particles, h.dimension, scene.file.string(), solver.particle_count(),
        scene.config.dimension));
  read_invocation(r);  // the command line used it already; read so that finish() accounts for it
  solver.read_state(r);
  LoopState loop;
  persist(r, loop, scene.config);
  r.finish();
  return loop;
}

}  // namespace anvil::run
