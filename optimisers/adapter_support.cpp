#include "optimisers/adapter_support.hpp"

#include <charconv>
#include <cmath>
#include <string>

namespace vsopt::optimisers::adapters {

namespace {
std::string Prefix(std::string_view optimiser, std::string_view key) {
  return std::string(optimiser) + ": option '" + std::string(key) + "'";
}
}  // namespace

double ParseDouble(std::string_view optimiser, std::string_view key, std::string_view value) {
  double v = 0.0;
  const char* end = value.data() + value.size();
  auto [ptr, ec] = std::from_chars(value.data(), end, v);
  if (value.empty() || ec != std::errc() || ptr != end || std::isnan(v)) {
    throw OptionError(Prefix(optimiser, key) + ": '" + std::string(value) + "' is not a number");
  }
  return v;
}

long ParseLong(std::string_view optimiser, std::string_view key, std::string_view value) {
  long v = 0;
  const char* end = value.data() + value.size();
  auto [ptr, ec] = std::from_chars(value.data(), end, v);
  if (value.empty() || ec != std::errc() || ptr != end) {
    throw OptionError(Prefix(optimiser, key) + ": '" + std::string(value) + "' is not an integer");
  }
  return v;
}

bool ParseBool(std::string_view optimiser, std::string_view key, std::string_view value) {
  if (value == "true" || value == "1" || value == "yes") return true;
  if (value == "false" || value == "0" || value == "no") return false;
  throw OptionError(Prefix(optimiser, key) + ": '" + std::string(value) + "' is not true/false");
}

std::string FormatDouble(double value) {
  char buffer[32];
  auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, ptr);
}

void ThrowUnknownOption(std::string_view optimiser, std::string_view key, std::string_view known) {
  throw OptionError(std::string(optimiser) + ": unknown option '" + std::string(key) +
                    "' (known: " + std::string(known) + ")");
}

const PointValues& PointCache::Values(const double* x, EvaluationKind kind) {
  if (Same(x)) return values_;
  std::memcpy(x_.data(), x, sizeof(double) * x_.size());
  valid_ = false;  // stays invalid if the evaluation throws
  has_gradients_ = false;
  values_ = harness_.Evaluate(x_, kind);
  valid_ = true;
  return values_;
}

const PointGradients& PointCache::Gradients(const double* x) {
  if (Same(x) && has_gradients_) return gradients_;
  std::memcpy(x_.data(), x, sizeof(double) * x_.size());
  valid_ = false;
  has_gradients_ = false;
  values_ = harness_.EvaluateWithGradient(x_, &gradients_);
  valid_ = true;
  has_gradients_ = true;
  return gradients_;
}

}  // namespace vsopt::optimisers::adapters
