#pragma once
// The Highway targets the model's kernels are compiled for (time_loops.cpp, lockstep.cpp,
// envelope_kernel.cpp, fft_kernel.cpp); included before hwy/foreach_target.h. AVX-512 (AVX3),
// AVX2, SSE4 and the baseline (SCALAR in this build); SSSE3 and AVX3_DL add nothing for double
// arithmetic. simd_dispatch.hpp's SimdTarget names the same set.
#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS (HWY_SSSE3 | HWY_AVX3_DL)
#endif
