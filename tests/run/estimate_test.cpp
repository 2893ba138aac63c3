// `anvil estimate` against the run it predicts: the elastic bar of cases/validation/ for its
// first 2 us, 41 frames (one per 0.05 us and one at t = 0), so that writing frames is a large
// share of the run, as it is for that scene at full length.
#include "anvil/run/estimate.hpp"
#include "anvil/run/run.hpp"
#include "anvil/scene/scene.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <vector>

namespace anvil {
namespace {

TEST(Estimate, CountsFramesAndStepsAndPredictsTheRunsWallTime) {
  const auto dir = std::filesystem::temp_directory_path() / "anvil_estimate_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto file = std::filesystem::path(ANVIL_SOURCE_DIR) / "cases/validation/elastic_bar.yaml";
  const scene::Overrides overrides{2.0e-6, 2.0};
  const run::Estimate e = run::estimate_scene(file, overrides, {0.2, dir});
  const scene::Scene s = scene::load_scene(file, overrides);

  // The measuring frames went into a subfolder of dir that is gone again.
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  EXPECT_GT(e.seconds_per_frame, 0.0);
  EXPECT_GT(e.setup_seconds, 0.0);
  EXPECT_DOUBLE_EQ(e.predicted_wall_seconds, e.setup_seconds + static_cast<double>(e.steps) * e.seconds_per_step +
                                                 static_cast<double>(e.frames) * e.seconds_per_frame);

  run::RunOptions options;
  options.out_dir = dir / "run";
  const auto start = std::chrono::steady_clock::now();
  const run::RunResult r = run::run_scene(s, options);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  EXPECT_EQ(e.frames, static_cast<std::int64_t>(r.frames));
  // A scene of fewer particles than the sample is its own sample: the count is the run's.
  EXPECT_EQ(e.sample_spacing_factor, 1.0);
  EXPECT_EQ(e.particles, static_cast<double>(s.config.bodies.at(0).positions.size()));
  EXPECT_NEAR(static_cast<double>(e.steps), static_cast<double>(r.steps), 0.05 * static_cast<double>(r.steps));
  // Loose on purpose: on a loaded machine the disk flushes, most of this run's time, vary
  // several-fold between the calibration and the run (down to 0.23 under a parallel ctest).
  // An estimate that left out the frames would be low by a factor of 20-40 here.
  EXPECT_LT(wall / e.predicted_wall_seconds, 10.0);
  EXPECT_GT(wall / e.predicted_wall_seconds, 0.1);
  std::filesystem::remove_all(dir);
}

void write(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

std::string read(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Mass scaling: the estimate counts the steps of the scaled run and those it saves, each
// within 5 % of the run it predicts (as for the plain scene above), on the punch pressing a
// sheet of cases/hard/forming.yaml (its first 60 us) with a target step 4 times the natural
// one. The scaled run reports the mass it added and the kinetic-to-internal ratio.
TEST(Estimate, CountsTheStepsMassScalingSaves) {
  const auto dir = std::filesystem::temp_directory_path() / "anvil_estimate_mass_scaling_test";
  std::filesystem::remove_all(dir);
  const auto cases = std::filesystem::path(ANVIL_SOURCE_DIR) / "cases/hard";
  std::string scene = read(cases / "forming.yaml");
  const std::string contact = "\n  contact: true\n";
  ASSERT_NE(scene.find(contact), std::string::npos);
  scene.replace(scene.find(contact), contact.size(), "\n  contact: true\n  mass_scaling: {target_dt: 2.0e-7}\n");
  write(dir / "forming_scaled.yaml", scene);
  std::filesystem::copy_file(cases / "forming_punch.csv", dir / "forming_punch.csv");
  const scene::Overrides overrides{60e-6, 1.0};

  const run::Estimate e = run::estimate_scene(dir / "forming_scaled.yaml", overrides, {0.2, dir / "frames"});
  run::RunOptions options;
  options.out_dir = dir / "scaled";
  std::vector<std::string> notes;
  options.on_note = [&](const std::string& line) { notes.push_back(line); };
  const run::RunResult scaled = run::run_scene(scene::load_scene(dir / "forming_scaled.yaml", overrides), options);
  options.out_dir = dir / "natural";
  const run::RunResult natural = run::run_scene(scene::load_scene(cases / "forming.yaml", overrides), options);

  const auto near = [](std::int64_t estimate, std::int64_t steps) {
    EXPECT_NEAR(static_cast<double>(estimate), static_cast<double>(steps), 0.05 * static_cast<double>(steps));
  };
  near(e.steps, scaled.steps);
  near(e.steps_without_mass_scaling, natural.steps);
  EXPECT_GT(natural.steps, 3 * scaled.steps);

  ASSERT_FALSE(notes.empty());
  EXPECT_EQ(notes.front().rfind("mass scaling to dt 2e-07 s: body 'sheet' +", 0), 0u) << notes.front();
  const std::string history = read(dir / "scaled/history.csv");
  EXPECT_NE(history.substr(0, history.find('\n')).find(",kinetic_to_internal,"), std::string::npos);
  const std::string summary = read(dir / "scaled/summary.json");
  EXPECT_NE(summary.find("\"added_mass\""), std::string::npos);
  EXPECT_NE(summary.find("\"max_kinetic_to_internal_while_pressing\""), std::string::npos);
  EXPECT_EQ(read(dir / "natural/history.csv").find("kinetic_to_internal"), std::string::npos);
  std::filesystem::remove_all(dir);
}

void expect_budget(const std::filesystem::path& root, const std::string& source, double room) {
  const run::MemoryBudget b = run::available_memory(root);
  EXPECT_EQ(b.source, source);
  EXPECT_GE(b.bytes, room);
  EXPECT_LT(b.bytes, room + 1e9);
}

// The budget is what the process holds now plus the room left: MemAvailable, or the tightest
// cgroup limit less its usage at any level up from the process's cgroup. The process's own
// resident memory (tens of MB) is added, so the figures below are checked to within 1 GB.
TEST(AvailableMemory, TakesTheTightestOfMemAvailableAndTheCgroupLimits) {
  const auto root = std::filesystem::temp_directory_path() / "anvil_available_memory_test";
  std::filesystem::remove_all(root);
  write(root / "proc/meminfo", "MemTotal:       24000000 kB\nMemAvailable:   20000000 kB\n");
  // A cgroup's limit and usage, as v2 and v1 name them.
  const auto group = [&](const std::string& dir, const char* limit_file, const char* usage_file) {
    return [=](const std::string& name, const std::string& limit, const std::string& usage) {
      write(root / dir / name / limit_file, limit);
      write(root / dir / name / usage_file, usage);
    };
  };
  const auto v2 = group("sys/fs/cgroup", "memory.max", "memory.current");
  const auto v1 = group("sys/fs/cgroup/memory", "memory.limit_in_bytes", "memory.usage_in_bytes");
  // No cgroup file: MemAvailable alone.
  expect_budget(root, "MemAvailable", 20000000.0 * 1024);

  // cgroup v2: the leaf has no limit ("max"), its parent 8 GB with 3 GB used.
  write(root / "proc/self/cgroup", "0::/jobs/this\n");
  v2("jobs/this", "max", "1000000000");
  v2("jobs", "8000000000", "3000000000");
  expect_budget(root, "the limit of cgroup /jobs", 5e9);

  // cgroup v1: "no limit" is written as the largest page-aligned 63-bit number; a limit of
  // 2 GB with 0.5 GB used leaves 1.5 GB.
  write(root / "proc/self/cgroup", "9:name=systemd:/\n4:memory:/box\n0::/\n");
  std::filesystem::remove_all(root / "sys/fs/cgroup/jobs");
  v1("", "9223372036854771712", "6000000000");
  v1("box", "2000000000", "500000000");
  expect_budget(root, "the limit of cgroup /box", 1.5e9);
  std::filesystem::remove_all(root);
}

// A 2-D scene of 1.92e7 particles at 1.7 kB each and 50 MB besides: 32.7 GB.
run::Estimate large_plate(double fixed) {
  run::Estimate e;
  e.scene_name = "plate";
  e.dimension = 2;
  e.particles = 1.92e7;
  e.memory_per_particle = 1700;
  e.memory_bytes = fixed + e.particles * e.memory_per_particle;
  return e;
}

// The refusal's advice: the smallest spacing factor (in tenths) whose prediction, the fixed
// part plus the particles' part over factor^dimension, fits 90 % of the budget.
TEST(MemoryRefusal, NamesNeededAvailableAndASpacingFactorThatFits) {
  const double fixed = 50e6;
  run::Estimate e = large_plate(fixed);
  EXPECT_FALSE(run::memory_refusal(e, {e.memory_bytes, "--memory-limit"}, 1.0));
  const auto refusal = run::memory_refusal(e, {8e9, "--memory-limit"}, 1.0);
  ASSERT_TRUE(refusal);
  std::smatch m;
  ASSERT_TRUE(std::regex_match(*refusal, m, std::regex(R"(scene plate needs about 32\.7 GB \(1\.92e\+07 particles x 1\.70 kB\) )"
                                                     R"(but 8\.0 GB are available \(--memory-limit\): use --spacing-factor )"
                                                     R"(([0-9.]+) \(about ([0-9.]+) GB\) or a machine with more memory)")))
      << *refusal;
  const double factor = std::stod(m[1]);
  const auto at = [&](double f) { return fixed + e.particles * e.memory_per_particle / (f * f); };
  EXPECT_LE(at(factor), 0.9 * 8e9);
  EXPECT_GT(at(factor - 0.1), 0.9 * 8e9);
  EXPECT_NEAR(std::stod(m[2]), at(factor) / 1e9, 0.05);
  // Given with --spacing-factor 2 already, the advice is the total factor.
  const auto twice = run::memory_refusal(e, {8e9, "--memory-limit"}, 2.0);
  ASSERT_TRUE(twice);
  EXPECT_NE(twice->find(fmt::format("--spacing-factor {:g} ", 2 * factor)), std::string::npos) << *twice;
}

// --low-memory is offered first when the scene without its stored pairs fits 90 % of the
// budget, with what it would then need; not when it would not fit.
TEST(MemoryRefusal, OffersLowMemoryWhenThatAloneFits) {
  run::Estimate e = large_plate(50e6);
  e.pair_bytes_per_particle = 900;  // 18.9 GB less 80 % of the pairs
  const auto tight = run::memory_refusal(e, {8e9, "--memory-limit"}, 1.0);
  ASSERT_TRUE(tight);
  EXPECT_EQ(tight->find("--low-memory"), std::string::npos) << "18.9 GB does not fit 8: " << *tight;
  EXPECT_NE(tight->find(": use --spacing-factor "), std::string::npos) << *tight;
  EXPECT_DOUBLE_EQ(run::low_memory_bytes(e), e.memory_bytes - 0.8 * e.particles * 900);
  const auto roomy = run::memory_refusal(e, {25e9, "--memory-limit"}, 1.0);
  ASSERT_TRUE(roomy);
  EXPECT_NE(roomy->find(": use --low-memory (about 18.9 GB; the same results, 10-30 % more time per step), "
                        "--spacing-factor "),
            std::string::npos)
      << *roomy;
  EXPECT_NE(roomy->find(" or a machine with more memory"), std::string::npos) << *roomy;
  e.pair_bytes_per_particle = 0;  // an estimate made with --low-memory
  const auto made_low = run::memory_refusal(e, {25e9, "--memory-limit"}, 1.0);
  ASSERT_TRUE(made_low);
  EXPECT_EQ(made_low->find("--low-memory"), std::string::npos) << *made_low;
}

TEST(DiskVerdict, RefusesWhatCannotFitAndWarnsWhenLittleWouldBeLeft) {
  run::Estimate e;
  e.frames = 100;
  e.frame_bytes = 1e6;
  e.output_bytes = 1e8;
  e.output_bytes_uncompressed = 2e8;
  const auto refused = run::disk_verdict(e, 0.99e8, "out/x");
  ASSERT_TRUE(refused);
  EXPECT_TRUE(refused->refuse);
  EXPECT_NE(refused->message.find("would write at least 0.1 GB into out/x (100 frames of 1 MB or more)"),
            std::string::npos) << refused->message;
  const auto warned = run::disk_verdict(e, 2.1e8, "out/x");
  ASSERT_TRUE(warned);
  EXPECT_FALSE(warned->refuse);
  EXPECT_EQ(warned->message.rfind("warning: ", 0), 0u) << warned->message;
  EXPECT_FALSE(run::disk_verdict(e, 2.3e8, "out/x"));
}

}  // namespace
}  // namespace anvil
