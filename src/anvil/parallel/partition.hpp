#pragma once
// Which rank owns which particles: Zoltan's recursive coordinate bisection (RCB) over the
// particles' positions, with the cuts kept to boxes (RCB_RECTILINEAR_BLOCKS) so that each
// rank's particles fill a box and the halo around it is thin. The partition only places work:
// the physics does not depend on it (halo.hpp), so any partition gives the same results.

#include "anvil/parallel/comm.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace anvil::parallel {

// Every rank passes its points (x, y, z of each, 3 per point), their global ids and, if not
// empty, their weights (the work each stands for: the cuts balance the weights' sums);
// returns for each of this rank's points the rank it belongs to. One process: every point is its.
std::vector<int> partition(const Comm& comm, std::span<const double> xyz, std::span<const std::uint32_t> gid,
                           std::span<const float> weight = {});

}  // namespace anvil::parallel
