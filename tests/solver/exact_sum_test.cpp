// ExactSum (exact_sum.hpp): the sum of its terms exactly, rounded once, in any order and
// split between any number of partial sums. Oracles: sums that are exact in floating point
// (integers times a power of two), cancellations whose exact result is known, and the same
// terms shuffled and split, which must give the same bits.
#include "anvil/exact_sum.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace anvil {
namespace {

double exact_sum_of(const std::vector<double>& terms) {
  ExactSum s;
  for (const double t : terms) s.add(t);
  return s.value();
}

// Integers times 2^-20 in [-2^20, 2^20]: every partial sum of 1e5 of them is exact in
// double, so the plain sum is the oracle.
TEST(ExactSum, EqualsAnExactFloatingPointSum) {
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> k(-(1 << 20), 1 << 20);
  std::vector<double> terms(100000);
  double plain = 0.0;
  for (auto& t : terms) {
    t = std::ldexp(static_cast<double>(k(rng)), -20);
    plain += t;
  }
  EXPECT_EQ(exact_sum_of(terms), plain);
}

// Where the plain sum loses everything: the result is exactly the small terms.
TEST(ExactSum, KeepsWhatCancellationLoses) {
  EXPECT_EQ(exact_sum_of({1e20, 1.0, -1e20}), 1.0);
  EXPECT_EQ(exact_sum_of({1e300, 1e-300, -1e300}), 1e-300);
  const double tiny = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(exact_sum_of({1.0, tiny, -1.0, tiny}), 2 * tiny);
  EXPECT_EQ(exact_sum_of({-3.5, 1.25}), -2.25);
  EXPECT_EQ(exact_sum_of({}), 0.0);
  EXPECT_EQ(exact_sum_of({std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(), 2.0}), 2.0);
}

// Random terms over 40 orders of magnitude, both signs: shuffled, and split between eight
// partial sums added together in another order, the bits stay; the plain sums differ.
TEST(ExactSum, TheSameBitsInAnyOrderAndSplit) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-60, 60);
  std::vector<double> terms(20000);
  for (auto& t : terms) t = std::ldexp(mantissa(rng), exponent(rng));
  const double reference = exact_sum_of(terms);
  bool plain_differs = false;
  double plain_reference = 0.0;
  for (const double t : terms) plain_reference += t;
  for (int trial = 0; trial < 5; ++trial) {
    std::shuffle(terms.begin(), terms.end(), rng);
    std::vector<ExactSum> parts(8);
    double plain = 0.0;
    for (std::size_t i = 0; i < terms.size(); ++i) {
      parts[(i * 7 + static_cast<std::size_t>(trial)) % parts.size()].add(terms[i]);
      plain += terms[i];
    }
    ExactSum total;
    for (std::size_t k = parts.size(); k-- > 0;) total += parts[k];
    EXPECT_EQ(total.value(), reference) << "trial " << trial;
    plain_differs = plain_differs || plain != plain_reference;
  }
  EXPECT_TRUE(plain_differs) << "the terms must be ones whose plain sum depends on the order";
  // Within a few ulp of the true sum (long double, 64-bit mantissa, as the looser oracle).
  long double wide = 0.0L;
  for (const double t : terms) wide += t;
  EXPECT_NEAR(reference, static_cast<double>(wide), 4 * std::abs(reference) * std::numeric_limits<double>::epsilon());
}

// OpenMP's reduction(exact : ...) gives the single thread's bits.
TEST(ExactSum, AnOpenMpReductionGivesTheSameBits) {
  std::vector<double> terms(50000);
  for (std::size_t i = 0; i < terms.size(); ++i) terms[i] = std::sin(static_cast<double>(i)) * std::exp(static_cast<double>(i % 50));
  const double serial = exact_sum_of(terms);
  ExactSum s;
#pragma omp parallel for schedule(dynamic, 7) reduction(exact : s) num_threads(4)
  for (std::size_t i = 0; i < terms.size(); ++i) s.add(terms[i]);
  EXPECT_EQ(s.value(), serial);
}

TEST(ExactSum, NonFiniteTermsGiveWhatFloatingPointGives) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(exact_sum_of({1.0, inf}), inf);
  EXPECT_EQ(exact_sum_of({1.0, -inf}), -inf);
  EXPECT_TRUE(std::isnan(exact_sum_of({inf, -inf})));
  EXPECT_TRUE(std::isnan(exact_sum_of({1.0, std::nan("")})));
}

}  // namespace
}  // namespace anvil
