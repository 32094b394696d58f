// vsopt evaluate: the objective, the constraints and every criterion per case at one design;
// with --out, the time histories of every case as simulation files (docs/interface.md §4).
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "model/format.hpp"
#include "results/simulation_file.hpp"
#include "studies/cli/checks.hpp"
#include "studies/cli/commands.hpp"
#include "studies/cli/design.hpp"
#include "studies/cli/format.hpp"
#include "studies/cli/run_metadata.hpp"
#include "studies/study.hpp"
#include "studies/study_objective.hpp"

namespace vsopt::cli {
namespace {

struct EvaluateArgs {
  std::string study;
  std::vector<std::vector<double>> designs;  // one per --x
  std::string out;                           // folder for one simulation file per case
  std::string write_vehicle;                 // the design's vehicle file
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool json = false;
};

// A case name as a file name: anything but letters, digits, '.', '-' and '_' becomes '_'.
std::string CaseFileName(const std::string& case_name) {
  std::string name = case_name;
  for (char& ch : name) {
    const bool keep =
        std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' || ch == '_';
    if (!keep) ch = '_';
  }
  return name + ".h5";
}

// Writes each case's time histories, kept while the design was evaluated, as <out>/<case>.h5
// with the criteria the objective computed (over the case's window); returns the paths by case,
// in study order.
std::vector<std::filesystem::path> WriteCaseFiles(const studies::StudyObjective& objective,
                                                  const std::vector<double>& x,
                                                  const studies::StudyEvaluation& e,
                                                  const std::vector<model::Response>& responses,
                                                  const std::filesystem::path& out) {
  std::filesystem::create_directories(out);
  const studies::Study& study = objective.study();
  const std::string design = DesignText(objective.variables(), x);
  std::vector<std::filesystem::path> paths;
  for (std::size_t i = 0; i < study.cases.size(); ++i) {
    const studies::StudyCase& c = study.cases[i];
    results::SimulationMetadata metadata;
    metadata.vehicle = study.vehicle.name;
    metadata.vehicle_file = study.vehicle_file.string();
    metadata.road = objective.prepared_road(i).profile().description();
    metadata.road_file = c.road_file.string();
    metadata.file = RunMetadata();
    metadata.extra = {{"study", study.name},
                      {"study_file", study.file.string()},
                      {"case", c.name},
                      {"design", design}};
    paths.push_back(out / CaseFileName(c.name));
    results::WriteSimulation(paths.back(), responses.at(i), e.cases.at(i).criteria, metadata);
  }
  return paths;
}

// The call's throughput (docs/interface.md §9): simulated seconds over every case and design, and
// the wall time of the whole evaluation from the study's set-up (roads, envelopes, filters) on.
struct Throughput {
  double simulated_time_s = 0.0;
  double wall_time_s = 0.0;
};

nlohmann::ordered_json EvaluationJson(const studies::StudyObjective& objective,
                                      const std::vector<double>& x,
                                      const studies::StudyEvaluation& e,
                                      const std::vector<std::filesystem::path>& files,
                                      const Throughput& call, bool in_batch) {
  nlohmann::ordered_json j;
  j["study"] = objective.name();
  j["status"] = e.ok ? "ok" : "failed";
  if (!e.ok) j["failure_reason"] = e.failure_reason;
  j["variables"] = nlohmann::ordered_json::array();
  for (const auto& v : objective.variables()) j["variables"].push_back(v.name);
  j["x"] = x;
  j["objective"] = e.objective;
  if (objective.multi_objective()) {  // docs/interface.md §11
    j["objectives"] = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < objective.objective_names().size(); ++k) {
      j["objectives"][objective.objective_names()[k]] =
          k < e.objectives.size() ? e.objectives[k] : std::numeric_limits<double>::quiet_NaN();
    }
  }
  j["constraints"] = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < e.constraint_names.size(); ++k) {
    j["constraints"][e.constraint_names[k]] = e.constraints[k];
  }
  j["cases"] = nlohmann::ordered_json::object();
  for (const auto& c : e.cases) {
    auto& criteria = j["cases"][c.name] = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < c.criteria.names.size(); ++k) {
      criteria[c.criteria.names[k]] = c.criteria.values[k];
    }
  }
  if (!files.empty()) {
    j["files"] = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < files.size(); ++i) j["files"][e.cases[i].name] = files[i].string();
  }
  // In a batch a design has its own simulated time but no wall time of its own (designs run
  // side by side): wall_time_s is the call's.
  j["simulated_time_s"] = in_batch ? e.simulated_time_s : call.simulated_time_s;
  j["wall_time_s"] = call.wall_time_s;
  if (in_batch) {
    j["batch_simulated_time_s"] = call.simulated_time_s;
    j["batch_wall_time_s"] = call.wall_time_s;
  }
  return j;
}

// The designs of --x (or the initial design), each with one value per variable; a warning on
// stderr for a value outside its bounds (it is evaluated all the same).
std::vector<std::vector<double>> CheckedDesigns(const EvaluateArgs& args,
                                                const studies::StudyObjective& objective) {
  const auto& variables = objective.variables();
  std::vector<std::vector<double>> designs = args.designs;
  if (designs.empty()) designs.push_back(objective.initial());
  if (designs.size() > 1 && (!args.out.empty() || !args.write_vehicle.empty())) {
    throw std::invalid_argument(
        std::string("evaluate: ") + (args.out.empty() ? "--write-vehicle" : "--out") +
        " takes one design (one --x); got " + std::to_string(designs.size()));
  }
  for (std::size_t k = 0; k < designs.size(); ++k) {
    const std::vector<double>& x = designs[k];
    const std::string which = designs.size() > 1 ? " (design " + std::to_string(k + 1) + ")" : "";
    if (x.size() != variables.size()) {
      throw std::invalid_argument("evaluate: --x" + which + " has " + std::to_string(x.size()) +
                                  " values; the study has " + std::to_string(variables.size()) +
                                  " variables (" + VariableList(variables) + ")");
    }
    for (std::size_t i = 0; i < x.size(); ++i) {
      // A NaN or infinite design is bad input, not a failed evaluation.
      if (!std::isfinite(x[i])) {
        throw std::invalid_argument("evaluate: --x" + which + ": " + variables[i].name + " = " +
                                    model::FormatShortest(x[i]) + " is not a finite number");
      }
    }
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (x[i] < variables[i].lower || x[i] > variables[i].upper) {
        std::cerr << "vsopt: warning" << which << ": " << variables[i].name << " = "
                  << model::FormatShortest(x[i]) << " is outside its bounds ["
                  << model::FormatShortest(variables[i].lower) << ", "
                  << model::FormatShortest(variables[i].upper) << "]\n";
      }
    }
  }
  return designs;
}

// Several designs: one JSON array, or a table with a row per design.
int PrintDesigns(const EvaluateArgs& args, const studies::StudyObjective& objective,
                 const std::vector<std::vector<double>>& designs,
                 const std::vector<studies::StudyEvaluation>& evaluations, const Throughput& call) {
  const bool all_ok = std::all_of(evaluations.begin(), evaluations.end(),
                                  [](const studies::StudyEvaluation& e) { return e.ok; });
  if (args.json) {
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    for (std::size_t k = 0; k < designs.size(); ++k) {
      j.push_back(EvaluationJson(objective, designs[k], evaluations[k], {}, call, true));
    }
    std::cout << j.dump(2) << '\n';
    return all_ok ? 0 : 1;
  }
  std::cout << "study " << objective.name() << " (" << args.study << "), " << designs.size()
            << " designs\n\n";
  std::vector<std::string> header{"design"};
  for (const auto& v : objective.variables()) header.push_back(v.name);
  header.insert(header.end(), {"objective", "status"});
  Table table(header);
  for (std::size_t k = 0; k < designs.size(); ++k) {
    std::vector<std::string> row{std::to_string(k + 1)};
    for (double v : designs[k]) row.push_back(FormatNumber(v));
    row.push_back(FormatNumber(evaluations[k].objective));
    row.push_back(evaluations[k].ok ? "ok" : "failed: " + evaluations[k].failure_reason);
    table.Add(std::move(row));
  }
  table.Print(std::cout);
  return all_ok ? 0 : 1;
}

// One design for people: the design, the objective and constraints, a table of every criterion
// with a column per case.
int PrintDesign(const EvaluateArgs& args, const studies::StudyObjective& objective,
                const std::vector<double>& x, const studies::StudyEvaluation& e) {
  const auto& variables = objective.variables();
  std::cout << "study " << objective.name() << " (" << args.study << ")\n  design:";
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::cout << (i ? ", " : " ") << variables[i].name << " = " << FormatNumber(x[i]);
  }
  std::cout << '\n';
  if (!e.ok) {
    std::cout << "  status: failed: " << e.failure_reason << '\n';
    return 1;
  }
  if (objective.multi_objective()) {  // one line per objective (docs/interface.md §11)
    for (std::size_t k = 0; k < objective.objective_names().size(); ++k) {
      std::cout << "  objective " << objective.objective_names()[k] << ": "
                << FormatNumber(e.objectives.at(k)) << '\n';
    }
  } else {
    std::cout << "  objective: " << FormatNumber(e.objective) << '\n';
  }
  for (std::size_t k = 0; k < e.constraint_names.size(); ++k) {
    std::cout << "  constraint " << e.constraint_names[k] << ": " << FormatNumber(e.constraints[k])
              << (e.constraints[k] <= 0.0 ? " (satisfied)" : " (VIOLATED)") << '\n';
  }
  std::cout << '\n';
  std::vector<std::string> header{"criterion"};
  for (const auto& c : e.cases) header.push_back(c.name);
  Table table(header);
  if (!e.cases.empty()) {
    for (std::size_t k = 0; k < e.cases.front().criteria.names.size(); ++k) {
      std::vector<std::string> row{e.cases.front().criteria.names[k]};
      for (const auto& c : e.cases) row.push_back(FormatNumber(c.criteria.values[k]));
      table.Add(std::move(row));
    }
  }
  table.Print(std::cout);
  return 0;
}

int RunEvaluate(const EvaluateArgs& args) {
  studies::Study study = studies::LoadStudy(args.study);
  const auto start = std::chrono::steady_clock::now();
  const studies::StudyObjective objective(std::move(study));
  const std::vector<std::vector<double>> designs = CheckedDesigns(args, objective);
  // The outputs, before any simulation: a missing or read-only folder, a file where the folder
  // should be, a vehicle file onto a directory or onto an input.
  if (!args.out.empty()) RequireOutputFolder("--out", args.out);
  if (!args.write_vehicle.empty()) {
    RequireOutputFile("--write-vehicle", args.write_vehicle,
                      {args.study, objective.study().vehicle_file});
  }
  // Several designs (a parametric study, a grid for a contour plot), or one without --out: in
  // lockstep batches, split over the threads (results in the order given, each as if alone).
  // One design with --out: its simulations are kept as they run (no second simulation).
  std::vector<model::Response> responses;
  const std::vector<studies::StudyEvaluation> evaluations =
      args.out.empty() ? objective.EvaluateStudies(designs, args.threads)
                       : std::vector<studies::StudyEvaluation>{objective.EvaluateStudy(
                             designs.front(), [&responses](std::size_t, const model::Response& r) {
                               responses.push_back(r);
                             })};
  Throughput call;
  for (const studies::StudyEvaluation& e : evaluations) call.simulated_time_s += e.simulated_time_s;
  call.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (designs.size() > 1) return PrintDesigns(args, objective, designs, evaluations, call);
  const std::vector<double>& x = designs.front();
  const studies::StudyEvaluation& e = evaluations.front();
  std::vector<std::filesystem::path> files;
  if (!args.out.empty() && e.ok) {
    files = WriteCaseFiles(objective, x, e, responses, args.out);
    if (!args.json) {
      for (const auto& f : files) std::cerr << "wrote " << f.string() << '\n';
    }
  }
  if (!args.write_vehicle.empty()) {
    WriteDesignVehicle(objective, x, "a design evaluated", args.write_vehicle, args.json);
  }
  if (args.json) {
    std::cout << EvaluationJson(objective, x, e, files, call, false).dump(2) << '\n';
    return e.ok ? 0 : 1;
  }
  return PrintDesign(args, objective, x, e);
}

}  // namespace

void AddEvaluate(CLI::App& app, int& status) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* sub = app.add_subcommand(
      "evaluate",
      "Evaluate a study at one design (or several, one --x each): the objective, the "
      "constraints and every criterion per case");
  sub->add_option("--study", args->study,
                  "study file (TOML), e.g. studies/thesis/damper_dirt_road.toml")
      ->required();
  sub->add_option("--x", args->designs,
                  "the design, one value per variable in study order (default: the initial "
                  "design); repeat --x for several designs (a table, or a JSON array)")
      ->delimiter(',');
  sub->add_option("--threads", args->threads,
                  "threads for several designs (default: the machine's cores; 1 uses one core)")
      ->check(WholeNumberIn(1, 4096));
  sub->add_option("--out", args->out,
                  "write each case's time histories to <folder>/<case>.h5 (the layout of "
                  "simulate --out)");
  sub->add_option("--write-vehicle", args->write_vehicle,
                  "write the vehicle at the design as a vehicle file (TOML) to simulate or edit");
  sub->add_flag("--json", args->json,
                "print one JSON object (objective, constraints, cases, status)");
  sub->callback([args, &status] { status = RunEvaluate(*args); });
}

}  // namespace vsopt::cli
