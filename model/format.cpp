#include "model/format.hpp"

#include <charconv>
#include <cstdio>
#include <system_error>

namespace vsopt::model {

std::string FormatShortest(double value) {
  char buffer[32];  // the longest double, "-2.2250738585072014e-308", is 24 characters
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return ec == std::errc() ? std::string(buffer, end) : std::string("?");
}

std::string FormatRounded(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

}  // namespace vsopt::model
