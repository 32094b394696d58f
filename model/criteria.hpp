#pragma once
// Ride-comfort and vehicle-response criteria of one simulation (docs/criteria.md; the names:
// docs/interface.md §4). Every simulation computes all of them; studies pick and weight some.
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "model/response.hpp"

namespace vsopt::model {

struct CriterionInfo {
  std::string name;         // as in docs/interface.md §4 ("wk_rms_driver_acceleration")
  std::string unit;         // "m/s^2", "N", "1", ...
  std::string standard;     // "ISO 2631-1:1997 Wk", "BS 6841:1987 Wb", "-", ...
  std::string description;  // one line
};

// Every criterion for a vehicle with n_axles axles, in the order ComputeCriteria returns them
// (per-axle criteria such as max_tyre_force_axle_2 appear once per axle).
std::vector<CriterionInfo> CriteriaCatalogue(int n_axles);

// The part of the run the criteria are computed over; the default is the whole run.
struct CriteriaWindow {
  double start_s = 0.0;
  double end_s = std::numeric_limits<double>::infinity();
};

// Criterion values by name, in catalogue order.
struct Criteria {
  std::vector<std::string> names;
  std::vector<double> values;

  std::optional<double> Find(std::string_view name) const;
  // Throws std::out_of_range naming the criterion when it is not there.
  double Get(std::string_view name) const;
};

Criteria ComputeCriteria(const Response& response, const CriteriaWindow& window = {});

}  // namespace vsopt::model
