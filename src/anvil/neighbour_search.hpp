#pragma once
// Neighbour lists for the SPH sums, kept apart from the physics. A uniform cell list
// (cell edge = the largest interaction radius plus the skin, particles binned by a counting
// sort) yields a full list per particle: every j != i with |x_i - x_j| < support * h_ij,
// h_ij the pair mean. "Full" (each pair stored from both sides) is what lets every pass
// gather into its own particle i without atomics, and lets a later halo exchange add ghost
// particles without changing a pass.
//
// Verlet skin. build() stores the candidates of each particle: every j within
// support * h_ij + skin at the positions it is given. As long as no particle has moved more
// than skin / 2 since then, every pair within support is among the candidates, so build()
// need not run again; evaluate_kernel() runs every step on the current positions and keeps,
// in each particle's own slot range, the candidates within support (the same test as a build
// with no skin), in candidate order, with the plain kernel W_ij and F_ij = (dW/dr)/r for
// h_ij, so grad_i W_ij = F_ij (x_i - x_j) and every pass shares one kernel evaluation.
// Particle i's pairs are the slots [begin(i), end(i)); per-pair arrays (w, f, and those of
// other passes, e.g. the corrected gradients) are indexed by slot and have pairs() entries,
// some unused between one particle's last pair and the next one's first.
//
// Without store_pairs the list keeps the candidates only, and the passes evaluate each
// particle's pairs when they come to it, with the same bits (pairs_of, pair_kernel.hpp): a
// sixth of the memory per slot for one kernel evaluation per pair and pass.
//
// The list is a function of the positions and smoothing lengths passed to build(), the
// ordering (the keys, or without them the particles' order) and the skin, and of nothing
// else (not of the thread count). A restart that must
// continue bit for bit therefore restores every particle array, in the stored order (the
// solver keeps the positions at the last build in Particles::x_at_build and the original
// particle ids in Particles::id), plus the solver's count of builds since the last
// reordering, and then calls build() on x_at_build, not on x (SphSolver::rebuild_neighbours
// in solver.cpp does that).

#include "anvil/bulk_allocator.hpp"
#include "anvil/config.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace anvil {

template <int Dim>
struct NeighbourList {
  using Vec = Eigen::Matrix<double, Dim, 1>;

  std::vector<std::size_t> offset;      // slots of particle i: [offset[i], offset[i+1])
  BulkVector<std::uint32_t> candidate;  // within support * h_ij + skin at the last build
  std::vector<std::uint32_t> count;     // pairs within support among them, this evaluation
  BulkVector<std::uint32_t> j;          // per slot: the neighbour
  BulkVector<double> w;                 // W_ij
  BulkVector<double> f;                 // (dW/dr)/r; grad_i W_ij = f * (x_i - x_j)
  std::vector<double> w_self;           // W(0, h_i): the self term of kernel sums
  // Whether evaluate_kernel() fills count, j, w and f; if not, pairs_of (pair_kernel.hpp)
  // evaluates a particle's pairs when a pass asks for them.
  bool store_pairs = true;

  // With store_pairs: particle i's slots. pairs_of() serves either kind of list.
  std::size_t begin(std::size_t i) const { return offset[i]; }
  std::size_t end(std::size_t i) const { return offset[i] + count[i]; }
  std::size_t pairs() const { return j.size(); }  // slots, used or not
  std::size_t pair_count() const;                 // pairs within support
  std::vector<std::uint32_t> pair_counts() const; // per particle, either kind of list

  // One particle's pairs: n neighbours j[k], with W_ij = w[k] and (dW/dr)/r = f[k].
  struct Pairs {
    const std::uint32_t* j;
    const double* w;
    const double* f;
    std::size_t n;
  };
  // What the last evaluate_kernel() was given: the pairs are those of these positions and
  // smoothing lengths (which must stay as they are until the passes have read the pairs).
  struct Evaluation {
    const double* x = nullptr;  // Dim per particle
    const double* h = nullptr;
    KernelType kernel = KernelType::cubic_spline;
    double support = 2.0;
    bool uniform_h = true;  // one h for all: the pair loop reads no h_j
    double h_max = 0.0;     // the largest h: every pair lies within support * h_max
  };
  const Evaluation& evaluation() const { return evaluation_; }
  // Bytes held, for the memory figures: the per-slot arrays (candidate, j, w, f) and the
  // rest (per-particle offsets and counts, the cell list's scratch).
  std::size_t slot_bytes() const;
  std::size_t other_bytes() const;

  // The extent of the particles the grid is laid over: their bounding box, largest h and
  // count. Processes that each hold part of a scene pass the extent of all of them, so that
  // every one lays the same grid (its cells' coordinates and edge), each over the part of it
  // its particles occupy.
  struct Extent {
    Vec lo = Vec::Zero(), hi = Vec::Zero();
    double h_max = 0;
    std::size_t count = 0;
  };
  // What fixes the order of each particle's candidates. They come cell by cell, the cells
  // of a row along the first axis in order, the rows in a fixed order around the particle's
  // own cell; within a cell by `key` (the particles' global ids; empty: by index). With the
  // ids and one extent for all processes, a particle's list is the same sequence whichever
  // process holds it, in whatever storage order: the sums over it then have the same bits.
  struct Ordering {
    std::span<const int> key;
    const Extent* extent = nullptr;  // null: the extent of the particles given
  };
  static Extent extent_of(std::span<const Vec> x, std::span<const double> h);

  // Rebuilds the candidates of the first `owned` particles against all of `x`. `support` is
  // in units of h (2 for both kernels), `skin` a length.
  void build(std::span<const Vec> x, std::span<const double> h, std::size_t owned,
             double support, double skin = 0.0, const Ordering& ordering = {});
  // Keeps the candidates within support at the positions x and fills w and f with the
  // chosen kernel (dispatched once, outside the pair loop).
  void evaluate_kernel(std::span<const Vec> x, std::span<const double> h, KernelType kernel);
  // Frees the pairs evaluate_kernel() stored (j, w and f; the candidates and the counts
  // stay): a caller that holds much else for a while between steps gives that room back,
  // the next evaluate_kernel() filling them anew. Until then no pass may read the pairs.
  void release_pairs();
  // The particles in cell order (cells of the edge build() would use, x fastest), each
  // cell's particles in the order's key: what the solver reorders the particles by.
  std::vector<std::uint32_t> cell_order(std::span<const Vec> x, std::span<const double> h,
                                        double support, double skin, const Ordering& ordering = {});

 private:
  // The cells over the extent, of which these particles occupy the window of `dims` cells
  // from `first`: a cell's coordinates are those of the whole grid minus `first`.
  struct Grid {
    Vec lo;
    double cell = 0;
    std::size_t all[Dim] = {};    // the whole grid's cells along each axis
    std::size_t first[Dim] = {};  // the window's first cell
    std::size_t dims[Dim] = {};   // the window's cells along each axis
    std::size_t cells = 0;        // in the window
  };
  Grid bin(std::span<const Vec> x, std::span<const double> h, double support, double skin,
           const Ordering& ordering);
  // Room to reserve for the candidates of the first `owned` of x (binned into g).
  std::size_t candidate_room(const Grid& g, std::span<const Vec> x, std::size_t owned) const;
  // The cell list of a build or cell_order(), freed when build() ends.
  std::vector<std::uint32_t> cell_start_, sorted_;
  std::vector<std::size_t> cell_of_;
  std::vector<Vec> sorted_x_;     // positions and smoothing lengths in cell order: the
  std::vector<double> sorted_h_;  // candidates of a row of cells are read contiguously
  double support_ = 2.0;
  Evaluation evaluation_;
};

// The plain kernel and its first derivative for a kernel chosen at run time; for the
// kernel tests and the Monaghan artificial stress reference value W(dx).
double kernel_value(KernelType kernel, int dim, double r, double h);

}  // namespace anvil
