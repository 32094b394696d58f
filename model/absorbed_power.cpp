#include "model/absorbed_power.hpp"

namespace vsopt::model {

std::vector<AnalogStage> AbsorbedPowerStages() {
  // s / (s^2 + 24 s + 750) and (s + 44) / (s + 63): Chrono's H(s) split into real stages.
  return {{{0.0, 1.0, 0.0}, {1.0, 24.0, 750.0}}, {{0.0, 1.0, 44.0}, {0.0, 1.0, 63.0}}};
}

WeightingFilter AbsorbedPowerFilter(double sample_rate_hz) {
  return WeightingFilter("absorbed_power", AbsorbedPowerStages(),
                         kAbsorbedPowerGain * kFeetPerMetre, sample_rate_hz);
}

}  // namespace vsopt::model
