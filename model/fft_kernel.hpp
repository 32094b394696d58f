#pragma once
// The SIMD transform behind InverseFftUnscaled (model internals, fft_kernel.cpp, inverse_fft.cpp).
#include <complex>
#include <cstddef>
#include <span>
#include <vector>

namespace vsopt::model::internal {

// One stage of the decimation in time of Eigen's kiss FFT (kiss_cpx_fft::work), outermost
// first: the stage combines `radix` transforms of `remainder` points each, whose inputs are
// every (stride radix)-th input, into one of radix * remainder points, with the twiddle factors
// tw[j k stride], j in [1, radix), k in [0, remainder).
struct FftStage {
  int radix = 0;              // 2, 3, 4 or 5
  std::size_t remainder = 0;  // m
  std::size_t stride = 0;     // the product of the radices of the stages before
  std::size_t twiddles = 0;   // tw[j k stride] is FftPlan::twiddles[twiddles + (j - 1) m + k]
  std::complex<double> ya{};  // tw[stride m] (radix 3 and 5)
  std::complex<double> yb{};  // tw[2 stride m] (radix 5)
};

struct FftPlan {
  std::vector<FftStage> stages;                // at least one
  std::vector<std::complex<double>> twiddles;  // each stage's, in the order of its loads
  // The transform's size, n: the outermost stage's radix times its remainder.
  std::size_t size() const {
    return static_cast<std::size_t>(stages.front().radix) * stages.front().remainder;
  }
};

// out[0, n) = the transform by the plan of the input that is band[k - first] for k in [first,
// first + band.size()) and (+0, +0) elsewhere, through the same floating-point operations as
// Eigen's kiss FFT on each point, one (SSE4) to four (AVX-512) points per vector. False, and
// nothing written, on a CPU without SSE4 (Highway's SCALAR target, the build's baseline): the
// caller runs Eigen's.
bool RunFftPlan(const FftPlan& plan, std::span<const std::complex<double>> band, std::size_t first,
                std::complex<double>* out);

}  // namespace vsopt::model::internal
