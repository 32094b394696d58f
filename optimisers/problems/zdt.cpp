// ZDT1, ZDT2 and ZDT3 with 30 variables: E. Zitzler, K. Deb and L. Thiele, "Comparison of
// Multiobjective Evolutionary Algorithms: Empirical Results", Evolutionary Computation 8(2),
// 173-195, 2000 (docs/test_problems.md). Two objectives, x in [0, 1]^30:
//   f1 = x1, g = 1 + 9 sum_{i>=2} x_i / (n - 1), f2 = g h(f1, g),
//   ZDT1 h = 1 - sqrt(f1/g), ZDT2 h = 1 - (f1/g)^2, ZDT3 h = 1 - sqrt(f1/g) - (f1/g) sin(10 pi f1);
// the Pareto front is g = 1 (x2 = ... = xn = 0): f2 = F(f1) = h(f1, 1), convex (ZDT1), concave
// (ZDT2), five disconnected pieces (ZDT3: the f1 where F is below every F to its left).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "optimisers/problems/analytic.hpp"

namespace vsopt::optimisers::problems {
namespace {

constexpr int kVariables = 30;
// The hypervolume's reference point, stated for the three (every front point dominates it).
constexpr double kReference[2] = {1.1, 1.1};

double H(int k, double f1, double g) {
  const double r = f1 / g;
  if (k == 1) return 1.0 - std::sqrt(r);
  if (k == 2) return 1.0 - r * r;
  return 1.0 - std::sqrt(r) - r * std::sin(10.0 * std::numbers::pi * f1);
}

// The front's lower envelope m(t) = min_{s <= t} F(s) integrated against the reference point:
// HV = int_0^1 (r2 - m(t)) dt + (r1 - 1)(r2 - m(1)), by the midpoint rule on `pieces` pieces
// (the running minimum over the midpoints; its error is below 1e-6 at 2e6 pieces).
double EnvelopeHypervolume(int k, long pieces) {
  const double dt = 1.0 / static_cast<double>(pieces);
  double m = kInfinity, area = 0.0;
  for (long i = 0; i < pieces; ++i) {
    m = std::min(m, H(k, (static_cast<double>(i) + 0.5) * dt, 1.0));
    area += (kReference[1] - m) * dt;
  }
  return area + (kReference[0] - 1.0) * (kReference[1] - m);
}

class Zdt final : public RecordedProblem {
 public:
  Zdt(int k, CallRecord* record) : RecordedProblem(record), k_(k) {
    for (int i = 0; i < kVariables; ++i) {
      Variable v;
      v.name = "x";
      v.name += std::to_string(i + 1);
      v.lower = 0.0;
      v.upper = 1.0;
      v.initial = 0.5;  // the paper gives no start: the box's centre (f1 = 0.5, g = 5.5)
      variables_.push_back(std::move(v));
    }
  }
  std::string name() const override { return "zdt" + std::to_string(k_); }
  const std::vector<Variable>& variables() const override { return variables_; }
  const std::vector<std::string>& objective_names() const override { return kNames; }
  std::vector<double> reference_point() const override { return {kReference[0], kReference[1]}; }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConcurrent; }

  std::optional<KnownFront> known_front() const override {
    KnownFront front;
    // 1001 points of F on [0, 1], those below every point to their left (all of them for ZDT1
    // and ZDT2, F decreasing; ZDT3's five pieces).
    double lowest = kInfinity;
    for (int i = 0; i <= 1000; ++i) {
      const double t = i / 1000.0, f2 = H(k_, t, 1.0);
      if (f2 < lowest) front.points.push_back({t, f2});
      lowest = std::min(lowest, f2);
    }
    front.reference_point = reference_point();
    // Closed forms for ZDT1 (int_0^1 (r2 - 1 + sqrt t) dt + (r1 - 1) r2 = r2 - 1/3 + 0.11) and
    // ZDT2 (r2 - 2/3 + 0.11); ZDT3 by the envelope's integral.
    const double r2 = kReference[1], tail = (kReference[0] - 1.0) * r2;
    front.hypervolume = k_ == 1   ? r2 - 1.0 / 3.0 + tail
                        : k_ == 2 ? r2 - 2.0 / 3.0 + tail
                                  : EnvelopeHypervolume(k_, 2'000'000);
    front.source = "Zitzler, Deb and Thiele (2000): g = 1, f2 = h(f1, 1)";
    return front;
  }

 protected:
  Evaluation DoEvaluate(std::span<const double> x) const override {
    CountEvaluation();
    double sum = 0.0;
    for (std::size_t i = 1; i < x.size(); ++i) sum += x[i];
    const double g = 1.0 + 9.0 * sum / static_cast<double>(x.size() - 1);
    const double f1 = x[0];
    Evaluation e;
    e.objectives = {f1, g * H(k_, f1, g)};
    e.value = e.objectives[0];
    return e;
  }

 private:
  static inline const std::vector<std::string> kNames = {"f1", "f2"};
  int k_;
  std::vector<Variable> variables_;
};

}  // namespace

double ZdtEnvelopeHypervolume(int k, long pieces) { return EnvelopeHypervolume(k, pieces); }

std::vector<ProblemEntry> ZdtProblems() {
  const char* shape[3] = {"convex", "concave", "five disconnected pieces"};
  std::vector<ProblemEntry> out;
  for (int k = 1; k <= 3; ++k) {
    out.push_back({{"zdt" + std::to_string(k),
                    "ZDT" + std::to_string(k) + ": 30 variables, 2 objectives, front " +
                        shape[k - 1] + " (Zitzler, Deb and Thiele 2000)"},
                   [k](const MakeOptions& options) -> std::unique_ptr<Objective> {
                     return std::make_unique<Zdt>(k, options.record);
                   }});
  }
  return out;
}

}  // namespace vsopt::optimisers::problems
