#pragma once
// A road: heights on a uniform grid of distances, linear between samples, level outside.
// Every road type (ISO 8608, paving, obstacles, CSV tables) becomes one of these, so the
// simulation reads any road the same way and in O(1) per look-up.
#include <string>
#include <vector>

namespace vsopt::model {

class RoadProfile {
 public:
  // heights_m[i] is the height at start_m + i * spacing_m; at least two samples, spacing > 0.
  RoadProfile(double start_m, double spacing_m, std::vector<double> heights_m,
              std::string description);

  // Height in m at a distance in m along the road (x forward). Before the first sample the road
  // is level at the first height, after the last at the last height (docs/interface.md §2).
  double Height(double distance_m) const {
    const double u = (distance_m - start_m_) * inverse_spacing_;
    if (u <= 0.0) return heights_.front();
    const auto i = static_cast<std::size_t>(u);
    if (i + 1 >= heights_.size()) return heights_.back();
    const double t = u - static_cast<double>(i);
    return heights_[i] + t * (heights_[i + 1] - heights_[i]);
  }
  // Slope dh/dx of the segment under the distance (0 on the level parts).
  double Slope(double distance_m) const {
    const double u = (distance_m - start_m_) * inverse_spacing_;
    if (u <= 0.0) return 0.0;
    const auto i = static_cast<std::size_t>(u);
    if (i + 1 >= heights_.size()) return 0.0;
    return (heights_[i + 1] - heights_[i]) * inverse_spacing_;
  }

  double start_m() const { return start_m_; }
  double end_m() const { return start_m_ + spacing_m_ * static_cast<double>(heights_.size() - 1); }
  double spacing_m() const { return spacing_m_; }
  const std::vector<double>& heights_m() const { return heights_; }
  // One line saying what the road is ("ISO 8608 Gd(n0) = 2.048e-03 m^3, w = 2, 1000 m, seed 1").
  const std::string& description() const { return description_; }

 private:
  double start_m_;
  double spacing_m_;
  double inverse_spacing_;
  std::vector<double> heights_;
  std::string description_;
};

}  // namespace vsopt::model
