#include "model/toml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/format.hpp"
#include "model/input_file.hpp"

namespace vsopt::model {
namespace {

const char* TypeName(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    default:
      return "a date or time";
  }
}

std::string Got(std::string_view expected, const toml::node& node) {
  return "must be " + std::string(expected) + ", got " + TypeName(node);
}

std::string Join(std::span<const std::string_view> items) {
  std::string text;
  for (std::string_view item : items) {
    if (!text.empty()) text += ", ";
    text += item;
  }
  return text;
}

std::string Quoted(std::string_view text) {
  std::string quoted(1, '"');
  quoted += text;
  quoted += '"';
  return quoted;
}

}  // namespace

std::string IndexedKey(std::string_view key, std::size_t index) {
  return std::string(key) + "[" + std::to_string(index + 1) + "]";
}

std::string ReadInputFile(const std::filesystem::path& file, std::string_view kind) {
  return ReadInputText(file, kind);
}

toml::table ParseToml(std::string_view text, const std::string& file) {
  // Editors' "Unicode" is UTF-16; say so rather than report an invalid UTF-8 sequence.
  if (text.starts_with("\xFF\xFE") || text.starts_with("\xFE\xFF")) {
    throw InputError(file, "(file)", "the file is UTF-16 text: save it as UTF-8");
  }
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    const toml::source_position at = e.source().begin;
    throw InputError(file,
                     "line " + std::to_string(at.line) + ", column " + std::to_string(at.column),
                     "TOML syntax error: " + std::string(e.description()));
  }
}

bool NumberRange::Contains(double v) const {
  return std::isfinite(v) && (min_open ? v > min : v >= min) && (max_open ? v < max : v <= max);
}

std::string NumberRange::Describe() const {
  const bool has_min = std::isfinite(min);
  const bool has_max = std::isfinite(max);
  if (has_min && has_max) {
    return std::string("in ") + (min_open ? "(" : "[") + FormatShortest(min) + ", " +
           FormatShortest(max) + (max_open ? ")" : "]");
  }
  if (has_min) return (min_open ? "> " : ">= ") + FormatShortest(min);
  if (has_max) return (max_open ? "< " : "<= ") + FormatShortest(max);
  return "";
}

std::string IntegerRange::Describe() const {
  const bool has_min = min != std::numeric_limits<std::int64_t>::min();
  const bool has_max = max != std::numeric_limits<std::int64_t>::max();
  if (has_min && has_max) return "in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (has_min) return ">= " + std::to_string(min);
  if (has_max) return "<= " + std::to_string(max);
  return "";
}

TableReader::TableReader(const toml::table& table, std::string file, std::string path,
                         std::initializer_list<std::string_view> keys)
    : TableReader(table, std::move(file), std::move(path)) {
  Allow(keys);
}

TableReader::TableReader(const toml::table& table, std::string file, std::string path)
    : table_(&table), file_(std::move(file)), path_(std::move(path)) {}

void TableReader::Allow(std::initializer_list<std::string_view> keys) {
  Allow(std::span(keys.begin(), keys.size()));
}

void TableReader::Allow(std::span<const std::string_view> keys) {
  Refuse(keys);
  keys_.assign(keys.begin(), keys.end());
  declared_ = true;
}

void TableReader::Refuse(std::span<const std::string_view> keys) const {
  for (const auto& [key, node] : *table_) {
    if (std::find(keys.begin(), keys.end(), key.str()) == keys.end()) {
      Fail(key.str(), "unknown key (known: " + Join(keys) + ")");
    }
  }
}

std::string TableReader::Key(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void TableReader::Fail(std::string_view key, const std::string& reason) const {
  throw InputError(file_, Key(key), reason);
}

const toml::node* TableReader::Find(std::string_view key) const {
  if (declared_ && std::find(keys_.begin(), keys_.end(), key) == keys_.end()) {
    throw std::logic_error("TableReader: " + Key(key) + " is read but not declared");
  }
  return table_->get(key);
}

bool TableReader::Has(std::string_view key) const { return Find(key) != nullptr; }

const toml::node& TableReader::Require(std::string_view key) const {
  const toml::node* node = Find(key);
  if (node == nullptr) Fail(key, "missing");
  return *node;
}

namespace {

// A number node's value, or the reason it is not one (`where` names it in the message).
double NumberOf(const TableReader& r, const toml::node& node, std::string_view where,
                const NumberRange& range) {
  double v = 0.0;
  if (const auto* f = node.as_floating_point()) {
    v = f->get();
  } else if (const auto* i = node.as_integer()) {
    v = static_cast<double>(i->get());
  } else {
    r.Fail(where, Got("a number", node));
  }
  if (!std::isfinite(v)) r.Fail(where, "must be finite, got " + FormatShortest(v));
  if (!range.Contains(v))
    r.Fail(where, "must be " + range.Describe() + ", got " + FormatShortest(v));
  return v;
}

std::int64_t IntegerOf(const TableReader& r, const toml::node& node, std::string_view where,
                       const IntegerRange& range) {
  const auto* i = node.as_integer();
  if (i == nullptr) r.Fail(where, Got("an integer", node));
  if (!range.Contains(i->get())) {
    r.Fail(where, "must be " + range.Describe() + ", got " + std::to_string(i->get()));
  }
  return i->get();
}

std::string StringOf(const TableReader& r, const toml::node& node, std::string_view where) {
  const auto* s = node.as_string();
  if (s == nullptr) r.Fail(where, Got("a string", node));
  if (s->get().empty()) r.Fail(where, "must not be empty");
  if (s->get().find_first_not_of(" \t\r\n") == std::string::npos) {
    r.Fail(where, "must not be blank (only white space)");
  }
  return s->get();
}

}  // namespace

double TableReader::Number(std::string_view key, NumberRange range) const {
  return NumberOf(*this, Require(key), key, range);
}

double TableReader::Number(std::string_view key, double fallback, NumberRange range) const {
  return OptionalNumber(key, range).value_or(fallback);
}

std::optional<double> TableReader::OptionalNumber(std::string_view key, NumberRange range) const {
  const toml::node* node = Find(key);
  if (node == nullptr) return std::nullopt;
  return NumberOf(*this, *node, key, range);
}

std::int64_t TableReader::Integer(std::string_view key, IntegerRange range) const {
  return IntegerOf(*this, Require(key), key, range);
}

std::int64_t TableReader::Integer(std::string_view key, std::int64_t fallback,
                                  IntegerRange range) const {
  const toml::node* node = Find(key);
  return node == nullptr ? fallback : IntegerOf(*this, *node, key, range);
}

std::string TableReader::String(std::string_view key) const {
  return StringOf(*this, Require(key), key);
}

std::optional<std::string> TableReader::OptionalString(std::string_view key) const {
  const toml::node* node = Find(key);
  if (node == nullptr) return std::nullopt;
  return StringOf(*this, *node, key);
}

std::string TableReader::Text(std::string_view key) const {
  const toml::node* node = Find(key);
  if (node == nullptr) return "";
  if (!node->is_string()) Fail(key, Got("a string", *node));
  return node->as_string()->get();
}

std::string TableReader::Choice(std::string_view key,
                                std::span<const std::string_view> choices) const {
  std::string value = String(key);
  if (std::find(choices.begin(), choices.end(), value) == choices.end()) {
    Fail(key, "must be one of " + Join(choices) + ", got " + Quoted(value));
  }
  return value;
}

std::optional<std::string> TableReader::OptionalChoice(
    std::string_view key, std::initializer_list<std::string_view> choices) const {
  if (!Has(key)) return std::nullopt;
  return Choice(key, choices);
}

bool TableReader::Bool(std::string_view key, bool fallback) const {
  const toml::node* node = Find(key);
  if (node == nullptr) return fallback;
  if (!node->is_boolean()) Fail(key, Got("true or false", *node));
  return node->as_boolean()->get();
}

const toml::array& TableReader::Array(std::string_view key, std::string_view of,
                                      ArrayRule rule) const {
  const toml::node& node = Require(key);
  const toml::array* array = node.as_array();
  if (array == nullptr) Fail(key, Got("an array of " + std::string(of), node));
  const std::size_t n = array->size();
  const std::string got = ", got " + std::to_string(n);
  if (rule.min_size == rule.max_size && !rule.same_size_as.empty() && n != rule.min_size) {
    Fail(key, "must have " + std::to_string(rule.min_size) + " values (as many as " +
                  std::string(rule.same_size_as) + ")" + got);
  }
  if (n < rule.min_size) {
    Fail(key, rule.min_size == 1
                  ? "must not be empty"
                  : "must have at least " + std::to_string(rule.min_size) + " values" + got);
  }
  if (n > rule.max_size)
    Fail(key, "must have at most " + std::to_string(rule.max_size) + " values" + got);
  return *array;
}

std::vector<double> TableReader::Numbers(std::string_view key, ArrayRule rule,
                                         NumberRange range) const {
  const toml::array& array = Array(key, "numbers", rule);
  std::vector<double> out;
  for (std::size_t i = 0; i < array.size(); ++i) {
    const std::string where = IndexedKey(key, i);
    out.push_back(NumberOf(*this, array[i], where, range));
    if (rule.strictly_increasing && i > 0 && !(out[i] > out[i - 1])) {
      Fail(where, "must be greater than the value before it (" + FormatShortest(out[i - 1]) +
                      "), got " + FormatShortest(out[i]));
    }
  }
  return out;
}

std::vector<std::vector<double>> TableReader::NumberRows(std::string_view key, ArrayRule rule,
                                                         NumberRange range) const {
  const toml::array& rows = Array(key, "arrays of numbers", rule);
  std::vector<std::vector<double>> out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string where = IndexedKey(key, i);
    const toml::array* row = rows[i].as_array();
    if (row == nullptr) Fail(where, Got("an array of numbers", rows[i]));
    if (row->empty()) Fail(where, "must not be empty");
    std::vector<double>& values = out.emplace_back();
    for (std::size_t j = 0; j < row->size(); ++j) {
      values.push_back(NumberOf(*this, (*row)[j], IndexedKey(where, j), range));
    }
  }
  return out;
}

std::vector<std::int64_t> TableReader::Integers(std::string_view key, ArrayRule rule,
                                                IntegerRange range) const {
  const toml::array& array = Array(key, "integers", rule);
  std::vector<std::int64_t> out;
  for (std::size_t i = 0; i < array.size(); ++i) {
    const std::int64_t v = IntegerOf(*this, array[i], IndexedKey(key, i), range);
    const auto first = std::find(out.begin(), out.end(), v);
    if (rule.unique && first != out.end()) {
      Fail(IndexedKey(key, i),
           std::to_string(v) + " is listed twice (first at " +
               Key(IndexedKey(key, static_cast<std::size_t>(first - out.begin()))) + ")");
    }
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> TableReader::Strings(std::string_view key, ArrayRule rule) const {
  const toml::array& array = Array(key, "strings", rule);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < array.size(); ++i) {
    std::string v = StringOf(*this, array[i], IndexedKey(key, i));
    const auto first = std::find(out.begin(), out.end(), v);
    if (rule.unique && first != out.end()) {
      Fail(IndexedKey(key, i),
           Quoted(v) + " is listed twice (first at " +
               Key(IndexedKey(key, static_cast<std::size_t>(first - out.begin()))) + ")");
    }
    out.push_back(std::move(v));
  }
  return out;
}

TableReader TableReader::Table(std::string_view key,
                               std::initializer_list<std::string_view> keys) const {
  const toml::node& node = Require(key);
  if (!node.is_table()) Fail(key, Got("a table [" + Key(key) + "]", node));
  return TableReader(*node.as_table(), file_, Key(key), keys);
}

std::optional<TableReader> TableReader::OptionalTable(
    std::string_view key, std::initializer_list<std::string_view> keys) const {
  if (!Has(key)) return std::nullopt;
  return Table(key, keys);
}

std::optional<TableReader> TableReader::OptionalTable(
    std::string_view key, std::span<const std::string_view> keys) const {
  if (!Has(key)) return std::nullopt;
  const toml::node& node = Require(key);
  if (!node.is_table()) Fail(key, Got("a table [" + Key(key) + "]", node));
  TableReader reader(*node.as_table(), file_, Key(key));
  reader.Allow(keys);
  return reader;
}

std::vector<TableReader> TableReader::Tables(std::string_view key,
                                             std::initializer_list<std::string_view> keys,
                                             std::size_t min_count, std::size_t max_count) const {
  const std::string kind = "[[" + std::string(key) + "]]";
  const toml::node* node = Find(key);
  if (node == nullptr) {
    if (min_count == 0) return {};
    Fail(key, "missing (at least " + (min_count == 1 ? "one" : std::to_string(min_count)) + " " +
                  kind + " table" + (min_count == 1 ? "" : "s") + ")");
  }
  const toml::array* array = node->as_array();
  if (array == nullptr) Fail(key, Got("an array of tables " + kind, *node));
  for (const toml::node& element : *array) {
    if (!element.is_table()) Fail(key, Got("an array of tables " + kind, element));
  }
  const std::size_t n = array->size();
  if (n < min_count || n > max_count) {
    const std::string count = max_count == std::numeric_limits<std::size_t>::max()
                                  ? "at least " + std::to_string(min_count)
                                  : std::to_string(min_count) + " to " + std::to_string(max_count);
    Fail(key, "must have " + count + " " + kind + " tables, got " + std::to_string(n));
  }
  std::vector<TableReader> out;
  for (std::size_t i = 0; i < n; ++i) {
    out.emplace_back(*(*array)[i].as_table(), file_, Key(IndexedKey(key, i)), keys);
  }
  return out;
}

}  // namespace vsopt::model
