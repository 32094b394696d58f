#pragma once
// The settings of `optimise --set` and of a suite's `settings` (defined in optimise_command.cpp,
// beside the option that takes them): "<family>.KEY=VALUE" to the optimiser, "harness.KEY=VALUE"
// and "stop.KEY=VALUE" to the harness options.
#include <string>
#include <vector>

#include "optimisers/harness.hpp"
#include "optimisers/optimiser.hpp"

namespace vsopt::cli {

// "nlopt:LN_BOBYQA" -> "nlopt", "ceres:lm" -> "ceres", "dynamic-q" -> "dynamic-q".
std::string Family(const std::string& optimiser);
// std::invalid_argument (or the optimiser's OptionError) for a bad setting.
void ApplySetting(const std::string& setting, const std::string& family,
                  optimisers::Optimiser& optimiser, optimisers::HarnessOptions& harness);
// One line per option, "  <prefix>.<key> (<value>): <help> (<valid>)", for --help and `list`.
std::string SettingsHelp(const std::string& prefix,
                         const std::vector<optimisers::OptionInfo>& options);

}  // namespace vsopt::cli
