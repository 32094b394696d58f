#pragma once
// Time-domain measures of one uniformly sampled signal (docs/criteria.md; ISO 2631-1:1997 6.1-6.3).
// Time integrals use the trapezoidal rule over the samples given (exact for a sinusoid over a
// whole number of cycles); T is (n - 1) dt. Every function throws std::invalid_argument for an
// empty signal or a non-positive dt.
#include <span>

namespace vsopt::model {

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

}  // namespace vsopt::model
