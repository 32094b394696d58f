#include "model/criteria.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "model/absorbed_power.hpp"
#include "model/comfort_measures.hpp"
#include "model/format.hpp"
#include "model/streaming_criteria.hpp"
#include "model/weighting.hpp"

namespace vsopt::model {

namespace {

constexpr const char* kStandardWk = "ISO 2631-1:1997 Wk";
constexpr const char* kStandardWb = "BS 6841:1987 Wb";
constexpr const char* kStandardWe = "ISO 2631-1:1997 We";

void CheckLength(const std::vector<double>& v, std::size_t n, const std::string& name) {
  if (v.size() != n) {
    throw std::invalid_argument("ComputeCriteria: " + name + " has " + std::to_string(v.size()) +
                                " samples, time has " + std::to_string(n));
  }
}

std::string AxleSuffix(int k) { return "_axle_" + std::to_string(k); }

}  // namespace

std::shared_ptr<const WeightingFilter> CachedCriteriaFilter(CriteriaFilter kind,
                                                            double sample_rate_hz) {
  struct Entry {
    CriteriaFilter kind;
    double rate;
    std::shared_ptr<const WeightingFilter> filter;
  };
  static std::mutex mutex;
  static std::vector<Entry> cache;
  std::lock_guard<std::mutex> lock(mutex);
  for (const Entry& e : cache) {
    if (e.kind == kind && e.rate == sample_rate_hz) return e.filter;
  }
  std::shared_ptr<const WeightingFilter> filter;
  switch (kind) {
    case CriteriaFilter::kWk:
      filter = std::make_shared<const WeightingFilter>(WeightingFilter::Wk(sample_rate_hz));
      break;
    case CriteriaFilter::kWb:
      filter = std::make_shared<const WeightingFilter>(WeightingFilter::Wb(sample_rate_hz));
      break;
    case CriteriaFilter::kWe:
      filter = std::make_shared<const WeightingFilter>(WeightingFilter::We(sample_rate_hz));
      break;
    case CriteriaFilter::kAbsorbedPower:
      filter = std::make_shared<const WeightingFilter>(AbsorbedPowerFilter(sample_rate_hz));
      break;
  }
  // A study uses one or two output rates; past 32 entries filters are built but not kept.
  if (cache.size() < 32) cache.push_back({kind, sample_rate_hz, filter});
  return filter;
}

std::vector<CriterionInfo> CriteriaCatalogue(int n_axles) {
  if (n_axles < 1) throw std::invalid_argument("CriteriaCatalogue: n_axles must be >= 1");
  std::vector<CriterionInfo> c = {
      {"rms_driver_acceleration", "m/s^2", "-",
       "RMS of the unweighted vertical acceleration at the driver seat"},
      {"wk_rms_driver_acceleration", "m/s^2", kStandardWk,
       "RMS of the Wk-weighted vertical driver acceleration (a_w)"},
      {"wb_rms_driver_acceleration", "m/s^2", kStandardWb,
       "RMS of the Wb-weighted vertical driver acceleration"},
      {"vdv_driver", "m/s^1.75", kStandardWk,
       "vibration dose value (integral of a_w^4 dt)^(1/4) of the Wk-weighted driver acceleration"},
      {"vdv_wb_driver", "m/s^1.75", kStandardWb,
       "vibration dose value of the Wb-weighted driver acceleration"},
      {"mtvv_driver", "m/s^2", kStandardWk,
       "maximum transient vibration value: largest 1 s running RMS of the Wk-weighted driver "
       "acceleration"},
      {"crest_factor_driver", "1", kStandardWk,
       "crest factor max|a_w| / a_w of the Wk-weighted driver acceleration"},
      {"absorbed_power_driver", "W", "Pradko & Lee 1966 (Project Chrono form)",
       "absorbed power of the vertical driver acceleration (6 W ride limit)"},
      {"max_abs_driver_acceleration", "m/s^2", "-",
       "largest |unweighted vertical driver acceleration|"},
      {"rms_body_acceleration", "m/s^2", "-",
       "RMS of the vertical acceleration of the body centre of gravity"},
      {"rms_pitch_acceleration", "rad/s^2", "-", "RMS of the body pitch acceleration"},
      {"we_rms_pitch_acceleration", "rad/s^2", kStandardWe,
       "RMS of the We-weighted (rotational) body pitch acceleration"},
      {"max_tyre_force", "N", "-", "largest vertical tyre force of any axle"},
  };
  for (int k = 1; k <= n_axles; ++k) {
    c.push_back({"max_tyre_force" + AxleSuffix(k), "N", "-",
                 "largest vertical tyre force of axle " + std::to_string(k) + " (1 = front)"});
  }
  c.push_back({"max_tyre_deflection", "m", "-",
               "largest tyre deflection from the unloaded radius, any axle (bottoming on the "
               "run-flat insert or rim; NaN when the response has no tyre deflection)"});
  c.push_back({"tyre_lift_off_fraction", "1", "-",
               "share of the samples with at least one wheel off the ground (tyre force 0)"});
  c.push_back({"max_suspension_compression", "m", "-",
               "largest suspension compression from the spring's zero-force length, any axle"});
  for (int k = 1; k <= n_axles; ++k) {
    c.push_back({"max_suspension_compression" + AxleSuffix(k), "m", "-",
                 "largest suspension compression of axle " + std::to_string(k)});
  }
  c.push_back({"max_suspension_travel", "m", "-",
               "largest |suspension deflection - static deflection|, any axle"});
  c.push_back({"bump_stop_contact_fraction", "1", "-",
               "share of the samples with at least one bump stop in contact (force > 0)"});
  return c;
}

std::optional<double> Criteria::Find(std::string_view name) const {
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) {
    if (names[i] == name) return values[i];
  }
  return std::nullopt;
}

double Criteria::Get(std::string_view name) const {
  const std::optional<double> v = Find(name);
  if (!v) throw std::out_of_range("Criteria: no criterion named '" + std::string(name) + "'");
  return *v;
}

Criteria ComputeCriteria(const Response& response, const CriteriaWindow& window) {
  const std::size_t n = response.samples();
  if (n == 0) throw std::invalid_argument("ComputeCriteria: the response has no samples");
  const auto n_axles = static_cast<int>(response.axles.size());
  if (n_axles < 1) throw std::invalid_argument("ComputeCriteria: the response has no axles");
  CheckLength(response.driver_acceleration, n, "driver_acceleration");
  CheckLength(response.body_acceleration, n, "body_acceleration");
  CheckLength(response.pitch_acceleration, n, "pitch_acceleration");
  for (int k = 0; k < n_axles; ++k) {
    const AxleResponse& a = response.axles[k];
    const std::string axle = "axles[" + std::to_string(k) + "].";
    CheckLength(a.tyre_force, n, axle + "tyre_force");
    CheckLength(a.suspension_deflection, n, axle + "suspension_deflection");
    CheckLength(a.bump_stop_force, n, axle + "bump_stop_force");
  }
  if (response.static_suspension_deflection.size() != response.axles.size()) {
    throw std::invalid_argument(
        "ComputeCriteria: static_suspension_deflection needs one value "
        "per axle");
  }
  double dt = response.output_dt_s;
  if (!(dt > 0.0) && n >= 2) dt = response.time[1] - response.time[0];
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("ComputeCriteria: output_dt_s must be positive");
  }
  const double rate = 1.0 / dt;

  // Window -> sample range [i0, i1), clipped to the run; half a sample of slack at each end.
  if (std::isnan(window.start_s) || std::isnan(window.end_s) || window.end_s < window.start_s) {
    throw std::invalid_argument("ComputeCriteria: window must have start_s <= end_s");
  }
  const double slack = 0.5 * dt;
  const auto first =
      std::lower_bound(response.time.begin(), response.time.end(), window.start_s - slack);
  const auto last =
      std::upper_bound(response.time.begin(), response.time.end(), window.end_s + slack);
  const auto i0 = static_cast<std::size_t>(first - response.time.begin());
  const auto i1 = static_cast<std::size_t>(last - response.time.begin());
  if (i1 <= i0) {
    throw std::invalid_argument("ComputeCriteria: window [" + FormatShortest(window.start_s) +
                                ", " + FormatShortest(window.end_s) +
                                "] s holds no sample of the run");
  }
  const std::size_t m = i1 - i0;
  auto in_window = [&](const std::vector<double>& v) {
    return std::span<const double>(v.data() + i0, m);
  };

  // Weighted signals: each filter runs over the whole history (from the zero state at t = 0);
  // only the window's samples are measured.
  std::vector<double> work(n);
  const std::span<const double> wk_win(work.data() + i0, m);
  CachedCriteriaFilter(CriteriaFilter::kWk, rate)->Filter(response.driver_acceleration, work);
  const double wk_rms = Rms(wk_win, dt);
  const double wk_vdv = Vdv(wk_win, dt);
  const double wk_mtvv = Mtvv(wk_win, dt, 1.0);
  const double wk_crest = CrestFactor(wk_win, dt);

  CachedCriteriaFilter(CriteriaFilter::kWb, rate)->Filter(response.driver_acceleration, work);
  const double wb_rms = Rms(wk_win, dt);
  const double wb_vdv = Vdv(wk_win, dt);

  CachedCriteriaFilter(CriteriaFilter::kAbsorbedPower, rate)
      ->Filter(response.driver_acceleration, work);
  const double absorbed_power = MeanSquare(wk_win, dt);

  CachedCriteriaFilter(CriteriaFilter::kWe, rate)->Filter(response.pitch_acceleration, work);
  const double we_pitch = Rms(wk_win, dt);

  Criteria out;
  const std::vector<CriterionInfo> catalogue = CriteriaCatalogue(n_axles);
  out.names.reserve(catalogue.size());
  for (const CriterionInfo& info : catalogue) out.names.push_back(info.name);
  std::vector<double>& v = out.values;
  v.reserve(catalogue.size());
  v.push_back(Rms(in_window(response.driver_acceleration), dt));
  v.push_back(wk_rms);
  v.push_back(wb_rms);
  v.push_back(wk_vdv);
  v.push_back(wb_vdv);
  v.push_back(wk_mtvv);
  v.push_back(wk_crest);
  v.push_back(absorbed_power);
  v.push_back(MaxAbs(in_window(response.driver_acceleration)));
  v.push_back(Rms(in_window(response.body_acceleration), dt));
  v.push_back(Rms(in_window(response.pitch_acceleration), dt));
  v.push_back(we_pitch);

  std::vector<double> max_tyre(n_axles), max_compression(n_axles);
  double max_travel = 0.0;
  double max_tyre_deflection = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < n_axles; ++k) {
    const AxleResponse& a = response.axles[k];
    const double* force = a.tyre_force.data() + i0;
    const double* deflection = a.suspension_deflection.data() + i0;
    const double static_deflection = response.static_suspension_deflection[k];
    max_tyre[k] = *std::max_element(force, force + m);
    max_compression[k] = *std::max_element(deflection, deflection + m);
    if (a.tyre_deflection.size() == n) {
      const double* tyre = a.tyre_deflection.data() + i0;
      max_tyre_deflection = std::max(max_tyre_deflection, *std::max_element(tyre, tyre + m));
    } else {
      max_tyre_deflection = std::numeric_limits<double>::quiet_NaN();  // not recorded
    }
    for (std::size_t i = 0; i < m; ++i) {
      max_travel = std::max(max_travel, std::abs(deflection[i] - static_deflection));
    }
  }
  std::size_t lifted = 0, on_stop = 0;
  for (std::size_t i = i0; i < i1; ++i) {
    bool any_lifted = false, any_on_stop = false;
    for (const AxleResponse& a : response.axles) {
      any_lifted = any_lifted || !(a.tyre_force[i] > 0.0);
      any_on_stop = any_on_stop || a.bump_stop_force[i] > 0.0;
    }
    lifted += any_lifted;
    on_stop += any_on_stop;
  }
  v.push_back(*std::max_element(max_tyre.begin(), max_tyre.end()));
  for (double f : max_tyre) v.push_back(f);
  v.push_back(max_tyre_deflection);
  v.push_back(static_cast<double>(lifted) / static_cast<double>(m));
  v.push_back(*std::max_element(max_compression.begin(), max_compression.end()));
  for (double c : max_compression) v.push_back(c);
  v.push_back(max_travel);
  v.push_back(static_cast<double>(on_stop) / static_cast<double>(m));
  if (v.size() != out.names.size()) {
    throw std::logic_error("ComputeCriteria: values and catalogue differ in length");
  }
  return out;
}

}  // namespace vsopt::model
