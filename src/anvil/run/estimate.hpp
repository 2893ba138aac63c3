#pragma once
// What a run will cost, before any of its particles is placed: the particle count from the
// shapes (scene::plan_scene), and memory, output and time per particle from the real solver
// built and stepped on two samples of the same scene at coarser spacings. At a fixed
// h/spacing a particle has the same neighbours at any spacing, so bytes and seconds per
// particle carry over; the difference between the samples takes out what does not scale
// (the program, the targets' meshes and distance grids, the threads), which each sample
// holds once.

#include "anvil/scene/scene.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace anvil::run {

struct Estimate {
  std::string scene_name;
  int dimension = 3;
  double particles = 0;                // in the scene: shape volumes over spacing^dimension
  double sample_particles = 0;         // of the larger sample
  double sample_spacing_factor = 1;    // its spacing over the scene's (1: the scene itself)
  double neighbours_per_particle = 0;  // of an interior particle on the initial lattice
  double reach_over_spacing = 0;       // the neighbour candidates' radius over the spacing
  double first_dt = 0;                 // s
  double end_time = 0;                 // s
  std::int64_t steps = 0;              // end_time / (mean dt of the calibration steps)
  std::int64_t steps_without_mass_scaling = 0;  // with mass scaling: the steps it saves and these
  double memory_bytes = 0;             // peak resident memory of the run's process
  double memory_per_particle = 0;      // bytes, what each particle adds to it
  // Bytes a particle's stored neighbour pairs take (neighbour, W and dW/dr/r of each slot):
  // what --low-memory does not hold. 0 for an estimate made with --low-memory.
  double pair_bytes_per_particle = 0;
  std::int64_t calibration_steps = 0;
  double seconds_per_step = 0;         // the sample's, scaled to the scene's particles
  double setup_seconds = 0;            // placing the particles and building the solver
  std::int64_t frames = 0;             // frames the run will write, the first at t = 0
  double seconds_per_frame = 0;        // writing one frame (particles, targets, .pvd)
  // One frame on disk as the samples' compress: they are a step from the lattice, and frames
  // compress less as the state departs from it, so this is a lower bound (a late frame of
  // cases/plate_wave.yaml is 11 times its first); uncompressed, an upper bound.
  double frame_bytes = 0;
  double frame_bytes_uncompressed = 0;
  double checkpoint_bytes = 0;         // one checkpoint, 0 for a scene that asks for none
  // Frames, history and checkpoints (the old one and its replacement) on disk: lower and
  // upper bound as for a frame.
  double output_bytes = 0;
  double output_bytes_uncompressed = 0;
  // setup + steps x seconds_per_step + frames x seconds_per_frame
  double predicted_wall_seconds = 0;
};

struct EstimateOptions {
  // Wall seconds of stepping the larger sample to time a step (at least three steps); 0: one
  // step, for the memory alone (anvil check and run).
  double calibration_seconds = 0;
  // The samples write their frames into a fresh folder inside this one, removed afterwards
  // (a frame's cost depends on the disk): the folder the run will write to, or empty for the
  // system's temporary folder.
  std::filesystem::path frame_dir;
  // Particles of the larger sample; the smaller has a quarter. A scene with fewer is its own
  // larger sample.
  double sample_particles = 2e4;
};

// A run over `ranks` MPI processes (docs/distributed.md), from the one-process estimate: the
// particles each rank owns, the ghosts it holds (a model: the bodies as one cube, the ranks'
// parts as equal cubes, a layer of the candidate radius on both sides of every cut; the
// halo share then falls as (particles per rank)^(-1/d)), its peak memory (its particles and
// ghosts, plus the scene's placement of all particles, which every rank keeps), and the
// time per step with the estimate's threads per rank: its share of the work plus the
// refresh of its ghosts.
struct RankEstimate {
  int ranks = 1;
  double particles_per_rank = 0;
  double ghosts_per_rank = 0;
  double halo_share = 0;  // ghosts over owned particles
  double memory_bytes_per_rank = 0;
  double seconds_per_step = 0;
  double predicted_wall_seconds = 0;
};
// The wall time a ghost adds to a step: the refresh of its fields before the stages that
// read them (about 700 bytes a step in the Taylor scheme) and its share of the build,
// measured on a 3-D Taylor bar over 2 ranks (docs/performance.md, Distributed runs).
inline constexpr double ghost_seconds_per_step = 5e-6;
RankEstimate estimate_ranks(const Estimate& e, int ranks);

// Throws scene::InputError for a scene load_scene would refuse.
Estimate estimate_scene(const std::filesystem::path& scene_file, const scene::Overrides& overrides,
                        const EstimateOptions& options = {});

// The resident memory this process may grow to: what it holds now plus MemAvailable
// (/proc/meminfo), lowered to the room left under the cgroup's limit (v2 memory.max or v1
// memory.limit_in_bytes, at each level up from the process's cgroup) where one is set.
// `root` is prefixed to /proc and /sys (tests).
struct MemoryBudget {
  double bytes = 0;
  std::string source;  // "MemAvailable", "the cgroup limit of PATH", "--memory-limit"
};
MemoryBudget available_memory(const std::filesystem::path& root = "/");

// The peak the same run would have with --low-memory (0 for an estimate made with it): the
// estimate less 80 % of the stored pairs' bytes. The run without them holds part of that room
// at its peak for other things (a frame's field copies take the room of the freed pairs): with
// 80 % the figure is 1 % (case 3.1, 2-D) and 18 % (a Taylor bar, 3-D) over the estimate made
// with --low-memory (docs/performance.md, Memory prediction).
double low_memory_bytes(const Estimate& estimate);

// One line refusing the run when the estimate's peak memory exceeds the budget: needed,
// available and what to do (--low-memory first when that alone fits, then the spacing factor
// that fits); nullopt when it fits.
// `spacing_factor` is the one the estimate was made with.
std::optional<std::string> memory_refusal(const Estimate& estimate, const MemoryBudget& budget,
                                          double spacing_factor);

// The output against `free_bytes` on the disk `out_dir` will be on: a refusal when even the
// lower bound does not fit, a warning when the upper bound would leave less than a tenth of
// the free space; nullopt for neither.
struct DiskVerdict {
  bool refuse = false;
  std::string message;
};
std::optional<DiskVerdict> disk_verdict(const Estimate& estimate, double free_bytes,
                                        const std::filesystem::path& out_dir);
// Free bytes for an unprivileged writer on the disk of `path` or its nearest existing folder.
double free_disk_bytes(const std::filesystem::path& path);

}  // namespace anvil::run
