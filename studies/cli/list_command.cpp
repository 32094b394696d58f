// vsopt list optimisers|criteria|problems|targets|studies: what is available, one per line.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "model/criteria.hpp"
#include "optimisers/problems/problems.hpp"
#include "optimisers/registry.hpp"
#include "studies/cli/commands.hpp"
#include "studies/cli/format.hpp"
#include "studies/cli/settings.hpp"
#include "studies/study.hpp"
#include "studies/targets.hpp"

namespace vsopt::cli {
namespace {

// The optimisers, then the options of each (one block for optimisers whose options are the same):
// every key with its default, from the optimiser's option table.
int ListOptimisers() {
  Table table({"optimiser", "capabilities", "description"});
  struct Block {
    std::vector<std::string> names;
    std::vector<optimisers::OptionInfo> options;
  };
  std::vector<Block> blocks;
  auto same = [](const std::vector<optimisers::OptionInfo>& a,
                 const std::vector<optimisers::OptionInfo>& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const auto& x, const auto& y) {
      return x.key == y.key && x.value == y.value && x.help == y.help;
    });
  };
  for (const auto& name : optimisers::OptimiserNames()) {
    const auto optimiser = optimisers::MakeOptimiser(name);
    table.Add({name, optimisers::Describe(optimiser->capabilities()), optimiser->description()});
    std::vector<optimisers::OptionInfo> options = optimiser->Options();
    if (!blocks.empty() && Family(blocks.back().names.front()) == Family(name) &&
        same(blocks.back().options, options)) {
      blocks.back().names.push_back(name);
    } else {
      blocks.push_back({{name}, std::move(options)});
    }
  }
  table.Print(std::cout);
  for (const Block& b : blocks) {
    std::string names;
    for (const std::string& n : b.names) names += (names.empty() ? "" : ", ") + n;
    std::cout << "\nOptions of " << names << " (--set " << Family(b.names.front())
              << ".KEY=VALUE; KEY = default: what it is):\n"
              << SettingsHelp(Family(b.names.front()), b.options);
  }
  return 0;
}

int ListCriteria() {
  // Per-axle criteria are listed once, with <k> for the 1-based axle index.
  Table table({"criterion", "unit", "standard", "description"}, 4);
  for (auto info : model::CriteriaCatalogue(1)) {
    bool per_axle = false;
    for (const std::string axle : {"_axle_1", "axle_1_"}) {
      if (const auto at = info.name.find(axle); at != std::string::npos) {
        info.name.replace(at, axle.size(), axle == "_axle_1" ? "_axle_<k>" : "axle_<k>_");
        per_axle = true;
      }
    }
    // ... and so is its description ("of axle 1" would describe axle 1 only).
    const std::string of_axle = "of axle 1";
    if (const auto at = info.description.find(of_axle); per_axle && at != std::string::npos) {
      info.description.replace(at, of_axle.size(), "of axle <k>");
    }
    table.Add({info.name, info.unit, info.standard, info.description});
  }
  table.Print(std::cout);
  return 0;
}

int ListProblems() {
  Table table({"problem", "n", "constraints", "f*", "description"});
  for (const auto& info : optimisers::problems::ListProblems()) {
    const auto problem = optimisers::problems::MakeProblem(info.name);
    const auto known = problem->known_optimum();
    table.Add({info.name, std::to_string(problem->dimension()),
               std::to_string(problem->constraints().size()),
               known                    ? FormatNumber(known->f)
               : problem->known_front() ? "front"  // zdt1-3: a known Pareto front
                                        : "-",
               info.description});
  }
  table.Print(std::cout);
  return 0;
}

int ListTargets() {
  Table table({"target", "unit", "description"}, 3);
  for (const auto& info : studies::TargetCatalogue()) {
    table.Add({info.pattern, info.unit, info.description});
  }
  table.Print(std::cout);
  std::cout << "\n[*] is every axle; [k] one axle, 1-based from the front.\n";
  return 0;
}

// The study files shipped under studies/ of the source tree this binary was built from.
int ListStudies() {
  namespace fs = std::filesystem;
  const fs::path root(VSOPT_SOURCE_DIR);
  if (!fs::is_directory(root / "studies")) {
    std::cerr << "vsopt: no studies/ folder under " << root.string() << " (the source tree)\n";
    return 1;
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(root / "studies")) {
    if (entry.is_regular_file() && entry.path().extension() == ".toml") files.push_back(entry);
  }
  std::sort(files.begin(), files.end());
  Table table({"study file", "variables", "cases", "constraints", "description"}, 1);
  for (const fs::path& file : files) {
    const studies::Study study = studies::LoadStudy(file);
    table.Add({fs::relative(file, root).string(), std::to_string(study.variables.size()),
               std::to_string(study.cases.size()), std::to_string(study.constraints.size()),
               study.description.empty() ? study.name : study.description});
  }
  table.Print(std::cout);
  return 0;
}

}  // namespace

void AddList(CLI::App& app, int& status) {
  auto what = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand(
      "list", "List what is available: optimisers, criteria, problems, targets or studies");
  sub->add_option("what", *what, "optimisers | criteria | problems | targets | studies")
      ->required()
      ->check(CLI::IsMember({"optimisers", "criteria", "problems", "targets", "studies"}));
  sub->callback([what, &status] {
    if (*what == "optimisers") status = ListOptimisers();
    if (*what == "criteria") status = ListCriteria();
    if (*what == "problems") status = ListProblems();
    if (*what == "targets") status = ListTargets();
    if (*what == "studies") status = ListStudies();
  });
}

}  // namespace vsopt::cli
