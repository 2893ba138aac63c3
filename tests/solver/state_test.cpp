// Solver checkpoints: a solver restored from another's saved state steps on exactly as the
// original does (every output field, the energy ledger, the reactions, the time step, bit
// for bit), with every effect on and a moving target, in 2-D and 3-D. This is the test that
// catches state kept between steps but left out of Solver::write_state.
#include "anvil/geometry/motion.hpp"
#include "anvil/geometry/target.hpp"
#include "anvil/output/checkpoint_file.hpp"
#include "anvil/solver.hpp"
#include "everything_on.hpp"
#include "support.hpp"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace anvil {
namespace {

using ::testing::HasSubstr;
using test::everything_on;
using test::observable;

std::filesystem::path scratch_file(const std::string& name) {
  const auto dir = std::filesystem::path(ANVIL_BINARY_DIR) / "tests" / "solver" / "scratch";
  std::filesystem::create_directories(dir);
  return dir / name;
}

void save(const Solver& s, const std::filesystem::path& file, std::uint64_t scene_hash = 1) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  output::CheckpointWriter w(out, {output::checkpoint_format_version, 0, s.particle_count(), scene_hash}, file);
  s.write_state(w);
  w.finish();
}

void restore(Solver& s, const std::filesystem::path& file) {
  output::CheckpointReader r(file);
  s.read_state(r);
  r.finish();
}

class SolverState : public ::testing::TestWithParam<int> {};

TEST_P(SolverState, ARestoredSolverStepsOnBitForBit) {
  const int dim = GetParam();
  const SimulationConfig config = everything_on(dim);
  const auto file = scratch_file(fmt::format("state_{}d.bin", dim));

  const auto original = Solver::create(config);
  for (int k = 0; k < 40; ++k) original->step();
  // The effects whose state the test is about have all acted by now.
  const EnergyBalance e = original->energy();
  ASSERT_GT(e.plastic_work, 0.0);
  ASSERT_NE(e.friction_work, 0.0);
  ASSERT_NE(e.contact_work, 0.0);
  save(*original, file);

  const auto restored = Solver::create(config);
  const std::string fresh = observable(*restored);
  restore(*restored, file);
  EXPECT_EQ(observable(*restored), observable(*original));
  ASSERT_NE(fresh, observable(*original)) << "the comparison must be able to fail";

  for (int k = 0; k < 60; ++k) {
    original->step();
    restored->step();
  }
  EXPECT_EQ(restored->steps(), 100);
  EXPECT_EQ(observable(*restored), observable(*original));
}

INSTANTIATE_TEST_SUITE_P(Dimensions, SolverState, ::testing::Values(2, 3),
                         [](const auto& info) { return fmt::format("{}d", info.param); });

TEST(SolverState, AStateOfAnotherSceneIsRefusedNamingTheFileAndTheEntry) {
  SimulationConfig small = everything_on(2);
  const auto file = scratch_file("state_small.bin");
  save(*Solver::create(small), file);

  SimulationConfig larger = small;
  larger.bodies[0] = test::box_body(2, Vec3(0, 1e-5, 0), Vec3(12e-3, 5e-3, 0), 0.5e-3);
  const auto other = Solver::create(larger);
  try {
    restore(*other, file);
    FAIL() << "expected CheckpointError";
  } catch (const output::CheckpointError& err) {
    EXPECT_THAT(err.what(), HasSubstr(file.string()));
    EXPECT_THAT(err.what(), HasSubstr("solver.particles.x"));
    EXPECT_THAT(err.what(), HasSubstr("start the run again without --resume"));
  }

  SimulationConfig no_friction = small;
  no_friction.effects.contact->friction.reset();
  EXPECT_THROW(restore(*Solver::create(no_friction), file), output::CheckpointError);
}

}  // namespace
}  // namespace anvil
