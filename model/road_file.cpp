#include "model/road_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/format.hpp"
#include "model/input_file.hpp"
#include "model/road_generators.hpp"
#include "model/toml_reader.hpp"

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

// Reads `distance_m,height_m` rows; refusals name the road file, key "file", the CSV and the line.
// The CSV is read whole as a regular file (model/input_file.hpp: a FIFO or a folder is refused,
// a UTF-8 byte-order mark dropped); lines may end in CRLF.
void ReadTable(const TableReader& keys, const std::filesystem::path& csv,
               std::vector<double>& distance, std::vector<double>& height) {
  std::string text;
  try {
    text = ReadInputText(csv, "road table");
  } catch (const InputError& e) {
    keys.Fail("file", QuotedPath(csv) + ": " + e.reason());
  }
  std::istringstream in(text);
  auto trim = [](std::string s) {
    const auto first = s.find_first_not_of(" \t\r");
    const auto last = s.find_last_not_of(" \t\r");
    return first == std::string::npos ? std::string() : s.substr(first, last - first + 1);
  };
  std::string line;
  if (!std::getline(in, line) || trim(line) != "distance_m,height_m") {
    keys.Fail("file", QuotedPath(csv) + " line 1: the header must be 'distance_m,height_m'");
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
    const std::string where = QuotedPath(csv) + " line " + std::to_string(number) + ": ";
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
  if (distance.size() < 2) keys.Fail("file", QuotedPath(csv) + " needs at least two points");
}

// One part of a road's length on its sample grid: the key that sets it and its extent in m.
struct Extent {
  std::string_view key;
  double m;
};

// Refuses a grid with too many samples before any memory is spent on it, naming every part and the
// key to change: `spacing` when it was given finer than the type's default (`default_spacing`),
// else the longest part (a lead_in of 1e9 m names lead_in, not length).
void RequireSamples(const TableReader& keys, std::initializer_list<Extent> parts, double spacing,
                    double default_spacing) {
  double total = 0.0;
  const Extent* longest = parts.begin();
  std::string sum;
  for (const Extent& part : parts) {
    total += part.m;
    if (part.m > longest->m) longest = &part;
    if (!sum.empty()) sum += " + ";
    sum.append(part.key);
    sum += ' ';
    sum += FormatShortest(part.m);
    sum += " m";
  }
  if (total / spacing > kMaxRoadSamples) {
    const bool finer = keys.Has("spacing") && spacing < default_spacing;
    keys.Fail(finer ? std::string_view("spacing") : longest->key,
              "the road needs " + FormatShortest(std::ceil(total / spacing)) + " samples (" + sum +
                  " at a spacing of " + FormatShortest(spacing) + " m), more than " +
                  FormatShortest(kMaxRoadSamples));
  }
}

constexpr auto kPositive = NumberRange::Positive();
constexpr auto kNonNegative = NumberRange::NonNegative();

// How a road is read: relative table paths start at base_dir; a random road's `seed` is replaced
// by `seed` when it is set (a study case's seeds, a suite's instances: docs/interface.md §10).
struct ReadContext {
  std::filesystem::path base_dir;
  std::optional<std::uint64_t> seed;
};

std::uint64_t ReadSeed(const TableReader& keys, const ReadContext& context,
                       std::uint64_t fallback) {
  const auto own = static_cast<std::uint64_t>(
      keys.Integer("seed", static_cast<std::int64_t>(fallback), IntegerRange::AtLeast(0)));
  return context.seed.value_or(own);
}

RoadProfile ReadIso8608(TableReader& keys, const ReadContext& context) {
  keys.Allow({"type", "class", "gd_n0", "waviness", "length", "seed", "n_min", "n_max", "lead_in",
              "spacing"});
  Iso8608Spec spec;
  if (keys.Has("class") && keys.Has("gd_n0")) keys.Fail("gd_n0", "give class or gd_n0, not both");
  if (keys.Has("class")) {
    const std::string letter = keys.Choice("class", {"A", "B", "C", "D", "E", "F", "G", "H"});
    spec.gd_n0_m3 = Iso8608ClassGdN0(letter[0]);
  } else if (keys.Has("gd_n0")) {
    spec.gd_n0_m3 = keys.Number("gd_n0", kPositive);
  } else {
    keys.Fail("class", "missing (give class = \"A\"..\"H\" or gd_n0 in m^3)");
  }
  spec.waviness = keys.Number("waviness", spec.waviness, kPositive);
  spec.length_m = keys.Number("length", spec.length_m, kPositive);
  spec.seed = ReadSeed(keys, context, spec.seed);
  spec.n_min = keys.Number("n_min", spec.n_min, kPositive);
  spec.n_max = keys.Number("n_max", spec.n_max, kPositive);
  if (spec.n_min >= spec.n_max) keys.Fail("n_min", "must be below n_max");
  spec.lead_in_m = keys.Number("lead_in", spec.lead_in_m, kNonNegative);
  spec.spacing_m = keys.Number("spacing", 0.0, kPositive);
  const double spacing =
      spec.spacing_m > 0.0 ? spec.spacing_m : std::min(0.01, 1.0 / (10.0 * spec.n_max));
  if (spec.spacing_m > 0.0 && !(2.0 * spec.n_max * spec.spacing_m < 1.0)) {
    keys.Fail("spacing", "must be below 1 / (2 n_max) (aliasing)");
  }
  RequireSamples(keys, {{"lead_in", spec.lead_in_m}, {"length", spec.length_m}}, spacing,
                 std::min(0.01, 1.0 / (10.0 * spec.n_max)));
  if (spec.n_max * spec.length_m < 1.0) keys.Fail("length", "too short for n_max: no component");
  return MakeIso8608(spec);
}

RoadProfile ReadDirtRoad(TableReader& keys, const ReadContext& context) {
  keys.Allow({"type", "length", "seed", "lead_in", "spacing"});
  DirtRoadSpec spec;
  spec.length_m = keys.Number("length", spec.length_m, kPositive);
  spec.seed = ReadSeed(keys, context, spec.seed);
  spec.lead_in_m = keys.Number("lead_in", spec.lead_in_m, kNonNegative);
  spec.spacing_m = keys.Number("spacing", 0.0, kPositive);
  if (spec.spacing_m > 0.0 && !(2.0 * 10.0 * spec.spacing_m < 1.0)) {
    keys.Fail("spacing", "must be below 1 / (2 n_max) = 0.05 m (aliasing)");
  }
  RequireSamples(keys, {{"lead_in", spec.lead_in_m}, {"length", spec.length_m}},
                 spec.spacing_m > 0.0 ? spec.spacing_m : 0.01, 0.01);
  return MakeDirtRoad(spec);
}

RoadProfile ReadBelgianPaving(TableReader& keys, const ReadContext& context) {
  keys.Allow({"type", "length", "seed", "lead_in", "spacing", "pitch", "pitch_jitter",
              "height_sigma", "joint_width", "joint_depth"});
  BelgianPavingSpec spec;
  spec.length_m = keys.Number("length", spec.length_m, kPositive);
  spec.seed = ReadSeed(keys, context, spec.seed);
  spec.lead_in_m = keys.Number("lead_in", spec.lead_in_m, kNonNegative);
  spec.spacing_m = keys.Number("spacing", spec.spacing_m, kPositive);
  spec.sett_pitch_m = keys.Number("pitch", spec.sett_pitch_m, kPositive);
  spec.pitch_jitter_m = keys.Number("pitch_jitter", spec.pitch_jitter_m, kNonNegative);
  spec.sett_height_sigma_m = keys.Number("height_sigma", spec.sett_height_sigma_m, kNonNegative);
  spec.joint_width_m = keys.Number("joint_width", spec.joint_width_m, kPositive);
  spec.joint_depth_m = keys.Number("joint_depth", spec.joint_depth_m, kNonNegative);
  if (!(spec.sett_pitch_m - spec.pitch_jitter_m > spec.joint_width_m)) {
    keys.Fail("pitch_jitter", "pitch - pitch_jitter must exceed joint_width");
  }
  if (!(2.0 * spec.undulation_n_max * spec.spacing_m < 1.0)) {
    keys.Fail("spacing", "must be below 0.5 m (the undulation's Nyquist limit)");
  }
  RequireSamples(keys, {{"lead_in", spec.lead_in_m}, {"length", spec.length_m}}, spec.spacing_m,
                 BelgianPavingSpec{}.spacing_m);
  return MakeBelgianPaving(spec);
}

RoadProfile ReadDitch(TableReader& keys, const ReadContext&) {
  keys.Allow({"type", "depth", "length", "lead_in", "run_out", "spacing"});
  DitchSpec spec;
  spec.depth_m = keys.Number("depth", kPositive);
  spec.length_m = keys.Number("length", kPositive);
  spec.lead_in_m = keys.Number("lead_in", spec.lead_in_m, kNonNegative);
  spec.run_out_m = keys.Number("run_out", spec.run_out_m, kNonNegative);
  spec.spacing_m = keys.Number("spacing", spec.spacing_m, kPositive);
  RequireSamples(
      keys, {{"lead_in", spec.lead_in_m}, {"length", spec.length_m}, {"run_out", spec.run_out_m}},
      spec.spacing_m, DitchSpec{}.spacing_m);
  return MakeDitch(spec);
}

RoadProfile ReadHalfRound(TableReader& keys, const ReadContext&) {
  keys.Allow({"type", "height", "lead_in", "run_out", "spacing"});
  HalfRoundSpec spec;
  spec.height_m = keys.Number("height", kPositive);
  spec.lead_in_m = keys.Number("lead_in", spec.lead_in_m, kNonNegative);
  spec.run_out_m = keys.Number("run_out", spec.run_out_m, kNonNegative);
  spec.spacing_m = keys.Number("spacing", spec.spacing_m, kPositive);
  RequireSamples(
      keys,
      {{"lead_in", spec.lead_in_m}, {"height", 2.0 * spec.height_m}, {"run_out", spec.run_out_m}},
      spec.spacing_m, HalfRoundSpec{}.spacing_m);
  return MakeHalfRound(spec);
}

RoadProfile ReadTableRoad(TableReader& keys, const ReadContext& context) {
  keys.Allow({"type", "file", "lead_in", "run_out", "spacing"});
  const std::string name = keys.String("file");
  const double lead_in = keys.Number("lead_in", 0.0, kNonNegative);
  const double run_out = keys.Number("run_out", 0.0, kNonNegative);
  const double spacing = keys.Number("spacing", 0.0, kPositive);
  const std::filesystem::path csv = context.base_dir / name;
  std::vector<double> distance;
  std::vector<double> height;
  ReadTable(keys, csv, distance, height);
  const double span = distance.back() - distance.front();
  // The grid MakeTable uses: the given spacing, else the table's smallest point spacing (no
  // finer than span / kMaxTableSamples).
  double automatic = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < distance.size(); ++i) {
    automatic = std::min(automatic, distance[i] - distance[i - 1]);
  }
  automatic = std::max(automatic, span / kMaxTableSamples);
  RequireSamples(keys, {{"lead_in", lead_in}, {"file", span}, {"run_out", run_out}},
                 spacing > 0.0 ? spacing : automatic, automatic);
  std::ostringstream description;
  description << "table " << name << ": " << distance.size() << " points over " << span
              << " m, after " << lead_in << " m level";
  return MakeTable(distance, height, lead_in, run_out, spacing, description.str());
}

// Every road type: a new one is a row here and its reader above. A random type reads `seed`.
struct RoadType {
  std::string_view name;
  RoadProfile (*read)(TableReader& keys, const ReadContext& context);
  bool random;
};
constexpr RoadType kRoadTypes[] = {
    {"iso8608", ReadIso8608, true},
    {"dirt_road", ReadDirtRoad, true},
    {"belgian_paving", ReadBelgianPaving, true},
    {"ditch", ReadDitch, false},
    {"half_round", ReadHalfRound, false},
    {"table", ReadTableRoad, false},
};

const RoadType& TypeOf(const TableReader& keys) {
  std::vector<std::string_view> names;
  for (const RoadType& type : kRoadTypes) names.push_back(type.name);
  const std::string type = keys.Choice("type", names);
  for (const RoadType& t : kRoadTypes) {
    if (t.name == type) return t;
  }
  throw std::logic_error("road_file: no reader for the road type " + type);
}

}  // namespace

RoadProfile ParseRoad(std::string_view toml_text, const std::string& file,
                      const std::filesystem::path& base_dir, std::optional<std::uint64_t> seed) {
  const toml::table table = ParseToml(toml_text, file);
  TableReader keys(table, file, "");  // the keys are those of the type (RoadType::read)
  const RoadType& type = TypeOf(keys);
  try {
    return type.read(keys, {base_dir, seed});
  } catch (const std::invalid_argument& e) {
    // A generator's own refusal of a combination the checks above do not foresee.
    throw InputError(file, "type", e.what());
  }
}

RoadProfile LoadRoad(const std::filesystem::path& file, std::optional<std::uint64_t> seed) {
  return ParseRoad(ReadInputFile(file, "road"), file.string(), file.parent_path(), seed);
}

std::optional<std::uint64_t> RoadSeed(const std::filesystem::path& file) {
  const std::string text = ReadInputFile(file, "road");
  const toml::table table = ParseToml(text, file.string());
  const TableReader keys(table, file.string(), "");
  if (!TypeOf(keys).random) return std::nullopt;
  // Every random type's default seed is 1 (model/road_generators.hpp).
  return static_cast<std::uint64_t>(keys.Integer("seed", 1, IntegerRange::AtLeast(0)));
}

std::optional<std::filesystem::path> RoadTableFile(const std::filesystem::path& file) {
  const std::string text = ReadInputFile(file, "road");
  const toml::table table = ParseToml(text, file.string());
  const TableReader keys(table, file.string(), "");
  if (TypeOf(keys).read != ReadTableRoad) return std::nullopt;
  return file.parent_path() / keys.String("file");
}

}  // namespace vsopt::model
