#include "model/simd_dispatch.hpp"

#include <atomic>
#if defined(__clang__)
#include <cpuid.h>
#endif

namespace vsopt::model::internal {
namespace {

// F16C and LZCNT: clang (14) has no __builtin_cpu_supports names for them (the fuzz build,
// fuzz/README.md), so there they are read from CPUID: leaf 1 ECX bit 29 (F16C), leaf 0x80000001
// ECX bit 5 (ABM, which is LZCNT) (Intel SDM vol. 2A, CPUID).
bool HasF16cAndLzcnt() {
#if defined(__clang__)
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (__get_cpuid(1, &a, &b, &c, &d) == 0 || (c & (1u << 29)) == 0) return false;
  if (__get_cpuid(0x80000001u, &a, &b, &c, &d) == 0) return false;
  return (c & (1u << 5)) != 0;
#else
  return __builtin_cpu_supports("f16c") && __builtin_cpu_supports("lzcnt");
#endif
}

// What Highway's targets require (hwy/targets.cc of Highway 1.0): SSE4 = SSSE3, SSE4.1/4.2,
// CLMUL, AES; AVX2 = that and AVX, AVX2, BMI, BMI2, FMA, F16C, LZCNT; AVX3 = that and AVX-512
// F, VL, DQ, BW. GCC's __builtin_cpu_supports also checks that the OS saves the vector state.
SimdTarget Detect() {
  __builtin_cpu_init();
  const bool sse4 = __builtin_cpu_supports("ssse3") && __builtin_cpu_supports("sse4.1") &&
                    __builtin_cpu_supports("sse4.2") && __builtin_cpu_supports("pclmul") &&
                    __builtin_cpu_supports("aes");
  const bool avx2 = sse4 && __builtin_cpu_supports("avx") && __builtin_cpu_supports("avx2") &&
                    __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2") &&
                    __builtin_cpu_supports("fma") && HasF16cAndLzcnt();
  const bool avx3 = avx2 && __builtin_cpu_supports("avx512f") &&
                    __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq") &&
                    __builtin_cpu_supports("avx512bw");
  return avx3   ? SimdTarget::kAvx3
         : avx2 ? SimdTarget::kAvx2
         : sse4 ? SimdTarget::kSse4
                : SimdTarget::kScalar;
}

SimdTarget Best() {
  static const SimdTarget best = Detect();
  return best;
}

std::atomic<int> forced{-1};

}  // namespace

const char* SimdTargetName(SimdTarget target) {
  switch (target) {
    case SimdTarget::kAvx3:
      return "AVX3";
    case SimdTarget::kAvx2:
      return "AVX2";
    case SimdTarget::kSse4:
      return "SSE4";
    case SimdTarget::kScalar:
      return "SCALAR";
  }
  return "?";
}

std::vector<SimdTarget> SupportedSimdTargets() {
  std::vector<SimdTarget> out;
  for (int t = static_cast<int>(Best()); t >= 0; --t) out.push_back(static_cast<SimdTarget>(t));
  return out;
}

SimdTarget ChosenSimdTarget() {
  const int f = forced.load(std::memory_order_relaxed);
  return f >= 0 ? static_cast<SimdTarget>(f) : Best();
}

void ForceSimdTarget(std::optional<SimdTarget> target) {
  forced.store(target ? static_cast<int>(*target) : -1, std::memory_order_relaxed);
}

}  // namespace vsopt::model::internal
