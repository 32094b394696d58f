#pragma once
// The inverse FFT that random roads are synthesised with (model internals, road_generators.cpp).
#include <complex>
#include <cstddef>
#include <span>
#include <vector>

namespace vsopt::model::internal {

// out[j] = sum_k in[k] exp(+2 pi i j k / n), j < n, unscaled: the transform of Eigen's kiss FFT
// exactly as Eigen::FFT<double>::inv computes it with the Unscaled flag (every random road's
// heights have come from it; inverse_fft_test compares them bit for bit on every SIMD target),
// computed on vectors (fft_kernel.hpp). n >= 2 (Eigen's plan for n = 1 reads past its scratch
// buffer).
void InverseFftUnscaled(const std::complex<double>* in, std::complex<double>* out, int n);

// The same transform of the spectrum that is band[k - first] for k in [first, first +
// band.size()) and (+0, +0) elsewhere (a road's, nonzero only between its lowest and highest
// wavenumber): the bits of InverseFftUnscaled of that whole spectrum (inverse_fft_test), without
// an array of n for it. first + band.size() <= n.
void InverseFftOfBand(std::span<const std::complex<double>> band, std::size_t first,
                      std::complex<double>* out, int n);

// The twiddle factors of Eigen's kiss FFT plan for the inverse transform of size n, the same bit
// for bit as its make_twiddles(n, true) (inverse_fft_test), with a quarter of its libm calls when
// n is a multiple of 4. Eigen's own transform takes them on a CPU without vectors; the vectors'
// plan reads the same values stage by stage.
std::vector<std::complex<double>> InverseTwiddles(int n);

}  // namespace vsopt::model::internal
