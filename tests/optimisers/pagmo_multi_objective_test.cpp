// The multi-objective pagmo: methods (nsga2, moead, nspso, maco) on zdt1-3 (docs/test_problems.md):
// the hypervolume of each run's front (Summary::front, from (1.1, 1.1)) within a stated fraction
// of the known front's at a stated budget, seeded and deterministic for a seed, the harness's
// count against pagmo's own; the fronts' non-dominated sets and hypervolumes against a direct
// computation; single-objective methods refused on several objectives unless scalarised.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/maco.hpp>
#include <pagmo/algorithms/moead.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/algorithms/nspso.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include "optimisers/front.hpp"
#include "optimisers/pagmo/pagmo_optimiser.hpp"
#include "optimisers/registry.hpp"
#include "tests/optimisers/library_test_support.hpp"

namespace vsopt::optimisers {
namespace {

using problems::MakeProblem;
using testing::OptionsWithBudget;
using testing::RecordingObserver;

// The area a 2-objective point set dominates up to `r`, by sweeping the points sorted by f1
// (the staircase), independently of front.cpp and pagmo.
double StaircaseArea(std::vector<std::vector<double>> p, const std::vector<double>& r) {
  std::sort(p.begin(), p.end());
  // Each point lower than every point to its left adds the strip from it to r[0], between its f2
  // and the lowest f2 so far.
  double area = 0.0, ceiling = r[1];
  for (const std::vector<double>& q : p) {
    if (q[0] >= r[0] || q[1] >= ceiling) continue;
    area += (r[0] - q[0]) * (ceiling - q[1]);
    ceiling = q[1];
  }
  return area;
}

TEST(Front, NonDominatedAndHypervolumeOnAHandMadeSet) {
  const std::vector<std::vector<double>> f = {{1, 5}, {2, 3},   {2, 4},   {3, 3}, {4, 1},
                                              {2, 3}, {5, 0.5}, {0.5, 6}, {6, 6}};
  const std::vector<std::size_t> kept = NonDominated(f);
  // (2,4), (3,3) and (6,6) are dominated, the second (2,3) repeats the first.
  EXPECT_EQ(kept, (std::vector<std::size_t>{7, 0, 1, 4, 6}));
  const std::vector<double> r = {5.5, 5.5};
  // (0.5,6) is not below the reference: left out. By hand: [1,2] x 0.5 + [2,4] x 2.5 +
  // [4,5] x 4.5 + [5,5.5] x 5 = 0.5 + 5 + 4.5 + 2.5.
  EXPECT_DOUBLE_EQ(Hypervolume(f, r), 12.5);
  EXPECT_DOUBLE_EQ(StaircaseArea(f, r), 12.5);
  EXPECT_EQ(Hypervolume(std::vector<std::vector<double>>{{6, 6}}, r), 0.0);
}

struct MoCase {
  std::string optimiser;
  std::string problem;
  long budget;
  double min_ratio;                   // the front's hypervolume over the known front's, at least
  std::string expected_failure = {};  // checked still to fail, with its reason
};

void PrintTo(const MoCase& k, std::ostream* os) {
  *os << k.optimiser << " on " << k.problem << ", budget " << k.budget;
}

std::string MoName(const ::testing::TestParamInfo<MoCase>& p) {
  std::string s = p.param.optimiser.substr(6) + "_" + p.param.problem;
  return s;
}

// Each method with pagmo's defaults, population 100, seed 1, at 25000 evaluations (Deb et al.
// 2002 ran NSGA-II on ZDT for 250 generations of 100); the comment is the ratio it reached
// (optimisers/pagmo/README.md), each bound a few hundredths below. Known failures are listed with
// their reason and checked still to fail.
std::vector<MoCase> MoCases() {
  constexpr long kBudget = 25000;
  return {
      {"pagmo:nsga2", "zdt1", kBudget, 0.98},  // 0.9967
      {"pagmo:nsga2", "zdt2", kBudget, 0.98},  // 0.9932
      {"pagmo:nsga2", "zdt3", kBudget, 0.98},  // 0.9982
      {"pagmo:moead", "zdt1", kBudget, 0.95},  // 0.9761
      {"pagmo:moead", "zdt2", kBudget, 0.90},  // 0.9379
      {"pagmo:moead", "zdt3", kBudget, 0.90},  // 0.9303
      {"pagmo:nspso", "zdt1", kBudget, 0.98},  // 0.9956
      {"pagmo:nspso", "zdt2", kBudget, 0.98},  // 0.9973
      {"pagmo:nspso", "zdt3", kBudget, 0.98},  // 0.9979
      {"pagmo:maco", "zdt1", kBudget, 0.65},   // 0.7113
      {"pagmo:maco", "zdt2", kBudget, 0.5,
       "its archive collapses onto the f1 = 0 end of the concave front (6 points, hypervolume 0)"},
      {"pagmo:maco", "zdt3", kBudget, 0.70},  // 0.7892
  };
}

class PagmoFront : public ::testing::TestWithParam<MoCase> {};

TEST_P(PagmoFront, HypervolumeWithinTheStatedFractionOfTheKnownFront) {
  const MoCase& k = GetParam();
  const std::unique_ptr<Objective> problem = MakeProblem(k.problem);
  Harness harness(*problem, OptionsWithBudget(k.budget));
  const Summary s = MakeOptimiser(k.optimiser)->Minimise(harness, 1);
  ASSERT_EQ(s.status, Termination::kMaxEvaluations) << s.message;
  const KnownFront known = *problem->known_front();
  ASSERT_EQ(s.front.reference_point, known.reference_point);
  ASSERT_FALSE(s.front.empty());
  // The front: non-dominated, feasible, each point a history row's objectives at its x.
  for (std::size_t i = 0; i < s.front.f.size(); ++i) {
    const HistoryRow& row = s.history.rows.at(static_cast<std::size_t>(s.front.rows[i]));
    EXPECT_EQ(row.objectives, s.front.f[i]);
    EXPECT_EQ(row.x, s.front.x[i]);
    for (std::size_t j = 0; j < s.front.f.size(); ++j) {
      const bool dominated = s.front.f[j][0] <= s.front.f[i][0] &&
                             s.front.f[j][1] <= s.front.f[i][1] && s.front.f[j] != s.front.f[i];
      ASSERT_FALSE(dominated) << "point " << i << " dominated by " << j;
    }
  }
  // No evaluated point is outside the front and undominated by it.
  for (const HistoryRow& row : s.history.rows) {
    bool covered = false;
    for (const auto& p : s.front.f) {
      covered = covered || (p[0] <= row.objectives[0] && p[1] <= row.objectives[1]);
    }
    ASSERT_TRUE(covered) << "row " << row.index;
  }
  EXPECT_NEAR(s.front.hypervolume, StaircaseArea(s.front.f, known.reference_point), 1e-12);
  const double ratio = s.front.hypervolume / known.hypervolume;
  std::printf("[pagmo-front] %-12s %s budget %ld: hypervolume %.6f of %.6f (%.4f), %zu points\n",
              k.optimiser.c_str(), k.problem.c_str(), k.budget, s.front.hypervolume,
              known.hypervolume, ratio, s.front.f.size());
  EXPECT_LE(ratio, 1.0 + 1e-9);
  if (!k.expected_failure.empty()) {
    EXPECT_LT(ratio, k.min_ratio) << "an expected failure now passes: update the table";
    GTEST_SKIP() << "expected failure: " << k.expected_failure;
  }
  EXPECT_GE(ratio, k.min_ratio);
}

INSTANTIATE_TEST_SUITE_P(Pagmo, PagmoFront, ::testing::ValuesIn(MoCases()), MoName);

class EveryMultiObjectiveMethod : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryMultiObjectiveMethod, CountsAsPagmoAndTheSameSeedGivesTheSameHistory) {
  const std::unique_ptr<Objective> problem = MakeProblem("zdt1");
  {
    auto optimiser = std::make_unique<PagmoOptimiser>(GetParam().substr(6));
    optimiser->SetOption("generations", "5");
    problems::CallRecord record;  // zdt1's own count
    const std::unique_ptr<Objective> counted = MakeProblem("zdt1", {.record = &record});
    RecordingObserver recorder;
    HarnessOptions options = OptionsWithBudget(100000);
    options.cache = false;
    Harness harness(*counted, options);
    harness.AddObserver(recorder);
    const Summary s = optimiser->Minimise(harness, 11);
    ASSERT_EQ(s.status, Termination::kMaxIterations) << s.message;
    EXPECT_EQ(harness.n_evaluations(), optimiser->pagmo_fevals() + 1);
    EXPECT_EQ(record.evaluations.load(), harness.n_evaluations());
    EXPECT_EQ(recorder.calls(), harness.n_evaluations());
    EXPECT_EQ(harness.n_evaluations(), 1 + 100 + 5 * 100);  // x0, the population, 5 generations
    EXPECT_EQ(recorder.MaxBoundViolation(), 0.0);
  }
  auto run = [&](std::uint64_t seed) {
    Harness harness(*problem, OptionsWithBudget(800));
    return MakeOptimiser(GetParam())->Minimise(harness, seed);
  };
  const Summary a = run(5), b = run(5), c = run(6);
  ASSERT_EQ(a.history.rows.size(), b.history.rows.size());
  for (std::size_t i = 0; i < a.history.rows.size(); ++i) {
    ASSERT_EQ(a.history.rows[i].x, b.history.rows[i].x) << "row " << i;
    ASSERT_EQ(a.history.rows[i].objectives, b.history.rows[i].objectives) << "row " << i;
  }
  EXPECT_EQ(a.front.f, b.front.f);
  EXPECT_EQ(a.front.hypervolume, b.front.hypervolume);
  bool differs = false;
  for (std::size_t i = 0; !differs && i < std::min(a.history.rows.size(), c.history.rows.size());
       ++i) {
    differs = a.history.rows[i].x != c.history.rows[i].x;
  }
  EXPECT_TRUE(differs);
  // One pagmo run under the strict budget: stopped exactly there.
  EXPECT_EQ(a.status, Termination::kMaxEvaluations);
  EXPECT_EQ(a.n_evaluations, 800);
  EXPECT_EQ(a.budget_overshoot, 0);
}

INSTANTIATE_TEST_SUITE_P(Pagmo, EveryMultiObjectiveMethod,
                         ::testing::Values("pagmo:nsga2", "pagmo:moead", "pagmo:nspso",
                                           "pagmo:maco"),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           return p.param.substr(6);
                         });

// A pagmo user-defined problem over an Objective's objectives that records every x it is given.
struct RecordedUdp {
  const Objective* objective = nullptr;
  std::shared_ptr<std::vector<std::vector<double>>> seen;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    seen->push_back(x);
    return objective->Evaluate(x).objectives;
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(objective->dimension(), 0.0),
            pagmo::vector_double(objective->dimension(), 1.0)};
  }
  pagmo::vector_double::size_type get_nobj() const { return 2; }
};

pagmo::algorithm PlainPagmo(const std::string& name, unsigned generations, unsigned seed) {
  if (name == "pagmo:nsga2")
    return pagmo::algorithm(pagmo::nsga2(generations, 0.95, 10., 0.01, 50., seed));
  // pagmo's defaults but evalstop (off in the adapter, as gaco's).
  if (name == "pagmo:moead") {
    return pagmo::algorithm(
        pagmo::moead(generations, "grid", "tchebycheff", 20u, 1.0, 0.5, 20., 0.9, 2u, true, seed));
  }
  if (name == "pagmo:nspso") {
    return pagmo::algorithm(
        pagmo::nspso(generations, 0.6, 2.0, 2.0, 1.0, 0.5, 60u, "crowding distance", false, seed));
  }
  return pagmo::algorithm(pagmo::maco(generations, 63u, 1.0, 1u, 7u,
                                      std::numeric_limits<unsigned>::max(), 0., false, seed));
}

// The adapter runs each multi-objective method as one pagmo evolve (the strict budget stops it):
// the same run as a plain pagmo evolve of as many generations from the same first population with
// the same seeds, every x evaluated in the same order, the populations evaluated as batches
// (member_bfe) or one by one (plain).
TEST_P(EveryMultiObjectiveMethod, OneEvolvePerGenerationIsOnePlainPagmoRun) {
  constexpr unsigned kGenerations = 6;
  constexpr std::uint64_t kSeed = 3;
  const std::unique_ptr<Objective> problem = MakeProblem("zdt1");
  HarnessOptions options;
  options.cache = false;  // every x pagmo asks for is a history row
  options.threads = 1;
  Harness harness(*problem, options);
  auto optimiser = MakeOptimiser(GetParam());
  optimiser->SetOption("generations", std::to_string(kGenerations));
  const Summary s = optimiser->Minimise(harness, kSeed);
  ASSERT_EQ(s.status, Termination::kMaxIterations) << s.message;

  auto seen = std::make_shared<std::vector<std::vector<double>>>();
  pagmo::population pop(pagmo::problem(RecordedUdp{problem.get(), seen}), 0u,
                        PagmoOptimiser::PopulationSeed(kSeed));
  std::vector<pagmo::vector_double> xs = {std::vector<double>(30, 0.5)};  // the start point
  for (int i = 1; i < 100; ++i) xs.push_back(pop.random_decision_vector());
  for (const auto& x : xs) pop.push_back(x);  // evaluated one by one through the udp
  PlainPagmo(GetParam(), kGenerations, PagmoOptimiser::AlgorithmSeed(kSeed)).evolve(pop);

  // Ours begins with the start point that Minimise evaluates before the method.
  const std::vector<HistoryRow>& ours = s.history.rows;
  ASSERT_EQ(ours.size(), seen->size() + 1);
  for (std::size_t i = 0; i < seen->size(); ++i) {
    ASSERT_EQ(ours[i + 1].x, (*seen)[i]) << "evaluation " << i << " of " << seen->size();
  }
}

TEST(MultiObjective, SingleObjectiveMethodsAreRefusedUnlessScalarised) {
  const std::unique_ptr<Objective> zdt1 = MakeProblem("zdt1");
  for (const char* name : {"lfopc", "dynamic-q", "nlopt:LN_BOBYQA", "pagmo:de"}) {
    Harness harness(*zdt1, OptionsWithBudget(100));
    const Summary s = MakeOptimiser(name)->Minimise(harness, 1);
    EXPECT_EQ(s.status, Termination::kRefused) << name;
    EXPECT_NE(s.message.find("scalarisation = \"weighted_sum\""), std::string::npos) << s.message;
    EXPECT_NE(s.message.find("2 (f1, f2)"), std::string::npos) << s.message;
    EXPECT_EQ(s.n_evaluations, 0);
  }
  const std::unique_ptr<Objective> hs038 = MakeProblem("hs038");
  Harness h(*hs038, OptionsWithBudget(100));
  const Summary s = MakeOptimiser("pagmo:nsga2")->Minimise(h, 1);
  EXPECT_EQ(s.status, Termination::kRefused);
  EXPECT_NE(s.message.find("one objective"), std::string::npos) << s.message;
  EXPECT_NE(MakeOptimiser("pagmo:nsga2")->Options().size(), 0u);
  EXPECT_TRUE(MakeOptimiser("pagmo:maco")->capabilities().multi_objective);
  // A study's weights are for single-objective methods only.
  HarnessOptions weighted;
  weighted.weights = {0.5, 0.5};
  EXPECT_TRUE(
      ScalarisedFor(MakeOptimiser("pagmo:nsga2")->capabilities(), weighted).weights.empty());
  EXPECT_EQ(ScalarisedFor(MakeOptimiser("lfopc")->capabilities(), weighted).weights,
            weighted.weights);
  EXPECT_FALSE(MakeOptimiser("pagmo:gaco")->capabilities().multi_objective);
}

// Three objectives on two variables in [0, 1]: x1, x2 and 2 - x1 - x2 (every design is on the
// front), enough to see MOEA/D's grid weights: one per point of a simplex lattice of H divisions,
// C(H + 2, 2) for three objectives: 91 (H = 12) and 105 (H = 13) bracket the default 100.
class ThreeObjectives final : public Objective {
 public:
  std::string name() const override { return "three"; }
  const std::vector<Variable>& variables() const override { return variables_; }
  const std::vector<std::string>& objective_names() const override { return names_; }

 protected:
  Evaluation DoEvaluate(std::span<const double> x) const override {
    Evaluation e;
    e.objectives = {x[0], x[1], 2.0 - x[0] - x[1]};
    e.value = e.objectives[0];
    return e;
  }

 private:
  std::vector<Variable> variables_{{"x1", 0.0, 1.0, 0.5}, {"x2", 0.0, 1.0, 0.5}};
  std::vector<std::string> names_{"a", "b", "c"};
};

TEST(MultiObjective, MoeadGridWeightsNeedALatticePopulationWithThreeObjectives) {
  const ThreeObjectives three;
  // By default the smallest lattice of at least 100 individuals: 105 (H = 13).
  {
    Harness harness(three, OptionsWithBudget(315));
    const Summary s = MakeOptimiser("pagmo:moead")->Minimise(harness, 1);
    EXPECT_EQ(s.status, Termination::kMaxEvaluations) << s.message;
    EXPECT_EQ(s.n_evaluations, 315);
    EXPECT_FALSE(s.front.empty());
  }
  // A population set off the lattice is refused with the sizes that would do.
  auto moead = MakeOptimiser("pagmo:moead");
  moead->SetOption("population", "100");
  Harness harness(three, OptionsWithBudget(300));
  const Summary refused = moead->Minimise(harness, 1);
  EXPECT_EQ(refused.status, Termination::kRefused);
  EXPECT_NE(refused.message.find("91 or 105"), std::string::npos) << refused.message;
  EXPECT_NE(refused.message.find("pagmo.population=105"), std::string::npos) << refused.message;
  EXPECT_EQ(refused.n_evaluations, 0);
  for (const char* fix : {"population=91", "weight_generation=low_discrepancy"}) {
    auto fixed = MakeOptimiser("pagmo:moead");
    fixed->SetOption("population", "100");
    const std::string setting(fix);
    fixed->SetOption(setting.substr(0, setting.find('=')), setting.substr(setting.find('=') + 1));
    Harness h(three, OptionsWithBudget(300));
    const Summary s = fixed->Minimise(h, 1);
    EXPECT_EQ(s.status, Termination::kMaxEvaluations) << fix << ": " << s.message;
    EXPECT_EQ(s.n_evaluations, 300) << fix;
    EXPECT_FALSE(s.front.empty()) << fix;
  }
}

// Weighted 0.5/0.5 the zdt1 objective is f1/2 + g(1 - sqrt(f1/g))/2, least at g = 1 (x2.. = 0)
// and f1 = 1/4: 0.5 * (0.25 + 0.5) = 0.375. BOBYQA gets there; the run is still multi-objective:
// every objective recorded, a front, a hypervolume.
TEST(MultiObjective, WeightedSumLetsASingleObjectiveMethodRun) {
  const std::unique_ptr<Objective> zdt1 = MakeProblem("zdt1");
  auto options = [](std::vector<double> weights) {
    HarnessOptions o = OptionsWithBudget(20000);
    o.weights = std::move(weights);
    return o;
  };
  EXPECT_THROW(Harness(*zdt1, options({1.0})), std::invalid_argument);
  EXPECT_THROW(Harness(*zdt1, options({-1.0, 1.0})), std::invalid_argument);
  EXPECT_THROW(Harness(*zdt1, options({0.0, 0.0})), std::invalid_argument);
  EXPECT_THROW(Harness(*MakeProblem("hs038"), options({1.0})), std::invalid_argument);

  Harness harness(*zdt1, options({0.5, 0.5}));
  std::vector<double> x(30, 0.0);
  x[0] = 0.25;
  const PointValues v = harness.Evaluate(Eigen::Map<const Eigen::VectorXd>(x.data(), 30));
  EXPECT_EQ(v.f, 0.5 * 0.25 + 0.5 * 0.5);
  EXPECT_EQ(v.objectives(0), 0.25);
  EXPECT_EQ(v.objectives(1), 0.5);
  EXPECT_EQ(harness.history().rows[0].f, v.f);
  EXPECT_EQ(harness.history().rows[0].objectives, (std::vector<double>{0.25, 0.5}));

  const Summary s = MakeOptimiser("nlopt:LN_BOBYQA")->Minimise(harness, 1);
  ASSERT_NE(s.status, Termination::kRefused) << s.message;
  EXPECT_NEAR(s.f_best, 0.375, 1e-4) << s.message;
  EXPECT_EQ(s.weights, (std::vector<double>{0.5, 0.5}));
  EXPECT_EQ(s.objective_names, (std::vector<std::string>{"f1", "f2"}));
  ASSERT_FALSE(s.front.empty());
  EXPECT_GT(s.front.hypervolume, 0.0);
  EXPECT_EQ(s.front.reference_point, (std::vector<double>{1.1, 1.1}));
}

}  // namespace
}  // namespace vsopt::optimisers
