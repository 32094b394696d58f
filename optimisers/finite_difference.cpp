#include "optimisers/finite_difference.hpp"

#include <algorithm>
#include <stdexcept>

namespace vsopt::optimisers {

int FiniteDifferencePlan::Add(const Eigen::VectorXd& x, int i, double x_i) {
  Eigen::VectorXd p = x;
  p(i) = x_i;
  probes_.push_back(std::move(p));
  return static_cast<int>(probes_.size()) - 1;
}

FiniteDifferencePlan::FiniteDifferencePlan(const Eigen::VectorXd& x, const Eigen::VectorXd& lower,
                                           const Eigen::VectorXd& upper,
                                           const Eigen::VectorXd& steps,
                                           FiniteDifferenceScheme scheme) {
  const auto n = static_cast<int>(x.size());
  if (lower.size() != n || upper.size() != n || steps.size() != n) {
    throw std::logic_error("FiniteDifferencePlan: x, lower, upper and steps differ in size");
  }
  columns_.resize(static_cast<std::size_t>(n));
  const bool central = scheme == FiniteDifferenceScheme::kCentral;
  for (int i = 0; i < n; ++i) {
    Column& c = columns_[static_cast<std::size_t>(i)];
    const double xi = x(i), lo = lower(i), hi = upper(i);
    double h = steps(i);
    const double up = hi - xi, down = xi - lo;
    // Central needs room for h both ways, or 2h on one side.
    const double reach = central ? 2.0 * h : h;
    if (central && xi - h >= lo && xi + h <= hi) {
      const double xp = xi + h, xm = xi - h;
      c.h = 0.5 * (xp - xm);
      c.p1 = Add(x, i, xp);
      c.p2 = Add(x, i, xm);
      c.c1 = 0.5;
      c.c2 = -0.5;
      continue;
    }
    double s = 1.0;
    if (xi + reach <= hi) {
      s = 1.0;
    } else if (xi - reach >= lo) {
      s = -1.0;
    } else if (std::max(up, down) > 0.0) {  // the box is narrower than the step
      s = up >= down ? 1.0 : -1.0;
      h = (central ? 0.5 : 1.0) * std::max(up, down);
    } else {
      continue;  // a fixed variable: zero derivative, no probe
    }
    const double x1 = xi + s * h;
    c.h = s * (x1 - xi);  // the step actually taken, in floating point
    c.p1 = Add(x, i, x1);
    if (!central) {
      c.c0 = -s;
      c.c1 = s;
      continue;
    }
    const double x2 = std::clamp(xi + 2.0 * s * c.h, std::min(lo, xi), std::max(hi, xi));
    c.p2 = Add(x, i, x2);
    c.c0 = -1.5 * s;
    c.c1 = 2.0 * s;
    c.c2 = -0.5 * s;
  }
}

void FiniteDifferencePlan::Assemble(const PointValues& base,
                                    const std::vector<PointValues>& at_probes, bool values,
                                    bool residuals, PointGradients* gradients) const {
  if (at_probes.size() != probes_.size()) {
    throw std::logic_error("FiniteDifferencePlan::Assemble: one value per probe needed");
  }
  auto derivative = [&](const Column& c, auto value_of) {
    double d = c.c0 * value_of(base);
    if (c.p1 >= 0) d += c.c1 * value_of(at_probes[static_cast<std::size_t>(c.p1)]);
    if (c.p2 >= 0) d += c.c2 * value_of(at_probes[static_cast<std::size_t>(c.p2)]);
    return d / c.h;
  };
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    const Column& c = columns_[i];
    if (c.p1 < 0) continue;  // fixed variable
    const auto col = static_cast<Eigen::Index>(i);
    if (values) {
      gradients->df(col) = derivative(c, [](const PointValues& v) { return v.f; });
      for (Eigen::Index k = 0; k < gradients->dg.rows(); ++k) {
        gradients->dg(k, col) = derivative(c, [k](const PointValues& v) { return v.g(k); });
      }
      for (Eigen::Index k = 0; k < gradients->dh.rows(); ++k) {
        gradients->dh(k, col) = derivative(c, [k](const PointValues& v) { return v.h(k); });
      }
    }
    if (residuals) {
      for (Eigen::Index k = 0; k < gradients->dr.rows(); ++k) {
        gradients->dr(k, col) = derivative(c, [k](const PointValues& v) { return v.residuals(k); });
      }
    }
  }
}

}  // namespace vsopt::optimisers
