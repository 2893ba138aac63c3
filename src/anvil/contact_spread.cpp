#include "anvil/pair_kernel.hpp"
#include "anvil/passes.hpp"

#include "anvil/kernels.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace anvil {

// contact.spread: kernel (method.md section 6). The penalty (24) pushes on the outermost
// particle layer only, but the internal force feels a surface through every particle whose
// kernel the surface cuts: for a uniform stress sigma the internal force on particle k is
// sigma . s_k, with s_k its share of the body's surface,
//   s_k = V_k sum_j V_j (grad_k Wt_kj - grad_j Wt_jk)            (consistent force)
//   s_k = sum_j m_k m_j (1/rho_k^2 + 1/rho_j^2) grad_k W_kj       (plain force, eq (2)),
// spread over the two or three layers within 2h of it. Left on the outer layer, the contact
// force meets only part of that share there, and the layers under a die settle in a stress
// state of their own (half the normal stress, the rest as a membrane tension that holds the
// face back like friction). Spread, each contact particle i's force f_i goes to the
// particles k around it (i included) in proportion to their share along its normal n_i,
// weighted by the kernel of their distance across n_i:
//   f_k = sum_i f_i a_ik w_ik / D_i,  a_ik = n_i . s_k (signed: the second layer's share
//   is negative),  w_ik = W(|x_ik - (x_ik . n_i) n_i|),  D_i = sum_k a_ik w_ik,
// over the k from h/2 in front of i to 2h behind it. Each f_i is shared out whole (momentum
// and the reactions on the targets are unchanged); under a flat die pressing a uniform
// stress the spread force is sigma . s_k on every k, so the uniform state is in equilibrium
// layer by layer. n_i is the direction of f_i (with friction it leans by at most atan(mu)
// from the surface normal). Between two facing contacts closer than about 4h the shares of
// both surfaces meet in the same particles and each contact's force is shared out as if
// they were its own: the count of such particles is returned, and the run warns.

namespace {

template <int Dim>
using VecOf = typename Particles<Dim>::Vec;

// s_k of the particles that need it (need[k]), zero for the rest.
template <int Dim>
void surface_shares(const Particles<Dim>& p, const NeighbourList<Dim>& nl, const CorrectionCoefficients<Dim>* rk,
                    const std::vector<char>& need, std::vector<VecOf<Dim>>& share) {
  using Vec = VecOf<Dim>;
#pragma omp parallel for schedule(dynamic, 64) if (threaded(p.owned))
  for (std::size_t k = 0; k < p.owned; ++k) {
    Vec s = Vec::Zero();
    if (need[k]) {
      const double Vk = p.m[k] / p.rho[k];
      const auto pairs = pairs_of(nl, k);
      for (std::size_t e = 0; e < pairs.n; ++e) {
        const std::size_t j = pairs.j[e];
        const Vec xkj = p.x[k] - p.x[j];
        if (rk) {
          const Vec gkj = rk->gradient(k, pairs.w[e], pairs.f[e], xkj);
          const Vec gjk = rk->gradient(j, pairs.w[e], pairs.f[e], (-xkj).eval());
          s += (p.m[j] / p.rho[j]) * (gkj - gjk);
        } else {
          s += p.m[j] * (1.0 / (p.rho[k] * p.rho[k]) + 1.0 / (p.rho[j] * p.rho[j])) * pairs.f[e] * xkj;
        }
      }
      s *= rk ? Vk : p.m[k];
    }
    share[k] = s;
  }
}

// The weight of k in i's spread: its share along n and the kernel of its distance across n.
// Only particles from half a smoothing length in front of i to 2h behind it take part: the
// layers a surface cuts lie within 2h of it, and a particle deeper than that has a share
// only from another surface (the opposite die of a thin part, whose share points the other
// way). x_ki = x_k - x_i.
template <int Dim>
double spread_weight(const VecOf<Dim>& n, const VecOf<Dim>& share_k, const VecOf<Dim>& x_ki, double h) {
  const double depth = x_ki.dot(n);
  if (depth < -0.5 * h || depth > 2.0 * h) return 0.0;
  const double across = (x_ki - depth * n).norm();
  return n.dot(share_k) * CubicSplineKernel<Dim>::shape(across / h);
}

}  // namespace

template <int Dim>
std::size_t spread_contact_forces(Particles<Dim>& p, const NeighbourList<Dim>& nl,
                                  const CorrectionCoefficients<Dim>* rk, std::vector<VecOf<Dim>>& force,
                                  ContactSpreadScratch<Dim>& scratch) {
  using Vec = VecOf<Dim>;
  const std::size_t n = p.owned;
  auto& need = scratch.need;
  auto& share = *scratch.share;
  auto& total = *scratch.total;
  auto& spread = scratch.spread;
  const auto exchange = [&scratch](std::vector<std::string> names) {
    if (scratch.exchange) scratch.exchange(names);
  };
  // The ghosts' contact forces, just computed by their owners.
  exchange({"contact_force"});
  // A particle needs its share when it or a neighbour is in contact (the lists are symmetric:
  // the same as marking every contact particle's neighbours). The neighbours are among the
  // candidates, and most particles have none in contact: only theirs are looked at.
  need.assign(n, 0);
  std::fill(total.begin(), total.end(), 0.0);
  spread.resize(n);
  bool any = false;
  for (std::size_t k = 0; k < n; ++k) {
    bool near = force[k].squaredNorm() != 0.0;
    bool candidate_near = false;
    for (std::size_t c = nl.offset[k]; c < nl.offset[k + 1] && !near && !candidate_near; ++c)
      candidate_near = force[nl.candidate[c]].squaredNorm() != 0.0;
    if (candidate_near) {
      const auto pairs = pairs_of(nl, k);
      for (std::size_t e = 0; e < pairs.n && !near; ++e) near = force[pairs.j[e]].squaredNorm() != 0.0;
    }
    need[k] = near ? 1 : 0;
    any = any || force[k].squaredNorm() != 0.0;
  }
  // One process may stop here; the ranks of a distributed run go through every exchange.
  if (!any && !scratch.exchange) return 0;
  surface_shares(p, nl, rk, need, share);
  exchange({"contact_spread_share"});

  // D_i over i and its neighbours.
#pragma omp parallel for schedule(dynamic, 64) if (threaded(n))
  for (std::size_t i = 0; i < n; ++i) {
    const double f = force[i].norm();
    if (f == 0.0) continue;
    const Vec ni = force[i] / f;
    double d = spread_weight<Dim>(ni, share[i], Vec::Zero().eval(), p.h[i]);
    double positive = std::max(d, 0.0);
    const auto pairs = pairs_of(nl, i);
    for (std::size_t e = 0; e < pairs.n; ++e) {
      const std::size_t k = pairs.j[e];
      const double w = spread_weight<Dim>(ni, share[k], (p.x[k] - p.x[i]).eval(), p.h[i]);
      d += w;
      positive += std::max(w, 0.0);
    }
    // On a flat face D_i is about 0.7 of its positive terms (the outer layer's share less
    // the next layers'); far below that the neighbourhood is no face (a corner, a sliver):
    // i keeps its force rather than share it out amplified.
    total[i] = d > 0.25 * positive ? d : 0.0;
  }
  exchange({"contact_spread_total"});

  // Gathered by each k from the contact particles around it (the list is symmetric), so
  // the sums run in the list's order whatever the threads.
  std::size_t overlaps = 0;
#pragma omp parallel for schedule(dynamic, 64) reduction(+ : overlaps) if (threaded(n))
  for (std::size_t k = 0; k < n; ++k) {
    Vec g = Vec::Zero();
    Vec first = Vec::Zero();  // the normal of the first contact k takes a share from
    bool facing = false;
    if (need[k]) {
      const auto take = [&](std::size_t i, const Vec& x_ki) {
        const double f = force[i].norm();
        if (f == 0.0) return;
        if (!(total[i] > 0.0)) {  // nothing to share with: i keeps its force
          if (i == k) g += force[i];
          return;
        }
        const Vec ni = force[i] / f;
        const double w = spread_weight<Dim>(ni, share[k], x_ki, p.h[i]);
        if (w == 0.0) return;
        if (first.squaredNorm() == 0.0)
          first = ni;
        else if (first.dot(ni) < -0.5)
          facing = true;
        g += force[i] * (w / total[i]);
      };
      take(k, Vec::Zero().eval());
      const auto pairs = pairs_of(nl, k);
      for (std::size_t e = 0; e < pairs.n; ++e) {
        const std::size_t i = pairs.j[e];
        take(i, (p.x[k] - p.x[i]).eval());
      }
    }
    spread[k] = g;
    if (facing) ++overlaps;
  }

#pragma omp parallel for schedule(static) if (threaded(n))
  for (std::size_t k = 0; k < n; ++k) {
    if (!need[k]) continue;
    p.a[k] += (spread[k] - force[k]) / p.m[k];
    force[k] = spread[k];
  }
  return overlaps;
}

template std::size_t spread_contact_forces<2>(Particles<2>&, const NeighbourList<2>&, const CorrectionCoefficients<2>*,
                                              std::vector<VecOf<2>>&, ContactSpreadScratch<2>&);
template std::size_t spread_contact_forces<3>(Particles<3>&, const NeighbourList<3>&, const CorrectionCoefficients<3>*,
                                              std::vector<VecOf<3>>&, ContactSpreadScratch<3>&);

}  // namespace anvil
