#include "model/vehicle_file.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

#include "model/equilibrium.hpp"
#include "model/format.hpp"
#include "model/output_file.hpp"
#include "model/toml_reader.hpp"
#include "model/vehicle_rules.hpp"

namespace vsopt::model {
namespace {

// A characteristic table: `coordinate` breakpoints (at least two, strictly increasing) and as many
// `force` values.
Characteristic ReadCurve(const TableReader& table, std::string_view coordinate) {
  std::vector<double> x = table.Numbers(coordinate, ArrayRule::Increasing(2));
  std::vector<double> y = table.Numbers("force", ArrayRule::SizeOf(x.size(), coordinate));
  return Characteristic(std::move(x), std::move(y));
}

Tyre ReadTyre(const TableReader& table) {
  Tyre tyre;
  tyre.force = ReadCurve(table, "deflection");
  const bool disc = table.Choice("model", {"point", "disc"}) == "disc";
  tyre.model = disc ? TyreModel::kDisc : TyreModel::kPoint;
  // The envelope radius: needed by the disc model, kept (unused) by the point model.
  if (disc || table.Has("radius")) tyre.radius_m = table.Number("radius", NumberRange::Positive());
  tyre.damping_n_s_per_m = table.Number("damping", 0.0, NumberRange::NonNegative());
  return tyre;
}

Axle ReadAxle(const TableReader& table) {
  Axle axle;
  axle.x_m = table.Number("x");
  axle.unsprung_mass_kg = table.Number("unsprung_mass", NumberRange::Positive());
  axle.spring = ReadCurve(table.Table("spring", {"compression", "force"}), "compression");
  axle.damper = ReadCurve(table.Table("damper", {"velocity", "force"}), "velocity");
  if (auto b = table.OptionalTable("bump_stop", {"compression", "force"})) {
    axle.bump_stop = ReadCurve(*b, "compression");
  }
  axle.tyre = ReadTyre(table.Table("tyre", {"deflection", "force", "model", "radius", "damping"}));
  if (auto arm = table.OptionalTable("arm", {"length", "pivot_height"})) {
    axle.arm =
        TrailingArm{arm->Number("length", NumberRange::Positive()), arm->Number("pivot_height")};
  }
  return axle;
}

}  // namespace

Vehicle ParseVehicle(std::string_view toml_text, const std::string& file) {
  const toml::table root = ParseToml(toml_text, file);
  const TableReader top(root, file, "", {"name", "description", "body", "driver", "axles"});
  Vehicle v;
  v.name = top.String("name");
  v.description = top.Text("description");
  const TableReader body = top.Table("body", {"mass", "pitch_inertia"});
  v.body_mass_kg = body.Number("mass", NumberRange::Positive());
  v.pitch_inertia_kg_m2 = body.Number("pitch_inertia", NumberRange::Positive());
  v.driver_x_m = top.Table("driver", {"x"}).Number("x");
  const auto axles =
      top.Tables("axles", {"x", "unsprung_mass", "spring", "damper", "tyre", "bump_stop", "arm"}, 1,
                 static_cast<std::size_t>(kMaxAxles));
  for (const TableReader& axle : axles) v.axles.push_back(ReadAxle(axle));
  // Whatever the per-key checks cannot see (axle order, arm geometry, ...), then what makes it a
  // passive suspension on a plausible road vehicle (model/vehicle_rules.hpp).
  for (auto rule : {Problem, PassiveProblem, PlausibilityProblem}) {
    if (auto problem = rule(v)) {
      const auto colon = problem->find(": ");
      top.Fail(problem->substr(0, colon),
               colon == std::string::npos ? "invalid" : problem->substr(colon + 2));
    }
  }
  // It must stand at rest, not far down on its springs or tyres: every simulation starts from
  // its static equilibrium.
  StaticEquilibrium rest;
  try {
    rest = SolveStaticEquilibrium(v);
  } catch (const StaticEquilibriumError& e) {
    top.Fail(e.axle() < 0 ? "axles" : IndexedKey("axles", static_cast<std::size_t>(e.axle())),
             e.what());
  }
  for (std::size_t k = 0; k < v.axles.size(); ++k) {
    const auto sits = [&](const char* part, const char* what, double travel) {
      if (std::abs(travel) <= kMaxStaticTravelM) return;
      top.Fail(IndexedKey("axles", k) + "." + part + ".force",
               "at rest the " + std::string(what) + " is " + FormatRounded(travel) +
                   " m, more than " + FormatShortest(kMaxStaticTravelM) +
                   " m: too soft for the load (forces in kN where N was meant?)");
    };
    sits("spring", "static suspension compression", rest.suspension_compression[k]);
    sits("tyre", "static tyre deflection", rest.tyre_deflection[k]);
  }
  return v;
}

Vehicle LoadVehicle(const std::filesystem::path& file) {
  return ParseVehicle(ReadInputFile(file, "vehicle"), file.string());
}

namespace {

// A float as TOML reads it back: "1" would read back as an integer (accepted too, but "1.0" says
// what it is).
std::string Number(double value) {
  std::string text = FormatShortest(value);
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}

std::string Numbers(const std::vector<double>& values) {
  std::string text = "[";
  for (std::size_t i = 0; i < values.size(); ++i) text += (i ? ", " : "") + Number(values[i]);
  return text + "]";
}

std::string Quoted(const std::string& text) {
  std::ostringstream out;
  out << toml::value<std::string>(text);  // TOML's own escaping
  return out.str();
}

void Curve(std::ostringstream& out, const char* table, const char* coordinate, const char* unit,
           const Characteristic& c) {
  out << "[axles." << table << "]\n"
      << coordinate << " = " << Numbers(c.x()) << "  # " << unit << "\n"
      << "force = " << Numbers(c.y()) << "  # N\n";
}

}  // namespace

std::string FormatVehicle(const Vehicle& vehicle, std::string_view header) {
  std::ostringstream out;
  std::istringstream lines{std::string(header)};
  for (std::string line; std::getline(lines, line);) out << "# " << line << '\n';
  out << "name = " << Quoted(vehicle.name) << '\n';
  if (!vehicle.description.empty()) out << "description = " << Quoted(vehicle.description) << '\n';
  out << "\n[body]\nmass = " << Number(vehicle.body_mass_kg) << "  # kg\n"
      << "pitch_inertia = " << Number(vehicle.pitch_inertia_kg_m2) << "  # kg m^2\n"
      << "\n[driver]\nx = " << Number(vehicle.driver_x_m) << "  # m\n";
  for (const Axle& a : vehicle.axles) {
    out << "\n[[axles]]\nx = " << Number(a.x_m) << "  # m\n"
        << "unsprung_mass = " << Number(a.unsprung_mass_kg) << "  # kg\n";
    Curve(out, "spring", "compression", "m", a.spring);
    if (a.bump_stop) Curve(out, "bump_stop", "compression", "m", *a.bump_stop);
    Curve(out, "damper", "velocity", "m/s", a.damper);
    Curve(out, "tyre", "deflection", "m", a.tyre.force);
    out << "model = " << (a.tyre.model == TyreModel::kDisc ? "\"disc\"" : "\"point\"") << '\n';
    if (a.tyre.model == TyreModel::kDisc || a.tyre.radius_m > 0.0) {
      out << "radius = " << Number(a.tyre.radius_m) << "  # m\n";
    }
    if (a.tyre.damping_n_s_per_m != 0.0) {
      out << "damping = " << Number(a.tyre.damping_n_s_per_m) << "  # N s/m\n";
    }
    if (a.arm) {
      out << "[axles.arm]\nlength = " << Number(a.arm->length_m) << "  # m\n"
          << "pivot_height = " << Number(a.arm->pivot_height_m) << "  # m\n";
    }
  }
  return out.str();
}

void WriteVehicle(const std::filesystem::path& file, const Vehicle& vehicle,
                  std::string_view header) {
  WriteFileAtomically(file, FormatVehicle(vehicle, header), "vehicle file");
}

}  // namespace vsopt::model
