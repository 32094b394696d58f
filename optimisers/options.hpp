#pragma once
// Options as plain structs with in-class defaults (docs/development.md: Ceres' Solver::Options),
// bound to text keys once, so that every optimiser gets SetOption/Options for free:
//
//   struct LfopcOptions { double delta = 1.0; int max_restarts = 3; bool verbose = false; };
//   const OptionTable<LfopcOptions>& Table() {
//     static const auto table = OptionTable<LfopcOptions>("lfopc")
//         .Add("delta", &LfopcOptions::delta, "m, maximum step", Range::Positive())
//         .Add("max_restarts", &LfopcOptions::max_restarts, "restarts", Range::AtLeast(0));
//     return table;
//   }
//   void SetOption(std::string_view k, std::string_view v) override { Table().Set(options_, k, v);
//   } std::vector<OptionInfo> Options() const override { return Table().List(options_); }
//
// The table binds member pointers, not addresses, so it is shared by every instance (and
// survives copies). Errors are OptionError naming the optimiser, the key and the reason:
// "lfopc: delta: must be > 0, got -1".
#include <algorithm>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "optimisers/optimiser.hpp"

namespace vsopt::optimisers {

// A valid interval for a numeric option; open or closed at either end.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;

  static Range Any() { return {}; }
  static Range Positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range NonNegative() { return {0.0, std::numeric_limits<double>::infinity()}; }
  static Range AtLeast(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }
  static Range AtMost(double hi) { return {-std::numeric_limits<double>::infinity(), hi}; }
  static Range Closed(double lo, double hi) { return {lo, hi}; }
  static Range Open(double lo, double hi) { return {lo, hi, true, true}; }

  bool Contains(double v) const;  // NaN is never inside
  bool IsAny() const;
  std::string Describe() const;  // "> 0", ">= 1", "in [0, 1)", "<= 5"; "" for Any
};

// Parsing and formatting shared by every table; each throws OptionError("<optimiser>: <key>:
// <reason>").
namespace option_text {
[[noreturn]] void Throw(std::string_view optimiser, std::string_view key, std::string_view reason);
double ParseDouble(std::string_view optimiser, std::string_view key, std::string_view text);
long ParseLong(std::string_view optimiser, std::string_view key, std::string_view text);
bool ParseBool(std::string_view optimiser, std::string_view key, std::string_view text);
void CheckRange(std::string_view optimiser, std::string_view key, const Range& range, double v,
                std::string_view text);
std::string Format(double v);  // shortest text that reads back to the same double
std::string Format(long v);
std::string Format(bool v);
std::string_view Trim(std::string_view text);
}  // namespace option_text

template <class Struct>
class OptionTable {
 public:
  explicit OptionTable(std::string optimiser) : optimiser_(std::move(optimiser)) {}

  const std::string& optimiser() const { return optimiser_; }

  OptionTable& Add(std::string key, double Struct::*member, std::string help,
                   Range range = Range::Any()) {
    return AddEntry(
        key, WithRange(std::move(help), range),
        [name = optimiser_, member, range, key](Struct& s, std::string_view text) {
          const double v = option_text::ParseDouble(name, key, text);
          option_text::CheckRange(name, key, range, v, text);
          s.*member = v;
        },
        [member](const Struct& s) { return option_text::Format(s.*member); });
  }
  OptionTable& Add(std::string key, int Struct::*member, std::string help,
                   Range range = Range::Any()) {
    return AddInteger(std::move(key), member, std::move(help), range);
  }
  OptionTable& Add(std::string key, long Struct::*member, std::string help,
                   Range range = Range::Any()) {
    return AddInteger(std::move(key), member, std::move(help), range);
  }
  OptionTable& Add(std::string key, bool Struct::*member, std::string help) {
    return AddEntry(
        key, help + " (true/false)",
        [name = optimiser_, member, key](Struct& s, std::string_view text) {
          s.*member = option_text::ParseBool(name, key, text);
        },
        [member](const Struct& s) { return option_text::Format(s.*member); });
  }
  // A string; when choices is not empty, the value must be one of them.
  OptionTable& Add(std::string key, std::string Struct::*member, std::string help,
                   std::vector<std::string> choices = {}) {
    std::string full_help = help;
    if (!choices.empty()) full_help += " (" + Join(choices) + ")";
    return AddEntry(
        key, std::move(full_help),
        [name = optimiser_, member, key, choices](Struct& s, std::string_view text) {
          const std::string v(option_text::Trim(text));
          if (!choices.empty() && std::find(choices.begin(), choices.end(), v) == choices.end()) {
            option_text::Throw(name, key, "must be one of " + Join(choices) + ", got '" + v + "'");
          }
          s.*member = v;
        },
        [member](const Struct& s) { return s.*member; });
  }
  // An enum by its names: {{"forward", Scheme::kForward}, {"central", Scheme::kCentral}}.
  template <class Enum>
  OptionTable& AddEnum(std::string key, Enum Struct::*member, std::string help,
                       std::vector<std::pair<std::string, Enum>> names) {
    std::vector<std::string> choices;
    for (const auto& n : names) choices.push_back(n.first);
    return AddEntry(
        key, help + " (" + Join(choices) + ")",
        [name = optimiser_, member, key, names, choices](Struct& s, std::string_view text) {
          const std::string_view v = option_text::Trim(text);
          for (const auto& [label, value] : names) {
            if (label == v) {
              s.*member = value;
              return;
            }
          }
          option_text::Throw(name, key,
                             "must be one of " + Join(choices) + ", got '" + std::string(v) + "'");
        },
        [member, names](const Struct& s) {
          for (const auto& [label, value] : names) {
            if (value == s.*member) return label;
          }
          return std::string("?");
        });
  }

  // Sets one option from text; OptionError for an unknown key or a bad value (options unchanged).
  void Set(Struct& options, std::string_view key, std::string_view value) const {
    Find(key).set(options, value);
  }
  std::string Get(const Struct& options, std::string_view key) const {
    return Find(key).get(options);
  }
  bool Has(std::string_view key) const {
    for (const Entry& e : entries_) {
      if (e.key == key) return true;
    }
    return false;
  }
  // Every option with its current value and help, in the order they were added.
  std::vector<OptionInfo> List(const Struct& options) const {
    std::vector<OptionInfo> out;
    for (const Entry& e : entries_) out.push_back({e.key, e.get(options), e.help});
    return out;
  }

 private:
  struct Entry {
    std::string key;
    std::string help;
    std::function<void(Struct&, std::string_view)> set;
    std::function<std::string(const Struct&)> get;
  };

  static std::string Join(const std::vector<std::string>& items) {
    std::string out;
    for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
    return out;
  }
  static std::string WithRange(std::string help, const Range& range) {
    if (!range.IsAny()) help += " (" + range.Describe() + ")";
    return help;
  }
  template <class Int>
  OptionTable& AddInteger(std::string key, Int Struct::*member, std::string help, Range range) {
    return AddEntry(
        key, WithRange(std::move(help), range),
        [name = optimiser_, member, range, key](Struct& s, std::string_view text) {
          const long v = option_text::ParseLong(name, key, text);
          option_text::CheckRange(name, key, range, static_cast<double>(v), text);
          if (v < std::numeric_limits<Int>::min() || v > std::numeric_limits<Int>::max()) {
            option_text::Throw(name, key, "out of range: " + std::string(text));
          }
          s.*member = static_cast<Int>(v);
        },
        [member](const Struct& s) { return option_text::Format(static_cast<long>(s.*member)); });
  }
  OptionTable& AddEntry(std::string key, std::string help,
                        std::function<void(Struct&, std::string_view)> set,
                        std::function<std::string(const Struct&)> get) {
    if (Has(key)) throw std::logic_error(optimiser_ + ": option '" + key + "' added twice");
    entries_.push_back({std::move(key), std::move(help), std::move(set), std::move(get)});
    return *this;
  }
  const Entry& Find(std::string_view key) const {
    for (const Entry& e : entries_) {
      if (e.key == key) return e;
    }
    std::vector<std::string> keys;
    for (const Entry& e : entries_) keys.push_back(e.key);
    option_text::Throw(optimiser_, key,
                       "unknown option (known: " + (keys.empty() ? "none" : Join(keys)) + ")");
  }

  std::string optimiser_;
  std::vector<Entry> entries_;
};

}  // namespace vsopt::optimisers
