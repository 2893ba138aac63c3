#pragma once
// The instruction set the pair loops run with, chosen once at start-up. The build targets any
// x86-64 machine (SSE2); the hot passes are compiled three times, for that baseline, for
// x86-64-v3 (AVX2, as on most x86 machines since 2015) and for x86-64-v4 (AVX-512), and the
// best the CPU supports is used. Each pass writes its per-particle work once, as a lambda
// handed to for_each_particle(), which runs it inside a loop compiled for the chosen
// instruction set (the lambda is inlined there, so its arithmetic is compiled for that set).
//
// The three give the same bits: the pair loops do their arithmetic in four-lane vectors
// (lanes.hpp) whose lanes are IEEE operations in a fixed order, and the library is built
// with -ffp-contract=off, so no instruction set fuses a multiply and an add that another
// does not. A run, a checkpoint and a test's expected state therefore do not depend on the
// machine. ANVIL_ISA=generic|avx2|avx512 in the environment forces one (the tests run the
// baseline that way; a set the CPU lacks is refused at start-up).

#include "anvil/particles.hpp"

#include <omp.h>

#include <cstddef>
#include <string_view>

namespace anvil {

enum class Isa { generic, avx2, avx512 };

// The instruction set in use: ANVIL_ISA if set, else the best this CPU supports. Throws
// std::runtime_error naming the variable for an unknown value or one the CPU lacks.
Isa active_isa();
// Sets the instruction set for the rest of the process (tests); throws if the CPU lacks it.
void use_isa(Isa isa);
bool cpu_supports(Isa isa);
// ANVIL_ISA's value to an instruction set; throws naming the variable for an unknown name or
// one this CPU lacks.
Isa isa_from_name(std::string_view name);
std::string_view isa_name(Isa isa);  // "generic (x86-64)", "avx2 (x86-64-v3)", ...

namespace isa_detail {

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define ANVIL_ISA_VARIANTS 1
#define ANVIL_TARGET_AVX2 __attribute__((target("avx2,fma,bmi,bmi2,lzcnt,movbe,f16c")))
#define ANVIL_TARGET_AVX512 \
  __attribute__((target("avx2,fma,bmi,bmi2,lzcnt,movbe,f16c,avx512f,avx512bw,avx512cd,avx512dq,avx512vl")))
#else
#define ANVIL_ISA_VARIANTS 0
#endif

// The particle loop, one per instruction set. OpenMP outlines the loop's body into a function
// of its own, which takes the enclosing function's target; the body `f` is inlined into it.
template <class F>
void loop_generic(std::size_t n, const F& f) {
#pragma omp parallel for schedule(static) if (threaded(n))
  for (std::size_t i = 0; i < n; ++i) f(i);
}
template <class F>
void team_generic(int threads, bool parallel, const F& f) {
#pragma omp parallel num_threads(threads) if (parallel)
  f(omp_get_thread_num(), omp_get_num_threads());
}
#if ANVIL_ISA_VARIANTS
template <class F>
ANVIL_TARGET_AVX2 void loop_avx2(std::size_t n, const F& f) {
#pragma omp parallel for schedule(static) if (threaded(n))
  for (std::size_t i = 0; i < n; ++i) f(i);
}
template <class F>
ANVIL_TARGET_AVX512 void loop_avx512(std::size_t n, const F& f) {
#pragma omp parallel for schedule(static) if (threaded(n))
  for (std::size_t i = 0; i < n; ++i) f(i);
}
template <class F>
ANVIL_TARGET_AVX2 void team_avx2(int threads, bool parallel, const F& f) {
#pragma omp parallel num_threads(threads) if (parallel)
  f(omp_get_thread_num(), omp_get_num_threads());
}
template <class F>
ANVIL_TARGET_AVX512 void team_avx512(int threads, bool parallel, const F& f) {
#pragma omp parallel num_threads(threads) if (parallel)
  f(omp_get_thread_num(), omp_get_num_threads());
}
#endif

}  // namespace isa_detail

// Runs f(i) for i in [0, n) over the OpenMP threads (from threaded(n) particles up), compiled
// for the active instruction set. Declare f's call operator ANVIL_INLINE so that it is
// compiled inside each loop rather than called.
#define ANVIL_INLINE __attribute__((always_inline))
template <class F>
void for_each_particle(std::size_t n, const F& f) {
#if ANVIL_ISA_VARIANTS
  switch (active_isa()) {
    case Isa::avx512: return isa_detail::loop_avx512(n, f);
    case Isa::avx2: return isa_detail::loop_avx2(n, f);
    case Isa::generic: break;
  }
#endif
  isa_detail::loop_generic(n, f);
}

// Runs f(thread, threads) once on each thread of a team of `threads` (one thread unless
// `parallel`), compiled for the active instruction set: for passes that split their work in
// blocks of their own.
template <class F>
void for_each_thread(int threads, bool parallel, const F& f) {
#if ANVIL_ISA_VARIANTS
  switch (active_isa()) {
    case Isa::avx512: return isa_detail::team_avx512(threads, parallel, f);
    case Isa::avx2: return isa_detail::team_avx2(threads, parallel, f);
    case Isa::generic: break;
  }
#endif
  isa_detail::team_generic(threads, parallel, f);
}

// Runs f(first, n, thread) for the blocks [first, first + n) of four particles (fewer only
// for a thread's last) that cover [begin, end), each thread of a team (from
// omp_get_max_threads(), one unless `parallel`) taking one contiguous share in order, the
// same share on every call: for the per-particle passes that take four particles at a time
// in lanes (lanes.hpp). Declare f's call operator ANVIL_INLINE.
template <class F>
void for_each_block_of_four(std::size_t begin, std::size_t end, bool parallel, const F& f) {
  const std::size_t count = end - begin;
  for_each_thread(omp_get_max_threads(), parallel, [&](int thread, int team) ANVIL_INLINE {
    const auto t = static_cast<std::size_t>(thread), nt = static_cast<std::size_t>(team);
    const std::size_t first = begin + count * t / nt, last = begin + count * (t + 1) / nt;
    for (std::size_t i = first; i < last; i += 4) f(i, last - i < 4 ? last - i : 4, thread);
  });
}

}  // namespace anvil
