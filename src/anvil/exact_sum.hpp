#pragma once
// A sum whose bits do not depend on the order of its terms, nor on how they are shared out
// between threads and processes: every term is added exactly into integer bins (32 bits of
// binary exponent each, held in 64-bit integers), so the accumulator holds the exact sum of
// the terms, rounded once when it is read. The energies, works and reactions a run reports
// are such sums over the particles, so history.csv has the same bits for any number of
// threads and ranks. A non-finite term makes the sum NaN or infinite, as in floating point.
//
// Cost: a term is a frexp, two shifts and three integer additions; the accumulator is 600
// bytes.

#include <array>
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
    int e = 0;
    const double m = std::frexp(x, &e);  // x = m 2^e, 0.5 <= |m| < 1
    const auto mantissa = static_cast<std::int64_t>(std::ldexp(m, 53));  // exact, |.| < 2^53
    const int q = e - 53 + offset;  // the exponent of the mantissa's lowest bit, from the offset
    // |mantissa| 2^(q % 32) in three 32-bit digits, from its low and high 32 bits.
    const auto a = static_cast<std::uint64_t>(mantissa < 0 ? -mantissa : mantissa);
    const int shift = q % 32;
    const std::uint64_t low = (a & 0xffffffffu) << shift, high = (a >> 32) << shift;  // < 2^64, < 2^53
    const std::int64_t sign = mantissa < 0 ? -1 : 1;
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
