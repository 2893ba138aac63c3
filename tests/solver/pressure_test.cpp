// The equation-of-state pass (pressure.cpp) over three bodies of different materials, stored
// side by side with their materials listed in another order, each particle at a known state
// (rho, e) in compression, at the reference density and in tension. Expected: the linear
// EOS p = K mu, c = sqrt(K / rho0), and the Mie-Gruneisen EOS referenced to the Hugoniot,
//   p = rho0 c0^2 mu (1 + (1 - Gamma0/2) mu) / (1 - (s - 1) mu)^2 + Gamma0 rho0 e  (mu > 0),
//   p = rho0 c0^2 mu + Gamma0 rho0 e                                             (mu <= 0),
// with the isentropic sound speed c^2 = dp/drho|_e + p / rho^2 dp/de|_rho taken here by a
// central difference of that p, and bounded below by c0.
#include "anvil/isa.hpp"
#include "anvil/materials/equation_of_state.hpp"
#include "anvil/passes.hpp"
#include "support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>

namespace anvil {
namespace {

constexpr double dx = 1e-3;

// Material 0: aluminium, linear. Material 1: the paper's steel. Material 2: copper.
std::vector<Material> materials() { return {test::aluminium(), test::steel(), test::copper()}; }

struct State {
  double mu, e;  // rho = rho0 (1 + mu), e in J/kg
};
// Compression (to mu 0.15, the impacts' range), the reference density, tension; with no
// internal energy and with some. At mu = -0.01, e = 3e5 J/kg a metal's pressure is positive
// in tension (Gamma0 rho0 e outweighs rho0 c0^2 mu).
const std::vector<State> states = {{0.0, 0.0},  {0.0, 2e5},   {0.05, 0.0},  {0.15, 0.0},
                                   {0.15, 2e5}, {-0.02, 0.0}, {-0.02, 1e4}, {-0.01, 3e5}};

double expected_pressure(const Material& mat, double rho, double e) {
  const double rho0 = mat.density, mu = rho / rho0 - 1.0;
  if (const auto* linear = std::get_if<LinearEos>(&mat.eos)) return linear->bulk_modulus * mu;
  const auto& mg = std::get<MieGruneisenEos>(mat.eos);
  const double k = rho0 * mg.c0 * mg.c0;
  const double hugoniot = mu > 0.0 ? k * mu * (1.0 + (1.0 - 0.5 * mg.gamma0) * mu) /
                                         std::pow(1.0 - (mg.s - 1.0) * mu, 2)
                                   : k * mu;
  return hugoniot + mg.gamma0 * rho0 * e;
}

double expected_sound_speed(const Material& mat, double rho, double e) {
  if (const auto* linear = std::get_if<LinearEos>(&mat.eos))
    return std::sqrt(linear->bulk_modulus / mat.density);
  const auto& mg = std::get<MieGruneisenEos>(mat.eos);
  const double step = 1e-6 * mat.density;
  const double dp_drho =
      (expected_pressure(mat, rho + step, e) - expected_pressure(mat, rho - step, e)) / (2 * step);
  const double dp_de = mg.gamma0 * mat.density;
  const double c_squared = dp_drho + expected_pressure(mat, rho, e) / (rho * rho) * dp_de;
  return std::sqrt(std::max(c_squared, mg.c0 * mg.c0));
}

template <int Dim>
void each_body_follows_its_equation_of_state() {
  const auto mats = materials();
  const int material_of_body[] = {2, 0, 1};  // copper, aluminium, steel
  std::vector<BodyParticles> bodies;
  std::vector<double> rho0;
  const double n = static_cast<double>(states.size());
  for (int b = 0; b < 3; ++b) {
    bodies.push_back(test::box_body(Dim, Vec3(0, 2 * b * dx, 0), Vec3(n * dx, (2 * b + 1) * dx, dx),
                                    dx, material_of_body[b]));
    rho0.push_back(mats[static_cast<std::size_t>(material_of_body[b])].density);
  }
  auto p = test::particles_from<Dim>(bodies, rho0);
  for (const auto& body : p.bodies) {
    ASSERT_EQ(body.end - body.begin, states.size());
    for (std::size_t i = body.begin; i < body.end; ++i) {
      const State& s = states[i - body.begin];
      p.rho[i] *= 1.0 + s.mu;
      p.e[i] = s.e;
    }
  }
  update_pressure(p, mats);

  std::size_t bounded = 0;
  for (const auto& body : p.bodies) {
    const Material& mat = mats[static_cast<std::size_t>(body.material)];
    const double K = bulk_modulus(mat);
    for (std::size_t i = body.begin; i < body.end; ++i) {
      const std::string where = mat.name + ", state " + std::to_string(i - body.begin);
      // mu = rho/rho0 - 1 is good to 1e-16, so p to 1e-16 K, plus the round-off of a few
      // products: 1e-13 K leaves a wide margin.
      EXPECT_NEAR(p.p[i], expected_pressure(mat, p.rho[i], p.e[i]), 1e-13 * K) << where;
      // The central difference over +-1e-6 rho0: where p is smooth, truncation 1e-12 and
      // round-off 1e-11 of c (measured 1.6e-11); at mu = 0, where the Hugoniot's second
      // derivative jumps from 0 to about 2 rho0 c0^2, 2.5e-7 of c (measured 2.4e-7).
      const double c = expected_sound_speed(mat, p.rho[i], p.e[i]);
      const bool at_kink = states[i - body.begin].mu == 0.0;
      EXPECT_NEAR(p.c[i], c, (at_kink ? 1e-6 : 1e-9) * c) << where;
      // In tension with too little internal energy to make p positive (mu -0.02 with e 0
      // and 1e4) the isentropic c is below c0: the bound holds c at c0 exactly.
      const auto* mg = std::get_if<MieGruneisenEos>(&mat.eos);
      if (mg && p.p[i] < 0.0) {
        EXPECT_EQ(p.c[i], mg->c0) << where;
        ++bounded;
      }
    }
  }
  EXPECT_EQ(bounded, 4u);  // two states each of steel and copper
}

TEST(Pressure, EachBodyFollowsItsEquationOfState2D) {
  each_body_follows_its_equation_of_state<2>();
}
TEST(Pressure, EachBodyFollowsItsEquationOfState3D) {
  each_body_follows_its_equation_of_state<3>();
}

// At the reference density the Hugoniot term vanishes: p = Gamma0 rho0 e and
// c^2 = c0^2 + Gamma0^2 e, in closed form.
TEST(Pressure, MieGruneisenAtTheReferenceDensity) {
  const auto mats = materials();
  auto p =
      test::particles_from<3>(test::box_body(3, Vec3::Zero(), Vec3(2 * dx, dx, dx), dx, 1), 7850.0);
  p.e = {0.0, 2e5};
  update_pressure(p, mats);
  const auto& mg = std::get<MieGruneisenEos>(mats[1].eos);
  EXPECT_EQ(p.p[0], 0.0);
  // Products and quotients of exact inputs: a few ulps.
  EXPECT_NEAR(p.c[0], mg.c0, 1e-15 * mg.c0);
  EXPECT_NEAR(p.p[1], mg.gamma0 * 7850.0 * 2e5, 1e-15 * 3.2e9);
  const double c = std::sqrt(mg.c0 * mg.c0 + mg.gamma0 * mg.gamma0 * 2e5);
  EXPECT_NEAR(p.c[1], c, 1e-15 * c);
}

// The pass takes four Mie-Gruneisen particles at a time: each particle's p and c must have
// the bits of pressure() and sound_speed() for it, whichever lane, thread count and
// instruction set it falls to, over a few thousand random states in compression and tension
// (threaded, the last block short) in two bodies of different metals.
template <int Dim>
void mie_gruneisen_pass_equals_the_functions_to_the_bit() {
  auto p = test::lanes_lattice<Dim>(7850.0);
  const std::size_t split = p.size() / 3;
  const std::vector<Material> metals = {test::steel(), test::copper()};
  p.bodies = {{0, split, 0}, {split, p.size(), 1}};
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> mu(-0.05, 0.2), e(-1e4, 5e5);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.rho[i] = metals[i < split ? 0 : 1].density * (1.0 + mu(rng));
    p.e[i] = e(rng);
  }
  p.rho[7] = metals[0].density;  // exactly the reference density
  const auto same = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  const int runs = test::on_each_isa_and_thread_count([&](Isa isa, int threads) {
    p.p.assign(p.size(), -1.0);
    p.c.assign(p.size(), -1.0);
    update_pressure(p, metals);
    int differing = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Material& mat = metals[i < split ? 0 : 1];
      const auto& eos = std::get<MieGruneisenEos>(mat.eos);
      const double pi = pressure(eos, mat.density, p.rho[i], p.e[i]);
      const double ci = sound_speed(eos, mat.density, p.rho[i], p.e[i]);
      if ((!same(p.p[i], pi) || !same(p.c[i], ci)) && ++differing <= 3)
        ADD_FAILURE() << "particle " << i << " (lane " << i % 4 << "), " << isa_name(isa) << ", " << threads
                      << " threads: p " << p.p[i] << " against " << pi << ", c " << p.c[i] << " against " << ci;
    }
    EXPECT_EQ(differing, 0);
  });
  EXPECT_GE(runs, 2);
}

TEST(Pressure, MieGruneisenPassEqualsTheFunctionsToTheBit2D) {
  mie_gruneisen_pass_equals_the_functions_to_the_bit<2>();
}
TEST(Pressure, MieGruneisenPassEqualsTheFunctionsToTheBit3D) {
  mie_gruneisen_pass_equals_the_functions_to_the_bit<3>();
}

}  // namespace
}  // namespace anvil
