// The shipped hard studies (studies/hard/, issue "problems that tell optimisers apart"): each
// loads, every point of its box is a valid design, it evaluates at its initial design, and what its
// header says about it holds (variable counts, the thesis example's gain, the mission profile).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <string>

#include "studies/design_rules.hpp"
#include "studies/study.hpp"
#include "studies/study_objective.hpp"
#include "studies/suite.hpp"

namespace vsopt::studies {
namespace {

const std::filesystem::path kSource(VSOPT_SOURCE_DIR);
const std::filesystem::path kHard = kSource / "studies" / "hard";

// Every study of studies/hard/ and its number of variables (the sizes: damper shapes about
// 36, spring and bump-stop shapes 20-30, the whole suspension 60-80).
const std::map<std::string, std::size_t> kHardStudies = {
    {"damper_shapes", 36},
    {"spring_bump_stop_shapes", 27},
    {"whole_suspension", 72},
    {"thesis_ch4_damper", 2},
    {"thesis_ch4_damper_tyre_force", 2},
    {"robust_damper", 6},
    {"mission_apc6x6", 9},
    {"mission_truck8x8", 12},
};

Study Load(const std::string& name) { return LoadStudy(kHard / (name + ".toml")); }

TEST(HardStudies, EveryFileIsListedHereAndLoadsWithItsNumberOfVariables) {
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kHard)) {
    if (entry.path().extension() != ".toml") continue;
    ++files;
    const std::string name = entry.path().stem().string();
    ASSERT_TRUE(kHardStudies.contains(name)) << name << " is not in kHardStudies";
    const Study s = LoadStudy(entry.path());
    EXPECT_EQ(s.variables.size(), kHardStudies.at(name)) << name;
    EXPECT_FALSE(s.description.empty()) << name;
  }
  EXPECT_EQ(files, kHardStudies.size());
}

// Random points of each box (uniform in every variable, and its corners): never an invalid design,
// so no evaluation of an optimiser is wasted on one.
TEST(HardStudies, EveryPointOfEveryBoxIsAValidDesign) {
  std::mt19937_64 random(29);
  for (const auto& [name, n] : kHardStudies) {
    const Study s = Load(name);
    std::vector<Target> targets;
    for (const auto& v : s.variables) targets.push_back(v.target);
    for (int trial = 0; trial < 100; ++trial) {
      std::vector<double> x;
      for (const auto& v : s.variables) {
        const double lo = v.variable.lower, hi = v.variable.upper;
        if (trial == 0)
          x.push_back(lo);
        else if (trial == 1)
          x.push_back(hi);
        else
          x.push_back(std::uniform_real_distribution<double>(lo, hi)(random));
      }
      const model::Vehicle vehicle = ApplyTargets(s.vehicle, targets, x);
      const auto why = DesignProblem(vehicle);
      EXPECT_FALSE(why.has_value()) << name << " trial " << trial << ": " << why.value_or("");
    }
  }
}

// One evaluation at the initial design of each (a few seconds of simulation in all).
class HardStudyEvaluates : public ::testing::TestWithParam<std::string> {};

TEST_P(HardStudyEvaluates, AtItsInitialDesign) {
  const StudyObjective objective(Load(GetParam()));
  const optimisers::Evaluation e = objective.Evaluate(objective.initial());
  ASSERT_TRUE(e.ok) << e.failure_reason;
  EXPECT_TRUE(std::isfinite(e.value));
  EXPECT_GT(e.value, 0.0);
  for (double c : e.constraints) EXPECT_TRUE(std::isfinite(c));
}

INSTANTIATE_TEST_SUITE_P(Shipped, HardStudyEvaluates,
                         ::testing::Values("damper_shapes", "spring_bump_stop_shapes",
                                           "whole_suspension", "thesis_ch4_damper",
                                           "thesis_ch4_damper_tyre_force", "robust_damper",
                                           "mission_apc6x6", "mission_truck8x8"));

// The six-segment apc6x6 is the apc6x6 (its new points lie on the shipped damper curve), and slopes
// set to their shipped values rebuild every curve: the shape studies start at the shipped vehicle,
// so their initial criteria are those of the thesis's all-roads study at (1, 1).
TEST(HardStudies, ShapeStudiesStartAtTheShippedVehicle) {
  const StudyObjective reference(LoadStudy(kSource / "studies/thesis/damper_all_roads.toml"));
  const StudyEvaluation r = reference.EvaluateStudy(reference.initial());
  ASSERT_TRUE(r.ok) << r.failure_reason;
  for (const char* name : {"damper_shapes", "spring_bump_stop_shapes", "whole_suspension"}) {
    const StudyObjective objective(Load(name));
    const StudyEvaluation e = objective.EvaluateStudy(objective.initial());
    ASSERT_TRUE(e.ok) << name << ": " << e.failure_reason;
    ASSERT_EQ(e.cases.size(), r.cases.size()) << name;
    for (std::size_t i = 0; i < e.cases.size(); ++i) {
      EXPECT_EQ(e.cases[i].name, r.cases[i].name);
      for (const char* criterion :
           {"wk_rms_driver_acceleration", "max_tyre_force", "max_suspension_compression"}) {
        const double want = r.cases[i].criteria.Get(criterion);
        EXPECT_NEAR(e.cases[i].criteria.Get(criterion), want, 1e-9 * std::abs(want))
            << name << " " << e.cases[i].name << " " << criterion;
      }
    }
    EXPECT_NEAR(e.objective, 3.0, 1e-9) << name;  // three cases, each normalised to 1
  }
}

// The chapter-4 example: from the poorly tuned (3, 3) the box holds the thesis's size of gain (24.4
// % on one road): the dirt-road optimum of the thesis study, (2.31, 0.52), is at least 24 % better.
TEST(HardStudies, ThesisExampleGainsWhatTheThesisGained) {
  const StudyObjective objective(Load("thesis_ch4_damper"));
  EXPECT_EQ(objective.initial(), (std::vector<double>{3.0, 3.0}));
  const optimisers::Evaluation start = objective.Evaluate(objective.initial());
  const optimisers::Evaluation best = objective.Evaluate(std::vector<double>{2.31, 0.52});
  ASSERT_TRUE(start.ok && best.ok);
  const double gain = 1.0 - best.value / start.value;
  EXPECT_GT(gain, 0.24);
  EXPECT_LT(gain, 0.26);
}

// The mission profiles: at least 20 road x speed cases whose weights (shares of distance) sum to
// 1, for two vehicles, every case normalised so that the shipped design scores 1.
TEST(HardStudies, MissionProfilesWeighAtLeastTwentyCasesByTheirShareOfDistance) {
  std::set<std::string> vehicles;
  for (const char* name : {"mission_apc6x6", "mission_truck8x8"}) {
    const Study s = Load(name);
    EXPECT_GE(s.cases.size(), 20u) << name;
    double sum = 0.0;
    std::set<std::pair<std::size_t, double>> road_speed;
    for (const auto& c : s.cases) {
      sum += c.weight;
      EXPECT_TRUE(road_speed.emplace(c.road_indices.at(0), c.speed_kmh).second) << c.name;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12) << name;
    ASSERT_EQ(s.objective.size(), 1u);
    EXPECT_TRUE(s.objective[0].normalise);
    vehicles.insert(s.vehicle.name);
  }
  EXPECT_EQ(vehicles.size(), 2u);
}

// The robust study takes every case over five seeds as mean + 1 std.
TEST(HardStudies, RobustStudyTakesMeanPlusStdOverFiveSeeds) {
  const Study s = Load("robust_damper");
  for (const auto& c : s.cases) {
    EXPECT_EQ(c.seeds.size(), 5u) << c.name;
    EXPECT_EQ(c.statistic, CaseStatistic::kMeanPlusStd) << c.name;
    EXPECT_DOUBLE_EQ(c.k, 1.0);
  }
  EXPECT_EQ(s.roads.size(), 10u);
}

// The hard suite and its CI subset plan: every study with every instance loads (LoadSuite reads
// them all), and the subset stays small.
TEST(HardStudies, HardSuitesPlan) {
  const Suite hard = LoadSuite(kSource / "bench/suites/hard.toml");
  EXPECT_GE(hard.instances.size(), 2u);
  std::set<int> instances;
  for (const SuiteTask& t : hard.tasks) instances.insert(t.instance);
  EXPECT_EQ(instances.size(), hard.instances.size());
  const Suite quick = LoadSuite(kSource / "bench/suites/hard_ci.toml");
  EXPECT_LE(quick.tasks.size(), 8u);
}

}  // namespace
}  // namespace vsopt::studies
