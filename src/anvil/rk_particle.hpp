#pragma once
// The kernel correction of one particle (rk_correction.hpp, eqs (5)-(8)): its moment sums over
// its neighbours and the coefficients from them. Shared by the correction's own pass
// (rk_correction.cpp) and the pass that computes each particle's coefficients just before its
// corrected velocity gradient uses them (velocity_gradient.cpp): both give the same bits.
// Always inlined into the caller's particle loop, which is compiled per instruction set
// (isa.hpp).

#include "anvil/kernels.hpp"
#include "anvil/lanes.hpp"
#include "anvil/neighbour_search.hpp"
#include "anvil/particles.hpp"
#include "anvil/rk_correction.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <array>
#include <cstddef>

namespace anvil::rk_detail {

// The moment sums of one particle, in unique entries. With q = [1, (x_i - x_j)/h_i] and
// grad W_ij = f_ij (x_i - x_j) = f_ij h_i q_tail,
//     M      = sum_j V_j W_ij q q^T                                        (5)
//     dM/dx^k = sum_j V_j [W_ij (e_k q^T + q e_k^T) / h_i + f_ij h_i q_k q q^T]
// (e_k the unit vector of entry k >= 1). The first bracket is (e_k M_0^T + M_0 e_k^T) / h_i,
// M_0 = M's first column, so only two symmetric tensors are summed per pair:
//     SW = sum_j V_j W_ij q_a q_b        (a <= b),
//     SF = sum_j V_j f_ij q_a q_b q_c    (a <= b <= c, except a = b = c = 0).
// Each is a plain array updated by one multiply and one add per entry and pair, four pairs at
// a time in vector lanes; the full matrices are rebuilt once per particle.
template <int Dim>
struct MomentLayout {
  static constexpr int n = Dim + 1;
  static constexpr int n2 = n * (n + 1) / 2;
  static constexpr int n3 = n * (n + 1) * (n + 2) / 6 - 1;
  std::array<std::array<int, n>, n> of2{};                  // (a, b) -> SW entry
  std::array<std::array<std::array<int, n>, n>, n> of3{};   // (a, b, c) -> SF entry, -1 for 000
  std::array<int, n2> a2{}, b2{};                           // SW entry -> (a, b), a <= b
  std::array<int, n3> ab3{}, c3{};                          // SF entry -> SW entry of (a, b), c
  constexpr MomentLayout() {
    int t = 0;
    for (int b = 0; b < n; ++b)
      for (int a = 0; a <= b; ++a) {
        of2[a][b] = of2[b][a] = t;
        a2[t] = a;
        b2[t] = b;
        ++t;
      }
    t = 0;
    for (int c = 0; c < n; ++c)
      for (int b = 0; b <= c; ++b)
        for (int a = 0; a <= b; ++a) {
          const int e = c == 0 ? -1 : t++;
          of3[a][b][c] = of3[a][c][b] = of3[b][a][c] = e;
          of3[b][c][a] = of3[c][a][b] = of3[c][b][a] = e;
          if (e >= 0) {
            ab3[e] = of2[a][b];
            c3[e] = c;
          }
        }
  }
};

// Sizes the coefficient arrays for `owned` particles.
template <int Dim>
void prepare(CorrectionCoefficients<Dim>& out, std::size_t owned) {
  out.A.resize(owned);
  out.b.resize(owned);
  out.dA.resize(owned);
  out.db.resize(owned);
  out.fallback.resize(owned);
}

// Counts the particles that fell back to the plain kernel.
template <int Dim>
void count_fallbacks(CorrectionCoefficients<Dim>& out) {
  std::size_t fallbacks = 0;
  for (const char f : out.fallback) fallbacks += f != 0;
  out.fallbacks = fallbacks;
}

// Particle i's coefficients into out (sized by prepare()), from V_j = volume[j]; returns
// whether it fell back to the plain kernel.
template <int Dim>
ANVIL_LANE bool correct_particle(std::size_t i, const Particles<Dim>& p, const NeighbourList<Dim>& nl,
                                 const typename NeighbourList<Dim>::Pairs& pairs, const double* volume,
                                 double max_condition, CorrectionCoefficients<Dim>& out) {
  using namespace lanes;
  using P = Eigen::Matrix<double, Dim + 1, 1>;
  using M = Eigen::Matrix<double, Dim + 1, Dim + 1>;
  using L = MomentLayout<Dim>;
  static constexpr L layout;
  const double hi = p.h[i];
  const double inv_h = 1.0 / hi;
  // The sums in four lanes (lanes.hpp), the self term first in lane 0 (q_ii = [1, 0],
  // W(0), grad W(0) = 0). In 3-D the 29 accumulators take 29 of AVX-512's 32 registers
  // (with AVX2's 16 some spill, at about the same speed on the reference machine).
  std::array<D4, L::n2> sw_lanes{};
  std::array<D4, L::n3> sf_lanes{};
  sw_lanes[0][0] = volume[i] * nl.w_self[i];
  const std::size_t end = pairs.n;
  for (std::size_t k = 0; k < end; k += width) {
    const Block b = block(pairs.j + k, end - k, static_cast<std::uint32_t>(i));
    std::array<D4, L::n> q;
    q[0] = splat(1.0);
    const auto xj = gather_rows<Dim>(p.x.data()->data(), b.j, Dim);
    for (int d = 0; d < Dim; ++d) q[d + 1] = (p.x[i][d] - xj[d]) * inv_h;
    // Unrolled, so that the layout's indices are constants and the accumulators stay in
    // registers (a loop reading the index tables kept them on the stack: 1.5x slower).
    std::array<D4, L::n2> qq;
#pragma GCC unroll 32
    for (int t = 0; t < L::n2; ++t) qq[t] = q[layout.a2[t]] * q[layout.b2[t]];
    const D4 vj = gather(volume, b.j);
    const D4 Vw = where(b.valid, vj * load(pairs.w + k, end - k));
    const D4 Vf = where(b.valid, vj * load(pairs.f + k, end - k));
#pragma GCC unroll 32
    for (int t = 0; t < L::n2; ++t) sw_lanes[t] += Vw * qq[t];
#pragma GCC unroll 32
    for (int t = 0; t < L::n3; ++t) sf_lanes[t] += Vf * (qq[layout.ab3[t]] * q[layout.c3[t]]);
  }
  std::array<double, L::n2> sw;
  std::array<double, L::n3> sf;
  for (int t = 0; t < L::n2; ++t) sw[t] = fold(sw_lanes[t]);
  for (int t = 0; t < L::n3; ++t) sf[t] = fold(sf_lanes[t]);
  M mom;
  std::array<M, Dim> dmom;
  for (int b = 0; b <= Dim; ++b)
    for (int a = 0; a <= Dim; ++a) {
      mom(a, b) = sw[layout.of2[a][b]];
      for (int k = 0; k < Dim; ++k) dmom[k](a, b) = hi * sf[layout.of3[k + 1][a][b]];
    }
  for (int k = 0; k < Dim; ++k)
    for (int a = 0; a <= Dim; ++a) {
      dmom[k](k + 1, a) += mom(0, a) * inv_h;
      dmom[k](a, k + 1) += mom(0, a) * inv_h;
    }
  // The condition number lmax / lmin against the limit. M is a sum of V_j W_ij q q^T with
  // W >= 0, so symmetric positive semi-definite, and the Frobenius norms bound it:
  // lmax <= |M|_F and 1 / lmin <= |M^-1|_F, so |M|_F |M^-1|_F < limit proves the particle
  // well-conditioned without the eigenvalues (the bound is at most Dim + 1 times the
  // condition, so this settles all but the particles within a factor Dim + 1 of the limit,
  // and a singular M gives inf or NaN here). Only the rest take the eigenvalue solve, so
  // every decision is the eigenvalue test's. For the 3x3 of 2-D, Eigen's
  // closed form costs a third of the iterative solve; its absolute error is of order
  // 1e-15 lmax, so the ratio is good to about 1e-15 x the condition (1e-7 at the default
  // limit, 1e8): the fallback decision can differ from the iterative one only within that of
  // the limit.
  const M inv = mom.inverse();
  bool ill = false;
  if (!(mom.norm() * inv.norm() < max_condition)) {
    Eigen::SelfAdjointEigenSolver<M> eig;
    if constexpr (Dim == 2)
      eig.computeDirect(mom, Eigen::EigenvaluesOnly);
    else
      eig.compute(mom, Eigen::EigenvaluesOnly);
    const double lmin = eig.eigenvalues()[0], lmax = eig.eigenvalues()[Dim];
    ill = !(lmin > 0.0) || !(lmax / lmin < max_condition);
  }
  out.fallback[i] = ill;
  if (ill) {  // the plain kernel: C_i = 1
    out.A[i] = 1.0;
    out.b[i].setZero();
    out.dA[i].setZero();
    out.db[i].setZero();
    return true;
  }
  const P c = inv.col(0);  // M^{-1} e_0 (M is symmetric)
  out.A[i] = c[0];
  out.b[i] = c.template tail<Dim>() / hi;
  for (int k = 0; k < Dim; ++k) {
    const P dc = -inv * (dmom[k] * c);  // d(M^{-1}) e_0 = -M^{-1} dM M^{-1} e_0
    out.dA[i][k] = dc[0];
    out.db[i].col(k) = dc.template tail<Dim>() / hi;
  }
  return false;
}

}  // namespace anvil::rk_detail
