#pragma once
// Criteria computed while a simulation runs, sample by sample, instead of from its recorded time
// histories (docs/criteria.md): the weighting filters, VDV, peaks, fractions and the MTVV window
// are updated at every output sample, so an evaluation keeps no time history and its memory does
// not grow with the road's length (the MTVV window holds 1 s of samples). Only the criteria asked
// for are computed.
//
// The values equal ComputeCriteria's over the recorded run bit for bit: every sum, filter stage
// and maximum runs in the same order with the same operations (the trapezoid's four interleaved
// partial sums, std::max's treatment of NaN, max_element's first largest).
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "model/comfort_measures.hpp"
#include "model/criteria.hpp"
#include "model/weighting.hpp"

namespace vsopt::model {

// The filters of the criteria at a sample rate, designed once per process and rate (the design
// search costs milliseconds) and shared by every thread.
enum class CriteriaFilter { kWk, kWb, kWe, kAbsorbedPower };
std::shared_ptr<const WeightingFilter> CachedCriteriaFilter(CriteriaFilter kind,
                                                            double sample_rate_hz);

// What an evaluation needs: a window and the criteria to compute (catalogue names; empty: all).
// Criteria not asked for come out NaN, in catalogue order like the others.
struct CriteriaRequest {
  CriteriaWindow window;
  std::vector<std::string> names;
};

// The constants of streaming criteria for one run: which criteria, over which samples, with which
// filters. Built before the run; the simulation loops feed it samples (criteria_accumulator-inl.h).
class CriteriaPlan {
 public:
  // A run of `samples` output samples, sample j at time (j * output_every) * dt_s, for a vehicle
  // with n_axles axles. Throws std::invalid_argument where ComputeCriteria would for that run (no
  // sample, a non-positive step, a window holding no sample, a sample rate the weighting filters
  // refuse) and for an unknown criterion name.
  CriteriaPlan(int n_axles, double dt_s, int output_every, std::size_t samples,
               const CriteriaRequest& request);

  // A cascade run over every sample from a zero state: y = gain * (the last biquad's output).
  struct Cascade {
    bool on = false;
    std::vector<WeightingFilter::Biquad> biquads;
    double gain = 1.0;
  };
  // The measured window: samples [first, first + count), count >= 1.
  std::size_t first() const { return first_; }
  std::size_t count() const { return count_; }
  std::size_t samples() const { return samples_; }
  double output_dt_s() const { return output_dt_s_; }
  int n_axles() const { return n_axles_; }
  // MTVV window length in samples (ISO 2631-1, 1 s); 0 when the window is shorter (MTVV is then
  // the RMS of the whole window, as Mtvv does).
  std::size_t mtvv_samples() const { return mtvv_samples_; }
  const Cascade& wk() const { return wk_; }
  const Cascade& wb() const { return wb_; }
  const Cascade& absorbed_power() const { return absorbed_power_; }
  const Cascade& we() const { return we_; }

  // The catalogue (names in ComputeCriteria's order) and which of them are asked for.
  const std::vector<std::string>& names() const { return names_; }
  bool wanted(std::size_t catalogue_index) const { return wanted_[catalogue_index]; }
  // Groups of measurements, each on when any criterion that needs it is asked for.
  bool driver_unweighted() const { return driver_unweighted_; }  // RMS, max |a|
  bool body() const { return body_; }
  bool pitch() const { return pitch_; }
  bool wk_vdv() const { return wk_vdv_; }
  bool wb_vdv() const { return wb_vdv_; }
  bool wk_peak() const { return wk_peak_; }  // crest factor
  bool mtvv() const { return mtvv_; }
  bool tyre_forces() const { return tyre_forces_; }  // max per axle, lift-off
  bool tyre_deflection() const { return tyre_deflection_; }
  bool compression() const { return compression_; }  // max per axle, travel
  bool bump_stops() const { return bump_stops_; }

 private:
  int n_axles_;
  std::size_t samples_, first_ = 0, count_ = 0, mtvv_samples_ = 0;
  double output_dt_s_;
  Cascade wk_, wb_, absorbed_power_, we_;
  std::vector<std::string> names_;
  std::vector<bool> wanted_;
  bool driver_unweighted_ = false, body_ = false, pitch_ = false, wk_vdv_ = false, wb_vdv_ = false,
       wk_peak_ = false, mtvv_ = false, tyre_forces_ = false, tyre_deflection_ = false,
       compression_ = false, bump_stops_ = false;
};

// What one lane of a streaming run measured, in the form ComputeCriteria finishes its measures
// from (comfort_measures.hpp), turned into criterion values in catalogue order (NaN for those not
// asked for). `static_compression` is the run's static suspension compression per axle (m).
struct StreamedMeasures {
  TrapezoidSums driver_sq, body_sq, pitch_sq, wk_sq, wk_quartic, wb_sq, wb_quartic, ap_sq, we_sq;
  double driver_max_abs[2] = {0.0, 0.0}, wk_max_abs[2] = {0.0, 0.0};
  double mtvv_best = 0.0;
  std::vector<double> max_tyre_force, max_tyre_deflection, max_compression;  // per axle
  double max_travel = 0.0;
  double lifted = 0.0, on_stop = 0.0;  // sample counts
};
Criteria FinishCriteria(const CriteriaPlan& plan, const StreamedMeasures& m);

}  // namespace vsopt::model
