#pragma once
// A small key/value table over an options struct, shared by Lfopc and DynamicQ: every option is
// set from text with validation (OptionError naming the optimiser, the key and the reason) and
// listed with its current value and a one-line help.
#include <charconv>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "optimisers/optimiser.hpp"

namespace vsopt::optimisers::lfopc {

class OptionSet {
 public:
  explicit OptionSet(std::string owner) : owner_(std::move(owner)) {}

  void Add(std::string key, std::string help, std::function<std::string()> get,
           std::function<void(std::string_view)> set) {
    entries_.push_back({std::move(key), std::move(help), std::move(get), std::move(set)});
  }
  void AddDouble(std::string key, std::string help, double* target) {
    Add(
        std::move(key), std::move(help), [target] { return Format(*target); },
        [target](std::string_view v) { *target = ParseDouble(v); });
  }
  void AddLong(std::string key, std::string help, long* target) {
    Add(
        std::move(key), std::move(help), [target] { return std::to_string(*target); },
        [target](std::string_view v) { *target = ParseLong(v); });
  }
  void AddInt(std::string key, std::string help, int* target) {
    Add(
        std::move(key), std::move(help), [target] { return std::to_string(*target); },
        [target](std::string_view v) { *target = static_cast<int>(ParseLong(v)); });
  }
  void AddBool(std::string key, std::string help, bool* target) {
    Add(
        std::move(key), std::move(help),
        [target] { return std::string(*target ? "true" : "false"); },
        [target](std::string_view v) {
          if (v == "true" || v == "1") {
            *target = true;
          } else if (v == "false" || v == "0") {
            *target = false;
          } else {
            throw std::invalid_argument("expected true or false");
          }
        });
  }

  // Sets the option; `validate` checks the whole struct afterwards (the old value is restored
  // when it fails).
  void Set(std::string_view key, std::string_view value,
           const std::function<bool(std::string*)>& validate) {
    for (Entry& e : entries_) {
      if (e.key != key) continue;
      const std::string old = e.get();
      try {
        e.set(value);
      } catch (const std::exception& error) {
        throw OptionError(owner_ + "." + std::string(key) + "='" + std::string(value) +
                          "': " + error.what());
      }
      std::string why;
      if (!validate(&why)) {
        e.set(old);
        throw OptionError(owner_ + "." + std::string(key) + "='" + std::string(value) +
                          "': " + why);
      }
      return;
    }
    std::string known;
    for (const Entry& e : entries_) known += (known.empty() ? "" : ", ") + e.key;
    throw OptionError(owner_ + ": unknown option '" + std::string(key) + "' (known: " + known +
                      ")");
  }
  std::vector<OptionInfo> List() const {
    std::vector<OptionInfo> out;
    for (const Entry& e : entries_) out.push_back({e.key, e.get(), e.help});
    return out;
  }

  static std::string Format(double value) {
    char buffer[64];
    auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, end);
  }
  static double ParseDouble(std::string_view v) {
    double out = 0.0;
    auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
    if (ec != std::errc() || end != v.data() + v.size()) {
      throw std::invalid_argument("not a number");
    }
    return out;
  }
  static long ParseLong(std::string_view v) {
    long out = 0;
    auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
    if (ec != std::errc() || end != v.data() + v.size()) {
      throw std::invalid_argument("not an integer");
    }
    return out;
  }

 private:
  struct Entry {
    std::string key, help;
    std::function<std::string()> get;
    std::function<void(std::string_view)> set;
  };
  std::string owner_;
  std::vector<Entry> entries_;
};

}  // namespace vsopt::optimisers::lfopc
