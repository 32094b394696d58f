#include "model/simd_dispatch.hpp"

#include <atomic>

namespace vsopt::model::internal {
namespace {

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
                    __builtin_cpu_supports("fma") && __builtin_cpu_supports("f16c") &&
                    __builtin_cpu_supports("lzcnt");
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
