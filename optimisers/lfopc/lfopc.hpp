#pragma once
// LFOPC (Snyman 2000) on the Harness: gradients from Harness::EvaluateWithGradient (exact or
// finite differences, the harness decides), one iteration per LFOP step, the budget enforced
// strictly by the harness (BudgetMode::kStrict).
#include <string>

#include "optimisers/lfopc/leapfrog.hpp"
#include "optimisers/lfopc/option_set.hpp"
#include "optimisers/optimiser.hpp"

namespace vsopt::optimisers::lfopc {

struct LfopcOptions {
  PenaltyOptions penalty;
  bool box_scaling = true;  // z = x / (upper − lower) where both bounds are finite
  bool bound_rule = true;   // hold iterates within 2 fd steps of the bounds (thesis)
  bool IsValid(std::string* why) const { return penalty.IsValid(why); }
};

class Lfopc final : public Optimiser {
 public:
  Lfopc();
  std::string name() const override { return "lfopc"; }
  std::string description() const override;
  Capabilities capabilities() const override;
  void SetOption(std::string_view key, std::string_view value) override;
  std::vector<OptionInfo> Options() const override { return table_.List(); }
  const LfopcOptions& options() const { return options_; }

 protected:
  Outcome DoMinimise(Harness& problem, std::uint64_t seed) override;

 private:
  LfopcOptions options_;
  OptionSet table_;
};

// Adds the LFOP and penalty options of `options` to `table` under `prefix` ("" or "sub.").
void AddPenaltyOptions(const std::string& prefix, PenaltyOptions* options, OptionSet* table);

}  // namespace vsopt::optimisers::lfopc
