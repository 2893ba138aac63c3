#include "anvil/neighbour_search.hpp"

#include "anvil/isa.hpp"
#include "anvil/kernels.hpp"
#include "anvil/lanes.hpp"
#include "anvil/pair_kernel.hpp"
#include "anvil/particles.hpp"

#include <omp.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace anvil {

namespace {

// The cell of p in the window: its coordinates in the whole grid (the same on every process)
// less the window's first cell.
template <class Grid, class Vec>
auto coords(const Grid& g, const Vec& p) {
  constexpr int Dim = static_cast<int>(Vec::RowsAtCompileTime);
  std::array<std::size_t, Dim> c{};
  for (int d = 0; d < Dim; ++d) {
    const double at = std::max(0.0, (p[d] - g.lo[d]) / g.cell);
    c[d] = std::min(g.all[d] - 1, static_cast<std::size_t>(at)) - g.first[d];
  }
  return c;
}

template <class T, class A>
void release(std::vector<T, A>& a) {
  std::vector<T, A>().swap(a);
}

// a.resize(n), to exactly n when it grows past its capacity (a resize grows the capacity
// geometrically: a list of a few more candidates than the last would hold up to twice its
// slots).
template <class T, class A>
void resize_exactly(std::vector<T, A>& a, std::size_t n) {
  if (n > a.capacity()) release(a);
  a.resize(n);
}

// Hands the whole pages within [begin, end) back to the system (their contents are not read
// again): the memory of an array already copied, before the array itself is freed.
void discard(const void* begin, const void* end) {
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const std::uintptr_t lo = (reinterpret_cast<std::uintptr_t>(begin) + page - 1) / page * page;
  const std::uintptr_t hi = reinterpret_cast<std::uintptr_t>(end) / page * page;
  if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_DONTNEED);
}

template <class Grid, std::size_t Dim>
std::size_t linear(const Grid& g, const std::array<std::size_t, Dim>& c) {
  std::size_t k = c[Dim - 1];
  for (int d = static_cast<int>(Dim) - 2; d >= 0; --d) k = k * g.dims[d] + c[d];
  return k;
}

}  // namespace

template <int Dim>
typename NeighbourList<Dim>::Extent NeighbourList<Dim>::extent_of(std::span<const Vec> x,
                                                                  std::span<const double> h) {
  Extent e;
  e.count = x.size();
  if (x.empty()) return e;
  e.lo = x[0];
  e.hi = x[0];
  for (std::size_t i = 0; i < x.size(); ++i) {
    e.lo = e.lo.cwiseMin(x[i]);
    e.hi = e.hi.cwiseMax(x[i]);
    e.h_max = std::max(e.h_max, h[i]);
  }
  return e;
}

template <int Dim>
typename NeighbourList<Dim>::Grid NeighbourList<Dim>::bin(std::span<const Vec> x,
                                                          std::span<const double> h,
                                                          double support, double skin,
                                                          const Ordering& ordering) {
  const std::size_t n = x.size();
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("neighbour list: more than 2^32 particles");
  const Extent local = extent_of(x, h);
  const Extent& all = ordering.extent ? *ordering.extent : local;
  Grid g;
  g.lo = all.lo;
  // The cell edge is the largest interaction radius, so all neighbours of a particle lie in
  // the 3^Dim cells around its own. Bodies far apart would make the grid huge: widen the cells
  // until there are at most a few per particle (correct, only slower).
  g.cell = support * all.h_max + skin;
  for (;;) {
    double total = 1.0;
    for (int d = 0; d < Dim; ++d) {
      g.all[d] = static_cast<std::size_t>(std::floor((all.hi[d] - all.lo[d]) / g.cell)) + 1;
      total *= static_cast<double>(g.all[d]);
    }
    if (total <= 4.0 * static_cast<double>(all.count) + 64.0) break;
    g.cell *= 2.0;
  }
  // The window: the cells from the one of the particles' lowest corner to their highest's.
  for (int d = 0; d < Dim; ++d) {
    g.dims[d] = g.all[d];
    g.first[d] = 0;
  }
  if (ordering.extent) {
    const auto lo = coords(g, local.lo), hi = coords(g, local.hi);
    for (int d = 0; d < Dim; ++d) {
      g.first[d] = lo[d];
      g.dims[d] = hi[d] - lo[d] + 1;
    }
  }
  g.cells = 1;
  for (int d = 0; d < Dim; ++d) g.cells *= g.dims[d];

  // Counting sort of the particles into cells, then each cell's particles by their key.
  cell_of_.resize(n);
  cell_start_.assign(g.cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of_[i] = linear(g, coords(g, x[i]));
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t k = 0; k < g.cells; ++k) cell_start_[k + 1] += cell_start_[k];
  sorted_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) sorted_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }
  if (!ordering.key.empty()) {
    const std::span<const int> key = ordering.key;
#pragma omp parallel for schedule(static) if (threaded(n))
    for (std::size_t k = 0; k < g.cells; ++k)
      std::sort(sorted_.begin() + cell_start_[k], sorted_.begin() + cell_start_[k + 1],
                [key](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  }
  return g;
}

template <int Dim>
std::vector<std::uint32_t> NeighbourList<Dim>::cell_order(std::span<const Vec> x,
                                                          std::span<const double> h,
                                                          double support, double skin,
                                                          const Ordering& ordering) {
  if (x.empty()) return {};
  bin(x, h, support, skin, ordering);
  return sorted_;
}

template <int Dim>
void NeighbourList<Dim>::build(std::span<const Vec> x, std::span<const double> h,
                               std::size_t owned, double support, double skin,
                               const Ordering& ordering) {
  const std::size_t n = x.size();
  support_ = support;
  offset.assign(owned + 1, 0);
  release(candidate);  // the new list is built beside nothing of the old one
  if (store_pairs) {
    count.assign(owned, 0);
    j.clear();
  }
  if (n == 0) return;
  const Grid g = bin(x, h, support, skin, ordering);
  sorted_x_.resize(n);
  sorted_h_.resize(n);
  for (std::size_t q = 0; q < n; ++q) {
    sorted_x_[q] = x[sorted_[q]];
    sorted_h_[q] = h[sorted_[q]];
  }

  // Each thread gathers the pairs of a contiguous block of particles into its own buffer;
  // the blocks are then concatenated in order, so the list is the same for any thread count.
  // The first block's buffer becomes the list, with room reserved for all (reserved pages
  // that are never written take no memory), so that the list is never held twice.
  const int threads = omp_get_max_threads();
  std::vector<BulkVector<std::uint32_t>> buffers(static_cast<std::size_t>(threads));
  const std::size_t room = candidate_room(g, x, owned);
  buffers[0].reserve(room);
  const double* xs = sorted_x_.data()->data();
  // A neighbouring cell, or row of cells, whose every point lies a cell's edge or more from a
  // particle holds none of its candidates (the edge is the largest radius): the scan skips it.
  // The list is the same, in the same order. The reach is the edge plus a margin far above
  // the round-off of the cells' faces.
  double extent = 0.0;
  for (int d = 0; d < Dim; ++d)
    extent = std::max(extent, std::abs(g.lo[d]) + g.cell * static_cast<double>(g.all[d]));
  const double reach = g.cell + 1e-12 * extent, reach2 = reach * reach;
  for_each_thread(threads, threaded(owned), [&](int thread, int team) ANVIL_INLINE {
    using namespace lanes;
    const auto t = static_cast<std::size_t>(thread);
    const auto nt = static_cast<std::size_t>(team);
    const std::size_t b = owned * t / nt, e = owned * (t + 1) / nt;
    auto& buf = buffers[t];
    if (t > 0) buf.reserve(room / nt + 64);
    std::vector<std::uint32_t> scratch(256);  // one particle's candidates (3-D)
    std::size_t found = 0;
    for (std::size_t i = b; i < e; ++i) {
      const auto ci = coords(g, x[i]);
      const double hi = h[i];
      // How far the particle lies from its cell's lower and upper faces along each axis.
      std::array<double, Dim> below, above;
      for (int d = 0; d < Dim; ++d) {
        const double face = g.lo[d] + static_cast<double>(ci[d] + g.first[d]) * g.cell;
        below[d] = std::max(0.0, x[i][d] - face);
        above[d] = std::max(0.0, face + g.cell - x[i][d]);
      }
      std::array<std::size_t, Dim> c{};
      const std::size_t before = buf.size();
      found = 0;
      // Visit the 3^Dim cells around ci, row by row: the (up to) three cells of a row along
      // the first axis are consecutive in cell order, so their particles are one range of
      // sorted_, visited in the same order as cell by cell, four at a time (lanes.hpp).
      const std::size_t first_in_grid = ci[0] > 0 ? ci[0] - 1 : 0;
      const std::size_t last_in_grid = std::min(ci[0] + 1, g.dims[0] - 1);
      int rows = 1;
      for (int d = 1; d < Dim; ++d) rows *= 3;
      for (int s = 0; s < rows; ++s) {
        int rest = s;
        bool inside = true;
        double across = 0.0;  // the squared distance to the row's cells across the first axis
        for (int d = 1; d < Dim; ++d) {
          const int step = rest % 3 - 1;
          const long k = static_cast<long>(ci[d]) + step;
          rest /= 3;
          if (k < 0 || k >= static_cast<long>(g.dims[d])) {
            inside = false;
            break;
          }
          c[d] = static_cast<std::size_t>(k);
          const double gap = step < 0 ? below[d] : step > 0 ? above[d] : 0.0;
          across += gap * gap;
        }
        if (!inside || across >= reach2) continue;
        std::size_t first = first_in_grid, last = last_in_grid;
        if (first < ci[0] && across + below[0] * below[0] >= reach2) first = ci[0];
        if (last > ci[0] && across + above[0] * above[0] >= reach2) last = ci[0];
        c[0] = first;
        const std::size_t k_first = linear(g, c);
        const std::size_t k_end = k_first + (last - first) + 1;
        const std::uint32_t q_end = cell_start_[k_end];
        for (std::uint32_t q = cell_start_[k_first]; q < q_end; q += width) {
          U4 idx;  // the positions in cell order; past the row's end, its first again
          for (int l = 0; l < width; ++l) idx[l] = q + static_cast<std::uint32_t>(l) < q_end ? q + l : q;
          const auto xq = gather_rows<Dim>(xs, idx, Dim);
          const D4 radius = support * (0.5 * (hi + gather(sorted_h_.data(), idx))) + skin;
          D4 r2 = zero();
          for (int d = 0; d < Dim; ++d) {
            const D4 dx = x[i][d] - xq[d];
            r2 = d == 0 ? dx * dx : r2 + dx * dx;
          }
          const M4 near = r2 < radius * radius;
          const int lanes_here = static_cast<int>(std::min<std::uint32_t>(width, q_end - q));
          if constexpr (Dim == 3) {
            // Branch-free in 3-D, where about one scanned particle in seven is a candidate
            // and a branch per lane mispredicts (1.7x faster, neighbour_bench BM_Build<3>):
            // every lane is written, the end only advances for a candidate. In 2-D, where
            // about one in three is, the branch is the faster (18 against 25 ms, BM_Build<2>).
            if (found + width > scratch.size()) scratch.resize(2 * scratch.size() + width);
            for (int l = 0; l < lanes_here; ++l) {
              const std::uint32_t jq = sorted_[q + l];
              scratch[found] = jq;
              found += static_cast<std::size_t>((near[l] & 1) & (jq != i));
            }
          } else {
            for (int l = 0; l < lanes_here; ++l)
              if (near[l] && sorted_[q + l] != i) buf.push_back(sorted_[q + l]);
          }
        }
      }
      if constexpr (Dim == 3)
        buf.insert(buf.end(), scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(found));
      offset[i + 1] = buf.size() - before;
    }
  });
  for (std::size_t i = 0; i < owned; ++i) offset[i + 1] += offset[i];
  // The other blocks appended a piece at a time, each piece's memory handed back to the system
  // once copied: the list is never held twice, not even the blocks past the first.
  candidate = std::move(buffers[0]);
  constexpr std::size_t piece = std::size_t{1} << 20;  // 4 MB
  for (std::size_t t = 1; t < buffers.size(); ++t) {
    const auto& buf = buffers[t];
    for (std::size_t k = 0; k < buf.size(); k += piece) {
      const std::size_t e = std::min(buf.size(), k + piece);
      candidate.insert(candidate.end(), buf.begin() + static_cast<std::ptrdiff_t>(k),
                       buf.begin() + static_cast<std::ptrdiff_t>(e));
      discard(buf.data() + k, buf.data() + e);
    }
    release(buffers[t]);
  }
  // The cell list is the build's alone: the passes between builds need none of it.
  release(cell_start_), release(sorted_), release(cell_of_), release(sorted_x_), release(sorted_h_);
}

template <int Dim>
std::size_t NeighbourList<Dim>::candidate_room(const Grid& g, std::span<const Vec> x, std::size_t owned) const {
  // The particles of the 3^Dim cells around each particle bound its candidates; those within
  // a sphere of the cell's edge are on average pi / 9 (2-D) or 4 pi / 81 (3-D) of them at a
  // uniform density. Half as much again for a margin: the list grows as a vector would past it.
  const double share = Dim == 2 ? std::numbers::pi / 9.0 : 4.0 * std::numbers::pi / 81.0;
  double scanned = 0;
  for (std::size_t i = 0; i < owned; ++i) {
    const auto ci = coords(g, x[i]);
    std::size_t lo[Dim], hi[Dim];
    for (int d = 0; d < Dim; ++d) {
      lo[d] = ci[d] > 0 ? ci[d] - 1 : 0;
      hi[d] = std::min(ci[d] + 1, g.dims[d] - 1);
    }
    std::array<std::size_t, Dim> c{};
    c[0] = lo[0];
    // Rows along the first axis are consecutive cells: one difference of cell_start_ each.
    const auto row = [&] {
      const std::size_t k = linear(g, c);
      scanned += static_cast<double>(cell_start_[k + hi[0] - lo[0] + 1] - cell_start_[k]);
    };
    if constexpr (Dim == 2) {
      for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1]) row();
    } else {
      for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2])
        for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1]) row();
    }
  }
  return static_cast<std::size_t>(1.5 * share * scanned) + 64;
}

template <int Dim>
std::size_t NeighbourList<Dim>::pair_count() const {
  std::size_t total = 0;
  for (const auto c : pair_counts()) total += c;
  return total;
}

namespace {
template <class T, class A>
std::size_t held(const std::vector<T, A>& a) {
  return a.capacity() * sizeof(T);
}
}  // namespace

template <int Dim>
std::size_t NeighbourList<Dim>::slot_bytes() const {
  // The candidates' room past their end is reserved, never written: it takes no memory.
  return candidate.size() * sizeof(std::uint32_t) + held(j) + held(w) + held(f);
}

template <int Dim>
std::size_t NeighbourList<Dim>::other_bytes() const {
  return held(offset) + held(count) + held(w_self) + held(cell_start_) + held(sorted_) +
         held(cell_of_) + held(sorted_x_) + held(sorted_h_);
}

namespace {

// Every particle's pairs into its slots (pair_kernel.hpp).
template <int Dim, class Kernel>
void fill_kernel(NeighbourList<Dim>& nl) {
  const std::size_t owned = nl.offset.size() - 1;
  resize_exactly(nl.j, nl.candidate.size());
  resize_exactly(nl.w, nl.candidate.size());
  resize_exactly(nl.f, nl.candidate.size());
  resize_exactly(nl.count, owned);
  for_each_particle(owned, [&](std::size_t i) ANVIL_INLINE {
    const std::size_t first = nl.offset[i];
    nl.count[i] = static_cast<std::uint32_t>(pair_detail::evaluate_particle<Dim, Kernel>(
        nl, i, nl.j.data() + first, nl.w.data() + first, nl.f.data() + first));
  });
}

}  // namespace

template <int Dim>
void NeighbourList<Dim>::evaluate_kernel(std::span<const Vec> x, std::span<const double> h,
                                         KernelType kernel) {
  const std::size_t owned = offset.size() - 1;
  // One smoothing length for all (one body, or bodies alike): no h_j to read per pair.
  const auto [h_min, h_max] = std::minmax_element(h.begin(), h.end());
  evaluation_ = {x.data()->data(), h.data(), kernel, support_, h.empty() || *h_min == *h_max,
                 h.empty() ? 0.0 : *h_max};
  // W(0, h_i): evaluated once for each run of equal h (every particle of a body shares one).
  w_self.resize(owned);
  double last_h = 0.0, last_w = 0.0;
  for (std::size_t i = 0; i < owned; ++i) {
    if (i == 0 || h[i] != last_h) {
      last_h = h[i];
      last_w = kernel_value(kernel, Dim, 0.0, last_h);
    }
    w_self[i] = last_w;
  }
  if (!store_pairs) {
    release(j);
    release(w);
    release(f);
    release(count);
    return;
  }
  if (kernel == KernelType::cubic_spline)
    fill_kernel<Dim, CubicSplineKernel<Dim>>(*this);
  else
    fill_kernel<Dim, WendlandC2Kernel<Dim>>(*this);
}

template <int Dim>
void NeighbourList<Dim>::release_pairs() {
  release(j);
  release(w);
  release(f);
}

template <int Dim>
std::vector<std::uint32_t> NeighbourList<Dim>::pair_counts() const {
  if (store_pairs) return count;
  const std::size_t owned = offset.empty() ? 0 : offset.size() - 1;
  std::vector<std::uint32_t> out(owned);
  for_each_particle(owned, [&](std::size_t i) ANVIL_INLINE {
    out[i] = static_cast<std::uint32_t>(pairs_of(*this, i).n);
  });
  return out;
}

double kernel_value(KernelType kernel, int dim, double r, double h) {
  const bool cubic = kernel == KernelType::cubic_spline;
  if (dim == 2)
    return cubic ? CubicSplineKernel<2>::value(r, h) : WendlandC2Kernel<2>::value(r, h);
  return cubic ? CubicSplineKernel<3>::value(r, h) : WendlandC2Kernel<3>::value(r, h);
}

template struct NeighbourList<2>;
template struct NeighbourList<3>;

}  // namespace anvil
