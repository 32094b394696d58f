#pragma once
// Deterministic random numbers for the generated roads. The engine is std::mt19937_64, whose raw
// output sequence is fixed by the C++ standard ([rand.predef]: the 10000th output of a
// default-constructed engine is 9981545732273789042). The conversions to uniform and normal
// deviates are our own, because std::uniform_real_distribution and std::normal_distribution are
// implementation-defined and differ between standard libraries.
#include <cstdint>
#include <random>

namespace vsopt::model {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  // The engine's next raw 64-bit output.
  std::uint64_t Raw() { return engine_(); }
  // Uniform on [0, 1): the top 53 bits of one raw output times 2^-53 (bitwise identical on every
  // machine, every value a multiple of 2^-53).
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform on [low, high).
  double Uniform(double low, double high) { return low + (high - low) * Uniform(); }
  // Standard normal by Marsaglia's polar method (Marsaglia & Bray 1964), pairs cached. The
  // uniforms are bitwise portable; the result goes through std::log and std::sqrt, so it is
  // portable to the rounding of the platform's log.
  double Normal();

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// A well-mixed 64-bit value from another (SplitMix64's finaliser, Steele et al. 2014), used to
// derive independent seeds for the sub-streams of one road (e.g. paving setts and undulation).
std::uint64_t MixSeed(std::uint64_t seed);

}  // namespace vsopt::model
