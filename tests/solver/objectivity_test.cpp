// Objectivity: a prestressed body in rigid rotation keeps its stress invariants, and its stress
// turns with it (S(t) = R S0 R^T). With the corrected kernel (eq (20)) the SPH velocity
// gradient of the rigid motion is exact at every particle, so the strain rate is zero and
// only the Jaumann spin terms act, boundary particles included. The plain kernel gets a
// spurious strain rate at the boundary, which the last check shows (so the test can fail).
#include "anvil/materials/strength.hpp"
#include "anvil/passes.hpp"
#include "support.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

namespace anvil {
namespace {

struct Disc {
  Particles<2> p;
  NeighbourList<2> nl;
  CorrectionCoefficients<2> rk;
  std::vector<Eigen::Vector2d> x_start;
};

Disc make_disc(double dx, double radius) {
  const BodyParticles box = test::box_body(2, Vec3(-radius, -radius, 0), Vec3(radius, radius, 0), dx);
  BodyParticles b = box;
  b.positions.clear();
  b.volumes.clear();
  for (std::size_t i = 0; i < box.positions.size(); ++i)
    if (box.positions[i].norm() < radius) {
      b.positions.push_back(box.positions[i]);
      b.volumes.push_back(box.volumes[i]);
    }
  Disc d;
  d.p = test::particles_from<2>(b, 7850.0);
  d.x_start = d.p.x;
  return d;
}

// Places the disc at rotation angle theta with velocity omega x r, and evaluates the rates.
void evaluate(Disc& d, double theta, double omega, const std::vector<Material>& mats, bool correct) {
  const Eigen::Rotation2Dd R(theta);
  for (std::size_t i = 0; i < d.p.owned; ++i) {
    d.p.x[i] = R * d.x_start[i];
    d.p.v[i] = omega * Eigen::Vector2d(-d.p.x[i].y(), d.p.x[i].x());
  }
  d.nl.build(d.p.x, d.p.h, d.p.owned, 2.0);
  d.nl.evaluate_kernel(d.p.x, d.p.h, KernelType::cubic_spline);
  if (correct) {
    compute_kernel_correction(d.p, d.nl, 1e8, d.rk);
    velocity_gradient_and_continuity(d.p, CorrectedKernel<2>{d.nl, d.rk});
  } else {
    velocity_gradient_and_continuity(d.p, PlainKernel<2>{d.nl});
  }
  stress_rate(d.p, mats);
}

TEST(Objectivity, RigidRotationKeepsStressInvariants) {
  const std::vector<Material> mats{test::steel()};
  Disc d = make_disc(0.1, 1.0);
  Mat3 S0;
  S0 << 100e6, 40e6, 0, 40e6, -30e6, 0, 0, 0, -70e6;  // traceless, S_zz carried
  d.p.S.assign(d.p.owned, stress_components<2>(S0));
  const double omega = 1000.0;                     // rad/s
  const double quarter = 0.5 * M_PI / omega;
  const int steps = 200;                           // omega dt = 7.9e-3
  const double dt = quarter / steps;
  // Heun (the solver's rule for S): trapezoid with an Euler-predicted end state.
  std::vector<Particles<2>::Stress> S_start, rate_start;
  for (int n = 0; n < steps; ++n) {
    evaluate(d, omega * n * dt, omega, mats, true);
    S_start = d.p.S;
    rate_start = d.p.dS;
    for (std::size_t i = 0; i < d.p.owned; ++i) d.p.S[i] = S_start[i] + dt * rate_start[i];
    evaluate(d, omega * (n + 1) * dt, omega, mats, true);
    for (std::size_t i = 0; i < d.p.owned; ++i)
      d.p.S[i] = S_start[i] + 0.5 * dt * (rate_start[i] + d.p.dS[i]);
  }
  Mat3 R = Mat3::Identity();
  R.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(0.5 * M_PI).toRotationMatrix();
  const Mat3 expected = R * S0 * R.transpose();
  double strain_rate = 0, invariant = 0, rotated = 0;
  for (std::size_t i = 0; i < d.p.owned; ++i) {
    strain_rate = std::max(strain_rate, d.p.strain_rate(i).norm() / omega);
    const Mat3 S = stress_matrix<2>(d.p.S[i]);
    invariant = std::max(invariant, std::abs(von_mises(S) / von_mises(S0) - 1.0));
    rotated = std::max(rotated, (S - expected).norm() / S0.norm());
  }
  std::printf("corrected: |epsdot|/omega %.2g, von Mises drift %.2g, |S - R S0 R^T|/|S0| %.2g\n",
              strain_rate, invariant, rotated);
  EXPECT_LT(strain_rate, 1e-12);  // exact velocity gradient of a linear field
  // Heun's phase error for components turning at 2 omega: steps (2 omega dt)^3 / 6 ~ 1.3e-4;
  // the invariant only sees the amplitude error, (omega dt)^4-like: far smaller.
  EXPECT_LT(invariant, 1e-5);
  EXPECT_LT(rotated, 5e-4);

  // The plain kernel: a strain rate that is not there, at the boundary.
  evaluate(d, 0.0, omega, mats, false);
  double plain = 0;
  for (std::size_t i = 0; i < d.p.owned; ++i) plain = std::max(plain, d.p.strain_rate(i).norm() / omega);
  std::printf("plain: |epsdot|/omega %.2g\n", plain);
  EXPECT_GT(plain, 0.05);
}

}  // namespace
}  // namespace anvil
