#include "anvil/run/estimate.hpp"

#include "anvil/output/frame_series.hpp"
#include "anvil/output/output_error.hpp"
#include "anvil/run/run.hpp"
#include "anvil/solver.hpp"
#include "anvil/step_schedule.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>

namespace anvil::run {
namespace {

using clock = std::chrono::steady_clock;

double seconds_since(clock::time_point start) {
  return std::chrono::duration<double>(clock::now() - start).count();
}

// Resident set size of this process, bytes (Linux /proc).
double resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  double pages_total = 0, pages_resident = 0;
  statm >> pages_total >> pages_resident;
  return pages_resident * static_cast<double>(sysconf(_SC_PAGESIZE));
}

// The peak resident set size of this process so far (VmHWM), bytes.
double peak_resident_bytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) * 1024.0;
  return resident_bytes();
}

// Particles within the kernel support 2h of an interior lattice particle: the support's
// area (2-D) or volume (3-D) over a particle's.
double lattice_neighbours(int dimension, double h_over_spacing) {
  const double r = 2.0 * h_over_spacing;
  return dimension == 2 ? std::numbers::pi * r * r : 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

// What one sample measured.
struct Sample {
  double particles = 0;
  std::vector<double> body_particles;
  double peak_bytes = 0;         // VmHWM after it
  double setup_seconds = 0;      // load_scene and Solver::create
  double first_dt = 0, mean_dt = 0;
  double natural_first_dt = 0;   // with mass scaling: the first step without it
  std::int64_t steps = 0;        // timed
  double seconds_per_step = 0;
  double seconds_per_frame = 0;
  double frame_bytes = 0;        // one frame's files
  double raw_particle_frame_bytes = 0;  // the particle fields before compression
  double state_bytes = 0;        // the solver's particle arrays, what a checkpoint holds
  double pair_bytes = 0;         // the stored pairs: neighbour, W, dW/dr/r per slot (0 without)
  double neighbours = 0;         // lattice estimate, weighted by the particles
  double reach_over_spacing = 0; // the largest candidate radius, in its body's spacings
};

// Writes frames of the solver's present state (at least `min_frames`, and for at least
// `min_seconds` if that takes more, at most 50) into a fresh folder inside `parent` that is
// removed afterwards: the mean seconds and bytes of a frame (particles and targets).
// InputError naming the scene file if the folder cannot be written.
void measure_frames(const std::filesystem::path& scene_file, const Solver& solver, const std::vector<Target>& targets,
                    std::filesystem::path parent, int min_frames, double min_seconds, Sample& s) {
  if (parent.empty()) parent = std::filesystem::temp_directory_path();
  const std::filesystem::path dir =
      parent / ("anvil-estimate-" + std::to_string(::getpid()) + "-" + std::to_string(std::random_device{}()));
  const auto fields = solver.fields();
  for (const auto& f : fields) s.raw_particle_frame_bytes += 8.0 * f.values.size();
  double elapsed = 0;
  int written = 0;
  std::error_code ec;
  try {
    output::FrameSeries series(dir, targets);
    const auto start = clock::now();
    while (written < min_frames || (elapsed < min_seconds && written < 50)) {
      series.write_frame(static_cast<double>(written), fields);
      ++written;
      elapsed = seconds_since(start);
    }
  } catch (const output::NonFiniteError&) {
    // As a failed step: the run's guard tells it.
  } catch (const output::OutputError& e) {
    std::filesystem::remove_all(dir, ec);
    scene::Diagnostics d(scene_file);
    d.error("output", fmt::format("cannot write the frames of the sample that predicts the run's memory and "
                                  "output into {}: {}; give a writable folder (TMPDIR, or --out for anvil estimate)",
                                  parent.string(), e.what()));
    d.throw_if_any();
  }
  double bytes = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir / "frames", ec))
    if (entry.is_regular_file(ec)) bytes += static_cast<double>(entry.file_size(ec));
  std::filesystem::remove_all(dir, ec);  // best effort: an estimate does not fail over a leftover
  s.seconds_per_frame = written ? elapsed / written : 0;
  s.frame_bytes = written ? bytes / written : 0;
}

// Loads the scene at `spacing_factor` times its spacing, builds the solver, steps it (for
// `calibration_seconds`, at least three steps, or one step if 0) and writes frames.
Sample measure(const std::filesystem::path& file, scene::Overrides overrides, double spacing_factor,
               const EstimateOptions& options) {
  Sample s;
  overrides.spacing_factor *= spacing_factor;
  const auto setup_start = clock::now();
  {
    scene::Scene sc = scene::load_scene(file, overrides);
    // The first step without mass scaling, from a solver of its own built and gone before the
    // sample's, so that the sample's peak is of one solver, as a run's is.
    double natural_dt = 0, natural_seconds = 0;
    if (sc.config.effects.mass_scaling) {
      const auto natural_start = clock::now();
      SimulationConfig natural = sc.config;
      natural.effects.mass_scaling.reset();
      natural_dt = Solver::create(std::move(natural))->dt();
      natural_seconds = seconds_since(natural_start);
    }
    double weighted = 0;
    for (const auto& b : sc.config.bodies) {
      const auto n = static_cast<double>(b.positions.size());
      s.body_particles.push_back(n);
      s.particles += n;
      weighted += n * lattice_neighbours(sc.config.dimension, b.h_over_spacing);
      // The neighbour list's candidate radius: the support 2 h plus the skin 0.2 h (solver.cpp).
      s.reach_over_spacing = std::max(s.reach_over_spacing, 2.2 * b.h_over_spacing);
    }
    s.neighbours = s.particles > 0 ? weighted / s.particles : 0;
    // The solver takes the particles, as a run's does.
    std::unique_ptr<Solver> solver = Solver::create(hand_over_particles(sc.config));
    s.setup_seconds = seconds_since(setup_start) - natural_seconds;
    s.first_dt = solver->dt();
    s.natural_first_dt = sc.config.effects.mass_scaling ? natural_dt : s.first_dt;
    double t0 = solver->time();
    const auto start = clock::now();
    double elapsed = 0;
    try {
      // One step first, outside the timing: it touches every page and builds the first lists.
      solver->step();
      t0 = solver->time();
      if (options.calibration_seconds > 0)
        while ((elapsed < options.calibration_seconds || s.steps < 3) && solver->time() < sc.config.time.end_time) {
          solver->step();
          ++s.steps;
          elapsed = seconds_since(start);
        }
    } catch (const std::runtime_error&) {
      // A state no longer finite: the figures so far stand, and the run's guard will name
      // the particle and the quantity.
    }
    s.seconds_per_step = s.steps ? elapsed / static_cast<double>(s.steps) : 0;
    s.mean_dt = s.steps ? (solver->time() - t0) / static_cast<double>(s.steps) : s.first_dt;
    for (const auto& [part, bytes] : solver->memory_use()) {
      if (part == "particle arrays") s.state_bytes = static_cast<double>(bytes);
      // Of a slot's 24 bytes (candidate, neighbour, W, dW/dr/r) all but the candidate's 4 are
      // the stored pairs'; a list that does not store them holds the candidates alone.
      if (part == "neighbour pair slots" && sc.config.store_pairs) s.pair_bytes = static_cast<double>(bytes) * 20.0 / 24.0;
    }
    const bool timed = options.calibration_seconds > 0;
    solver->release_until_next_step();  // as a run does before its frames
    measure_frames(file, *solver, sc.config.targets, options.frame_dir, timed ? 2 : 1, timed ? 0.2 : 0.0, s);
  }
  // The samples' peaks fall short of a run's by a share that grows with the particles: a run
  // holds its frames' field copies only while it writes them, in the room of the pairs it
  // frees for them (run.cpp), and its lists grow to exactly their candidates, yet without a
  // margin the prediction falls 22 % under the peak of case 3.1 at 4.3e5 particles and 14 %
  // under the copper Taylor bar at 1.1e4 (docs/performance.md, Memory prediction). The margin
  // is twice the sample's raw particle fields, which keeps the table's runs within -11 % and
  // +23 %. A rebuild of the neighbour lists later in the run peaks no higher than the first
  // build (the old candidates are freed first, neighbour_search.cpp).
  s.peak_bytes = peak_resident_bytes() + 2.0 * s.raw_particle_frame_bytes;
  return s;
}

// The coarsening that brings the scene to about `target` particles, kept fine enough that
// every body stays at least `layers` spacings thick (else its particles would lose the
// neighbours the scene's have); 1 for a scene that has no more particles.
double sample_factor(const scene::ScenePlan& plan, double target, double layers) {
  const double n = plan.particles();
  double f = n > target ? std::pow(n / target, 1.0 / plan.dimension) : 1.0;
  for (const auto& b : plan.bodies)
    if (b.thinnest > 0) f = std::min(f, b.thinnest / (layers * b.spacing));
  return std::max(f, 1.0);
}

}  // namespace

Estimate estimate_scene(const std::filesystem::path& scene_file, const scene::Overrides& overrides,
                        const EstimateOptions& options) {
  const scene::ScenePlan plan = scene::plan_scene(scene_file, overrides);
  const int dim = plan.dimension;
  const double f_large = sample_factor(plan, options.sample_particles, 8.0);
  const double f_small = sample_factor(plan, options.sample_particles / 4.0, 4.0);

  // The smaller sample first: what the process sets up once (threads, libraries' first use)
  // falls to it and cancels in the difference.
  const double rss_before = resident_bytes();
  std::optional<Sample> small;
  if (f_small > 1.2 * f_large) {
    try {
      small = measure(scene_file, overrides, f_small, {0.0, options.frame_dir});
    } catch (const scene::InputError&) {
      // Too coarse for this scene (a body with no particle, a lattice that reaches into a
      // target): the larger sample is used alone, which counts the fixed part per particle.
    }
  }
  // A scene this cannot build is refused by its own errors (file, line, key), which name the
  // sample's particles when they are about a fill.
  const Sample large = measure(scene_file, overrides, f_large, options);

  Estimate e;
  e.scene_name = plan.name;
  e.dimension = dim;
  e.end_time = plan.end_time;
  e.sample_particles = large.particles;
  e.sample_spacing_factor = f_large;
  const double scale = std::pow(f_large, dim);
  for (std::size_t b = 0; b < plan.bodies.size(); ++b)
    e.particles += f_large == 1.0 || plan.bodies[b].mesh ? large.body_particles.at(b) * scale : plan.bodies[b].particles;
  e.neighbours_per_particle = large.neighbours;
  e.reach_over_spacing = large.reach_over_spacing;
  const double n = e.particles, n2 = large.particles;
  // y(n) on the line through the two samples (its slope not below `floor`), or through the
  // larger one and the origin.
  const auto extrapolate = [&](double y_small, double y_large, double floor) {
    const double slope = small && large.particles > small->particles
                             ? std::max(floor, (y_large - y_small) / (large.particles - small->particles))
                             : std::max(floor, y_large / n2);
    return y_large + (n - n2) * slope;
  };
  e.memory_bytes = small ? extrapolate(small->peak_bytes, large.peak_bytes, large.state_bytes / n2)
                         : large.peak_bytes + (n - n2) * std::max(large.state_bytes, large.peak_bytes - rss_before) / n2;
  e.memory_per_particle = n > n2 ? (e.memory_bytes - large.peak_bytes) / (n - n2)
                                 : (small ? (large.peak_bytes - small->peak_bytes) / (n2 - small->particles)
                                          : (large.peak_bytes - rss_before) / n2);
  e.pair_bytes_per_particle = n2 > 0 ? large.pair_bytes / n2 : 0;

  // dt follows the spacing (CFL, eq. (23)) unless the scene fixes it.
  const double dt_scale = plan.fixed_dt ? 1.0 : 1.0 / f_large;
  e.first_dt = large.first_dt * dt_scale;
  e.calibration_steps = large.steps;
  double mean_dt = large.mean_dt * dt_scale;
  if (plan.mass_scaling_dt) {
    // The natural step follows the spacing; mass scaling lifts it to the target wherever it
    // is shorter, at any spacing. Both at the calibration's ratio of mean to first step.
    const double ratio = large.first_dt > 0 ? large.mean_dt / large.first_dt : 1.0;
    const double natural = large.natural_first_dt * dt_scale;
    e.first_dt = std::max(*plan.mass_scaling_dt, natural);
    mean_dt = e.first_dt * ratio;
    e.steps_without_mass_scaling = static_cast<std::int64_t>(std::ceil(plan.end_time / (natural * ratio)));
  }
  e.steps = plan.fixed_dt ? fixed_step_count(plan.end_time, *plan.fixed_dt)
                          : static_cast<std::int64_t>(std::ceil(plan.end_time / mean_dt));
  e.seconds_per_step = large.seconds_per_step * n / n2;
  e.setup_seconds = small ? extrapolate(small->setup_seconds, large.setup_seconds, 0.0) : large.setup_seconds * n / n2;
  // A run writes a frame at t = 0 and one per output interval after it (the last at the end).
  e.frames = 1 + static_cast<std::int64_t>(std::ceil(plan.end_time / plan.output.interval - 1e-9));
  e.seconds_per_frame =
      small ? extrapolate(small->seconds_per_frame, large.seconds_per_frame, 0.0) : large.seconds_per_frame * n / n2;
  e.frame_bytes = small ? extrapolate(small->frame_bytes, large.frame_bytes, 0.0) : large.frame_bytes * n / n2;
  // The compressed frame (targets included) and the particle fields once more uncompressed.
  e.frame_bytes_uncompressed = e.frame_bytes + large.raw_particle_frame_bytes * n / n2;
  // history.csv: a row per frame, about 25 characters a column; a checkpoint is written
  // beside the one it replaces.
  const double history = static_cast<double>(e.frames) * 25.0 * (11 + 6 * plan.targets);
  e.checkpoint_bytes = plan.output.checkpoint.enabled() ? large.state_bytes * n / n2 : 0.0;
  const double checkpoints = 2.0 * e.checkpoint_bytes;
  e.output_bytes = static_cast<double>(e.frames) * e.frame_bytes + history + checkpoints;
  e.output_bytes_uncompressed = static_cast<double>(e.frames) * e.frame_bytes_uncompressed + history + checkpoints;
  e.predicted_wall_seconds = e.setup_seconds + static_cast<double>(e.steps) * e.seconds_per_step +
                             static_cast<double>(e.frames) * e.seconds_per_frame;
  return e;
}

RankEstimate estimate_ranks(const Estimate& e, int ranks) {
  RankEstimate r;
  r.ranks = std::max(1, ranks);
  const double n = e.particles, N = r.ranks, d = e.dimension;
  r.particles_per_rank = n / N;
  // The bodies as one cube of side S spacings, RCB's parts as N cubes: the cuts are
  // d (N^(1/d) - 1) faces of S^(d-1) each, and both sides of a cut hold a layer of the reach's
  // width as ghosts.
  const double side = std::pow(n, 1.0 / d);
  const double cuts = d * (std::pow(N, 1.0 / d) - 1.0) * std::pow(side, d - 1.0);
  r.ghosts_per_rank = std::min(n - n / N, 2.0 * e.reach_over_spacing * cuts / N);
  r.halo_share = r.ghosts_per_rank / std::max(1.0, r.particles_per_rank);
  // What each particle costs in memory, less the scene's placement (a position and a volume,
  // 32 bytes), which every rank holds for all particles while it sets up.
  constexpr double placement = 32.0;
  const double fixed = e.memory_bytes - n * e.memory_per_particle;
  r.memory_bytes_per_rank = fixed + (r.particles_per_rank + r.ghosts_per_rank) * (e.memory_per_particle - placement) +
                            n * placement;
  r.seconds_per_step = e.seconds_per_step / N + r.ghosts_per_rank * ghost_seconds_per_step;
  // Every rank places all particles and builds its solver (the setup is not shared); the
  // frames are gathered and written by rank 0.
  r.predicted_wall_seconds = e.setup_seconds + static_cast<double>(e.steps) * r.seconds_per_step +
                             static_cast<double>(e.frames) * e.seconds_per_frame;
  return r;
}

namespace {

// The first number on the first line of a file, or nullopt (missing, "max", unreadable).
std::optional<double> read_number(const std::filesystem::path& file) {
  std::ifstream in(file);
  double value = 0;
  if (in >> value) return value;
  return std::nullopt;
}

}  // namespace

MemoryBudget available_memory(const std::filesystem::path& root) {
  MemoryBudget budget{std::numeric_limits<double>::infinity(), "MemAvailable"};
  {
    std::ifstream meminfo(root / "proc/meminfo");
    std::string key;
    double value = 0;
    std::string unit;
    while (meminfo >> key >> value) {
      std::getline(meminfo, unit);
      if (key == "MemAvailable:") budget.bytes = value * 1024.0;
    }
  }
  // /proc/self/cgroup: "0::PATH" (v2) and "N:memory:PATH" (v1). Each level up to the root
  // may set a limit; the tightest room counts.
  std::ifstream cgroups(root / "proc/self/cgroup");
  std::string line;
  while (std::getline(cgroups, line)) {
    const auto first = line.find(':'), second = line.find(':', first + 1);
    if (first == std::string::npos || second == std::string::npos) continue;
    const std::string controllers = line.substr(first + 1, second - first - 1);
    const bool v2 = line.compare(0, first, "0") == 0 && controllers.empty();
    if (!v2 && controllers != "memory") continue;
    const std::filesystem::path mount = root / (v2 ? "sys/fs/cgroup" : "sys/fs/cgroup/memory");
    const char* limit_file = v2 ? "memory.max" : "memory.limit_in_bytes";
    const char* usage_file = v2 ? "memory.current" : "memory.usage_in_bytes";
    for (std::filesystem::path group = std::filesystem::path(line.substr(second + 1)).relative_path();;
         group = group.parent_path()) {
      const std::filesystem::path dir = mount / group;
      const auto limit = read_number(dir / limit_file);
      const auto usage = read_number(dir / usage_file);
      // v1 writes "no limit" as the largest page-aligned 63-bit number.
      if (limit && usage && *limit < 1e18 && *limit - *usage < budget.bytes) {
        budget.bytes = std::max(0.0, *limit - *usage);
        budget.source = fmt::format("the limit of cgroup {}", (std::filesystem::path("/") / group).string());
      }
      if (group.empty()) break;
    }
  }
  budget.bytes += resident_bytes();
  return budget;
}

double low_memory_bytes(const Estimate& e) {
  return e.pair_bytes_per_particle > 0 ? e.memory_bytes - 0.8 * e.particles * e.pair_bytes_per_particle : 0.0;
}

std::optional<std::string> memory_refusal(const Estimate& e, const MemoryBudget& budget, double spacing_factor) {
  const int dimension = e.dimension;
  if (e.memory_bytes <= budget.bytes) return std::nullopt;
  std::string advice;
  // The fixed part stays; the particles' part falls as the spacing factor^dimension. Aim at
  // 90 % of the budget: the prediction is an estimate.
  const double particle_bytes = e.particles * e.memory_per_particle;
  const double fixed = e.memory_bytes - particle_bytes;
  const double room = 0.9 * budget.bytes - fixed;
  // Without the stored pairs (the same results, the pairs evaluated in each pass).
  const double low = low_memory_bytes(e);
  if (low > 0 && low <= 0.9 * budget.bytes)
    advice = fmt::format("use --low-memory (about {:.1f} GB; the same results, 10-30 % more time per step), ",
                         low / 1e9);
  if (room > 0 && particle_bytes > 0) {
    const double extra = std::ceil(10.0 * std::pow(particle_bytes / room, 1.0 / dimension)) / 10.0;
    advice += fmt::format("{}--spacing-factor {:g} (about {:.1f} GB) or a machine with more memory",
                          advice.empty() ? "use " : "", spacing_factor * extra,
                          (fixed + particle_bytes / std::pow(extra, dimension)) / 1e9);
  } else {
    advice = "the targets alone need more: coarser distance grids, smaller meshes, or a machine with more memory";
  }
  return fmt::format("scene {} needs about {:.1f} GB ({:.3g} particles x {:.2f} kB) but {:.1f} GB are "
                     "available ({}): {}",
                     e.scene_name, e.memory_bytes / 1e9, e.particles, e.memory_per_particle / 1e3, budget.bytes / 1e9,
                     budget.source, advice);
}

double free_disk_bytes(const std::filesystem::path& path) {
  std::filesystem::path p = std::filesystem::absolute(path);
  std::error_code ec;
  while (!std::filesystem::exists(p, ec) && p.has_parent_path() && p != p.parent_path()) p = p.parent_path();
  const std::filesystem::space_info space = std::filesystem::space(p, ec);
  return ec ? std::numeric_limits<double>::infinity() : static_cast<double>(space.available);
}

std::optional<DiskVerdict> disk_verdict(const Estimate& e, double free_bytes, const std::filesystem::path& out_dir) {
  if (e.output_bytes > free_bytes)
    return DiskVerdict{true, fmt::format("the run would write at least {:.3g} GB into {} ({} frames of {:.3g} MB or more{}) "
                                         "but its disk has {:.3g} GB free: write fewer frames (a larger "
                                         "output.interval), use a larger --spacing-factor, or give --out on a larger disk",
                                         e.output_bytes / 1e9, out_dir.string(), e.frames, e.frame_bytes / 1e6,
                                         e.checkpoint_bytes > 0
                                             ? fmt::format(", two checkpoints of {:.3g} MB", e.checkpoint_bytes / 1e6)
                                             : "",
                                         free_bytes / 1e9)};
  if (e.output_bytes_uncompressed > 0.9 * free_bytes)
    return DiskVerdict{false, fmt::format("warning: the run may write up to {:.3g} GB into {} ({} frames; at least "
                                          "{:.3g} GB) and its disk has {:.3g} GB free",
                                          e.output_bytes_uncompressed / 1e9, out_dir.string(), e.frames,
                                          e.output_bytes / 1e9, free_bytes / 1e9)};
  return std::nullopt;
}

}  // namespace anvil::run
