// Short scenes through Solver::create: the step the configuration builds, momentum
// conservation between two bodies, the same state on one and two threads, and frames in
// the scene's particle order. The block dropped on a plane is in drop_test.cpp.
#include "anvil/solver.hpp"
#include "block_on_plane.hpp"
#include "support.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace anvil {
namespace {

using test::block_on_plane;
using test::field;

bool has(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}
std::vector<std::string> field_names(const Solver& s) {
  std::vector<std::string> names;
  for (const auto& f : s.fields()) names.push_back(f.name);
  return names;
}

TEST(SolverStages, ElasticOnlyHasNoPlasticity) {
  SimulationConfig c = block_on_plane(2, 10.0, false);
  c.effects.correction.reset();
  const auto s = Solver::create(c);
  const auto stages = s->stages();
  const auto names = field_names(*s);
  for (const char* st : {"plasticity", "heating", "kernel_correction", "xsph",
                         "artificial_stress"})
    EXPECT_FALSE(s->runs(st)) << st;
  for (const char* f : {"plastic_strain", "plastic_strain_rate", "temperature", "correction_fallback"})
    EXPECT_FALSE(has(names, f)) << f;
  for (const char* st : {"kick_drift", "neighbours", "boundary_detection", "equation_of_state",
                         "velocity_gradient_continuity", "stress_rate", "advance_state", "momentum",
                         "artificial_viscosity", "energy_equation", "penalty_contact", "kick",
                         "energy_balance", "time_step"})
    EXPECT_TRUE(s->runs(st)) << st;
  for (const char* f : {"position", "velocity", "displacement", "body", "density", "pressure",
                        "von_mises", "stress", "boundary", "contact_force", "penetration"})
    EXPECT_TRUE(has(names, f)) << f;
}

TEST(SolverStages, EffectsAddTheirStagesInOrder) {
  SimulationConfig c = block_on_plane(2, 10.0, true);
  c.materials[0].strength = JohnsonCookStrength{90e6, 292e6, 0.31, 0.025, 1.09, 1.0, 1356, 298};
  c.materials[0].specific_heat = 383;
  c.effects.heating = Heating{};
  c.effects.xsph = Xsph{};
  c.effects.artificial_stress = ArtificialStress{};
  c.effects.contact->friction = Friction{0.2};
  const auto s = Solver::create(c);
  const auto stages = s->stages();
  auto pos = [&](const std::string& n) {
    const int k = s->stage_of(n);
    EXPECT_GE(k, 0) << n << " is not run";
    return k;
  };
  EXPECT_LT(pos("kick_drift"), pos("neighbours"));
  EXPECT_LT(pos("neighbours"), pos("kernel_correction"));
  // The correction's coefficients and the boundary detection run in the rates' pass, each
  // particle's just before its velocity gradient.
  EXPECT_EQ(pos("kernel_correction"), pos("velocity_gradient_continuity"));
  EXPECT_EQ(pos("boundary_detection"), pos("velocity_gradient_continuity"));
  const StageInfo& rates = stages[static_cast<std::size_t>(pos("velocity_gradient_continuity"))];
  EXPECT_EQ(rates.name, "rates");
  EXPECT_EQ(rates.parts,
            (std::vector<std::string>{"kernel_correction", "boundary_detection", "velocity_gradient_continuity"}));
  EXPECT_LT(pos("velocity_gradient_continuity"), pos("stress_rate"));
  EXPECT_LT(pos("boundary_detection"), pos("penalty_contact"));
  EXPECT_LT(pos("momentum"), pos("artificial_stress"));
  EXPECT_LT(pos("xsph"), pos("kick"));
  // The staggered leapfrog: rho and S advance with the rates of v^{n+1/2}, the return map and
  // the pressure act on the advanced state, and the forces come from it.
  EXPECT_LT(pos("stress_rate"), pos("advance_state"));
  EXPECT_LT(pos("advance_state"), pos("plasticity"));
  EXPECT_LT(pos("plasticity"), pos("heating"));
  EXPECT_LT(pos("heating"), pos("equation_of_state"));
  EXPECT_LT(pos("equation_of_state"), pos("momentum"));
  const auto names = field_names(*s);
  for (const char* f : {"plastic_strain", "temperature", "friction_traction", "internal_energy"})
    EXPECT_TRUE(has(names, f)) << f;
  while (s->time() < 3e-6) s->step();  // every stage runs, through the impact
  EXPECT_TRUE(std::isfinite(s->energy().kinetic));
  // Steel with Johnson-Cook copper strength at 10 m/s (rho c v ~ 0.4 GPa > A = 90 MPa) yields
  // at the contact, and Taylor-Quinney heating warms exactly where it yields.
  const auto fields = s->fields();
  const auto& ep = field(fields, "plastic_strain");
  const auto& T = field(fields, "temperature");
  double max_ep = 0;
  for (std::size_t i = 0; i < s->particle_count(); ++i) {
    max_ep = std::max(max_ep, ep.values[i]);
    EXPECT_EQ(ep.values[i] > 0.0, T.values[i] > c.materials[0].initial_temperature) << i;
  }
  EXPECT_GT(max_ep, 0.0);
  EXPECT_GT(s->energy().plastic_work, 0.0);
  EXPECT_LT(s->energy().friction_work, 0.0);  // friction only dissipates
}

TEST(SolverStages, BadCombinationsFailAtCreate) {
  SimulationConfig c = block_on_plane(2, 10.0, true);
  c.effects.energy.reset();  // Mie-Gruneisen needs it
  c.bodies[0].positions[0].z() = 1.0;
  try {
    Solver::create(c);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("effects.energy"), std::string::npos) << what;
    EXPECT_NE(what.find("z = 0"), std::string::npos) << what;  // all problems reported at once
  }
}

// Two bodies (different materials) collide with no target: every internal force is a
// symmetric pair term, so total momentum stays at its initial value to round-off. All SPH
// effects are on. Tolerance: 1e-12 of sum m |v| (a few hundred steps of sums of ~1e2 terms
// each; observed ~1e-15).
void colliding_bodies_conserve_momentum(int dim) {
  SimulationConfig c;
  c.dimension = dim;
  Material copper = test::steel();
  copper.name = "copper";
  copper.density = 8930;
  copper.shear_modulus = 47e9;
  copper.eos = MieGruneisenEos{3940, 1.49, 1.96};
  copper.strength = PerfectPlasticStrength{250e6};
  c.materials = {test::steel(), copper};
  const double dx = dim == 2 ? 0.5e-3 : 1e-3;
  const double z = dim == 2 ? 0.0 : 4e-3;
  BodyParticles a = test::box_body(dim, Vec3(0, 0, 0), Vec3(6e-3, 4e-3, z), dx, 0);
  BodyParticles b = test::box_body(dim, Vec3(6.5e-3, 1e-3, 1e-3), Vec3(10.5e-3, 7e-3, z + 1e-3), dx, 1);
  a.velocity = Vec3(150, 20, dim == 2 ? 0 : 10);
  b.velocity = Vec3(-100, -30, 0);
  c.bodies = {a, b};
  c.effects.energy = EnergyEquation{};
  c.effects.viscosity = ArtificialViscosity{};
  c.effects.correction = KernelCorrection{};
  c.effects.boundary = BoundaryDetection{};
  c.effects.artificial_stress = ArtificialStress{};
  c.effects.xsph = Xsph{};
  c.time.end_time = 1.0;
  const auto s = Solver::create(c);
  auto momentum = [&] {
    const auto fields = s->fields();
    const auto& v = field(fields, "velocity");
    Vec3 P = Vec3::Zero();
    double scale = 0;
    std::size_t i = 0;
    for (const auto& body : c.bodies)
      for (std::size_t k = 0; k < body.positions.size(); ++k, ++i) {
        const double m = c.materials[static_cast<std::size_t>(body.material)].density * body.volumes[k];
        const Vec3 vi(v.values[3 * i], v.values[3 * i + 1], v.values[3 * i + 2]);
        P += m * vi;
        scale += m * vi.norm();
      }
    return std::make_pair(P, scale);
  };
  const auto [P0, scale] = momentum();
  for (int n = 0; n < (dim == 2 ? 300 : 150); ++n) s->step();
  const Vec3 P1 = momentum().first;
  const auto fields = s->fields();
  const auto& ep = field(fields, "plastic_strain");
  const double max_ep = *std::max_element(ep.values.begin(), ep.values.end());
  std::printf("%d-D: momentum drift %.3g of sum m|v| after %lld steps, t = %.3g s, max plastic strain %.3g\n",
              dim, (P1 - P0).norm() / scale, static_cast<long long>(s->steps()), s->time(), max_ep);
  EXPECT_GT(max_ep, 0.0) << "the bodies should have met and deformed";
  EXPECT_LT((P1 - P0).norm(), 1e-12 * scale);
}

TEST(Momentum, TwoCollidingBodiesConserveMomentum2D) { colliding_bodies_conserve_momentum(2); }
TEST(Momentum, TwoCollidingBodiesConserveMomentum3D) { colliding_bodies_conserve_momentum(3); }

// Gather form: every pass writes only its own particle, so the state after a few steps is
// bitwise the same on 1 and 2 threads (a race or an order-dependent sum would show here).
// 4800 particles, above the threshold from which passes fork threads (particles.hpp).
TEST(Threads, SameStateOnOneAndTwoThreads) {
  auto run = [](int threads) {
    SimulationConfig c = block_on_plane(2, 50.0, true);
    c.bodies[0] = test::box_body(2, Vec3(0, 0.01e-3, 0), Vec3(40e-3, 30.01e-3, 0), 0.5e-3);
    c.bodies[0].velocity = Vec3(5, -50, 0);
    c.effects.contact->friction = Friction{0.2};
    c.effects.xsph = Xsph{};
    c.effects.artificial_stress = ArtificialStress{};
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    const auto s = Solver::create(c);
    for (int n = 0; n < 30; ++n) s->step();
    omp_set_num_threads(before);
    const auto fields = s->fields();
    return std::make_pair(std::vector<double>(field(fields, "position").values.begin(),
                                              field(fields, "position").values.end()),
                          std::vector<double>(field(fields, "stress").values.begin(),
                                              field(fields, "stress").values.end()));
  };
  const auto one = run(1), two = run(2);
  EXPECT_TRUE(one.first == two.first);
  EXPECT_TRUE(one.second == two.second);
}

// Without the pairs stored (--low-memory), every pass evaluates a particle's pairs as the
// neighbour refresh does (pair_kernel.hpp): the same state bit for bit with every effect
// that reads the pairs on (the kernel correction with the plain and the consistent force,
// the boundary detection, viscosity, the energy equation, XSPH, artificial stress, contact
// with friction and the spread of its force), in a sixth of the pair slots' bytes (4 of 24
// per slot; 5x is the assertion, for the allocator's rounding).
void same_state_without_stored_pairs(int dim, bool consistent) {
  auto run = [&](bool store) {
    SimulationConfig c = block_on_plane(dim, 50.0, true);
    c.bodies[0].velocity = Vec3(5, -50, 0);
    c.effects.correction->consistent_momentum = consistent;
    c.effects.contact->friction = Friction{0.2};
    c.effects.contact->spread = true;
    c.effects.xsph = Xsph{};
    if (!consistent) c.effects.artificial_stress = ArtificialStress{};
    c.store_pairs = store;
    const auto s = Solver::create(c);
    for (int n = 0; n < 30; ++n) s->step();
    std::vector<std::vector<double>> values;
    for (const auto& f : s->fields()) values.emplace_back(f.values.begin(), f.values.end());
    std::size_t slots = 0;
    for (const auto& [part, bytes] : s->memory_use())
      if (part == "neighbour pair slots") slots = bytes;
    return std::make_tuple(values, slots, s->max_penetration());
  };
  const auto [stored, stored_slots, stored_penetration] = run(true);
  const auto [evaluated, evaluated_slots, evaluated_penetration] = run(false);
  ASSERT_GT(stored_penetration, 0.0) << "the block should be in contact";
  ASSERT_EQ(stored.size(), evaluated.size());
  for (std::size_t k = 0; k < stored.size(); ++k) EXPECT_TRUE(stored[k] == evaluated[k]) << "field " << k;
  EXPECT_EQ(stored_penetration, evaluated_penetration);
  EXPECT_LT(5 * evaluated_slots, stored_slots);
}

TEST(LowMemory, SameStateWithThePairsEvaluatedInThePasses2D) { same_state_without_stored_pairs(2, false); }
TEST(LowMemory, SameStateWithThePairsEvaluatedInThePasses3D) { same_state_without_stored_pairs(3, false); }
TEST(LowMemory, SameStateWithTheConsistentForce3D) { same_state_without_stored_pairs(3, true); }

// The passes' scratch (Particles::Scratch: volumes, the plain pass's stress arrays, the
// viscosity's scalars) is kept from one step to the next and carries nothing between them:
// a solver that frees it after every step, as a run does before its frames, steps to the
// same bits. Plain force (its stress arrays) and consistent force, viscosity on in both.
void scratch_carries_no_state(int dim, bool consistent) {
  auto run = [&](bool release) {
    SimulationConfig c = test::block_on_plane(dim, 50.0, true);
    c.effects.correction->consistent_momentum = consistent;
    const auto s = Solver::create(c);
    std::vector<std::size_t> held;
    for (int n = 0; n < 20; ++n) {
      s->step();
      for (const auto& [part, bytes] : s->memory_use())
        if (part == "pass scratch") held.push_back(bytes);
      if (release) s->release_until_next_step();
    }
    std::vector<std::vector<double>> values;
    for (const auto& f : s->fields()) values.emplace_back(f.values.begin(), f.values.end());
    return std::make_tuple(values, held, s->particle_count());
  };
  const auto [kept, kept_bytes, n] = run(false);
  const auto [released, released_bytes, n_released] = run(true);
  ASSERT_EQ(kept.size(), released.size());
  for (std::size_t k = 0; k < kept.size(); ++k) EXPECT_TRUE(kept[k] == released[k]) << "field " << k;
  ASSERT_EQ(kept_bytes.size(), 20u);
  // Held after every step (the volumes at least: 8 B a particle), and no more than the
  // largest set of arrays a pass fills (the plain pass's two Dim x Dim arrays, the volumes,
  // the viscosity's four scalars and share: 2 Dim^2 + 6 doubles a particle).
  for (const std::size_t b : kept_bytes) {
    EXPECT_GE(b, 8 * n);
    EXPECT_LE(b, (2 * dim * dim + 6) * 8 * n);
  }
}

TEST(PassScratch, CarriesNoStateBetweenSteps2D) { scratch_carries_no_state(2, false); }
TEST(PassScratch, CarriesNoStateBetweenSteps3D) { scratch_carries_no_state(3, true); }

// The solver stores the particles of each body in cell order (reordered every few neighbour
// builds), but output stays in the scene's order: point ids in frames never change. Two bodies
// whose fill order (x fastest, then y) is far from cell order, checked at the start (exactly)
// and after enough steps for several rebuilds (position - displacement = initial position).
TEST(ParticleOrder, FieldsStayInSceneOrder) {
  SimulationConfig c = block_on_plane(2, 50.0, true);
  BodyParticles upper = test::box_body(2, Vec3(0, 6e-3, 0), Vec3(4e-3, 9e-3, 0), 0.25e-3);
  upper.velocity = Vec3(0, -80, 0);
  c.bodies.push_back(upper);
  std::vector<double> initial, body;
  for (std::size_t b = 0; b < c.bodies.size(); ++b)
    for (const auto& x : c.bodies[b].positions) {
      initial.insert(initial.end(), {x.x(), x.y(), 0.0});
      body.push_back(static_cast<double>(b));
    }
  const auto s = Solver::create(c);
  auto fields = s->fields();
  const auto& x0 = field(fields, "position").values;
  EXPECT_TRUE(std::equal(x0.begin(), x0.end(), initial.begin(), initial.end()));
  const auto& b0 = field(fields, "body").values;
  EXPECT_TRUE(std::equal(b0.begin(), b0.end(), body.begin(), body.end()));
  for (int n = 0; n < 500; ++n) s->step();
  fields = s->fields();
  const auto& x = field(fields, "position").values;
  const auto& u = field(fields, "displacement").values;
  double largest = 0;
  for (std::size_t k = 0; k < initial.size(); ++k) {
    EXPECT_NEAR(x[k] - u[k], initial[k], 1e-15) << "value " << k;
    largest = std::max(largest, std::abs(u[k]));
  }
  EXPECT_GT(largest, c.bodies[0].spacing) << "long enough for a dozen list builds and a second reordering";
  const auto& b1 = field(fields, "body").values;
  EXPECT_TRUE(std::equal(b1.begin(), b1.end(), body.begin(), body.end()));
}

// The list is built again once some particle has moved half the skin (0.2 h) since the last
// build: a block in free flight at speed v, every particle moving v dt a step, is built again
// every k steps, k the first count of steps whose travel exceeds 0.1 h; a block at rest
// never. What the benchmark's whole-run rows report as builds.
TEST(NeighbourBuilds, FollowTheSkin) {
  for (const double speed : {0.0, 500.0}) {
    SimulationConfig c = test::block_on_plane(2, speed, false);
    c.targets.clear();
    c.effects.contact.reset();
    c.effects.viscosity.reset();
    c.time.fixed_dt = 2e-8;
    const double h = c.bodies[0].h_over_spacing * c.bodies[0].spacing;
    const auto solver = Solver::create(c);
    ASSERT_EQ(solver->neighbour_builds(), 1) << "the first build, at create";
    const int steps = 120;
    for (int s = 0; s < steps; ++s) solver->step();
    if (speed == 0.0) {
      EXPECT_EQ(solver->neighbour_builds(), 1) << "a block at rest keeps its list";
      continue;
    }
    const auto k = static_cast<int>(std::floor(0.1 * h / (speed * *c.time.fixed_dt))) + 1;  // 8: 75 / 10 um
    // Round-off in the travel may move a build by a step: within one build of the count.
    EXPECT_NEAR(static_cast<double>(solver->neighbour_builds()), 1.0 + steps / k, 1.0)
        << "a build every " << k << " steps expected";
  }
}

}  // namespace
}  // namespace anvil
