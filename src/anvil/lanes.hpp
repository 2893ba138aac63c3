#pragma once
// Four-lane double vectors for the pair loops: a particle's neighbours are taken four at a
// time, each lane one neighbour. The types are GCC/Clang vector extensions; the compiler
// lowers a four-lane operation to one AVX2 or AVX-512 (256-bit) instruction or two SSE2 ones,
// each lane an IEEE operation, so with contraction off (-ffp-contract=off) a loop written with
// them gives the same bits on every instruction set (isa.hpp). Four lanes, not eight: on this
// project's reference machine (AMD Zen 4, whose AVX-512 units are 256 bits wide) eight lanes
// are no faster with AVX-512, and with AVX2, whose 16 registers then spill, slower than one
// neighbour at a time (docs/performance.md).
//
// Sums over a particle's neighbours are kept per lane: lane l adds the neighbours
// k = l, l + 4, l + 8, ... of the list in order, and fold() adds the four partial sums by a
// fixed tree. That order is part of the result (it is not the order of a scalar loop), and
// it is the same for any instruction set, thread count or process count. Lanes past the end
// of a list read a valid particle (the particle itself) and are masked to zero; adding +0
// leaves a partial sum's bits unchanged.
//
// Everything here is always inlined: these types are never passed between functions compiled
// for different instruction sets.

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace anvil::lanes {

constexpr int width = 4;
using D4 = double __attribute__((vector_size(32)));
using M4 = long long __attribute__((vector_size(32)));  // masks: all bits set is true
using U4 = std::uint32_t __attribute__((vector_size(16)));

#define ANVIL_LANE inline __attribute__((always_inline))

ANVIL_LANE D4 splat(double a) { return D4{} + a; }
ANVIL_LANE D4 zero() { return D4{}; }
ANVIL_LANE D4 select(M4 m, D4 a, D4 b) { return m ? a : b; }
ANVIL_LANE D4 where(M4 m, D4 a) { return m ? a : D4{}; }  // a where m, else +0
ANVIL_LANE D4 positive(D4 a) { return a > 0.0 ? a : D4{}; }
ANVIL_LANE D4 sqrt(D4 a) {
  D4 r;
  for (int l = 0; l < width; ++l) r[l] = __builtin_sqrt(a[l]);
  return r;
}
ANVIL_LANE bool any(M4 m) {
  long long r = 0;
  for (int l = 0; l < width; ++l) r |= m[l];
  return r != 0;
}

// The fixed order in which the four partial sums are added.
ANVIL_LANE double fold(D4 s) {
  return (s[0] + s[2]) + (s[1] + s[3]);
}

// A block of up to four neighbours of one particle: their indices (the particle itself in the
// lanes past the list's end) and which lanes are real.
struct Block {
  U4 j;
  M4 valid;
};
ANVIL_LANE Block block(const std::uint32_t* list, std::size_t remaining, std::uint32_t self) {
  Block b;
  if (remaining >= width) {  // all but a list's last block: one load
    std::memcpy(&b.j, list, sizeof b.j);
    b.valid = M4{} - 1;
    return b;
  }
  for (int l = 0; l < width; ++l) {
    const bool in = static_cast<std::size_t>(l) < remaining;
    b.j[l] = in ? list[l] : self;
    b.valid[l] = in ? -1 : 0;
  }
  return b;
}

// The particles first, ..., first + n - 1 (n of 1 to 4) as lanes, the last again past n: a
// block of a per-particle pass, whose lanes past n are computed and not stored.
ANVIL_LANE U4 particles_from(std::size_t first, std::size_t n) {
  U4 i;
  for (int l = 0; l < width; ++l)
    i[l] = static_cast<std::uint32_t>(first + (static_cast<std::size_t>(l) < n ? static_cast<std::size_t>(l) : n - 1));
  return i;
}

// a[0..4), the lanes from `remaining` on +0 (a per-pair array of a list, read at its end).
ANVIL_LANE D4 load(const double* a, std::size_t remaining) {
  D4 r;
  if (remaining >= width) {
    std::memcpy(&r, a, sizeof r);
    return r;
  }
  for (int l = 0; l < width; ++l) r[l] = static_cast<std::size_t>(l) < remaining ? a[l] : 0.0;
  return r;
}

// values[j[l] * stride + component] per lane: a field of the neighbours, for arrays of
// doubles (stride 1) or of fixed-size Eigen vectors and matrices (stride = their size).
ANVIL_LANE D4 gather(const double* values, U4 j, int stride = 1, int component = 0) {
  D4 r;
  for (int l = 0; l < width; ++l) r[l] = values[static_cast<std::size_t>(j[l]) * stride + component];
  return r;
}

using D2 = double __attribute__((vector_size(16)));

// The first N entries of each lane's row values[j[l] * stride, ...), one vector per entry: a
// field of fixed-size Eigen vectors or matrices (stride = their size, entries in Eigen's
// column-major order) at the four neighbours. Read as whole rows (four- and two-double loads,
// transposed by shuffles) instead of entry by entry: the same values with a third of the load
// and insert instructions. Reads nothing past a row's N entries.
template <int N>
ANVIL_LANE std::array<D4, N> gather_rows(const double* values, U4 j, int stride) {
  std::array<D4, N> out;
  const double* row[width];
  for (int l = 0; l < width; ++l) row[l] = values + static_cast<std::size_t>(j[l]) * stride;
  int c = 0;
  for (; c + 4 <= N; c += 4) {
    D4 r[width];
    for (int l = 0; l < width; ++l) std::memcpy(&r[l], row[l] + c, sizeof(D4));
    const D4 t0 = __builtin_shufflevector(r[0], r[1], 0, 4, 2, 6);
    const D4 t1 = __builtin_shufflevector(r[0], r[1], 1, 5, 3, 7);
    const D4 t2 = __builtin_shufflevector(r[2], r[3], 0, 4, 2, 6);
    const D4 t3 = __builtin_shufflevector(r[2], r[3], 1, 5, 3, 7);
    out[c] = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
    out[c + 1] = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
    out[c + 2] = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
    out[c + 3] = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
  }
  if constexpr (N % 4 >= 2) {
    D2 r[width];
    for (int l = 0; l < width; ++l) std::memcpy(&r[l], row[l] + c, sizeof(D2));
    const D4 c01 = __builtin_shufflevector(r[0], r[1], 0, 1, 2, 3);
    const D4 c23 = __builtin_shufflevector(r[2], r[3], 0, 1, 2, 3);
    out[c] = __builtin_shufflevector(c01, c23, 0, 2, 4, 6);
    out[c + 1] = __builtin_shufflevector(c01, c23, 1, 3, 5, 7);
    c += 2;
  }
  if constexpr (N % 2 == 1)
    for (int l = 0; l < width; ++l) out[c][l] = row[l][c];
  return out;
}

}  // namespace anvil::lanes
