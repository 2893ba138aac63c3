#include "anvil/isa.hpp"

#include <atomic>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace anvil {

bool cpu_supports(Isa isa) {
#if ANVIL_ISA_VARIANTS
  __builtin_cpu_init();
  const bool v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                  __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2");
  switch (isa) {
    case Isa::generic: return true;
    case Isa::avx2: return v3;
    case Isa::avx512:
      return v3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512vl");
  }
  return false;
#else
  return isa == Isa::generic;
#endif
}

std::string_view isa_name(Isa isa) {
  switch (isa) {
    case Isa::generic: return "generic (x86-64 baseline, SSE2)";
    case Isa::avx2: return "avx2 (x86-64-v3)";
    case Isa::avx512: return "avx512 (x86-64-v4)";
  }
  return "unknown";
}

Isa isa_from_name(std::string_view name) {
  const std::string v(name);
  Isa isa;
  if (v == "generic")
    isa = Isa::generic;
  else if (v == "avx2")
    isa = Isa::avx2;
  else if (v == "avx512")
    isa = Isa::avx512;
  else
    throw std::runtime_error("ANVIL_ISA='" + v + "': use generic, avx2 or avx512, or unset it " +
                             "to use the best this CPU supports");
  if (!cpu_supports(isa))
    throw std::runtime_error("ANVIL_ISA='" + v + "': this CPU does not support " +
                             std::string(isa_name(isa)) + "; unset ANVIL_ISA or choose generic");
  return isa;
}

namespace {

constexpr int unset = -1;
std::atomic<int> chosen{unset};

Isa from_environment() {
  const char* value = std::getenv("ANVIL_ISA");
  if (value == nullptr || *value == '\0') {
    for (const Isa isa : {Isa::avx512, Isa::avx2})
      if (cpu_supports(isa)) return isa;
    return Isa::generic;
  }
  return isa_from_name(value);
}

}  // namespace

Isa active_isa() {
  int isa = chosen.load(std::memory_order_relaxed);
  if (isa == unset) {
    isa = static_cast<int>(from_environment());
    chosen.store(isa, std::memory_order_relaxed);
  }
  return static_cast<Isa>(isa);
}

void use_isa(Isa isa) {
  if (!cpu_supports(isa))
    throw std::runtime_error("this CPU does not support " + std::string(isa_name(isa)));
  chosen.store(static_cast<int>(isa), std::memory_order_relaxed);
}

}  // namespace anvil
