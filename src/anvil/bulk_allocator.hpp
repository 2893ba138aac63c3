#pragma once
// Storage for the neighbour list's per-slot arrays (the candidates, the pairs' neighbours
// and kernel values): hundreds of MB in a large 3-D run, freed and made anew at every
// neighbour build so that a build never holds the old list beside the new one.
//
// Two things make such an array cheap to make anew:
// - its pages are asked for as transparent huge pages (madvise MADV_HUGEPAGE, honoured when
//   /sys/kernel/mm/transparent_hugepage/enabled is "always" or "madvise"): the first touch of
//   a fresh 2 MiB takes one page fault instead of 512, and a page fault in a virtual machine
//   costs microseconds;
// - a resize leaves the new elements uninitialised (default-initialised: no zeroing pass
//   over memory the kernel hands out zeroed and the caller writes anyway). Code that reads a
//   slot writes it first: the neighbour list fills every slot it reads.
// Blocks below 2 MiB come from operator new, as from std::allocator. Each larger one is a
// mapping of its own, unmapped when freed: its memory goes back to the system at once, as
// glibc does for its largest blocks.

#include <sys/mman.h>

#include <cstddef>
#include <new>
#include <utility>
#include <vector>

namespace anvil {

template <class T>
struct BulkAllocator {
  using value_type = T;
  static constexpr std::size_t mapped_from = std::size_t{2} << 20;  // bytes

  BulkAllocator() = default;
  template <class U>
  BulkAllocator(const BulkAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < mapped_from) return static_cast<T*>(::operator new(bytes));
    void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    madvise(p, bytes, MADV_HUGEPAGE);  // advice only: without huge pages it stays 4 KiB pages
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < mapped_from)
      ::operator delete(p);
    else
      munmap(p, bytes);
  }

  // resize() without arguments default-initialises (no zeroing); everything else as usual.
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }

  template <class U>
  bool operator==(const BulkAllocator<U>&) const noexcept {
    return true;
  }
};

template <class T>
using BulkVector = std::vector<T, BulkAllocator<T>>;

}  // namespace anvil
