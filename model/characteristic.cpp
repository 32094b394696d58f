#include "model/characteristic.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vsopt::model {

Characteristic::Characteristic(std::vector<double> x, std::vector<double> y) {
  if (auto problem = Problem(x, y)) throw std::invalid_argument("Characteristic: " + *problem);
  x_ = std::move(x);
  y_ = std::move(y);
}

std::optional<std::string> Characteristic::Problem(const std::vector<double>& x,
                                                   const std::vector<double>& y) {
  if (x.size() != y.size()) {
    return "the coordinate has " + std::to_string(x.size()) + " points and the force " +
           std::to_string(y.size());
  }
  if (x.size() < 2) return std::string("fewer than two points");
  for (std::size_t i = 0; i < x.size(); ++i) {
    // Points are numbered from 1, as a user counts them in the file.
    if (!std::isfinite(x[i])) return "coordinate not finite at point " + std::to_string(i + 1);
    if (!std::isfinite(y[i])) return "force not finite at point " + std::to_string(i + 1);
    if (i > 0 && !(x[i] > x[i - 1])) {
      return "coordinate not strictly increasing at point " + std::to_string(i + 1);
    }
  }
  return std::nullopt;
}

std::size_t Characteristic::Segment(double x) const {
  // The first segment serves everything left of x_1, the last everything right of x_{n-1}.
  const auto it = std::upper_bound(x_.begin() + 1, x_.end() - 1, x);
  return static_cast<std::size_t>(it - x_.begin()) - 1;
}

double Characteristic::operator()(double x) const {
  if (x_.empty()) throw std::logic_error("Characteristic: evaluated while empty");
  const std::size_t i = Segment(x);
  const double slope = (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]);
  return y_[i] + slope * (x - x_[i]);
}

double Characteristic::Slope(double x) const {
  if (x_.empty()) throw std::logic_error("Characteristic: evaluated while empty");
  const std::size_t i = Segment(x);
  return (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]);
}

}  // namespace vsopt::model
