#include "optimisers/registry.hpp"

#include <functional>

#include "optimisers/dynamic_q/dynamic_q.hpp"
#include "optimisers/family_plugins.hpp"
#include "optimisers/lfopc/lfopc.hpp"
#include "optimisers/library_adapters.hpp"

namespace vsopt::optimisers {

namespace {

// One entry per optimiser, or per family sharing a prefix ("nlopt:", "ceres:").
struct Entry {
  std::string name;  // exact name, or a prefix ending in ':'
  // Makes the optimiser; for a prefix it gets the full name and throws OptionError for an
  // unknown variant.
  std::function<std::unique_ptr<Optimiser>(std::string_view name)> make;
  // For a prefix: every full name it accepts, in listing order (null for an exact name).
  std::function<std::vector<std::string>()> variants;
};

// The library families are plug-ins (family_plugins.hpp), opened only when one of their names is
// made or listed. To add an optimiser, add one line here (and its #include above), e.g.
//   {"lfopc", [](std::string_view) { return std::make_unique<Lfopc>(); }, nullptr},
//   {"pagmo:", [](std::string_view n) { return Plugin(Family::kPagmo).make_optimiser(n); }, ...},
const std::vector<Entry>& Table() {
  static const std::vector<Entry> table = {
      {"lfopc", [](std::string_view) { return std::make_unique<lfopc::Lfopc>(); }, nullptr},
      {"dynamic-q", [](std::string_view) { return std::make_unique<dynamic_q::DynamicQ>(); },
       nullptr},
      // Library adapters (optimisers/library_adapters.hpp).
      {"nlopt:", [](std::string_view n) { return MakeLibraryOptimiser(n); },
       [] { return Plugin(Family::kNlopt).optimiser_names(); }},
      {"ipopt", [](std::string_view n) { return MakeLibraryOptimiser(n); }, nullptr},
      {"ceres", [](std::string_view n) { return MakeLibraryOptimiser(n); }, nullptr},
      {"ceres:", [](std::string_view n) { return MakeLibraryOptimiser(n); },
       [] {
         return std::vector<std::string>{"ceres:lm", "ceres:dogleg"};
       }},
      {"pagmo:", [](std::string_view n) { return Plugin(Family::kPagmo).make_optimiser(n); },
       [] { return Plugin(Family::kPagmo).optimiser_names(); }},
  };
  return table;
}

bool IsPrefix(const std::string& name) { return !name.empty() && name.back() == ':'; }

}  // namespace

std::vector<std::string> OptimiserNames() {
  std::vector<std::string> names;
  for (const Entry& e : Table()) {
    if (IsPrefix(e.name) && e.variants) {
      for (std::string& v : e.variants()) names.push_back(std::move(v));
    } else if (!IsPrefix(e.name)) {
      names.push_back(e.name);
    }
  }
  return names;
}

std::unique_ptr<Optimiser> MakeOptimiser(std::string_view name) {
  for (const Entry& e : Table()) {
    const bool match = IsPrefix(e.name)
                           ? name.substr(0, e.name.size()) == e.name && name.size() > e.name.size()
                           : name == e.name;
    if (match) return e.make(name);
  }
  std::string known;
  for (const std::string& n : OptimiserNames()) known += (known.empty() ? "" : ", ") + n;
  throw OptionError("unknown optimiser '" + std::string(name) +
                    "' (known: " + (known.empty() ? "none" : known) + ")");
}

}  // namespace vsopt::optimisers
