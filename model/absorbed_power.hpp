#pragma once
// Absorbed power (Pradko and Lee, 1966; the 6 W ride limit of military mobility practice), in the
// public form of Project Chrono (src/chrono/utils/ChFilters.h, ChAbsorbed_Power_Vertical):
//   H(s) = 14.5 s (s + 44) / ((s + 63)(s^2 + 24 s + 750))
// on vertical seat acceleration in ft/s^2; the absorbed power is the mean square of the output,
// in W (about 6.5 W for 1.7 m/s^2 RMS at 4.5 Hz).
#include <vector>

#include "model/weighting.hpp"

namespace vsopt::model {

inline constexpr double kFeetPerMetre = 1.0 / 0.3048;
inline constexpr double kAbsorbedPowerGain = 14.5;

// H(s) as two real stages (without the gain).
std::vector<AnalogStage> AbsorbedPowerStages();

// The filter above with the m -> ft conversion folded into its gain: its input is acceleration
// in m/s^2 and the mean square of its output is the absorbed power in W. AnalogResponse(f)
// therefore equals kFeetPerMetre * H(j 2 pi f).
WeightingFilter AbsorbedPowerFilter(double sample_rate_hz = WeightingFilter::kDefaultSampleRateHz);

}  // namespace vsopt::model
