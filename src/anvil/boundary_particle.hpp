#pragma once
// The boundary detection of one particle, eq (25), for the pass of its own
// (boundary_detection.cpp) and for the rates' pass over the pairs that carries it
// (velocity_gradient.cpp): both give the same bits. Always inlined into the caller's particle
// loop, which is compiled per instruction set (isa.hpp).
//
// Eq (25): cs_i = sum_j V_j c_j W_ij over the plain kernel (the corrected one sums to 1 by
// construction and would hide the boundary). Inside a body cs_i / c_i is close to 1 and it
// drops near empty space. With several bodies the colour function is taken per body: c_j = 1
// on particle i's own body and 0 elsewhere, so another body counts as empty space and each
// body's face at an interface is flagged. (Numeric colours 1, 2, ... would make the departure
// depend on which body has the larger number: on the side of the smaller colour the sum
// rises above 1 even two layers deep, on the other it drops only by half as much.) For a
// single body this is eq (25) as written.
// The colour sum sees only missing particles. A rigid feature narrower than the kernel (a
// knife edge, the tip of a punch) empties too small a part of a neighbourhood to lower it
// below the threshold, and would slip between particles that cannot touch it
// (cases/hard/knife_edge.yaml). So with contact on, a particle whose neighbour on the same
// body (within the kernel's support) penetrated a target at the last contact pass is a
// boundary particle too: the target is next to it. On a flat contact that adds the layers behind the touching one, which do
// not penetrate and get no force.
//
// Four neighbours at a time (lanes.hpp), the colour sum in lanes with the self term in lane 0.

#include "anvil/lanes.hpp"
#include "anvil/passes.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace anvil::boundary_detail {

// What a pass settles once, before its particles, so that each particle's detection reads
// only what can change its result:
// - whether every particle, ghosts included, is on one body: then every neighbour is on
//   particle i's, and no body is read per pair;
// - the box around the particles that penetrated a target, widened by the largest support
//   radius: a particle farther than that from the box has no penetrating neighbour, and
//   reads no penetration per pair (none at all when no particle penetrated).
// The flags are those of a detection that reads everything.
template <int Dim>
struct Scan {
  using Vec = typename Particles<Dim>::Vec;
  bool one_body = true;
  const double* penetration = nullptr;  // null: no particle penetrated
  Vec lo, hi;                           // the widened box of those that did
};

template <int Dim>
Scan<Dim> scan(const Particles<Dim>& p, const NeighbourList<Dim>& nl, const BoundaryPart& part) {
  using Vec = typename Particles<Dim>::Vec;
  Scan<Dim> s;
  const std::size_t n = p.x.size();
  for (std::size_t j = 1; j < n && s.one_body; ++j) s.one_body = p.body[j] == p.body[0];
  if (!part.penetration) return s;
  const std::vector<double>& pen = *part.penetration;
  if (pen.size() < n) {  // not every neighbour's penetration at hand: read each pair's
    s.penetration = pen.data();
    s.lo = Vec::Constant(-std::numeric_limits<double>::infinity());
    s.hi = Vec::Constant(std::numeric_limits<double>::infinity());
    return s;
  }
  bool any = false;
  Vec lo = Vec::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t j = 0; j < n; ++j) {
    if (!(pen[j] > 0.0)) continue;
    any = true;
    lo = lo.cwiseMin(p.x[j]);
    hi = hi.cwiseMax(p.x[j]);
  }
  if (!any) return s;
  // A pair lies within support * h_ij <= support * h_max; the margin covers the round-off of
  // the pair test against the box's.
  const double reach = nl.evaluation().support * nl.evaluation().h_max * (1.0 + 1e-9);
  s.penetration = pen.data();
  s.lo = lo - Vec::Constant(reach);
  s.hi = hi + Vec::Constant(reach);
  return s;
}

// Particle i's colour ratio and flag, from V_j = volume[j].
template <int Dim>
ANVIL_LANE void detect_particle(const Particles<Dim>& p, const NeighbourList<Dim>& nl,
                                const typename NeighbourList<Dim>::Pairs& pairs, const double* volume,
                                const BoundaryPart& part, const Scan<Dim>& scan, std::size_t i) {
  using namespace lanes;
  bool near_penetration = scan.penetration != nullptr;
  for (int d = 0; d < Dim && near_penetration; ++d)
    near_penetration = p.x[i][d] >= scan.lo[d] && p.x[i][d] <= scan.hi[d];
  const double* penetration = near_penetration ? scan.penetration : nullptr;
  const double own = static_cast<double>(p.body[i]);
  D4 cs = zero();
  cs[0] = volume[i] * nl.w_self[i];
  M4 next_to_contact = M4{};
  const std::size_t end = pairs.n;
  for (std::size_t k = 0; k < end; k += width) {
    const Block b = block(pairs.j + k, end - k, static_cast<std::uint32_t>(i));
    M4 same = b.valid;
    if (!scan.one_body) {
      D4 body_j;
      for (int l = 0; l < width; ++l) body_j[l] = static_cast<double>(p.body[b.j[l]]);
      same &= body_j == own;
    }
    const D4 w = load(pairs.w + k, end - k);
    cs += where(same, gather(volume, b.j) * w);
    if (penetration) next_to_contact |= same & (w > 0.0) & (gather(penetration, b.j) > 0.0);
  }
  const double ratio = fold(cs);
  part.out.colour_ratio[i] = ratio;
  part.out.is_boundary[i] = ratio < part.threshold || any(next_to_contact);
}

}  // namespace anvil::boundary_detail
