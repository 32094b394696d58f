#pragma once
// Which SIMD target the model's Highway kernels run on (time_loops.cpp, lockstep.cpp,
// envelope_kernel.cpp): the best of those compiled that this CPU and its OS support, chosen once
// from CPUID. Our own selection on Highway's per-target code, rather than Highway's runtime
// library: libhwy.so calibrates a timer with rdtscp when it loads, which costs start-up time and
// stops valgrind (callgrind) from running the program at all.
#include <optional>
#include <string>
#include <vector>

namespace vsopt::model::internal {

enum class SimdTarget { kScalar, kSse4, kAvx2, kAvx3 };  // Highway's SCALAR, SSE4, AVX2, AVX3

const char* SimdTargetName(SimdTarget target);
// The targets this CPU runs, best first (kScalar always).
std::vector<SimdTarget> SupportedSimdTargets();
// The best supported target, or the one ForceSimdTarget set (tests: every target gives the same
// results bit for bit).
SimdTarget ChosenSimdTarget();
void ForceSimdTarget(std::optional<SimdTarget> target);

// The function of the chosen target among those compiled (nullptr: not compiled); the fallback
// is the baseline's, always compiled.
template <class F>
F ChooseSimd(F avx3, F avx2, F sse4, F fallback) {
  switch (ChosenSimdTarget()) {
    case SimdTarget::kAvx3:
      if (avx3 != nullptr) return avx3;
      [[fallthrough]];
    case SimdTarget::kAvx2:
      if (avx2 != nullptr) return avx2;
      [[fallthrough]];
    case SimdTarget::kSse4:
      if (sse4 != nullptr) return sse4;
      [[fallthrough]];
    case SimdTarget::kScalar:
      break;
  }
  return fallback;
}

}  // namespace vsopt::model::internal

// In the HWY_ONCE part of a foreach_target translation unit: the chosen target's FUNC.
#if defined(HWY_TARGETS) && (HWY_TARGETS & HWY_AVX3)
#define VSOPT_SIMD_AVX3(FUNC) &N_AVX3::FUNC
#else
#define VSOPT_SIMD_AVX3(FUNC) nullptr
#endif
#if defined(HWY_TARGETS) && (HWY_TARGETS & HWY_AVX2)
#define VSOPT_SIMD_AVX2(FUNC) &N_AVX2::FUNC
#else
#define VSOPT_SIMD_AVX2(FUNC) nullptr
#endif
#if defined(HWY_TARGETS) && (HWY_TARGETS & HWY_SSE4)
#define VSOPT_SIMD_SSE4(FUNC) &N_SSE4::FUNC
#else
#define VSOPT_SIMD_SSE4(FUNC) nullptr
#endif
#define VSOPT_SIMD_DISPATCH(FUNC)                                               \
  (*::vsopt::model::internal::ChooseSimd<decltype(&HWY_STATIC_DISPATCH(FUNC))>( \
      VSOPT_SIMD_AVX3(FUNC), VSOPT_SIMD_AVX2(FUNC), VSOPT_SIMD_SSE4(FUNC),      \
      &HWY_STATIC_DISPATCH(FUNC)))
