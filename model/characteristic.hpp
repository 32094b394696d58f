#pragma once
// A piecewise-linear characteristic (spring, damper, bump stop, tyre): force against a coordinate,
// linear between breakpoints and extrapolated linearly past the ends (docs/interface.md §2). The
// thesis uses six segments (seven points); any number of points from two up is accepted.
#include <optional>
#include <string>
#include <vector>

namespace vsopt::model {

class Characteristic {
 public:
  Characteristic() = default;  // empty: stands for an absent optional part
  // Throws std::invalid_argument with the reason when Problem(x, y) finds one.
  Characteristic(std::vector<double> x, std::vector<double> y);

  // Why (x, y) is not a valid characteristic ("fewer than two points", "x not strictly
  // increasing at point 3", "force[2] is not finite", ...), or nullopt.
  static std::optional<std::string> Problem(const std::vector<double>& x,
                                            const std::vector<double>& y);

  double operator()(double x) const;  // the force
  double Slope(double x) const;       // d force / d x of the segment at x

  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  std::size_t size() const { return x_.size(); }
  bool empty() const { return x_.empty(); }

 private:
  std::size_t Segment(double x) const;  // index i of the segment [x_i, x_{i+1}] used at x
  std::vector<double> x_;
  std::vector<double> y_;
};

}  // namespace vsopt::model
