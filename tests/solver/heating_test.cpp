// Taylor-Quinney heating (heating.cpp): a particle whose committed return map made the
// plastic increment dep = plastic_strain_rate dt warms by beta sigma_y dep / (rho cp), with
// sigma_y the flow stress of its own body's model at its end-of-step state, written out
// here (perfect plasticity: Y0; Johnson-Cook: (A + B eps^n)(1 + C ln(epsdot/eps0))(1 - T*^m)).
// Bodies of different models, heat capacities and Taylor-Quinney shares are stored side by
// side, their materials in another order than the bodies, so each body must read its own.
#include "anvil/passes.hpp"
#include "support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace anvil {
namespace {

constexpr double dx = 1e-3;

// Material 0: the paper's steel, cp 477, beta 0.9. Material 1: Johnson-Cook copper, cp 383,
// beta 0.85. Material 2: an elastic aluminium.
std::vector<Material> materials() {
  Material steel = test::steel();
  steel.specific_heat = 477.0;
  steel.taylor_quinney = 0.9;
  Material copper = test::copper();
  copper.taylor_quinney = 0.85;
  return {steel, copper, test::aluminium()};
}

// Body 0 copper (material 1), body 1 steel (material 0), body 2 aluminium (material 2), four
// particles each, with the plastic state the return map would leave: particle k of each
// body at plastic strain 0.1 + 0.2 k, temperature 300 + 150 k K, strain rate 0 for k = 0,
// else 2e4 k /s.
Particles<2> three_bodies(const std::vector<Material>& mats) {
  std::vector<BodyParticles> bodies;
  const int material_of_body[] = {1, 0, 2};
  for (int b = 0; b < 3; ++b)
    bodies.push_back(test::box_body(2, Vec3(0, 5e-3 * b, 0), Vec3(4e-3, 5e-3 * b + dx, 0), dx,
                                    material_of_body[b]));
  std::vector<double> rho0;
  for (int b = 0; b < 3; ++b)
    rho0.push_back(mats[static_cast<std::size_t>(material_of_body[b])].density);
  auto p = test::particles_from<2>(bodies, rho0);
  test::plastic_strain(p).resize(p.size());
  test::plastic_strain_rate(p).resize(p.size());
  test::temperature(p).resize(p.size());
  for (const auto& body : p.bodies)
    for (std::size_t i = body.begin; i < body.end; ++i) {
      const double k = static_cast<double>(i - body.begin);
      p.rho[i] *= 1.0 + 0.01 * k;  // the rise divides by the particle's density
      test::plastic_strain(p)[i] = 0.1 + 0.2 * k;
      test::plastic_strain_rate(p)[i] = 2e4 * k;
      test::temperature(p)[i] = 300.0 + 150.0 * k;
    }
  return p;
}

double johnson_cook(const JohnsonCookStrength& jc, double eps, double rate, double T) {
  const double homologous = (T - jc.room_temperature) / (jc.melt_temperature - jc.room_temperature);
  return (jc.A + jc.B * std::pow(eps, jc.n)) *
         (1.0 + jc.C * std::log(rate / jc.reference_strain_rate)) *
         (1.0 - std::pow(homologous, jc.m));
}

TEST(Heating, TaylorQuinneyRiseOfEachBodysModel) {
  const auto mats = materials();
  auto p = three_bodies(mats);
  const auto before = test::temperature(p);
  const double dt = 2e-7;  // dep up to 0.012: rises of 0.3-1.7 K
  heat_from_plastic_work(p, mats, dt, test::plastic_fields(p), test::temperature(p));

  const auto& jc = std::get<JohnsonCookStrength>(mats[1].strength);
  const double Y0 = std::get<PerfectPlasticStrength>(mats[0].strength).yield_stress;
  std::size_t heated = 0;
  for (std::size_t b = 0; b < 3; ++b) {
    const auto& body = p.bodies[b];
    for (std::size_t i = body.begin; i < body.end; ++i) {
      const double dep = test::plastic_strain_rate(p)[i] * dt;
      double expected = 0.0;
      if (b == 0 && dep > 0.0) {
        const double y = johnson_cook(jc, test::plastic_strain(p)[i], test::plastic_strain_rate(p)[i], before[i]);
        expected = mats[1].taylor_quinney * y * dep / (p.rho[i] * mats[1].specific_heat);
      } else if (b == 1 && dep > 0.0) {
        expected = mats[0].taylor_quinney * Y0 * dep / (p.rho[i] * mats[0].specific_heat);
      }
      heated += expected > 0.0;
      // The rise is read as a difference of temperatures near 300-750 K, each good to
      // 1.1e-13 K (half an ulp); the rise itself to a few 1e-16 relative.
      EXPECT_NEAR(test::temperature(p)[i] - before[i], expected, 1e-12)
          << "body " << b << ", particle " << i;
    }
  }
  EXPECT_EQ(heated, 6u);
}

// The return map and the heating in sequence: a steel particle whose trial stress is 1.5 Y0
// in von Mises terms returns with dep = (1.5 Y0 - Y0) / (3G) and warms by
// beta Y0 dep / (rho cp). Over all bodies, copper's Johnson-Cook ones too, the heat
// sum_i m_i cp_i dT_i is beta times the plastic work the map reports, body by body.
TEST(Heating, HeatIsTaylorQuinneyShareOfThePlasticWork) {
  const auto mats = materials();
  auto p = three_bodies(mats);
  for (std::size_t i = 0; i < p.size(); ++i) {
    test::plastic_strain(p)[i] = 0.0;
    test::plastic_strain_rate(p)[i] = 0.0;
  }
  const double Y0 = std::get<PerfectPlasticStrength>(mats[0].strength).yield_stress;
  const Mat3 uniaxial = Eigen::Vector3d(2.0 / 3.0, -1.0 / 3.0, -1.0 / 3.0).asDiagonal();
  for (std::size_t i = 0; i < p.size(); ++i) p.S[i] = stress_components<2>(1.5 * Y0 * uniaxial);  // sigma_eq 900 MPa
  const auto before = test::temperature(p);
  const double dt = 1e-8;
  const double work = return_map(p, mats, dt, test::plastic_fields(p), &test::temperature(p));
  heat_from_plastic_work(p, mats, dt, test::plastic_fields(p), test::temperature(p));

  double heat = 0.0, heat_over_beta = 0.0;
  for (std::size_t b = 0; b < 3; ++b) {
    const Material& mat = mats[static_cast<std::size_t>(p.bodies[b].material)];
    for (std::size_t i = p.bodies[b].begin; i < p.bodies[b].end; ++i) {
      const double q = p.m[i] * mat.specific_heat * (test::temperature(p)[i] - before[i]);
      heat += q;
      heat_over_beta += q / mat.taylor_quinney;
    }
  }
  const auto& steel = p.bodies[1];
  const double dep = 0.5 * Y0 / (3.0 * mats[0].shear_modulus);
  for (std::size_t i = steel.begin; i < steel.end; ++i) {
    EXPECT_NEAR(test::plastic_strain(p)[i], dep, 1e-15) << i;
    const double expected = mats[0].taylor_quinney * Y0 * dep / (p.rho[i] * mats[0].specific_heat);
    EXPECT_NEAR(test::temperature(p)[i] - before[i], expected, 1e-12) << i;  // as above
  }
  EXPECT_GT(heat, 0.0);
  // Rises of 0.1-1 K read from temperatures near 300-750 K, each to 1.1e-13 K: the sum is
  // good to about 1e-12 relative.
  EXPECT_NEAR(heat_over_beta, work, 1e-11 * work);
}

}  // namespace
}  // namespace anvil
