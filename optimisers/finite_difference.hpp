#pragma once
// The finite-difference plan of one gradient (docs/algorithms.md, "Gradients and counting"):
// which probes it needs, their steps, and how the derivatives are assembled from the values at
// the base point and at the probes. The harness evaluates and counts the probes; the plan knows
// nothing of counting.
#include <Eigen/Dense>
#include <vector>

#include "optimisers/harness.hpp"

namespace vsopt::optimisers {

class FiniteDifferencePlan {
 public:
  FiniteDifferencePlan() = default;  // no probes
  // The probes of a gradient at x: steps(i) is variable i's step (Harness::FiniteDifferenceStep).
  // Forward, x + h e_i; central, x +- h e_i. One-sided at a bound so that no probe leaves
  // [lower, upper] (a point outside the box is probed inward); central then takes the one-sided
  // second-order formula f' = (-3 f0 + 4 f1 - f2) / (2h), O(h^2) like the central difference
  // (Nocedal and Wright, 2006, section 8.1). A box narrower than the step shortens it; a fixed
  // variable (lower == upper == x_i) gets no probe and a zero derivative.
  FiniteDifferencePlan(const Eigen::VectorXd& x, const Eigen::VectorXd& lower,
                       const Eigen::VectorXd& upper, const Eigen::VectorXd& steps,
                       FiniteDifferenceScheme scheme);

  // The designs to evaluate, in the order of the variables (each variable's probes together).
  const std::vector<Eigen::VectorXd>& probes() const { return probes_; }

  // Derivative column i of a value v: (c0 v(x) + c1 v(probe p1) + c2 v(probe p2)) / h, where h
  // is the step actually taken in floating point; p1 < 0: a fixed variable (zero column).
  struct Column {
    double h = 1.0;
    double c0 = 0.0, c1 = 0.0, c2 = 0.0;
    int p1 = -1, p2 = -1;
  };
  const std::vector<Column>& columns() const { return columns_; }

  // From the values at x and at probes() (in their order): the derivatives of f, g and h into
  // gradients->df, dg, dh when `values`, and of the residuals into dr when `residuals`. The
  // matrices must be sized; columns of fixed variables are left as they are.
  void Assemble(const PointValues& base, const std::vector<PointValues>& at_probes, bool values,
                bool residuals, PointGradients* gradients) const;

 private:
  int Add(const Eigen::VectorXd& x, int i, double x_i);
  std::vector<Column> columns_;
  std::vector<Eigen::VectorXd> probes_;
};

}  // namespace vsopt::optimisers
