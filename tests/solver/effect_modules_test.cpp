// The effects as modules (effects/): what each module declares (fields, stages, neighbour
// reads) against what the solver holds, the one rule set, and the gravity module, whose
// physics is checked against free fall and against a body resting on a plane.
#include "anvil/geometry/analytic.hpp"
#include "anvil/rules.hpp"
#include "anvil/solver.hpp"
#include "support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace anvil {
namespace {

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// An aluminium block (elastic, linear EOS: p = 0 at rest) of 10 x 6 particles, dx = 1 mm.
SimulationConfig block(int dim) {
  SimulationConfig c;
  c.dimension = dim;
  c.materials = {test::aluminium()};
  const double dx = 1e-3;
  const Vec3 hi = dim == 2 ? Vec3(10e-3, 6e-3, 0) : Vec3(6e-3, 4e-3, 4e-3);
  c.bodies = {test::box_body(dim, Vec3::Zero(), hi, dx)};
  c.time.end_time = 1.0;
  return c;
}

SimulationConfig everything_on(int dim) {
  SimulationConfig c = block(dim);
  c.materials = {test::copper()};
  c.targets = {{"floor", geometry::make_plane(dim, Vec3(0, -1e-3, 0), Vec3::UnitY())}};
  c.effects.energy = EnergyEquation{};
  c.effects.viscosity = ArtificialViscosity{.compression_switch = true};
  c.effects.correction = KernelCorrection{};
  c.effects.boundary = BoundaryDetection{};
  c.effects.contact = PenaltyContact{.allow_initial_penetration = true, .friction = Friction{0.2}};
  c.effects.xsph = Xsph{};
  c.effects.artificial_stress = ArtificialStress{};
  c.effects.heating = Heating{};
  c.effects.gravity = Gravity{Vec3(0, -9.81, 0)};
  return c;
}

// Every field a stage reads from neighbours is one the solver holds: what the halo exchange
// of a distributed run sends exists ("correction": the kernel correction's coefficients,
// held by its module). And every module that runs owns what it publishes.
TEST(EffectModules, NeighbourReadsAreRegisteredFields) {
  for (int dim : {2, 3}) {
    for (bool consistent : {false, true}) {
      SimulationConfig c = everything_on(dim);
      c.effects.correction->consistent_momentum = consistent;
      const auto s = Solver::create(c);
      const std::vector<std::string> fields = s->particle_fields();
      for (const auto& stage : s->stages())
        for (const auto& read : stage.neighbour_reads)
          EXPECT_TRUE(read == "correction" ? contains(s->effects(), "correction") : contains(fields, read))
              << stage.name << " reads '" << read << "', which no module registers";
      for (const char* f : {"plastic_strain", "temperature", "viscous_heating", "e_start", "colour_ratio",
                            "is_boundary", "contact_force", "penetration", "friction_traction",
                            "contact_allowance", "xsph_velocity", "artificial_stress"})
        EXPECT_TRUE(contains(fields, f)) << f;
      const auto effects = s->effects();
      for (const char* e : {"plasticity", "heating", "viscosity", "artificial_stress", "energy", "correction",
                            "boundary", "contact", "gravity", "xsph"})
        EXPECT_TRUE(contains(effects, e)) << e;
    }
  }
}

// The fused pair pass names its parts; the consistent momentum carries the viscosity and
// leaves the energy equation and XSPH to passes of their own.
TEST(EffectModules, PairPassListsItsParts) {
  SimulationConfig c = everything_on(2);
  auto s = Solver::create(c);
  const int pair = s->stage_of("momentum");
  ASSERT_GE(pair, 0);
  const StageInfo info = s->stages()[static_cast<std::size_t>(pair)];
  EXPECT_EQ(info.name, "pair_forces");
  EXPECT_EQ(info.parts, (std::vector<std::string>{"momentum", "artificial_viscosity", "energy_equation", "xsph"}));
  EXPECT_EQ(s->stage_of("artificial_viscosity"), pair);
  EXPECT_EQ(s->stage_of("energy_equation"), pair);
  EXPECT_EQ(s->stage_of("xsph"), pair);

  c.effects.correction->consistent_momentum = true;
  s = Solver::create(c);
  const int consistent = s->stage_of("momentum");
  ASSERT_GE(consistent, 0);
  const StageInfo carried = s->stages()[static_cast<std::size_t>(consistent)];
  EXPECT_EQ(carried.name, "pair_forces");
  EXPECT_EQ(carried.parts, (std::vector<std::string>{"momentum", "artificial_viscosity"}));
  EXPECT_EQ(s->stage_of("artificial_viscosity"), consistent);
  EXPECT_LT(consistent, s->stage_of("energy_equation"));
  EXPECT_LT(consistent, s->stage_of("xsph"));
  for (const char* field : {"correction", "v", "c", "L"})  // what the halo sends before it
    EXPECT_NE(std::find(carried.neighbour_reads.begin(), carried.neighbour_reads.end(), field),
              carried.neighbour_reads.end()) << field;
}

// An effect that is off has no module, no field and no stage.
TEST(EffectModules, NothingOfAnEffectThatIsOff) {
  const auto s = Solver::create(block(2));
  EXPECT_TRUE(s->effects().empty());
  const std::vector<std::string> core{"x", "v", "x0", "m", "rho", "e", "S", "h", "spacing", "body", "id",
                                      "x_at_build", "p", "c", "L", "a", "drho", "de", "dS"};
  EXPECT_EQ(s->particle_fields(), core);
  for (const auto& stage : s->stages()) EXPECT_NE(stage.name, "gravity");
}

// One rule set: the solver refuses what the scene refuses, with the same key and words.
TEST(EffectModules, OneRuleSetForSceneAndSolver) {
  SimulationConfig c = block(2);
  c.materials = {test::copper()};  // Johnson-Cook and Mie-Gruneisen: needs heating and energy
  const std::vector<ConfigProblem> problems = check_combinations(c, 0);
  ASSERT_EQ(problems.size(), 2u);
  try {
    Solver::create(c);
    FAIL() << "expected the solver to refuse";
  } catch (const std::invalid_argument& e) {
    for (const auto& p : problems) EXPECT_NE(std::string(e.what()).find(p.key + ": " + p.message), std::string::npos);
  }
}

// Free fall: a stress-free body under g keeps every internal force zero (its velocity stays
// uniform, bit for bit, so the velocity gradient is zero and p(rho0) = 0), and the leapfrog
// is exact for a constant acceleration: v = g t and x = x0 + g t^2 / 2 up to round-off
// (1e-9 relative: ~1e3 steps of additions of 1e-16 relative error each). The ledger counts
// g's work, so kinetic = body_force_work and the balance error stays at round-off.
TEST(Gravity, FreeFallIsExact) {
  for (int dim : {2, 3}) {
    SimulationConfig c = block(dim);
    c.effects.gravity = Gravity{dim == 2 ? Vec3(3.0, -9.81, 0) : Vec3(3.0, -9.81, 1.5)};
    c.time.fixed_dt = 1e-7;
    const auto s = Solver::create(c);
    EXPECT_TRUE(s->runs("gravity"));
    for (int k = 0; k < 1000; ++k) s->step();
    const double t = s->time();
    const Vec3 g = c.effects.gravity->acceleration;
    const auto fields = s->fields();
    const auto& v = std::find_if(fields.begin(), fields.end(), [](const FieldView& f) { return f.name == "velocity"; })->values;
    const auto& u = std::find_if(fields.begin(), fields.end(), [](const FieldView& f) { return f.name == "displacement"; })->values;
    for (std::size_t i = 0; i < s->particle_count(); ++i)
      for (int d = 0; d < dim; ++d) {
        EXPECT_NEAR(v[3 * i + d], g[d] * t, 1e-9 * g.norm() * t);
        EXPECT_NEAR(u[3 * i + d], 0.5 * g[d] * t * t, 1e-9 * g.norm() * t * t);
      }
    const EnergyBalance e = s->energy();
    ASSERT_TRUE(e.body_force_work.has_value());
    EXPECT_NEAR(e.kinetic, *e.body_force_work, 1e-9 * e.kinetic);
    EXPECT_LT(e.balance_error, 1e-9);
  }
}

// A block set on a rigid plane settles on it: averaged over many periods of its bounce on
// the penalty springs, the plane carries the block's weight m g (momentum balance: the
// mean reaction is m g minus the change of the block's momentum over the window, whose
// bound, m times twice the bounce's velocity amplitude g / omega, is under 0.1 % of the
// weight's impulse here; 1 % allows for the elastic waves the landing starts).
TEST(Gravity, BlockOnPlaneCarriesItsWeight) {
  for (int dim : {2, 3}) {
    SimulationConfig c = block(dim);
    // The bottom layer's centres lie R = dx/2 above the plane: touching, not penetrating.
    c.targets = {{"floor", geometry::make_plane(dim, Vec3::Zero(), Vec3::UnitY())}};
    c.effects.contact = PenaltyContact{};
    c.effects.viscosity = ArtificialViscosity{};
    c.effects.gravity = Gravity{Vec3(0, -9.81, 0)};
    double mass = 0;
    for (double vol : c.bodies[0].volumes) mass += vol * c.materials[0].density;
    const auto s = Solver::create(c);
    for (int k = 0; k < 2000; ++k) s->step();
    double impulse = 0, duration = 0;
    for (int k = 0; k < 2000; ++k) {
      const double dt = s->dt();
      s->step();
      impulse += s->reactions()[0].force.y() * dt;  // on the target: minus the contact forces
      duration += dt;
    }
    EXPECT_NEAR(-impulse / duration, mass * 9.81, 0.01 * mass * 9.81) << dim << "-D";
    EXPECT_LT(s->energy().balance_error, 0.01);
  }
}

}  // namespace
}  // namespace anvil
