#include "optimisers/options.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <string>

#include "optimisers/format.hpp"

namespace vsopt::optimisers {

std::string HelpWithValid(const OptionInfo& option) {
  return option.valid.empty() ? option.help : option.help + " (" + option.valid + ")";
}

OptionError::OptionError(std::string owner, std::string key, std::string reason)
    : std::invalid_argument(owner + ": " + key + ": " + reason),
      owner_(std::move(owner)),
      key_(std::move(key)),
      reason_(std::move(reason)) {}

bool Range::Contains(double v) const {
  if (std::isnan(v) || (finite && !std::isfinite(v))) return false;
  const bool above = min_open ? v > min : v >= min;
  const bool below = max_open ? v < max : v <= max;
  return above && below;
}

bool Range::IsAny() const {
  return !finite && min == -std::numeric_limits<double>::infinity() &&
         max == std::numeric_limits<double>::infinity();
}

std::string Range::DescribeBounds() const {
  using option_text::Format;
  const bool has_min = min != -std::numeric_limits<double>::infinity();
  const bool has_max = max != std::numeric_limits<double>::infinity();
  if (has_min && has_max) {
    return std::string("in ") + (min_open ? "(" : "[") + Format(min) + ", " + Format(max) +
           (max_open ? ")" : "]");
  }
  if (has_min) return (min_open ? "> " : ">= ") + Format(min);
  if (has_max) return (max_open ? "< " : "<= ") + Format(max);
  return "";
}

std::string Range::Describe() const {
  const std::string bounds = DescribeBounds();
  if (!finite) return bounds;
  return bounds.empty() ? "finite" : "finite, " + bounds;
}

std::string Range::Refusal(double v, const std::string& text) const {
  if (std::isnan(v)) return "not a number: " + text;
  if (finite && !std::isfinite(v)) return "must be finite, got " + text;
  return "must be " + DescribeBounds() + ", got " + text;
}

namespace option_text {

std::string_view Trim(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) {
    text.remove_prefix(1);
  }
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) {
    text.remove_suffix(1);
  }
  return text;
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& i : items) out += (out.empty() ? "" : ", ") + i;
  return out;
}

double ParseDouble(std::string_view text) {
  std::string_view t = Trim(text);
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  // NaN parses but is never a meaningful setting.
  if (t.empty() || ec != std::errc() || end != t.data() + t.size() || std::isnan(v)) {
    throw BadOptionValue("not a number: '" + std::string(text) + "'");
  }
  return v;
}

long ParseLong(std::string_view text) {
  std::string_view t = Trim(text);
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  long v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size()) {
    throw BadOptionValue("not an integer: '" + std::string(text) + "'");
  }
  return v;
}

bool ParseBool(std::string_view text) {
  const std::string_view t = Trim(text);
  if (t == "true" || t == "1" || t == "yes" || t == "on") return true;
  if (t == "false" || t == "0" || t == "no" || t == "off") return false;
  throw BadOptionValue("not a boolean (true/false): '" + std::string(text) + "'");
}

std::string Format(double v) { return FormatShortest(v); }
std::string Format(long v) { return std::to_string(v); }
std::string Format(bool v) { return v ? "true" : "false"; }

}  // namespace option_text
}  // namespace vsopt::optimisers
