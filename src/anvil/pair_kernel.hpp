#pragma once
// A particle's pairs within the kernel's support, each with W_ij and F_ij = (dW/dr)/r
// (grad_i W_ij = F_ij (x_i - x_j)), as the pair loops read them (neighbour_search.hpp).
//
// A list that stores its pairs (NeighbourList::store_pairs, the default) has them from its
// refresh, for every particle at once: 24 bytes per candidate slot (the candidate, the
// neighbour, W and F). One that does not keeps the candidates only (4 bytes a slot), and a
// pass evaluates each particle's pairs when it comes to it, into a scratch of the calling
// thread's, from which the pass's loops over them read them in the L1 cache. The evaluation
// is the refresh's own (evaluate_particle below, inlined into both), so the pairs and their
// bits are the same either way, on every instruction set. The cost is one kernel evaluation
// per pair and pass against one per pair and step (docs/performance.md has both figures).
//
// pairs_of(nl, i) returns particle i's pairs; from a list that does not store them they stay
// valid until the same thread's next call, so a loop takes one particle's pairs at a time.
// Always inlined into the caller's particle loop, which is compiled per instruction set
// (isa.hpp).

#include "anvil/kernels.hpp"
#include "anvil/lanes.hpp"
#include "anvil/neighbour_search.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace anvil {

namespace pair_detail {

// Particle i's candidates within support at the positions of the list's evaluation, in
// candidate order, into j, w and f (room for all of i's candidates); returns how many.
//
// Two loops, four lanes at a time (lanes.hpp). The first keeps the candidates within support
// (the test of a build without skin) and their r^2: each lane is written to the next free
// slot, which only advances for a kept pair, so the pairs stay in candidate order and the
// slot never passes the candidate being read (r^2 waits in f). The second evaluates W and
// dW/dr / r of the kept pairs only, whole blocks at a time: the square root, the divisions
// and the kernel's polynomial are not spent on the candidates a skin adds. Each pair's
// arithmetic is its own lane's, so the grouping changes no bit. W and dW/dr / r take one
// division by r, and one by h_ij only in a block where some h_j differs from h_i (most
// pairs share h, one per body: 0.5 (h_i + h_i) is h_i exactly, so the division once per
// particle gives the same bits, as does the support radius of h_i for all when every
// particle has the same h).
template <int Dim, class Kernel>
ANVIL_LANE std::size_t evaluate_particle(const NeighbourList<Dim>& nl, std::size_t i, std::uint32_t* j,
                                         double* w, double* f) {
  using namespace lanes;
  const auto& at = nl.evaluation();
  const double* xs = at.x;
  const double hi = at.h[i];
  const std::uint32_t* candidate = nl.candidate.data();
  std::size_t kept = 0;
  const std::size_t end = nl.offset[i + 1];
  for (std::size_t k = nl.offset[i]; k < end; k += width) {
    const Block b = block(candidate + k, end - k, static_cast<std::uint32_t>(i));
    const auto xj = gather_rows<Dim>(xs, b.j, Dim);
    D4 r2 = zero();
    for (int d = 0; d < Dim; ++d) {
      const D4 dx = xs[i * Dim + static_cast<std::size_t>(d)] - xj[d];
      r2 = d == 0 ? dx * dx : r2 + dx * dx;
    }
    D4 radius = splat(at.support * hi);
    if (!at.uniform_h) radius = at.support * (0.5 * (hi + gather(at.h, b.j)));
    const M4 keep = b.valid & (r2 < radius * radius);
    const int lanes_here = static_cast<int>(std::min<std::size_t>(width, end - k));
    for (int l = 0; l < lanes_here; ++l) {
      j[kept] = b.j[l];
      f[kept] = r2[l];
      kept += static_cast<std::size_t>(keep[l] & 1);
    }
  }
  const double inv_hi = 1.0 / hi;
  for (std::size_t k = 0; k < kept; k += width) {
    const std::size_t here = std::min<std::size_t>(width, kept - k);
    const D4 r = lanes::sqrt(load(f + k, kept - k));  // +0 past the last pair: not stored
    D4 inv_h = splat(inv_hi);
    if (!at.uniform_h) {
      const D4 hj = gather(at.h, block(j + k, kept - k, static_cast<std::uint32_t>(i)).j);
      const M4 same_h = hj == hi;
      if (any(~same_h)) inv_h = select(same_h, inv_h, 1.0 / (0.5 * (hi + hj)));
    }
    const D4 q = r * inv_h;
    D4 scale = Kernel::sigma * inv_h;
    for (int d = 1; d < Dim; ++d) scale *= inv_h;
    // Coincident particles have no direction between them: no gradient.
    const D4 inv_r = select(r > 0.0, 1.0 / r, zero());
    const D4 wk = scale * Kernel::shape(q);
    const D4 fk = scale * inv_h * Kernel::shape_derivative(q) * inv_r;
    if (here == width) {
      std::memcpy(w + k, &wk, sizeof wk);
      std::memcpy(f + k, &fk, sizeof fk);
    } else {
      for (std::size_t l = 0; l < here; ++l) {
        w[k + l] = wk[l];
        f[k + l] = fk[l];
      }
    }
  }
  return kept;
}

// One particle's pairs, evaluated: the thread's scratch.
struct PairScratch {
  std::vector<std::uint32_t> j;
  std::vector<double> w, f;
};

// Asks for the cache lines of [begin, begin + bytes).
ANVIL_LANE void prefetch_lines(const void* begin, std::size_t bytes) {
  constexpr std::uintptr_t line = 64;
  const auto end = reinterpret_cast<std::uintptr_t>(begin) + bytes;
  for (auto a = reinterpret_cast<std::uintptr_t>(begin) & ~(line - 1); a < end; a += line)
    __builtin_prefetch(reinterpret_cast<const void*>(a));
}

}  // namespace pair_detail

// The cache lines of particle i's stored pairs (its j, w and f), asked for ahead of their
// use: the passes take the particles in order, so pairs_of(nl, i) asks for i + 1's while the
// caller works on i's (the A/B figures are in docs/performance.md).
template <int Dim>
ANVIL_LANE void prefetch_pairs(const NeighbourList<Dim>& nl, std::size_t i) {
  if (i >= nl.count.size()) return;
  using pair_detail::prefetch_lines;
  const std::size_t b = nl.begin(i), n = nl.count[i];
  prefetch_lines(nl.j.data() + b, n * sizeof(std::uint32_t));
  prefetch_lines(nl.w.data() + b, n * sizeof(double));
  prefetch_lines(nl.f.data() + b, n * sizeof(double));
}

template <int Dim>
ANVIL_LANE typename NeighbourList<Dim>::Pairs pairs_of(const NeighbourList<Dim>& nl, std::size_t i) {
  if (nl.store_pairs) {
    prefetch_pairs(nl, i + 1);
    return {nl.j.data() + nl.begin(i), nl.w.data() + nl.begin(i), nl.f.data() + nl.begin(i), nl.count[i]};
  }
  static thread_local pair_detail::PairScratch scratch;
  const std::size_t candidates = nl.offset[i + 1] - nl.offset[i];
  if (scratch.j.size() < candidates) {
    const std::size_t room = std::max<std::size_t>(2 * candidates, 256);
    scratch.j.resize(room);
    scratch.w.resize(room);
    scratch.f.resize(room);
  }
  std::size_t n = 0;
  switch (nl.evaluation().kernel) {
    case KernelType::cubic_spline:
      n = pair_detail::evaluate_particle<Dim, CubicSplineKernel<Dim>>(nl, i, scratch.j.data(), scratch.w.data(),
                                                                        scratch.f.data());
      break;
    case KernelType::wendland_c2:
      n = pair_detail::evaluate_particle<Dim, WendlandC2Kernel<Dim>>(nl, i, scratch.j.data(), scratch.w.data(),
                                                                       scratch.f.data());
      break;
  }
  return {scratch.j.data(), scratch.w.data(), scratch.f.data(), n};
}

}  // namespace anvil
