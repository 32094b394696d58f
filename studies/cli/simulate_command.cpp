// vsopt simulate: one vehicle over one or more road cases (docs/interface.md §1, §4).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "model/criteria.hpp"
#include "model/equilibrium.hpp"
#include "model/format.hpp"
#include "model/input_error.hpp"
#include "model/modes.hpp"
#include "model/road_file.hpp"
#include "model/run_limits.hpp"
#include "model/simulation.hpp"
#include "model/vehicle_file.hpp"
#include "results/simulation_file.hpp"
#include "studies/cli/checks.hpp"
#include "studies/cli/commands.hpp"
#include "studies/cli/format.hpp"
#include "studies/cli/run_metadata.hpp"

namespace vsopt::cli {
namespace {

struct SimulateArgs {
  std::string vehicle;
  std::vector<std::string> roads;
  std::vector<double> speeds_kmh;
  double dt_s = 1e-3;
  std::optional<double> duration_s;  // default: until the front axle reaches the road's end
  std::string out;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool json = false;
};

struct RoadCase {
  std::string label;  // "dirt_road @ 40 km/h"
  std::string road;   // the road's description
  double speed_kmh = 0.0;
  std::size_t samples = 0;
  model::Response response;  // the time histories, with --out only
  model::Criteria criteria;
};

// "40" rather than "40.00": speeds are typed by people in whole km/h.
std::string SpeedLabel(double speed_kmh) {
  std::ostringstream out;
  out << speed_kmh;
  return out.str();
}

void CheckArguments(const SimulateArgs& args) {
  if (args.speeds_kmh.size() != args.roads.size() && args.speeds_kmh.size() != 1) {
    throw std::invalid_argument("simulate: give one --speed for every --road (" +
                                std::to_string(args.roads.size()) + " roads, " +
                                std::to_string(args.speeds_kmh.size()) + " speeds) or one for all");
  }
  if ((args.json || !args.out.empty()) && args.roads.size() != 1) {
    throw std::invalid_argument("simulate: --json and --out take exactly one --road");
  }
  for (double speed : args.speeds_kmh) {
    if (!(speed > 0.0 && speed <= model::kMaxSpeedKmh)) {
      throw std::invalid_argument(
          "simulate: --speed must be in (0, " + model::FormatShortest(model::kMaxSpeedKmh) +
          "] km/h (no road vehicle is faster), got " + model::FormatShortest(speed));
    }
  }
  if (!(args.dt_s > 0.0) || args.dt_s > 0.01) {
    throw std::invalid_argument("simulate: --dt must be in (0, 0.01] s");
  }
  if (args.duration_s && !(*args.duration_s > 0.0 && std::isfinite(*args.duration_s))) {
    throw std::invalid_argument("simulate: --duration must be > 0 s and finite, got " +
                                model::FormatShortest(*args.duration_s));
  }
}

// Each run before any runs (model/run_limits.hpp): enough samples for the criteria, a number of
// steps a run can take and, with --out (which keeps the histories), the memory they need; the
// output path. InputError naming the road file and --speed or --duration.
void CheckRuns(const SimulateArgs& args, const model::Vehicle& vehicle,
               const std::vector<model::RoadProfile>& roads,
               const model::SimulationOptions& options) {
  for (std::size_t i = 0; i < roads.size(); ++i) {
    const double speed_kmh = args.speeds_kmh.size() == 1 ? args.speeds_kmh[0] : args.speeds_kmh[i];
    const model::RunPlan plan = model::PlanRun(roads[i], static_cast<int>(vehicle.axles.size()),
                                               model::KmhToMps(speed_kmh), options);
    if (auto why = model::RunProblem(plan, speed_kmh, !args.out.empty())) {
      throw InputError(args.roads[i], args.duration_s ? "--duration" : "--speed", *why);
    }
  }
  if (!args.out.empty()) {
    std::vector<std::filesystem::path> inputs = {args.vehicle};
    inputs.insert(inputs.end(), args.roads.begin(), args.roads.end());
    RequireOutputFile("--out", args.out, inputs);
  }
}

// What simulate says about the vehicle beside the criteria.
struct VehicleFacts {
  model::StaticEquilibrium equilibrium;
  std::string tyre_models;  // "disc,disc,disc", front first
};

VehicleFacts FactsOf(const model::Vehicle& vehicle) {
  VehicleFacts facts{model::SolveStaticEquilibrium(vehicle), ""};
  for (const model::Axle& a : vehicle.axles) {
    facts.tyre_models += (facts.tyre_models.empty() ? "" : ",") +
                         std::string(a.tyre.model == model::TyreModel::kDisc ? "disc" : "point");
  }
  return facts;
}

// The one road case of --json.
nlohmann::ordered_json SimulationJson(const SimulateArgs& args, const model::Vehicle& vehicle,
                                      const VehicleFacts& facts, const RoadCase& c) {
  nlohmann::ordered_json j;
  j["vehicle"] = vehicle.name;
  j["road"] = c.road;
  j["speed_kmh"] = c.speed_kmh;
  j["dt"] = args.dt_s;
  j["samples"] = c.samples;
  j["tyre_models"] = facts.tyre_models;
  auto& criteria = j["criteria"] = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < c.criteria.names.size(); ++k) {
    criteria[c.criteria.names[k]] = c.criteria.values[k];
  }
  // What the text form prints above the table, front axle first.
  j["static_tyre_force_N"] = facts.equilibrium.tyre_force;
  j["static_suspension_force_N"] = facts.equilibrium.suspension_force;
  j["modes"] = nlohmann::ordered_json::array();
  for (const model::Mode& mode : model::LinearModes(vehicle)) {
    j["modes"].push_back({{"name", mode.name},
                          {"frequency_hz", mode.frequency_hz},
                          {"damping_ratio", mode.damping_ratio}});
  }
  return j;
}

// For people: the vehicle, each case's road, the static loads and the modes, then a table of
// every criterion with a column per case.
void PrintSimulations(const SimulateArgs& args, const model::Vehicle& vehicle,
                      const VehicleFacts& facts, const std::vector<RoadCase>& cases) {
  std::cout << "vehicle " << vehicle.name << ": " << vehicle.axles.size() << " axles, sprung mass "
            << FormatNumber(vehicle.body_mass_kg) << " kg; dt " << FormatNumber(args.dt_s * 1e3)
            << " ms\n";
  for (std::size_t i = 0; i < cases.size(); ++i) {
    std::cout << "  " << cases[i].label << ": " << cases[i].road << ", " << cases[i].samples
              << " samples, tyres " << facts.tyre_models << '\n';
  }
  std::cout << "  static suspension loads:";
  for (std::size_t k = 0; k < vehicle.axles.size(); ++k) {
    std::cout << (k ? ", " : " ") << FormatNumber(facts.equilibrium.suspension_force[k] / 1e3);
  }
  std::cout << " kN (front first)\n  modes:";
  const auto modes = model::LinearModes(vehicle);
  for (std::size_t m = 0; m < modes.size(); ++m) {
    std::cout << (m ? ", " : " ") << modes[m].name << " " << FormatNumber(modes[m].frequency_hz)
              << " Hz (damping " << FormatNumber(modes[m].damping_ratio) << ")";
  }
  std::cout << "\n\n";
  const auto catalogue = model::CriteriaCatalogue(static_cast<int>(vehicle.axles.size()));
  std::vector<std::string> header{"criterion", "unit"};
  for (const auto& c : cases) header.push_back(c.label);
  Table table(header, 2);
  for (const auto& info : catalogue) {
    std::vector<std::string> row{info.name, info.unit};
    for (const auto& c : cases) row.push_back(FormatNumber(c.criteria.Get(info.name)));
    table.Add(std::move(row));
  }
  table.Print(std::cout);
}

int RunSimulate(const SimulateArgs& args) {
  CheckArguments(args);
  // Every input is read and checked before any simulation runs.
  const model::Vehicle vehicle = model::LoadVehicle(args.vehicle);
  std::vector<model::RoadProfile> roads;
  for (const auto& road : args.roads) roads.push_back(model::LoadRoad(road));

  model::SimulationOptions options;
  options.dt_s = args.dt_s;
  options.duration_s = args.duration_s;
  CheckRuns(args, vehicle, roads, options);
  std::vector<RoadCase> cases;
  for (std::size_t i = 0; i < roads.size(); ++i) {
    RoadCase c;
    c.speed_kmh = args.speeds_kmh.size() == 1 ? args.speeds_kmh[0] : args.speeds_kmh[i];
    c.label = std::filesystem::path(args.roads[i]).stem().string() + " @ " +
              SpeedLabel(c.speed_kmh) + " km/h";
    c.road = roads[i].description();
    // With a second thread, the disc envelope is computed beside the run, which follows it (the
    // same values; bench/README.md, "The envelope beside the run"). The road is moved, not
    // copied: nothing below reads it but through `prepared`.
    const model::PreparedRoad prepared(std::move(roads[i]), vehicle,
                                       args.threads > 1 ? model::PreparedRoad::Envelopes::kAlongside
                                                        : model::PreparedRoad::Envelopes::kFirst);
    const double speed = model::KmhToMps(c.speed_kmh);
    const model::CriteriaPlan plan =
        model::PlanCriteria(static_cast<int>(vehicle.axles.size()), prepared, speed, options);
    // The criteria stream as the run goes; the histories are kept only to be written.
    c.criteria = model::SimulateCriteria(vehicle, prepared, speed, options, plan,
                                         args.out.empty() ? nullptr : &c.response);
    c.samples = plan.samples();
    cases.push_back(std::move(c));
  }
  const VehicleFacts facts = FactsOf(vehicle);

  if (!args.out.empty()) {
    results::SimulationMetadata metadata;
    metadata.vehicle = vehicle.name;
    metadata.vehicle_file = args.vehicle;
    metadata.road = cases[0].road;
    metadata.road_file = args.roads[0];
    metadata.file = RunMetadata();
    results::WriteSimulation(args.out, cases[0].response, cases[0].criteria, metadata);
    if (!args.json) std::cerr << "wrote " << args.out << '\n';
  }
  if (args.json) {
    std::cout << SimulationJson(args, vehicle, facts, cases[0]).dump(2) << '\n';
  } else {
    PrintSimulations(args, vehicle, facts, cases);
  }
  return 0;
}

}  // namespace

void AddSimulate(CLI::App& app, int& status) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* sub = app.add_subcommand(
      "simulate",
      "Simulate a vehicle over one or more roads and print every criterion.\n"
      "Several --road/--speed pairs give one table with a column per road case.");
  sub->add_option("--vehicle", args->vehicle,
                  "vehicle file (TOML), e.g. model/vehicles/apc6x6.toml")
      ->required();
  sub->add_option("--road", args->roads,
                  "road file (TOML), e.g. model/roads/dirt_road.toml; repeatable")
      ->required();
  sub->add_option("--speed", args->speeds_kmh,
                  "forward speed in km/h; one per --road, or one for all")
      ->required();
  sub->add_option("--dt", args->dt_s, "RK4 time step in s")->capture_default_str();
  sub->add_option(
      "--duration", args->duration_s,
      "simulated time in s (default: until the front axle reaches the end of the road)");
  sub->add_option("--out", args->out, "write the time histories to this HDF5 file (one road only)");
  sub->add_option("--threads", args->threads,
                  "threads: with 2 or more the road's disc envelope is computed beside the run "
                  "(the same results; default: the cores this process may use; 1 uses one core)")
      ->check(WholeNumberIn(1, 4096));
  sub->add_flag("--json", args->json,
                "print one JSON object (criteria, samples) instead of the table");
  sub->callback([args, &status] { status = RunSimulate(*args); });
}

}  // namespace vsopt::cli
