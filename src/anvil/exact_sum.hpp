#pragma once
// A sum whose bits do not depend on the order of its terms, nor on how they are shared out
// between threads and processes: every term is added exactly into integer bins (32 bits of
// binary exponent each, held in 64-bit integers), so the accumulator holds the exact sum of
// the terms, rounded once when it is read. The energies, works and reactions a run reports
// are such sums over the particles, so history.csv has the same bits for any number of
// threads and ranks. A non-finite term makes the sum NaN or infinite, as in floating point.
//
// Cost: a term is a few bit operations, two shifts and three integer additions; the
// accumulator is 600 bytes.

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <span>

namespace anvil {

namespace parallel {
class Comm;
}

class ExactSum {
 public:
  void add(double x) {
    if (x == 0.0) return;
    if (!std::isfinite(x)) {
      special_[std::isnan(x) ? 2 : (x > 0 ? 0 : 1)] = 1;
      return;
    }
    if (++count_ >= normalise_after) normalise();
    // |x| = a 2^(q - offset), a < 2^53 an integer, read from x's bits: a normal number's
    // 52 fraction bits under its implicit leading 1, its biased exponent less 1075; a
    // subnormal's fraction times 2^-1074.
    const auto bits = std::bit_cast<std::uint64_t>(x);
    const auto biased = static_cast<int>(bits >> 52 & 0x7ffu);
    const std::uint64_t fraction = bits & ((std::uint64_t{1} << 52) - 1);
    const std::uint64_t a = biased != 0 ? fraction | std::uint64_t{1} << 52 : fraction;
    const int q = (biased != 0 ? biased : 1) - 1075 + offset;  // the exponent of a's lowest bit
    // a 2^(q % 32) in three 32-bit digits, from its low and high 32 bits.
    const int shift = q % 32;
    const std::uint64_t low = (a & 0xffffffffu) << shift, high = (a >> 32) << shift;  // < 2^64, < 2^53
    const std::int64_t sign = bits >> 63 != 0 ? -1 : 1;
    const auto b = static_cast<std::size_t>(q / 32);
    bin_[b] += sign * static_cast<std::int64_t>(low & 0xffffffffu);
    bin_[b + 1] += sign * static_cast<std::int64_t>((low >> 32) + (high & 0xffffffffu));
    bin_[b + 2] += sign * static_cast<std::int64_t>(high >> 32);
  }
  ExactSum& operator+=(const ExactSum& o) {
    if (count_ + o.count_ >= normalise_after) normalise();
    ExactSum other = o;
    if (other.count_ >= normalise_after / 2) other.normalise();
    for (std::size_t k = 0; k < bins; ++k) bin_[k] += other.bin_[k];
    for (int k = 0; k < 3; ++k) special_[k] |= other.special_[k];
    count_ += other.count_;
    return *this;
  }
  // The exact sum rounded to a double (the same bits however the terms were added).
  double value() const;
  // Adds the sums of every rank (parallel/comm.hpp) into each one's: all ranks call it.
  void add_over_ranks(const parallel::Comm& comm);

 private:
  // A double's lowest bit has exponent -1074 at least and its top bit 1023 at most: the bins
  // cover -1152 to 1024 + 64 in steps of 32.
  static constexpr int offset = 1152;
  static constexpr std::size_t bins = (offset + 1024 + 64) / 32 + 1;
  // Each term adds less than 2^33 to a bin: the bins take 2^28 terms before their carries
  // must be passed up, far from the 2^63 a bin holds.
  static constexpr std::int64_t normalise_after = std::int64_t{1} << 28;
  // Passes each bin's carry to the next, so that every bin but the top one is in [0, 2^32).
  void normalise();

  std::array<std::int64_t, bins> bin_{};
  std::int64_t count_ = 0;              // terms since the last normalisation
  std::array<std::int64_t, 3> special_{};  // a term was +inf, -inf, NaN
};

// For OpenMP: reduction(exact : s) with an ExactSum s adds the threads' sums.
#pragma omp declare reduction(exact : ExactSum : omp_out += omp_in) initializer(omp_priv = ExactSum())

}  // namespace anvil
