#pragma once
// The inverse FFT that random roads are synthesised with (model internals, road_generators.cpp).
#include <complex>
#include <vector>

namespace vsopt::model::internal {

// out[j] = sum_k in[k] exp(+2 pi i j k / n), j < n, unscaled: the transform of Eigen's kiss FFT
// exactly as Eigen::FFT<double>::inv computes it with the Unscaled flag (every random road's
// heights have come from it; inverse_fft_test compares them bit for bit), with the plan's twiddle
// factors from InverseTwiddles. n >= 2 (Eigen's plan for n = 1 reads past its scratch buffer).
void InverseFftUnscaled(const std::complex<double>* in, std::complex<double>* out, int n);

// The twiddle factors of Eigen's kiss FFT plan for the inverse transform of size n, the same bit
// for bit as its make_twiddles(n, true) (inverse_fft_test), with a quarter of its libm calls when
// n is a multiple of 4 (the 1 km dirt road's 100 000: 2.8 M instructions instead of 7.1 M,
// callgrind; bench/README.md).
std::vector<std::complex<double>> InverseTwiddles(int n);

}  // namespace vsopt::model::internal
