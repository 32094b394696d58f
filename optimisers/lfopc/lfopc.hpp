#pragma once
// LFOPC (Snyman 2000) on the Harness: gradients from Harness::EvaluateWithGradient (exact or
// finite differences, the harness decides), one iteration per LFOP step, the budget enforced
// strictly by the harness (BudgetMode::kStrict).
#include <string>

#include "optimisers/lfopc/leapfrog.hpp"
#include "optimisers/optimiser.hpp"

namespace vsopt::optimisers::lfopc {

struct LfopcOptions {
  PenaltyOptions penalty;
  bool box_scaling = true;  // z = x / (upper − lower) where both bounds are finite
  bool bound_rule = true;   // hold iterates within 2 fd steps of the bounds (thesis)
};
// PenaltyTable's options, then box_scaling and bound_rule: --set lfopc.*.
const OptionTable<LfopcOptions>& LfopcTable();

class Lfopc final : public Optimiser {
 public:
  std::string name() const override { return "lfopc"; }
  std::string description() const override;
  Capabilities capabilities() const override;
  void SetOption(std::string_view key, std::string_view value) override;
  std::vector<OptionInfo> Options() const override { return LfopcTable().List(options_); }
  const LfopcOptions& options() const { return options_; }

 protected:
  Outcome DoMinimise(Harness& harness, std::uint64_t seed) override;

 private:
  LfopcOptions options_;
};

}  // namespace vsopt::optimisers::lfopc
