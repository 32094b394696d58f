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

// Trapezoidal integral of f(x) dt.
template <typename F>
double Trapezoid(std::span<const double> x, double dt_s, F f) {
  double sum = 0.0;
  for (double v : x) sum += f(v);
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
  double m = 0.0;
  for (double v : x) m = std::max(m, std::abs(v));
  return m;
}

double CrestFactor(std::span<const double> x, double dt_s) {
  const double rms = Rms(x, dt_s);
  return rms > 0.0 ? MaxAbs(x) / rms : 0.0;
}

}  // namespace vsopt::model
