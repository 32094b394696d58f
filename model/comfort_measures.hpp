#pragma once
// Time-domain measures of one uniformly sampled signal (docs/criteria.md; ISO 2631-1:1997 6.1-6.3).
// Time integrals use the trapezoidal rule over the samples given (exact for a sinusoid over a
// whole number of cycles); T is (n - 1) dt. Every function throws std::invalid_argument for an
// empty signal or a non-positive dt.
#include <cstddef>
#include <span>

namespace vsopt::model {

// A trapezoidal integral of f(x) dt as it is accumulated: four interleaved partial sums (sample i
// of n goes to sum[i % 4] while i < n - n % 4, the rest to sum[0], which breaks the add latency
// chain and fixes the order of the additions) and f of the first and the last sample. The batch
// measures below and the streaming criteria (streaming_criteria.hpp) fill it the same way, so
// they agree bit for bit.
struct TrapezoidSums {
  double sum[4] = {0.0, 0.0, 0.0, 0.0};
  double first = 0.0, last = 0.0;
  std::size_t n = 0;
  // ((s0 + s1) + (s2 + s3) - (first + last) / 2) dt.
  double Integral(double dt_s) const;
  // Integral / ((n - 1) dt); `first` itself for a single sample.
  double Mean(double dt_s) const;
};

// Mean square (1/T) integral of x^2 dt; x[0]^2 for a single sample.
double MeanSquare(std::span<const double> x, double dt_s);
// RMS = sqrt(MeanSquare); weighted RMS a_w when x is weighted.
double Rms(std::span<const double> x, double dt_s);
// Vibration dose value (integral of x^4 dt)^(1/4), in m/s^1.75 for x in m/s^2.
double Vdv(std::span<const double> x, double dt_s);
// Maximum transient vibration value: the largest running RMS over a rectangular window of
// tau_s (ISO 2631-1 eq. 2 with linear integration, tau = 1 s), taken over every position of a
// whole window inside the signal; the RMS of the whole signal when it is shorter than tau_s.
double Mtvv(std::span<const double> x, double dt_s, double tau_s = 1.0);
// max |x|.
double MaxAbs(std::span<const double> x);
// Crest factor max|x| / RMS (ISO 2631-1 6.2.1); 0 for a zero signal.
double CrestFactor(std::span<const double> x, double dt_s);
double CrestFactor(double max_abs, double rms);
// The MTVV from the largest running sum of x^2 over windows of m samples.
double MtvvFromSum(double largest_sum, std::size_t m);

}  // namespace vsopt::model
