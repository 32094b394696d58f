#include "optimisers/format.hpp"

#include <charconv>
#include <cstdio>
#include <system_error>

namespace vsopt::optimisers {

std::string FormatShortest(double value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return ec == std::errc() ? std::string(buffer, end) : std::string("?");
}

std::string FormatSignificant(double value, int digits) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

}  // namespace vsopt::optimisers
