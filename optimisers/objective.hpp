#pragma once
// The common objective interface: what every optimiser minimises, whether it is a vehicle study
// or an analytic test problem. Independent of the model (docs/development.md).
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace vsopt::optimisers {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct Variable {
  std::string name;
  double lower = -kInfinity;
  double upper = kInfinity;
  double initial = 0.0;
  // Absolute finite-difference step for this variable; 0 lets the harness choose
  // (sqrt(eps) * max(1, |x|) forward, cbrt(eps) * max(1, |x|) central).
  double fd_step = 0.0;
};

// Convention of the harness: an inequality is feasible when its value is <= 0, an equality when
// it is 0. (Hock-Schittkowski's g(x) >= 0 is entered as -g(x) <= 0.)
enum class ConstraintKind { kInequality, kEquality };

struct ConstraintInfo {
  std::string name;
  ConstraintKind kind = ConstraintKind::kInequality;
};

// How an objective may be called: kConcurrent objectives may be evaluated from several threads
// at once (finite-difference probes then run in parallel); kSerial ones never are.
enum class ThreadSafety { kSerial, kConcurrent };

struct Evaluation {
  bool ok = true;              // false: the evaluation failed (a diverged simulation, ...)
  std::string failure_reason;  // set when !ok
  // What a single-objective method minimises; of a multi-objective problem, its first objective
  // (the harness's f is the weighted sum under HarnessOptions::weights).
  double value = std::numeric_limits<double>::quiet_NaN();
  // Every objective of a multi-objective problem (docs/interface.md §11), in the order of
  // Objective::objective_names(); empty for a single-objective one.
  std::vector<double> objectives;
  std::vector<double> constraints;  // in the order of Objective::constraints()
  std::vector<double> criteria;     // in the order of Objective::criterion_names()
  // Optional least-squares form (Ceres): residuals whose squares sum to value; empty when the
  // objective has none (Objective::n_residuals() == 0).
  std::vector<double> residuals;

  static Evaluation Failed(std::string reason) {
    Evaluation e;
    e.ok = false;
    e.failure_reason = std::move(reason);
    return e;
  }
};

// Exact first derivatives at a point (analytic problems).
struct Gradient {
  std::vector<double> value;                     // df/dx_i
  std::vector<std::vector<double>> constraints;  // [constraint][i]
  // Optional exact Jacobian of the least-squares residuals, [residual][i]; empty: the harness
  // uses finite differences.
  std::vector<std::vector<double>> residuals;
};

// Another local solution (KKT point) of a problem, known to attract local methods from the
// published start; a run that ends there is a local solution, not a failure to converge.
struct LocalSolution {
  double f = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> x;
  std::string note;  // how it is known: closed form, multiplier
};

// The Pareto front of a multi-objective problem, known analytically (docs/test_problems.md).
struct KnownFront {
  std::vector<std::vector<double>> points;  // [point][objective], non-dominated, dense
  std::vector<double> reference_point;      // the hypervolume's (dominated by every point)
  double hypervolume = std::numeric_limits<double>::quiet_NaN();  // of the front, exact
  std::string source;
};

struct KnownOptimum {
  double f = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> x;  // may be empty when only f is published
  std::string source;     // "Hock and Schittkowski (1981), problem 71"
  std::vector<LocalSolution> other_local_solutions;
};

class Objective {
 public:
  virtual ~Objective() = default;

  virtual std::string name() const = 0;
  virtual const std::vector<Variable>& variables() const = 0;
  virtual const std::vector<ConstraintInfo>& constraints() const { return kNoConstraints; }
  virtual const std::vector<std::string>& criterion_names() const { return kNoCriteria; }
  virtual ThreadSafety thread_safety() const { return ThreadSafety::kSerial; }
  virtual bool has_gradient() const { return false; }
  virtual std::optional<KnownOptimum> known_optimum() const { return std::nullopt; }
  // Number of least-squares residuals every successful evaluation returns (0: none).
  virtual std::size_t n_residuals() const { return 0; }
  // A multi-objective problem names its objectives, two or more, each minimised (docs/interface.md
  // §11); a single-objective one names none.
  virtual const std::vector<std::string>& objective_names() const { return kNoObjectives; }
  // Where the front's hypervolume is measured from, one value per objective; empty: not stated
  // (the objectives at the initial design are then the reference, front.hpp).
  virtual std::vector<double> reference_point() const { return {}; }
  virtual std::optional<KnownFront> known_front() const { return std::nullopt; }

  std::size_t dimension() const { return variables().size(); }
  bool multi_objective() const { return objective_names().size() >= 2; }

  // Checks the size of x and of the result (a wrong size is a programming error and throws
  // std::logic_error), then calls DoEvaluate. Never counts: the Harness does.
  Evaluation Evaluate(std::span<const double> x) const;
  // Several designs in one call, results in the order of xs (docs/interface.md §9): checks every
  // size as Evaluate does, then calls DoEvaluateBatch. Never counts either.
  std::vector<Evaluation> EvaluateBatch(std::span<const std::vector<double>> xs) const;
  // Exact gradient; throws std::logic_error when has_gradient() is false.
  Gradient EvaluateGradient(std::span<const double> x) const;

 protected:
  virtual Evaluation DoEvaluate(std::span<const double> x) const = 0;
  // By default DoEvaluate on each design, in order. An objective that evaluates several designs
  // at once (SIMD lanes, a vectorised library) overrides it; a design's result must not depend
  // on the others in the batch.
  virtual std::vector<Evaluation> DoEvaluateBatch(std::span<const std::vector<double>> xs) const;
  virtual Gradient DoEvaluateGradient(std::span<const double> x) const;

 private:
  void CheckSizeOfX(std::size_t size, const char* caller) const;
  void CheckSizesOf(const Evaluation& e, const char* callee) const;
  static const std::vector<ConstraintInfo> kNoConstraints;
  static const std::vector<std::string> kNoCriteria;
  static const std::vector<std::string> kNoObjectives;
};

}  // namespace vsopt::optimisers
