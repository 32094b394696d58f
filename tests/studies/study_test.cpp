// The study-file reader: what it accepts, and one test per kind of bad input, each asserting the
// file and the key the error names.
#include "studies/study.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace vsopt::studies {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path kThesis = std::filesystem::path(VSOPT_SOURCE_DIR) / "studies/thesis";
constexpr const char* kFile = "test_study.toml";

// A small valid study; the tests below edit one thing each.
const std::string kHeader = R"(
name = "test"
vehicle = "../../model/vehicles/apc6x6.toml"
dt = 0.001
)";
const std::string kCase = R"(
[[cases]]
name = "ditch-20"
road = "../../model/roads/ditch_bump.toml"
speed_kmh = 20.0
weight = 1.0
)";
const std::string kVariable = R"(
[[variables]]
name = "damper_bump"
target = "axles[*].damper.bump_scale"
lower = 0.1
upper = 3.0
initial = 1.0
)";
const std::string kObjective = R"(
[[objective]]
criterion = "wk_rms_driver_acceleration"
weight = 1.0
)";

Study Parse(const std::string& text) { return ParseStudy(text, kFile, kThesis); }

// Parsing `text` throws an InputError naming `file` and `key`; returns its reason.
std::string ErrorOf(const std::string& text, const std::string& key,
                    const std::string& file = kFile) {
  try {
    Parse(text);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    return e.reason();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

TEST(StudyFile, ReadsTheInterfaceExampleAndOptionalKeys) {
  const Study s = Parse(kHeader + R"(
description = "a test"
[criteria]
window_start_s = 0.5
[gradient]
scheme = "central"
step = 0.02
)" + kCase + R"(
[[cases]]
name = "ditch-10"
road = "../../model/roads/ditch_bump.toml"
speed_kmh = 10
window_end_s = 4.0
duration_s = 5.0
)" + kVariable + R"(
[[variables]]
name = "spring"
target = "axles[2].spring.scale"
lower = 0.5
upper = 2.0
initial = 1.0
fd_step = 0.005
)" + kObjective + R"(
[[objective]]
criterion = "vdv_driver"
weight = 0.5
case = "ditch-10"
normalise = true
[[constraints]]
criterion = "max_tyre_force"
upper = 1.5e5
[[constraints]]
criterion = "tyre_lift_off_fraction"
upper = 0.1
lower = 0.0
case = "ditch-20"
)");
  EXPECT_EQ(s.name, "test");
  EXPECT_EQ(s.description, "a test");
  EXPECT_EQ(s.file, kFile);
  EXPECT_EQ(s.vehicle.axles.size(), 3u);
  EXPECT_DOUBLE_EQ(s.dt_s, 0.001);
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_EQ(s.cases[0].name, "ditch-20");
  EXPECT_DOUBLE_EQ(s.cases[0].window.start_s, 0.5);  // from [criteria]
  EXPECT_TRUE(std::isinf(s.cases[0].window.end_s));
  EXPECT_DOUBLE_EQ(s.cases[1].speed_kmh, 10.0);  // an integer is accepted as a number
  EXPECT_DOUBLE_EQ(s.cases[1].weight, 1.0);      // default
  EXPECT_DOUBLE_EQ(s.cases[1].window.start_s, 0.5);
  EXPECT_DOUBLE_EQ(s.cases[1].window.end_s, 4.0);
  EXPECT_EQ(s.cases[1].duration_s, 5.0);
  // One road file, read once, shared by both cases.
  EXPECT_EQ(s.roads.size(), 1u);
  EXPECT_EQ(s.cases[0].road_indices, std::vector<std::size_t>{0});
  EXPECT_EQ(s.cases[1].road_indices, std::vector<std::size_t>{0});
  ASSERT_EQ(s.variables.size(), 2u);
  EXPECT_EQ(s.variables[0].target.pattern(), "axles[*].damper.bump_scale");
  EXPECT_DOUBLE_EQ(s.variables[0].variable.fd_step, 0.02);  // [gradient] step
  EXPECT_DOUBLE_EQ(s.variables[1].variable.fd_step, 0.005);
  EXPECT_EQ(s.variables[1].target.axle, 2);
  EXPECT_EQ(s.gradient.scheme, optimisers::FiniteDifferenceScheme::kCentral);
  EXPECT_EQ(HarnessOptionsFor(s).fd_scheme, optimisers::FiniteDifferenceScheme::kCentral);
  ASSERT_EQ(s.objective.size(), 2u);
  EXPECT_FALSE(s.objective[0].case_name.has_value());
  EXPECT_FALSE(s.objective[0].normalise);
  EXPECT_EQ(s.objective[1].case_name, "ditch-10");
  EXPECT_TRUE(s.objective[1].normalise);
  ASSERT_EQ(s.constraints.size(), 2u);
  EXPECT_EQ(s.constraints[0].upper, 1.5e5);
  EXPECT_FALSE(s.constraints[0].lower.has_value());
  EXPECT_EQ(s.constraints[1].lower, 0.0);
  EXPECT_EQ(s.initial(), (std::vector<double>{1.0, 1.0}));
}

TEST(StudyFile, ShippedThesisStudiesLoad) {
  for (const char* name :
       {"damper_dirt_road", "damper_belgian_paving", "damper_ditch_bump", "damper_all_roads"}) {
    const Study s = LoadStudy(kThesis / (std::string(name) + ".toml"));
    ASSERT_EQ(s.variables.size(), 2u) << name;
    EXPECT_EQ(s.variables[0].target.pattern(), "axles[*].damper.bump_scale");
    EXPECT_EQ(s.variables[1].target.pattern(), "axles[*].damper.rebound_scale");
    EXPECT_EQ(s.objective.at(0).criterion, "wk_rms_driver_acceleration");
  }
  const Study all = LoadStudy(kThesis / "damper_all_roads.toml");
  ASSERT_EQ(all.cases.size(), 3u);
  EXPECT_DOUBLE_EQ(all.cases[0].speed_kmh, 40.0);
  EXPECT_DOUBLE_EQ(all.cases[1].speed_kmh, 30.0);
  EXPECT_DOUBLE_EQ(all.cases[2].speed_kmh, 20.0);
  EXPECT_EQ(all.roads.size(), 3u);
}

// [stop] sets the shared stopping criteria of the study's runs; what it leaves out keeps the
// harness's defaults.
TEST(StudyFile, StopTableSetsTheSharedStoppingCriteria) {
  const Study s = Parse(kHeader + "[stop]\nx_tolerance_rel = 1e-3\nf_tolerance_rel = 1e-5\n" +
                        "max_time_s = 60\n" + kCase + kVariable + kObjective);
  const optimisers::HarnessOptions h = HarnessOptionsFor(s);
  EXPECT_EQ(h.stopping.x_tolerance_rel, 1e-3);
  EXPECT_EQ(h.stopping.f_tolerance_rel, 1e-5);
  EXPECT_EQ(h.stopping.max_time_s, 60.0);
  EXPECT_EQ(h.stopping.gradient_tolerance, optimisers::StoppingCriteria{}.gradient_tolerance);
  const optimisers::HarnessOptions plain =
      HarnessOptionsFor(Parse(kHeader + kCase + kVariable + kObjective));
  EXPECT_EQ(plain.stopping.x_tolerance_rel, optimisers::StoppingCriteria{}.x_tolerance_rel);

  const std::string rest = kCase + kVariable + kObjective;
  // The reasons of the one stopping table (optimisers::StoppingTable), as --set stop.KEY words
  // them.
  EXPECT_EQ(ErrorOf(kHeader + "[stop]\nx_tolerance_rel = -1\n" + rest, "stop.x_tolerance_rel"),
            "must be >= 0, got -1");
  EXPECT_EQ(ErrorOf(kHeader + "[stop]\nmax_time_s = -1\n" + rest, "stop.max_time_s"),
            "must be >= 0, got -1");
  EXPECT_EQ(ErrorOf(kHeader + "[stop]\nmax_iterations = 2.5\n" + rest, "stop.max_iterations"),
            "must be an integer, got a float");
  // Every key of the table is a [stop] key.
  const Study all = Parse(kHeader + "[stop]\nmax_iterations = 7\nf_target = 1.5\n" + rest);
  EXPECT_EQ(all.stop.max_iterations, 7);
  EXPECT_EQ(all.stop.f_target, 1.5);
  // max_time_s = 0 is no limit, as for --set stop.max_time_s=0.
  EXPECT_EQ(Parse(kHeader + "[stop]\nmax_time_s = 0\n" + rest).stop.max_time_s, 0.0);
  EXPECT_THAT(ErrorOf(kHeader + "[stop]\nbudget = 10\n" + rest, "stop.budget"),
              ::testing::HasSubstr("unknown"));
}

// The nine cases of the roads-and-speeds study: each road of the thesis at its docs/roads.md speed
// and the two around it, sharing three prepared roads; every case normalised.
TEST(StudyFile, RoadsAndSpeedsStudyHasNineCasesOnThreeRoads) {
  const Study s = LoadStudy(kThesis.parent_path() / "damper_roads_and_speeds.toml");
  ASSERT_EQ(s.cases.size(), 9u);
  EXPECT_EQ(s.roads.size(), 3u);
  const std::vector<double> speeds{30, 40, 50, 20, 30, 40, 10, 20, 30};
  for (std::size_t i = 0; i < speeds.size(); ++i) EXPECT_EQ(s.cases[i].speed_kmh, speeds[i]);
  ASSERT_EQ(s.objective.size(), 1u);
  EXPECT_TRUE(s.objective[0].normalise);
  EXPECT_EQ(s.variables.size(), 2u);
}

TEST(StudyFileError, MissingKey) {
  EXPECT_EQ(
      ErrorOf(R"(vehicle = "../../model/vehicles/apc6x6.toml")" + kCase + kVariable + kObjective,
              "name"),
      "missing");
  std::string no_speed = kCase;
  no_speed.replace(no_speed.find("speed_kmh = 20.0"), 16, "");
  EXPECT_EQ(ErrorOf(kHeader + no_speed + kVariable + kObjective, "cases[1].speed_kmh"), "missing");
  std::string no_upper = kVariable;
  no_upper.replace(no_upper.find("upper = 3.0"), 11, "");
  EXPECT_EQ(ErrorOf(kHeader + kCase + no_upper + kObjective, "variables[1].upper"), "missing");
}

TEST(StudyFileError, WrongType) {
  std::string c = kCase;
  c.replace(c.find("20.0"), 4, "\"fast\"");
  EXPECT_THAT(ErrorOf(kHeader + c + kVariable + kObjective, "cases[1].speed_kmh"),
              HasSubstr("must be a number, got a string"));
  EXPECT_THAT(ErrorOf(kHeader + "[cases]\nname = \"x\"\n" + kVariable + kObjective, "cases"),
              HasSubstr("array of tables"));
  EXPECT_THAT(ErrorOf(kHeader + kCase + kVariable + kObjective + "normalise = 1\n",
                      "objective[1].normalise"),
              HasSubstr("true or false"));
}

TEST(StudyFileError, UnknownKey) {
  EXPECT_EQ(ErrorOf("nmae = \"x\"\n" + kHeader + kCase + kVariable + kObjective, "nmae"),
            "unknown key (known: name, description, vehicle, dt, output_every, criteria, cases, "
            "gradient, stop, variables, objective, objectives, scalarisation, weights, "
            "constraints)");
  EXPECT_EQ(ErrorOf(kHeader + kCase + kVariable + "fd_stepp = 0.1\n" + kObjective,
                    "variables[1].fd_stepp"),
            "unknown key (known: name, target, lower, upper, initial, fd_step)");
  EXPECT_EQ(ErrorOf(kHeader + "[gradient]\nshceme = \"central\"\n" + kCase + kVariable + kObjective,
                    "gradient.shceme"),
            "unknown key (known: scheme, step)");
}

TEST(StudyFileError, UnknownTarget) {
  std::string v = kVariable;
  v.replace(v.find("damper.bump_scale"), 17, "damper.squish");
  EXPECT_THAT(ErrorOf(kHeader + kCase + v + kObjective, "variables[1].target"),
              HasSubstr("unknown target \"axles[*].damper.squish\""));
  // A target the vehicle cannot take (three axles).
  v = kVariable;
  v.replace(v.find("axles[*]"), 8, "axles[4]");
  EXPECT_THAT(ErrorOf(kHeader + kCase + v + kObjective, "variables[1].target"),
              HasSubstr("has 3 axles"));
}

TEST(StudyFileError, UnknownCriterion) {
  std::string o = kObjective;
  o.replace(o.find("wk_rms"), 6, "xx_rms");
  EXPECT_THAT(ErrorOf(kHeader + kCase + kVariable + o, "objective[1].criterion"),
              HasSubstr("unknown criterion \"xx_rms_driver_acceleration\""));
  EXPECT_THAT(ErrorOf(kHeader + kCase + kVariable + kObjective +
                          "[[constraints]]\ncriterion = \"max_tire_force\"\nupper = 1.0\n",
                      "constraints[1].criterion"),
              HasSubstr("unknown criterion"));
}

TEST(StudyFileError, BoundsOutOfOrder) {
  std::string v = kVariable;
  v.replace(v.find("lower = 0.1"), 11, "lower = 3.0");
  EXPECT_THAT(ErrorOf(kHeader + kCase + v + kObjective, "variables[1].upper"),
              HasSubstr("greater than lower"));
  EXPECT_THAT(ErrorOf(kHeader + kCase + kVariable + kObjective +
                          "[[constraints]]\ncriterion = \"max_tyre_force\"\nupper = 1.0\n"
                          "lower = 2.0\n",
                      "constraints[1].upper"),
              HasSubstr("greater than lower"));
  EXPECT_THAT(ErrorOf(kHeader + kCase + kVariable + kObjective +
                          "[[constraints]]\ncriterion = \"max_tyre_force\"\n",
                      "constraints[1].upper"),
              HasSubstr("upper and/or lower"));
}

TEST(StudyFileError, InitialOutsideBounds) {
  std::string v = kVariable;
  v.replace(v.find("initial = 1.0"), 13, "initial = 3.5");
  EXPECT_THAT(ErrorOf(kHeader + kCase + v + kObjective, "variables[1].initial"),
              HasSubstr("must be in [0.1, 3], got 3.5"));
}

TEST(StudyFileError, InvalidInitialDesign) {
  std::string v = kVariable;
  v.replace(v.find("damper.bump_scale"), 17, "damper.force[5]");
  v.replace(v.find("lower = 0.1"), 11, "lower = -5000");
  v.replace(v.find("upper = 3.0"), 11, "upper = 5000");
  v.replace(v.find("initial = 1.0"), 13, "initial = -100");
  EXPECT_THAT(ErrorOf(kHeader + kCase + v + kObjective, "variables"),
              HasSubstr("axles[1].damper.force"));
}

TEST(StudyFileError, NonPositiveNumbers) {
  std::string c = kCase;
  c.replace(c.find("20.0"), 4, "0.0");
  EXPECT_EQ(ErrorOf(kHeader + c + kVariable + kObjective, "cases[1].speed_kmh"),
            "must be in (0, 500], got 0");
  c = kCase;
  c.replace(c.find("20.0"), 4, "-20");
  EXPECT_EQ(ErrorOf(kHeader + c + kVariable + kObjective, "cases[1].speed_kmh"),
            "must be in (0, 500], got -20");
  std::string h = kHeader;
  h.replace(h.find("0.001"), 5, "0");
  EXPECT_EQ(ErrorOf(h + kCase + kVariable + kObjective, "dt"), "must be in (0, 0.1], got 0");
  // fd_step must be smaller than upper - lower = 2.9.
  EXPECT_EQ(
      ErrorOf(kHeader + kCase + kVariable + "fd_step = 0\n" + kObjective, "variables[1].fd_step"),
      "must be in (0, 2.9), got 0");
  c = kCase;
  c.replace(c.find("weight = 1.0"), 12, "weight = 0.0");
  EXPECT_THAT(ErrorOf(kHeader + c + kVariable + kObjective, "cases"), HasSubstr("sum to zero"));
}

TEST(StudyFileError, OutputTooCoarseForTheCriteria) {
  std::string h = kHeader;
  h.replace(h.find("0.001"), 5, "0.002");
  // Numbers in messages in their shortest form (0.002, not std::to_string's 0.002000).
  EXPECT_THAT(ErrorOf(h + kCase + kVariable + kObjective, "dt"),
              HasSubstr("dt * output_every = 0.002 s is longer than the 0.001 s (1 kHz)"));
  EXPECT_THAT(
      ErrorOf(kHeader + "output_every = 2\n" + kCase + kVariable + kObjective, "output_every"),
      HasSubstr("1 kHz"));
}

TEST(StudyFileError, NothingToDo) {
  EXPECT_THAT(ErrorOf(kHeader + kVariable + kObjective, "cases"), HasSubstr("at least one"));
  EXPECT_THAT(ErrorOf(kHeader + kCase + kObjective, "variables"), HasSubstr("at least one"));
  EXPECT_THAT(ErrorOf(kHeader + kCase + kVariable, "objective"), HasSubstr("at least one"));
}

// Two [[objectives]] tables of docs/interface.md §11 (the trade-off of comfort and tyre force).
const std::string kTwoObjectives = R"(
[[objectives]]
name = "comfort"
[[objectives.terms]]
criterion = "wk_rms_driver_acceleration"
[[objectives]]
name = "tyre"
[[objectives.terms]]
criterion = "max_tyre_force"
weight = 2.0
normalise = true
[[objectives.terms]]
criterion = "max_tyre_deflection"
)";

TEST(StudyFile, MultiObjectiveStudyReadsEachObjectivesTermsAndItsScalarisation) {
  const Study s = Parse(kHeader + kCase + kVariable + kTwoObjectives);
  EXPECT_TRUE(s.objective.empty());
  ASSERT_EQ(s.objectives.size(), 2u);
  EXPECT_EQ(s.objectives[0].name, "comfort");
  ASSERT_EQ(s.objectives[1].terms.size(), 2u);
  EXPECT_EQ(s.objectives[1].terms[0].criterion, "max_tyre_force");
  EXPECT_EQ(s.objectives[1].terms[0].weight, 2.0);
  EXPECT_TRUE(s.objectives[1].terms[0].normalise);
  EXPECT_EQ(s.objectives[1].terms[1].criterion, "max_tyre_deflection");
  EXPECT_FALSE(s.objectives[0].reference.has_value());
  EXPECT_TRUE(s.weights.empty());
  EXPECT_TRUE(HarnessOptionsFor(s).weights.empty());

  const Study w = Parse(kHeader + "scalarisation = \"weighted_sum\"\nweights = [0.25, 0.75]\n" +
                        kCase + kVariable + kTwoObjectives);
  EXPECT_THAT(w.weights, ::testing::ElementsAre(0.25, 0.75));
  EXPECT_THAT(HarnessOptionsFor(w).weights, ::testing::ElementsAre(0.25, 0.75));

  std::string with_reference = kTwoObjectives;
  with_reference.replace(with_reference.find("name = \"comfort\""), 16,
                         "name = \"comfort\"\nreference = 2.5");
  with_reference.replace(with_reference.find("name = \"tyre\""), 13,
                         "name = \"tyre\"\nreference = 4e5");
  const Study r = Parse(kHeader + kCase + kVariable + with_reference);
  EXPECT_EQ(r.objectives[0].reference, 2.5);
  EXPECT_EQ(r.objectives[1].reference, 4e5);

  // The shipped trade-off study: three objectives, a reference on each, equal weights.
  const Study t =
      LoadStudy(std::filesystem::path(VSOPT_SOURCE_DIR) / "studies/tradeoff/apc6x6_damper.toml");
  ASSERT_EQ(t.objectives.size(), 3u);
  EXPECT_EQ(t.objectives[2].name, "travel");
  EXPECT_THAT(t.weights, ::testing::ElementsAre(1.0, 1.0, 1.0));
  // Its shape variant: the same objectives over the 36 damper slopes of studies/hard.
  const Study shapes = LoadStudy(std::filesystem::path(VSOPT_SOURCE_DIR) /
                                 "studies/tradeoff/apc6x6_damper_shapes.toml");
  EXPECT_EQ(shapes.variables.size(), 36u);
  ASSERT_EQ(shapes.objectives.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(shapes.objectives[k].name, t.objectives[k].name);
    EXPECT_EQ(shapes.objectives[k].reference, t.objectives[k].reference);
  }
}

TEST(StudyFileError, MultiObjectiveRefusals) {
  const std::string base = kHeader + kCase + kVariable;
  EXPECT_THAT(ErrorOf(base + kObjective + kTwoObjectives, "objective"), HasSubstr("not both"));
  const std::string one = kTwoObjectives.substr(0, kTwoObjectives.find("[[objectives]]", 5));
  EXPECT_THAT(ErrorOf(base + one, "objectives"), HasSubstr("two or more"));
  std::string same = kTwoObjectives;
  same.replace(same.find("name = \"tyre\""), 13, "name = \"comfort\"");
  EXPECT_THAT(ErrorOf(base + same, "objectives[2].name"), HasSubstr("duplicate objective"));
  const std::string tyre = R"(
[[objectives]]
name = "tyre"
[[objectives.terms]]
criterion = "max_tyre_force"
)";
  EXPECT_THAT(ErrorOf(base + "[[objectives]]\nname = \"comfort\"\n" + tyre, "objectives[1].terms"),
              HasSubstr("missing"));
  std::string bad_criterion = kTwoObjectives;
  bad_criterion.replace(bad_criterion.find("max_tyre_deflection"), 19, "comfort");
  EXPECT_THAT(ErrorOf(base + bad_criterion, "objectives[2].terms[2].criterion"),
              HasSubstr("unknown criterion"));
  const std::string zero = R"(
[[objectives]]
name = "comfort"
[[objectives.terms]]
criterion = "wk_rms_driver_acceleration"
weight = 0
)";
  EXPECT_THAT(ErrorOf(base + zero + tyre, "objectives[1].terms"), HasSubstr("sum to zero"));
  std::string partial = kTwoObjectives;
  partial.replace(partial.find("name = \"tyre\""), 13, "name = \"tyre\"\nreference = 4e5");
  EXPECT_THAT(ErrorOf(base + partial, "objectives[2].reference"), HasSubstr("some objectives"));

  const std::string ws = "scalarisation = \"weighted_sum\"\n";
  EXPECT_THAT(
      ErrorOf(kHeader + ws + "weights = [1.0]\n" + kCase + kVariable + kObjective, "scalarisation"),
      HasSubstr("nothing to scalarise"));
  EXPECT_THAT(
      ErrorOf(kHeader + "weights = [1.0, 1.0]\n" + base.substr(kHeader.size()) + kTwoObjectives,
              "weights"),
      HasSubstr("scalarisation"));
  EXPECT_THAT(ErrorOf(kHeader + ws + base.substr(kHeader.size()) + kTwoObjectives, "weights"),
              HasSubstr("missing"));
  EXPECT_THAT(
      ErrorOf(kHeader + ws + "weights = [1.0]\n" + base.substr(kHeader.size()) + kTwoObjectives,
              "weights"),
      HasSubstr("as many as objectives"));
  EXPECT_THAT(ErrorOf(kHeader + ws + "weights = [1.0, -1.0]\n" + base.substr(kHeader.size()) +
                          kTwoObjectives,
                      "weights[2]"),
              HasSubstr(">= 0"));
  EXPECT_THAT(
      ErrorOf(kHeader + ws + "weights = [0, 0]\n" + base.substr(kHeader.size()) + kTwoObjectives,
              "weights"),
      HasSubstr("sum to zero"));
  EXPECT_THAT(ErrorOf(kHeader + "scalarisation = \"chebyshev\"\nweights = [1, 1]\n" +
                          base.substr(kHeader.size()) + kTwoObjectives,
                      "scalarisation"),
              HasSubstr("weighted_sum"));
}

TEST(StudyFileError, DuplicateNames) {
  EXPECT_THAT(ErrorOf(kHeader + kCase + kCase + kVariable + kObjective, "cases[2].name"),
              HasSubstr("duplicate case name \"ditch-20\""));
  std::string v2 = kVariable;
  v2.replace(v2.find("damper.bump_scale"), 17, "damper.rebound_scale");
  EXPECT_THAT(ErrorOf(kHeader + kCase + kVariable + v2 + kObjective, "variables[2].name"),
              HasSubstr("duplicate variable name"));
  // Two variables on one parameter.
  std::string v3 = kVariable;
  v3.replace(v3.find("damper_bump"), 11, "other");
  v3.replace(v3.find("axles[*]"), 8, "axles[2]");
  EXPECT_THAT(ErrorOf(kHeader + kCase + kVariable + v3 + kObjective, "variables[2].target"),
              HasSubstr("same parameter"));
}

TEST(StudyFileError, BadWindow) {
  EXPECT_THAT(ErrorOf(kHeader + kCase + "window_start_s = 3.0\nwindow_end_s = 2.0\n" + kVariable +
                          kObjective,
                      "cases[1].window_end_s"),
              HasSubstr("must end after it starts"));
  EXPECT_THAT(
      ErrorOf(kHeader + "[criteria]\nwindow_start_s = -1.0\n" + kCase + kVariable + kObjective,
              "criteria.window_start_s"),
      HasSubstr(">= 0"));
}

TEST(StudyFileError, BadChoices) {
  EXPECT_THAT(
      ErrorOf(kHeader + "[gradient]\nscheme = \"backward\"\n" + kCase + kVariable + kObjective,
              "gradient.scheme"),
      HasSubstr("must be one of forward, central, got \"backward\""));
  EXPECT_THAT(ErrorOf(kHeader + kCase + kVariable + kObjective + "case = \"dirt-40\"\n",
                      "objective[1].case"),
              HasSubstr("no case named \"dirt-40\""));
}

TEST(StudyFileError, BadSeeds) {
  const std::string dirt = R"(
[[cases]]
name = "dirt-40"
road = "../../model/roads/dirt_road.toml"
speed_kmh = 40.0
)";
  const std::string rest = kVariable + kObjective;
  EXPECT_THAT(ErrorOf(kHeader + kCase + "seeds = [1, 2]\n" + rest, "cases[1].seeds"),
              HasSubstr("is not random"));
  EXPECT_THAT(ErrorOf(kHeader + dirt + "seeds = [1, 1]\n" + rest, "cases[1].seeds[2]"),
              HasSubstr("listed twice"));
  EXPECT_THAT(ErrorOf(kHeader + dirt + "seeds = []\n" + rest, "cases[1].seeds"),
              HasSubstr("must not be empty"));
  EXPECT_THAT(ErrorOf(kHeader + dirt + "seeds = [-1]\n" + rest, "cases[1].seeds[1]"),
              HasSubstr(">= 0"));
  EXPECT_THAT(ErrorOf(kHeader + dirt + "statistic = \"mean\"\n" + rest, "cases[1].statistic"),
              HasSubstr("needs seeds"));
  EXPECT_THAT(ErrorOf(kHeader + dirt + "seeds = [1, 2]\nk = 2.0\n" + rest, "cases[1].k"),
              HasSubstr("mean_plus_std"));
  EXPECT_THAT(ErrorOf(kHeader + dirt + "seeds = [1]\nstatistic = \"mean_plus_std\"\n" + rest,
                      "cases[1].statistic"),
              HasSubstr("at least two seeds"));
  EXPECT_THAT(ErrorOf(kHeader + dirt + "seeds = [1, 2]\nstatistic = \"median\"\n" + rest,
                      "cases[1].statistic"),
              HasSubstr("must be one of mean, mean_plus_std"));
  EXPECT_THAT(
      ErrorOf(kHeader + dirt + "seeds = [1, 2]\nstatistic = \"mean_plus_std\"\nk = -1.0\n" + rest,
              "cases[1].k"),
      HasSubstr(">= 0"));
  // Accepted: the seeds as written, one road per seed (the default k is 1).
  const Study s = Parse(kHeader + dirt + "seeds = [3, 1]\nstatistic = \"mean_plus_std\"\n" + rest);
  EXPECT_EQ(s.cases[0].seeds, (std::vector<std::uint64_t>{3, 1}));
  EXPECT_EQ(s.cases[0].statistic, CaseStatistic::kMeanPlusStd);
  EXPECT_DOUBLE_EQ(s.cases[0].k, 1.0);
  EXPECT_EQ(s.roads.size(), 2u);
  EXPECT_EQ(s.cases[0].road_indices, (std::vector<std::size_t>{0, 1}));
}

TEST(StudyFileError, TomlSyntax) {
  // The form of every input file: the line and column as the key (model/toml_reader.hpp).
  EXPECT_THAT(ErrorOf(kHeader + "[[cases]\n", "line 5, column 9"),
              ::testing::StartsWith("TOML syntax error: "));
}

// Each kind of refusal of the one reader (model/toml_reader.hpp), deep in the file: the key path
// names the table of the array ([[cases]], [[variables]], ...), 1-based.
TEST(StudyFileError, EveryKindOfRefusalNamesTheKeyPath) {
  // A second case, a second variable and a second objective term, each with one bad key.
  const auto second = [](std::string text, const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  const std::string c2 = second(kCase, "name = \"ditch-20\"", "name = \"ditch-30\"");
  EXPECT_EQ(ErrorOf(kHeader + kCase + second(c2, "road = ", "raod = ") + kVariable + kObjective,
                    "cases[2].raod"),
            "unknown key (known: name, road, speed_kmh, weight, window_start_s, window_end_s, "
            "duration_s, seeds, statistic, k)");
  EXPECT_EQ(ErrorOf(kHeader + kCase + second(c2, "weight = 1.0", "weight = -0.5") + kVariable +
                        kObjective,
                    "cases[2].weight"),
            "must be >= 0, got -0.5");
  const std::string v2 = second(kVariable, "damper_bump", "other");
  EXPECT_EQ(ErrorOf(kHeader + kCase + kVariable + second(v2, "lower = 0.1", "lower = \"low\"") +
                        kObjective,
                    "variables[2].lower"),
            "must be a number, got a string");
  EXPECT_EQ(ErrorOf(kHeader + kCase + kVariable + kObjective +
                        second(kObjective, "weight = 1.0", "weight = nan"),
                    "objective[2].weight"),
            "must be finite, got nan");
  EXPECT_EQ(ErrorOf(kHeader + kCase + kVariable + kObjective +
                        "[[constraints]]\ncriterion = \"max_tyre_force\"\n",
                    "constraints[1].upper"),
            "missing (a constraint needs upper and/or lower)");
  EXPECT_EQ(
      ErrorOf(kHeader + "output_every = 1.0\n" + kCase + kVariable + kObjective, "output_every"),
      "must be an integer, got a float");
}

TEST(StudyFileError, VehicleAndRoadErrorsNameTheirOwnFile) {
  std::string h = kHeader;
  h.replace(h.find("apc6x6.toml"), 11, "no_such_vehicle.toml");
  try {
    Parse(h + kCase + kVariable + kObjective);
    ADD_FAILURE() << "accepted a missing vehicle file";
  } catch (const InputError& e) {
    EXPECT_THAT(e.file(), HasSubstr("no_such_vehicle.toml"));
  }
  std::string c = kCase;
  c.replace(c.find("ditch_bump.toml"), 15, "no_such_road.toml");
  try {
    Parse(kHeader + c + kVariable + kObjective);
    ADD_FAILURE() << "accepted a missing road file";
  } catch (const InputError& e) {
    EXPECT_THAT(e.file(), HasSubstr("no_such_road.toml"));
  }
  // A bad road file (a key of the wrong type) is refused naming that file.
  const auto dir = std::filesystem::temp_directory_path() / "vsopt_study_test";
  std::filesystem::create_directories(dir);
  { std::ofstream(dir / "bad_road.toml") << "type = 5\n"; }
  c = kCase;
  c.replace(c.find("../../model/roads/ditch_bump.toml"), 33, (dir / "bad_road.toml").string());
  try {
    Parse(kHeader + c + kVariable + kObjective);
    ADD_FAILURE() << "accepted a bad road file";
  } catch (const InputError& e) {
    EXPECT_THAT(e.file(), HasSubstr("bad_road.toml"));
  }
}

TEST(StudyFileError, MissingStudyFile) {
  try {
    LoadStudy("/nonexistent/study.toml");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/study.toml");
  }
}

}  // namespace
}  // namespace vsopt::studies
