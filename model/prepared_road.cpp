// The disc envelope (DiscEnvelope, DiscEnvelopeFill) and PreparedRoad, which computes it once per
// road and tyre radius, before its runs or beside them (simulation.hpp).
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "model/envelope_fill.hpp"
#include "model/envelope_kernel.hpp"
#include "model/format.hpp"
#include "model/simulation.hpp"

namespace vsopt::model {

namespace internal {

// The rigid-disc envelope: the height of the lowest point of a disc of the unloaded radius R
// rolled over the road, on the road's grid extended by R (+ one sample) at both ends so that it
// is exact where the disc starts to feel the road. The tyre characteristic then acts on the
// deflection from this envelope (docs/model.md, "Tyre contact"; a 200 mm half-round bump gives a
// finite slope, so a bounded force rate).
// Exact at the grid points for the piecewise-linear road: the maximum of h(s) + sqrt(R^2 -
// (s - x)^2) is either at a sample (row maxima, O(N R/spacing), vectorised over x) or inside a
// segment of slope m at s - x = R m / sqrt(1 + m^2), which for a uniform grid happens for one
// grid x per segment (touch points, O(N)).
DiscEnvelopeFill::DiscEnvelopeFill(std::span<const double> heights, double spacing_m,
                                   double radius_m)
    : heights_(heights), spacing_(spacing_m), radius_(radius_m) {
  if (!(radius_m > 0.0) || !std::isfinite(radius_m)) {
    throw std::invalid_argument("DiscEnvelope: radius must be positive and finite");
  }
  half_width_ = static_cast<long>(std::floor(radius_m / spacing_m));  // samples within R of x
  extra_ = half_width_ + 1;
  points_ = static_cast<long>(heights.size()) + 2 * extra_;
  const long w = half_width_;
  lift_.resize(static_cast<std::size_t>(2 * w + 1));
  for (long j = -w; j <= w; ++j) {
    const double u = static_cast<double>(j) * spacing_;
    lift_[static_cast<std::size_t>(j + w)] =
        std::sqrt(std::max(0.0, radius_ * radius_ - u * u)) - radius_;
  }
  // padded[i + w + j] is the road at output point i plus j samples (j in [-w, w]).
  const long padded_size = points_ + 2 * w;
  padded_.reserve(static_cast<std::size_t>(padded_size));
  block_max_.assign(static_cast<std::size_t>(padded_size / kBlock + 1),
                    -std::numeric_limits<double>::infinity());
}

// In blocks of output points: e[i] >= road[i] (offset 0, lift 0), so an offset whose best
// candidate over the block (the highest road sample its row reaches there, plus the lift) is below
// the block's lowest road[i] cannot be the maximum anywhere in it and is skipped. Exact (the same
// maxima). The highest sample of a row segment is bounded by the maxima of the (at most two)
// aligned blocks of the padded road it spans, so those blocks are padded whole.
void DiscEnvelopeFill::PadUpTo(long end) {
  const long n = static_cast<long>(heights_.size()), w = half_width_;
  const long size = points_ + 2 * w;
  const long last_read = end - 1 + 2 * w;  // padded[i + w + j], i < end, j <= w
  const long upto = std::min(size, (last_read / kBlock + 1) * kBlock);
  const long offset = 2 * w + 1;
  const auto from = static_cast<long>(padded_.size());
  if (upto <= from) return;
  padded_.resize(static_cast<std::size_t>(upto));  // within the reserved capacity: it stays put
  // padded[p] = heights[clamp(p - offset, 0, n - 1)]: the first height, the road, the last one.
  double* const out = padded_.data();
  const long road_begin = std::clamp(offset, from, upto);
  const long road_end = std::clamp(offset + n, from, upto);
  std::fill(out + from, out + road_begin, heights_.front());
  std::copy(heights_.data() + (road_begin - offset), heights_.data() + (road_end - offset),
            out + road_begin);
  std::fill(out + road_end, out + upto, heights_.back());
  for (long p = from; p < upto; ++p) {
    double& top = block_max_[static_cast<std::size_t>(p / kBlock)];
    top = std::max(top, out[p]);
  }
}

long DiscEnvelopeFill::FillNext(double* e) {
  const long n = static_cast<long>(heights_.size()), w = half_width_, m = points_;
  const long begin = next_point_;
  const long end = std::min(m, begin + (begin == 0 ? kFirstStretch : kStretch));
  PadUpTo(end);
  std::fill(e + begin, e + end, -std::numeric_limits<double>::infinity());
  EnvelopeMaxima({.padded = padded_.data(),
                  .lift = lift_.data(),
                  .block_max = block_max_.data(),
                  .envelope = e,
                  .begin = begin,
                  .end = end,
                  .half_width = w,
                  .block = kBlock});  // SIMD, per target (envelope_kernel.cpp)
  // Where the disc rests on one interval's line between two samples (its touch point ahead of
  // or behind x): a candidate the row maxima miss on a steep interval. Interval j lands on point
  // j + k + extra with |k| <= w + 1, so the intervals up to end - extra - (w + 1) land below `end`,
  // where the row maxima are done.
  const long intervals_end = std::clamp(end - extra_ - (w + 1), next_interval_, n - 1);
  EnvelopeTouchMaxima({.heights = heights_.data(),
                       .envelope = e,
                       .begin = next_interval_,
                       .end = intervals_end,
                       .points = m,
                       .extra = extra_,
                       .spacing = spacing_,
                       .radius = radius_});  // SIMD, per target
  next_point_ = end;
  next_interval_ = intervals_end;
  if (intervals_end == n - 1) return end;  // every interval done: the stretch is final
  // Point i is final once every interval that can land on it, up to i - extra + w + 1, is done.
  return std::clamp(intervals_end + extra_ - (w + 1), 0L, end);
}

}  // namespace internal

// One disc radius's envelope. `fill` writes into `storage` through `heights`, and readers take
// it as final up to `final_points`. `profile` is made from the storage when it is complete (its
// constructor checks every height), before the last publication; until then a run reads the
// heights through `view`, taken before any thread starts.
namespace internal {
struct PreparedEnvelope {
  static constexpr long kFailed = -1;  // final_points when the fill threw (`failure`)

  PreparedEnvelope(const RoadProfile& road, double radius_m)
      : fill(road.heights_m(), road.spacing_m(), radius_m),
        storage(static_cast<std::size_t>(fill.points())),
        heights(storage.data()),
        view{.heights = heights,
             .samples = storage.size(),
             .start_m = road.start_m() - static_cast<double>(fill.extra()) * road.spacing_m(),
             .spacing_m = road.spacing_m()},
        description(road.description() + ", disc envelope R = " + FormatShortest(radius_m) + " m") {
  }

  // Computes the next stretch; the last one also makes the profile (a moved vector keeps its
  // elements where they are, so `heights` and `view` stay valid).
  void FillNext() {
    const long final = fill.FillNext(heights);
    if (final == fill.points()) {
      profile.emplace(view.start_m, view.spacing_m, std::move(storage), std::move(description));
    }
    final_points.store(final, std::memory_order_release);
    final_points.notify_all();
  }
  void Fail(std::exception_ptr why) {
    failure = std::move(why);
    final_points.store(kFailed, std::memory_order_release);
    final_points.notify_all();
  }
  bool Complete() const { return final_points.load(std::memory_order_acquire) == fill.points(); }
  // Computes what is left, here.
  void FillAll() {
    while (!Complete()) FillNext();
  }
  // Waits until heights[0, points) are final (at most fill.points()).
  void Await(long points) const {
    points = std::min(points, fill.points());
    long final = final_points.load(std::memory_order_acquire);
    while (final != kFailed && final < points) {
      final_points.wait(final, std::memory_order_acquire);
      final = final_points.load(std::memory_order_acquire);
    }
    if (final == kFailed) std::rethrow_exception(failure);
  }

  DiscEnvelopeFill fill;
  std::vector<double> storage;  // moved into `profile` when complete
  double* heights;
  PreparedRoad::RoadView view;
  std::string description;
  std::optional<RoadProfile> profile;
  std::atomic<long> final_points{0};
  std::exception_ptr failure;  // set before final_points becomes kFailed
};
}  // namespace internal

RoadProfile DiscEnvelope(const RoadProfile& road, double radius_m) {
  internal::PreparedEnvelope envelope(road, radius_m);
  envelope.FillAll();
  return std::move(*envelope.profile);
}

namespace {

// The kAlongside thread: a stretch of every envelope in turn (a run needs all of them from its
// start), until all are complete; a failure (out of memory) reaches every waiting reader.
void FillEnvelopes(std::span<const std::unique_ptr<internal::PreparedEnvelope>> envelopes,
                   const std::function<void()>& after_stretch) {
  try {
    for (bool more = true; more;) {
      more = false;
      for (const auto& e : envelopes) {
        if (e->Complete()) continue;
        e->FillNext();
        more |= !e->Complete();
      }
      if (after_stretch) after_stretch();
    }
  } catch (...) {
    for (const auto& e : envelopes) {
      if (!e->Complete()) e->Fail(std::current_exception());
    }
  }
}

// Where the kAlongside thread starts: on a CPU other than its creator's. Linux placed the new
// thread on the CPU of the thread that created it, which it took from the run for 1.2 ms while the
// other CPU idled (`perf sched timehist` of `vsopt simulate`, 2 vCPUs, Linux 7.3): the run then
// ended no sooner than with the envelope first. The thread moves itself off that CPU first, then
// lets itself run anywhere again, so that it can still use the creator's CPU if it comes free
// while the others are busy. Only where Linux tells the CPUs, and the caller may use another.
class OffCreatorsCpu {
 public:
  OffCreatorsCpu() {
#if defined(__linux__)
    CPU_ZERO(&allowed_);
    if (sched_getaffinity(0, sizeof allowed_, &allowed_) != 0) return;  // over 1024 CPUs
    const int here = sched_getcpu();
    if (here < 0 || here >= CPU_SETSIZE || !CPU_ISSET(here, &allowed_)) return;
    others_ = allowed_;
    CPU_CLR(here, &others_);
    move_ = CPU_COUNT(&others_) > 0;
#endif
  }

  // In the new thread, before its work.
  void Move() const {
#if defined(__linux__)
    if (!move_) return;
    // Failures change nothing but where the thread runs.
    if (sched_setaffinity(0, sizeof others_, &others_) == 0) {
      sched_setaffinity(0, sizeof allowed_, &allowed_);
    }
#endif
  }

 private:
#if defined(__linux__)
  cpu_set_t allowed_, others_;
  bool move_ = false;
#endif
};

}  // namespace

PreparedRoad::PreparedRoad(RoadProfile road, const Vehicle& vehicle, Envelopes when)
    : PreparedRoad(std::move(road), vehicle, when, nullptr) {}

PreparedRoad::PreparedRoad(RoadProfile road, const Vehicle& vehicle, Envelopes when,
                           std::function<void()> after_stretch)
    : road_(std::move(road)) {
  for (const Axle& axle : vehicle.axles) {
    if (axle.tyre.model != TyreModel::kDisc) continue;
    const double r = axle.tyre.radius_m;
    const bool have = std::any_of(envelopes_.begin(), envelopes_.end(),
                                  [r](const auto& e) { return e->fill.radius() == r; });
    if (!have) envelopes_.push_back(std::make_unique<internal::PreparedEnvelope>(road_, r));
  }
  if (envelopes_.empty()) return;
  if (when == Envelopes::kFirst) {
    for (const auto& e : envelopes_) e->FillAll();
    return;
  }
  // The first stretch here: the run can start at once, however long the thread takes to start.
  for (const auto& e : envelopes_) e->FillNext();
  // The thread shares only heap objects (envelopes_'s elements and their array), which stay where
  // they are when this PreparedRoad is moved. It allocates nothing: a thread's first allocation
  // makes it a malloc arena of its own (0.1 ms).
  filling_ = std::jthread(
      [envelopes = std::span<const std::unique_ptr<internal::PreparedEnvelope>>(envelopes_),
       after = std::move(after_stretch), where = OffCreatorsCpu()] {
        where.Move();
        FillEnvelopes(envelopes, after);
      });
}

PreparedRoad::PreparedRoad(PreparedRoad&&) noexcept = default;
PreparedRoad::~PreparedRoad() = default;  // filling_, the last member, is joined first

const internal::PreparedEnvelope& PreparedRoad::EnvelopeFor(double radius_m) const {
  for (const auto& e : envelopes_) {
    if (e->fill.radius() == radius_m) return *e;
  }
  throw std::invalid_argument("PreparedRoad: no disc envelope for radius " +
                              FormatShortest(radius_m) +
                              " m (prepare the road with the vehicle it is used for)");
}

const RoadProfile& PreparedRoad::ForTyre(TyreModel model, double radius_m) const {
  if (model == TyreModel::kPoint) return road_;
  const internal::PreparedEnvelope& e = EnvelopeFor(radius_m);
  e.Await(e.fill.points());
  return *e.profile;
}

PreparedRoad::RoadView PreparedRoad::ForTyreAsComputed(TyreModel model, double radius_m) const {
  if (model == TyreModel::kPoint) {
    return {.heights = road_.heights_m().data(),
            .samples = road_.heights_m().size(),
            .start_m = road_.start_m(),
            .spacing_m = road_.spacing_m()};
  }
  return EnvelopeFor(radius_m).view;
}

bool PreparedRoad::EnvelopesComplete() const {
  return std::all_of(envelopes_.begin(), envelopes_.end(),
                     [](const auto& e) { return e->Complete(); });
}

void PreparedRoad::AwaitPosition(double position_m) const {
  for (const auto& e : envelopes_) {
    // A look-up at u = (x - start) / spacing reads samples floor(u) and floor(u) + 1; one more
    // covers the look-up's own rounding of u.
    const double u = std::max(0.0, (position_m - e->view.start_m) / e->view.spacing_m);
    e->Await(u < static_cast<double>(e->fill.points()) ? static_cast<long>(u) + 3
                                                       : e->fill.points());
  }
}

}  // namespace vsopt::model
