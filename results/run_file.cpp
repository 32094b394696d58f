#include "results/run_file.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <variant>

#include "model/format.hpp"
#include "optimisers/summary_fields.hpp"

namespace vsopt::results {

using optimisers::EvaluationKind;
using optimisers::Summary;
using optimisers::Termination;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string RunWhere(const RunRecord& run) { return "WriteRuns: run '" + run.run_id + "': "; }

void CheckSize(const RunRecord& run, std::string_view what, std::size_t size, std::size_t n) {
  if (size != n) {
    throw std::logic_error(RunWhere(run) + std::string(what) + " has " + std::to_string(size) +
                           " values for " + std::to_string(n) + " variables");
  }
}

void CheckRun(const RunRecord& run) {
  const std::string& id = run.run_id;
  if (id.empty() || id == "." || id == ".." || id.find('/') != std::string::npos) {
    throw std::invalid_argument("WriteRuns: bad run id '" + id +
                                "' (an HDF5 name: not empty, no '/', not '.' or '..')");
  }
  if (run.seed > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
    throw std::invalid_argument(RunWhere(run) + "seed " + std::to_string(run.seed) +
                                " does not fit int64");
  }
  if (run.instance < 1) {
    throw std::invalid_argument(RunWhere(run) + "instance " + std::to_string(run.instance) +
                                " < 1");
  }
  const optimisers::Summary& s = run.summary;
  const std::size_t rows = s.history.rows.size();
  if (s.n_evaluations != static_cast<long>(rows)) {
    throw std::logic_error(RunWhere(run) + "n_evaluations is " + std::to_string(s.n_evaluations) +
                           " but the history has " + std::to_string(rows) +
                           " rows (one row per counted evaluation, docs/interface.md §6)");
  }
  const std::size_t n = s.variable_names.size();
  CheckSize(run, "lower", s.lower.size(), n);
  CheckSize(run, "upper", s.upper.size(), n);
  CheckSize(run, "x_initial", s.x_initial.size(), n);
  if (!s.x_best.empty()) CheckSize(run, "x_best", s.x_best.size(), n);
  if (s.criteria_best.size() != s.criterion_names.size() && !s.criteria_best.empty()) {
    throw std::logic_error(RunWhere(run) + "criteria_best has " +
                           std::to_string(s.criteria_best.size()) + " values for " +
                           std::to_string(s.criterion_names.size()) + " criteria");
  }
  const std::size_t n_objectives = s.objective_names.size();
  if (n_objectives == 1) {
    throw std::logic_error(RunWhere(run) +
                           "one objective name: a multi-objective run has two or "
                           "more, a single-objective run none");
  }
  if (!s.weights.empty() && s.weights.size() != n_objectives) {
    throw std::logic_error(RunWhere(run) + std::to_string(s.weights.size()) + " weights for " +
                           std::to_string(n_objectives) + " objectives");
  }
  const optimisers::Front& front = s.front;
  if (front.x.size() != front.f.size() ||
      (!front.reference_point.empty() && front.reference_point.size() != n_objectives)) {
    throw std::logic_error(RunWhere(run) + "front of " + std::to_string(front.f.size()) +
                           " points, " + std::to_string(front.x.size()) + " designs and a " +
                           std::to_string(front.reference_point.size()) +
                           "-value reference point for " + std::to_string(n_objectives) +
                           " objectives");
  }
  for (std::size_t i = 0; i < front.f.size(); ++i) {
    CheckSize(run, "front design " + std::to_string(i), front.x[i].size(), n);
    if (front.f[i].size() != n_objectives) {
      throw std::logic_error(RunWhere(run) + "front point " + std::to_string(i) + " has " +
                             std::to_string(front.f[i].size()) + " objective values");
    }
  }
  for (const optimisers::HistoryRow& row : s.history.rows) {
    const std::string where = "history row " + std::to_string(&row - s.history.rows.data());
    CheckSize(run, where + " x", row.x.size(), n);
    if (row.objectives.size() != n_objectives) {
      throw std::logic_error(RunWhere(run) + where + " has " +
                             std::to_string(row.objectives.size()) + " objective values for " +
                             std::to_string(n_objectives) + " names");
    }
    // A failed evaluation may have no criteria (written as NaN); any other row has them all.
    if (row.criteria.size() != s.criterion_names.size() && (row.ok || !row.criteria.empty())) {
      throw std::logic_error(RunWhere(run) + where + " has " + std::to_string(row.criteria.size()) +
                             " criteria for " + std::to_string(s.criterion_names.size()) +
                             " names");
    }
  }
}

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
// Spelled out for clang 14 (the fuzz build), which lacks C++20's deduction for aggregates.
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

// A scalar field is an attribute of the run's group, a vector one a dataset (docs/interface.md §6).
void WriteField(hdf5::Group& g, const Summary& s, const optimisers::SummaryField& field) {
  const std::string_view name = field.name;
  std::visit(Overloaded{
                 [&](Termination Summary::*m) { g.SetString(name, optimisers::ToString(s.*m)); },
                 [&](std::string Summary::*m) { g.SetString(name, s.*m); },
                 [&](double Summary::*m) { g.SetDouble(name, s.*m); },
                 [&](long Summary::*m) { g.SetInt(name, s.*m); },
                 [&](std::vector<std::string> Summary::*m) { g.WriteStrings(name, s.*m); },
                 [&](std::vector<double> Summary::*m) {
                   // No best point: NaN for each name, so that the shapes stay those of §6.
                   if ((s.*m).empty() && field.names != nullptr) {
                     g.WriteDoubles(name, std::vector<double>((s.*field.names).size(), kNaN));
                   } else {
                     g.WriteDoubles(name, s.*m);
                   }
                 },
             },
             field.member);
}

void ReadField(const hdf5::Group& g, const optimisers::SummaryField& field, Summary& s) {
  const std::string_view name = field.name;
  std::visit(Overloaded{
                 [&](Termination Summary::*m) {
                   const std::string text = g.GetString(name);
                   const auto value = optimisers::ParseTermination(text);
                   if (!value) {
                     throw hdf5::Error(g.file_name(), g.path() + "@" + std::string(name),
                                       "unknown " + std::string(name) + " '" + text + "'");
                   }
                   s.*m = *value;
                 },
                 [&](std::string Summary::*m) { s.*m = g.GetString(name); },
                 [&](double Summary::*m) { s.*m = g.GetDouble(name); },
                 [&](long Summary::*m) { s.*m = g.GetInt(name); },
                 [&](std::vector<std::string> Summary::*m) { s.*m = g.ReadStrings(name); },
                 [&](std::vector<double> Summary::*m) { s.*m = g.ReadDoubles(name); },
             },
             field.member);
}

// One row per counted evaluation, column by column.
void WriteHistory(hdf5::Group& g, const Summary& s) {
  const std::size_t n = s.variable_names.size();
  const auto& rows = s.history.rows;
  const std::size_t m = rows.size();
  const std::size_t n_criteria = s.criterion_names.size();
  // One column per objective in a multi-objective run (docs/interface.md §11), else one value.
  const std::size_t n_f = std::max<std::size_t>(1, s.objective_names.size());
  std::vector<double> f(m * n_f), violation(m), time(m), x(m * n), criteria(m * n_criteria, kNaN);
  std::vector<std::int64_t> iteration(m), ok(m);
  std::vector<std::string> kind(m), failure(m);
  for (std::size_t i = 0; i < m; ++i) {
    const optimisers::HistoryRow& r = rows[i];
    if (s.objective_names.empty()) {
      f[i] = r.f;
    } else {
      std::copy(r.objectives.begin(), r.objectives.end(),
                f.begin() + static_cast<std::ptrdiff_t>(i * n_f));
    }
    violation[i] = r.constraint_violation;
    time[i] = r.time_s;
    std::copy(r.x.begin(), r.x.end(), x.begin() + static_cast<std::ptrdiff_t>(i * n));
    if (r.criteria.size() == n_criteria) {
      std::copy(r.criteria.begin(), r.criteria.end(),
                criteria.begin() + static_cast<std::ptrdiff_t>(i * n_criteria));
    }
    iteration[i] = r.iteration;
    ok[i] = r.ok ? 1 : 0;
    kind[i] = optimisers::ToString(r.kind);
    failure[i] = r.failure_reason;
  }
  hdf5::Group h = g.CreateGroup("history");
  if (s.objective_names.empty()) {
    h.WriteDoubles("f", f);
  } else {
    h.WriteMatrix("f", m, n_f, f).SetStrings("names", s.objective_names);
  }
  if (!s.weights.empty()) {
    // What the single-objective method minimised (HarnessOptions::weights), row by row.
    std::vector<double> scalar(m);
    for (std::size_t i = 0; i < m; ++i) scalar[i] = rows[i].f;
    h.WriteDoubles("weighted_sum", scalar);
  }
  h.WriteMatrix("x", m, n, x);
  h.WriteInts("iteration", iteration);
  h.WriteStrings("kind", kind);
  h.WriteDoubles("constraint_violation", violation);
  h.WriteMatrix("criteria", m, n_criteria, criteria).SetStrings("names", s.criterion_names);
  h.WriteInts("ok", ok);
  h.WriteStrings("failure_reason", failure);
  h.WriteDoubles("time_s", time);
}

void WriteIterations(hdf5::Group& g, const std::vector<optimisers::IterationRecord>& its) {
  std::vector<std::int64_t> it_index(its.size()), it_evaluations(its.size());
  std::vector<double> it_f(its.size()), it_violation(its.size()), it_step(its.size());
  std::vector<std::string> it_note(its.size());
  for (std::size_t i = 0; i < its.size(); ++i) {
    it_index[i] = its[i].iteration;
    it_evaluations[i] = its[i].evaluations;
    it_f[i] = its[i].f;
    it_violation[i] = its[i].constraint_violation;
    it_step[i] = its[i].step_norm;
    it_note[i] = its[i].note;
  }
  hdf5::Group it = g.CreateGroup("iterations");
  it.WriteInts("iteration", it_index);
  it.WriteInts("evaluations", it_evaluations);
  it.WriteDoubles("f", it_f);
  it.WriteDoubles("constraint_violation", it_violation);
  it.WriteDoubles("step_norm", it_step);
  it.WriteStrings("note", it_note);
}

// A multi-objective run's front (docs/interface.md §11): f (points x objectives, `names`), x
// (points x variables), attributes hypervolume and reference_point.
void WriteFront(hdf5::Group& g, const Summary& s) {
  const optimisers::Front& front = s.front;
  const std::size_t p = front.f.size(), k = s.objective_names.size(), n = s.variable_names.size();
  std::vector<double> f, x;
  f.reserve(p * k);
  x.reserve(p * n);
  for (std::size_t i = 0; i < p; ++i) {
    f.insert(f.end(), front.f[i].begin(), front.f[i].end());
    x.insert(x.end(), front.x[i].begin(), front.x[i].end());
  }
  hdf5::Group fg = g.CreateGroup("front");
  fg.WriteMatrix("f", p, k, f).SetStrings("names", s.objective_names);
  fg.WriteMatrix("x", p, n, x);
  fg.SetDouble("hypervolume", front.hypervolume);
  fg.SetDoubles("reference_point", front.reference_point);
}

void WriteRun(hdf5::Group& runs, const RunRecord& run, const FileMetadata& provenance) {
  const optimisers::Summary& s = run.summary;
  hdf5::Group g = runs.CreateGroup(run.run_id);
  g.SetString("study", run.study);
  g.SetString("case", run.case_name);
  g.SetString("optimiser", run.optimiser);
  g.SetInt("seed", static_cast<std::int64_t>(run.seed));
  g.SetInt("instance", run.instance);
  g.SetString("vsopt_version", provenance.vsopt_version);
  g.SetString("git_commit", provenance.git_commit);
  g.SetString("created_utc", provenance.created_utc);
  for (const optimisers::SummaryField& field : optimisers::SummaryFields()) WriteField(g, s, field);
  hdf5::Group options = g.CreateGroup("options");
  for (const auto& [key, value] : s.options) options.SetString(key, value);
  if (!s.weights.empty()) {
    g.SetString("scalarisation", "weighted_sum");
    g.SetDoubles("weights", s.weights);
  }
  WriteRunProvenance(g, run);
  WriteHistory(g, s);
  WriteIterations(g, s.iterations);
  if (!s.objective_names.empty()) WriteFront(g, s);
}

// The rows of a history column, checked against the expected count.
void CheckRows(const hdf5::Dataset& d, std::size_t rows) {
  const std::vector<std::size_t> shape = d.shape();
  if (shape.empty() || shape[0] != rows) {
    throw hdf5::Error(d.file_name(), d.path(),
                      "has " + std::to_string(shape.empty() ? 0 : shape[0]) +
                          " rows, n_evaluations is " + std::to_string(rows));
  }
}

// A multi-objective run's objective names: the `names` of its rows x objectives history/f.
void ReadObjectiveNames(const hdf5::Group& g, Summary& s) {
  if (!g.Has("history/f")) return;
  const hdf5::Dataset f = g.OpenDataset("history/f");
  if (f.shape().size() != 2) return;
  s.objective_names = f.GetStrings("names");
  if (s.objective_names.size() != f.shape()[1] || s.objective_names.size() < 2) {
    throw hdf5::Error(g.file_name(), g.path() + "/history/f@names",
                      std::to_string(s.objective_names.size()) + " names for " +
                          std::to_string(f.shape()[1]) + " objective columns (two or more)");
  }
}

bool SameValue(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// The summary is what the harness made of the history (optimisers::FinishSummary): the best point
// is a successful row, f_best, x_best, max_constraint_violation and criteria_best are that row's,
// no successful row beats it, and n_failed_evaluations counts the failed rows. "Beats" is the
// harness's rule (feasible before infeasible, then lower f, else lower violation) without its
// feasibility tolerance, which the file does not hold: a row with a lower violation and a lower f
// beats any best row, and a row of no violation and a lower f beats a best row of no violation.
void ValidateSummaryAgainstHistory(const hdf5::Group& g, const Summary& s,
                                   const std::vector<double>& f, std::size_t n_f,
                                   const std::vector<std::int64_t>& ok,
                                   const std::vector<double>& violation, const hdf5::Matrix& x,
                                   const hdf5::Matrix& criteria) {
  const std::string where = g.path();
  const std::size_t m = ok.size();
  auto fail = [&](const std::string& key, const std::string& reason) {
    throw hdf5::Error(g.file_name(), where + key, reason);
  };
  auto row_f = [&](std::size_t i) { return f[i * n_f]; };
  std::size_t failed = 0;
  for (std::int64_t v : ok) failed += v == 0;
  if (s.n_failed_evaluations != static_cast<long>(failed)) {
    fail("@n_failed_evaluations", std::to_string(s.n_failed_evaluations) +
                                      ", but the history has " + std::to_string(failed) +
                                      " failed rows (ok = 0)");
  }
  if (failed == m) {
    if (!std::isnan(s.f_best)) {
      fail("@f_best", model::FormatShortest(s.f_best) +
                          ", but no history row succeeded (a run without a best point has NaN)");
    }
    return;
  }
  if (std::isnan(s.f_best)) {
    fail("@f_best", "NaN, but " + std::to_string(m - failed) + " history rows succeeded");
  }
  auto same_row = [&](std::size_t i) {
    if (ok[i] == 0 || row_f(i) != s.f_best || violation[i] != s.max_constraint_violation) {
      return false;
    }
    for (std::size_t j = 0; j < x.cols; ++j) {
      if (!SameValue(x(i, j), s.x_best[j])) return false;
    }
    return true;
  };
  std::size_t best = m;
  for (std::size_t i = 0; i < m && best == m; ++i) {
    if (same_row(i)) best = i;
  }
  if (best == m) {
    fail("@f_best", model::FormatShortest(s.f_best) + " with max_constraint_violation " +
                        model::FormatShortest(s.max_constraint_violation) +
                        " at x_best is no successful row of the history");
  }
  for (std::size_t j = 0; j < criteria.cols && j < s.criteria_best.size(); ++j) {
    if (!SameValue(criteria(best, j), s.criteria_best[j])) {
      fail("/criteria_best", "value " + std::to_string(j + 1) + " is " +
                                 model::FormatShortest(s.criteria_best[j]) + ", the best row's (" +
                                 std::to_string(best) + ") is " +
                                 model::FormatShortest(criteria(best, j)));
    }
  }
  const double v_best = violation[best];
  for (std::size_t i = 0; i < m; ++i) {
    if (ok[i] == 0 || !(row_f(i) < s.f_best)) continue;
    if (violation[i] < v_best || (v_best <= 0.0 && violation[i] <= 0.0)) {
      fail("@f_best", model::FormatShortest(s.f_best) + " (max_constraint_violation " +
                          model::FormatShortest(v_best) + "), but history row " +
                          std::to_string(i) + " has f " + model::FormatShortest(row_f(i)) +
                          " with violation " + model::FormatShortest(violation[i]));
    }
  }
}

void ReadFront(const hdf5::Group& g, Summary& s);
// The front is checked as it is read.
void ValidateFront(const hdf5::Group& g, const Summary& s) {
  Summary copy;
  copy.objective_names = s.objective_names;
  copy.variable_names = s.variable_names;
  ReadFront(g, copy);
}

// What a run must be beyond the types of its attributes, checked whenever it is read (merge,
// compare, report), so that a defective file is refused with the first thing wrong and never
// copied on: one value per variable in every per-variable array, one criterion value per name,
// n_evaluations rows in every history column, a numeric history/f, known history/kind values, and
// a summary that agrees with its history (ValidateSummaryAgainstHistory).
void ValidateRun(const hdf5::Group& g, const optimisers::Summary& s) {
  const std::string where = g.path();
  // Every array of values one per name (x_best per variable_names, criteria_best per
  // criterion_names, ...) has one value per name.
  for (const optimisers::SummaryField& field : optimisers::SummaryFields()) {
    if (field.names == nullptr) continue;
    const auto* member = std::get_if<std::vector<double> Summary::*>(&field.member);
    if (member == nullptr) continue;
    const std::size_t values = (s.**member).size();
    const std::size_t names = (s.*field.names).size();
    if (values != names) {
      std::string_view label = "names";
      for (const optimisers::SummaryField& f : optimisers::SummaryFields()) {
        const auto* m = std::get_if<std::vector<std::string> Summary::*>(&f.member);
        if (m != nullptr && *m == field.names) label = f.name;
      }
      throw hdf5::Error(g.file_name(), where + "/" + std::string(field.name),
                        "has " + std::to_string(values) + " values for the " +
                            std::to_string(names) + " " + std::string(label));
    }
  }
  if (s.n_evaluations < 0) {
    throw hdf5::Error(g.file_name(), where + "@n_evaluations",
                      "negative (" + std::to_string(s.n_evaluations) + ")");
  }
  const std::size_t m = static_cast<std::size_t>(s.n_evaluations);
  if (!g.Has("history")) throw hdf5::Error(g.file_name(), where + "/history", "missing");
  const hdf5::Group h = g.OpenGroup("history");
  for (const char* column : {"f", "x", "iteration", "kind", "constraint_violation", "criteria",
                             "ok", "failure_reason", "time_s"}) {
    if (!h.Has(column)) {
      throw hdf5::Error(g.file_name(), where + "/history/" + column, "missing");
    }
    CheckRows(h.OpenDataset(column), m);
  }
  const std::size_t n = s.variable_names.size();
  const std::vector<std::size_t> x_shape = h.OpenDataset("x").shape();
  if (m > 0 && (x_shape.size() != 2 || x_shape[1] != n)) {
    throw hdf5::Error(g.file_name(), where + "/history/x",
                      "not " + std::to_string(m) + " rows of " + std::to_string(n) + " variables");
  }
  const std::vector<double> f = h.ReadDoubles("f");  // numeric
  const std::vector<std::int64_t> ok = h.ReadInts("ok");
  const std::vector<std::string> kind = h.ReadStrings("kind");
  for (std::size_t i = 0; i < m; ++i) {
    if (!optimisers::ParseEvaluationKind(kind[i])) {
      throw hdf5::Error(g.file_name(), where + "/history/kind",
                        "unknown kind '" + kind[i] + "' in row " + std::to_string(i));
    }
  }
  // One column per objective in a multi-objective run; HistoryRow::f (and f_best) the first.
  const std::size_t n_f = f.size() == m ? 1 : std::max<std::size_t>(1, s.objective_names.size());
  if (f.size() != m * n_f) {
    throw hdf5::Error(g.file_name(), where + "/history/f",
                      std::to_string(f.size()) + " values for " + std::to_string(m) + " rows");
  }
  if (h.Has("weighted_sum")) {
    // A scalarised run: f_best is the weighted sum's, row by row in weighted_sum.
    CheckRows(h.OpenDataset("weighted_sum"), m);
    ValidateSummaryAgainstHistory(g, s, h.ReadDoubles("weighted_sum"), 1, ok,
                                  h.ReadDoubles("constraint_violation"), h.ReadMatrix("x"),
                                  h.ReadMatrix("criteria"));
  } else {
    ValidateSummaryAgainstHistory(g, s, f, n_f, ok, h.ReadDoubles("constraint_violation"),
                                  h.ReadMatrix("x"), h.ReadMatrix("criteria"));
  }
  if (!s.objective_names.empty()) ValidateFront(g, s);
}

// A multi-objective run's front and scalarisation, read and checked: one column per objective,
// one design per point, a reference point per objective, a hypervolume >= 0; weights one per
// objective.
void ReadFront(const hdf5::Group& g, Summary& s) {
  const std::size_t k = s.objective_names.size(), n = s.variable_names.size();
  auto fail = [&](const std::string& key, const std::string& reason) {
    throw hdf5::Error(g.file_name(), g.path() + key, reason);
  };
  if (g.HasAttribute("weights")) {
    s.weights = g.GetDoubles("weights");
    if (s.weights.size() != k) {
      fail("@weights",
           std::to_string(s.weights.size()) + " weights for " + std::to_string(k) + " objectives");
    }
  }
  if (!g.Has("front")) fail("/front", "missing (a multi-objective run has one)");
  const hdf5::Group fg = g.OpenGroup("front");
  const std::vector<std::size_t> f_shape = fg.OpenDataset("f").shape();
  const std::vector<std::size_t> x_shape = fg.OpenDataset("x").shape();
  if (f_shape.size() != 2 || f_shape[1] != k) {
    fail("/front/f", "not points x " + std::to_string(k) + " objectives");
  }
  if (x_shape.size() != 2 || x_shape[0] != f_shape[0] || x_shape[1] != n) {
    fail("/front/x",
         "not " + std::to_string(f_shape[0]) + " points x " + std::to_string(n) + " variables");
  }
  const hdf5::Matrix f = fg.ReadMatrix("f"), x = fg.ReadMatrix("x");
  s.front = {};
  for (std::size_t i = 0; i < f.rows; ++i) {
    s.front.f.emplace_back(f.data.begin() + static_cast<std::ptrdiff_t>(i * k),
                           f.data.begin() + static_cast<std::ptrdiff_t>((i + 1) * k));
    s.front.x.emplace_back(x.data.begin() + static_cast<std::ptrdiff_t>(i * n),
                           x.data.begin() + static_cast<std::ptrdiff_t>((i + 1) * n));
  }
  s.front.hypervolume = fg.GetDouble("hypervolume");
  s.front.reference_point = fg.GetDoubles("reference_point");
  if (!(s.front.hypervolume >= 0.0) || !std::isfinite(s.front.hypervolume)) {
    fail("/front@hypervolume", "not a finite number >= 0");
  }
  if (!s.front.reference_point.empty() && s.front.reference_point.size() != k) {
    fail("/front@reference_point", std::to_string(s.front.reference_point.size()) + " values for " +
                                       std::to_string(k) + " objectives");
  }
}

void ReadHistory(const hdf5::Group& g, Summary& s) {
  const hdf5::Group h = g.OpenGroup("history");
  const std::size_t m = static_cast<std::size_t>(std::max<long>(s.n_evaluations, 0));
  const std::size_t n = s.variable_names.size();
  for (const char* column : {"f", "x", "iteration", "kind", "constraint_violation", "criteria",
                             "ok", "failure_reason", "time_s"}) {
    CheckRows(h.OpenDataset(column), m);
  }
  // Multi-objective (ReadObjectiveNames): rows x objectives, HistoryRow::f the first.
  const std::size_t n_f = std::max<std::size_t>(1, s.objective_names.size());
  const std::vector<double> f = h.ReadDoubles("f");
  if (f.size() != m * n_f) {
    throw hdf5::Error(g.file_name(), g.path() + "/history/f",
                      std::to_string(f.size()) + " values for " + std::to_string(m) + " rows of " +
                          std::to_string(n_f) + " objectives");
  }
  // A scalarised run's f as its optimiser saw it (ValidateRun checked its rows).
  const std::vector<double> weighted_sum =
      h.Has("weighted_sum") ? h.ReadDoubles("weighted_sum") : std::vector<double>{};
  const hdf5::Matrix x = h.ReadMatrix("x");
  const hdf5::Matrix criteria = h.ReadMatrix("criteria");
  if (x.cols != n) {
    throw hdf5::Error(g.file_name(), g.path() + "/history/x",
                      std::to_string(x.cols) + " columns for " + std::to_string(n) + " variables");
  }
  const std::vector<std::int64_t> iteration = h.ReadInts("iteration");
  const std::vector<std::string> kind = h.ReadStrings("kind");
  const std::vector<double> violation = h.ReadDoubles("constraint_violation");
  const std::vector<std::int64_t> ok = h.ReadInts("ok");
  const std::vector<std::string> failure = h.ReadStrings("failure_reason");
  const std::vector<double> time = h.ReadDoubles("time_s");
  s.history.rows.resize(m);
  for (std::size_t i = 0; i < m; ++i) {
    optimisers::HistoryRow& r = s.history.rows[i];
    r.index = static_cast<long>(i);
    r.f = weighted_sum.empty() ? f[i * n_f] : weighted_sum[i];
    if (!s.objective_names.empty()) {
      r.objectives.assign(f.begin() + static_cast<std::ptrdiff_t>(i * n_f),
                          f.begin() + static_cast<std::ptrdiff_t>((i + 1) * n_f));
    }
    r.x.assign(x.data.begin() + static_cast<std::ptrdiff_t>(i * n),
               x.data.begin() + static_cast<std::ptrdiff_t>((i + 1) * n));
    r.criteria.assign(criteria.data.begin() + static_cast<std::ptrdiff_t>(i * criteria.cols),
                      criteria.data.begin() + static_cast<std::ptrdiff_t>((i + 1) * criteria.cols));
    r.iteration = iteration[i];
    const auto k = optimisers::ParseEvaluationKind(kind[i]);
    if (!k) {
      throw hdf5::Error(g.file_name(), g.path() + "/history/kind",
                        "unknown kind '" + kind[i] + "' in row " + std::to_string(i));
    }
    r.kind = *k;
    r.constraint_violation = violation[i];
    r.ok = ok[i] != 0;
    r.failure_reason = failure[i];
    r.time_s = time[i];
  }
}

void ReadIterations(const hdf5::Group& g, Summary& s) {
  const hdf5::Group it = g.OpenGroup("iterations");
  const std::vector<std::int64_t> it_index = it.ReadInts("iteration");
  const std::vector<std::int64_t> it_evaluations = it.ReadInts("evaluations");
  const std::vector<double> it_f = it.ReadDoubles("f");
  const std::vector<double> it_violation = it.ReadDoubles("constraint_violation");
  const std::vector<double> it_step = it.ReadDoubles("step_norm");
  const std::vector<std::string> it_note = it.ReadStrings("note");
  const std::size_t n_it = it_index.size();
  if (it_evaluations.size() != n_it || it_f.size() != n_it || it_violation.size() != n_it ||
      it_step.size() != n_it || it_note.size() != n_it) {
    throw hdf5::Error(g.file_name(), g.path() + "/iterations", "columns of different lengths");
  }
  for (std::size_t i = 0; i < n_it; ++i) {
    s.iterations.push_back(
        {it_index[i], it_evaluations[i], it_f[i], it_violation[i], it_step[i], it_note[i]});
  }
}

RunRecord ReadRun(const hdf5::Group& runs, const std::string& id, bool with_history) {
  const hdf5::Group g = runs.OpenGroup(id);
  RunRecord run;
  optimisers::Summary& s = run.summary;
  run.run_id = id;
  run.study = g.GetString("study");
  run.case_name = g.GetString("case");
  run.optimiser = g.GetString("optimiser");
  const std::int64_t seed = g.GetInt("seed");
  if (seed < 0) throw hdf5::Error(g.file_name(), g.path() + "@seed", "negative");
  run.seed = static_cast<std::uint64_t>(seed);
  // Files written before instances (docs/interface.md §10) have none: instance 1.
  if (g.HasAttribute("instance")) {
    const std::int64_t instance = g.GetInt("instance");
    if (instance < 1 || instance > std::numeric_limits<int>::max()) {
      throw hdf5::Error(g.file_name(), g.path() + "@instance", "not an integer >= 1");
    }
    run.instance = static_cast<int>(instance);
  }
  s.optimiser = run.optimiser;
  s.seed = run.seed;
  run.vsopt_version = g.GetString("vsopt_version");
  run.git_commit = g.GetString("git_commit");
  run.created_utc = g.GetString("created_utc");
  for (const optimisers::SummaryField& field : optimisers::SummaryFields()) ReadField(g, field, s);
  const hdf5::Group options = g.OpenGroup("options");
  for (const std::string& key : options.AttributeNames()) {
    s.options.emplace_back(key, options.GetString(key));
  }
  ReadRunProvenance(g, run);
  ReadObjectiveNames(g, s);
  ValidateRun(g, s);
  if (!s.objective_names.empty()) ReadFront(g, s);
  if (!with_history) return run;
  ReadHistory(g, s);
  ReadIterations(g, s);
  return run;
}

}  // namespace

std::string MakeRunId(std::string_view study, std::string_view case_name,
                      std::string_view optimiser, std::uint64_t seed, int instance,
                      std::span<const double> weights) {
  std::string id(study);
  if (!case_name.empty()) {
    id += "__";
    id += case_name;
  }
  id += "__";
  id += optimiser;
  id += "__s" + std::to_string(seed);
  if (instance != 1) id += "__i" + std::to_string(instance);
  if (!weights.empty()) id += "__w" + WeightsText(weights);
  for (char& c : id) {
    if (c == '/' || c == ' ' || c == '\t' || c == '\n' || c == '\r') c = '_';
  }
  return id;
}

std::string WeightsText(std::span<const double> weights, char separator) {
  std::string text;
  for (const double w : weights) {
    if (!text.empty()) text += separator;
    text += model::FormatShortest(w);
  }
  return text;
}

void WriteRuns(const std::filesystem::path& path, const FileMetadata& metadata,
               std::span<const RunRecord> runs) {
  std::set<std::string> ids;
  for (const RunRecord& run : runs) {
    CheckRun(run);
    if (!ids.insert(run.run_id).second) {
      throw std::invalid_argument("WriteRuns: run id '" + run.run_id + "' appears twice");
    }
  }
  hdf5::File file = hdf5::File::Create(path);
  WriteFileMetadata(file, metadata, "runs");
  // The root as written (defaults filled) is each run's provenance.
  const FileMetadata provenance = ReadFileMetadata(file, "runs");
  hdf5::Group group = file.CreateGroup("runs");
  for (const RunRecord& run : runs) WriteRun(group, run, provenance);
  file.Commit();
}

std::vector<RunRecord> ReadRuns(const std::filesystem::path& path, bool with_history) {
  const hdf5::File file = hdf5::File::Open(path);
  ReadFileMetadata(file, "runs");
  const hdf5::Group runs = file.OpenGroup("runs");
  std::vector<RunRecord> records;
  for (const std::string& id : runs.Children()) records.push_back(ReadRun(runs, id, with_history));
  return records;
}

FileMetadata ReadRunsMetadata(const std::filesystem::path& path) {
  return ReadFileMetadata(hdf5::File::Open(path), "runs");
}

std::vector<std::filesystem::path> RunFilesIn(const std::filesystem::path& path) {
  if (!std::filesystem::is_directory(path)) return {path};
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(path)) {
    if (entry.is_regular_file() && entry.path().extension() == ".h5") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

void MergeRunFiles(std::span<const std::filesystem::path> inputs,
                   const std::filesystem::path& output) {
  if (inputs.empty()) throw std::invalid_argument("MergeRunFiles: no input files");
  // Open and check every input before the output exists.
  std::vector<hdf5::File> files;
  std::vector<FileMetadata> metadata;
  std::map<std::string, std::size_t> owner;  // run id -> index of its file
  for (const std::filesystem::path& input : inputs) {
    files.push_back(hdf5::File::Open(input));
    metadata.push_back(ReadFileMetadata(files.back(), "runs"));
    const hdf5::Group runs = files.back().OpenGroup("runs");
    for (const std::string& id : runs.Children()) {
      ReadRun(runs, id, false);  // every run valid, or nothing is merged
      const auto [it, inserted] = owner.emplace(id, files.size() - 1);
      if (!inserted) {
        throw hdf5::Error(input.string(), "/runs/" + id,
                          "duplicate run id, also in '" + inputs[it->second].string() + "'");
      }
    }
  }
  FileMetadata merged = metadata.front();
  merged.created_utc.clear();  // now
  for (const FileMetadata& m : metadata) {
    if (m.vsopt_version != merged.vsopt_version) merged.vsopt_version = "mixed";
    if (m.git_commit != merged.git_commit) merged.git_commit = "mixed";
  }
  hdf5::File out = hdf5::File::Create(output);
  WriteFileMetadata(out, merged, "runs");
  out.SetInt("merged_files", static_cast<std::int64_t>(inputs.size()));
  hdf5::Group runs = out.CreateGroup("runs");
  for (const auto& [id, index] : owner) runs.CopyFrom(files[index].OpenGroup("runs"), id);
  out.Commit();
}

}  // namespace vsopt::results
