#include "model/road_profile.hpp"

#include <cmath>
#include <stdexcept>

namespace vsopt::model {

RoadProfile::RoadProfile(double start_m, double spacing_m, std::vector<double> heights_m,
                         std::string description)
    : start_m_(start_m),
      spacing_m_(spacing_m),
      inverse_spacing_(1.0 / spacing_m),
      heights_(std::move(heights_m)),
      description_(std::move(description)) {
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m)) {
    throw std::invalid_argument("RoadProfile: spacing must be positive and finite");
  }
  if (heights_.size() < 2) throw std::invalid_argument("RoadProfile: needs at least two samples");
  for (double h : heights_) {
    if (!std::isfinite(h)) throw std::invalid_argument("RoadProfile: a height is not finite");
  }
}

}  // namespace vsopt::model
