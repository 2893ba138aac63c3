#include "anvil/exact_sum.hpp"

#include "anvil/parallel/comm.hpp"

#include <limits>

namespace anvil {

void ExactSum::normalise() {
  for (std::size_t k = 0; k + 1 < bins; ++k) {
    const std::int64_t carry = bin_[k] >> 32;  // floor(bin / 2^32): the bin keeps its low 32 bits
    bin_[k] -= carry * (std::int64_t{1} << 32);
    bin_[k + 1] += carry;
  }
  count_ = 0;
}

double ExactSum::value() const {
  if (special_[2] || (special_[0] && special_[1])) return std::numeric_limits<double>::quiet_NaN();
  if (special_[0]) return std::numeric_limits<double>::infinity();
  if (special_[1]) return -std::numeric_limits<double>::infinity();
  ExactSum s = *this;
  s.normalise();
  // The magnitude, so that every bin adds to it: a negative total has a negative top bin.
  bool negative = false;
  for (std::size_t k = bins; k-- > 0;)
    if (s.bin_[k] != 0) {
      negative = s.bin_[k] < 0;
      break;
    }
  if (negative) {
    for (auto& b : s.bin_) b = -b;
    s.normalise();
  }
  // From the top bin down: the first additions hold the result's bits, the rest round once.
  double v = 0.0;
  for (std::size_t k = bins; k-- > 0;)
    if (s.bin_[k] != 0) v += std::ldexp(static_cast<double>(s.bin_[k]), static_cast<int>(32 * k) - offset);
  return negative ? -v : v;
}

void ExactSum::add_over_ranks(const parallel::Comm& comm) {
  if (!comm.distributed()) return;
  normalise();
  parallel::Bytes mine;
  parallel::append(mine, bin_.data(), bin_.size());
  parallel::append(mine, special_.data(), special_.size());
  ExactSum total;
  for (const auto& part : comm.all_gather(mine)) {
    ExactSum s;
    parallel::Reader in(part);
    in.read(s.bin_.data(), s.bin_.size());
    in.read(s.special_.data(), s.special_.size());
    total += s;
  }
  *this = total;
}

}  // namespace anvil
