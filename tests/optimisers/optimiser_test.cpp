#include "optimisers/optimiser.hpp"

#include <gtest/gtest.h>

#include <set>

#include "harness_test_objective.hpp"
#include "optimisers/options.hpp"
#include "optimisers/problems/problems.hpp"
#include "optimisers/registry.hpp"
#include "optimisers/summary_fields.hpp"

namespace vsopt::optimisers {
namespace {

using testing::TestObjective;

struct DescentOptions {
  double step = 0.1;
  long max_steps = 1000;
};

const OptionTable<DescentOptions>& DescentTable() {
  static const auto table =
      OptionTable<DescentOptions>("descent")
          .Add("step", &DescentOptions::step, "step length", Range::Positive())
          .Add("max_steps", &DescentOptions::max_steps, "steps", Range::AtLeast(1));
  return table;
}

// A test double: steepest descent with a fixed step on the harness's gradients, one iteration per
// step. What it does on termination is configurable.
class Descent : public Optimiser {
 public:
  Capabilities caps;
  bool start_elsewhere = false;  // never evaluates x0 itself
  bool return_nothing = false;   // returns kNotRun
  std::optional<std::string> extra_refusal;

  std::string name() const override { return "descent"; }
  std::string description() const override { return "fixed-step steepest descent (test)"; }
  Capabilities capabilities() const override { return caps; }
  void SetOption(std::string_view k, std::string_view v) override {
    DescentTable().Set(options_, k, v);
  }
  std::vector<OptionInfo> Options() const override { return DescentTable().List(options_); }

 protected:
  std::optional<std::string> DoRefusal(const Harness&) const override { return extra_refusal; }
  Outcome DoMinimise(Harness& harness, std::uint64_t) override {
    if (return_nothing) return {};
    Eigen::VectorXd x = harness.initial();
    if (start_elsewhere) x.array() += 0.5;
    for (long k = 0; k < options_.max_steps; ++k) {
      PointGradients g;
      const PointValues v = harness.EvaluateWithGradient(x, &g);
      if (g.df.norm() < harness.stopping().gradient_tolerance) {
        return {Termination::kGradientTolerance, "gradient small"};
      }
      x -= options_.step * g.df;
      harness.EndIteration({.f = v.f,
                            .constraint_violation = v.violation_without_bounds,
                            .step_norm = options_.step * g.df.norm(),
                            .note = "step"});
    }
    return {Termination::kMaxIterations, "max_steps"};
  }

 private:
  DescentOptions options_;
};

TEST(Optimiser, RefusesConstraintsItDoesNotTakeWithoutEvaluating) {
  TestObjective obj({.n = 2, .constraints = true});
  Descent d;
  d.caps.needs_gradient = true;
  d.caps.inequality_constraints = true;  // but no equalities
  Harness h(obj, {});
  const Summary s = d.Minimise(h, 7);
  EXPECT_EQ(s.status, Termination::kRefused);
  EXPECT_NE(s.message.find("does not take equality"), std::string::npos) << s.message;
  EXPECT_EQ(s.n_evaluations, 0);
  EXPECT_EQ(obj.count(), 0);
  EXPECT_TRUE(s.history.rows.empty());
  EXPECT_FALSE(s.succeeded());
  EXPECT_EQ(s.seed, 7u);
  EXPECT_NE(s.BriefReport().find("refused"), std::string::npos);

  Descent no_ineq;
  const Summary s2 = no_ineq.Minimise(h, 0);
  EXPECT_EQ(s2.status, Termination::kRefused);
  EXPECT_NE(s2.message.find("inequality"), std::string::npos) << s2.message;
}

TEST(Optimiser, SummaryBestPointIsInsideTheBounds) {
  // f = exp(0.1 x) + sin(x) on [-1, 1] from x0 = -0.9: f'(x0) = 0.71, so one step of 0.5 f'
  // lands at -1.26, outside the box, where f = -0.07 < f(x0) = 0.13. The descent does not
  // project; the best point must still be the feasible x0.
  TestObjective obj({.n = 1, .lower = -1.0, .upper = 1.0, .initial = -0.9});
  Descent d;
  d.SetOption("step", "0.5");
  d.SetOption("max_steps", "2");
  Harness h(obj, {});
  const Summary s = d.Minimise(h, 0);
  double f_min = kInfinity;
  for (const auto& r : s.history.rows) f_min = std::min(f_min, r.f);
  ASSERT_LT(f_min, s.f_initial);  // a lower f was seen, outside the box
  EXPECT_EQ(s.x_best, (std::vector<double>{-0.9}));
  EXPECT_EQ(s.f_best, s.f_initial);
  EXPECT_EQ(s.max_constraint_violation, 0.0);
}

TEST(Optimiser, RefusesInfiniteBoundsWhenFiniteOnesAreNeeded) {
  const auto p = problems::MakeProblem("rosenbrock2");
  Descent d;
  d.caps.needs_finite_bounds = true;
  Harness h(*p, {});
  const Summary s = d.Minimise(h, 0);
  EXPECT_EQ(s.status, Termination::kRefused);
  EXPECT_NE(s.message.find("finite bounds"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("x1"), std::string::npos) << s.message;
  EXPECT_EQ(s.n_evaluations, 0);
}

TEST(Optimiser, ExtraRefusalReason) {
  TestObjective obj({.n = 2});
  Descent d;
  d.extra_refusal = "too many variables";
  Harness h(obj, {});
  EXPECT_EQ(d.Refusal(h), std::optional<std::string>("too many variables"));
  EXPECT_EQ(d.Minimise(h, 0).status, Termination::kRefused);
}

TEST(Optimiser, GradientMethodTakesAGradientFreeProblem) {
  TestObjective obj({.n = 2, .lower = -kInfinity, .upper = kInfinity});
  Descent d;
  d.caps.needs_gradient = true;
  Harness h(obj, {});
  EXPECT_FALSE(d.Refusal(h).has_value());
}

TEST(Optimiser, BudgetExhaustedGivesMaxEvaluationsAndACompleteSummary) {
  TestObjective obj({.n = 2, .lower = -10.0, .upper = 10.0, .initial = 1.0});
  Descent d;
  d.SetOption("step", "0.01");
  HarnessOptions o;
  o.stopping.max_evaluations = 10;
  Harness h(obj, o);
  const Summary s = d.Minimise(h, 3);
  EXPECT_EQ(s.status, Termination::kMaxEvaluations);
  EXPECT_FALSE(s.message.empty());
  // Each gradient costs 3 (base + 2 probes); x0 is the first base: 3 full gradients = 9, the
  // fourth needs 3 evaluations and 1 is left, so none of it is made.
  EXPECT_EQ(s.n_evaluations, 9);
  EXPECT_EQ(obj.count(), 9);
  ASSERT_EQ(s.history.rows.size(), 9u);
  EXPECT_EQ(s.n_gradient_evaluations, 3);
  EXPECT_EQ(s.n_iterations, 3);
  EXPECT_EQ(s.iterations.size(), 3u);
  EXPECT_DOUBLE_EQ(s.f_initial, TestObjective::F(std::vector<double>{1.0, 1.0}));
  double f_min = kInfinity;
  for (const auto& r : s.history.rows) f_min = std::min(f_min, r.f);
  EXPECT_EQ(s.f_best, f_min);
  EXPECT_LT(s.f_best, s.f_initial);
  EXPECT_EQ(s.x_best.size(), 2u);
  EXPECT_DOUBLE_EQ(TestObjective::F(s.x_best), s.f_best);
  EXPECT_EQ(s.max_constraint_violation, 0.0);
  EXPECT_EQ(s.criteria_best.size(), 1u);
  EXPECT_EQ(s.variable_names, (std::vector<std::string>{"v0", "v1"}));
  EXPECT_EQ(s.lower, (std::vector<double>{-10.0, -10.0}));
  EXPECT_EQ(s.x_initial, (std::vector<double>{1.0, 1.0}));
  EXPECT_EQ(s.n_failed_evaluations, 0);
  EXPECT_GE(s.wall_time_s, 0.0);
  EXPECT_GE(s.evaluation_time_s, 0.0);
  EXPECT_EQ(s.budget_overshoot, 0);
  ASSERT_EQ(s.options.size(), 2u);
  EXPECT_EQ(s.options[0], (std::pair<std::string, std::string>{"step", "0.01"}));
  EXPECT_EQ(s.optimiser, "descent");
  EXPECT_EQ(s.problem, "test");
}

TEST(Optimiser, ConvergesAndReportsSuccess) {
  const auto p = problems::MakeProblem("quadratic1e3");
  Descent d;
  d.SetOption("step", "1e-3");  // 1 / lambda_max: stable
  d.SetOption("max_steps", "20000");
  HarnessOptions o;
  o.stopping.gradient_tolerance = 1e-6;
  Harness h(*p, o);
  const Summary s = d.Minimise(h, 0);
  EXPECT_EQ(s.status, Termination::kGradientTolerance);
  EXPECT_TRUE(s.succeeded());
  EXPECT_NEAR(s.f_best, 0.0, 1e-9);
  EXPECT_EQ(s.n_gradient_evaluations, s.n_evaluations);  // exact gradients: no probes
  const std::string full = s.FullReport();
  EXPECT_NE(full.find("gradient_tolerance"), std::string::npos);
  EXPECT_NE(full.find("iter"), std::string::npos);
  // One line per iteration in the table.
  EXPECT_GE(std::count(full.begin(), full.end(), '\n'), s.n_iterations);
  const std::string brief = s.BriefReport();
  EXPECT_EQ(brief.find('\n'), std::string::npos);
  EXPECT_NE(brief.find("descent on quadratic1e3: gradient_tolerance"), std::string::npos) << brief;
}

TEST(Optimiser, InitialPointIsEvaluatedEvenIfTheMethodStartsElsewhere) {
  TestObjective obj({.n = 2});
  Descent d;
  d.start_elsewhere = true;
  d.SetOption("max_steps", "1");
  Harness h(obj, {});
  const Summary s = d.Minimise(h, 0);
  EXPECT_DOUBLE_EQ(s.f_initial, TestObjective::F(std::vector<double>{0.5, 0.5}));
  EXPECT_EQ(s.history.rows[0].x, (std::vector<double>{0.5, 0.5}));
  EXPECT_EQ(s.status, Termination::kMaxIterations);
}

TEST(Optimiser, FailedEvaluationUnderAbort) {
  TestObjective obj({.n = 2, .lower = -10.0, .upper = 10.0, .initial = 1.0, .fail_above = 1.05});
  Descent d;
  HarnessOptions o;
  o.failure_policy = FailurePolicy::kAbort;
  Harness h(obj, o);
  d.start_elsewhere = true;  // x0 + 0.5 fails
  const Summary s = d.Minimise(h, 0);
  EXPECT_EQ(s.status, Termination::kEvaluationFailed);
  EXPECT_NE(s.message.find("diverged"), std::string::npos) << s.message;
  EXPECT_EQ(s.n_failed_evaluations, 1);
  EXPECT_EQ(s.n_evaluations, 2);
}

TEST(Optimiser, RejectedOptionNamesOptimiserAndKey) {
  Descent d;
  try {
    d.SetOption("step", "-0.1");
    FAIL() << "no exception";
  } catch (const OptionError& e) {
    EXPECT_STREQ(e.what(), "descent: step: must be > 0, got -0.1");
  }
}

TEST(Optimiser, NoTerminationIsAFailure) {
  TestObjective obj({.n = 2});
  Descent d;
  d.return_nothing = true;
  Harness h(obj, {});
  EXPECT_EQ(d.Minimise(h, 0).status, Termination::kFailure);
}

TEST(Optimiser, IterationBoundaryRunRecordsTheOvershoot) {
  TestObjective obj({.n = 2, .initial = 1.0});
  Descent d;
  d.SetOption("max_steps", "3");
  HarnessOptions o;
  o.stopping.max_evaluations = 4;
  Harness h(obj, o);
  h.set_budget_mode(BudgetMode::kIterationBoundary);
  const Summary s = d.Minimise(h, 0);
  EXPECT_EQ(s.n_evaluations, 9);
  EXPECT_EQ(s.budget_overshoot, 5);
}

TEST(Termination, NamesRoundTripAndSuccess) {
  for (int i = 0; i <= static_cast<int>(Termination::kFailure); ++i) {
    const auto t = static_cast<Termination>(i);
    EXPECT_EQ(ParseTermination(ToString(t)), t);
  }
  EXPECT_EQ(ToString(Termination::kMaxEvaluations), "max_evaluations");
  EXPECT_FALSE(ParseTermination("bogus").has_value());
  EXPECT_TRUE(IsSuccess(Termination::kConverged));
  EXPECT_TRUE(IsSuccess(Termination::kFTargetReached));
  EXPECT_FALSE(IsSuccess(Termination::kMaxEvaluations));
  EXPECT_FALSE(IsSuccess(Termination::kNotRun));
  EXPECT_FALSE(IsSuccess(Termination::kRefused));
}

TEST(Capabilities, Describe) {
  Capabilities c;
  EXPECT_EQ(Describe(c), "derivative-free, bounds");
  c = {.needs_gradient = true,
       .inequality_constraints = true,
       .equality_constraints = true,
       .respects_bounds = true,
       .needs_finite_bounds = false,
       .stochastic = true};
  EXPECT_EQ(Describe(c), "gradient, ineq, eq, bounds, seeded");
}

TEST(Summary, StartsAtSentinels) {
  const Summary s;
  EXPECT_EQ(s.status, Termination::kNotRun);
  EXPECT_TRUE(std::isnan(s.f_best));
  EXPECT_EQ(s.n_evaluations, -1);
}

// The names docs/interface.md fixes: §6's attributes and datasets of a run, §1's keys of
// `optimise --json`; each field once.
TEST(Summary, FieldsCarryTheNamesOfTheInterface) {
  std::set<std::string_view> file, json;
  for (const SummaryField& f : SummaryFields()) {
    EXPECT_TRUE(file.insert(f.name).second) << f.name;
    if (f.in_json) {
      EXPECT_TRUE(json.insert(f.json()).second) << f.json();
    }
  }
  for (const char* name :
       {"status", "f_initial", "f_best", "n_evaluations", "n_iterations", "n_gradient_evaluations",
        "wall_time_s", "variable_names", "lower", "upper", "x_initial", "x_best"}) {
    EXPECT_EQ(file.count(name), 1u) << name;
  }
  for (const char* key :
       {"status", "f_initial", "f_best", "x_best", "variables", "n_evaluations", "n_iterations",
        "n_gradient_evaluations", "max_constraint_violation", "wall_time_s"}) {
    EXPECT_EQ(json.count(key), 1u) << key;
  }
  EXPECT_EQ(SummaryFieldNamed("f_best").name, "f_best");
  EXPECT_THROW(SummaryFieldNamed("constraint_violation_best"), std::logic_error);
}

// FullReport shows every field by its name, values with their names as pairs.
TEST(Summary, FullReportShowsEveryFieldByItsName) {
  Summary s;
  s.status = Termination::kXTolerance;
  s.variable_names = {"k", "c"};
  s.x_best = {1.5, -2.0};
  s.criterion_names = {"rms"};
  s.criteria_best = {0.25};
  const std::string full = s.FullReport();
  for (const SummaryField& f : SummaryFields()) {
    EXPECT_EQ(full.find(std::string(f.name) + ":") != std::string::npos, !LabelsAnotherField(f))
        << f.name << "\n"
        << full;
  }
  EXPECT_NE(full.find("status:                   x_tolerance\n"), std::string::npos) << full;
  EXPECT_NE(full.find("x_best:                   k=1.5 c=-2\n"), std::string::npos) << full;
  EXPECT_NE(full.find("criteria_best:            rms=0.25\n"), std::string::npos) << full;
}

TEST(Registry, UnknownNameIsAnOptionErrorNamingIt) {
  try {
    MakeOptimiser("no-such-optimiser");
    FAIL() << "no exception";
  } catch (const OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-optimiser"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("known:"), std::string::npos);
  }
  for (const std::string& name : OptimiserNames()) {
    EXPECT_EQ(MakeOptimiser(name)->name(), name);
  }
}

// Every optimiser's options come from one option table (options.hpp): each listed default,
// printed and set back, reads back as the same value (so the values a result file stores can be
// given to --set again), every option is typed and explained, and an unknown key is refused as
// "<owner>: <key>: unknown option ...".
TEST(Registry, EveryListedOptionRoundTrips) {
  for (const std::string& name : OptimiserNames()) {
    const std::unique_ptr<Optimiser> optimiser = MakeOptimiser(name);
    const std::vector<OptionInfo> before = optimiser->Options();
    for (const OptionInfo& o : before) {
      EXPECT_FALSE(o.type.empty()) << name << ": " << o.key;
      EXPECT_FALSE(o.help.empty()) << name << ": " << o.key;
      EXPECT_NO_THROW(optimiser->SetOption(o.key, o.value))
          << name << ": " << o.key << "=" << o.value;
    }
    const std::vector<OptionInfo> after = optimiser->Options();
    ASSERT_EQ(after.size(), before.size()) << name;
    for (std::size_t i = 0; i < before.size(); ++i) {
      EXPECT_EQ(after[i].key, before[i].key) << name;
      EXPECT_EQ(after[i].value, before[i].value) << name << ": " << before[i].key;
    }
    EXPECT_EQ(optimiser->name(), name);
    try {
      optimiser->SetOption("no_such_option", "1");
      ADD_FAILURE() << name << ": no exception";
    } catch (const OptionError& e) {
      EXPECT_EQ(e.key(), "no_such_option") << name;
      EXPECT_TRUE(e.reason().starts_with("unknown option")) << name << ": " << e.what();
      EXPECT_TRUE(name.starts_with(e.owner())) << name << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace vsopt::optimisers
