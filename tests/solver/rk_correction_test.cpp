// The reproducing-kernel correction (eqs (5)-(8)): the paper's Fig. 1 / Fig. 2 test rebuilt,
// exact reproduction of linear fields and their gradients, and the plain-kernel fallback.
#include "anvil/passes.hpp"
#include "anvil/rk_correction.hpp"
#include "support.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>
#include <random>

namespace anvil {
namespace {

template <int Dim>
struct Cloud {
  Particles<Dim> p;
  NeighbourList<Dim> nl;
  CorrectionCoefficients<Dim> rk;
  std::vector<char> boundary;  // within 2h of the square's edge: the kernel's support is cut
};

// A lattice on the unit square/cube (spacing dx, h = 1.5 dx), optionally jittered.
template <int Dim>
Cloud<Dim> make_cloud(double dx, double jitter) {
  Cloud<Dim> c;
  const Vec3 hi = Dim == 2 ? Vec3(1, 1, 0) : Vec3(1, 1, 1);
  BodyParticles b = test::box_body(Dim, Vec3::Zero(), hi, dx);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-jitter * dx, jitter * dx);
  for (auto& x : b.positions)
    for (int d = 0; d < Dim; ++d) x[d] += u(rng);
  c.p = test::particles_from<Dim>(b, 1000.0);
  c.nl.build(c.p.x, c.p.h, c.p.owned, 2.0);
  c.nl.evaluate_kernel(c.p.x, c.p.h, KernelType::cubic_spline);
  compute_kernel_correction(c.p, c.nl, 1e8, c.rk);
  for (const auto& x : c.p.x) {
    bool near = false;
    for (int d = 0; d < Dim; ++d) near = near || x[d] < 2 * c.p.h[0] || x[d] > 1 - 2 * c.p.h[0];
    c.boundary.push_back(near);
  }
  return c;
}

// sum_j V_j f_j W_ij (self included) and sum_j V_j (f_j - f_i) grad W_ij for any kernel policy;
// plus the paper's plain derivative sum_j V_j f_j grad W_ij.
template <int Dim, class K, class F>
void kernel_sums(const Cloud<Dim>& c, const K& kernel, F f, std::size_t i, double& value,
                 Eigen::Matrix<double, Dim, 1>& gradient, double self_w) {
  const auto& p = c.p;
  value = p.m[i] / p.rho[i] * f(p.x[i]) * self_w;
  gradient.setZero();
  for (std::size_t k = c.nl.begin(i); k < c.nl.end(i); ++k) {
    const std::size_t j = c.nl.j[k];
    const auto xij = (p.x[i] - p.x[j]).eval();
    const double V = p.m[j] / p.rho[j];
    value += V * f(p.x[j]) * kernel.value(i, k, xij);
    gradient += V * (f(p.x[j]) - f(p.x[i])) * kernel.gradient(i, k, xij);
  }
}

// Fig. 1 / Fig. 2: a smooth function on a square of particles. The plain kernel's sum loses
// about half its support at an edge (value error ~ 40 %, a corner ~ 70 %) and its derivative
// sum_j V_j f_j grad W_ij is dominated there by the missing half (error of order f/h); the
// corrected kernel keeps both at the interpolation error O(h^2) of a smooth function.
TEST(RkCorrection, PaperFigures1And2) {
  const auto c = make_cloud<2>(1.0 / 20, 0.0);
  auto f = [](const Eigen::Vector2d& x) { return 2.0 + std::sin(2 * x.x()) * std::cos(x.y()); };
  auto g = [](const Eigen::Vector2d& x) {
    return Eigen::Vector2d(2 * std::cos(2 * x.x()) * std::cos(x.y()),
                           -std::sin(2 * x.x()) * std::sin(x.y()));
  };
  const PlainKernel<2> plain{c.nl};
  const CorrectedKernel<2> corrected{c.nl, c.rk};
  double plain_value_err = 0, corr_value_err = 0, plain_grad_err = 0, corr_grad_err = 0;
  double interior_plain_value_err = 0;
  for (std::size_t i = 0; i < c.p.owned; ++i) {
    double vp, vc;
    Eigen::Vector2d gp, gc;
    kernel_sums(c, plain, f, i, vp, gp, c.nl.w_self[i]);
    kernel_sums(c, corrected, f, i, vc, gc, c.rk.A[i] * c.nl.w_self[i]);
    // The paper's plain derivative, without subtracting f_i.
    Eigen::Vector2d gp_paper = Eigen::Vector2d::Zero();
    for (std::size_t k = c.nl.begin(i); k < c.nl.end(i); ++k) {
      const std::size_t j = c.nl.j[k];
      gp_paper += c.p.m[j] / c.p.rho[j] * f(c.p.x[j]) * c.nl.f[k] * (c.p.x[i] - c.p.x[j]);
    }
    const double fi = f(c.p.x[i]);
    const double ge = g(c.p.x[i]).norm() + 1.0;  // gradient scale, never zero
    corr_value_err = std::max(corr_value_err, std::abs(vc - fi) / fi);
    corr_grad_err = std::max(corr_grad_err, (gc - g(c.p.x[i])).norm() / ge);
    if (c.boundary[i]) {
      plain_value_err = std::max(plain_value_err, std::abs(vp - fi) / fi);
      plain_grad_err = std::max(plain_grad_err, (gp_paper - g(c.p.x[i])).norm() / ge);
    } else {
      interior_plain_value_err = std::max(interior_plain_value_err, std::abs(vp - fi) / fi);
    }
  }
  RecordProperty("plain_value_err", std::to_string(plain_value_err));
  std::printf("plain: value %.3g (interior %.3g), gradient %.3g; corrected: value %.3g, gradient %.3g\n",
              plain_value_err, interior_plain_value_err, plain_grad_err, corr_value_err, corr_grad_err);
  EXPECT_GT(plain_value_err, 0.3);           // badly wrong at the boundary
  EXPECT_GT(plain_grad_err, 5.0);            // the missing half of the support: ~ f/h
  EXPECT_LT(interior_plain_value_err, 0.02); // fine inside (lattice normalisation error)
  EXPECT_LT(corr_value_err, 5e-3);           // O(h^2) interpolation of a smooth f, h = 0.075
  // First-order consistent at a cut support: error ~ h |f''| / 2 <= 0.15 (h = 0.075,
  // |f''| <= 4); inside it is O(h^2). Observed 0.067, at the corners.
  EXPECT_LT(corr_grad_err, 0.1);
}

// f = 2 + 3 sum x: value and gradient reproduced to round-off at every particle, boundary and
// corners included, on a jittered (irregular) cloud. 1e-12 allows for the inversion of M_i
// (condition ~ 1e2-1e4) and sums of ~ 30-100 terms.
template <int Dim>
void linear_exact(double dx) {
  const auto c = make_cloud<Dim>(dx, 0.2);
  EXPECT_EQ(c.rk.fallbacks, 0u);
  auto f = [](const Eigen::Matrix<double, Dim, 1>& x) { return 2.0 + 3.0 * x.sum(); };
  const CorrectedKernel<Dim> corrected{c.nl, c.rk};
  double value_err = 0, grad_err = 0;
  for (std::size_t i = 0; i < c.p.owned; ++i) {
    double v;
    Eigen::Matrix<double, Dim, 1> g;
    kernel_sums(c, corrected, f, i, v, g, c.rk.A[i] * c.nl.w_self[i]);
    value_err = std::max(value_err, std::abs(v - f(c.p.x[i])) / f(c.p.x[i]));
    grad_err = std::max(grad_err, (g - Eigen::Matrix<double, Dim, 1>::Constant(3.0)).norm() / 3.0);
  }
  std::printf("%d-D linear: value %.3g, gradient %.3g\n", Dim, value_err, grad_err);
  EXPECT_LT(value_err, 1e-12);
  EXPECT_LT(grad_err, 1e-12);
}

TEST(RkCorrection, LinearFieldExact2D) { linear_exact<2>(1.0 / 25); }
TEST(RkCorrection, LinearFieldExact3D) { linear_exact<3>(1.0 / 10); }

// The coefficients against a brute-force oracle: M_i and dM_i/dx^k summed as full matrices,
// pair by pair, straight from eqs (5)-(8) (P_ij = [1, x_ij / h_i], dP_ij/dx_i^k = e_{k+1} / h_i,
// grad W_ij = f x_ij), then [A, h b] = M^{-1} e_0 and d(M^{-1} e_0) = -M^{-1} dM M^{-1} e_0.
// The solver sums only the unique entries of two symmetric tensors and rebuilds the
// matrices (rk_correction.cpp); this checks that bookkeeping. Both invert the same M with the
// same conditioning (~1e2-1e4) and sum ~30-100 terms in a different order: 1e-10 relative
// to the scale of each coefficient (|A| ~ 1, |b| and |dA| ~ 1/h, |db| ~ 1/h^2).
template <int Dim>
void coefficients_match_oracle(double dx) {
  using M = Eigen::Matrix<double, Dim + 1, Dim + 1>;
  using P = Eigen::Matrix<double, Dim + 1, 1>;
  const auto c = make_cloud<Dim>(dx, 0.2);
  double worst = 0;
  for (std::size_t i = 0; i < c.p.owned; ++i) {
    const double h = c.p.h[i];
    M mom = c.p.m[i] / c.p.rho[i] * c.nl.w_self[i] * (P::Unit(0) * P::Unit(0).transpose());
    std::array<M, Dim> dmom;
    for (int k = 0; k < Dim; ++k)
      dmom[k] = c.p.m[i] / c.p.rho[i] * c.nl.w_self[i] / h *
                (P::Unit(k + 1) * P::Unit(0).transpose() + P::Unit(0) * P::Unit(k + 1).transpose());
    for (std::size_t n = c.nl.begin(i); n < c.nl.end(i); ++n) {
      const std::size_t j = c.nl.j[n];
      const Eigen::Matrix<double, Dim, 1> xij = c.p.x[i] - c.p.x[j];
      const double V = c.p.m[j] / c.p.rho[j];
      P q;
      q << 1.0, xij / h;
      mom += V * c.nl.w[n] * q * q.transpose();
      for (int k = 0; k < Dim; ++k) {
        const P dq = P::Unit(k + 1) / h;
        dmom[k] += V * (c.nl.w[n] * (dq * q.transpose() + q * dq.transpose()) +
                        c.nl.f[n] * xij[k] * q * q.transpose());
      }
    }
    const M inv = mom.inverse();
    const P e = inv.col(0);
    worst = std::max(worst, std::abs(e[0] - c.rk.A[i]));
    worst = std::max(worst, (e.template tail<Dim>() / h - c.rk.b[i]).norm() * h);
    for (int k = 0; k < Dim; ++k) {
      const P de = -inv * dmom[k] * e;
      worst = std::max(worst, std::abs(de[0] - c.rk.dA[i][k]) * h);
      worst = std::max(worst, (de.template tail<Dim>() / h - c.rk.db[i].col(k)).norm() * h * h);
    }
  }
  std::printf("%d-D: %zu particles, worst coefficient difference %.3g (scaled)\n", Dim, c.p.owned,
              worst);
  EXPECT_LT(worst, 1e-10);
}

TEST(RkCorrection, CoefficientsMatchBruteForceSums2D) { coefficients_match_oracle<2>(1.0 / 25); }
TEST(RkCorrection, CoefficientsMatchBruteForceSums3D) { coefficients_match_oracle<3>(1.0 / 10); }

// The fallback decision is the eigenvalue ratio lmax / lmin of M against the limit, for every
// particle: the pass settles most particles by the bound |M|_F |M^-1|_F (at most Dim + 1
// times the ratio) and takes the eigenvalues only near the limit. With the limit just above
// and just below a particle's own ratio (a factor 1 +- 1e-6, far wider than the 1e-13 by which
// the pass's sum order moves the ratio) that particle must flip, and every other must be
// decided as its oracle ratio says.
template <int Dim>
void fallback_follows_the_ratio() {
  using M = Eigen::Matrix<double, Dim + 1, Dim + 1>;
  using P = Eigen::Matrix<double, Dim + 1, 1>;
  auto c = make_cloud<Dim>(Dim == 2 ? 1.0 / 25 : 1.0 / 10, 0.2);
  std::vector<double> ratio(c.p.owned);
  for (std::size_t i = 0; i < c.p.owned; ++i) {
    const double h = c.p.h[i];
    M mom = c.p.m[i] / c.p.rho[i] * c.nl.w_self[i] * (P::Unit(0) * P::Unit(0).transpose());
    for (std::size_t n = c.nl.begin(i); n < c.nl.end(i); ++n) {
      const std::size_t j = c.nl.j[n];
      P q;
      q << 1.0, (c.p.x[i] - c.p.x[j]) / h;
      mom += c.p.m[j] / c.p.rho[j] * c.nl.w[n] * q * q.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<M> eig(mom, Eigen::EigenvaluesOnly);
    ratio[i] = eig.eigenvalues()[Dim] / eig.eigenvalues()[0];
  }
  // The particle of the worst ratio (a corner) and one of the median (the interior).
  std::vector<std::size_t> order(c.p.owned);
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return ratio[a] < ratio[b]; });
  for (const std::size_t probe : {order.back(), order[order.size() / 2]}) {
    for (const double factor : {1 + 1e-6, 1 - 1e-6}) {
      const double limit = ratio[probe] * factor;
      CorrectionCoefficients<Dim> rk;
      compute_kernel_correction(c.p, c.nl, limit, rk);
      std::size_t expected = 0;
      for (std::size_t i = 0; i < c.p.owned; ++i) {
        const bool ill = !(ratio[i] < limit);
        expected += ill;
        if (std::abs(ratio[i] / limit - 1) > 1e-9) {
          EXPECT_EQ(rk.fallback[i] != 0, ill) << "particle " << i << ", ratio " << ratio[i] << ", limit " << limit;
        }
      }
      EXPECT_EQ(rk.fallback[probe] != 0, factor < 1) << "ratio " << ratio[probe];
      EXPECT_EQ(rk.fallbacks, expected);
    }
  }
  std::printf("%d-D: ratios %.3g (median) to %.3g (worst)\n", Dim, ratio[order[order.size() / 2]],
              ratio[order.back()]);
}

TEST(RkCorrection, TheFallbackFollowsTheEigenvalueRatioAtTheLimit2D) { fallback_follows_the_ratio<2>(); }
TEST(RkCorrection, TheFallbackFollowsTheEigenvalueRatioAtTheLimit3D) { fallback_follows_the_ratio<3>(); }

// Too few neighbours to fix a linear field: the moment matrix is singular, the particle
// falls back to the plain kernel, and the fallback is counted.
TEST(RkCorrection, IllConditionedFallsBackToPlainKernel) {
  BodyParticles b;
  b.material = 0;
  b.spacing = 0.1;
  b.positions = {Vec3(0, 0, 0), Vec3(0.1, 0, 0)};  // a pair on a line: M is rank 2 of 3
  b.volumes = {0.01, 0.01};
  auto p = test::particles_from<2>(b, 1000.0);
  NeighbourList<2> nl;
  nl.build(p.x, p.h, p.owned, 2.0);
  nl.evaluate_kernel(p.x, p.h, KernelType::cubic_spline);
  CorrectionCoefficients<2> rk;
  compute_kernel_correction(p, nl, 1e8, rk);
  EXPECT_EQ(rk.fallbacks, 2u);
  EXPECT_EQ(rk.A[0], 1.0);
  EXPECT_EQ(rk.b[0].norm(), 0.0);
}

// The solver computes each particle's coefficients in the rates' pass, just before its
// corrected velocity gradient (kernel_correction_and_rates). That must give the bits of the
// correction's pass followed by the rates' pass: the coefficients, the fallback flags and
// count, L and drho/dt, compared byte for byte, at the default condition
// limit and at one low enough that part of the particles (the boundary's) fall back.
template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

template <int Dim>
void rates_pass_gives_the_two_passes_bits() {
  auto c = make_cloud<Dim>(Dim == 2 ? 1.0 / 25 : 1.0 / 10, 0.2);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto& v : c.p.v)
    for (int d = 0; d < Dim; ++d) v[d] = 50.0 * u(rng);
  for (auto& rho : c.p.rho) rho *= 1.0 + 0.01 * u(rng);
  for (const double limit : {1e8, 8.0}) {  // ratios: about 4 inside, up to 12-13 at a corner
    CorrectionCoefficients<Dim> apart, joined;
    compute_kernel_correction(c.p, c.nl, limit, apart);
    velocity_gradient_and_continuity(c.p, CorrectedKernel<Dim>{c.nl, apart});
    const auto L = c.p.L;
    const auto drho = c.p.drho;
    for (auto& Li : c.p.L) Li.setConstant(7.0);  // what the pass must overwrite
    for (auto& d : c.p.drho) d = 7.0;
    kernel_correction_and_rates(c.p, c.nl, limit, joined);
    EXPECT_TRUE(same_bytes(apart.A, joined.A)) << limit;
    EXPECT_TRUE(same_bytes(apart.b, joined.b)) << limit;
    EXPECT_TRUE(same_bytes(apart.dA, joined.dA)) << limit;
    EXPECT_TRUE(same_bytes(apart.db, joined.db)) << limit;
    EXPECT_TRUE(same_bytes(apart.fallback, joined.fallback)) << limit;
    EXPECT_EQ(apart.fallbacks, joined.fallbacks) << limit;
    EXPECT_TRUE(same_bytes(L, c.p.L)) << limit;
    EXPECT_TRUE(same_bytes(drho, c.p.drho)) << limit;
    if (limit < 1e8) {  // the fallback's branch is taken, by some particles only
      EXPECT_GT(joined.fallbacks, 0u);
      EXPECT_LT(joined.fallbacks, c.p.owned);
    }
  }
}

TEST(RkCorrection, CoefficientsInTheRatesPassGiveTheTwoPassesBits2D) { rates_pass_gives_the_two_passes_bits<2>(); }
TEST(RkCorrection, CoefficientsInTheRatesPassGiveTheTwoPassesBits3D) { rates_pass_gives_the_two_passes_bits<3>(); }

}  // namespace
}  // namespace anvil
