#pragma once
// One converter per enum (Ceres' types.h): each enum's names are one array of (value, name) rows,
// from which its ToString, its Parse and the choices of an option table (options.hpp) all come, so
// that a name is written once and cannot drift between the command line, the files and the code.
//
//   inline constexpr EnumName<Scheme> kSchemeNames[] = {{Scheme::kForward, "forward"}, ...};
//   std::string_view ToString(Scheme s) { return NameOf(kSchemeNames, s); }
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace vsopt::optimisers {

template <class Enum>
struct EnumName {
  Enum value;
  std::string_view name;
};

// The name of `value`; a value without a row is a programming error (std::logic_error).
template <class Enum, std::size_t N>
constexpr std::string_view NameOf(const EnumName<Enum> (&names)[N], Enum value) {
  for (const EnumName<Enum>& n : names) {
    if (n.value == value) return n.name;
  }
  throw std::logic_error("NameOf: an enum value without a name (value " +
                         std::to_string(static_cast<long>(value)) + ")");
}

// The value named `name`, or nullopt.
template <class Enum, std::size_t N>
constexpr std::optional<Enum> ValueOf(const EnumName<Enum> (&names)[N], std::string_view name) {
  for (const EnumName<Enum>& n : names) {
    if (n.name == name) return n.value;
  }
  return std::nullopt;
}

// "forward, central": the names in order, for help texts and error messages.
template <class Enum, std::size_t N>
std::string NameList(const EnumName<Enum> (&names)[N]) {
  std::string out;
  for (const EnumName<Enum>& n : names) {
    if (!out.empty()) out += ", ";
    out += n.name;
  }
  return out;
}

}  // namespace vsopt::optimisers
