// The pair loops compiled for each instruction set (isa.hpp) give the same state bit for bit:
// the baseline (generic x86-64) and every vector set this CPU supports step the scene with
// every effect on, with the plain and the consistent internal force, in 2-D and 3-D, and
// every observable byte must agree. A set this CPU lacks is skipped, and named.
#include "anvil/isa.hpp"
#include "everything_on.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <tuple>

namespace anvil {
namespace {

using ::testing::HasSubstr;

std::string state_after_steps(SimulationConfig config, Isa isa, int steps) {
  use_isa(isa);
  const auto solver = Solver::create(config);
  for (int s = 0; s < steps; ++s) solver->step();
  return test::observable(*solver);
}

class IsaVariants : public ::testing::TestWithParam<std::tuple<int, bool>> {};

TEST_P(IsaVariants, GiveTheBaselinesStateBitForBit) {
  const auto [dim, consistent] = GetParam();
  SimulationConfig c = test::everything_on(dim);
  c.effects.correction->consistent_momentum = consistent;
  const Isa before = active_isa();
  // 60 steps: the block is in contact, yielding and heating from about step 10.
  const std::string generic = state_after_steps(c, Isa::generic, 60);
  int compared = 0;
  for (const Isa isa : {Isa::avx2, Isa::avx512}) {
    if (!cpu_supports(isa)) {
      std::printf("skipped: this CPU lacks %s\n", std::string(isa_name(isa)).c_str());
      continue;
    }
    EXPECT_TRUE(state_after_steps(c, isa, 60) == generic) << isa_name(isa) << " differs from the baseline";
    ++compared;
  }
  use_isa(before);
  if (compared == 0) GTEST_SKIP() << "this CPU has no vector set beyond the baseline";
}

INSTANTIATE_TEST_SUITE_P(DimensionAndForce, IsaVariants,
                         ::testing::Combine(::testing::Values(2, 3), ::testing::Bool()));

TEST(Isa, AnUnknownOrUnsupportedNameIsRefusedNamingTheVariable) {
  try {
    isa_from_name("sse9");
    FAIL() << "an unknown name was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("ANVIL_ISA='sse9'"));
    EXPECT_THAT(e.what(), HasSubstr("generic, avx2 or avx512"));
  }
  EXPECT_EQ(isa_from_name("generic"), Isa::generic);
  for (const Isa isa : {Isa::avx2, Isa::avx512})
    if (!cpu_supports(isa)) {
      EXPECT_THROW(use_isa(isa), std::runtime_error);
    }
}

}  // namespace
}  // namespace anvil
