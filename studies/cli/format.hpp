#pragma once
// The command line's text for people: numbers and tables.
#include <cstddef>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

namespace vsopt::cli {

// Numbers as people read them: 4 significant digits, fixed-point where it fits.
std::string FormatNumber(double value);
// Numbers to be read back: 10 significant digits ("%.10g").
std::string PreciseNumber(double value);

// A table for people: columns padded to their widest cell, the first left-aligned and the others
// right-aligned (numbers).
class Table {
 public:
  // The first `text_columns` columns are always left-aligned (names, units such as "1").
  explicit Table(std::vector<std::string> header, std::size_t text_columns = 1)
      : rows_{std::move(header)}, text_columns_(text_columns) {}
  void Add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  void Print(std::ostream& out) const;

 private:
  std::vector<std::vector<std::string>> rows_;
  std::size_t text_columns_;
};

}  // namespace vsopt::cli
