#pragma once
// A study file (docs/interface.md §5): a vehicle, road cases, design variables linked to vehicle
// parameters by target paths, a weighted objective over criteria and optional constraints.
// LoadStudy reads and checks everything before any simulation: the study file, the vehicle file
// and every road file (their errors name their own file).
//
// Keys beyond docs/interface.md §5 (all optional):
//   top level   description (text), output_every (int >= 1, default 1)
//   [criteria]  window_start_s, window_end_s: the default criteria window of every case (s of
//               simulated time; default the whole run), e.g. to exclude a lead-in
//   [[cases]]   window_start_s, window_end_s (override [criteria]), duration_s (simulated time;
//               default: until the front axle reaches the end of the road), weight (default 1);
//               seeds, statistic, k (docs/interface.md §10: the case runs once per seed of its
//               random road and its criteria are the mean, or the mean + k std, over them)
//   [[variables]] fd_step (absolute finite-difference step, > 0)
//   [[objective]] case (a case name; default every case, summed by case weight),
//               normalise (bool, default false: divide by the value at the initial design),
//               weight (default 1)
//   [[objectives]] instead of [[objective]] (docs/interface.md §11): two or more, each a name,
//               its [[objectives.terms]] (the keys of [[objective]]) and reference (optional, on
//               every objective or none: the hypervolume's reference point); with them,
//               scalarisation = "weighted_sum" and weights (one per objective, >= 0, not all 0)
//               at the top level let single-objective methods take the study
//   [[constraints]] case (default: one constraint per case), and at least one of upper, lower;
//               named "<case>/<criterion><=<upper>" and ">=<lower>" (there is no name key)
//   [gradient]  scheme = "forward" | "central" (default forward), step (absolute step for the
//               variables without fd_step; default: the harness's sqrt(eps) rule)
//   [stop]      the shared stopping criteria of the study's runs, every key of
//               optimisers::StoppingTable() (`vsopt optimise --help` lists them: max_iterations,
//               max_time_s, f_target, f_tolerance_rel, x_tolerance_rel, gradient_tolerance;
//               a quick first design: x_tolerance_rel = 1e-3, f_tolerance_rel = 1e-5)
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "model/criteria.hpp"
#include "model/input_error.hpp"
#include "model/road_profile.hpp"
#include "model/vehicle.hpp"
#include "optimisers/harness.hpp"
#include "optimisers/objective.hpp"
#include "studies/targets.hpp"

namespace vsopt::studies {

// How a case with several road realisations (seeds) combines their criteria, criterion by
// criterion: the mean, or the mean plus k sample standard deviations (n - 1 in the denominator).
enum class CaseStatistic { kMean, kMeanPlusStd };

struct StudyCase {
  std::string name;
  std::filesystem::path road_file;  // resolved against the study file's folder
  // Into Study::roads, one per realisation (cases on one road file and seed share it); one entry
  // for a case without seeds.
  std::vector<std::size_t> road_indices;
  std::vector<std::uint64_t> seeds;  // as written (empty: the road file's own seed)
  CaseStatistic statistic = CaseStatistic::kMean;
  double k = 1.0;  // of mean_plus_std
  double speed_kmh = 0.0;
  double weight = 1.0;
  model::CriteriaWindow window;
  std::optional<double> duration_s;
};

struct StudyVariable {
  optimisers::Variable variable;  // name, bounds, initial, fd_step (0: the harness's default)
  Target target;
};

struct ObjectiveTerm {
  std::string criterion;
  double weight = 1.0;
  std::optional<std::string> case_name;  // nullopt: every case
  bool normalise = false;
};

// One objective of a multi-objective study (docs/interface.md §11): its [[objectives]] table's
// name, its [[objectives.terms]] (summed over cases as [[objective]]'s are) and `reference`, the
// value of this objective beyond which a design adds nothing to the hypervolume.
struct NamedObjective {
  std::string name;
  std::vector<ObjectiveTerm> terms;
  std::optional<double> reference;  // every objective has one, or none has
};

struct StudyConstraint {
  std::string criterion;
  std::optional<double> upper;
  std::optional<double> lower;
  std::optional<std::string> case_name;  // nullopt: one constraint per case
};

struct GradientSettings {
  optimisers::FiniteDifferenceScheme scheme = optimisers::FiniteDifferenceScheme::kForward;
  double step = 0.0;  // default absolute step; 0: the harness's rule
};

struct Study {
  std::filesystem::path file;
  std::string name;
  std::string description;
  std::filesystem::path vehicle_file;
  model::Vehicle vehicle;                 // the base design, as read
  std::vector<model::RoadProfile> roads;  // one per distinct (road file, seed), as read
  int instance = 1;  // docs/interface.md §10: every random road re-seeded by InstanceSeed
  double dt_s = 1e-3;
  int output_every = 1;
  std::vector<StudyCase> cases;
  std::vector<StudyVariable> variables;
  std::vector<ObjectiveTerm> objective;  // [[objective]]; empty in a multi-objective study
  // [[objectives]] (docs/interface.md §11): two or more, or none in a single-objective study.
  std::vector<NamedObjective> objectives;
  // scalarisation = "weighted_sum": one weight per objective, so that single-objective methods
  // take the study (optimisers::HarnessOptions::weights); empty otherwise.
  std::vector<double> weights;
  std::vector<StudyConstraint> constraints;
  GradientSettings gradient;
  // [stop], read through optimisers::StoppingTable(): the defaults where the file is silent;
  // --set stop.KEY wins.
  optimisers::StoppingCriteria stop;

  std::vector<double> initial() const;  // the initial design, in variable order
};

// Reads and checks a study file and the vehicle and road files it names. Throws InputError
// (file, key, reason) for: a missing key, a wrong type, an unknown key, an unknown target or one
// the vehicle cannot take, an unknown criterion (model::CriteriaCatalogue), lower >= upper, an
// initial value outside its bounds, a non-positive speed, dt or weight sum, no cases, variables
// or objective terms, duplicate names, a bad criteria window, a case name that does not exist.
// `instance` (>= 1) re-seeds every random road (docs/interface.md §10); 1 reads the files' seeds.
// A case's seeds on a road that is not random, statistic or k without seeds, k without
// mean_plus_std and mean_plus_std with fewer than two seeds are refused.
Study LoadStudy(const std::filesystem::path& file, int instance = 1);
// The same from TOML text; `file` is used in messages and relative paths start at base_dir.
Study ParseStudy(std::string_view toml_text, const std::filesystem::path& file,
                 const std::filesystem::path& base_dir, int instance = 1);

// The seed of a random road in instance k (docs/interface.md §10): the road's own seed for k = 1,
// else a well-mixed value of (k, seed) (SplitMix64, model::MixSeed) below 2^63 (the seeds of
// road files are TOML integers >= 0).
std::uint64_t InstanceSeed(int instance, std::uint64_t seed);

// Harness options carrying the study's finite-difference scheme, [stop] and weights (the CLI adds
// the rest).
optimisers::HarnessOptions HarnessOptionsFor(const Study& study,
                                             optimisers::HarnessOptions base = {});

}  // namespace vsopt::studies
