#pragma once
// How Anvil's programs have the C library's allocator treat the step's large blocks.

namespace anvil {

// A step allocates per-particle scratch and frees it again: the volumes V = m / rho of each
// pair pass, the plain pair pass's stress arrays, a neighbour build's cell list. By default
// glibc maps every block above its mmap threshold (128 kB, raised to the largest block freed
// so far, at most 32 MB) afresh and unmaps it when it is freed, so that each step faults all
// of those pages in again: a quarter of the time of a 2-D step at 1e6 particles
// (docs/performance.md). After keep_freed_memory() blocks up to 2 GiB come from the heap and
// freed ones stay there for the next step. What is live at the process's worst moment is
// unchanged; the process gives less back to the system between its peaks. Called by main()
// of the anvil program and of the benchmarks; a no-op where the C library is not glibc.
void keep_freed_memory();

}  // namespace anvil
