#include "results/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "optimisers/summary_fields.hpp"
#include "results/rank_sum.hpp"

namespace vsopt::results {
namespace {

std::string Number(double v) {
  if (std::isnan(v)) return "nan";
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

// Success before a limit before a failure (refusals apart): a lower rank is a worse status.
int StatusRank(optimisers::Termination t) {
  using optimisers::Termination;
  if (optimisers::IsSuccess(t)) return 2;
  if (t == Termination::kMaxEvaluations || t == Termination::kMaxIterations ||
      t == Termination::kMaxTime) {
    return 1;
  }
  return 0;  // failure, evaluation_failed, not_run
}

std::string ShortSha(const std::string& sha) { return sha.substr(0, 12); }

std::string Join(const std::vector<std::string>& items, const std::string& separator = "; ") {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

// The input files of a run by role and file name (paths differ between checkouts and machines),
// each name's SHA-256s sorted; the suite file apart: it lists every task, and what of it applies
// to a run is in the run's settings.
std::map<std::string, std::vector<std::string>> InputsByName(const RunRecord& r,
                                                             std::set<std::string>& roles) {
  std::map<std::string, std::vector<std::string>> by_name;
  for (const InputFile& f : r.inputs) {
    if (f.role == "suite") continue;
    roles.insert(f.role);
    by_name[f.role + " " + std::filesystem::path(f.path).filename().string()].push_back(f.sha256);
  }
  for (auto& [name, shas] : by_name) std::sort(shas.begin(), shas.end());
  return by_name;
}

void CompareInputs(const RunRecord& b, const RunRecord& c, RunComparison& r) {
  const bool in_b = !b.inputs.empty() || !b.command_line.empty();
  const bool in_c = !c.inputs.empty() || !c.command_line.empty();
  if (!in_b || !in_c) {
    r.unknown.push_back(std::string("input files (not recorded in the ") +
                        (in_b ? "candidate" : "baseline") + ")");
    return;
  }
  std::set<std::string> roles_b, roles_c;
  const auto fb = InputsByName(b, roles_b), fc = InputsByName(c, roles_c);
  std::set<std::string> unknown_roles;
  for (const auto& [name, shas] : fb) {
    const auto it = fc.find(name);
    if (it == fc.end()) {
      r.differences.push_back(name + ": read by the baseline, not by the candidate");
    } else if (it->second != shas) {
      r.differences.push_back(name + ": sha256 " + ShortSha(shas.front()) +
                              "... in the baseline, " + ShortSha(it->second.front()) +
                              "... in the candidate");
    }
  }
  for (const auto& [name, shas] : fc) {
    if (fb.count(name) != 0) continue;
    const std::string role = name.substr(0, name.find(' '));
    // A kind of input the baseline records none of may predate its recording (road_table).
    if (roles_b.count(role) == 0) {
      unknown_roles.insert(role);
    } else {
      r.differences.push_back(name + ": read by the candidate, not by the baseline");
    }
  }
  for (const std::string& role : unknown_roles) {
    r.unknown.push_back(role + " files (not recorded in the baseline)");
  }
}

// key -> value on both sides: a key on both with other values differs, a key of the baseline's
// alone differs (gone from the candidate), a key of the candidate's alone is unknown (a setting
// that is newer than the baseline).
void CompareKeyValues(const std::string& what,
                      const std::vector<std::pair<std::string, std::string>>& b,
                      const std::vector<std::pair<std::string, std::string>>& c,
                      const std::set<std::string>& ignored, RunComparison& r) {
  if (b.empty() || c.empty()) {
    if (!b.empty() || !c.empty()) {
      r.unknown.push_back(what + " (not recorded in the " + (b.empty() ? "baseline" : "candidate") +
                          ")");
    }
    return;
  }
  const std::map<std::string, std::string> mb(b.begin(), b.end()), mc(c.begin(), c.end());
  std::vector<std::string> newer;
  for (const auto& [key, value] : mb) {
    if (ignored.count(key) != 0) continue;
    const auto it = mc.find(key);
    if (it == mc.end()) {
      r.differences.push_back(key + ": " + value + " in the baseline, not set in the candidate");
    } else if (it->second != value) {
      r.differences.push_back(key + ": " + value + " -> " + it->second);
    }
  }
  for (const auto& [key, value] : mc) {
    if (mb.count(key) == 0 && ignored.count(key) == 0) newer.push_back(key);
  }
  if (!newer.empty()) r.unknown.push_back(Join(newer, ", ") + " (not in the baseline)");
}

void CompareSettings(const RunRecord& b, const RunRecord& c, RunComparison& r) {
  const long budget_b = b.summary.budget, budget_c = c.summary.budget;
  if (budget_b < 0 || budget_c < 0) {
    r.unknown.push_back(std::string("budget (not recorded in the ") +
                        (budget_b < 0 ? "baseline" : "candidate") + ")");
  } else if (budget_b != budget_c) {
    r.differences.push_back("budget: " + std::to_string(budget_b) + " -> " +
                            std::to_string(budget_c));
  }
  std::vector<std::pair<std::string, std::string>> options_b, options_c;
  for (const auto& [key, value] : b.summary.options) options_b.emplace_back("option " + key, value);
  for (const auto& [key, value] : c.summary.options) options_c.emplace_back("option " + key, value);
  CompareKeyValues("options", options_b, options_c, {}, r);
  // The thread count does not change a run (the harness's batches are in order), and a suite
  // sets it by its --jobs.
  CompareKeyValues("harness and stop settings", b.summary.settings, c.summary.settings,
                   {"harness.threads"}, r);
}

// One run against its baseline.
RunComparison Compare(const RunRecord& b, const RunRecord& c, const CompareTolerances& tol) {
  using optimisers::Termination;
  RunComparison r;
  r.run_id = b.run_id;
  r.f_baseline = b.summary.f_best;
  r.f_candidate = c.summary.f_best;
  r.n_baseline = b.summary.n_evaluations;
  r.n_candidate = c.summary.n_evaluations;
  r.status_baseline = optimisers::ToString(b.summary.status);
  r.status_candidate = optimisers::ToString(c.summary.status);
  CompareInputs(b, c, r);
  const bool inputs_differ = !r.differences.empty();
  CompareSettings(b, c, r);
  if (!r.differences.empty()) {
    r.verdict = inputs_differ ? Verdict::kDifferentInputs : Verdict::kDifferentSettings;
    r.detail = "not compared: " + Join(r.differences);
    return r;
  }
  const bool refused_b = b.summary.status == Termination::kRefused;
  const bool refused_c = c.summary.status == Termination::kRefused;
  const double slack = tol.f_relative * std::abs(r.f_baseline) + tol.f_absolute;
  const double allowed = r.f_baseline + slack;
  const bool baseline_feasible =
      !(b.summary.max_constraint_violation > tol.feasibility_tolerance);  // NaN: no constraints
  const bool candidate_feasible = !(c.summary.max_constraint_violation > tol.feasibility_tolerance);
  const int rank_b = StatusRank(b.summary.status), rank_c = StatusRank(c.summary.status);
  const std::string status_change = "status " + r.status_baseline + " -> " + r.status_candidate;
  if (refused_b) {
    // Nothing to compare with: refused again is the same run, running now is better.
    if (!refused_c) {
      r.verdict = Verdict::kImproved;
      r.improvements.push_back("no longer refused");
      r.detail = r.improvements.front();
    }
    return r;
  }
  if (refused_c) {
    r.verdict = Verdict::kRefused;
    r.detail = "refused: " + c.summary.message;
  } else if (!std::isnan(r.f_baseline) && (std::isnan(r.f_candidate) || r.f_candidate > allowed)) {
    r.verdict = Verdict::kWorseF;
    r.detail = "f_best " + Number(r.f_candidate) + " > allowed " + Number(allowed);
  } else if (baseline_feasible && !candidate_feasible) {
    r.verdict = Verdict::kInfeasible;
    r.detail = "constraint violation " + Number(c.summary.max_constraint_violation);
  } else if (rank_c < rank_b) {
    r.verdict = Verdict::kWorseStatus;
    r.detail = status_change;
  } else if (static_cast<double>(r.n_candidate) >
             tol.evaluations_factor * static_cast<double>(r.n_baseline)) {
    r.verdict = Verdict::kMoreEvaluations;
    r.detail = std::to_string(r.n_candidate) + " evaluations > " + Number(tol.evaluations_factor) +
               " x " + std::to_string(r.n_baseline);
  }
  if (r.verdict != Verdict::kOk) return r;
  if (!std::isnan(r.f_candidate) &&
      (std::isnan(r.f_baseline) || r.f_candidate < r.f_baseline - slack)) {
    r.improvements.push_back("f_best " + Number(r.f_candidate) + " < " + Number(r.f_baseline));
  }
  if (!baseline_feasible && candidate_feasible) r.improvements.push_back("feasible");
  if (rank_c > rank_b) r.improvements.push_back(status_change);
  if (tol.evaluations_factor * static_cast<double>(r.n_candidate) <
      static_cast<double>(r.n_baseline)) {
    r.improvements.push_back(std::to_string(r.n_candidate) + " evaluations < " +
                             std::to_string(r.n_baseline) + " / " + Number(tol.evaluations_factor));
  }
  if (!r.improvements.empty()) {
    r.verdict = Verdict::kImproved;
    r.detail = Join(r.improvements);
  }
  return r;
}

// "converged", or "converged -> max_evaluations" when it changed.
std::string StatusCell(const RunComparison& r) {
  if (r.status_baseline.empty()) return r.status_candidate;
  if (r.status_candidate.empty() || r.status_candidate == r.status_baseline) {
    return r.status_baseline;
  }
  return r.status_baseline + " -> " + r.status_candidate;
}

bool Passes(Verdict v) {
  return v == Verdict::kOk || v == Verdict::kNew || v == Verdict::kImproved;
}
bool NotCompared(Verdict v) {
  return v == Verdict::kDifferentInputs || v == Verdict::kDifferentSettings;
}

// The group of a run for the stochastic gate: its id without the seed segment "__s<seed>", so
// the seeds of one (study, case, optimiser, instance) share it (run ids: run_file.hpp; an
// instance adds "__i<k>", docs/interface.md §10).
std::string GroupKey(const RunRecord& r) {
  const std::string seed = "__s" + std::to_string(r.seed);
  for (std::size_t at = r.run_id.rfind(seed); at != std::string::npos;
       at = at == 0 ? std::string::npos : r.run_id.rfind(seed, at - 1)) {
    const std::size_t end = at + seed.size();
    if (end == r.run_id.size() || r.run_id.compare(end, 2, "__") == 0) {
      return r.run_id.substr(0, at) + r.run_id.substr(end);
    }
  }
  return r.run_id;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2.0;
}

// A run without a best f (NaN) counts as worse than any: +inf in the ranks.
std::vector<double> BestValues(const std::vector<const RunRecord*>& runs) {
  std::vector<double> f;
  for (const RunRecord* r : runs) {
    f.push_back(std::isnan(r->summary.f_best) ? std::numeric_limits<double>::infinity()
                                              : r->summary.f_best);
  }
  return f;
}

// The gate on stochastic optimisers (CompareTolerances::rank_sum_level): groups with enough
// seeds on both sides are judged as samples; their runs' own verdicts (other than missing)
// give way to the group's.
void StochasticGate(const std::vector<RunRecord>& baseline, const std::vector<RunRecord>& candidate,
                    const CompareTolerances& tol, Comparison& out) {
  using Runs = std::vector<const RunRecord*>;
  std::map<std::string, std::pair<Runs, Runs>> groups;
  for (const RunRecord& r : baseline) groups[GroupKey(r)].first.push_back(&r);
  for (const RunRecord& r : candidate) groups[GroupKey(r)].second.push_back(&r);
  const auto min_seeds = static_cast<std::size_t>(std::max(tol.min_seeds, 2));
  std::map<std::string, std::string> group_of;  // run id -> group key
  std::vector<double> p;
  for (const auto& [key, members] : groups) {
    const auto& [base, cand] = members;
    if (base.size() < min_seeds || cand.size() < min_seeds) continue;
    GroupComparison g;
    g.group = key;
    g.n_baseline = base.size();
    g.n_candidate = cand.size();
    const std::vector<double> fb = BestValues(base), fc = BestValues(cand);
    g.median_f_baseline = Median(fb);
    g.median_f_candidate = Median(fc);
    const RankSumResult test = RankSumGreater(fc, fb);
    g.u = test.u;
    g.p = test.p;
    std::vector<double> nb, nc;
    int feasible_b = 0, feasible_c = 0;
    for (const RunRecord* r : base) {
      nb.push_back(static_cast<double>(r->summary.n_evaluations));
      feasible_b += !(r->summary.max_constraint_violation > tol.feasibility_tolerance);
      group_of[r->run_id] = key;
    }
    for (const RunRecord* r : cand) {
      nc.push_back(static_cast<double>(r->summary.n_evaluations));
      feasible_c += !(r->summary.max_constraint_violation > tol.feasibility_tolerance);
      group_of[r->run_id] = key;
    }
    const double median_nb = Median(nb), median_nc = Median(nc);
    if (median_nc > tol.evaluations_factor * median_nb) {
      g.verdict = Verdict::kMoreEvaluations;
      g.detail = "median " + Number(median_nc) + " evaluations > " +
                 Number(tol.evaluations_factor) + " x " + Number(median_nb);
    } else if (feasible_c * static_cast<long>(base.size()) <
               feasible_b * static_cast<long>(cand.size())) {
      g.verdict = Verdict::kInfeasible;
      g.detail = std::to_string(feasible_c) + " of " + std::to_string(cand.size()) +
                 " best points feasible, baseline " + std::to_string(feasible_b) + " of " +
                 std::to_string(base.size());
    }
    p.push_back(g.p);
    out.groups.push_back(g);
  }
  const std::vector<double> holm = HolmAdjusted(p);
  for (std::size_t i = 0; i < out.groups.size(); ++i) {
    GroupComparison& g = out.groups[i];
    g.p_holm = holm[i];
    if (g.p_holm < tol.rank_sum_level) {
      g.verdict = Verdict::kWorseF;
      g.detail =
          "f_best larger: Holm-adjusted p " + Number(g.p_holm) + " < " + Number(tol.rank_sum_level);
    }
  }
  // Missing, refused and not comparable runs keep their verdict: the samples do not judge them.
  for (RunComparison& r : out.runs) {
    const auto it = group_of.find(r.run_id);
    if (it == group_of.end() || r.verdict == Verdict::kMissing || r.verdict == Verdict::kRefused ||
        NotCompared(r.verdict)) {
      continue;
    }
    r.verdict = r.verdict == Verdict::kNew ? Verdict::kNew : Verdict::kOk;
    r.improvements.clear();
    r.detail = "judged with its seeds: " + it->second;
  }
}

std::string Cell(std::string s) {
  for (char& ch : s) {
    if (ch == '|' || ch == '\n') ch = ' ';
  }
  return s;
}

}  // namespace

std::string_view VerdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kOk:
      return "ok";
    case Verdict::kNew:
      return "new";
    case Verdict::kMissing:
      return "MISSING";
    case Verdict::kWorseF:
      return "WORSE_F";
    case Verdict::kMoreEvaluations:
      return "MORE_EVALUATIONS";
    case Verdict::kInfeasible:
      return "INFEASIBLE";
    case Verdict::kWorseStatus:
      return "WORSE_STATUS";
    case Verdict::kRefused:
      return "REFUSED";
    case Verdict::kDifferentInputs:
      return "DIFFERENT_INPUTS";
    case Verdict::kDifferentSettings:
      return "DIFFERENT_SETTINGS";
    case Verdict::kImproved:
      return "improved";
  }
  return "?";
}

Comparison CompareRuns(const std::vector<RunRecord>& baseline,
                       const std::vector<RunRecord>& candidate,
                       const CompareTolerances& tolerances) {
  std::map<std::string, const RunRecord*> base, cand;
  for (const RunRecord& r : baseline) base[r.run_id] = &r;
  for (const RunRecord& r : candidate) cand[r.run_id] = &r;
  Comparison out;
  for (const auto& [id, b] : base) {
    const auto it = cand.find(id);
    if (it == cand.end()) {
      RunComparison r;
      r.run_id = id;
      r.verdict = Verdict::kMissing;
      r.f_baseline = b->summary.f_best;
      r.f_candidate = std::nan("");
      r.n_baseline = b->summary.n_evaluations;
      r.status_baseline = optimisers::ToString(b->summary.status);
      r.detail = "not in the candidate";
      out.runs.push_back(r);
    } else {
      out.runs.push_back(Compare(*b, *it->second, tolerances));
    }
  }
  for (const auto& [id, c] : cand) {
    if (base.count(id) != 0) continue;
    RunComparison r;
    r.run_id = id;
    r.verdict = Verdict::kNew;
    r.f_baseline = std::nan("");
    r.f_candidate = c->summary.f_best;
    r.n_candidate = c->summary.n_evaluations;
    r.status_candidate = optimisers::ToString(c->summary.status);
    r.detail = "not in the baseline";
    out.runs.push_back(r);
  }
  std::sort(out.runs.begin(), out.runs.end(),
            [](const RunComparison& a, const RunComparison& b) { return a.run_id < b.run_id; });
  if (tolerances.rank_sum_level > 0.0) {
    out.rank_sum_level = tolerances.rank_sum_level;
    StochasticGate(baseline, candidate, tolerances, out);
  }
  for (const RunComparison& r : out.runs) out.passed = out.passed && Passes(r.verdict);
  for (const GroupComparison& g : out.groups) out.passed = out.passed && g.verdict == Verdict::kOk;
  return out;
}

Comparison CompareRuns(const std::filesystem::path& baseline,
                       const std::filesystem::path& candidate,
                       const CompareTolerances& tolerances) {
  Comparison c = CompareRuns(ReadRuns(baseline, false), ReadRuns(candidate, false), tolerances);
  c.baseline_name = baseline.string();
  c.candidate_name = candidate.string();
  return c;
}

std::string Comparison::Table() const {
  std::ostringstream out;
  out << "| run | verdict | status | f_best baseline | f_best candidate | n_eval baseline | "
         "n_eval candidate | detail |\n|---|---|---|---|---|---|---|---|\n";
  int regressions = 0, not_compared = 0, improved = 0;
  std::map<std::string, int> unknown;  // what one side does not record -> runs
  for (const RunComparison& r : runs) {
    for (const std::string& u : r.unknown) ++unknown[u];
    if (NotCompared(r.verdict)) {
      ++not_compared;
      continue;
    }
    out << "| " << Cell(r.run_id) << " | " << VerdictName(r.verdict) << " | " << StatusCell(r)
        << " | " << Number(r.f_baseline) << " | " << Number(r.f_candidate) << " | "
        << (r.n_baseline < 0 ? "-" : std::to_string(r.n_baseline)) << " | "
        << (r.n_candidate < 0 ? "-" : std::to_string(r.n_candidate)) << " | " << Cell(r.detail)
        << " |\n";
    regressions += Passes(r.verdict) ? 0 : 1;
    improved += r.verdict == Verdict::kImproved ? 1 : 0;
  }
  if (rank_sum_level > 0.0) {
    out << "\nStochastic gate: the runs of each (study, case, optimiser, instance) with enough "
           "seeds in both files, as samples: f_best by a one-sided Wilcoxon rank-sum test "
           "(candidate larger), Holm-adjusted over the "
        << groups.size() << " groups, level " << Number(rank_sum_level)
        << "; n_evaluations by the medians.\n\n"
           "| group | verdict | runs baseline | runs candidate | median f_best baseline | "
           "median f_best candidate | U | p | p Holm | detail |\n"
           "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const GroupComparison& g : groups) {
      out << "| " << Cell(g.group) << " | " << VerdictName(g.verdict) << " | " << g.n_baseline
          << " | " << g.n_candidate << " | " << Number(g.median_f_baseline) << " | "
          << Number(g.median_f_candidate) << " | " << Number(g.u) << " | " << Number(g.p) << " | "
          << Number(g.p_holm) << " | " << Cell(g.detail) << " |\n";
      regressions += g.verdict != Verdict::kOk ? 1 : 0;
    }
  }
  const std::string baseline = baseline_name.empty() ? "BASELINE" : baseline_name;
  const std::string candidate = candidate_name.empty() ? "CANDIDATE" : candidate_name;
  if (not_compared > 0) {
    out << "\nNot compared: " << not_compared << " run" << (not_compared == 1 ? "" : "s")
        << " whose inputs or settings differ from the baseline's (they did not run the same "
           "thing; a failure of the gate). When the change is meant, refresh the baseline (below)."
           "\n\n| run | verdict | what differs |\n|---|---|---|\n";
    for (const RunComparison& r : runs) {
      if (!NotCompared(r.verdict)) continue;
      out << "| " << Cell(r.run_id) << " | " << VerdictName(r.verdict) << " | "
          << Cell(Join(r.differences)) << " |\n";
    }
  }
  if (improved > 0) {
    out << "\nImprovements: " << improved << " run" << (improved == 1 ? "" : "s")
        << " better than the baseline (not a regression).\n\n| run | what improved |\n|---|---|\n";
    for (const RunComparison& r : runs) {
      if (r.verdict != Verdict::kImproved) continue;
      out << "| " << Cell(r.run_id) << " | " << Cell(Join(r.improvements)) << " |\n";
    }
  }
  if (improved > 0 || not_compared > 0) {
    out << "\nTo make the candidate the baseline, write it over the baseline in the commit that "
           "changes the numbers and say why there (results/reference/README.md): `vsopt merge "
        << candidate << " --out " << baseline << "`\n";
  }
  if (!unknown.empty()) {
    out << "\nUnknown, not differing (one side does not record it, e.g. a baseline written before "
           "vsopt recorded it; regenerate the baseline to compare it too): ";
    std::vector<std::string> items;
    for (const auto& [what, n] : unknown) {
      items.push_back(what + ", " + std::to_string(n) + " run" + (n == 1 ? "" : "s"));
    }
    out << Join(items) << ".\n";
  }
  out << "\n" << (passed ? "PASS" : "FAIL") << ": " << runs.size() << " runs";
  if (rank_sum_level > 0.0) out << " (" << groups.size() << " groups of seeds)";
  out << ", " << regressions << " regressions";
  if (not_compared > 0) out << ", " << not_compared << " not compared (inputs or settings differ)";
  if (improved > 0) out << ", " << improved << " improved";
  out << "\n";
  return out.str();
}

// The table of a multi-objective study's runs (docs/interface.md §11), the largest hypervolume
// first: each run's front (its hypervolume, size and the least value of each objective on it: the
// front's extremes, what a trade-off is read by first) and the weights of a scalarised run.
void ReportFronts(std::ostream& out, std::vector<const RunRecord*> members) {
  std::stable_sort(members.begin(), members.end(), [](const RunRecord* a, const RunRecord* b) {
    const double ha = a->summary.front.hypervolume, hb = b->summary.front.hypervolume;
    if (std::isnan(ha) || std::isnan(hb)) return !std::isnan(ha) && std::isnan(hb);
    return ha > hb;
  });
  auto join = [](const std::vector<double>& values) {
    std::string s;
    for (const double v : values) s += (s.empty() ? "" : ", ") + Number(v);
    return s;
  };
  out << "\n| optimiser | seed | status | hypervolume | front points | least of each objective "
         "| reference point | weights | n_evaluations | wall_time_s |\n"
         "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const RunRecord* r : members) {
    const optimisers::Summary& s = r->summary;
    std::vector<double> least;
    for (const std::vector<double>& point : s.front.f) {
      if (least.empty()) least = point;
      for (std::size_t k = 0; k < least.size() && k < point.size(); ++k) {
        least[k] = std::min(least[k], point[k]);
      }
    }
    out << "| " << Cell(r->optimiser) << " | " << r->seed << " | " << optimisers::ToString(s.status)
        << " | " << Number(s.front.hypervolume) << " | " << s.front.f.size() << " | "
        << (least.empty() ? std::string("-") : "(" + join(least) + ")") << " | ("
        << join(s.front.reference_point) << ") | "
        << (s.weights.empty() ? std::string("-") : join(s.weights)) << " | " << s.n_evaluations
        << " | " << Number(s.wall_time_s) << " |\n";
  }
}

std::string ReportRuns(const std::filesystem::path& path) {
  std::vector<const optimisers::SummaryField*> columns;
  for (const char* name :
       {"status", "f_initial", "f_best", "max_constraint_violation", "n_evaluations",
        "n_gradient_evaluations", "n_iterations", "wall_time_s"}) {
    columns.push_back(&optimisers::SummaryFieldNamed(name));
  }
  const FileMetadata metadata = ReadRunsMetadata(path);
  std::vector<RunRecord> runs = ReadRuns(path, false);
  std::ostringstream out;
  out << "# " << Cell(path.filename().string()) << "\n\nvsopt " << metadata.vsopt_version
      << ", commit " << metadata.git_commit << ", created " << metadata.created_utc << ", "
      << runs.size() << " runs\n";
  std::map<std::pair<std::string, std::string>, std::vector<const RunRecord*>> groups;
  for (const RunRecord& r : runs) groups[{r.study, r.case_name}].push_back(&r);
  for (auto& [key, members] : groups) {
    std::stable_sort(members.begin(), members.end(), [](const RunRecord* a, const RunRecord* b) {
      const double fa = a->summary.f_best, fb = b->summary.f_best;
      if (std::isnan(fa) || std::isnan(fb)) return !std::isnan(fa) && std::isnan(fb);
      return fa < fb;
    });
    out << "\n## " << Cell(key.first) << (key.second.empty() ? "" : " / " + Cell(key.second))
        << "\n";
    if (!members.front()->summary.objective_names.empty()) {
      std::string names;
      for (const std::string& n : members.front()->summary.objective_names) {
        names += (names.empty() ? "" : ", ") + Cell(n);
      }
      out << "\nobjectives: " << names << " (the front: the non-dominated feasible evaluations)\n";
      ReportFronts(out, members);
      continue;
    }
    out << "\n| optimiser | seed |";
    for (const optimisers::SummaryField* f : columns) out << " " << f->name << " |";
    out << "\n|---|---|";
    for (std::size_t i = 0; i < columns.size(); ++i) out << "---|";
    out << "\n";
    for (const RunRecord* r : members) {
      out << "| " << Cell(r->optimiser) << " | " << r->seed << " |";
      for (const optimisers::SummaryField* f : columns) {
        out << " " << Cell(optimisers::FieldText(r->summary, *f, Number)) << " |";
      }
      out << "\n";
    }
  }
  return out.str();
}

}  // namespace vsopt::results
