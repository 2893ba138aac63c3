// keep_freed_memory (memory_policy.hpp): a large block freed and allocated again, as a step's
// scratch is, comes back without faulting its pages in anew. Counted by the process's minor
// page faults (getrusage): a 64 MB block is 16384 pages of 4 kB; the second allocation may
// fault a few (the allocator's own bookkeeping), not a tenth of them. Without the policy
// glibc maps the block afresh (it is above the largest mmap threshold, 32 MB) and every page
// faults again.
#include "anvil/memory_policy.hpp"

#include <gtest/gtest.h>

#include <sys/resource.h>

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace anvil {
namespace {

long minor_faults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

long faults_of_touching(std::size_t bytes) {
  const long before = minor_faults();
  auto* block = static_cast<char*>(std::malloc(bytes));
  if (block == nullptr) return -1;
  std::memset(block, 1, bytes);
  asm volatile("" : : "r"(block) : "memory");  // the block is used: the compiler keeps it
  const long faults = minor_faults() - before;
  std::free(block);
  return faults;
}

TEST(MemoryPolicy, AFreedBlockComesBackWithoutFaults) {
#if !defined(__GLIBC__) || defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "the policy is glibc's allocator's (the sanitizers bring their own)";
#else
  keep_freed_memory();
  constexpr std::size_t bytes = std::size_t{64} << 20;
  const long first = faults_of_touching(bytes);
  const long again = faults_of_touching(bytes);
  std::printf("faults: first touch %ld, after the free %ld\n", first, again);
  // With transparent huge pages the block may arrive in 2 MB pages: too few faults to tell.
  if (first < 8000) GTEST_SKIP() << "the first touch faulted " << first << " pages: huge pages";
  EXPECT_LT(again, first / 10);
#endif
}

}  // namespace
}  // namespace anvil
