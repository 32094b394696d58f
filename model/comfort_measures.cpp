#include "model/comfort_measures.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vsopt::model {

namespace {

void Check(std::span<const double> x, double dt_s, const char* what) {
  if (x.empty()) throw std::invalid_argument(std::string(what) + ": empty signal");
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw std::invalid_argument(std::string(what) + ": sample interval must be positive");
  }
}

// Trapezoidal integral of f(x) dt. Four partial sums break the add latency chain (the sum is
// deterministic: the same order on every run).
template <typename F>
double Trapezoid(std::span<const double> x, double dt_s, F f) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  const std::size_t n = x.size(), n4 = n - n % 4;
  for (std::size_t i = 0; i < n4; i += 4) {
    s0 += f(x[i]);
    s1 += f(x[i + 1]);
    s2 += f(x[i + 2]);
    s3 += f(x[i + 3]);
  }
  for (std::size_t i = n4; i < n; ++i) s0 += f(x[i]);
  const double sum = (s0 + s1) + (s2 + s3);
  return (sum - 0.5 * (f(x.front()) + f(x.back()))) * dt_s;
}

}  // namespace

double MeanSquare(std::span<const double> x, double dt_s) {
  Check(x, dt_s, "MeanSquare");
  if (x.size() == 1) return x[0] * x[0];
  return Trapezoid(x, dt_s, [](double v) { return v * v; }) /
         (static_cast<double>(x.size() - 1) * dt_s);
}

double Rms(std::span<const double> x, double dt_s) { return std::sqrt(MeanSquare(x, dt_s)); }

double Vdv(std::span<const double> x, double dt_s) {
  Check(x, dt_s, "Vdv");
  return std::sqrt(std::sqrt(Trapezoid(x, dt_s, [](double v) { return (v * v) * (v * v); })));
}

double Mtvv(std::span<const double> x, double dt_s, double tau_s) {
  Check(x, dt_s, "Mtvv");
  if (!(tau_s > 0.0)) throw std::invalid_argument("Mtvv: tau must be positive");
  // A window of m samples spans m dt = tau (rectangle rule, as a running integrator would).
  const auto m = static_cast<std::size_t>(std::llround(tau_s / dt_s));
  if (m < 1 || x.size() < m) return Rms(x, dt_s);
  double sum = 0.0;
  for (std::size_t i = 0; i < m; ++i) sum += x[i] * x[i];
  double best = sum;
  for (std::size_t i = m; i < x.size(); ++i) {
    sum += x[i] * x[i] - x[i - m] * x[i - m];
    best = std::max(best, sum);
  }
  return std::sqrt(std::max(best, 0.0) / static_cast<double>(m));
}

double MaxAbs(std::span<const double> x) {
  if (x.empty()) throw std::invalid_argument("MaxAbs: empty signal");
  double m0 = 0.0, m1 = 0.0;
  const std::size_t n = x.size(), n2 = n - n % 2;
  for (std::size_t i = 0; i < n2; i += 2) {
    m0 = std::max(m0, std::abs(x[i]));
    m1 = std::max(m1, std::abs(x[i + 1]));
  }
  if (n2 < n) m0 = std::max(m0, std::abs(x[n - 1]));
  return std::max(m0, m1);
}

double CrestFactor(std::span<const double> x, double dt_s) {
  const double rms = Rms(x, dt_s);
  return rms > 0.0 ? MaxAbs(x) / rms : 0.0;
}

}  // namespace vsopt::model
