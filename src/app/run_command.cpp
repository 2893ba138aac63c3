// `anvil run SCENE [--out DIR] [--threads N] [--end-time T] ...` and
// `anvil run --resume DIR`: a run continued from its latest checkpoint.
#include "anvil/output/checkpoint_file.hpp"
#include "anvil/output/output_error.hpp"
#include "anvil/parallel/comm.hpp"
#include "anvil/run/run.hpp"
#include "anvil/run/stability_guard.hpp"
#include "anvil/scene/scene.hpp"
#include "anvil/solver.hpp"
#include "commands.hpp"

#include <fmt/core.h>
#include <omp.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>
#include <utility>

namespace anvil::app {
namespace {

std::atomic<bool> interrupted{false};
extern "C" void on_interrupt(int) { interrupted.store(true); }

std::string clock(double seconds) {
  const auto s = static_cast<long>(seconds + 0.5);
  return fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60);
}

// A bar redrawn in place on a terminal; elsewhere (a log file, CI) a plain line every
// ten seconds of wall time.
class ProgressReporter {
 public:
  ProgressReporter() : terminal_(isatty(fileno(stderr)) != 0) {}
  void operator()(const run::Progress& p) {
    const double interval = terminal_ ? 0.2 : 10.0;
    if (p.wall_seconds - last_ < interval && p.time < p.end_time) return;
    last_ = p.wall_seconds;
    const double done = std::min(1.0, p.time / p.end_time);
    const double eta = done > 0 ? p.wall_seconds * (1 - done) / done : 0;
    if (terminal_) {
      constexpr int width = 30;
      const int filled = static_cast<int>(done * width);
      fmt::print(stderr, "\r[{}{}] {:5.1f}%  t {:.4g} s  step {}  dt {:.3g} s  ETA {}   ",
                 std::string(filled, '#'), std::string(width - filled, '.'), 100 * done, p.time,
                 p.step, p.dt, clock(eta));
    } else {
      fmt::print(stderr, "progress {:5.1f}%  t {:.6g} s  step {}  dt {:.4g} s  wall {}  ETA {}\n",
                 100 * done, p.time, p.step, p.dt, clock(p.wall_seconds), clock(eta));
    }
  }
  ~ProgressReporter() {
    if (terminal_) fmt::print(stderr, "\n");
  }

 private:
  bool terminal_;
  double last_ = -1e300;
};

// What a resumed run takes from its checkpoint: the scene file, the options that change the
// scene and the thread count, each unless given again on the command line.
struct Resumed {
  std::string scene;
  scene::Overrides overrides;
  int threads;
};

}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("run", "Run a scene and write its results for ParaView");
  struct Args {
    std::string scene;
    std::string out;
    std::string resume;
    int threads = 0;
    std::optional<double> end_time;
    std::optional<double> spacing_factor;
    std::optional<double> checkpoint_interval;
    std::optional<double> checkpoint_wall_interval;
    std::optional<double> memory_limit;
    bool low_memory = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("SCENE", args->scene, "Scene file (YAML); with --resume, the one the run started from");
  auto* out = cmd->add_option("--out", args->out, "Output folder (default: out/<scene name>)");
  cmd->add_option("--resume", args->resume,
                  "Continue the run in this output folder from its latest checkpoint, with the scene "
                  "and options it was started with")
      ->excludes(out);
  cmd->add_option("--threads", args->threads, "OpenMP threads (default: all cores; resumed: as before)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--end-time", args->end_time, "Simulated end time in s, instead of the scene's")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--spacing-factor", args->spacing_factor,
                  "Multiply every body's particle spacing (2: a quick, coarse run)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--checkpoint-interval", args->checkpoint_interval,
                  "Simulated s between checkpoints, instead of the scene's output.checkpoint.interval")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--checkpoint-wall-interval", args->checkpoint_wall_interval,
                  "Wall-clock s between checkpoints, instead of the scene's output.checkpoint.wall_interval")
      ->check(CLI::PositiveNumber);
  add_memory_limit_option(*cmd, args->memory_limit);
  add_low_memory_option(*cmd, args->low_memory);
  cmd->callback([args, &exit_code] {
    std::optional<Resumed> resumed;
    if (!args->resume.empty()) {
      try {
        const run::Invocation inv = run::read_invocation(args->resume);
        resumed = Resumed{inv.scene_file.string(), inv.overrides, inv.threads};
      } catch (const output::CheckpointError& e) {  // every rank reads the same file
        if (parallel::world().root()) fmt::print(stderr, "anvil run --resume: {}\n", e.what());
        exit_code = exit_bad_input;
        return;
      }
    } else if (args->scene.empty()) {
      fmt::print(stderr, "anvil run: give a SCENE file, or --resume DIR to continue a run\n");
      exit_code = exit_bad_input;
      return;
    }
    scene::Overrides overrides = resumed ? resumed->overrides : scene::Overrides{};
    if (args->end_time) overrides.end_time = args->end_time;
    if (args->spacing_factor) overrides.spacing_factor = *args->spacing_factor;
    if (args->checkpoint_interval) overrides.checkpoint_interval = args->checkpoint_interval;
    if (args->checkpoint_wall_interval) overrides.checkpoint_wall_interval = args->checkpoint_wall_interval;
    overrides.low_memory = args->low_memory;
    const std::string scene_file = args->scene.empty() ? resumed->scene : args->scene;

    int threads = args->threads;
    if (resumed && resumed->threads > 0) {
      if (threads == 0) threads = resumed->threads;
      if (threads != resumed->threads && parallel::world().root())
        fmt::print(stderr,
                   "anvil run --resume: the run used {} threads, this part {}: the results will not "
                   "be bit-identical to an uninterrupted run (they are with --threads {})\n",
                   resumed->threads, threads, resumed->threads);
    }
    if (threads > 0) omp_set_num_threads(threads);
    run::RunOptions options;
    scene::Scene s;
    try {
      // The estimate's samples and the scene read each mesh once; the run keeps its targets only.
      const scene::MeshReuse reuse;
      // Before the particles are placed: a run too large for the machine's memory, or for the
      // disk its frames go to, is refused rather than let fail on the way.
      const run::MemoryBudget budget = memory_budget(args->memory_limit);
      const run::Estimate e = run::estimate_scene(scene_file, overrides);
      options.out_dir = resumed                ? std::filesystem::path(args->resume)
                        : args->out.empty() ? std::filesystem::path("out") / e.scene_name
                                            : std::filesystem::path(args->out);
      if (!fits_memory(e, budget, overrides.spacing_factor)) {
        exit_code = exit_bad_input;
        return;
      }
      // A resumed run has part of its output on disk already: only a new one is checked.
      if (!resumed)
        if (const auto disk = run::disk_verdict(e, run::free_disk_bytes(options.out_dir), options.out_dir)) {
          if (parallel::world().root()) fmt::print(stderr, "{}\n", disk->message);
          if (disk->refuse) {
            exit_code = exit_bad_input;
            return;
          }
        }
      s = scene::load_scene(scene_file, overrides);
    } catch (const scene::InputError& e) {
      if (parallel::world().root()) fmt::print(stderr, "{}\n", e.what());
      exit_code = exit_bad_input;
      return;
    }
    // Every rank of a distributed run has read the same scene and judged it alike: rank 0
    // speaks for all.
    const parallel::Comm& comm = parallel::world();
    options.resume = resumed.has_value();
    options.invocation = run::Invocation{scene_file, overrides, threads};
    options.stop = &interrupted;
    ProgressReporter progress;
    options.on_progress = [&progress](const run::Progress& p) { progress(p); };
    options.on_note = [](const std::string& line) {  // the run calls it on rank 0 only
      fmt::print(stderr, "{}\n", line);
      std::fflush(stderr);
    };
    options.on_resume = [&options](const run::Progress& p) {
      fmt::print("resumed from the checkpoint at step {}, t = {:.6g} s, in {}\n", p.step, p.time,
                 options.out_dir.string());
      std::fflush(stdout);  // a log shows it even if this part of the run is killed too
    };
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
    if (comm.root())
      for (const auto& line : s.reports) fmt::print("{}\n", line);
    run::RunResult r;
    // Files are written by rank 0 alone: a failure to write stops every rank from there.
    const auto stop_all = [&comm](int code) {
      std::fflush(stderr);
      if (comm.distributed()) comm.abort(code);
      return code;
    };
    try {
      r = run::run_scene(std::move(s), options);
    } catch (const output::CheckpointError& e) {  // reading it (every rank) or writing it (rank 0)
      if (comm.root()) fmt::print(stderr, "anvil run --resume: {}\n", e.what());
      exit_code = stop_all(exit_bad_input);
      return;
    } catch (const output::OutputError& e) {
      fmt::print(stderr, "anvil run: cannot write the results: {}\n", e.what());
      exit_code = stop_all(exit_bad_input);
      return;
    } catch (const run::NumericalFailure& e) {  // every rank's, alike
      if (comm.root()) fmt::print(stderr, "anvil run: {}\n", e.what());
      exit_code = exit_numerical_failure;
      return;
    }
    exit_code = r.interrupted ? 130 : exit_ok;
    if (!comm.root()) return;
    fmt::print("{} {} steps to t = {:.6g} s in {:.1f} s wall; {} frames\n",
               r.interrupted ? "interrupted after" : "done:", r.steps, r.end_time, r.wall_seconds,
               r.frames);
    if (r.checkpoints > 0)
      fmt::print("{} checkpoints written; continue a stopped run with: anvil run --resume {}\n",
                 r.checkpoints, options.out_dir.string());
    fmt::print("open {} in ParaView; summary in {}\n", r.pvd.string(), r.summary.string());
  });
}

}  // namespace anvil::app
