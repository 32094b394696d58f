#pragma once
// The disc envelope computed one stretch at a time in road order (model internals): DiscEnvelope
// runs it to the end at once, PreparedRoad's kAlongside on a thread of its own while a run follows
// it (simulation.hpp).
#include <span>
#include <vector>

namespace vsopt::model::internal {

class DiscEnvelopeFill {
 public:
  // Stretches of this many output points (multiples of the row kernel's 64-point block): 82 m of
  // road at 1 cm, about 0.2 ms each on one core; a shorter first one (41 m, 0.1 ms), which
  // PreparedRoad's kAlongside computes on the caller's thread: the run then has a head start of
  // about 1 ms of its own time while the second thread wakes up.
  static constexpr long kStretch = 8192, kFirstStretch = 4096;

  // The envelope of the road `heights` (spacing_m apart) for a disc of radius_m; the heights must
  // outlive this. Throws std::invalid_argument for a radius that is not positive and finite.
  // Cheap: it reserves its work arrays (on the caller's thread and heap), and the work starts with
  // the first FillNext.
  DiscEnvelopeFill(std::span<const double> heights, double spacing_m, double radius_m);

  // Output points: the road's grid extended by `extra()` samples at both ends.
  long points() const { return points_; }
  long extra() const { return extra_; }
  double radius() const { return radius_; }

  // Computes the next stretch into envelope[0, points()) and returns how many leading points are
  // now final (points() when the envelope is complete). Each point goes through the same
  // operations in the same order whatever the stretches, so the result is the same bit for bit
  // as in one pass: a point's row maxima, then the touch candidates of the intervals that reach
  // it, in increasing interval.
  long FillNext(double* envelope);

 private:
  static constexpr long kBlock = 64;  // output points per block of the row kernel
  // The padded road and its block maxima as far as the rows of output points below `end` read.
  void PadUpTo(long end);

  std::span<const double> heights_;
  double spacing_, radius_;
  long half_width_, extra_, points_;
  std::vector<double> padded_, lift_, block_max_;
  long next_point_ = 0, next_interval_ = 0;
};

}  // namespace vsopt::model::internal
