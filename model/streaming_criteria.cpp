#include "model/streaming_criteria.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "model/comfort_measures.hpp"
#include "model/format.hpp"

namespace vsopt::model {
namespace {

// The first sample index j in [0, samples] for which before(time_j) is false, where time_j =
// (j * every) * dt exactly as the simulation forms it (so the bounds are those of
// std::lower_bound/upper_bound over the recorded times).
template <typename Before>
std::size_t FirstNotBefore(std::size_t samples, double dt_s, int every, Before before) {
  std::size_t lo = 0, hi = samples;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    const double t = static_cast<double>(static_cast<long>(mid) * every) * dt_s;
    if (before(t)) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo;
}

CriteriaPlan::Cascade CascadeOf(CriteriaFilter kind, double rate_hz) {
  const std::shared_ptr<const WeightingFilter> f = CachedCriteriaFilter(kind, rate_hz);
  return {true, f->biquads(), f->gain()};
}

}  // namespace

CriteriaPlan::CriteriaPlan(int n_axles, double dt_s, int output_every, std::size_t samples,
                           const CriteriaRequest& request)
    : n_axles_(n_axles), samples_(samples), output_dt_s_(dt_s * static_cast<double>(output_every)) {
  // The checks and messages of ComputeCriteria, in its order.
  if (samples == 0) throw std::invalid_argument("ComputeCriteria: the response has no samples");
  if (n_axles < 1) throw std::invalid_argument("ComputeCriteria: the response has no axles");
  if (output_every < 1) throw std::invalid_argument("ComputeCriteria: output_every must be >= 1");
  const double dt = output_dt_s_;
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("ComputeCriteria: output_dt_s must be positive");
  }
  const CriteriaWindow& window = request.window;
  if (std::isnan(window.start_s) || std::isnan(window.end_s) || window.end_s < window.start_s) {
    throw std::invalid_argument("ComputeCriteria: window must have start_s <= end_s");
  }
  const double slack = 0.5 * dt;
  const double start = window.start_s - slack, end = window.end_s + slack;
  first_ = FirstNotBefore(samples, dt_s, output_every, [start](double t) { return t < start; });
  const std::size_t stop =
      FirstNotBefore(samples, dt_s, output_every, [end](double t) { return !(end < t); });
  if (stop <= first_) {
    throw std::invalid_argument("ComputeCriteria: window [" + FormatShortest(window.start_s) +
                                ", " + FormatShortest(window.end_s) +
                                "] s holds no sample of the run");
  }
  count_ = stop - first_;

  for (const CriterionInfo& info : CriteriaCatalogue(n_axles)) names_.push_back(info.name);
  wanted_.assign(names_.size(), request.names.empty());
  for (const std::string& name : request.names) {
    const auto it = std::find(names_.begin(), names_.end(), name);
    if (it == names_.end()) {
      throw std::invalid_argument("CriteriaPlan: no criterion named '" + name + "'");
    }
    wanted_[static_cast<std::size_t>(it - names_.begin())] = true;
  }
  auto want = [&](std::string_view name) {
    const auto it = std::find(names_.begin(), names_.end(), name);
    return wanted_[static_cast<std::size_t>(it - names_.begin())];
  };
  auto want_prefix = [&](std::string_view prefix) {
    for (std::size_t i = 0; i < names_.size(); ++i) {
      if (wanted_[i] && names_[i].starts_with(prefix)) return true;
    }
    return false;
  };
  driver_unweighted_ = want("rms_driver_acceleration") || want("max_abs_driver_acceleration");
  body_ = want("rms_body_acceleration");
  pitch_ = want("rms_pitch_acceleration");
  wk_vdv_ = want("vdv_driver");
  wb_vdv_ = want("vdv_wb_driver");
  wk_peak_ = want("crest_factor_driver");
  mtvv_ = want("mtvv_driver");
  tyre_forces_ = want_prefix("max_tyre_force") || want("tyre_lift_off_fraction");
  tyre_deflection_ = want("max_tyre_deflection");
  compression_ = want_prefix("max_suspension_compression") || want("max_suspension_travel");
  bump_stops_ = want("bump_stop_contact_fraction");
  const double rate = 1.0 / dt;
  // In ComputeCriteria's order, so that a rate the filters refuse gives its message.
  if (want("wk_rms_driver_acceleration") || wk_vdv_ || mtvv_ || wk_peak_) {
    wk_ = CascadeOf(CriteriaFilter::kWk, rate);
  }
  if (want("wb_rms_driver_acceleration") || wb_vdv_) wb_ = CascadeOf(CriteriaFilter::kWb, rate);
  if (want("absorbed_power_driver")) {
    absorbed_power_ = CascadeOf(CriteriaFilter::kAbsorbedPower, rate);
  }
  if (want("we_rms_pitch_acceleration")) we_ = CascadeOf(CriteriaFilter::kWe, rate);
  if (mtvv_) {
    const auto m = static_cast<std::size_t>(std::llround(1.0 / dt));  // tau = 1 s
    if (m >= 1 && count_ >= m) mtvv_samples_ = m;
  }
}

Criteria FinishCriteria(const CriteriaPlan& plan, const StreamedMeasures& m) {
  const double dt = plan.output_dt_s();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto count = static_cast<double>(plan.count());
  auto rms = [dt](const TrapezoidSums& s) { return std::sqrt(s.Mean(dt)); };
  auto vdv = [dt](const TrapezoidSums& s) { return std::sqrt(std::sqrt(s.Integral(dt))); };
  auto first_largest = [](const std::vector<double>& v) {
    return *std::max_element(v.begin(), v.end());
  };
  const double wk_rms = rms(m.wk_sq);
  std::vector<double> v = {
      rms(m.driver_sq),
      wk_rms,
      rms(m.wb_sq),
      vdv(m.wk_quartic),
      vdv(m.wb_quartic),
      plan.mtvv_samples() > 0 ? MtvvFromSum(m.mtvv_best, plan.mtvv_samples()) : wk_rms,
      CrestFactor(std::max(m.wk_max_abs[0], m.wk_max_abs[1]), wk_rms),
      m.ap_sq.Mean(dt),
      std::max(m.driver_max_abs[0], m.driver_max_abs[1]),
      rms(m.body_sq),
      rms(m.pitch_sq),
      rms(m.we_sq),
  };
  v.push_back(first_largest(m.max_tyre_force));
  v.insert(v.end(), m.max_tyre_force.begin(), m.max_tyre_force.end());
  double max_tyre_deflection = -std::numeric_limits<double>::infinity();
  for (double d : m.max_tyre_deflection) max_tyre_deflection = std::max(max_tyre_deflection, d);
  v.push_back(max_tyre_deflection);
  v.push_back(m.lifted / count);
  v.push_back(first_largest(m.max_compression));
  v.insert(v.end(), m.max_compression.begin(), m.max_compression.end());
  v.push_back(m.max_travel);
  v.push_back(m.on_stop / count);
  if (v.size() != plan.names().size()) {
    throw std::logic_error("FinishCriteria: values and catalogue differ in length");
  }
  Criteria out;
  out.names = plan.names();
  out.values = std::move(v);
  for (std::size_t i = 0; i < out.values.size(); ++i) {
    if (!plan.wanted(i)) out.values[i] = nan;
  }
  return out;
}

}  // namespace vsopt::model
