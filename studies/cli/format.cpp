#include "studies/cli/format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>

namespace vsopt::cli {

namespace {
bool IsNumber(const std::string& text) {
  if (text.empty()) return false;
  char* end = nullptr;
  std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() || text == "-";
}
}  // namespace

void Table::Print(std::ostream& out) const {
  std::vector<std::size_t> width;
  for (const auto& row : rows_) {
    if (width.size() < row.size()) width.resize(row.size(), 0);
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const auto& row = rows_[r];
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      const std::string pad(width[c] - row[c].size(), ' ');
      // Numbers right-aligned, text left-aligned; the last column is not padded.
      const bool last = c + 1 == row.size();
      if (c > 0) line += "  ";
      const bool right = c >= text_columns_ && IsNumber(row[c]);
      line += right ? pad + row[c] : row[c] + (last ? "" : pad);
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out << line << '\n';
    if (r == 0) {
      std::size_t total = 0;
      for (std::size_t c = 0; c < width.size(); ++c) total += width[c] + (c == 0 ? 0 : 2);
      out << std::string(total, '-') << '\n';
    }
  }
}

std::string PreciseNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  const double magnitude = std::fabs(value);
  if (value == 0.0 || (magnitude >= 1e-3 && magnitude < 1e6)) {
    const int decimals = magnitude >= 1000  ? 0
                         : magnitude >= 100 ? 1
                         : magnitude >= 10  ? 2
                         : magnitude >= 1   ? 3
                                            : 4;
    std::snprintf(buffer, sizeof buffer, "%.*f",
                  value == 0.0 ? 0 : decimals + (magnitude < 0.01 ? 2 : 0), value);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.4g", value);
  }
  return buffer;
}

}  // namespace vsopt::cli
