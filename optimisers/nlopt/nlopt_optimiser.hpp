#pragma once
// NLopt 2.7.1 (S.G. Johnson, "The NLopt nonlinear-optimization package",
// https://github.com/stevengj/nlopt) behind the common Optimiser interface: `nlopt:<ALGORITHM>`
// with NLopt's own algorithm names, and `nlopt:AUGLAG:<LOCAL>` (the augmented Lagrangian of
// Conn, Gould and Toint / Birgin and Martinez around a local method, which then only sees bounds).
// Notes on how this differs from plain NLopt use: see README.md beside this file.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "optimisers/optimiser.hpp"

namespace vsopt::optimisers {

// `algorithm` without the "nlopt:" prefix: "LN_BOBYQA", "AUGLAG" (local LN_BOBYQA),
// "AUGLAG:LD_SLSQP", ... Throws OptionError for an algorithm not adapted, listing the known ones.
std::unique_ptr<Optimiser> MakeNloptOptimiser(std::string_view algorithm);
// Every nlopt:... name, prefix included.
std::vector<std::string> NloptOptimiserNames();

}  // namespace vsopt::optimisers
