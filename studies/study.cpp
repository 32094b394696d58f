#include "studies/study.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <limits>
#include <set>

#include "model/format.hpp"
#include "model/random.hpp"
#include "model/road_file.hpp"
#include "model/run_limits.hpp"
#include "model/toml_reader.hpp"
#include "model/vehicle_file.hpp"
#include "studies/design_rules.hpp"

namespace vsopt::studies {
namespace {

using model::FormatShortest;
using model::IntegerRange;
using model::NumberRange;
using model::TableReader;

constexpr double kMaxOutputStep_s = 1e-3;

// The name, description and time step at the top of the file.
void ReadHeader(const TableReader& top, Study& study) {
  study.name = top.String("name");
  study.description = top.Text("description");
  study.dt_s = top.Number("dt", study.dt_s, NumberRange::Positive().AtMost(0.1));
  study.output_every =
      static_cast<int>(top.Integer("output_every", study.output_every,
                                   IntegerRange::Between(1, std::numeric_limits<int>::max())));
  // The comfort weightings need output samples at 1 kHz or more (ISO 2631-1 Wk and BS 6841 Wb
  // are band-limited at 100 Hz; model/criteria refuses slower sampling).
  if (study.dt_s * study.output_every > kMaxOutputStep_s * (1.0 + 1e-12)) {
    top.Fail(
        top.Has("output_every") ? "output_every" : "dt",
        "the output step dt * output_every = " + FormatShortest(study.dt_s * study.output_every) +
            " s is longer than the 0.001 s (1 kHz) the comfort criteria need");
  }
}

// window_start_s and window_end_s of [criteria] or of a case, over `window`.
model::CriteriaWindow ReadWindow(const TableReader& r, model::CriteriaWindow window) {
  window.start_s = r.Number("window_start_s", window.start_s, NumberRange::NonNegative());
  window.end_s = r.Number("window_end_s", window.end_s, NumberRange::Finite());
  if (!(window.end_s > window.start_s)) {
    r.Fail(r.Has("window_end_s") ? "window_end_s" : "window_start_s",
           "the window must end after it starts (start " + FormatShortest(window.start_s) +
               " s, end " + FormatShortest(window.end_s) + " s)");
  }
  return window;
}

// [criteria]: the default window of every case.
model::CriteriaWindow ReadCriteria(const TableReader& top) {
  const auto criteria = top.OptionalTable("criteria", {"window_start_s", "window_end_s"});
  return criteria ? ReadWindow(*criteria, {}) : model::CriteriaWindow{};
}

// seeds, statistic and k of a case (docs/interface.md §10); whether its road is random is checked
// when the roads are read (ReadRoads).
void ReadSeeds(const TableReader& r, StudyCase& c) {
  if (r.Has("seeds")) {
    for (const std::int64_t seed :
         r.Integers("seeds", model::ArrayRule::Unique(1), IntegerRange::AtLeast(0))) {
      c.seeds.push_back(static_cast<std::uint64_t>(seed));
    }
  } else {
    for (const std::string_view key : {"statistic", "k"}) {
      if (r.Has(key)) r.Fail(key, "needs seeds (the road realisations it is taken over)");
    }
    return;
  }
  if (r.OptionalChoice("statistic", {"mean", "mean_plus_std"}) == "mean_plus_std") {
    c.statistic = CaseStatistic::kMeanPlusStd;
    if (c.seeds.size() < 2) r.Fail("statistic", "mean_plus_std needs at least two seeds");
    c.k = r.Number("k", c.k, NumberRange::NonNegative());
  } else if (r.Has("k")) {
    r.Fail("k", "is for statistic = \"mean_plus_std\"");
  }
}

std::vector<TableReader> CaseTables(const TableReader& top) {
  return top.Tables("cases",
                    {"name", "road", "speed_kmh", "weight", "window_start_s", "window_end_s",
                     "duration_s", "seeds", "statistic", "k"},
                    1);
}

std::vector<StudyCase> ReadCases(const TableReader& top, const std::vector<TableReader>& tables,
                                 const std::filesystem::path& base_dir,
                                 const model::CriteriaWindow& window) {
  std::vector<StudyCase> cases;
  std::set<std::string> names;
  for (const TableReader& r : tables) {
    StudyCase c;
    c.name = r.String("name");
    if (c.name.find('/') != std::string::npos) r.Fail("name", "must not contain '/'");
    if (!names.insert(c.name).second) r.Fail("name", "duplicate case name \"" + c.name + "\"");
    c.road_file = base_dir / r.String("road");
    c.speed_kmh = r.Number("speed_kmh", NumberRange::Positive().AtMost(model::kMaxSpeedKmh));
    c.weight = r.Number("weight", c.weight, NumberRange::NonNegative());
    c.window = ReadWindow(r, window);
    c.duration_s = r.OptionalNumber("duration_s", NumberRange::Positive());
    ReadSeeds(r, c);
    cases.push_back(std::move(c));
  }
  double weight_sum = 0.0;
  for (const auto& c : cases) weight_sum += c.weight;
  if (!(weight_sum > 0.0)) top.Fail("cases", "the case weights sum to zero");
  return cases;
}

GradientSettings ReadGradient(const TableReader& top) {
  GradientSettings gradient;
  const auto r = top.OptionalTable("gradient", {"scheme", "step"});
  if (!r) return gradient;
  if (r->OptionalChoice("scheme", {"forward", "central"}) == "central") {
    gradient.scheme = optimisers::FiniteDifferenceScheme::kCentral;
  }
  gradient.step = r->Number("step", gradient.step, NumberRange::Positive());
  return gradient;
}

// [stop]: the stopping criteria of the study's runs, every key of the one stopping table
// (optimisers::StoppingTable), each value checked and its errors worded by it as for --set stop.
optimisers::StoppingCriteria ReadStop(const TableReader& top) {
  optimisers::StoppingCriteria stop;
  const auto& table = optimisers::StoppingTable();
  const std::vector<std::string> keys = table.Keys();
  const std::vector<std::string_view> key_views(keys.begin(), keys.end());
  const auto r = top.OptionalTable("stop", key_views);
  if (!r) return stop;
  for (const optimisers::OptionInfo& option : table.List(stop)) {
    if (!r->Has(option.key)) continue;
    std::string text;
    if (option.type == "integer") {
      text = std::to_string(r->Integer(option.key));
    } else if (option.type == "boolean") {
      text = r->Bool(option.key, false) ? "true" : "false";
    } else if (option.type == "text") {
      text = r->String(option.key);
    } else {
      text = FormatShortest(r->Number(option.key));
    }
    try {
      table.Set(stop, option.key, text);
    } catch (const optimisers::OptionError& e) {
      r->Fail(option.key, e.reason());
    }
  }
  return stop;
}

StudyVariable ReadVariable(const TableReader& r, const model::Vehicle& vehicle,
                           double default_step) {
  StudyVariable v;
  v.variable.name = r.String("name");
  try {
    v.target = ParseTarget(r.String("target"));
  } catch (const std::invalid_argument& e) {
    r.Fail("target", e.what());
  }
  if (auto why = TargetProblem(v.target, vehicle)) r.Fail("target", *why);
  v.variable.lower = r.Number("lower");
  v.variable.upper = r.Number("upper");
  if (!(v.variable.lower < v.variable.upper)) {
    r.Fail("upper", "must be greater than lower (" + FormatShortest(v.variable.lower) + "), got " +
                        FormatShortest(v.variable.upper));
  }
  v.variable.initial =
      r.Number("initial", NumberRange::Between(v.variable.lower, v.variable.upper));
  v.variable.fd_step = r.Number("fd_step", default_step,
                                NumberRange::Positive().Below(v.variable.upper - v.variable.lower));
  return v;
}

std::vector<StudyVariable> ReadVariables(const TableReader& top, const model::Vehicle& vehicle,
                                         double default_step) {
  std::vector<StudyVariable> variables;
  for (const TableReader& r :
       top.Tables("variables", {"name", "target", "lower", "upper", "initial", "fd_step"}, 1)) {
    StudyVariable v = ReadVariable(r, vehicle, default_step);
    for (const StudyVariable& before : variables) {
      if (before.variable.name == v.variable.name) {
        r.Fail("name", "duplicate variable name \"" + v.variable.name + "\"");
      }
      if (v.target.Overlaps(before.target)) {
        r.Fail("target", "\"" + v.target.path + "\" sets the same parameter as variable \"" +
                             before.variable.name + "\" (\"" + before.target.path + "\")");
      }
    }
    variables.push_back(std::move(v));
  }
  return variables;
}

// What the objective terms and constraints may name: the criteria and the cases.
struct Names {
  std::set<std::string> criteria;
  std::set<std::string> cases;

  std::string Criterion(const TableReader& r) const {
    std::string name = r.String("criterion");
    if (!criteria.contains(name)) {
      r.Fail("criterion", "unknown criterion \"" + name + "\" (see `vsopt list criteria`)");
    }
    return name;
  }
  std::optional<std::string> Case(const TableReader& r) const {
    auto name = r.OptionalString("case");
    if (name && !cases.contains(*name)) r.Fail("case", "no case named \"" + *name + "\"");
    return name;
  }
};

// The terms of an objective: the tables [[<owner>.<key>]] (at least one), weights >= 0 and not
// all 0.
std::vector<ObjectiveTerm> ReadTerms(const TableReader& owner, std::string_view key,
                                     const Names& names) {
  std::vector<ObjectiveTerm> terms;
  for (const TableReader& r : owner.Tables(key, {"criterion", "weight", "case", "normalise"}, 1)) {
    ObjectiveTerm t;
    t.criterion = names.Criterion(r);
    // As case weights: a negative weight would reward what the term measures.
    t.weight = r.Number("weight", t.weight, NumberRange::NonNegative());
    t.case_name = names.Case(r);
    t.normalise = r.Bool("normalise", t.normalise);
    terms.push_back(std::move(t));
  }
  double weight_sum = 0.0;
  for (const auto& t : terms) weight_sum += t.weight;
  if (!(weight_sum > 0.0)) owner.Fail(key, "the weights sum to zero");
  return terms;
}

// [[objectives]] (docs/interface.md §11): two or more, names unique, a reference on all or none.
std::vector<NamedObjective> ReadObjectives(const TableReader& top, const Names& names) {
  std::vector<NamedObjective> objectives;
  std::set<std::string> seen;
  const std::vector<TableReader> tables = top.Tables("objectives", {"name", "terms", "reference"});
  for (const TableReader& r : tables) {
    NamedObjective o;
    o.name = r.String("name");
    if (!seen.insert(o.name).second) r.Fail("name", "duplicate objective \"" + o.name + "\"");
    o.terms = ReadTerms(r, "terms", names);
    o.reference = r.OptionalNumber("reference");
    if (o.reference.has_value() != tables.front().Has("reference")) {
      r.Fail("reference",
             "given on some objectives only: the reference point needs one value "
             "per objective (or none: the objectives at the initial design)");
    }
    objectives.push_back(std::move(o));
  }
  if (objectives.size() < 2) {
    top.Fail("objectives",
             "one objective: a multi-objective study has two or more (a single "
             "objective is [[objective]])");
  }
  return objectives;
}

// The objective: [[objective]], or [[objectives]] with an optional scalarisation.
void ReadGoals(const TableReader& top, const Names& names, Study& study) {
  if (top.Has("objectives")) {
    if (top.Has("objective")) {
      top.Fail("objective", "a study has [[objective]] or [[objectives]], not both");
    }
    study.objectives = ReadObjectives(top, names);
  } else {
    study.objective = ReadTerms(top, "objective", names);
  }
  const std::optional<std::string> scalarisation =
      top.OptionalChoice("scalarisation", {"weighted_sum"});
  if (scalarisation && study.objectives.empty()) {
    top.Fail("scalarisation", "a single-objective study has nothing to scalarise");
  }
  if (!scalarisation) {
    if (top.Has("weights")) top.Fail("weights", "needs scalarisation = \"weighted_sum\"");
    return;
  }
  study.weights =
      top.Numbers("weights", model::ArrayRule::SizeOf(study.objectives.size(), "objectives"),
                  NumberRange::NonNegative());
  double sum = 0.0;
  for (const double w : study.weights) sum += w;
  if (!(sum > 0.0)) top.Fail("weights", "the weights sum to zero");
}

std::vector<StudyConstraint> ReadConstraints(const TableReader& top, const Names& names) {
  std::vector<StudyConstraint> constraints;
  for (const TableReader& r : top.Tables("constraints", {"criterion", "upper", "lower", "case"})) {
    StudyConstraint c;
    c.criterion = names.Criterion(r);
    c.upper = r.OptionalNumber("upper");
    c.lower = r.OptionalNumber("lower");
    if (!c.upper && !c.lower) r.Fail("upper", "missing (a constraint needs upper and/or lower)");
    if (c.upper && c.lower && !(*c.lower < *c.upper)) {
      r.Fail("upper", "must be greater than lower (" + FormatShortest(*c.lower) + "), got " +
                          FormatShortest(*c.upper));
    }
    c.case_name = names.Case(r);
    constraints.push_back(std::move(c));
  }
  return constraints;
}

// The base vehicle and the initial design must be valid designs (DesignProblem is stricter than
// the vehicle reader on purpose: see design_rules.hpp).
void CheckDesigns(const Study& study) {
  if (auto why = DesignProblem(study.vehicle)) {
    const auto colon = why->find(": ");
    throw InputError(study.vehicle_file.string(), why->substr(0, colon),
                     colon == std::string::npos ? *why : why->substr(colon + 2));
  }
  std::vector<Target> targets;
  for (const auto& v : study.variables) targets.push_back(v.target);
  const std::string file = study.file.string();
  model::Vehicle initial;
  try {
    initial = ApplyTargets(study.vehicle, targets, study.initial());
  } catch (const InvalidDesign& e) {
    throw InputError(file, "variables", std::string("the initial design: ") + e.what());
  }
  if (auto why = DesignProblem(initial)) {
    throw InputError(file, "variables", "the initial design is not a valid vehicle: " + *why);
  }
}

// Every road, read (and generated) now so that its errors come before any simulation; a road
// file named by several cases with one seed is read once. A case's seeds replace its road's, and
// an instance other than 1 re-seeds every random road (docs/interface.md §10).
void ReadRoads(const TableReader& top, Study& study) {
  struct Read {
    std::filesystem::path file;
    std::optional<std::uint64_t> seed;  // nullopt: not random
  };
  std::vector<Read> read;
  for (std::size_t i = 0; i < study.cases.size(); ++i) {
    StudyCase& c = study.cases[i];
    const auto normal = c.road_file.lexically_normal();
    std::vector<std::optional<std::uint64_t>> seeds;
    const std::optional<std::uint64_t> own = model::RoadSeed(c.road_file);
    if (!c.seeds.empty() && !own) {
      top.Fail(model::IndexedKey("cases", i) + ".seeds",
               "the road '" + c.road_file.string() + "' is not random (it takes no seed)");
    }
    if (c.seeds.empty()) {
      seeds.push_back(own);
    } else {
      seeds.assign(c.seeds.begin(), c.seeds.end());
    }
    c.road_indices.clear();
    for (auto seed : seeds) {
      if (seed) seed = InstanceSeed(study.instance, *seed);
      std::size_t k = 0;
      while (k < read.size() && !(read[k].file == normal && read[k].seed == seed)) ++k;
      if (k == read.size()) {
        read.push_back({normal, seed});
        study.roads.push_back(model::LoadRoad(c.road_file, seed));
      }
      c.road_indices.push_back(k);
    }
  }
}

// Every case's run, now that its road is known: a speed and a length the model represents, and a
// criteria window inside the run (docs/file_formats.md, "What a run must be").
void CheckRuns(const TableReader& top, const std::vector<TableReader>& case_tables,
               const Study& study) {
  const auto criteria = top.OptionalTable("criteria", {"window_start_s", "window_end_s"});
  const int n_axles = static_cast<int>(study.vehicle.axles.size());
  for (std::size_t i = 0; i < study.cases.size(); ++i) {
    const StudyCase& c = study.cases[i];
    const TableReader& r = case_tables[i];
    model::SimulationOptions options;
    options.dt_s = study.dt_s;
    options.output_every = study.output_every;
    options.duration_s = c.duration_s;
    // Each realisation of the case's road (its seeds) is a run of its own; the shortest decides.
    model::RunPlan plan;
    bool first = true;
    for (const std::size_t k : c.road_indices) {
      const model::RunPlan each =
          model::PlanRun(study.roads[k], n_axles, model::KmhToMps(c.speed_kmh), options);
      if (auto why = model::RunProblem(each, c.speed_kmh)) {
        r.Fail(c.duration_s ? "duration_s" : "speed_kmh", *why);
      }
      if (first || each.duration_s < plan.duration_s) plan = each;
      first = false;
    }
    // The key that set each end of the window: the case's own, else [criteria]'s.
    auto fail_window = [&](std::string_view key, const std::string& reason) {
      if (r.Has(key) || !criteria || !criteria->Has(key)) r.Fail(key, reason);
      criteria->Fail(key, reason);
    };
    const std::string run =
        "the run of case \"" + c.name + "\" lasts " + model::FormatRounded(plan.duration_s) + " s" +
        (c.duration_s ? "" : " (its road at " + FormatShortest(c.speed_kmh) + " km/h)");
    const double slack = 0.5 * study.dt_s * study.output_every;
    if (!(c.window.start_s < plan.duration_s)) {
      fail_window("window_start_s", "the criteria window starts at " +
                                        FormatShortest(c.window.start_s) +
                                        " s, after the end: " + run);
    }
    if (std::isfinite(c.window.end_s) && c.window.end_s > plan.duration_s + slack) {
      fail_window("window_end_s", "the criteria window ends at " + FormatShortest(c.window.end_s) +
                                      " s, after the end: " + run);
    }
  }
}

}  // namespace

std::vector<double> Study::initial() const {
  std::vector<double> x;
  x.reserve(variables.size());
  for (const auto& v : variables) x.push_back(v.variable.initial);
  return x;
}

std::uint64_t InstanceSeed(int instance, std::uint64_t seed) {
  if (instance == 1) return seed;
  const auto k = static_cast<std::uint64_t>(instance);
  return model::MixSeed(model::MixSeed(k) ^ seed) >> 1;  // below 2^63
}

Study LoadStudy(const std::filesystem::path& file, int instance) {
  return ParseStudy(model::ReadInputFile(file, "study"), file, file.parent_path(), instance);
}

Study ParseStudy(std::string_view toml_text, const std::filesystem::path& file,
                 const std::filesystem::path& base_dir, int instance) {
  if (instance < 1) {
    throw std::invalid_argument("ParseStudy: instance " + std::to_string(instance) + " < 1");
  }
  const toml::table root = model::ParseToml(toml_text, file.string());
  const TableReader top(
      root, file.string(), "",
      {"name", "description", "vehicle", "dt", "output_every", "criteria", "cases", "gradient",
       "stop", "variables", "objective", "objectives", "scalarisation", "weights", "constraints"});
  Study study;
  study.file = file;
  study.instance = instance;
  ReadHeader(top, study);
  // The vehicle first: targets and criteria depend on its axles.
  study.vehicle_file = base_dir / top.String("vehicle");
  study.vehicle = model::LoadVehicle(study.vehicle_file);
  const std::vector<TableReader> case_tables = CaseTables(top);
  study.cases = ReadCases(top, case_tables, base_dir, ReadCriteria(top));
  study.gradient = ReadGradient(top);
  study.stop = ReadStop(top);
  study.variables = ReadVariables(top, study.vehicle, study.gradient.step);
  Names names;
  for (const auto& c : model::CriteriaCatalogue(static_cast<int>(study.vehicle.axles.size()))) {
    names.criteria.insert(c.name);
  }
  for (const auto& c : study.cases) names.cases.insert(c.name);
  ReadGoals(top, names, study);
  study.constraints = ReadConstraints(top, names);
  CheckDesigns(study);
  ReadRoads(top, study);
  CheckRuns(top, case_tables, study);
  return study;
}

optimisers::HarnessOptions HarnessOptionsFor(const Study& study, optimisers::HarnessOptions base) {
  base.fd_scheme = study.gradient.scheme;
  const long budget = base.stopping.max_evaluations;  // not a [stop] key: --budget sets it
  base.stopping = study.stop;
  base.stopping.max_evaluations = budget;
  base.weights = study.weights;
  return base;
}

}  // namespace vsopt::studies
