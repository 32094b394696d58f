// End-to-end tests of the vsopt binary: exit status, one-line errors, JSON and HDF5 outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "results/run_file.hpp"
#include "results/simulation_file.hpp"
#include "tests/cli/run_vsopt.hpp"

namespace {

namespace fs = std::filesystem;

using Result = vsopt::testing::VsoptResult;
using vsopt::testing::Vsopt;

fs::path TempDir() { return vsopt::testing::TempDir("vsopt_cli_"); }

void Write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

std::size_t Lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(Cli, HelpListsEveryCommand) {
  const Result r = Vsopt("--help");
  EXPECT_EQ(r.status, 0);
  for (const char* command :
       {"simulate", "evaluate", "optimise", "suite", "merge", "compare", "report", "list"}) {
    EXPECT_NE(r.out.find(command), std::string::npos) << command;
  }
  for (const char* command :
       {"simulate", "evaluate", "optimise", "suite", "merge", "compare", "report", "list"}) {
    EXPECT_EQ(Vsopt(std::string(command) + " --help").status, 0) << command;
  }
}

TEST(Cli, SimulateJsonHoldsEveryInterfaceCriterion) {
  const Result r = Vsopt(
      "simulate --vehicle model/vehicles/apc6x6.toml --road model/roads/ditch_bump.toml --speed 20 "
      "--json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // exactly one JSON object on stdout
  for (const char* name :
       {"rms_driver_acceleration", "wk_rms_driver_acceleration", "wb_rms_driver_acceleration",
        "vdv_driver", "absorbed_power_driver", "max_abs_driver_acceleration",
        "rms_pitch_acceleration", "max_tyre_force", "tyre_lift_off_fraction",
        "max_suspension_compression", "bump_stop_contact_fraction"}) {
    ASSERT_TRUE(j["criteria"].contains(name)) << name;
    EXPECT_TRUE(j["criteria"][name].is_number()) << name;
  }
  // The ditch road is 20 m lead-in + 1.5 m ditch + 30 m run-out; the run lasts until the front
  // axle reaches its end at 20 km/h, one sample per 1 ms step including t = 0.
  const double duration_s = (20.0 + 1.5 + 30.0) / (20.0 / 3.6);
  EXPECT_NEAR(static_cast<double>(j["samples"].get<long>()), duration_s / 1e-3 + 1.0, 2.0);
  // The wheel loads of a 16.3 t vehicle over a 200 mm ditch exceed its static axle loads.
  EXPECT_GT(j["criteria"]["max_tyre_force"].get<double>(), 49.0e3 + 900 * 9.81);
}

// simulate --json carries the static loads and the modes. The linear vehicle (I = m a b) splits
// into two quarter cars (sprung m b / (a + b) and m a / (a + b)); their undamped frequencies are
// the roots of m_s m_u w^4 - (k_s m_u + (k_s + k_t) m_s) w^2 + k_s k_t = 0, worked out here from
// the vehicle file's numbers (model/vehicles/linear_2axle.toml).
TEST(Cli, SimulateJsonHasTheStaticLoadsAndTheModes) {
  const Result r = Vsopt(
      "simulate --vehicle model/vehicles/linear_2axle.toml --road model/roads/ditch_bump.toml "
      "--speed 20 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double g = 9.80665, m = 1500.0, a = 1.2, b = 1.0;
  ASSERT_EQ(j["static_tyre_force_N"].size(), 2u);
  EXPECT_NEAR(j["static_tyre_force_N"][0].get<double>(), (m * b / (a + b) + 80.0) * g, 1e-6);
  EXPECT_NEAR(j["static_tyre_force_N"][1].get<double>(), (m * a / (a + b) + 70.0) * g, 1e-6);
  EXPECT_NEAR(j["static_suspension_force_N"][0].get<double>(), m * b / (a + b) * g, 1e-6);

  std::vector<double> expected;
  auto quarter_car = [&](double ms, double mu, double ks, double kt) {
    const double p = ks * mu + (ks + kt) * ms, q = std::sqrt(p * p - 4.0 * ms * mu * ks * kt);
    for (double w2 : {(p - q) / (2.0 * ms * mu), (p + q) / (2.0 * ms * mu)}) {
      expected.push_back(std::sqrt(w2) / (2.0 * M_PI));
    }
  };
  quarter_car(m * b / (a + b), 80.0, 40e3, 400e3);
  quarter_car(m * a / (a + b), 70.0, 30e3, 350e3);
  std::vector<double> got;
  for (const auto& mode : j["modes"]) got.push_back(mode["frequency_hz"].get<double>());
  std::sort(expected.begin(), expected.end());
  std::sort(got.begin(), got.end());
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], expected[i], 1e-9 * expected[i]);
}

TEST(Cli, SimulateTableHasAColumnPerRoadCase) {
  const Result r = Vsopt(
      "simulate --vehicle model/vehicles/apc6x6.toml --road model/roads/ditch_bump.toml --speed 20 "
      "--road model/roads/half_round_bump.toml --speed 20");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("ditch_bump @ 20 km/h"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("half_round_bump @ 20 km/h"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("wk_rms_driver_acceleration"), std::string::npos);
}

// With a second thread the disc envelope is computed beside the run: the same numbers, every
// digit, as on one thread (and as the envelope computed first; model's PreparedRoad tests).
TEST(Cli, SimulateGivesTheSameNumbersOnOneThreadAndOnTwo) {
  const std::string run =
      "simulate --vehicle model/vehicles/apc6x6.toml --road model/roads/dirt_road.toml "
      "--speed 40 --json --threads ";
  const Result one = Vsopt(run + "1");
  const Result two = Vsopt(run + "2");
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_EQ(one.out, two.out);
  EXPECT_NE(one.out.find("wk_rms_driver_acceleration"), std::string::npos);
  const Result none = Vsopt(run + "0");
  EXPECT_NE(none.status, 0);
  EXPECT_NE(none.err.find("--threads"), std::string::npos) << none.err;
}

TEST(Cli, SimulateOutWritesTheTimeHistories) {
  const fs::path file = TempDir() / "ditch.h5";
  const Result r = Vsopt(
      "simulate --vehicle model/vehicles/apc6x6.toml --road model/roads/ditch_bump.toml --speed 20 "
      "--out '" +
      file.string() + "' --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto read = vsopt::results::ReadSimulation(file);
  EXPECT_EQ(read.response.samples(), j["samples"].get<std::size_t>());
  ASSERT_EQ(read.response.axles.size(), 3u);
  EXPECT_DOUBLE_EQ(read.criteria.Get("wk_rms_driver_acceleration"),
                   j["criteria"]["wk_rms_driver_acceleration"].get<double>());
  fs::remove_all(file.parent_path());
}

// evaluate --out keeps each case's time histories. At the initial design (every scale 1) the study
// simulates the shipped vehicle, so its file must hold what `simulate` writes for the same vehicle,
// road and speed; at another design the file's criteria are the ones evaluate reports.
TEST(Cli, EvaluateOutWritesEachCaseAsASimulationFile) {
  const fs::path dir = TempDir();
  Result r = Vsopt("evaluate --study studies/thesis/damper_ditch_bump.toml --out '" +
                   (dir / "initial").string() + "' --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["files"].size(), 1u);
  const auto initial = vsopt::results::ReadSimulation(j["files"]["ditch-20"].get<std::string>());
  r = Vsopt(
      "simulate --vehicle model/vehicles/apc6x6.toml --road model/roads/ditch_bump.toml --speed 20 "
      "--out '" +
      (dir / "simulate.h5").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto simulated = vsopt::results::ReadSimulation(dir / "simulate.h5");
  ASSERT_EQ(initial.response.samples(), simulated.response.samples());
  EXPECT_EQ(initial.response.driver_acceleration, simulated.response.driver_acceleration);
  EXPECT_EQ(initial.response.axles[0].tyre_force, simulated.response.axles[0].tyre_force);

  r = Vsopt("evaluate --study studies/thesis/damper_ditch_bump.toml --x 2,0.5 --out '" +
            (dir / "design").string() + "' --json");
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  const auto design = vsopt::results::ReadSimulation(dir / "design" / "ditch-20.h5");
  EXPECT_DOUBLE_EQ(design.criteria.Get("wk_rms_driver_acceleration"), j["objective"].get<double>());
  EXPECT_NE(design.response.driver_acceleration, initial.response.driver_acceleration);
  fs::remove_all(dir);
}

std::string ShellOutput(const std::string& command) {
  std::string out;
  if (FILE* pipe = ::popen(command.c_str(), "r")) {
    std::array<char, 256> buffer{};
    while (const std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) {
      out.append(buffer.data(), n);
    }
    if (::pclose(pipe) != 0) return "";
  }
  return out;
}

// Result files name the commit of the tree the binary was built from, found by the build (not
// only by configure), with "-dirty" for uncommitted changes to tracked files; checked here with
// git itself. Skipped outside a git checkout. (Fails when the tree changed after the last build:
// rebuild, as ./setup.sh test does.)
TEST(Cli, ResultFilesRecordTheCommitOfTheBuild) {
  const std::string git = std::string("git -C '") + VSOPT_SOURCE_DIR + "' ";
  std::string head = ShellOutput(git + "rev-parse --short=12 HEAD 2>/dev/null");
  if (head.empty()) GTEST_SKIP() << "not a git checkout";
  head.erase(head.find_last_not_of('\n') + 1);
  if (!ShellOutput(git + "status --porcelain --untracked-files=no").empty()) head += "-dirty";
  const fs::path file = TempDir() / "ditch.h5";
  const Result r = Vsopt(
      "simulate --vehicle model/vehicles/apc6x6.toml --road model/roads/ditch_bump.toml --speed 20 "
      "--out '" +
      file.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(vsopt::results::ReadSimulation(file).metadata.file.git_commit, head);
  fs::remove_all(file.parent_path());
}

TEST(Cli, BadVehicleFileIsOneLineNamingFileAndKeyWithStatus2) {
  const fs::path dir = TempDir();
  std::ifstream in(std::string(VSOPT_SOURCE_DIR) + "/model/vehicles/apc6x6.toml");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const auto at = text.find("mass = 13600.0");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 14, "mass = -13600.0");
  Write(dir / "bad.toml", text);
  const Result r = Vsopt("simulate --vehicle '" + (dir / "bad.toml").string() +
                         "' --road model/roads/ditch_bump.toml --speed 20");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(Lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("bad.toml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("body.mass"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  fs::remove_all(dir);
}

TEST(Cli, MissingRoadFileAndBadSpeedAreRefused) {
  Result r =
      Vsopt("simulate --vehicle model/vehicles/apc6x6.toml --road no_such_road.toml --speed 20");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no_such_road.toml"), std::string::npos) << r.err;
  r = Vsopt(
      "simulate --vehicle model/vehicles/apc6x6.toml --road model/roads/ditch_bump.toml --speed "
      "-5");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--speed"), std::string::npos) << r.err;
}

TEST(Cli, EvaluateJsonAtTheInitialDesignAndAtAGivenOne) {
  Result r = Vsopt("evaluate --study studies/thesis/damper_ditch_bump.toml --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "ok");
  ASSERT_TRUE(j["cases"].is_object());
  ASSERT_EQ(j["cases"].size(), 1u);
  const auto& criteria = j["cases"].begin().value();
  // The study's objective is the Wk-weighted RMS driver acceleration (weight 1, not normalised).
  EXPECT_DOUBLE_EQ(j["objective"].get<double>(),
                   criteria["wk_rms_driver_acceleration"].get<double>());
  EXPECT_TRUE(j["constraints"].is_object());

  r = Vsopt("evaluate --study studies/thesis/damper_ditch_bump.toml --x 2,0.5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(nlohmann::json::parse(r.out)["objective"].get<double>(), j["objective"].get<double>());

  r = Vsopt("evaluate --study studies/thesis/damper_ditch_bump.toml --x 1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("damper_bump"), std::string::npos) << r.err;
}

// Several --x: one result per design, in the order given, each the same as evaluating that design
// alone, whatever the number of threads.
TEST(Cli, EvaluateSeveralDesignsAsAParametricStudy) {
  const std::string study = "evaluate --study studies/thesis/damper_ditch_bump.toml ";
  Result r = Vsopt(study + "--x 1,1 --x 2,0.5 --x 0.5,2 --json --threads 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto all = nlohmann::json::parse(r.out);
  ASSERT_TRUE(all.is_array());
  ASSERT_EQ(all.size(), 3u);
  const std::vector<std::string> designs{"1,1", "2,0.5", "0.5,2"};
  for (std::size_t k = 0; k < designs.size(); ++k) {
    r = Vsopt(study + "--x " + designs[k] + " --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto one = nlohmann::json::parse(r.out);
    EXPECT_EQ(all[k]["x"], one["x"]) << designs[k];
    EXPECT_EQ(all[k]["objective"].get<double>(), one["objective"].get<double>()) << designs[k];
  }
  r = Vsopt(study + "--x 1,1 --x 2,0.5 --x 0.5,2 --json --threads 1");
  ASSERT_EQ(r.status, 0) << r.err;
  // Everything but the wall times (docs/interface.md §9) is the same on one thread.
  auto one_thread = nlohmann::json::parse(r.out), two_threads = all;
  for (auto* j : {&one_thread, &two_threads}) {
    for (auto& design : *j) {
      design.erase("wall_time_s");
      design.erase("batch_wall_time_s");
    }
  }
  EXPECT_EQ(one_thread, two_threads);

  r = Vsopt(study + "--x 1,1 --x 2,0.5");  // the text form: one row per design
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("2 designs"), std::string::npos) << r.out;
  r = Vsopt(study + "--x 1,1 --x 2,0.5 --out '" + (TempDir() / "o").string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--out takes one design"), std::string::npos) << r.err;
  r = Vsopt(study + "--x 1,1 --x 2");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("design 2"), std::string::npos) << r.err;
}

// The throughput keys (docs/interface.md §9). The ditch bump road is 51.5 m long (20 m lead-in,
// a 1.5 m ditch, 30 m run-out) and the run lasts until the front axle reaches its end: about
// 51.5 m / (20 km/h) = 9.27 s, to a step, per design.
TEST(Cli, EvaluateJsonReportsSimulatedAndWallTime) {
  const std::string study = "evaluate --study studies/thesis/damper_ditch_bump.toml --json ";
  Result r = Vsopt(study + "--x 1.2,0.8");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto one = nlohmann::json::parse(r.out);
  const double simulated = one["simulated_time_s"].get<double>();
  EXPECT_NEAR(simulated, 51.5 / (20.0 / 3.6), 0.01);
  EXPECT_GT(one["wall_time_s"].get<double>(), 0.0);
  EXPECT_FALSE(one.contains("batch_simulated_time_s"));
  EXPECT_FALSE(one.contains("batch_wall_time_s"));

  for (const std::string threads : {"1", "2"}) {
    r = Vsopt(study + "--x 1.2,0.8 --x 2,0.5 --x 0.5,2 --x 1,1 --threads " + threads);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto all = nlohmann::json::parse(r.out);
    ASSERT_EQ(all.size(), 4u);
    // Each design its own simulated time; the call's totals in every object.
    for (const auto& design : all) {
      EXPECT_EQ(design["simulated_time_s"].get<double>(), simulated);
      EXPECT_NEAR(design["batch_simulated_time_s"].get<double>(), 4.0 * simulated, 1e-9);
      EXPECT_GT(design["batch_wall_time_s"].get<double>(), 0.0);
      EXPECT_EQ(design["wall_time_s"], design["batch_wall_time_s"]);
      EXPECT_EQ(design["batch_wall_time_s"], all[0]["batch_wall_time_s"]);
    }
    // The design given alone and in a batch of four: the same values.
    EXPECT_EQ(all[0]["objective"].get<double>(), one["objective"].get<double>());
    EXPECT_EQ(all[0]["cases"], one["cases"]);
  }
}

TEST(Cli, BadStudyFileNamesFileAndKey) {
  const fs::path dir = TempDir();
  Write(dir / "study.toml",
        std::string("name = \"s\"\nvehicle = \"") + VSOPT_SOURCE_DIR +
            "/model/vehicles/apc6x6.toml\"\n[[cases]]\nname = \"c\"\nroad = \"" + VSOPT_SOURCE_DIR +
            "/model/roads/ditch_bump.toml\"\nspeed_kmh = 20.0\nweight = 1.0\n"
            "[[variables]]\nname = \"v\"\ntarget = \"axles[*].damper.no_such\"\n"
            "lower = 0.1\nupper = 3.0\ninitial = 1.0\n[[objective]]\n"
            "criterion = \"wk_rms_driver_acceleration\"\nweight = 1.0\n");
  const Result r = Vsopt("evaluate --study '" + (dir / "study.toml").string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(Lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("study.toml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("target"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

TEST(Cli, OptimiseProblemJsonMeetsTheInterface) {
  const Result r = Vsopt("optimise --problem hs071 --optimiser ipopt --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"problem", "optimiser", "status", "f_initial", "f_best", "x_best",
                          "variables", "n_evaluations", "n_iterations", "n_gradient_evaluations",
                          "max_constraint_violation", "wall_time_s"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  // Hock and Schittkowski (1981), problem 71: f* = 17.0140173.
  EXPECT_NEAR(j["f_best"].get<double>(), 17.0140173, 1e-6 * 17.0140173);
  EXPECT_EQ(j["x_best"].size(), 4u);
  EXPECT_LE(j["max_constraint_violation"].get<double>(), 1e-6);
}

// hs002 has two local solutions from its published start (problems_test.cpp checks both): a run
// that ends at the other one is told so, one that reaches f* is not.
TEST(Cli, OptimiseNamesTheOtherLocalSolutionWhenItIsReached) {
  Result r = Vsopt("optimise --problem hs002 --optimiser nlopt:LD_SLSQP --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("reached_local_solution")) << r.out;
  EXPECT_NEAR(j["reached_local_solution"]["f"].get<double>(), 4.9412293, 1e-6);
  EXPECT_NEAR(j["f_best"].get<double>(), 4.9412293, 1e-6);
  r = Vsopt("optimise --problem hs002 --optimiser nlopt:LD_SLSQP");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("other known local solution"), std::string::npos) << r.out;

  r = Vsopt("optimise --problem hs002 --optimiser nlopt:LD_LBFGS --json");
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_LE(j["relative_error"].get<double>(), 1e-6);  // f* = 0.0504261879
  EXPECT_FALSE(j.contains("reached_local_solution"));
}

// The best design as a vehicle file: simulated on its own over the study's one case (the ditch
// bump at 20 km/h, objective = the Wk r.m.s. driver acceleration, weight 1, whole run), it gives
// the run's f_best.
TEST(Cli, OptimiseWritesTheBestDesignAsAVehicleFile) {
  const fs::path dir = TempDir();
  const fs::path vehicle = dir / "best.toml";
  Result r = Vsopt(
      "optimise --study studies/thesis/damper_ditch_bump.toml --optimiser nlopt:LN_BOBYQA "
      "--budget 30 --json --write-vehicle '" +
      vehicle.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto run = nlohmann::json::parse(r.out);
  r = Vsopt("simulate --vehicle '" + vehicle.string() +
            "' --road model/roads/ditch_bump.toml --speed 20 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto sim = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(sim["criteria"]["wk_rms_driver_acceleration"].get<double>(),
                   run["f_best"].get<double>());
  std::ifstream in(vehicle);
  std::string first_line;
  std::getline(in, first_line);
  EXPECT_NE(first_line.find("best design of a nlopt:LN_BOBYQA run"), std::string::npos)
      << first_line;

  r = Vsopt("optimise --problem hs071 --optimiser lfopc --write-vehicle '" + vehicle.string() +
            "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("needs a --study"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

TEST(Cli, OptimiseWithoutAnOptimiserRunsDynamicQ) {
  const Result r = Vsopt("optimise --problem hs035 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["optimiser"], "dynamic-q");
  EXPECT_NEAR(j["f_best"].get<double>(), 1.0 / 9.0, 1e-6);  // HS 35: f* = 1/9
}

TEST(Cli, OptimiseOutHistoryHasOneRowPerEvaluation) {
  const fs::path file = TempDir() / "run.h5";
  const Result r = Vsopt(
      "optimise --problem hs035 --optimiser lfopc --budget 300 --set "
      "harness.fd_scheme=central --out '" +
      file.string() + "' --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto runs = vsopt::results::ReadRuns(file);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].summary.n_evaluations, j["n_evaluations"].get<long>());
  EXPECT_EQ(static_cast<long>(runs[0].summary.history.rows.size()), j["n_evaluations"].get<long>());
  EXPECT_LE(j["n_evaluations"].get<long>(), 300);
  fs::remove_all(file.parent_path());
}

TEST(Cli, OptimiseRefusesBadSettingsAndUnfitOptimisers) {
  Result r = Vsopt("optimise --problem hs071 --optimiser lfopc --set lfopc.no_such_option=1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no_such_option"), std::string::npos) << r.err;
  r = Vsopt("optimise --problem hs071 --optimiser lfopc --set ipopt.tol=1e-6");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("ipopt"), std::string::npos) << r.err;
  r = Vsopt("optimise --problem hs071 --optimiser ceres");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("refuses"), std::string::npos) << r.err;
  r = Vsopt("optimise --problem no_such_problem --optimiser lfopc");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("hs071"), std::string::npos) << "lists the known problems: " << r.err;
  r = Vsopt("optimise --problem hs071 --optimiser no_such_optimiser");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("dynamic-q"), std::string::npos) << "lists the known optimisers: " << r.err;
}

TEST(Cli, ListsNameEveryOptimiserCriterionProblemAndTarget) {
  Result r = Vsopt("list optimisers");
  ASSERT_EQ(r.status, 0);
  for (const char* name : {"lfopc", "dynamic-q", "nlopt:LN_BOBYQA", "nlopt:LD_SLSQP", "ipopt",
                           "ceres", "pagmo:cmaes", "pagmo:compass_search"}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
  }
  r = Vsopt("list studies");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* file :
       {"studies/thesis/damper_dirt_road.toml", "studies/thesis/damper_all_roads.toml",
        "studies/springs_all_roads.toml", "studies/tyres_all_roads.toml",
        "studies/damper_roads_and_speeds.toml"}) {
    EXPECT_NE(r.out.find(file), std::string::npos) << file;
  }
  r = Vsopt("list criteria");
  ASSERT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("wk_rms_driver_acceleration"), std::string::npos);
  EXPECT_NE(r.out.find("ISO 2631"), std::string::npos);
  r = Vsopt("list problems");
  ASSERT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("hs071"), std::string::npos);
  r = Vsopt("list targets");
  ASSERT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("axles[*].damper.bump_scale"), std::string::npos);
  // The shape targets of docs/interface.md §10.
  for (const char* slope : {"axles[*].spring.slope[i]", "axles[*].damper.bump_slope[i]",
                            "axles[*].damper.rebound_slope[i]", "axles[*].bump_stop.slope[i]",
                            "axles[*].tyre.slope[i]"}) {
    EXPECT_NE(r.out.find(slope), std::string::npos) << slope;
  }
  EXPECT_EQ(Vsopt("list nothing").status, 2);
}

}  // namespace
