#include "model/road_file.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "model/road_generators.hpp"

// Keys per type (defaults in brackets; lengths in m; every key not listed is refused):
//   iso8608:        class (A..H) or gd_n0 (m^3), waviness [2], length [1000], seed [1],
//                   n_min [0.01], n_max [10], lead_in [0], spacing [auto, see MakeIso8608]
//   dirt_road:      length [1000], seed [1], lead_in [0], spacing [auto]
//   belgian_paving: length [500], seed [1], lead_in [0], spacing [0.005], pitch [0.20],
//                   pitch_jitter [0.03], height_sigma [0.008], joint_width [0.020],
//                   joint_depth [0.010]
//   ditch:          depth, length, lead_in [20], run_out [30], spacing [0.002]
//   half_round:     height (the radius), lead_in [20], run_out [30], spacing [0.002]
//   table:          file, lead_in [0], run_out [0], spacing [the smallest point spacing]
namespace vsopt::model {
namespace {

constexpr const char* kKnownTypes = "iso8608, dirt_road, belgian_paving, ditch, half_round, table";

// Typed, checked access to the keys of one road table; every refusal names the file and the key.
class Keys {
 public:
  Keys(const toml::table& table, std::string file) : table_(table), file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& reason) const {
    throw InputError(file_, key, reason);
  }

  void RefuseUnknown(const std::string& type, const std::set<std::string>& allowed) const {
    for (const auto& [key, node] : table_) {
      const std::string name(key.str());
      if (!allowed.contains(name)) {
        std::string known;
        for (const auto& k : allowed) known += (known.empty() ? "" : ", ") + k;
        Fail(name, "unknown key for type \"" + type + "\" (known: " + known + ")");
      }
    }
  }

  bool Has(const std::string& key) const { return table_.contains(key); }

  // A finite number (TOML float or integer); `minimum` and `strict` bound it from below.
  double Number(const std::string& key, double fallback, double minimum, bool strict,
                bool required = false) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) {
      if (required) Fail(key, "missing (required)");
      return fallback;
    }
    double value = 0.0;
    if (const auto* f = node->as_floating_point()) {
      value = f->get();
    } else if (const auto* i = node->as_integer()) {
      value = static_cast<double>(i->get());
    } else {
      Fail(key, "must be a number");
    }
    if (!std::isfinite(value)) Fail(key, "must be finite");
    if (strict ? !(value > minimum) : !(value >= minimum)) {
      std::ostringstream bound;
      bound << (strict ? "must be > " : "must be >= ") << minimum << ", not " << value;
      Fail(key, bound.str());
    }
    return value;
  }
  double Positive(const std::string& key, double fallback, bool required = false) const {
    return Number(key, fallback, 0.0, true, required);
  }
  double NonNegative(const std::string& key, double fallback) const {
    return Number(key, fallback, 0.0, false);
  }

  std::uint64_t Seed(std::uint64_t fallback) const {
    const toml::node* node = table_.get("seed");
    if (node == nullptr) return fallback;
    const auto* i = node->as_integer();
    if (i == nullptr) Fail("seed", "must be an integer");
    if (i->get() < 0) Fail("seed", "must be >= 0");
    return static_cast<std::uint64_t>(i->get());
  }

  std::string String(const std::string& key) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) Fail(key, "missing (required)");
    const auto* s = node->as_string();
    if (s == nullptr) Fail(key, "must be a string");
    return s->get();
  }

 private:
  const toml::table& table_;
  std::string file_;
};

// The path in quotes (built by appending: "'" + std::string trips GCC 12's -Wrestrict).
std::string Quoted(const std::filesystem::path& path) {
  std::string quoted(1, '\'');
  quoted += path.string();
  quoted += '\'';
  return quoted;
}

// Reads `distance_m,height_m` rows; refusals name the road file, key "file", the CSV and the line.
void ReadTable(const Keys& keys, const std::filesystem::path& csv, std::vector<double>& distance,
               std::vector<double>& height) {
  std::ifstream in(csv);
  if (!in) keys.Fail("file", "cannot open " + Quoted(csv));
  auto trim = [](std::string s) {
    const auto first = s.find_first_not_of(" \t\r");
    const auto last = s.find_last_not_of(" \t\r");
    return first == std::string::npos ? std::string() : s.substr(first, last - first + 1);
  };
  std::string line;
  if (!std::getline(in, line) || trim(line) != "distance_m,height_m") {
    keys.Fail("file", Quoted(csv) + " line 1: the header must be 'distance_m,height_m'");
  }
  auto parse = [](std::string field, double& out) {
    const auto first = field.find_first_not_of(" \t");
    if (first == std::string::npos) return false;
    const auto last = field.find_last_not_of(" \t");
    const char* begin = field.data() + first;
    const char* end = field.data() + last + 1;
    const auto [ptr, ec] = std::from_chars(begin, end, out);
    return ec == std::errc() && ptr == end && std::isfinite(out);
  };
  for (int number = 2; std::getline(in, line); ++number) {
    line = trim(line);
    if (line.empty()) continue;
    const std::string where = Quoted(csv) + " line " + std::to_string(number) + ": ";
    const auto comma = line.find(',');
    double d = 0.0;
    double h = 0.0;
    if (comma == std::string::npos || !parse(line.substr(0, comma), d) ||
        !parse(line.substr(comma + 1), h)) {
      keys.Fail("file",
                where + "expected two finite numbers 'distance_m,height_m', got '" + line + "'");
    }
    if (!distance.empty() && !(d > distance.back())) {
      keys.Fail("file", where + "distance must be strictly increasing");
    }
    distance.push_back(d);
    height.push_back(h);
  }
  if (distance.size() < 2) keys.Fail("file", Quoted(csv) + " needs at least two points");
}

// Refuses a grid with too many samples before any memory is spent on it.
void RequireSamples(const Keys& keys, const std::string& key, double extent, double spacing) {
  if (extent / spacing > kMaxRoadSamples) {
    std::ostringstream reason;
    reason << "the road needs " << extent / spacing << " samples, more than " << kMaxRoadSamples;
    keys.Fail(key, reason.str());
  }
}

RoadProfile Build(const toml::table& table, const std::string& file,
                  const std::filesystem::path& base_dir) {
  const Keys keys(table, file);
  const std::string type = keys.String("type");
  if (type == "iso8608") {
    keys.RefuseUnknown(type, {"type", "class", "gd_n0", "waviness", "length", "seed", "n_min",
                              "n_max", "lead_in", "spacing"});
    Iso8608Spec spec;
    if (keys.Has("class") && keys.Has("gd_n0")) keys.Fail("gd_n0", "give class or gd_n0, not both");
    if (keys.Has("class")) {
      const std::string letter = keys.String("class");
      if (letter.size() != 1 || letter[0] < 'A' || letter[0] > 'H') {
        keys.Fail("class", "unknown ISO 8608 class \"" + letter + "\" (A, B, C, D, E, F, G, H)");
      }
      spec.gd_n0_m3 = Iso8608ClassGdN0(letter[0]);
    } else if (keys.Has("gd_n0")) {
      spec.gd_n0_m3 = keys.Positive("gd_n0", 0.0);
    } else {
      keys.Fail("class", "missing (give class = \"A\"..\"H\" or gd_n0 in m^3)");
    }
    spec.waviness = keys.Positive("waviness", spec.waviness);
    spec.length_m = keys.Positive("length", spec.length_m);
    spec.seed = keys.Seed(spec.seed);
    spec.n_min = keys.Positive("n_min", spec.n_min);
    spec.n_max = keys.Positive("n_max", spec.n_max);
    if (spec.n_min >= spec.n_max) keys.Fail("n_min", "must be below n_max");
    spec.lead_in_m = keys.NonNegative("lead_in", spec.lead_in_m);
    spec.spacing_m = keys.Positive("spacing", 0.0);
    const double spacing =
        spec.spacing_m > 0.0 ? spec.spacing_m : std::min(0.01, 1.0 / (10.0 * spec.n_max));
    if (spec.spacing_m > 0.0 && !(2.0 * spec.n_max * spec.spacing_m < 1.0)) {
      keys.Fail("spacing", "must be below 1 / (2 n_max) (aliasing)");
    }
    RequireSamples(keys, "length", spec.length_m, spacing);
    if (spec.n_max * spec.length_m < 1.0) keys.Fail("length", "too short for n_max: no component");
    return MakeIso8608(spec);
  }
  if (type == "dirt_road") {
    keys.RefuseUnknown(type, {"type", "length", "seed", "lead_in", "spacing"});
    DirtRoadSpec spec;
    spec.length_m = keys.Positive("length", spec.length_m);
    spec.seed = keys.Seed(spec.seed);
    spec.lead_in_m = keys.NonNegative("lead_in", spec.lead_in_m);
    spec.spacing_m = keys.Positive("spacing", 0.0);
    if (spec.spacing_m > 0.0 && !(2.0 * 10.0 * spec.spacing_m < 1.0)) {
      keys.Fail("spacing", "must be below 1 / (2 n_max) = 0.05 m (aliasing)");
    }
    RequireSamples(keys, "length", spec.length_m, spec.spacing_m > 0.0 ? spec.spacing_m : 0.01);
    return MakeDirtRoad(spec);
  }
  if (type == "belgian_paving") {
    keys.RefuseUnknown(type, {"type", "length", "seed", "lead_in", "spacing", "pitch",
                              "pitch_jitter", "height_sigma", "joint_width", "joint_depth"});
    BelgianPavingSpec spec;
    spec.length_m = keys.Positive("length", spec.length_m);
    spec.seed = keys.Seed(spec.seed);
    spec.lead_in_m = keys.NonNegative("lead_in", spec.lead_in_m);
    spec.spacing_m = keys.Positive("spacing", spec.spacing_m);
    spec.sett_pitch_m = keys.Positive("pitch", spec.sett_pitch_m);
    spec.pitch_jitter_m = keys.NonNegative("pitch_jitter", spec.pitch_jitter_m);
    spec.sett_height_sigma_m = keys.NonNegative("height_sigma", spec.sett_height_sigma_m);
    spec.joint_width_m = keys.Positive("joint_width", spec.joint_width_m);
    spec.joint_depth_m = keys.NonNegative("joint_depth", spec.joint_depth_m);
    if (!(spec.sett_pitch_m - spec.pitch_jitter_m > spec.joint_width_m)) {
      keys.Fail("pitch_jitter", "pitch - pitch_jitter must exceed joint_width");
    }
    if (!(2.0 * spec.undulation_n_max * spec.spacing_m < 1.0)) {
      keys.Fail("spacing", "must be below 0.5 m (the undulation's Nyquist limit)");
    }
    RequireSamples(keys, "length", spec.lead_in_m + spec.length_m, spec.spacing_m);
    return MakeBelgianPaving(spec);
  }
  if (type == "ditch") {
    keys.RefuseUnknown(type, {"type", "depth", "length", "lead_in", "run_out", "spacing"});
    DitchSpec spec;
    spec.depth_m = keys.Positive("depth", 0.0, true);
    spec.length_m = keys.Positive("length", 0.0, true);
    spec.lead_in_m = keys.NonNegative("lead_in", spec.lead_in_m);
    spec.run_out_m = keys.NonNegative("run_out", spec.run_out_m);
    spec.spacing_m = keys.Positive("spacing", spec.spacing_m);
    RequireSamples(keys, "length", spec.lead_in_m + spec.length_m + spec.run_out_m, spec.spacing_m);
    return MakeDitch(spec);
  }
  if (type == "half_round") {
    keys.RefuseUnknown(type, {"type", "height", "lead_in", "run_out", "spacing"});
    HalfRoundSpec spec;
    spec.height_m = keys.Positive("height", 0.0, true);
    spec.lead_in_m = keys.NonNegative("lead_in", spec.lead_in_m);
    spec.run_out_m = keys.NonNegative("run_out", spec.run_out_m);
    spec.spacing_m = keys.Positive("spacing", spec.spacing_m);
    RequireSamples(keys, "height", spec.lead_in_m + 2.0 * spec.height_m + spec.run_out_m,
                   spec.spacing_m);
    return MakeHalfRound(spec);
  }
  if (type == "table") {
    keys.RefuseUnknown(type, {"type", "file", "lead_in", "run_out", "spacing"});
    const std::string name = keys.String("file");
    const double lead_in = keys.NonNegative("lead_in", 0.0);
    const double run_out = keys.NonNegative("run_out", 0.0);
    const double spacing = keys.Positive("spacing", 0.0);
    const std::filesystem::path csv = base_dir / name;
    std::vector<double> distance;
    std::vector<double> height;
    ReadTable(keys, csv, distance, height);
    const double span = distance.back() - distance.front();
    if (spacing > 0.0) RequireSamples(keys, "spacing", lead_in + span + run_out, spacing);
    std::ostringstream description;
    description << "table " << name << ": " << distance.size() << " points over " << span
                << " m, after " << lead_in << " m level";
    return MakeTable(distance, height, lead_in, run_out, spacing, description.str());
  }
  keys.Fail("type", "unknown road type \"" + type + "\" (known: " + kKnownTypes + ")");
}

}  // namespace

RoadProfile ParseRoad(std::string_view toml_text, const std::string& file,
                      const std::filesystem::path& base_dir) {
  toml::table table;
  try {
    table = toml::parse(toml_text, file);
  } catch (const toml::parse_error& e) {
    std::ostringstream reason;
    reason << "TOML syntax error at line " << e.source().begin.line << ", column "
           << e.source().begin.column << ": " << e.description();
    throw InputError(file, "(syntax)", reason.str());
  }
  try {
    return Build(table, file, base_dir);
  } catch (const std::invalid_argument& e) {
    // A generator's own refusal of a combination the checks above do not foresee.
    throw InputError(file, "type", e.what());
  }
}

RoadProfile LoadRoad(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "(file)", "cannot open the road file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseRoad(text.str(), file.string(), file.parent_path());
}

}  // namespace vsopt::model
