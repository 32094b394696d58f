// StudyObjective against direct simulations of vehicles modified by hand.
#include "studies/study_objective.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>
#include <string>

#include "model/lockstep.hpp"
#include "model/road_file.hpp"
#include "model/vehicle_file.hpp"
#include "optimisers/harness.hpp"

namespace vsopt::studies {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path kSource(VSOPT_SOURCE_DIR);
const std::filesystem::path kThesis = kSource / "studies/thesis";
// The ditch is 20 m in: the front axle reaches it after 3.6 s at 20 km/h and 4.8 s at 15 km/h,
// the rear axle 4.2 m later; the runs stop soon after (5 s and 7 s).
constexpr double kDt = 0.001;  // s; the criteria need output at 1 kHz

// Two cases on the ditch bump (short runs), the damper branches as variables, and whatever
// objective and constraint tables the test adds.
std::string StudyText(const std::string& extra, const std::string& case_extra = "") {
  return R"(
name = "t"
vehicle = "../../model/vehicles/apc6x6.toml"
dt = 0.001
[[cases]]
name = "ditch-20"
road = "../../model/roads/ditch_bump.toml"
speed_kmh = 20.0
weight = 1.0
duration_s = 5.0
)" + case_extra +
         R"(
[[cases]]
name = "ditch-15"
road = "../../model/roads/ditch_bump.toml"
speed_kmh = 15.0
weight = 0.5
duration_s = 7.0
)" + case_extra +
         R"(
[[variables]]
name = "damper_bump"
target = "axles[*].damper.bump_scale"
lower = 0.1
upper = 3.0
initial = 1.0
[[variables]]
name = "damper_rebound"
target = "axles[*].damper.rebound_scale"
lower = 0.1
upper = 3.0
initial = 1.0
)" + extra;
}

const std::string kWk = R"(
[[objective]]
criterion = "wk_rms_driver_acceleration"
weight = 2.0
)";

Study Parse(const std::string& text) { return ParseStudy(text, "t.toml", kThesis); }

// The apc6x6 with its damper branches scaled by hand (its damper has a point at 0 velocity).
model::Vehicle HandModified(double bump, double rebound) {
  model::Vehicle v = model::LoadVehicle(kSource / "model/vehicles/apc6x6.toml");
  for (auto& a : v.axles) {
    std::vector<double> y = a.damper.y();
    for (std::size_t i = 0; i < y.size(); ++i) {
      if (a.damper.x()[i] > 0) y[i] *= bump;
      if (a.damper.x()[i] < 0) y[i] *= rebound;
    }
    a.damper = model::Characteristic(a.damper.x(), y);
  }
  return v;
}

model::Criteria Direct(double bump, double rebound, double speed_kmh, double duration_s,
                       model::CriteriaWindow window = {}) {
  const model::Vehicle v = HandModified(bump, rebound);
  const model::RoadProfile road = model::LoadRoad(kSource / "model/roads/ditch_bump.toml");
  model::SimulationOptions options;
  options.dt_s = kDt;
  options.duration_s = duration_s;
  return model::ComputeCriteria(model::Simulate(v, road, model::KmhToMps(speed_kmh), options),
                                window);
}

TEST(StudyObjective, EqualsTheCriteriaOfADirectSimulation) {
  const StudyObjective objective(Parse(StudyText(kWk)));
  const std::vector<double> x = {1.4, 0.7};
  const optimisers::Evaluation e = objective.Evaluate(x);
  ASSERT_TRUE(e.ok) << e.failure_reason;
  const model::Criteria fast = Direct(1.4, 0.7, 20.0, 5.0);
  const model::Criteria slow = Direct(1.4, 0.7, 15.0, 7.0);
  const double wk20 = fast.Get("wk_rms_driver_acceleration");
  const double wk15 = slow.Get("wk_rms_driver_acceleration");
  // Case weights 1 and 0.5, term weight 2.
  EXPECT_NEAR(e.value, 2.0 * wk20 + 0.5 * 2.0 * wk15, 1e-12 * e.value);
  // Every criterion of every case, named "<case>/<criterion>".
  ASSERT_EQ(objective.criterion_names().size(), fast.names.size() * 2);
  for (std::size_t k = 0; k < fast.names.size(); ++k) {
    EXPECT_EQ(objective.criterion_names()[k], "ditch-20/" + fast.names[k]);
    EXPECT_EQ(objective.criterion_names()[fast.names.size() + k], "ditch-15/" + slow.names[k]);
    EXPECT_NEAR(e.criteria[k], fast.values[k], 1e-12 * std::abs(fast.values[k]) + 1e-300);
    EXPECT_NEAR(e.criteria[fast.names.size() + k], slow.values[k],
                1e-12 * std::abs(slow.values[k]) + 1e-300);
  }
  // The design matters: the initial design gives another value.
  const optimisers::Evaluation e0 = objective.Evaluate(objective.initial());
  ASSERT_TRUE(e0.ok);
  EXPECT_GT(std::abs(e0.value - e.value), 1e-6 * e.value);
  EXPECT_EQ(objective.thread_safety(), optimisers::ThreadSafety::kConcurrent);
  EXPECT_EQ(objective.name(), "t");
  EXPECT_EQ(objective.dimension(), 2u);
  EXPECT_EQ(objective.variables()[1].name, "damper_rebound");
}

// docs/interface.md §11: each objective is its own weighted sum over the cases, here against
// direct simulations (case weights 1 and 0.5); the value is the first objective, and the harness's
// weighted sum of the objectives is what a scalarised single-objective method sees.
TEST(StudyObjective, EachObjectiveOfAMultiObjectiveStudyIsItsOwnSumOverTheCases) {
  const std::string two = R"(
[[objectives]]
name = "comfort"
reference = 3.0
[[objectives.terms]]
criterion = "wk_rms_driver_acceleration"
weight = 2.0
[[objectives]]
name = "tyre"
reference = 5e5
[[objectives.terms]]
criterion = "max_tyre_force"
[[objectives.terms]]
criterion = "max_suspension_travel"
case = "ditch-15"
weight = 1e5
)";
  const StudyObjective objective(Parse(StudyText(two)));
  EXPECT_THAT(objective.objective_names(), ::testing::ElementsAre("comfort", "tyre"));
  EXPECT_THAT(objective.reference_point(), ::testing::ElementsAre(3.0, 5e5));
  EXPECT_TRUE(objective.multi_objective());
  EXPECT_EQ(objective.n_residuals(), 0u);  // residuals are of one objective only
  const std::vector<double> x = {1.4, 0.7};
  const optimisers::Evaluation e = objective.Evaluate(x);
  ASSERT_TRUE(e.ok) << e.failure_reason;
  const model::Criteria fast = Direct(1.4, 0.7, 20.0, 5.0);
  const model::Criteria slow = Direct(1.4, 0.7, 15.0, 7.0);
  const double comfort = 2.0 * fast.Get("wk_rms_driver_acceleration") +
                         0.5 * 2.0 * slow.Get("wk_rms_driver_acceleration");
  const double tyre = fast.Get("max_tyre_force") + 0.5 * slow.Get("max_tyre_force") +
                      0.5 * 1e5 * slow.Get("max_suspension_travel");
  ASSERT_EQ(e.objectives.size(), 2u);
  EXPECT_NEAR(e.objectives[0], comfort, 1e-12 * comfort);
  EXPECT_NEAR(e.objectives[1], tyre, 1e-12 * tyre);
  EXPECT_EQ(e.value, e.objectives[0]);
  // A batch gives each design's objectives as one evaluation does, bit for bit.
  const std::vector<std::vector<double>> xs = {x, objective.initial()};
  const std::vector<optimisers::Evaluation> batch = objective.EvaluateBatch(xs);
  EXPECT_EQ(batch[0].objectives, e.objectives);
  EXPECT_NE(batch[1].objectives, e.objectives);
  // The account `vsopt evaluate` prints carries them too.
  EXPECT_EQ(objective.EvaluateStudy(x).objectives, e.objectives);
  // Scalarised in the harness: f is the weighted sum, the objectives are still recorded.
  optimisers::HarnessOptions options;
  options.weights = {1.0, 1e-5};
  optimisers::Harness harness(objective, options);
  const double f = harness.Evaluate(Eigen::Map<const Eigen::VectorXd>(x.data(), 2)).f;
  EXPECT_NEAR(f, comfort + 1e-5 * tyre, 1e-12 * f);
  EXPECT_EQ(harness.history().rows.at(0).objectives, e.objectives);
}

TEST(StudyObjective, PreparesEachRoadOnceAndSharesIt) {
  const StudyObjective objective(Parse(StudyText(kWk)));
  // Two cases on one road file: one prepared road, the same object for both, across evaluations.
  EXPECT_EQ(objective.n_prepared_roads(), 1u);
  const model::PreparedRoad* road = &objective.prepared_road(0);
  EXPECT_EQ(&objective.prepared_road(1), road);
  ASSERT_TRUE(objective.Evaluate(std::vector<double>{1.0, 1.0}).ok);
  EXPECT_EQ(&objective.prepared_road(0), road);
  EXPECT_EQ(objective.n_prepared_roads(), 1u);
}

TEST(StudyObjective, NormalisesByTheInitialDesign) {
  const StudyObjective objective(Parse(StudyText(R"(
[[objective]]
criterion = "wk_rms_driver_acceleration"
normalise = true
[[objective]]
criterion = "max_tyre_force"
weight = 1e-6
case = "ditch-15"
)")));
  const double wk20 = Direct(1.0, 1.0, 20.0, 5.0).Get("wk_rms_driver_acceleration");
  const model::Criteria slow0 = Direct(1.0, 1.0, 15.0, 7.0);
  EXPECT_NEAR(objective.normaliser(0, 0), wk20, 1e-12 * wk20);
  EXPECT_NEAR(objective.normaliser(1, 0), slow0.Get("wk_rms_driver_acceleration"), 1e-12);
  EXPECT_EQ(objective.normaliser(1, 1), 1.0);           // not normalised
  EXPECT_TRUE(std::isnan(objective.normaliser(0, 1)));  // the term is for ditch-15 only
  const double tyre0 = slow0.Get("max_tyre_force");
  // At the initial design each normalised term is exactly 1.
  const optimisers::Evaluation e0 = objective.Evaluate(objective.initial());
  ASSERT_TRUE(e0.ok);
  EXPECT_NEAR(e0.value, 1.0 + 0.5 * 1.0 + 0.5 * 1e-6 * tyre0, 1e-12 * e0.value);
  // Elsewhere, the ratio to the initial value.
  const model::Criteria fast = Direct(0.5, 2.0, 20.0, 5.0);
  const model::Criteria slow = Direct(0.5, 2.0, 15.0, 7.0);
  const optimisers::Evaluation e = objective.Evaluate(std::vector<double>{0.5, 2.0});
  ASSERT_TRUE(e.ok);
  const double expected =
      fast.Get("wk_rms_driver_acceleration") / wk20 +
      0.5 * (slow.Get("wk_rms_driver_acceleration") / slow0.Get("wk_rms_driver_acceleration") +
             1e-6 * slow.Get("max_tyre_force"));
  EXPECT_NEAR(e.value, expected, 1e-12 * expected);
  // Residuals: one per (case, term that applies), squares summing to the objective.
  ASSERT_EQ(objective.n_residuals(), 3u);
  ASSERT_EQ(e.residuals.size(), 3u);
  double sum = 0.0;
  for (double r : e.residuals) sum += r * r;
  EXPECT_NEAR(sum, e.value, 1e-12 * e.value);
}

TEST(StudyObjective, NegativeWeightsHaveNoResiduals) {
  // A study file cannot give one (the reader refuses weights < 0, as it refuses case weights
  // < 0); a Study built in code still gets no residual form, whose squares would lose the sign.
  try {
    Parse(StudyText(kWk + "[[objective]]\ncriterion = \"max_tyre_force\"\nweight = -1e-6\n"));
    ADD_FAILURE() << "a negative objective weight was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "objective[2].weight");
  }
  Study study = Parse(StudyText(kWk + "[[objective]]\ncriterion = \"max_tyre_force\"\n"));
  study.objective[1].weight = -1e-6;
  const StudyObjective objective(std::move(study));
  EXPECT_EQ(objective.n_residuals(), 0u);
  EXPECT_TRUE(objective.Evaluate(objective.initial()).residuals.empty());
}

TEST(StudyObjective, NormalisingAZeroCriterionIsRefused) {
  // On level road before the ditch (the first 3 s) nothing lifts off: the fraction is 0.
  try {
    StudyObjective objective(Parse(StudyText(R"(
[[objective]]
criterion = "tyre_lift_off_fraction"
normalise = true
)",
                                             "window_end_s = 3.0\n")));
    ADD_FAILURE() << "normalised by zero";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "t.toml");
    EXPECT_EQ(e.key(), "objective[1].normalise");
  }
}

TEST(StudyObjective, ConstraintValuesAndNames) {
  const StudyObjective objective(Parse(StudyText(kWk + R"(
[[constraints]]
criterion = "max_tyre_force"
upper = 1.5e5
[[constraints]]
criterion = "max_suspension_compression"
lower = 0.01
upper = 0.2
case = "ditch-15"
)")));
  std::vector<std::string> names;
  for (const auto& c : objective.constraints()) {
    names.push_back(c.name);
    EXPECT_EQ(c.kind, optimisers::ConstraintKind::kInequality);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"ditch-20/max_tyre_force<=150000",
                                             "ditch-15/max_tyre_force<=150000",
                                             "ditch-15/max_suspension_compression<=0.2",
                                             "ditch-15/max_suspension_compression>=0.01"}));
  const optimisers::Evaluation e = objective.Evaluate(std::vector<double>{0.8, 1.2});
  ASSERT_TRUE(e.ok);
  const model::Criteria fast = Direct(0.8, 1.2, 20.0, 5.0);
  const model::Criteria slow = Direct(0.8, 1.2, 15.0, 7.0);
  ASSERT_EQ(e.constraints.size(), 4u);
  EXPECT_NEAR(e.constraints[0], fast.Get("max_tyre_force") / 1.5e5 - 1.0, 1e-12);
  EXPECT_NEAR(e.constraints[1], slow.Get("max_tyre_force") / 1.5e5 - 1.0, 1e-12);
  const double c = slow.Get("max_suspension_compression");
  EXPECT_NEAR(e.constraints[2], c / 0.2 - 1.0, 1e-12);
  EXPECT_NEAR(e.constraints[3], (0.01 - c) / 0.01, 1e-10);
  // The command-line view carries the same numbers by name.
  const StudyEvaluation s = objective.EvaluateStudy(std::vector<double>{0.8, 1.2});
  ASSERT_TRUE(s.ok);
  EXPECT_EQ(s.constraint_names, names);
  EXPECT_EQ(s.constraints, e.constraints);
  EXPECT_EQ(s.objective, e.value);
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_EQ(s.cases[1].name, "ditch-15");
  EXPECT_EQ(s.cases[1].criteria.names, slow.names);
  EXPECT_NEAR(s.cases[1].criteria.Get("max_suspension_compression"), c, 1e-15);
}

TEST(StudyObjective, CriteriaOverTheStudyWindow) {
  const StudyObjective windowed(
      Parse(StudyText(kWk, "window_start_s = 3.0\nwindow_end_s = 4.5\n")));
  const optimisers::Evaluation e = windowed.Evaluate(windowed.initial());
  ASSERT_TRUE(e.ok);
  const double wk20 = Direct(1.0, 1.0, 20.0, 5.0, {3.0, 4.5}).Get("wk_rms_driver_acceleration");
  const double wk15 = Direct(1.0, 1.0, 15.0, 7.0, {3.0, 4.5}).Get("wk_rms_driver_acceleration");
  EXPECT_NEAR(e.value, 2.0 * wk20 + 0.5 * 2.0 * wk15, 1e-12 * e.value);
  // The whole run differs (the level lead-in dilutes the r.m.s.).
  const double whole = Direct(1.0, 1.0, 20.0, 5.0).Get("wk_rms_driver_acceleration");
  EXPECT_GT(wk20, 1.1 * whole);
}

TEST(StudyObjective, InvalidDesignIsAFailedEvaluationAndThePenaltyRunGoesOn) {
  // A damper breakpoint as the variable: below 0 N (pushes with the motion in bump) or above the
  // next point's 5.4 kN (a falling force) the design is invalid.
  std::string text = StudyText(kWk);
  text.replace(text.find("axles[*].damper.bump_scale"), 26, "axles[*].damper.force[5]");
  text.replace(text.find("lower = 0.1"), 11, "lower = -5000");
  text.replace(text.find("upper = 3.0"), 11, "upper = 8000");
  text.replace(text.find("initial = 1.0"), 13, "initial = 2400");
  const StudyObjective objective(Parse(text));
  const optimisers::Evaluation bad = objective.Evaluate(std::vector<double>{-100.0, 1.0});
  EXPECT_FALSE(bad.ok);
  EXPECT_THAT(bad.failure_reason, HasSubstr("invalid design"));
  EXPECT_THAT(bad.failure_reason, HasSubstr("axles[1].damper.force"));
  const StudyEvaluation s = objective.EvaluateStudy(std::vector<double>{6000.0, 1.0});
  EXPECT_FALSE(s.ok);
  EXPECT_THAT(s.failure_reason, HasSubstr("decreases"));
  EXPECT_TRUE(s.cases.empty());

  optimisers::HarnessOptions options;
  options.failure_policy = optimisers::FailurePolicy::kPenalty;
  options.failure_penalty = 1e10;
  options.threads = 1;
  optimisers::Harness harness(objective, options);
  Eigen::VectorXd x(2);
  x << -100.0, 1.0;
  const optimisers::PointValues p_bad = harness.Evaluate(x);
  EXPECT_FALSE(p_bad.ok);
  EXPECT_EQ(p_bad.f, 1e10);
  x << 2400.0, 1.0;
  const optimisers::PointValues p_good = harness.Evaluate(x);
  EXPECT_TRUE(p_good.ok);
  EXPECT_LT(p_good.f, 100.0);
  EXPECT_EQ(harness.n_evaluations(), 2);
  EXPECT_EQ(harness.n_failed_evaluations(), 1);
  ASSERT_EQ(harness.history().rows.size(), 2u);
  EXPECT_THAT(harness.history().rows[0].failure_reason, HasSubstr("axles[1].damper.force"));
  ASSERT_TRUE(harness.has_best());
  EXPECT_EQ(harness.best().index, 1);
}

TEST(StudyObjective, ConcurrentProbesGiveTheSameGradientAsSerialOnes) {
  const StudyObjective objective(Parse(StudyText(kWk)));
  ASSERT_EQ(objective.thread_safety(), optimisers::ThreadSafety::kConcurrent);
  Eigen::VectorXd x(2);
  x << 1.3, 0.9;
  Eigen::VectorXd df[2];
  for (int threads : {1, 2}) {
    optimisers::HarnessOptions options = HarnessOptionsFor(objective.study());
    options.threads = threads;
    optimisers::Harness harness(objective, options);
    optimisers::PointGradients g;
    ASSERT_TRUE(harness.EvaluateWithGradient(x, &g).ok);
    EXPECT_EQ(harness.n_evaluations(), 3);  // forward: the point and one probe per variable
    df[threads - 1] = g.df;
  }
  EXPECT_EQ(df[0], df[1]);  // bit for bit: the evaluations share nothing mutable
  EXPECT_NE(df[0][0], 0.0);
}

// A batch of one, two or three designs past a whole number of lockstep vectors (the first runs
// the scalar loop as a tail, the others a vector of their own; StudyObjective::RunBatch) gives
// each design exactly what it gets alone.
TEST(StudyObjective, ABatchWithATailPastTheLastVectorEqualsEachDesignAlone) {
  const StudyObjective objective(Parse(StudyText(kWk)));
  const std::size_t lanes = model::LockstepLanes();
  for (std::size_t extra : {1u, 2u, 3u}) {
    std::vector<std::vector<double>> xs;
    for (std::size_t k = 0; k < lanes + extra; ++k) {
      xs.push_back({0.6 + 0.05 * static_cast<double>(k), 1.4 - 0.04 * static_cast<double>(k)});
    }
    const std::vector<StudyEvaluation> batch = objective.EvaluateStudies(xs, 1);
    ASSERT_EQ(batch.size(), xs.size());
    for (std::size_t k = 0; k < xs.size(); ++k) {
      SCOPED_TRACE("batch of " + std::to_string(xs.size()) + ", design " + std::to_string(k));
      const StudyEvaluation alone = objective.EvaluateStudy(xs[k]);
      ASSERT_TRUE(alone.ok) << alone.failure_reason;
      ASSERT_TRUE(batch[k].ok) << batch[k].failure_reason;
      EXPECT_EQ(std::memcmp(&batch[k].objective, &alone.objective, sizeof(double)), 0);
      ASSERT_EQ(batch[k].cases.size(), alone.cases.size());
      for (std::size_t i = 0; i < alone.cases.size(); ++i) {
        EXPECT_EQ(batch[k].cases[i].criteria.values, alone.cases[i].criteria.values);
      }
    }
    EXPECT_NE(batch.front().objective, batch.back().objective);
  }
}

// Several designs in lockstep batches, split over 1 to 3 threads, give each design exactly what
// it gets alone (docs/interface.md §9), an invalid design among them included; the simulated time
// is the study's 5 s + 7 s per design that ran, 0 for one that failed before simulating.
TEST(StudyObjective, EvaluateStudiesEqualsEvaluateStudyBitForBit) {
  std::string text = StudyText(kWk);
  text.replace(text.find("axles[*].damper.bump_scale"), 26, "axles[*].damper.force[5]");
  text.replace(text.find("lower = 0.1"), 11, "lower = -5000");
  text.replace(text.find("upper = 3.0"), 11, "upper = 8000");
  text.replace(text.find("initial = 1.0"), 13, "initial = 2400");
  const StudyObjective objective(Parse(text));
  const std::vector<std::vector<double>> xs = {
      {2400.0, 1.0}, {1800.0, 0.6}, {-100.0, 1.0}, {3000.0, 1.7}, {2000.0, 0.3}};
  std::vector<StudyEvaluation> alone;
  for (const auto& x : xs) alone.push_back(objective.EvaluateStudy(x));
  ASSERT_FALSE(alone[2].ok);
  for (int threads : {1, 2, 3}) {
    const std::vector<StudyEvaluation> batch = objective.EvaluateStudies(xs, threads);
    ASSERT_EQ(batch.size(), xs.size());
    for (std::size_t k = 0; k < xs.size(); ++k) {
      SCOPED_TRACE("threads " + std::to_string(threads) + ", design " + std::to_string(k));
      EXPECT_EQ(batch[k].ok, alone[k].ok);
      EXPECT_EQ(batch[k].failure_reason, alone[k].failure_reason);
      EXPECT_EQ(batch[k].simulated_time_s, alone[k].simulated_time_s);
      EXPECT_NEAR(batch[k].simulated_time_s, alone[k].ok ? 12.0 : 0.0, 1e-9);
      if (!alone[k].ok) continue;
      EXPECT_EQ(std::memcmp(&batch[k].objective, &alone[k].objective, sizeof(double)), 0);
      EXPECT_EQ(batch[k].constraints, alone[k].constraints);
      ASSERT_EQ(batch[k].cases.size(), alone[k].cases.size());
      for (std::size_t i = 0; i < alone[k].cases.size(); ++i) {
        EXPECT_EQ(batch[k].cases[i].criteria.names, alone[k].cases[i].criteria.names);
        EXPECT_EQ(batch[k].cases[i].criteria.values, alone[k].cases[i].criteria.values);
      }
    }
  }
  // The designs differ where the variables say.
  EXPECT_NE(alone[0].objective, alone[1].objective);
}

// The harness's batches (docs/interface.md §9) run the study's designs in lockstep: on 1 and 2
// threads every design gets what Objective::Evaluate gives it alone, bit for bit, one history row
// per design in order, each counted; the forward-difference gradient (its probes one batch) is
// the one of probes evaluated one at a time.
TEST(StudyObjective, HarnessBatchesRunInLockstepAndEqualSingleEvaluations) {
  const StudyObjective objective(Parse(StudyText(kWk)));
  std::vector<Eigen::VectorXd> xs;
  for (int i = 0; i < 5; ++i) {
    Eigen::VectorXd x(2);
    x << 0.7 + 0.3 * i, 1.6 - 0.2 * i;
    xs.push_back(x);
  }
  for (int threads : {1, 2}) {
    optimisers::HarnessOptions options;
    options.threads = threads;
    optimisers::Harness harness(objective, options);
    const std::vector<optimisers::PointValues> batch = harness.EvaluateBatch(xs);
    ASSERT_EQ(batch.size(), xs.size());
    EXPECT_EQ(harness.n_evaluations(), 5);
    ASSERT_EQ(harness.history().rows.size(), 5u);
    for (std::size_t k = 0; k < xs.size(); ++k) {
      const std::vector<double> x(xs[k].data(), xs[k].data() + 2);
      const optimisers::Evaluation alone = objective.Evaluate(x);
      ASSERT_TRUE(alone.ok && batch[k].ok) << k;
      EXPECT_EQ(std::memcmp(&batch[k].f, &alone.value, sizeof(double)), 0) << k;
      EXPECT_EQ(harness.history().rows[k].x, x);
      EXPECT_EQ(harness.history().rows[k].criteria, alone.criteria) << k;
    }
  }
  optimisers::HarnessOptions options = HarnessOptionsFor(objective.study());
  options.fd_scheme = optimisers::FiniteDifferenceScheme::kForward;
  options.cache = false;
  optimisers::Harness harness(objective, options);
  optimisers::PointGradients g;
  ASSERT_TRUE(harness.EvaluateWithGradient(xs[1], &g).ok);
  ASSERT_EQ(harness.history().rows.size(), 3u);  // the point, then one probe per variable
  const double f0 = objective.Evaluate(harness.history().rows[0].x).value;
  for (int i = 0; i < 2; ++i) {
    const std::vector<double>& probe = harness.history().rows[1 + i].x;
    const double h = probe[i] - xs[1][i];
    EXPECT_EQ(g.df[i], (objective.Evaluate(probe).value - f0) / h) << i;
  }
}

// The constrained studies encode the trade-off their comments claim: the shipped design is
// feasible, and the softer designs that ride better on the dirt road break the limit there
// (bump-stop contact at 0.30 m compression; tyre deflection beyond the tabulated 0.10 m).
TEST(StudyObjective, ShippedConstrainedStudiesTradeComfortAgainstTheirLimit) {
  struct Case {
    const char* file;
    double soft;  // every variable at this scale
    const char* criterion;
    double limit;
  };
  for (const Case& c : {Case{"springs_all_roads.toml", 0.8, "max_suspension_compression", 0.30},
                        Case{"tyres_all_roads.toml", 0.5, "max_tyre_deflection", 0.10}}) {
    SCOPED_TRACE(c.file);
    const StudyObjective objective(LoadStudy(kSource / "studies" / c.file));
    ASSERT_EQ(objective.constraints().size(), 2u);  // dirt road and paving
    const StudyEvaluation shipped = objective.EvaluateStudy(objective.initial());
    ASSERT_TRUE(shipped.ok) << shipped.failure_reason;
    for (double g : shipped.constraints) EXPECT_LE(g, 0.0);
    const std::vector<double> soft(objective.dimension(), c.soft);
    const StudyEvaluation softer = objective.EvaluateStudy(soft);
    ASSERT_TRUE(softer.ok) << softer.failure_reason;
    const double dirt = softer.cases.at(0).criteria.Get(c.criterion);
    EXPECT_GT(dirt, c.limit);
    EXPECT_NEAR(softer.constraints.at(0), (dirt - c.limit) / c.limit, 1e-12);
    EXPECT_LT(softer.cases.at(0).criteria.Get("wk_rms_driver_acceleration"),
              shipped.cases.at(0).criteria.Get("wk_rms_driver_acceleration"));
  }
}

TEST(StudyObjective, EvaluateStudyFreeFunctionAtTheInitialDesign) {
  const Study study = Parse(StudyText(kWk));
  const StudyEvaluation s = EvaluateStudy(study, study.initial());
  ASSERT_TRUE(s.ok) << s.failure_reason;
  const double wk20 = Direct(1.0, 1.0, 20.0, 5.0).Get("wk_rms_driver_acceleration");
  EXPECT_NEAR(s.cases[0].criteria.Get("wk_rms_driver_acceleration"), wk20, 1e-12 * wk20);
}

// --- Seeds, statistics and instances (docs/interface.md §10) -------------------------------------

// One case on the dirt road (random: seed 1 in its file), 3 s of it at 40 km/h, with `seeds`.
std::string DirtStudy(const std::string& case_extra) {
  return R"(
name = "robust"
vehicle = "../../model/vehicles/apc6x6.toml"
dt = 0.001
[[cases]]
name = "dirt-40"
road = "../../model/roads/dirt_road.toml"
speed_kmh = 40.0
duration_s = 3.0
)" + case_extra +
         R"(
[[variables]]
name = "damper_bump"
target = "axles[*].damper.bump_scale"
lower = 0.1
upper = 3.0
initial = 1.0
[[objective]]
criterion = "wk_rms_driver_acceleration"
[[constraints]]
criterion = "max_suspension_travel"
upper = 0.2
)";
}

// The criteria of the one case at x.
model::Criteria CaseCriteria(const std::string& case_extra, double x, int instance = 1) {
  const StudyObjective objective(ParseStudy(DirtStudy(case_extra), "t.toml", kThesis, instance));
  const StudyEvaluation e = objective.EvaluateStudy(std::vector<double>{x});
  EXPECT_TRUE(e.ok) << e.failure_reason;
  return e.ok ? e.cases.at(0).criteria : model::Criteria{};
}

TEST(StudyObjective, SeedsGiveTheMeanAndTheMeanPlusKStdOfEachSeedEvaluatedAlone) {
  const double x = 1.3;
  std::vector<model::Criteria> alone;
  for (const int seed : {4, 7, 11}) {
    alone.push_back(CaseCriteria("seeds = [" + std::to_string(seed) + "]", x));
  }
  const model::Criteria mean = CaseCriteria("seeds = [4, 7, 11]", x);
  const model::Criteria robust =
      CaseCriteria("seeds = [4, 7, 11]\nstatistic = \"mean_plus_std\"\nk = 1.5", x);
  ASSERT_EQ(mean.names, alone[0].names);
  ASSERT_EQ(robust.names, alone[0].names);
  for (std::size_t j = 0; j < mean.values.size(); ++j) {
    const double a = alone[0].values[j], b = alone[1].values[j], c = alone[2].values[j];
    const double m = (a + b + c) / 3.0;
    const double sd = std::sqrt(((a - m) * (a - m) + (b - m) * (b - m) + (c - m) * (c - m)) / 2.0);
    const double tol = 1e-12 * (std::abs(m) + sd) + 1e-300;
    EXPECT_NEAR(mean.values[j], m, tol) << mean.names[j];
    EXPECT_NEAR(robust.values[j], m + 1.5 * sd, tol) << robust.names[j];
  }
  // The seeds are different roads: the Wk r.m.s. differs between them.
  EXPECT_GT(std::abs(alone[0].Get("wk_rms_driver_acceleration") -
                     alone[1].Get("wk_rms_driver_acceleration")),
            1e-3 * alone[0].Get("wk_rms_driver_acceleration"));
  // The objective and the constraints are taken from the combined criteria.
  const StudyObjective objective(ParseStudy(
      DirtStudy("seeds = [4, 7, 11]\nstatistic = \"mean_plus_std\"\nk = 1.5"), "t.toml", kThesis));
  EXPECT_EQ(objective.n_prepared_roads(), 3u);
  const optimisers::Evaluation e = objective.Evaluate(std::vector<double>{x});
  ASSERT_TRUE(e.ok) << e.failure_reason;
  EXPECT_NEAR(e.value, robust.Get("wk_rms_driver_acceleration"), 1e-12 * e.value);
  const double travel = robust.Get("max_suspension_travel");
  EXPECT_NEAR(e.constraints.at(0), (travel - 0.2) / 0.2, 1e-12);
  // Several designs in lockstep batches: each the same as alone, bit for bit.
  const std::vector<std::vector<double>> xs = {{x}, {0.6}, {2.2}};
  const std::vector<StudyEvaluation> batch = objective.EvaluateStudies(xs, 2);
  ASSERT_EQ(batch.size(), xs.size());
  for (std::size_t k = 0; k < xs.size(); ++k) {
    const StudyEvaluation one = objective.EvaluateStudy(xs[k]);
    ASSERT_TRUE(batch[k].ok && one.ok) << batch[k].failure_reason << one.failure_reason;
    EXPECT_EQ(batch[k].objective, one.objective) << k;
    EXPECT_EQ(batch[k].cases.at(0).criteria.values, one.cases.at(0).criteria.values) << k;
    EXPECT_EQ(batch[k].simulated_time_s, one.simulated_time_s) << k;
  }
  EXPECT_DOUBLE_EQ(batch[0].simulated_time_s, 9.0);  // three realisations of 3 s
}

// The harness's batches (docs/interface.md §9) on a study with seeds and a re-seeded instance: a
// design gets the same f, criteria and constraints, bit for bit, alone, in the scalar loop of a
// batch of two and in lockstep batches of three and five (in another lane each time), on 1 and 2
// threads.
TEST(StudyObjective, ASeededDesignsValueDoesNotDependOnTheBatchItRanIn) {
  const StudyObjective objective(ParseStudy(
      DirtStudy("seeds = [4, 7]\nstatistic = \"mean_plus_std\"\nk = 2"), "t.toml", kThesis, 3));
  const std::vector<double> x = {1.3};
  const optimisers::Evaluation alone = objective.Evaluate(x);
  ASSERT_TRUE(alone.ok) << alone.failure_reason;
  auto point = [](double v) { return Eigen::VectorXd::Constant(1, v); };
  const std::vector<std::vector<Eigen::VectorXd>> batches = {
      {point(1.3), point(0.5)},
      {point(0.5), point(2.0), point(1.3)},
      {point(2.9), point(1.3), point(0.2), point(0.9), point(1.7)},
  };
  for (int threads : {1, 2}) {
    for (const auto& batch : batches) {
      optimisers::HarnessOptions options;
      options.threads = threads;
      options.cache = false;
      optimisers::Harness harness(objective, options);
      const std::vector<optimisers::PointValues> values = harness.EvaluateBatch(batch);
      ASSERT_EQ(values.size(), batch.size());
      for (std::size_t k = 0; k < batch.size(); ++k) {
        ASSERT_TRUE(values[k].ok) << k;
        if (batch[k][0] != x[0]) continue;
        EXPECT_EQ(std::memcmp(&values[k].f, &alone.value, sizeof(double)), 0)
            << batch.size() << " designs, " << threads << " threads";
        EXPECT_EQ(harness.history().rows[k].criteria, alone.criteria);
        ASSERT_EQ(values[k].g.size(), 1);
        EXPECT_EQ(values[k].g(0), alone.constraints.at(0));
      }
    }
  }
  // Instance 3 is not instance 1: the batch ran the re-seeded roads.
  const StudyObjective first(ParseStudy(
      DirtStudy("seeds = [4, 7]\nstatistic = \"mean_plus_std\"\nk = 2"), "t.toml", kThesis));
  EXPECT_NE(first.Evaluate(x).value, alone.value);
}

TEST(StudyObjective, TheFilesOwnSeedIsSeedsOneAndInstanceOne) {
  const double x = 0.8;
  const model::Criteria plain = CaseCriteria("", x);
  const model::Criteria one = CaseCriteria("seeds = [1]", x);  // dirt_road.toml has seed = 1
  EXPECT_EQ(plain.values, one.values);
  EXPECT_EQ(CaseCriteria("", x, 1).values, plain.values);
  // Instance 2 re-seeds the road: the same as naming its derived seed, and another road.
  const model::Criteria second = CaseCriteria("", x, 2);
  EXPECT_EQ(second.values,
            CaseCriteria("seeds = [" + std::to_string(InstanceSeed(2, 1)) + "]", x).values);
  EXPECT_NE(second.Get("wk_rms_driver_acceleration"), plain.Get("wk_rms_driver_acceleration"));
  // With seeds, an instance re-seeds each of them.
  const model::Criteria both = CaseCriteria("seeds = [1, 5]", x, 3);
  const model::Criteria derived = CaseCriteria("seeds = [" + std::to_string(InstanceSeed(3, 1)) +
                                                   ", " + std::to_string(InstanceSeed(3, 5)) + "]",
                                               x);
  EXPECT_EQ(both.values, derived.values);
}

TEST(StudyObjective, InstancesLeaveRoadsThatAreNotRandomAlone) {
  // The ditch takes no seed: instance 5 runs the same road.
  const Study shipped = Parse(StudyText(kWk));
  const Study fifth = ParseStudy(StudyText(kWk), "t.toml", kThesis, 5);
  EXPECT_EQ(fifth.instance, 5);
  ASSERT_EQ(fifth.roads.size(), 1u);
  EXPECT_EQ(fifth.roads[0].heights_m(), shipped.roads[0].heights_m());
}

TEST(InstanceSeed, IsTheSeedForInstanceOneAndDistinctBelow2To63Otherwise) {
  EXPECT_EQ(InstanceSeed(1, 7), 7u);
  std::set<std::uint64_t> seen;
  for (int k = 2; k <= 50; ++k) {
    for (const std::uint64_t seed : {0ULL, 1ULL, 2ULL, 12345ULL}) {
      const std::uint64_t s = InstanceSeed(k, seed);
      EXPECT_LT(s, 1ULL << 63);
      EXPECT_TRUE(seen.insert(s).second) << "k " << k << " seed " << seed;
    }
  }
}

}  // namespace
}  // namespace vsopt::studies
