// The cell-list neighbour list against the O(N^2) oracle on random clouds with variable h
// (5000 particles: enough for the threaded build, see threaded() in particles.hpp), with and
// without a Verlet skin: a list built with skin s stays exact while no particle has moved more
// than s / 2.
#include "anvil/neighbour_search.hpp"
#include "anvil/isa.hpp"
#include "anvil/kernels.hpp"
#include "anvil/pair_kernel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <random>
#include <set>

namespace anvil {
namespace {

template <int Dim>
void compare_with_brute_force(std::size_t n, unsigned seed, double skin) {
  using Vec = typename NeighbourList<Dim>::Vec;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-1.0, 1.0), hs(0.05, 0.15);
  std::vector<Vec> x(n);
  std::vector<double> h(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < Dim; ++d) x[i][d] = pos(rng);
    h[i] = hs(rng);
  }
  // A far outlier makes the grid coarsen; duplicates test coincident particles.
  x[0] = Vec::Constant(50.0);
  x[1] = x[2];

  NeighbourList<Dim> nl;
  const double support = 2.0;
  nl.build(x, h, n, support, skin);
  // Every particle moves by up to (just under) half the skin, in a random direction.
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (auto& xi : x) {
    Vec d;
    for (int k = 0; k < Dim; ++k) d[k] = unit(rng);
    if (d.norm() > 0.0) {
      xi += 0.4999 * skin * d / d.norm();
    }
  }
  nl.evaluate_kernel(x, h, KernelType::cubic_spline);

  std::size_t pairs = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::set<std::uint32_t> expected;
    for (std::size_t j = 0; j < n; ++j) {
      const double r = support * 0.5 * (h[i] + h[j]);
      if (j != i && (x[i] - x[j]).squaredNorm() < r * r) expected.insert(static_cast<std::uint32_t>(j));
    }
    const std::set<std::uint32_t> got(nl.j.begin() + static_cast<std::ptrdiff_t>(nl.begin(i)),
                                      nl.j.begin() + static_cast<std::ptrdiff_t>(nl.end(i)));
    ASSERT_EQ(got.size(), nl.end(i) - nl.begin(i)) << "duplicate neighbour of " << i;
    ASSERT_EQ(got, expected) << "particle " << i;
    pairs += expected.size();
    // Stored kernel values are those of the pair's mean h.
    for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
      const std::size_t j = nl.j[k];
      const double hij = 0.5 * (h[i] + h[j]);
      const double r = (x[i] - x[j]).norm();
      // (to round-off: the list evaluates W and dW/dr with one division by h_ij)
      const double peak = CubicSplineKernel<Dim>::value(0.0, hij);
      EXPECT_NEAR(nl.w[k], CubicSplineKernel<Dim>::value(r, hij), 1e-14 * peak);
      EXPECT_NEAR(nl.f[k] * r, CubicSplineKernel<Dim>::derivative(r, hij), 1e-14 * peak / hij);
    }
  }
  EXPECT_GT(pairs, 10 * n) << "the cloud should be dense enough to exercise the cells";
  EXPECT_EQ(nl.pair_count(), pairs);
  if (skin > 0.0) {
    EXPECT_GT(nl.candidate.size(), pairs) << "the skin should add candidates";
  }
}

// A list that does not store its pairs gives each particle's from pairs_of: the same
// neighbours in the same order with W and dW/dr/r of the same bits as the stored list's, for
// both kernels, one h for all and h varying from particle to particle, after the particles
// have moved within the skin (with coincident particles and a far outlier, as above).
// 3000 particles in [-1, 1]^Dim with h = 0.1, or (varying) h in [0.05, 0.15] for all but
// every `shared`-th particle, which keeps 0.1.
template <int Dim>
struct Cloud {
  std::vector<typename NeighbourList<Dim>::Vec> x;
  std::vector<double> h;
};
template <int Dim>
Cloud<Dim> random_cloud(std::mt19937& rng, bool varying_h, std::size_t shared = 0) {
  const std::size_t n = 3000;
  std::uniform_real_distribution<double> pos(-1.0, 1.0), hs(0.05, 0.15);
  Cloud<Dim> c{std::vector<typename NeighbourList<Dim>::Vec>(n), std::vector<double>(n, 0.1)};
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < Dim; ++d) c.x[i][d] = pos(rng);
    if (varying_h && (shared == 0 || i % shared != 0)) c.h[i] = hs(rng);
  }
  return c;
}

template <int Dim>
void evaluated_pairs_are_the_stored(unsigned seed, bool uniform_h, KernelType kernel) {
  using Vec = typename NeighbourList<Dim>::Vec;
  std::mt19937 rng(seed);
  auto [x, h] = random_cloud<Dim>(rng, !uniform_h);
  const std::size_t n = x.size();
  std::uniform_real_distribution<double> unit(-0.01, 0.01);
  x[0] = Vec::Constant(50.0);
  x[1] = x[2];
  NeighbourList<Dim> stored, evaluated;
  evaluated.store_pairs = false;
  for (auto* nl : {&stored, &evaluated}) nl->build(x, h, n, 2.0, 0.05);
  for (auto& xi : x)
    for (int d = 0; d < Dim; ++d) xi[d] += unit(rng);  // at most 0.0174, within the skin's half
  for (auto* nl : {&stored, &evaluated}) nl->evaluate_kernel(x, h, kernel);
  ASSERT_TRUE(evaluated.j.empty() && evaluated.w.empty() && evaluated.f.empty()) << "nothing stored per slot";
  const auto counts = evaluated.pair_counts();
  std::size_t total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto a = pairs_of(stored, i), b = pairs_of(evaluated, i);
    ASSERT_EQ(a.n, stored.end(i) - stored.begin(i));
    ASSERT_EQ(a.n, b.n) << "particle " << i;
    ASSERT_EQ(counts[i], b.n);
    total += b.n;
    for (std::size_t k = 0; k < a.n; ++k) {
      ASSERT_EQ(a.j[k], b.j[k]) << "particle " << i << ", pair " << k;
      ASSERT_EQ(std::memcmp(&a.w[k], &b.w[k], sizeof(double)), 0) << "W of particle " << i << ", pair " << k;
      ASSERT_EQ(std::memcmp(&a.f[k], &b.f[k], sizeof(double)), 0) << "F of particle " << i << ", pair " << k;
    }
  }
  EXPECT_EQ(total, stored.pair_count());
  EXPECT_EQ(total, evaluated.pair_count());
  EXPECT_GT(total, 10 * n);
  EXPECT_EQ(stored.w_self, evaluated.w_self);
  EXPECT_LT(5 * evaluated.slot_bytes(), stored.slot_bytes());
  // Between builds the list holds its offsets, counts and self terms, no cell list.
  for (const auto* nl : {&stored, &evaluated})
    EXPECT_EQ(nl->other_bytes(), nl->offset.capacity() * sizeof(std::size_t) +
                                     nl->count.capacity() * sizeof(std::uint32_t) +
                                     nl->w_self.capacity() * sizeof(double));
}

TEST(NeighbourSearch, EvaluatedPairsAreTheStored2D) {
  evaluated_pairs_are_the_stored<2>(21, true, KernelType::cubic_spline);
  evaluated_pairs_are_the_stored<2>(22, false, KernelType::wendland_c2);
}
TEST(NeighbourSearch, EvaluatedPairsAreTheStored3D) {
  evaluated_pairs_are_the_stored<3>(23, false, KernelType::cubic_spline);
  evaluated_pairs_are_the_stored<3>(24, true, KernelType::wendland_c2);
}

// The refresh evaluates the kept pairs four at a time (pair_kernel.hpp): each pair's W and
// dW/dr / r must have the bits of that pair evaluated alone, by the operations the header
// states in scalar arithmetic, whichever lane and instruction set it falls to; for both
// kernels, one h for all and h varying, after the particles have moved within the skin.
template <int Dim, class Kernel>
void each_pair_evaluated_as_alone(unsigned seed, bool uniform_h, KernelType kernel) {
  using Vec = typename NeighbourList<Dim>::Vec;
  std::mt19937 rng(seed);
  auto [x, h] = random_cloud<Dim>(rng, !uniform_h, 3);  // some pairs share h, some do not
  const std::size_t n = x.size();
  std::uniform_real_distribution<double> unit(-0.01, 0.01);
  x[1] = x[2];  // coincident: no gradient
  const Isa before = active_isa();
  int compared = 0;
  for (const Isa isa : {Isa::generic, Isa::avx2, Isa::avx512}) {
    if (!cpu_supports(isa)) continue;
    use_isa(isa);
    NeighbourList<Dim> nl;
    std::vector<Vec> moved = x;
    nl.build(moved, h, n, 2.0, 0.05);
    for (auto& xi : moved)
      for (int d = 0; d < Dim; ++d) xi[d] += unit(rng);
    nl.evaluate_kernel(moved, h, kernel);
    std::size_t pairs = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
        const std::size_t j = nl.j[k];
        double r2 = 0.0;
        for (int d = 0; d < Dim; ++d) {
          const double dx = moved[i][d] - moved[j][d];
          r2 = d == 0 ? dx * dx : r2 + dx * dx;
        }
        const double r = std::sqrt(r2);
        const double inv_h = h[j] == h[i] ? 1.0 / h[i] : 1.0 / (0.5 * (h[i] + h[j]));
        const double q = r * inv_h;
        double scale = Kernel::sigma * inv_h;
        for (int d = 1; d < Dim; ++d) scale *= inv_h;
        const double inv_r = r > 0.0 ? 1.0 / r : 0.0;
        const double w = scale * Kernel::shape(q);
        const double f = scale * inv_h * Kernel::shape_derivative(q) * inv_r;
        ASSERT_EQ(std::memcmp(&nl.w[k], &w, sizeof w), 0) << "W of " << i << "-" << j << ", " << isa_name(isa);
        ASSERT_EQ(std::memcmp(&nl.f[k], &f, sizeof f), 0) << "F of " << i << "-" << j << ", " << isa_name(isa);
        ++pairs;
      }
    EXPECT_GT(pairs, 10 * n);
    ++compared;
  }
  use_isa(before);
  EXPECT_GE(compared, 1);
}

TEST(NeighbourSearch, EachPairEvaluatedAsAlone2D) {
  each_pair_evaluated_as_alone<2, WendlandC2Kernel<2>>(31, true, KernelType::wendland_c2);
  each_pair_evaluated_as_alone<2, CubicSplineKernel<2>>(32, false, KernelType::cubic_spline);
}
TEST(NeighbourSearch, EachPairEvaluatedAsAlone3D) {
  each_pair_evaluated_as_alone<3, CubicSplineKernel<3>>(33, true, KernelType::cubic_spline);
  each_pair_evaluated_as_alone<3, WendlandC2Kernel<3>>(34, false, KernelType::wendland_c2);
}

TEST(NeighbourSearch, EqualsBruteForce2D) { compare_with_brute_force<2>(5000, 1, 0.0); }
TEST(NeighbourSearch, EqualsBruteForce3D) { compare_with_brute_force<3>(5000, 2, 0.0); }
TEST(NeighbourSearch, SkinListEqualsBruteForceAfterMoving2D) { compare_with_brute_force<2>(5000, 3, 0.04); }
TEST(NeighbourSearch, SkinListEqualsBruteForceAfterMoving3D) { compare_with_brute_force<3>(5000, 4, 0.04); }

// The candidates themselves against the oracle, with one h for all: then every pair's radius
// is the cells' edge, and the candidates a particle has in the cells around its own reach out
// to the edge's full length. The scan skips the neighbouring cells that lie wholly beyond it,
// so a skip decided a little too early loses candidates here (checked: skipping cells
// beyond 95 % of the edge fails this test, in 2-D and 3-D).
template <int Dim>
void candidates_equal_brute_force(std::size_t n, unsigned seed) {
  using Vec = typename NeighbourList<Dim>::Vec;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-1.0, 1.0);
  std::vector<Vec> x(n);
  const std::vector<double> h(n, 0.1);
  for (auto& xi : x)
    for (int d = 0; d < Dim; ++d) xi[d] = pos(rng);
  const double support = 2.0, skin = 0.05;
  NeighbourList<Dim> nl;
  nl.build(x, h, n, support, skin);
  std::size_t total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::set<std::uint32_t> expected;
    for (std::size_t j = 0; j < n; ++j) {
      // The build's own arithmetic, so that no pair falls on the other side by round-off.
      const double radius = support * (0.5 * (h[i] + h[j])) + skin;
      double r2 = 0.0;
      for (int d = 0; d < Dim; ++d) r2 += (x[i][d] - x[j][d]) * (x[i][d] - x[j][d]);
      if (j != i && r2 < radius * radius) expected.insert(static_cast<std::uint32_t>(j));
    }
    const std::set<std::uint32_t> got(nl.candidate.begin() + static_cast<std::ptrdiff_t>(nl.offset[i]),
                                      nl.candidate.begin() + static_cast<std::ptrdiff_t>(nl.offset[i + 1]));
    ASSERT_EQ(got.size(), nl.offset[i + 1] - nl.offset[i]) << "duplicate candidate of " << i;
    ASSERT_EQ(got, expected) << "particle " << i;
    total += got.size();
  }
  EXPECT_GT(total, 10 * n) << "the cloud should be dense enough to exercise the cells";
}

TEST(NeighbourSearch, CandidatesEqualBruteForceToTheCellsEdge2D) { candidates_equal_brute_force<2>(4000, 21); }
TEST(NeighbourSearch, CandidatesEqualBruteForceToTheCellsEdge3D) { candidates_equal_brute_force<3>(6000, 22); }

// The cell order lists every particle once, cell by cell.
TEST(NeighbourSearch, CellOrderIsAPermutation) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(-1.0, 1.0);
  std::vector<Eigen::Vector3d> x(2000);
  for (auto& xi : x) xi = {pos(rng), pos(rng), pos(rng)};
  const std::vector<double> h(x.size(), 0.1);
  NeighbourList<3> nl;
  auto order = nl.cell_order(x, h, 2.0, 0.02);
  ASSERT_EQ(order.size(), x.size());
  // Consecutive particles in the order are near each other far more often than at random.
  std::size_t near = 0;
  for (std::size_t q = 1; q < order.size(); ++q) near += (x[order[q]] - x[order[q - 1]]).norm() < 0.44;
  EXPECT_GT(near, order.size() / 2);
  std::sort(order.begin(), order.end());
  for (std::size_t q = 0; q < order.size(); ++q) ASSERT_EQ(order[q], q);
}

// Only the first `owned` particles get lists, but they see all particles (later: ghosts).
TEST(NeighbourSearch, OwnedParticlesSeeGhosts) {
  std::vector<Eigen::Vector2d> x = {{0, 0}, {0.1, 0}, {0.2, 0}};
  std::vector<double> h(3, 0.06);
  NeighbourList<2> nl;
  nl.build(x, h, 1, 2.0);
  nl.evaluate_kernel(x, h, KernelType::cubic_spline);
  ASSERT_EQ(nl.offset.size(), 2u);
  ASSERT_EQ(nl.end(0) - nl.begin(0), 1u);
  EXPECT_EQ(nl.j[nl.begin(0)], 1u);
}

// Each particle's pairs as the global ids of its neighbours, in list order.
template <int Dim>
std::vector<std::vector<int>> id_sequences(const NeighbourList<Dim>& nl, const std::vector<int>& id,
                                           std::size_t owned) {
  std::vector<std::vector<int>> out(owned);
  for (std::size_t i = 0; i < owned; ++i)
    for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) out[i].push_back(id[nl.j[k]]);
  return out;
}

// With the global ids as the ordering's key, a particle's neighbours come in the same
// sequence (of ids) whatever the particles' storage order, and in a part of the cloud that
// holds its own particles plus every other within reach (the ghosts of a distributed run),
// laid over the whole cloud's extent. The oracle is the whole cloud's list in id order; a
// list ordered by index instead fails the first comparison.
template <int Dim>
void same_sequences_in_any_order_and_part(unsigned seed) {
  using Vec = typename NeighbourList<Dim>::Vec;
  using List = NeighbourList<Dim>;
  const std::size_t n = 6000;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-1.0, 1.0), hs(0.05, 0.08);
  std::vector<Vec> x(n);
  std::vector<double> h(n);
  std::vector<int> id(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < Dim; ++d) x[i][d] = pos(rng);
    h[i] = hs(rng);
    id[i] = static_cast<int>(i);
  }
  const double support = 2.0, skin = 0.02;
  List whole;
  whole.build(x, h, n, support, skin, {id});
  whole.evaluate_kernel(x, h, KernelType::wendland_c2);
  const auto expected = id_sequences(whole, id, n);  // indexed by id: storage = id here

  // Shuffled storage.
  std::vector<std::size_t> perm(n);
  for (std::size_t i = 0; i < n; ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<Vec> xs(n);
  std::vector<double> hs2(n);
  std::vector<int> ids(n);
  for (std::size_t i = 0; i < n; ++i) xs[i] = x[perm[i]], hs2[i] = h[perm[i]], ids[i] = id[perm[i]];
  List shuffled;
  shuffled.build(xs, hs2, n, support, skin, {ids});
  shuffled.evaluate_kernel(xs, hs2, KernelType::wendland_c2);
  const auto got = id_sequences(shuffled, ids, n);
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(got[i], expected[static_cast<std::size_t>(ids[i])]) << "id " << ids[i];

  // Three slabs along the first axis, each with its ghosts: every particle within the
  // largest candidate radius of the slab, appended after the slab's own in shuffled order.
  const auto extent = List::extent_of(x, h);
  const double reach = support * extent.h_max + skin;
  for (const auto& [a, b] : {std::pair{-1.0, -0.3}, std::pair{-0.3, 0.4}, std::pair{0.4, 1.0}}) {
    const auto inside = [a, b](const Vec& p) { return p[0] >= a && (p[0] < b || b == 1.0); };
    std::vector<Vec> px;
    std::vector<double> ph;
    std::vector<int> pid;
    for (const std::size_t i : perm)
      if (inside(x[i])) px.push_back(x[i]), ph.push_back(h[i]), pid.push_back(id[i]);
    const std::size_t owned = px.size();
    for (const std::size_t i : perm)
      if (!inside(x[i]) && x[i][0] > a - reach && x[i][0] < b + reach)
        px.push_back(x[i]), ph.push_back(h[i]), pid.push_back(id[i]);
    List part;
    part.build(px, ph, owned, support, skin, {pid, &extent});
    part.evaluate_kernel(px, ph, KernelType::wendland_c2);
    const auto in_part = id_sequences(part, pid, owned);
    for (std::size_t i = 0; i < owned; ++i)
      ASSERT_EQ(in_part[i], expected[static_cast<std::size_t>(pid[i])]) << "slab [" << a << ", " << b << "), id " << pid[i];
  }
}

TEST(NeighbourSearch, SameSequencesInAnyOrderAndPart2D) { same_sequences_in_any_order_and_part<2>(11); }
TEST(NeighbourSearch, SameSequencesInAnyOrderAndPart3D) { same_sequences_in_any_order_and_part<3>(12); }

// The per-slot arrays' storage (bulk_allocator.hpp): blocks from operator new below 2 MiB,
// mapped blocks above; both keep what is written through copies, growth and swaps.
TEST(NeighbourSearch, BulkStorageKeepsWhatIsWritten) {
  for (const std::size_t n : {std::size_t{100}, std::size_t{3} << 20}) {  // 800 B, 24 MiB
    BulkVector<double> a(n);
    for (std::size_t k = 0; k < n; ++k) a[k] = 0.5 * static_cast<double>(k);
    BulkVector<double> b = a;
    b.resize(2 * n);  // moves into a new block
    for (std::size_t k = n; k < 2 * n; ++k) b[k] = -1.0;
    for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(b[k], 0.5 * static_cast<double>(k)) << "n " << n << ", k " << k;
    BulkVector<double>().swap(a);
    EXPECT_EQ(a.capacity(), 0u);
    EXPECT_EQ(b[2 * n - 1], -1.0);
  }
}

// Where the system offers transparent huge pages to those who ask (madvise or always), a
// large list's arrays get them: the first touch of each 2 MiB is one page fault, not 512.
TEST(NeighbourSearch, LargeSlotArraysAskForHugePages) {
  std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  std::getline(mode, modes);
  if (modes.find("[never]") != std::string::npos || modes.empty())
    GTEST_SKIP() << "transparent huge pages are off here: " << modes;
  BulkVector<double> a(std::size_t{8} << 20);  // 64 MiB
  for (std::size_t k = 0; k < a.size(); ++k) a[k] = 1.0;
  // The mapping that holds the array: its AnonHugePages line in /proc/self/smaps.
  const auto at = reinterpret_cast<std::uintptr_t>(a.data());
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  long huge_kib = -1;
  while (std::getline(smaps, line)) {
    std::uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream range(line);
    if (range >> std::hex >> lo >> dash >> hi && dash == '-') {
      inside = lo <= at && at < hi;
      continue;
    }
    if (inside && line.rfind("AnonHugePages:", 0) == 0) huge_kib = std::stol(line.substr(14));
  }
  ASSERT_GE(huge_kib, 0) << "no mapping holds the array";
  EXPECT_GT(huge_kib, 0) << "64 MiB written, no huge page (transparent_hugepage: " << modes << ")";
}

}  // namespace
}  // namespace anvil
