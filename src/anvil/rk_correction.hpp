#pragma once
// Reproducing-kernel correction, eqs (5)-(8) (method.md section 2). Per particle i the
// (d+1)x(d+1) moment matrix M_i = sum_j V_j P_ij P_ij^T W_ij, P_ij = [1, (x_i - x_j)/h_i]
// (the 1/h_i only balances the matrix's entries for its condition number), gives the
// corrected kernel
//     Wt_ij = (A_i + b_i . (x_i - x_j)) W_ij
// with [A_i, h_i b_i] = M_i^{-1} e_0, and its exact gradient from dM^{-1} = -M^{-1} dM M^{-1}.
// The sums run over all j including i itself, treating x_i as the evaluation point, so that
//     sum_j V_j Wt_ij f_j = f_i  and  sum_j V_j (f_j - f_i) grad Wt_ij = grad f
// hold exactly for linear f, boundary particles included. Where M_i is ill-conditioned
// (too few neighbours) the particle falls back to the plain kernel and is counted.
//
// The two kernel policies below let a pass be written once and compiled for either the
// plain or the corrected kernel; the choice is made once when the step is built.

#include "anvil/lanes.hpp"
#include "anvil/neighbour_search.hpp"
#include "anvil/particles.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace anvil {

// grad_i Wt_ij = (grad A_i + (grad b_i)^T x_ij + b_i) W_ij + (A_i + b_i . x_ij) grad W_ij,
// with grad W_ij = f x_ij. Written per component: Eigen's db^T x here stored two scalars and
// reloaded them as one vector, a store-forwarding stall that made the 2-D velocity-gradient
// loop 2.7x slower.
template <int Dim>
inline Eigen::Matrix<double, Dim, 1> corrected_gradient(
    double A, const Eigen::Matrix<double, Dim, 1>& b, const Eigen::Matrix<double, Dim, 1>& dA,
    const Eigen::Matrix<double, Dim, Dim>& db, double w, double f,
    const Eigen::Matrix<double, Dim, 1>& xij) {
  double C = A;
  for (int c = 0; c < Dim; ++c) C += b[c] * xij[c];
  const double Cf = C * f;
  Eigen::Matrix<double, Dim, 1> g;
  for (int a = 0; a < Dim; ++a) {
    double t = dA[a] + b[a];
    for (int c = 0; c < Dim; ++c) t += db(c, a) * xij[c];
    g[a] = t * w + Cf * xij[a];
  }
  return g;
}

// The same, four pairs at a time (lanes.hpp), each lane's arithmetic that of the scalar form.
template <int Dim>
ANVIL_LANE std::array<lanes::D4, Dim> corrected_gradient_lanes(
    double A, const Eigen::Matrix<double, Dim, 1>& b, const Eigen::Matrix<double, Dim, 1>& dA,
    const Eigen::Matrix<double, Dim, Dim>& db, lanes::D4 w, lanes::D4 f,
    const std::array<lanes::D4, Dim>& xij) {
  lanes::D4 C = lanes::splat(A);
  for (int c = 0; c < Dim; ++c) C += b[c] * xij[c];
  const lanes::D4 Cf = C * f;
  std::array<lanes::D4, Dim> g;
  for (int a = 0; a < Dim; ++a) {
    lanes::D4 t = lanes::splat(dA[a] + b[a]);
    for (int c = 0; c < Dim; ++c) t += db(c, a) * xij[c];
    g[a] = t * w + Cf * xij[a];
  }
  return g;
}

template <int Dim>
struct CorrectionCoefficients {
  using Vec = Eigen::Matrix<double, Dim, 1>;
  using Mat = Eigen::Matrix<double, Dim, Dim>;
  std::vector<double> A;
  std::vector<Vec> b;
  std::vector<Vec> dA;     // grad A_i
  std::vector<Mat> db;     // db(k, l) = d b_k / d x^l
  std::vector<char> fallback;
  std::size_t fallbacks = 0;  // in the last evaluation

  std::size_t bytes() const {  // held, for the memory figures
    return A.capacity() * sizeof(double) + b.capacity() * sizeof(Vec) + dA.capacity() * sizeof(Vec) +
           db.capacity() * sizeof(Mat) + fallback.capacity();
  }

  // The corrected gradient of a pair of i's list, evaluated where it is used (about 15 flops
  // from data the pair loop reads anyway) rather than stored per pair: storing it cost a
  // pass over all pairs and 16-24 B per pair slot.
  Vec gradient(std::size_t i, double w, double f, const Vec& xij) const {
    return corrected_gradient<Dim>(A[i], b[i], dA[i], db[i], w, f, xij);
  }
};

// Computes the coefficients of the first `owned` particles; V_j = m_j / rho_j.
template <int Dim>
void compute_kernel_correction(const Particles<Dim>& p, const NeighbourList<Dim>& nl,
                               double max_condition, CorrectionCoefficients<Dim>& out);

template <int Dim>
struct PlainKernel {
  using Vec = Eigen::Matrix<double, Dim, 1>;
  const NeighbourList<Dim>& nl;
  // value() and gradient() of slot k read a list that stores its pairs; the passes take a
  // particle's pairs from pairs_of (pair_kernel.hpp) and its Row's lane gradient.
  double value(std::size_t /*i*/, std::size_t k, const Vec& /*xij*/) const { return nl.w[k]; }
  Vec gradient(std::size_t /*i*/, std::size_t k, const Vec& xij) const { return nl.f[k] * xij; }
  // The kernel as seen from particle i, for a pair loop over i's neighbours.
  struct Row {
    const NeighbourList<Dim>& nl;
    Vec gradient(std::size_t k, const Vec& xij) const { return nl.f[k] * xij; }
    // Four pairs: their W and dW/dr/r and x_i - x_j per component.
    ANVIL_LANE std::array<lanes::D4, Dim> gradient(lanes::D4 /*w*/, lanes::D4 f,
                                                   const std::array<lanes::D4, Dim>& xij) const {
      std::array<lanes::D4, Dim> g;
      for (int a = 0; a < Dim; ++a) g[a] = f * xij[a];
      return g;
    }
  };
  Row row(std::size_t /*i*/) const { return {nl}; }
};

template <int Dim>
struct CorrectedKernel {
  using Vec = Eigen::Matrix<double, Dim, 1>;
  const NeighbourList<Dim>& nl;
  const CorrectionCoefficients<Dim>& rk;
  double value(std::size_t i, std::size_t k, const Vec& xij) const {  // eqs (7)-(8)
    return (rk.A[i] + rk.b[i].dot(xij)) * nl.w[k];
  }
  Vec gradient(std::size_t i, std::size_t k, const Vec& xij) const {
    return rk.gradient(i, nl.w[k], nl.f[k], xij);
  }
  // Particle i's coefficients held in locals for a loop over its neighbours (the compiler
  // cannot keep them in registers through the vectors' data pointers).
  struct Row {
    const NeighbourList<Dim>& nl;
    double A;
    Vec b, dA;
    Eigen::Matrix<double, Dim, Dim> db;
    Vec gradient(std::size_t k, const Vec& xij) const {
      return corrected_gradient<Dim>(A, b, dA, db, nl.w[k], nl.f[k], xij);
    }
    ANVIL_LANE std::array<lanes::D4, Dim> gradient(lanes::D4 w, lanes::D4 f,
                                                   const std::array<lanes::D4, Dim>& xij) const {
      return corrected_gradient_lanes<Dim>(A, b, dA, db, w, f, xij);
    }
  };
  Row row(std::size_t i) const { return {nl, rk.A[i], rk.b[i], rk.dA[i], rk.db[i]}; }
};

}  // namespace anvil
