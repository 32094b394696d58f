#pragma once
// One declarative option table per options struct (docs/development.md; Ceres' Solver::Options):
// each option's key, type, valid range, default (the struct's in-class initialiser) and help, bound
// to a member once. Everything else comes from the table: parsing and validation (Set), the error
// wording "<owner>: <key>: <reason>", the listing (List: `vsopt list optimisers`, `optimise
// --help`, the summary and the result file) and the validity of a whole struct (Check). A listed
// value reads back to the same value: List, then Set of every listed value, then List again gives
// the same list.
//
//   struct DemoOptions { double delta = 1.0; int restarts = 3; };
//   const OptionTable<DemoOptions>& DemoTable() {
//     static const auto table = OptionTable<DemoOptions>("demo")
//         .Add("delta", &DemoOptions::delta, "m, maximum step", Range::Positive())
//         .Add("restarts", &DemoOptions::restarts, "restarts", Range::AtLeast(0));
//     return table;
//   }
//
// The table binds member pointers, not addresses, so one table serves every instance (and copies);
// Include nests the table of a member struct under a key prefix (Dynamic-Q's sub.* options).
#include <algorithm>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "optimisers/enum_names.hpp"

namespace vsopt::optimisers {

// One option as listed: for `vsopt list optimisers`, `optimise --help` and the summary.
struct OptionInfo {
  OptionInfo(std::string key_, std::string value_, std::string help_, std::string type_ = "",
             std::string valid_ = "")
      : key(std::move(key_)),
        value(std::move(value_)),
        help(std::move(help_)),
        type(std::move(type_)),
        valid(std::move(valid_)) {}
  std::string key;    // without the owner's prefix: "delta" for --set lfopc.delta=0.5
  std::string value;  // the current value as text; Set reads it back to the same value
  std::string help;   // one line: what it is, with its unit
  std::string type;   // number, integer, boolean or text
  std::string valid;  // what Set accepts beyond the type: "> 0", "forward, central"; "" for any
};
// "help (valid)", or the help alone when anything of the type is valid.
std::string HelpWithValid(const OptionInfo& option);

// A bad option key or value: "<owner>: <key>: <reason>" (owner: the optimiser, "harness", "stop").
class OptionError : public std::invalid_argument {
 public:
  OptionError(std::string owner, std::string key, std::string reason);
  // Not about one key ("unknown optimiser 'x' (known: ...)").
  explicit OptionError(const std::string& message) : std::invalid_argument(message) {}
  const std::string& owner() const { return owner_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string owner_, key_, reason_;
};

// Thrown by a value's parser or validator with the reason alone; the table adds owner and key.
class BadOptionValue : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A valid interval for a numeric option; open or closed at either end; `finite` refuses ±inf.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;
  bool finite = false;

  static Range Any() { return {}; }
  static Range Positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range NonNegative() { return {0.0, std::numeric_limits<double>::infinity()}; }
  static Range AtLeast(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }
  static Range AtMost(double hi) { return {-std::numeric_limits<double>::infinity(), hi}; }
  static Range Closed(double lo, double hi) { return {lo, hi}; }
  static Range Open(double lo, double hi) { return {lo, hi, true, true}; }
  static Range Finite() { return Range{}.AndFinite(); }
  Range AndFinite() const {
    Range r = *this;
    r.finite = true;
    return r;
  }

  bool Contains(double v) const;  // NaN is never inside
  bool IsAny() const;
  std::string Describe() const;  // "> 0", ">= 1", "in [0, 1)", "<= 5", "finite, >= 0"; "" for Any
  // Why v is outside: "must be finite, got inf", "must be > 0, got -1" (v as `text`).
  std::string Refusal(double v, const std::string& text) const;
  std::string DescribeBounds() const;  // Describe without "finite"
};

// Option values from text, as every table parses them (BadOptionValue with the reason).
namespace option_text {
double ParseDouble(std::string_view text);  // NaN is refused: never a meaningful setting
long ParseLong(std::string_view text);
bool ParseBool(std::string_view text);  // true/false, 1/0, yes/no, on/off
std::string Format(double v);           // shortest text that reads back to the same double
std::string Format(long v);
std::string Format(bool v);
std::string_view Trim(std::string_view text);
std::string Join(const std::vector<std::string>& items);  // "a, b, c"
}  // namespace option_text

template <class Struct>
class OptionTable {
 public:
  // Settings that are not declared but passed on, key by key (Ipopt's own options).
  using Settings = std::vector<std::pair<std::string, std::string>>;

  explicit OptionTable(std::string owner) : owner_(std::move(owner)) {}
  const std::string& owner() const { return owner_; }

  OptionTable& Add(std::string key, double Struct::*member, std::string help,
                   Range range = Range::Any()) {
    return AddEntry(
        Entry{std::move(key), "number", range.Describe(), std::move(help),
              [member, range](Struct& s, std::string_view text) {
                s.*member = ParseInRange(text, range);
              },
              [member](const Struct& s) { return option_text::Format(s.*member); },
              [member, range](const Struct& s) { return RangeProblem(range, s.*member); }});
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
    return AddEntry(Entry{
        std::move(key), "boolean", "", std::move(help),
        [member](Struct& s, std::string_view text) { s.*member = option_text::ParseBool(text); },
        [member](const Struct& s) { return option_text::Format(s.*member); }, nullptr});
  }
  // Text; when `choices` is not empty, the value must be one of them.
  OptionTable& Add(std::string key, std::string Struct::*member, std::string help,
                   std::vector<std::string> choices = {}) {
    return AddEntry(Entry{
        std::move(key), "text", option_text::Join(choices), std::move(help),
        [member, choices](Struct& s, std::string_view text) { s.*member = Choose(text, choices); },
        [member](const Struct& s) { return s.*member; }, nullptr});
  }
  // A number that may be unset (nullopt), listed and set as the word `unset` ("stopping": taken
  // from the shared stopping criteria when the run starts).
  OptionTable& Add(std::string key, std::optional<double> Struct::*member, std::string help,
                   Range range, std::string unset) {
    return AddEntry(Entry{std::move(key), "number", OrUnset(range.Describe(), unset),
                          std::move(help),
                          [member, range, unset](Struct& s, std::string_view text) {
                            if (option_text::Trim(text) == unset) {
                              s.*member = std::nullopt;
                            } else {
                              s.*member = ParseInRange(text, range);
                            }
                          },
                          [member, unset](const Struct& s) {
                            return (s.*member) ? option_text::Format(*(s.*member)) : unset;
                          },
                          [member, range](const Struct& s) {
                            return (s.*member) ? RangeProblem(range, *(s.*member)) : std::nullopt;
                          }});
  }
  OptionTable& Add(std::string key, std::optional<long> Struct::*member, std::string help,
                   Range range, std::string unset) {
    return AddEntry(
        Entry{std::move(key), "integer", OrUnset(range.Describe(), unset), std::move(help),
              [member, range, unset](Struct& s, std::string_view text) {
                if (option_text::Trim(text) == unset) {
                  s.*member = std::nullopt;
                } else {
                  s.*member = ParseIntegerInRange<long>(text, range);
                }
              },
              [member, unset](const Struct& s) {
                return (s.*member) ? option_text::Format(*(s.*member)) : unset;
              },
              [member, range](const Struct& s) {
                return (s.*member) ? RangeProblem(range, static_cast<double>(*(s.*member)))
                                   : std::nullopt;
              }});
  }
  // An enum by the names of its one converter (enum_names.hpp), which must have static storage.
  template <class Enum, std::size_t N>
  OptionTable& AddEnum(std::string key, Enum Struct::*member, std::string help,
                       const EnumName<Enum> (&names)[N]) {
    const auto* table = &names;
    return AddEntry(
        Entry{std::move(key), "text", NameList(names), std::move(help),
              [member, table](Struct& s, std::string_view text) {
                const std::string_view t = option_text::Trim(text);
                const std::optional<Enum> v = ValueOf(*table, t);
                if (!v) {
                  throw BadOptionValue("must be one of " + NameList(*table) + ", got '" +
                                       std::string(t) + "'");
                }
                s.*member = *v;
              },
              [member, table](const Struct& s) { return std::string(NameOf(*table, s.*member)); },
              nullptr});
  }
  // Every option of `table` under `prefix` ("sub."), on the member struct `part`.
  template <class Part>
  OptionTable& Include(const std::string& prefix, Part Struct::*part,
                       const OptionTable<Part>& table) {
    if (table.pass_through_) throw std::logic_error(owner_ + ": cannot include a pass-through");
    for (const auto& e : table.entries_) {
      Entry nested{prefix + e.key,
                   e.type,
                   e.valid,
                   e.help,
                   [part, set = e.set](Struct& s, std::string_view text) { set(s.*part, text); },
                   [part, get = e.get](const Struct& s) { return get(s.*part); },
                   nullptr};
      if (e.check) {
        nested.check = [part, check = e.check](const Struct& s) { return check(s.*part); };
      }
      AddEntry(std::move(nested));
    }
    for (const auto& r : table.rules_) {
      rules_.push_back({prefix + r.key,
                        [part, holds = r.holds](const Struct& s) { return holds(s.*part); },
                        r.reason});
    }
    return *this;
  }
  // A rule between options, checked after every Set and by Check, reported against `key` with
  // `reason` ("needs mu0 <= mu1").
  OptionTable& Require(std::string key, std::function<bool(const Struct&)> holds,
                       std::string reason) {
    rules_.push_back({std::move(key), std::move(holds), std::move(reason)});
    return *this;
  }
  // Keys the table does not declare are kept in `settings` (in the order first set) once
  // `validate(key, value)` accepts them (it throws BadOptionValue otherwise): options of a
  // library that validates them itself. They are listed after the declared options.
  OptionTable& PassThrough(Settings Struct::*settings, std::string type, std::string help,
                           std::function<void(std::string_view, std::string_view)> validate) {
    pass_through_ =
        PassThroughEntry{[settings](Struct& s) -> Settings& { return s.*settings; },
                         [settings](const Struct& s) -> const Settings& { return s.*settings; },
                         std::move(type), std::move(help), std::move(validate)};
    return *this;
  }

  // Sets one option from text; OptionError for an unknown key, a bad value or a broken rule
  // (the options are then unchanged).
  void Set(Struct& options, std::string_view key, std::string_view value) const {
    Struct candidate = options;
    try {
      if (const Entry* e = Find(key)) {
        e->set(candidate, value);
      } else if (pass_through_) {
        pass_through_->validate(key, value);
        SetPassThrough(candidate, key, option_text::Trim(value));
      } else {
        throw BadOptionValue("unknown option (known: " +
                             (entries_.empty() ? std::string("none") : option_text::Join(Keys())) +
                             ")");
      }
      for (const Rule& r : rules_) {
        if (!r.holds(candidate)) {
          throw BadOptionValue(r.reason + ", got " + std::string(option_text::Trim(value)));
        }
      }
    } catch (const BadOptionValue& e) {
      throw OptionError(owner_, std::string(key), e.what());
    }
    options = std::move(candidate);
  }
  std::string Get(const Struct& options, std::string_view key) const {
    if (const Entry* e = Find(key)) return e->get(options);
    if (pass_through_) {
      for (const auto& [k, v] : pass_through_->settings_of(options)) {
        if (k == key) return v;
      }
    }
    throw OptionError(owner_, std::string(key), "unknown option");
  }
  bool Has(std::string_view key) const { return Find(key) != nullptr; }
  // The declared keys, in the order they were added.
  std::vector<std::string> Keys() const {
    std::vector<std::string> keys;
    for (const Entry& e : entries_) keys.push_back(e.key);
    return keys;
  }
  // Every option with its current value, in the order added; then the pass-through settings.
  std::vector<OptionInfo> List(const Struct& options) const {
    std::vector<OptionInfo> out;
    for (const Entry& e : entries_) out.push_back({e.key, e.get(options), e.help, e.type, e.valid});
    if (pass_through_) {
      for (const auto& [k, v] : pass_through_->settings_of(options)) {
        out.push_back({k, v, pass_through_->help, pass_through_->type, ""});
      }
    }
    return out;
  }
  // The first option outside its range, or the first broken rule, as "<owner>: <key>: <reason>";
  // nullopt when the whole struct is valid.
  std::optional<std::string> Check(const Struct& options) const {
    for (const Entry& e : entries_) {
      if (!e.check) continue;
      if (std::optional<std::string> why = e.check(options)) {
        return owner_ + ": " + e.key + ": " + *why;
      }
    }
    for (const Rule& r : rules_) {
      if (!r.holds(options)) return owner_ + ": " + r.key + ": " + r.reason;
    }
    return std::nullopt;
  }

 private:
  template <class>
  friend class OptionTable;

  struct Entry {
    std::string key, type, valid, help;
    std::function<void(Struct&, std::string_view)> set;              // throws BadOptionValue
    std::function<std::string(const Struct&)> get;                   // reads back through set
    std::function<std::optional<std::string>(const Struct&)> check;  // null: any value is valid
  };
  struct Rule {
    std::string key;
    std::function<bool(const Struct&)> holds;
    std::string reason;
  };
  struct PassThroughEntry {
    std::function<Settings&(Struct&)> settings;
    std::function<const Settings&(const Struct&)> settings_of;
    std::string type, help;
    std::function<void(std::string_view, std::string_view)> validate;
  };

  static double ParseInRange(std::string_view text, const Range& range) {
    const double v = option_text::ParseDouble(text);
    if (!range.Contains(v)) {
      throw BadOptionValue(range.Refusal(v, std::string(option_text::Trim(text))));
    }
    return v;
  }
  template <class Int>
  static Int ParseIntegerInRange(std::string_view text, const Range& range) {
    const long v = option_text::ParseLong(text);
    if (!range.Contains(static_cast<double>(v))) {
      throw BadOptionValue(
          range.Refusal(static_cast<double>(v), std::string(option_text::Trim(text))));
    }
    if (v < std::numeric_limits<Int>::min() || v > std::numeric_limits<Int>::max()) {
      throw BadOptionValue("out of range: " + std::string(option_text::Trim(text)));
    }
    return static_cast<Int>(v);
  }
  static std::optional<std::string> RangeProblem(const Range& range, double v) {
    if (range.Contains(v)) return std::nullopt;
    return range.Refusal(v, option_text::Format(v));
  }
  static std::string Choose(std::string_view text, const std::vector<std::string>& choices) {
    const std::string v(option_text::Trim(text));
    if (!choices.empty() && std::find(choices.begin(), choices.end(), v) == choices.end()) {
      throw BadOptionValue("must be one of " + option_text::Join(choices) + ", got '" + v + "'");
    }
    return v;
  }
  static std::string OrUnset(std::string valid, const std::string& unset) {
    return valid.empty() ? unset : valid + ", or " + unset;
  }
  template <class Int>
  OptionTable& AddInteger(std::string key, Int Struct::*member, std::string help, Range range) {
    return AddEntry(Entry{
        std::move(key), "integer", range.Describe(), std::move(help),
        [member, range](Struct& s, std::string_view text) {
          s.*member = ParseIntegerInRange<Int>(text, range);
        },
        [member](const Struct& s) { return option_text::Format(static_cast<long>(s.*member)); },
        [member, range](const Struct& s) {
          return RangeProblem(range, static_cast<double>(s.*member));
        }});
  }
  OptionTable& AddEntry(Entry entry) {
    if (Has(entry.key)) throw std::logic_error(owner_ + ": option '" + entry.key + "' added twice");
    entries_.push_back(std::move(entry));
    return *this;
  }
  void SetPassThrough(Struct& options, std::string_view key, std::string_view value) const {
    Settings& settings = pass_through_->settings(options);
    for (auto& [k, v] : settings) {
      if (k == key) {
        v = std::string(value);
        return;
      }
    }
    settings.emplace_back(std::string(key), std::string(value));
  }
  const Entry* Find(std::string_view key) const {
    for (const Entry& e : entries_) {
      if (e.key == key) return &e;
    }
    return nullptr;
  }

  std::string owner_;
  std::vector<Entry> entries_;
  std::vector<Rule> rules_;
  std::optional<PassThroughEntry> pass_through_;
};

}  // namespace vsopt::optimisers
