#include "results/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace vsopt::results {
namespace {

std::string Number(double v) {
  if (std::isnan(v)) return "nan";
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

// One run against its baseline.
RunComparison Compare(const RunRecord& b, const RunRecord& c, const CompareTolerances& tol) {
  RunComparison r;
  r.run_id = b.run_id;
  r.f_baseline = b.summary.f_best;
  r.f_candidate = c.summary.f_best;
  r.n_baseline = b.summary.n_evaluations;
  r.n_candidate = c.summary.n_evaluations;
  const double allowed = r.f_baseline + tol.f_relative * std::abs(r.f_baseline) + tol.f_absolute;
  const bool baseline_feasible =
      !(b.summary.constraint_violation_best > tol.feasibility_tolerance);  // NaN: no constraints
  const bool candidate_feasible =
      !(c.summary.constraint_violation_best > tol.feasibility_tolerance);
  if (!std::isnan(r.f_baseline) && (std::isnan(r.f_candidate) || r.f_candidate > allowed)) {
    r.verdict = Verdict::kWorseF;
    r.detail = "f_best " + Number(r.f_candidate) + " > allowed " + Number(allowed);
  } else if (baseline_feasible && !candidate_feasible) {
    r.verdict = Verdict::kInfeasible;
    r.detail = "constraint violation " + Number(c.summary.constraint_violation_best);
  } else if (static_cast<double>(r.n_candidate) >
             tol.evaluations_factor * static_cast<double>(r.n_baseline)) {
    r.verdict = Verdict::kMoreEvaluations;
    r.detail = std::to_string(r.n_candidate) + " evaluations > " + Number(tol.evaluations_factor) +
               " x " + std::to_string(r.n_baseline);
  }
  return r;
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
    r.detail = "not in the baseline";
    out.runs.push_back(r);
  }
  std::sort(out.runs.begin(), out.runs.end(),
            [](const RunComparison& a, const RunComparison& b) { return a.run_id < b.run_id; });
  for (const RunComparison& r : out.runs) {
    out.passed = out.passed && (r.verdict == Verdict::kOk || r.verdict == Verdict::kNew);
  }
  return out;
}

Comparison CompareRuns(const std::filesystem::path& baseline,
                       const std::filesystem::path& candidate,
                       const CompareTolerances& tolerances) {
  return CompareRuns(ReadRuns(baseline, false), ReadRuns(candidate, false), tolerances);
}

std::string Comparison::Table() const {
  std::ostringstream out;
  out << "| run | verdict | f_best baseline | f_best candidate | n_eval baseline | "
         "n_eval candidate | detail |\n|---|---|---|---|---|---|---|\n";
  int regressions = 0;
  for (const RunComparison& r : runs) {
    out << "| " << Cell(r.run_id) << " | " << VerdictName(r.verdict) << " | "
        << Number(r.f_baseline) << " | " << Number(r.f_candidate) << " | "
        << (r.n_baseline < 0 ? "-" : std::to_string(r.n_baseline)) << " | "
        << (r.n_candidate < 0 ? "-" : std::to_string(r.n_candidate)) << " | " << Cell(r.detail)
        << " |\n";
    regressions += (r.verdict != Verdict::kOk && r.verdict != Verdict::kNew) ? 1 : 0;
  }
  out << "\n"
      << (passed ? "PASS" : "FAIL") << ": " << runs.size() << " runs, " << regressions
      << " regressions\n";
  return out.str();
}

std::string ReportRuns(const std::filesystem::path& path) {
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
        << "\n\n| optimiser | seed | status | f_initial | f_best | max_constraint_violation | "
           "n_evaluations | n_gradient_evaluations | n_iterations | wall_time_s |\n"
           "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const RunRecord* r : members) {
      const optimisers::Summary& s = r->summary;
      out << "| " << Cell(r->optimiser) << " | " << r->seed << " | "
          << TerminationName(s.termination) << " | " << Number(s.f_initial) << " | "
          << Number(s.f_best) << " | " << Number(s.constraint_violation_best) << " | "
          << s.n_evaluations << " | " << s.n_gradient_evaluations << " | " << s.n_iterations
          << " | " << Number(s.wall_time_s) << " |\n";
    }
  }
  return out.str();
}

}  // namespace vsopt::results
