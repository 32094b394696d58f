#include "studies/suite.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <map>
#include <set>
#include <stdexcept>

#include "model/input_file.hpp"
#include "model/toml_reader.hpp"
#include "optimisers/problems/problems.hpp"
#include "optimisers/registry.hpp"
#include "results/run_file.hpp"
#include "studies/study.hpp"

namespace vsopt::studies {

namespace {

using model::TableReader;

constexpr std::string_view kProblemPrefix = "problem:";

// "nlopt:LN_BOBYQA" -> "nlopt": the prefix of the optimiser's own settings (as `optimise --set`).
std::string Family(const std::string& optimiser) {
  return optimiser.substr(0, optimiser.find(':'));
}

std::string Prefix(const std::string& setting) { return setting.substr(0, setting.find('.')); }

// The keys of the file as written.
void ReadKeys(const TableReader& top, Suite& suite) {
  suite.name = top.String("name");
  top.Text("description");
  // Evaluations per run; the run files store counts as int64 (results/run_file.hpp).
  suite.budget = top.Integer("budget", model::IntegerRange::AtLeast(1));
  // Seeds are stored as int64 too: [0, 2^63).
  if (top.Has("seeds")) {
    for (const std::int64_t seed :
         top.Integers("seeds", model::ArrayRule::Unique(1), model::IntegerRange::AtLeast(0))) {
      suite.seeds.push_back(static_cast<std::uint64_t>(seed));
    }
  } else {
    suite.seeds = {1};
  }
  // Instances re-seed the random roads (docs/interface.md §10); int in the run files.
  if (top.Has("instances")) {
    for (const std::int64_t k : top.Integers("instances", model::ArrayRule::Unique(1),
                                             model::IntegerRange::Between(1, 1 << 30))) {
      suite.instances.push_back(static_cast<int>(k));
    }
  } else {
    suite.instances = {1};
  }
  suite.studies = top.Strings("studies", model::ArrayRule::Unique(1));
  suite.optimisers = top.Strings("optimisers", model::ArrayRule::Unique(1));
  if (top.Has("settings")) suite.settings = top.Strings("settings", model::ArrayRule::Unique(1));
  // Weighted-sum scalarisations of the multi-objective studies (docs/interface.md §11).
  if (top.Has("weights")) {
    suite.weights =
        top.NumberRows("weights", model::ArrayRule::AtLeast(1), model::NumberRange::NonNegative());
    for (std::size_t k = 0; k < suite.weights.size(); ++k) {
      const std::vector<double>& row = suite.weights[k];
      double sum = 0.0;
      for (const double w : row) sum += w;
      if (!(sum > 0.0)) top.Fail(model::IndexedKey("weights", k), "the weights sum to zero");
      const auto earlier = suite.weights.begin() + static_cast<std::ptrdiff_t>(k);
      if (std::find(suite.weights.begin(), earlier, row) != earlier) {
        top.Fail(model::IndexedKey("weights", k), "listed twice");
      }
    }
  }
}

// Every optimiser name and its capabilities (whether its results depend on the seed, whether it
// takes several objectives).
std::map<std::string, optimisers::Capabilities> OptimiserCapabilities(const TableReader& top,
                                                                      const Suite& suite) {
  std::map<std::string, optimisers::Capabilities> capabilities;
  for (std::size_t i = 0; i < suite.optimisers.size(); ++i) {
    const std::string& o = suite.optimisers[i];
    // A Python optimiser (python:<module>:<function>, docs/interface.md §12) runs in its own
    // python3 process; it is given the seed, and is run for every seed of the suite.
    if (Family(o) == "python") {
      if (o.find(':', 7) == std::string::npos || o.size() < 10) {
        top.Fail(model::IndexedKey("optimisers", i),
                 "'" + o + "': expected python:<module>:<function>");
      }
      capabilities[o].stochastic = true;
      continue;
    }
    try {
      capabilities[o] = optimisers::MakeOptimiser(o)->capabilities();
    } catch (const std::exception& e) {
      top.Fail(model::IndexedKey("optimisers", i), e.what());
    }
  }
  return capabilities;
}

// Settings: their form and prefix here; the values of the optimisers' own options by the
// optimisers (SetOption); harness./stop. values by the command line before any task runs.
void CheckSettings(const TableReader& top, const Suite& suite) {
  std::set<std::string> families;
  for (const std::string& o : suite.optimisers) families.insert(Family(o));
  for (std::size_t i = 0; i < suite.settings.size(); ++i) {
    const std::string& s = suite.settings[i];
    const std::string where = model::IndexedKey("settings", i);
    const auto eq = s.find('=');
    const auto dot = s.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 ||
        eq == dot + 1) {
      top.Fail(where, "'" + s + "': expected PREFIX.KEY=VALUE (e.g. lfopc.delta=0.5)");
    }
    const std::string prefix = Prefix(s);
    if (prefix == "harness" || prefix == "stop") continue;
    if (!families.count(prefix)) {
      top.Fail(where, "'" + s + "': prefix '" + prefix +
                          "' is neither harness, stop nor the family of a listed optimiser");
    }
    for (const std::string& o : suite.optimisers) {
      // A Python optimiser's options are its function's keyword arguments, checked when it runs.
      if (Family(o) != prefix || prefix == "python") continue;
      try {
        optimisers::MakeOptimiser(o)->SetOption(s.substr(dot + 1, eq - dot - 1), s.substr(eq + 1));
      } catch (const std::exception& e) {
        top.Fail(where, e.what());
      }
    }
  }
}

// What a studies entry runs.
struct Source {
  std::string study;  // the record's study: the study's name or "problem:<name>"
  std::filesystem::path file;
  std::string problem;
  std::size_t n_objectives = 1;  // two or more: a multi-objective study (docs/interface.md §11)
};

// Every study file is read and checked now, so that a bad one stops the suite before any run.
std::vector<Source> ReadSources(const TableReader& top, const Suite& suite,
                                const std::filesystem::path& base_dir) {
  std::vector<Source> sources;
  for (std::size_t i = 0; i < suite.studies.size(); ++i) {
    const std::string& entry = suite.studies[i];
    if (entry.rfind(kProblemPrefix, 0) == 0) {
      const std::string problem = entry.substr(kProblemPrefix.size());
      std::size_t n_objectives = 1;
      try {
        n_objectives = std::max<std::size_t>(
            1, optimisers::problems::MakeProblem(problem)->objective_names().size());
      } catch (const std::exception& e) {
        top.Fail(model::IndexedKey("studies", i), e.what());
      }
      sources.push_back({entry, {}, problem, n_objectives});
    } else {
      const std::filesystem::path path = std::filesystem::absolute(base_dir / entry);
      if (auto why = model::InputFileProblem(path)) {
        top.Fail(model::IndexedKey("studies", i), "the study file '" + path.string() + "' " + *why);
      }
      // Every instance: each re-seeds the roads, and its roads are read (and checked) now.
      std::string name;
      std::size_t n_objectives = 1;
      for (const int k : suite.instances) {
        const Study study = LoadStudy(path, k);
        name = study.name;
        n_objectives = std::max<std::size_t>(1, study.objectives.size());
      }
      sources.push_back({name, path.lexically_normal(), "", n_objectives});
    }
  }
  return sources;
}

// The scalarisations a (study, optimiser) pair runs with: every row of `weights` for a
// single-objective optimiser on a multi-objective study (each row one weight per objective),
// else one run as the study says.
std::vector<std::vector<double>> WeightsOf(const TableReader& top, const Suite& suite,
                                           const Source& source, const std::string& optimiser,
                                           const optimisers::Capabilities& capabilities) {
  // A Python optimiser (its own process) is given no weights: it takes the study as it says.
  if (suite.weights.empty() || source.n_objectives < 2 || capabilities.multi_objective ||
      Family(optimiser) == "python") {
    return {{}};
  }
  for (std::size_t k = 0; k < suite.weights.size(); ++k) {
    if (suite.weights[k].size() != source.n_objectives) {
      top.Fail(model::IndexedKey("weights", k),
               std::to_string(suite.weights[k].size()) + " weights for the " +
                   std::to_string(source.n_objectives) + " objectives of '" + source.study + "'");
    }
  }
  return suite.weights;
}

// Study x optimiser x seed x instance (x weights), sorted by run id; two entries of one run id
// are refused. A built-in problem has no road: instance 1 only.
std::vector<SuiteTask> PlanTasks(
    const TableReader& top, const Suite& suite, const std::vector<Source>& sources,
    const std::map<std::string, optimisers::Capabilities>& capabilities) {
  std::vector<SuiteTask> tasks;
  std::map<std::string, std::string> owner;  // run id -> the studies entry it comes from
  for (std::size_t i = 0; i < sources.size(); ++i) {
    for (const std::string& o : suite.optimisers) {
      SuiteTask task;
      task.study = sources[i].study;
      task.study_file = sources[i].file;
      task.problem = sources[i].problem;
      task.optimiser = o;
      task.budget = suite.budget;
      task.suite_file = suite.file;
      task.suite_sha256 = suite.sha256;
      for (const std::string& s : suite.settings) {
        const std::string prefix = Prefix(s);
        if (prefix == "harness" || prefix == "stop" || prefix == Family(o)) {
          task.settings.push_back(s);
        }
      }
      // Deterministic optimisers give the same run for every seed: run once.
      const std::size_t n_seeds = capabilities.at(o).stochastic ? suite.seeds.size() : 1;
      const std::vector<int> instances =
          task.problem.empty() ? suite.instances : std::vector<int>{1};
      for (const std::vector<double>& weights :
           WeightsOf(top, suite, sources[i], o, capabilities.at(o))) {
        task.weights = weights;
        for (const int instance : instances) {
          for (std::size_t k = 0; k < n_seeds; ++k) {
            task.seed = suite.seeds[k];
            task.instance = instance;
            task.run_id = results::MakeRunId(task.study, "", task.optimiser, task.seed,
                                             task.instance, task.weights);
            const auto [it, inserted] = owner.emplace(task.run_id, suite.studies[i]);
            if (!inserted) {
              top.Fail(model::IndexedKey("studies", i),
                       "'" + suite.studies[i] + "' gives the run id '" + task.run_id + "' of '" +
                           it->second + "' as well (two studies of one name?)");
            }
            tasks.push_back(task);
          }
        }
      }
    }
  }
  std::sort(tasks.begin(), tasks.end(),
            [](const SuiteTask& a, const SuiteTask& b) { return a.run_id < b.run_id; });
  return tasks;
}

}  // namespace

std::vector<std::string> SuiteTask::OptimiseArguments(const std::filesystem::path& out) const {
  std::vector<std::string> args{"optimise"};
  if (problem.empty()) {
    args.insert(args.end(), {"--study", study_file.string()});
  } else {
    args.insert(args.end(), {"--problem", problem});
  }
  args.insert(args.end(), {"--optimiser", optimiser, "--budget", std::to_string(budget), "--seed",
                           std::to_string(seed)});
  if (instance != 1) args.insert(args.end(), {"--instance", std::to_string(instance)});
  if (!weights.empty()) args.insert(args.end(), {"--weights", results::WeightsText(weights, ',')});
  for (const std::string& s : settings) args.insert(args.end(), {"--set", s});
  if (!suite_file.empty()) {
    args.insert(args.end(), {"--suite-file", std::filesystem::absolute(suite_file).string(),
                             "--suite-sha256", suite_sha256});
  }
  args.insert(args.end(), {"--out", out.string(), "--quiet", "--json", "--record-refusal"});
  return args;
}

std::filesystem::path LogFolder(const std::filesystem::path& dir) { return dir / ".logs"; }

std::filesystem::path SuiteTask::ResultFile(const std::filesystem::path& dir) const {
  return dir / (run_id + ".h5");
}
std::filesystem::path SuiteTask::StdoutLog(const std::filesystem::path& dir) const {
  return LogFolder(dir) / (run_id + ".json");
}
std::filesystem::path SuiteTask::StderrLog(const std::filesystem::path& dir) const {
  return LogFolder(dir) / (run_id + ".stderr");
}

Suite LoadSuite(const std::filesystem::path& file) {
  return ParseSuite(model::ReadInputFile(file, "suite"), file, file.parent_path());
}

namespace {

constexpr std::string_view kSuiteKeys[] = {"name",       "description", "budget",
                                           "seeds",      "instances",   "studies",
                                           "optimisers", "settings",    "weights"};

// The suite's keys read from its text, then `rest(top, suite)` with the reader of the top table
// (which lives only as long as this call).
template <class Rest>
Suite ReadSuite(std::string_view toml_text, const std::filesystem::path& file, Rest&& rest) {
  const toml::table root = model::ParseToml(toml_text, file.string());
  TableReader top(root, file.string(), "");
  top.Allow(kSuiteKeys);
  Suite suite;
  suite.file = file;
  suite.sha256 = results::Sha256Hex(toml_text);
  ReadKeys(top, suite);
  rest(top, suite);
  return suite;
}

}  // namespace

Suite ParseSuiteKeys(std::string_view toml_text, const std::filesystem::path& file) {
  return ReadSuite(toml_text, file, [](TableReader&, Suite&) {});
}

Suite ParseSuite(std::string_view toml_text, const std::filesystem::path& file,
                 const std::filesystem::path& base_dir) {
  return ReadSuite(toml_text, file, [&](TableReader& top, Suite& suite) {
    const auto capabilities = OptimiserCapabilities(top, suite);
    CheckSettings(top, suite);
    suite.tasks = PlanTasks(top, suite, ReadSources(top, suite, base_dir), capabilities);
  });
}

Shard ParseShard(std::string_view text) {
  const auto fail = [&] {
    throw std::invalid_argument("--shard " + std::string(text) +
                                ": expected I/N with 1 <= I <= N (e.g. 2/4)");
  };
  const auto slash = text.find('/');
  if (slash == std::string_view::npos) fail();
  Shard shard;
  const auto parse = [&](std::string_view part, int& value) {
    const auto [end, error] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (error != std::errc() || end != part.data() + part.size() || part.empty()) fail();
  };
  parse(text.substr(0, slash), shard.index);
  parse(text.substr(slash + 1), shard.count);
  if (shard.count < 1 || shard.index < 1 || shard.index > shard.count) fail();
  return shard;
}

std::vector<SuiteTask> TasksOfShard(const std::vector<SuiteTask>& tasks, Shard shard) {
  if (shard.count < 1 || shard.index < 1 || shard.index > shard.count) {
    throw std::invalid_argument("TasksOfShard: shard " + std::to_string(shard.index) + "/" +
                                std::to_string(shard.count) + " is not 1 <= I <= N");
  }
  std::vector<SuiteTask> out;
  for (std::size_t i = static_cast<std::size_t>(shard.index - 1); i < tasks.size();
       i += static_cast<std::size_t>(shard.count)) {
    out.push_back(tasks[i]);
  }
  return out;
}

}  // namespace vsopt::studies
