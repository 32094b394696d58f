#pragma once
// The one reader of the TOML input files (vehicle, road, study and suite files): every refusal is
// an InputError naming the file, the key path and the reason, in one form for every file:
//
//   key path   `body.mass`, `axles[2].damper.force`, `axles[2].damper.force[3]`, `cases[3].name`
//              (indices of arrays and of arrays of tables are 1-based, like axle indices)
//   missing    "missing"
//   type       "must be a number, got a string"
//   value      "must be finite, got nan", "must be > 0, got -1", "must be in [1, 4], got 5",
//              "must not be empty", "must be one of point, disc, got \"magic\""
//   arrays     "must have at least 2 values, got 1", "must be greater than the value before it
//              (0.2), got 0.2", "\"lfopc\" is listed twice (first at optimisers[1])"
//   unknown    "unknown key (known: mass, pitch_inertia)"
//   syntax     key "line L, column C", reason "TOML syntax error: <what toml++ says>"
//   no file    key "(file)", reason "the <kind> file does not exist", "... is a directory, not a
//              file", "... is a FIFO (named pipe), not a file: ...", "... cannot be opened:
//              Permission denied" (model/input_file.hpp: never blocks, never reads a non-file)
//
// Each table declares its keys when it is opened, so a misspelt key is refused as itself (not
// reported as the key it was meant to be, missing) before anything is read.
#include <toml++/toml.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "model/input_error.hpp"

namespace vsopt::model {

// The text of an input file (model::ReadInputText: a regular file, a UTF-8 byte-order mark
// dropped); `kind` names it in the message ("vehicle", "road", "study", "suite").
std::string ReadInputFile(const std::filesystem::path& file, std::string_view kind);
// The TOML table of the text; `file` is used in messages only.
toml::table ParseToml(std::string_view text, const std::string& file);

// The key path of element `index` (0-based) of an array: IndexedKey("studies", 0) is "studies[1]".
std::string IndexedKey(std::string_view key, std::size_t index);

// The interval a number must lie in, open or closed at either end; numbers are always finite.
struct NumberRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;

  static constexpr NumberRange Finite() { return {}; }
  static constexpr NumberRange Positive() { return Above(0.0); }
  static constexpr NumberRange NonNegative() { return AtLeast(0.0); }
  static constexpr NumberRange AtLeast(double lo) {
    return {lo, std::numeric_limits<double>::infinity()};
  }
  static constexpr NumberRange Between(double lo, double hi) { return {lo, hi}; }  // closed
  static constexpr NumberRange Above(double lo) {
    return {lo, std::numeric_limits<double>::infinity(), true, false};
  }
  constexpr NumberRange AtMost(double hi) const { return {min, hi, min_open, false}; }
  constexpr NumberRange Below(double hi) const { return {min, hi, min_open, true}; }

  bool Contains(double v) const;  // false for NaN and infinities
  std::string Describe() const;   // "> 0", ">= 0", "<= 0.1", "in (0, 0.1]"; "" when only finite
};

// The interval an integer must lie in (closed).
struct IntegerRange {
  std::int64_t min = std::numeric_limits<std::int64_t>::min();
  std::int64_t max = std::numeric_limits<std::int64_t>::max();

  static constexpr IntegerRange Any() { return {}; }
  static constexpr IntegerRange AtLeast(std::int64_t lo) { return {lo}; }
  static constexpr IntegerRange Between(std::int64_t lo, std::int64_t hi) { return {lo, hi}; }

  bool Contains(std::int64_t v) const { return v >= min && v <= max; }
  std::string Describe() const;  // ">= 1", "in [1, 4]"; "" for Any
};

// What an array must be beyond the type of its values.
struct ArrayRule {
  std::size_t min_size = 0;
  std::size_t max_size = std::numeric_limits<std::size_t>::max();
  // With min_size == max_size: the key of the array it must match, for the message ("velocity").
  std::string_view same_size_as;
  bool strictly_increasing = false;  // numbers
  bool unique = false;               // strings and integers: no value twice

  static ArrayRule NotEmpty() { return AtLeast(1); }
  static ArrayRule AtLeast(std::size_t n) {
    ArrayRule rule;
    rule.min_size = n;
    return rule;
  }
  static ArrayRule Increasing(std::size_t min_size) {
    ArrayRule rule = AtLeast(min_size);
    rule.strictly_increasing = true;
    return rule;
  }
  static ArrayRule Unique(std::size_t min_size) {
    ArrayRule rule = AtLeast(min_size);
    rule.unique = true;
    return rule;
  }
  static ArrayRule SizeOf(std::size_t n, std::string_view other) {
    ArrayRule rule = AtLeast(n);
    rule.max_size = n;
    rule.same_size_as = other;
    return rule;
  }
};

// The keys of one TOML table, typed and checked.
class TableReader {
 public:
  // `path` is the table's key path ("" for the top level); `keys` every key it may hold, any other
  // is refused here.
  TableReader(const toml::table& table, std::string file, std::string path,
              std::initializer_list<std::string_view> keys);
  // A table whose keys depend on one of its values (a road's type): read that one, then Allow.
  TableReader(const toml::table& table, std::string file, std::string path);
  void Allow(std::initializer_list<std::string_view> keys);
  void Allow(std::span<const std::string_view> keys);  // keys known at run time (an option table)

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  std::string Key(std::string_view key) const;  // the key path of a key of this table
  [[noreturn]] void Fail(std::string_view key, const std::string& reason) const;
  bool Has(std::string_view key) const;

  // A TOML float or integer, finite and in `range`.
  double Number(std::string_view key, NumberRange range = {}) const;
  double Number(std::string_view key, double fallback, NumberRange range) const;
  std::optional<double> OptionalNumber(std::string_view key, NumberRange range = {}) const;
  // A TOML integer (a float, even 2.0, is refused), in `range`.
  std::int64_t Integer(std::string_view key, IntegerRange range = {}) const;
  std::int64_t Integer(std::string_view key, std::int64_t fallback, IntegerRange range) const;
  // A string that is not empty.
  std::string String(std::string_view key) const;
  std::optional<std::string> OptionalString(std::string_view key) const;
  // Free text, possibly empty ("" when absent).
  std::string Text(std::string_view key) const;
  // One of `choices`.
  std::string Choice(std::string_view key, std::span<const std::string_view> choices) const;
  std::string Choice(std::string_view key, std::initializer_list<std::string_view> choices) const {
    return Choice(key, std::span(choices.begin(), choices.size()));
  }
  std::optional<std::string> OptionalChoice(std::string_view key,
                                            std::initializer_list<std::string_view> choices) const;
  bool Bool(std::string_view key, bool fallback) const;

  // Arrays (required unless Has says they are there): every value typed and checked as above.
  std::vector<double> Numbers(std::string_view key, ArrayRule rule = {},
                              NumberRange range = {}) const;
  std::vector<std::int64_t> Integers(std::string_view key, ArrayRule rule = {},
                                     IntegerRange range = {}) const;
  std::vector<std::string> Strings(std::string_view key, ArrayRule rule = {}) const;
  // An array of arrays of numbers (`rule` on the outer one), each row not empty, every value in
  // `range`; value j of row i is named key[i][j].
  std::vector<std::vector<double>> NumberRows(std::string_view key, ArrayRule rule = {},
                                              NumberRange range = {}) const;

  // A sub-table [key] with its own keys.
  TableReader Table(std::string_view key, std::initializer_list<std::string_view> keys) const;
  std::optional<TableReader> OptionalTable(std::string_view key,
                                           std::initializer_list<std::string_view> keys) const;
  std::optional<TableReader> OptionalTable(std::string_view key,
                                           std::span<const std::string_view> keys) const;
  // The tables of an array of tables [[key]], as key[1], key[2], ...; absent is none, or
  // "missing" when at least one is needed.
  std::vector<TableReader> Tables(
      std::string_view key, std::initializer_list<std::string_view> keys, std::size_t min_count = 0,
      std::size_t max_count = std::numeric_limits<std::size_t>::max()) const;

 private:
  const toml::node* Find(std::string_view key) const;  // nullptr when absent
  const toml::node& Require(std::string_view key) const;
  const toml::array& Array(std::string_view key, std::string_view of, ArrayRule rule) const;
  void Refuse(std::span<const std::string_view> keys) const;

  const toml::table* table_;
  std::string file_;
  std::string path_;
  std::vector<std::string> keys_;  // the declared keys; empty until declared
  bool declared_ = false;
};

}  // namespace vsopt::model
