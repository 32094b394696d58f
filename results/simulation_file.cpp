#include "results/simulation_file.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace vsopt::results {
namespace {

constexpr double kKmhPerMps = 3.6;

struct Signal {
  const char* name;
  bool required;
};

// The per-axle signals, in the order of AxleResponse's members.
using AxleMember = std::vector<double> model::AxleResponse::*;
struct AxleSignal {
  const char* name;
  bool required;
  AxleMember member;
};
constexpr std::array<AxleSignal, 8> kAxleSignals = {{
    {"tyre_force", true, &model::AxleResponse::tyre_force},
    {"tyre_deflection", false, &model::AxleResponse::tyre_deflection},
    {"suspension_deflection", true, &model::AxleResponse::suspension_deflection},
    {"suspension_velocity", false, &model::AxleResponse::suspension_velocity},
    {"suspension_force", false, &model::AxleResponse::suspension_force},
    {"bump_stop_force", false, &model::AxleResponse::bump_stop_force},
    {"wheel_travel", false, &model::AxleResponse::wheel_travel},
    {"road_height", true, &model::AxleResponse::road_height},
}};

using BodyMember = std::vector<double> model::Response::*;
struct BodySignal {
  const char* name;
  bool required;
  BodyMember member;
};
constexpr std::array<BodySignal, 6> kBodySignals = {{
    {"time", true, &model::Response::time},
    {"driver_acceleration", true, &model::Response::driver_acceleration},
    {"body_displacement", true, &model::Response::body_displacement},
    {"body_pitch", true, &model::Response::body_pitch},
    {"body_acceleration", false, &model::Response::body_acceleration},
    {"pitch_acceleration", false, &model::Response::pitch_acceleration},
}};

// Attributes of /simulation that are not criteria.
constexpr std::array<std::string_view, 12> kReserved = {
    "dt",      "output_dt", "speed_kmh", "speed_mps",   "samples",         "n_axles",
    "vehicle", "road",      "road_file", "tyre_models", "criterion_names", "vehicle_file"};

bool IsReservedName(std::string_view name) {
  return std::find(kReserved.begin(), kReserved.end(), name) != kReserved.end();
}

// True when the signal is to be written; throws when its length is wrong.
bool CheckSignal(const std::vector<double>& signal, std::size_t samples, bool required,
                 const std::string& where) {
  if (signal.size() == samples) return true;
  if (signal.empty() && !required) return false;
  throw std::invalid_argument("WriteSimulation: " + where + " has " +
                              std::to_string(signal.size()) + " values, time has " +
                              std::to_string(samples));
}

bool IsReserved(std::string_view name, const SimulationMetadata& metadata) {
  if (IsReservedName(name)) return true;
  return std::any_of(metadata.extra.begin(), metadata.extra.end(),
                     [&](const auto& kv) { return kv.first == name; });
}

}  // namespace

void WriteSimulation(const std::filesystem::path& path, const model::Response& response,
                     const model::Criteria& criteria, const SimulationMetadata& metadata) {
  // Everything is checked before the file exists.
  const std::size_t samples = response.time.size();
  for (const BodySignal& s : kBodySignals) {
    CheckSignal(response.*s.member, samples, s.required, s.name);
  }
  for (std::size_t k = 0; k < response.axles.size(); ++k) {
    for (const AxleSignal& s : kAxleSignals) {
      CheckSignal(response.axles[k].*s.member, samples, s.required,
                  "axle_" + std::to_string(k + 1) + "/" + s.name);
    }
  }
  if (criteria.names.size() != criteria.values.size()) {
    throw std::invalid_argument("WriteSimulation: " + std::to_string(criteria.names.size()) +
                                " criterion names for " + std::to_string(criteria.values.size()) +
                                " values");
  }
  for (const std::string& name : criteria.names) {
    if (name.empty() || IsReserved(name, metadata)) {
      throw std::invalid_argument("WriteSimulation: criterion name '" + name +
                                  "' clashes with an attribute of /simulation");
    }
  }
  for (const auto& [key, value] : metadata.extra) {
    if (IsReservedName(key)) {
      throw std::invalid_argument("WriteSimulation: extra metadata key '" + key +
                                  "' clashes with an attribute of /simulation");
    }
  }

  hdf5::File file = hdf5::File::Create(path);
  WriteFileMetadata(file, metadata.file, "simulation");
  hdf5::Group simulation = file.CreateGroup("simulation");
  simulation.SetDouble("dt", response.dt_s);
  simulation.SetDouble("output_dt", response.output_dt_s);
  simulation.SetDouble("speed_kmh", response.speed_mps * kKmhPerMps);
  simulation.SetDouble("speed_mps", response.speed_mps);
  simulation.SetInt("samples", static_cast<std::int64_t>(samples));
  simulation.SetInt("n_axles", static_cast<std::int64_t>(response.axles.size()));
  simulation.SetString("vehicle", metadata.vehicle);
  simulation.SetString("vehicle_file", metadata.vehicle_file);
  simulation.SetString("road", metadata.road);
  simulation.SetString("road_file", metadata.road_file);
  simulation.SetString("tyre_models", response.tyre_models);
  for (const auto& [key, value] : metadata.extra) simulation.SetString(key, value);
  simulation.SetStrings("criterion_names", criteria.names);
  for (std::size_t i = 0; i < criteria.names.size(); ++i) {
    simulation.SetDouble(criteria.names[i], criteria.values[i]);
  }
  for (const BodySignal& s : kBodySignals) {
    if (!(response.*s.member).empty() || s.required) {
      simulation.WriteDoubles(s.name, response.*s.member);
    }
  }
  for (std::size_t k = 0; k < response.axles.size(); ++k) {
    hdf5::Group axle = simulation.CreateGroup("axle_" + std::to_string(k + 1));
    const model::AxleResponse& a = response.axles[k];
    for (const AxleSignal& s : kAxleSignals) {
      if (!(a.*s.member).empty() || s.required) axle.WriteDoubles(s.name, a.*s.member);
    }
    if (k < response.static_tyre_force.size()) {
      axle.SetDouble("static_tyre_force", response.static_tyre_force[k]);
    }
    if (k < response.static_suspension_deflection.size()) {
      axle.SetDouble("static_suspension_deflection", response.static_suspension_deflection[k]);
    }
    if (k < response.static_suspension_force.size()) {
      axle.SetDouble("static_suspension_force", response.static_suspension_force[k]);
    }
  }
  file.Commit();
}

SimulationFile ReadSimulation(const std::filesystem::path& path) {
  const hdf5::File file = hdf5::File::Open(path);
  SimulationFile out;
  out.metadata.file = ReadFileMetadata(file, "simulation");
  const hdf5::Group simulation = file.OpenGroup("simulation");
  model::Response& r = out.response;
  r.dt_s = simulation.GetDouble("dt");
  r.output_dt_s = simulation.GetDouble("output_dt");
  r.speed_mps = simulation.GetDouble("speed_mps");
  out.speed_kmh = simulation.GetDouble("speed_kmh");
  r.tyre_models = simulation.GetString("tyre_models");
  out.metadata.vehicle = simulation.GetString("vehicle");
  out.metadata.vehicle_file = simulation.GetString("vehicle_file");
  out.metadata.road = simulation.GetString("road");
  out.metadata.road_file = simulation.GetString("road_file");
  out.criteria.names = simulation.GetStrings("criterion_names");
  for (const std::string& name : out.criteria.names) {
    out.criteria.values.push_back(simulation.GetDouble(name));
  }
  for (const std::string& name : simulation.AttributeNames()) {
    if (IsReservedName(name) || std::find(out.criteria.names.begin(), out.criteria.names.end(),
                                          name) != out.criteria.names.end()) {
      continue;
    }
    out.metadata.extra.emplace_back(name, simulation.GetString(name));
  }
  for (const BodySignal& s : kBodySignals) {
    if (s.required || simulation.Has(s.name)) r.*s.member = simulation.ReadDoubles(s.name);
  }
  const std::int64_t n_axles = simulation.GetInt("n_axles");
  for (std::int64_t k = 1; k <= n_axles; ++k) {
    const hdf5::Group axle = simulation.OpenGroup("axle_" + std::to_string(k));
    model::AxleResponse& a = r.axles.emplace_back();
    for (const AxleSignal& s : kAxleSignals) {
      if (s.required || axle.Has(s.name)) a.*s.member = axle.ReadDoubles(s.name);
    }
    if (axle.HasAttribute("static_tyre_force")) {
      r.static_tyre_force.push_back(axle.GetDouble("static_tyre_force"));
    }
    if (axle.HasAttribute("static_suspension_deflection")) {
      r.static_suspension_deflection.push_back(axle.GetDouble("static_suspension_deflection"));
    }
    if (axle.HasAttribute("static_suspension_force")) {
      r.static_suspension_force.push_back(axle.GetDouble("static_suspension_force"));
    }
  }
  return out;
}

}  // namespace vsopt::results
