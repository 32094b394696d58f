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

// Trapezoidal integral of f(x) dt in TrapezoidSums' order.
template <typename F>
TrapezoidSums Trapezoid(std::span<const double> x, F f) {
  TrapezoidSums t;
  const std::size_t n = x.size(), n4 = n - n % 4;
  for (std::size_t i = 0; i < n4; i += 4) {
    t.sum[0] += f(x[i]);
    t.sum[1] += f(x[i + 1]);
    t.sum[2] += f(x[i + 2]);
    t.sum[3] += f(x[i + 3]);
  }
  for (std::size_t i = n4; i < n; ++i) t.sum[0] += f(x[i]);
  t.first = f(x.front());
  t.last = f(x.back());
  t.n = n;
  return t;
}

}  // namespace

double TrapezoidSums::Integral(double dt_s) const {
  const double total = (sum[0] + sum[1]) + (sum[2] + sum[3]);
  return (total - 0.5 * (first + last)) * dt_s;
}

double TrapezoidSums::Mean(double dt_s) const {
  if (n == 1) return first;
  return Integral(dt_s) / (static_cast<double>(n - 1) * dt_s);
}

double MeanSquare(std::span<const double> x, double dt_s) {
  Check(x, dt_s, "MeanSquare");
  return Trapezoid(x, [](double v) { return v * v; }).Mean(dt_s);
}

double Rms(std::span<const double> x, double dt_s) { return std::sqrt(MeanSquare(x, dt_s)); }

double Vdv(std::span<const double> x, double dt_s) {
  Check(x, dt_s, "Vdv");
  return std::sqrt(
      std::sqrt(Trapezoid(x, [](double v) { return (v * v) * (v * v); }).Integral(dt_s)));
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
  return MtvvFromSum(best, m);
}

double MtvvFromSum(double largest_sum, std::size_t m) {
  return std::sqrt(std::max(largest_sum, 0.0) / static_cast<double>(m));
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
  return CrestFactor(MaxAbs(x), Rms(x, dt_s));
}

double CrestFactor(double max_abs, double rms) { return rms > 0.0 ? max_abs / rms : 0.0; }

}  // namespace vsopt::model
