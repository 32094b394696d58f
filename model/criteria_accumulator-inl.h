// Streaming criteria for N lanes (designs) at once, one Highway target per inclusion (included by
// a foreach_target translation unit inside its per-target namespace; streaming_criteria.hpp has
// what is computed and why it equals ComputeCriteria bit for bit). Every lane runs the same IEEE
// operations as the scalar measures, so a lane's values do not depend on the lane count.
#if defined(VSOPT_MODEL_CRITERIA_ACCUMULATOR_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef VSOPT_MODEL_CRITERIA_ACCUMULATOR_INL_H_
#undef VSOPT_MODEL_CRITERIA_ACCUMULATOR_INL_H_
#else
#define VSOPT_MODEL_CRITERIA_ACCUMULATOR_INL_H_
#endif

#include <hwy/highway.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "model/streaming_criteria.hpp"
#include "model/vehicle.hpp"

HWY_BEFORE_NAMESPACE();
namespace vsopt::model::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// What the loops hand over at one output sample: per lane (designs), the body accelerations and
// per axle the tyre force, tyre deflection, suspension compression and bump-stop force.
template <class D>
struct LaneSample {
  static constexpr std::size_t kLanes = hn::MaxLanes(D());
  HWY_ALIGN double driver[kLanes];  // m/s^2, a_z + x_driver a_theta
  HWY_ALIGN double body[kLanes];    // m/s^2
  HWY_ALIGN double pitch[kLanes];   // rad/s^2
  HWY_ALIGN double tyre_force[kMaxAxles][kLanes];
  HWY_ALIGN double tyre_deflection[kMaxAxles][kLanes];
  HWY_ALIGN double compression[kMaxAxles][kLanes];
  HWY_ALIGN double bump_stop_force[kMaxAxles][kLanes];
};

template <class D>
class CriteriaAccumulator {
  using V = hn::Vec<D>;
  static constexpr std::size_t kLanes = hn::MaxLanes(D());

 public:
  // static_compression[k * kLanes + l]: axle k's static suspension compression in lane l (m).
  CriteriaAccumulator(const CriteriaPlan& plan, const double* static_compression)
      : plan_(plan), n_axles_(plan.n_axles()), last_(plan.first() + plan.count() - 1) {
    const std::size_t count = plan.count();
    n4_ = count - count % 4;
    n2_ = count - count % 2;
    // Slots of kLanes doubles; the layout below.
    filter_offset_[0] = 0;
    const CriteriaPlan::Cascade* cascades[4] = {&plan.wk(), &plan.wb(), &plan.absorbed_power(),
                                                &plan.we()};
    std::size_t slots = 0;
    for (int f = 0; f < 4; ++f) {
      filter_offset_[f] = slots;
      if (cascades[f]->on) slots += 2 * cascades[f]->biquads.size();
    }
    for (int s = 0; s < kTrapezoids; ++s) {
      trapezoid_offset_[s] = slots;
      slots += 6;  // sum[4], first, last
    }
    max_abs_offset_ = slots;  // driver m0, m1; wk m0, m1
    slots += 4;
    mtvv_offset_ = slots;  // running sum, best
    slots += 2;
    axle_offset_ = slots;  // per axle: max tyre force, max tyre deflection, max compression
    slots += 3 * static_cast<std::size_t>(n_axles_);
    static_offset_ = slots;  // per axle: static compression
    slots += static_cast<std::size_t>(n_axles_);
    travel_offset_ = slots;  // max travel, lifted count, on-stop count
    slots += 3;
    state_.assign(slots * kLanes, 0.0);
    for (int k = 0; k < n_axles_; ++k) {
      std::copy_n(static_compression + static_cast<std::size_t>(k) * kLanes, kLanes,
                  Slot(static_offset_ + static_cast<std::size_t>(k)));
    }
    if (plan.mtvv_samples() > 0) ring_.assign(plan.mtvv_samples() * kLanes, 0.0);
  }

  // Sample j of the run (j = 0, 1, ... in order).
  HWY_INLINE void Add(std::size_t j, const LaneSample<D>& s) {
    const D d;
    const V driver = hn::LoadU(d, s.driver);
    const CriteriaPlan& p = plan_;
    // The filters see every sample from t = 0 (the zero state assumes a zero input before).
    V wk = hn::Zero(d), wb = hn::Zero(d), ap = hn::Zero(d), we = hn::Zero(d);
    if (p.wk().on) wk = Filter(p.wk(), filter_offset_[0], driver);
    if (p.wb().on) wb = Filter(p.wb(), filter_offset_[1], driver);
    if (p.absorbed_power().on) ap = Filter(p.absorbed_power(), filter_offset_[2], driver);
    const V pitch = hn::LoadU(d, s.pitch);
    if (p.we().on) we = Filter(p.we(), filter_offset_[3], pitch);
    if (j < p.first() || j > last_) return;
    const std::size_t r = j - p.first();  // index in the window
    const std::size_t slot4 = r < n4_ ? r % 4 : 0, slot2 = r < n2_ ? r % 2 : 0;
    const bool first = r == 0, last = j == last_;
    auto square = [](V x) { return hn::Mul(x, x); };
    auto quartic = [](V x) { return hn::Mul(hn::Mul(x, x), hn::Mul(x, x)); };
    if (p.driver_unweighted()) {
      Trapezoid(kDriverSq, slot4, first, last, square(driver));
      MaxAbs(0, slot2, driver);
    }
    if (p.body()) Trapezoid(kBodySq, slot4, first, last, square(hn::LoadU(d, s.body)));
    if (p.pitch()) Trapezoid(kPitchSq, slot4, first, last, square(pitch));
    if (p.wk().on) {
      Trapezoid(kWkSq, slot4, first, last, square(wk));
      if (p.wk_vdv()) Trapezoid(kWkQuartic, slot4, first, last, quartic(wk));
      if (p.wk_peak()) MaxAbs(2, slot2, wk);
      if (p.mtvv() && !ring_.empty()) Mtvv(r, wk);
    }
    if (p.wb().on) {
      Trapezoid(kWbSq, slot4, first, last, square(wb));
      if (p.wb_vdv()) Trapezoid(kWbQuartic, slot4, first, last, quartic(wb));
    }
    if (p.absorbed_power().on) Trapezoid(kApSq, slot4, first, last, square(ap));
    if (p.we().on) Trapezoid(kWeSq, slot4, first, last, square(we));
    const V zero = hn::Zero(d);
    auto lifted_mask = hn::Lt(zero, zero);   // any wheel off the ground; starts all false
    auto on_stop_mask = hn::Lt(zero, zero);  // any bump stop in contact
    for (int k = 0; k < n_axles_; ++k) {
      double* axle = Slot(axle_offset_ + 3 * static_cast<std::size_t>(k));
      if (p.tyre_forces()) {
        const V f = hn::LoadU(d, s.tyre_force[k]);
        MaxElement(axle, first, f);
        lifted_mask = hn::Or(lifted_mask, hn::Not(hn::Lt(zero, f)));  // !(f > 0)
      }
      if (p.tyre_deflection()) MaxElement(axle + kLanes, first, hn::LoadU(d, s.tyre_deflection[k]));
      if (p.compression()) {
        const V c = hn::LoadU(d, s.compression[k]);
        MaxElement(axle + 2 * kLanes, first, c);
        const V travel =
            hn::Abs(hn::Sub(c, hn::LoadU(d, Slot(static_offset_ + static_cast<std::size_t>(k)))));
        StdMax(Slot(travel_offset_), travel);
      }
      if (p.bump_stops()) {
        on_stop_mask = hn::Or(on_stop_mask, hn::Lt(zero, hn::LoadU(d, s.bump_stop_force[k])));
      }
    }
    const V one = hn::Set(d, 1.0);
    if (p.tyre_forces()) Accumulate(Slot(travel_offset_ + 1), hn::IfThenElseZero(lifted_mask, one));
    if (p.bump_stops()) Accumulate(Slot(travel_offset_ + 2), hn::IfThenElseZero(on_stop_mask, one));
  }

  // What lane l measured, as FinishCriteria takes it.
  StreamedMeasures Measures(std::size_t lane) const {
    StreamedMeasures m;
    TrapezoidSums* sums[kTrapezoids] = {&m.driver_sq,  &m.body_sq,    &m.pitch_sq,
                                        &m.wk_sq,      &m.wk_quartic, &m.wb_sq,
                                        &m.wb_quartic, &m.ap_sq,      &m.we_sq};
    for (int s = 0; s < kTrapezoids; ++s) {
      const double* t = ConstSlot(trapezoid_offset_[s]);
      for (int i = 0; i < 4; ++i) sums[s]->sum[i] = t[i * kLanes + lane];
      sums[s]->first = t[4 * kLanes + lane];
      sums[s]->last = t[5 * kLanes + lane];
      sums[s]->n = plan_.count();
    }
    const double* max_abs = ConstSlot(max_abs_offset_);
    m.driver_max_abs[0] = max_abs[lane];
    m.driver_max_abs[1] = max_abs[kLanes + lane];
    m.wk_max_abs[0] = max_abs[2 * kLanes + lane];
    m.wk_max_abs[1] = max_abs[3 * kLanes + lane];
    m.mtvv_best = ConstSlot(mtvv_offset_ + 1)[lane];
    for (int k = 0; k < n_axles_; ++k) {
      const double* axle = ConstSlot(axle_offset_ + 3 * static_cast<std::size_t>(k));
      m.max_tyre_force.push_back(axle[lane]);
      m.max_tyre_deflection.push_back(axle[kLanes + lane]);
      m.max_compression.push_back(axle[2 * kLanes + lane]);
    }
    m.max_travel = ConstSlot(travel_offset_)[lane];
    m.lifted = ConstSlot(travel_offset_ + 1)[lane];
    m.on_stop = ConstSlot(travel_offset_ + 2)[lane];
    return m;
  }

 private:
  enum Trapezoids {
    kDriverSq,
    kBodySq,
    kPitchSq,
    kWkSq,
    kWkQuartic,
    kWbSq,
    kWbQuartic,
    kApSq,
    kWeSq,
    kTrapezoids
  };

  double* Slot(std::size_t slot) { return state_.data() + slot * kLanes; }
  const double* ConstSlot(std::size_t slot) const { return state_.data() + slot * kLanes; }

  // The cascade of WeightingFilter::Filter (transposed direct form II), one sample.
  HWY_INLINE V Filter(const CriteriaPlan::Cascade& c, std::size_t offset, V x) {
    const D d;
    V v = x;
    double* state = Slot(offset);
    for (const WeightingFilter::Biquad& q : c.biquads) {
      V s1 = hn::LoadU(d, state), s2 = hn::LoadU(d, state + kLanes);
      const V out = hn::Add(hn::Mul(hn::Set(d, q.b0), v), s1);
      s1 = hn::Add(hn::Sub(hn::Mul(hn::Set(d, q.b1), v), hn::Mul(hn::Set(d, q.a1), out)), s2);
      s2 = hn::Sub(hn::Mul(hn::Set(d, q.b2), v), hn::Mul(hn::Set(d, q.a2), out));
      hn::StoreU(s1, d, state);
      hn::StoreU(s2, d, state + kLanes);
      state += 2 * kLanes;
      v = out;
    }
    return hn::Mul(hn::Set(d, c.gain), v);
  }

  HWY_INLINE void Accumulate(double* slot, V f) {
    const D d;
    hn::StoreU(hn::Add(hn::LoadU(d, slot), f), d, slot);
  }
  // TrapezoidSums' order: sum[slot4] += f; f of the window's first and last sample kept.
  HWY_INLINE void Trapezoid(int which, std::size_t slot4, bool first, bool last, V f) {
    const D d;
    double* t = Slot(trapezoid_offset_[which]);
    Accumulate(t + slot4 * kLanes, f);
    if (first) hn::StoreU(f, d, t + 4 * kLanes);
    if (last) hn::StoreU(f, d, t + 5 * kLanes);
  }
  // std::max(m, x) = (m < x) ? x : m, which keeps m when x is NaN.
  HWY_INLINE void StdMax(double* slot, V x) {
    const D d;
    const V m = hn::LoadU(d, slot);
    hn::StoreU(hn::IfThenElse(hn::Lt(m, x), x, m), d, slot);
  }
  // MaxAbs' two interleaved maxima of |x| (from 0).
  HWY_INLINE void MaxAbs(std::size_t which, std::size_t slot2, V x) {
    StdMax(Slot(max_abs_offset_ + which + slot2), hn::Abs(x));
  }
  // *std::max_element: the first sample, then the first largest by operator<.
  HWY_INLINE void MaxElement(double* slot, bool first, V x) {
    const D d;
    if (first) {
      hn::StoreU(x, d, slot);
    } else {
      StdMax(slot, x);
    }
  }
  // Mtvv's running sum of x^2 over the last m samples and its largest value.
  HWY_INLINE void Mtvv(std::size_t r, V x) {
    const D d;
    const std::size_t m = plan_.mtvv_samples();
    double* sum_slot = Slot(mtvv_offset_);
    double* best_slot = Slot(mtvv_offset_ + 1);
    double* old = ring_.data() + (r % m) * kLanes;
    V sum = hn::LoadU(d, sum_slot);
    if (r < m) {
      sum = hn::Add(sum, hn::Mul(x, x));
      if (r + 1 == m) hn::StoreU(sum, d, best_slot);
    } else {
      const V x_old = hn::LoadU(d, old);
      sum = hn::Add(sum, hn::Sub(hn::Mul(x, x), hn::Mul(x_old, x_old)));
      StdMax(best_slot, sum);
    }
    hn::StoreU(sum, d, sum_slot);
    hn::StoreU(x, d, old);
  }

  const CriteriaPlan& plan_;
  int n_axles_;
  std::size_t last_, n4_ = 0, n2_ = 0;
  std::size_t filter_offset_[4] = {}, trapezoid_offset_[kTrapezoids] = {};
  std::size_t max_abs_offset_ = 0, mtvv_offset_ = 0, axle_offset_ = 0, static_offset_ = 0,
              travel_offset_ = 0;
  std::vector<double> state_;
  std::vector<double> ring_;  // the MTVV window's samples, [r % m][lane]
};

}  // namespace vsopt::model::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // include guard
