#include "studies/suite.hpp"

#include <toml++/toml.h>
#include <algorithm>
#include <charconv>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "optimisers/problems/problems.hpp"
#include "optimisers/registry.hpp"
#include "results/run_file.hpp"
#include "studies/study.hpp"
#include "studies/toml_input.hpp"

namespace vsopt::studies {

namespace {

constexpr std::string_view kProblemPrefix = "problem:";

// "nlopt:LN_BOBYQA" -> "nlopt": the prefix of the optimiser's own settings (as `optimise --set`).
std::string Family(const std::string& optimiser) {
  return optimiser.substr(0, optimiser.find(':'));
}

std::vector<std::string> StringList(const toml::table& root, const std::string& file,
                                    const std::string& key, bool required) {
  const toml::node* node = root.get(key);
  if (node == nullptr) {
    if (required) throw InputError(file, key, "missing (a list of strings)");
    return {};
  }
  const toml::array* array = node->as_array();
  if (array == nullptr) throw InputError(file, key, "must be a list of strings");
  if (array->empty()) throw InputError(file, key, "must not be empty");
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const std::string where = key + "[" + std::to_string(i) + "]";
    const auto* s = (*array)[i].as_string();
    if (s == nullptr) throw InputError(file, where, "must be a string");
    if (s->get().empty()) throw InputError(file, where, "must not be empty");
    if (!seen.insert(s->get()).second) {
      throw InputError(file, where, "'" + s->get() + "' is listed twice");
    }
    out.push_back(s->get());
  }
  return out;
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
  for (const std::string& s : settings) args.insert(args.end(), {"--set", s});
  args.insert(args.end(), {"--out", out.string(), "--quiet", "--json", "--record-refusal"});
  return args;
}

Suite LoadSuite(const std::filesystem::path& file) {
  return ParseSuite(ReadInputFile(file, "suite"), file, file.parent_path());
}

Suite ParseSuite(std::string_view toml_text, const std::filesystem::path& file,
                 const std::filesystem::path& base_dir) {
  const std::string f = file.string();
  const toml::table root = ParseToml(toml_text, f);
  static const std::set<std::string> kKeys = {"name",       "budget",   "seeds",      "studies",
                                              "optimisers", "settings", "description"};
  for (const auto& [key, value] : root) {
    if (!kKeys.count(std::string(key.str()))) {
      throw InputError(f, std::string(key.str()),
                       "unknown key (known: name, description, budget, seeds, studies, "
                       "optimisers, settings)");
    }
  }

  Suite suite;
  suite.file = file;
  const auto* name = root.get_as<std::string>("name");
  if (name == nullptr) throw InputError(f, "name", "missing or not a string");
  if (name->get().empty()) throw InputError(f, "name", "must not be empty");
  suite.name = name->get();

  const auto* budget = root.get_as<std::int64_t>("budget");
  if (budget == nullptr) throw InputError(f, "budget", "missing or not an integer (evaluations)");
  if (budget->get() < 1) throw InputError(f, "budget", "must be at least 1 evaluation");
  if (budget->get() > std::numeric_limits<long>::max()) {
    throw InputError(f, "budget", "too large");
  }
  suite.budget = static_cast<long>(budget->get());

  if (const toml::node* seeds = root.get("seeds")) {
    const toml::array* array = seeds->as_array();
    if (array == nullptr || array->empty()) {
      throw InputError(f, "seeds", "must be a non-empty list of integers");
    }
    for (std::size_t i = 0; i < array->size(); ++i) {
      const auto* seed = (*array)[i].as_integer();
      const std::string where = "seeds[" + std::to_string(i) + "]";
      if (seed == nullptr) throw InputError(f, where, "must be an integer");
      // The run files store seeds as int64 (results/run_file.hpp).
      if (seed->get() < 0) throw InputError(f, where, "must be >= 0");
      const auto value = static_cast<std::uint64_t>(seed->get());
      if (std::find(suite.seeds.begin(), suite.seeds.end(), value) != suite.seeds.end()) {
        throw InputError(f, where, std::to_string(value) + " is listed twice");
      }
      suite.seeds.push_back(value);
    }
  } else {
    suite.seeds = {1};
  }

  suite.studies = StringList(root, f, "studies", true);
  suite.optimisers = StringList(root, f, "optimisers", true);
  suite.settings = StringList(root, f, "settings", false);
  if (root.contains("description") && !root.get_as<std::string>("description")) {
    throw InputError(f, "description", "must be a string");
  }

  // Every optimiser name, and whether its results depend on the seed.
  std::map<std::string, bool> stochastic;
  std::set<std::string> families;
  for (std::size_t i = 0; i < suite.optimisers.size(); ++i) {
    const std::string& o = suite.optimisers[i];
    try {
      stochastic[o] = optimisers::MakeOptimiser(o)->capabilities().stochastic;
    } catch (const std::exception& e) {
      throw InputError(f, "optimisers[" + std::to_string(i) + "]", e.what());
    }
    families.insert(Family(o));
  }

  // Settings: their form and prefix here; the values of the optimisers' own options by the
  // optimisers (SetOption); harness./stop. values by the command line before any task runs.
  for (std::size_t i = 0; i < suite.settings.size(); ++i) {
    const std::string& s = suite.settings[i];
    const std::string where = "settings[" + std::to_string(i) + "]";
    const auto eq = s.find('=');
    const auto dot = s.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 ||
        eq == dot + 1) {
      throw InputError(f, where, "'" + s + "': expected PREFIX.KEY=VALUE (e.g. lfopc.delta=0.5)");
    }
    const std::string prefix = s.substr(0, dot);
    if (prefix == "harness" || prefix == "stop") continue;
    if (!families.count(prefix)) {
      throw InputError(f, where,
                       "'" + s + "': prefix '" + prefix +
                           "' is neither harness, stop nor the family of a listed optimiser");
    }
    for (const std::string& o : suite.optimisers) {
      if (Family(o) != prefix) continue;
      try {
        optimisers::MakeOptimiser(o)->SetOption(s.substr(dot + 1, eq - dot - 1), s.substr(eq + 1));
      } catch (const std::exception& e) {
        throw InputError(f, where, e.what());
      }
    }
  }

  // Every study file is read and checked now, so that a bad one stops the suite before any run.
  struct Source {
    std::string study;  // the record's study: the study's name or "problem:<name>"
    std::filesystem::path file;
    std::string problem;
  };
  std::vector<Source> sources;
  for (std::size_t i = 0; i < suite.studies.size(); ++i) {
    const std::string& entry = suite.studies[i];
    const std::string where = "studies[" + std::to_string(i) + "]";
    if (entry.rfind(kProblemPrefix, 0) == 0) {
      const std::string problem = entry.substr(kProblemPrefix.size());
      try {
        optimisers::problems::MakeProblem(problem);
      } catch (const std::exception& e) {
        throw InputError(f, where, e.what());
      }
      sources.push_back({entry, {}, problem});
    } else {
      const std::filesystem::path path = std::filesystem::absolute(base_dir / entry);
      if (!std::filesystem::is_regular_file(path)) {
        throw InputError(f, where, "no study file '" + path.string() + "'");
      }
      sources.push_back({LoadStudy(path).name, path.lexically_normal(), ""});
    }
  }

  std::map<std::string, std::string> owner;  // run id -> the studies entry it comes from
  for (std::size_t i = 0; i < sources.size(); ++i) {
    for (const std::string& o : suite.optimisers) {
      SuiteTask task;
      task.study = sources[i].study;
      task.study_file = sources[i].file;
      task.problem = sources[i].problem;
      task.optimiser = o;
      task.budget = suite.budget;
      for (const std::string& s : suite.settings) {
        const std::string prefix = s.substr(0, s.find('.'));
        if (prefix == "harness" || prefix == "stop" || prefix == Family(o)) {
          task.settings.push_back(s);
        }
      }
      // Deterministic optimisers give the same run for every seed: run once.
      const std::size_t n_seeds = stochastic.at(o) ? suite.seeds.size() : 1;
      for (std::size_t k = 0; k < n_seeds; ++k) {
        task.seed = suite.seeds[k];
        task.run_id = results::MakeRunId(task.study, "", task.optimiser, task.seed);
        const auto [it, inserted] = owner.emplace(task.run_id, suite.studies[i]);
        if (!inserted) {
          throw InputError(f, "studies[" + std::to_string(i) + "]",
                           "'" + suite.studies[i] + "' gives the run id '" + task.run_id +
                               "' of '" + it->second + "' as well (two studies of one name?)");
        }
        suite.tasks.push_back(task);
      }
    }
  }
  std::sort(suite.tasks.begin(), suite.tasks.end(),
            [](const SuiteTask& a, const SuiteTask& b) { return a.run_id < b.run_id; });
  return suite;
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
