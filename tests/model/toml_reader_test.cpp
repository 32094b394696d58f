// The TOML reader of every input file (model/toml_reader.hpp): each kind of refusal, with the file,
// the key path and the reason it names.
#include "model/toml_reader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <string>

namespace vsopt::model {
namespace {

using ::testing::StartsWith;

constexpr const char* kFile = "input.toml";

// The refusal of `read` on the table of `text` (under the path "outer.inner"), as "key: reason".
std::string Refusal(const std::string& text, const std::function<void(const TableReader&)>& read) {
  const toml::table table = ParseToml(text, kFile);
  try {
    read(TableReader(table, kFile, "outer.inner",
                     {"a", "b", "n", "s", "t", "list", "sub", "rows", "flag"}));
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kFile);
    EXPECT_EQ(std::string(e.what()), kFile + std::string(": ") + e.key() + ": " + e.reason());
    return e.key() + ": " + e.reason();
  }
  ADD_FAILURE() << "accepted: " << text;
  return "";
}

TEST(TomlReader, MissingAndWrongType) {
  EXPECT_EQ(Refusal("", [](const TableReader& r) { r.Number("a"); }), "outer.inner.a: missing");
  EXPECT_EQ(Refusal("a = \"x\"", [](const TableReader& r) { r.Number("a"); }),
            "outer.inner.a: must be a number, got a string");
  EXPECT_EQ(Refusal("a = 1.5", [](const TableReader& r) { r.Integer("a"); }),
            "outer.inner.a: must be an integer, got a float");
  EXPECT_EQ(Refusal("a = 2.0", [](const TableReader& r) { r.Integer("a"); }),
            "outer.inner.a: must be an integer, got a float");
  EXPECT_EQ(Refusal("s = 3", [](const TableReader& r) { r.String("s"); }),
            "outer.inner.s: must be a string, got an integer");
  EXPECT_EQ(Refusal("t = [1]", [](const TableReader& r) { r.Text("t"); }),
            "outer.inner.t: must be a string, got an array");
  EXPECT_EQ(Refusal("flag = 1", [](const TableReader& r) { r.Bool("flag", false); }),
            "outer.inner.flag: must be true or false, got an integer");
  EXPECT_EQ(Refusal("sub = 1", [](const TableReader& r) { r.Table("sub", {}); }),
            "outer.inner.sub: must be a table [outer.inner.sub], got an integer");
  EXPECT_EQ(Refusal("list = 1", [](const TableReader& r) { r.Numbers("list"); }),
            "outer.inner.list: must be an array of numbers, got an integer");
  EXPECT_EQ(Refusal("rows = 1979-05-27", [](const TableReader& r) { r.Tables("rows", {}); }),
            "outer.inner.rows: must be an array of tables [[rows]], got a date or time");
}

TEST(TomlReader, NumbersAreFiniteAndInRange) {
  EXPECT_EQ(Refusal("a = nan", [](const TableReader& r) { r.Number("a"); }),
            "outer.inner.a: must be finite, got nan");
  EXPECT_EQ(Refusal("a = -inf", [](const TableReader& r) { r.OptionalNumber("a"); }),
            "outer.inner.a: must be finite, got -inf");
  // Numbers in the reason are the shortest text that reads back, never "0.001000".
  EXPECT_EQ(
      Refusal("a = 0.001", [](const TableReader& r) { r.Number("a", NumberRange::Above(0.01)); }),
      "outer.inner.a: must be > 0.01, got 0.001");
  EXPECT_EQ(Refusal("a = 0", [](const TableReader& r) { r.Number("a", NumberRange::Positive()); }),
            "outer.inner.a: must be > 0, got 0");
  EXPECT_EQ(Refusal("a = -1e-9",
                    [](const TableReader& r) { r.Number("a", 1.0, NumberRange::NonNegative()); }),
            "outer.inner.a: must be >= 0, got -1e-09");
  EXPECT_EQ(
      Refusal("a = 0.2",
              [](const TableReader& r) { r.Number("a", NumberRange::Positive().AtMost(0.1)); }),
      "outer.inner.a: must be in (0, 0.1], got 0.2");
  EXPECT_EQ(Refusal("a = 5",
                    [](const TableReader& r) { r.Number("a", NumberRange::Finite().Below(5.0)); }),
            "outer.inner.a: must be < 5, got 5");
  EXPECT_EQ(
      Refusal("n = 0", [](const TableReader& r) { r.Integer("n", IntegerRange::AtLeast(1)); }),
      "outer.inner.n: must be >= 1, got 0");
  EXPECT_EQ(Refusal("n = 5",
                    [](const TableReader& r) { r.Integer("n", 1, IntegerRange::Between(1, 4)); }),
            "outer.inner.n: must be in [1, 4], got 5");
}

TEST(TomlReader, ValuesAndDefaults) {
  const toml::table table =
      ParseToml("a = 2\nb = 0.5\nn = 9007199254740993\ns = \"x\"\nt = \"\"\nflag = true\n", kFile);
  const TableReader r(table, kFile, "", {"a", "b", "n", "s", "t", "flag", "absent"});
  EXPECT_EQ(r.Number("a"), 2.0);  // an integer is a number too
  EXPECT_EQ(r.Number("b", NumberRange::Positive()), 0.5);
  EXPECT_EQ(r.Number("absent", 7.0, NumberRange::Positive()), 7.0);
  EXPECT_FALSE(r.OptionalNumber("absent").has_value());
  // 2^53 + 1 has no double: an integer is read as an integer, not through a double.
  EXPECT_EQ(r.Integer("n"), std::int64_t{9007199254740993});
  EXPECT_EQ(r.Integer("absent", 3, IntegerRange::AtLeast(1)), 3);
  EXPECT_EQ(r.String("s"), "x");
  EXPECT_EQ(r.Text("t"), "");  // free text may be empty
  EXPECT_EQ(r.Text("absent"), "");
  EXPECT_FALSE(r.OptionalString("absent").has_value());
  EXPECT_TRUE(r.Bool("flag", false));
  EXPECT_FALSE(r.Bool("absent", false));
  EXPECT_TRUE(r.Has("a"));
  EXPECT_FALSE(r.Has("absent"));
}

TEST(TomlReader, StringsAndChoices) {
  EXPECT_EQ(Refusal("s = \"\"", [](const TableReader& r) { r.String("s"); }),
            "outer.inner.s: must not be empty");
  EXPECT_EQ(Refusal("s = \"\"", [](const TableReader& r) { r.OptionalString("s"); }),
            "outer.inner.s: must not be empty");
  EXPECT_EQ(Refusal("s = \"magic\"",
                    [](const TableReader& r) {
                      r.Choice("s", {"point", "disc"});
                    }),
            "outer.inner.s: must be one of point, disc, got \"magic\"");
  EXPECT_EQ(Refusal("s = \"magic\"",
                    [](const TableReader& r) {
                      r.OptionalChoice("s", {"point", "disc"});
                    }),
            "outer.inner.s: must be one of point, disc, got \"magic\"");
}

TEST(TomlReader, ArraysNameTheirElement) {
  EXPECT_EQ(Refusal("list = [1, \"2\"]", [](const TableReader& r) { r.Numbers("list"); }),
            "outer.inner.list[2]: must be a number, got a string");
  EXPECT_EQ(Refusal("list = [1, nan]", [](const TableReader& r) { r.Numbers("list"); }),
            "outer.inner.list[2]: must be finite, got nan");
  EXPECT_EQ(Refusal("list = [1, -2]",
                    [](const TableReader& r) { r.Numbers("list", {}, NumberRange::Positive()); }),
            "outer.inner.list[2]: must be > 0, got -2");
  EXPECT_EQ(Refusal("list = [0, 0.1, 0.1]",
                    [](const TableReader& r) { r.Numbers("list", ArrayRule::Increasing(2)); }),
            "outer.inner.list[3]: must be greater than the value before it (0.1), got 0.1");
  EXPECT_EQ(Refusal("list = [0]",
                    [](const TableReader& r) { r.Numbers("list", ArrayRule::Increasing(2)); }),
            "outer.inner.list: must have at least 2 values, got 1");
  EXPECT_EQ(
      Refusal("list = []", [](const TableReader& r) { r.Strings("list", ArrayRule::NotEmpty()); }),
      "outer.inner.list: must not be empty");
  EXPECT_EQ(Refusal("list = [1, 2, 3]",
                    [](const TableReader& r) { r.Numbers("list", ArrayRule::SizeOf(2, "x")); }),
            "outer.inner.list: must have 2 values (as many as x), got 3");
  EXPECT_EQ(Refusal("list = [\"a\", \"b\", \"a\"]",
                    [](const TableReader& r) { r.Strings("list", ArrayRule::Unique(1)); }),
            "outer.inner.list[3]: \"a\" is listed twice (first at outer.inner.list[1])");
  EXPECT_EQ(Refusal("list = [4, 4]",
                    [](const TableReader& r) { r.Integers("list", ArrayRule::Unique(1)); }),
            "outer.inner.list[2]: 4 is listed twice (first at outer.inner.list[1])");
  EXPECT_EQ(Refusal("list = [4, 1.0]", [](const TableReader& r) { r.Integers("list"); }),
            "outer.inner.list[2]: must be an integer, got a float");
  EXPECT_EQ(Refusal("list = [4, -1]",
                    [](const TableReader& r) { r.Integers("list", {}, IntegerRange::AtLeast(0)); }),
            "outer.inner.list[2]: must be >= 0, got -1");
  EXPECT_EQ(Refusal("list = [\"a\", 1]", [](const TableReader& r) { r.Strings("list"); }),
            "outer.inner.list[2]: must be a string, got an integer");
}

TEST(TomlReader, TablesHaveKeyPaths) {
  EXPECT_EQ(Refusal("", [](const TableReader& r) { r.Table("sub", {"x"}); }),
            "outer.inner.sub: missing");
  EXPECT_EQ(
      Refusal("[sub]\nx = \"1\"", [](const TableReader& r) { r.Table("sub", {"x"}).Number("x"); }),
      "outer.inner.sub.x: must be a number, got a string");
  EXPECT_EQ(Refusal("", [](const TableReader& r) { r.Tables("rows", {"x"}, 1); }),
            "outer.inner.rows: missing (at least one [[rows]] table)");
  EXPECT_EQ(Refusal("[[rows]]\nx = 1\n[[rows]]\n",
                    [](const TableReader& r) {
                      for (const TableReader& row : r.Tables("rows", {"x"})) row.Number("x");
                    }),
            "outer.inner.rows[2].x: missing");
  EXPECT_EQ(Refusal("[[rows]]\n[[rows]]\n[[rows]]\n",
                    [](const TableReader& r) { r.Tables("rows", {}, 1, 2); }),
            "outer.inner.rows: must have 1 to 2 [[rows]] tables, got 3");
  EXPECT_EQ(Refusal("[rows]\n", [](const TableReader& r) { r.Tables("rows", {}); }),
            "outer.inner.rows: must be an array of tables [[rows]], got a table");
  EXPECT_TRUE(ParseToml("", kFile).empty());
  const toml::table none = ParseToml("", kFile);
  EXPECT_TRUE(TableReader(none, kFile, "", {"rows"}).Tables("rows", {}).empty());
}

TEST(TomlReader, UnknownKeysAreRefusedWhenTheTableIsOpened) {
  const toml::table table = ParseToml("mass = 1\nmas = 2\n", kFile);
  try {
    // Refused before anything is read: the typo is named, not the key it was meant to be.
    TableReader r(table, kFile, "body", {"mass", "pitch_inertia"});
    ADD_FAILURE() << "accepted an unknown key";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "body.mas");
    EXPECT_EQ(e.reason(), "unknown key (known: mass, pitch_inertia)");
  }
  EXPECT_EQ(
      Refusal("[[rows]]\nx = 1\ny = 2\n", [](const TableReader& r) { r.Tables("rows", {"x"}); }),
      "outer.inner.rows[1].y: unknown key (known: x)");
  // Keys that depend on a value: read it, then Allow the others.
  const toml::table road = ParseToml("type = \"ditch\"\nheight = 1\n", kFile);
  TableReader r(road, kFile, "");
  EXPECT_EQ(r.String("type"), "ditch");
  try {
    r.Allow({"type", "depth"});
    ADD_FAILURE() << "accepted an unknown key";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "height");
    EXPECT_EQ(e.reason(), "unknown key (known: type, depth)");
  }
}

TEST(TomlReader, ReadingAnUndeclaredKeyIsAProgrammingError) {
  const toml::table table = ParseToml("a = 1\n", kFile);
  const TableReader r(table, kFile, "", {"a"});
  EXPECT_THROW(r.Number("b"), std::logic_error);
}

TEST(TomlReader, SyntaxErrorsAndMissingFiles) {
  try {
    ParseToml("a = 1\nb = = 2\n", kFile);
    ADD_FAILURE() << "accepted bad TOML";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), kFile);
    EXPECT_THAT(e.key(), StartsWith("line 2, column "));
    EXPECT_THAT(e.reason(), StartsWith("TOML syntax error: "));
  }
  try {
    ReadInputFile("/nonexistent/input.toml", "suite");
    ADD_FAILURE() << "read a missing file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/input.toml");
    EXPECT_EQ(e.key(), "(file)");
    EXPECT_EQ(e.reason(), "the suite file does not exist");
  }
}

TEST(TomlReader, RangesDescribeThemselves) {
  EXPECT_EQ(NumberRange::Finite().Describe(), "");
  EXPECT_EQ(NumberRange::Positive().Describe(), "> 0");
  EXPECT_EQ(NumberRange::NonNegative().Describe(), ">= 0");
  EXPECT_EQ(NumberRange::AtLeast(1e-3).Describe(), ">= 0.001");
  EXPECT_EQ(NumberRange::NonNegative().Below(1.0).Describe(), "in [0, 1)");
  EXPECT_EQ(NumberRange::Finite().AtMost(0.1).Describe(), "<= 0.1");
  EXPECT_FALSE(NumberRange::Finite().Contains(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(NumberRange::Positive().Contains(0.0));
  EXPECT_TRUE(NumberRange::NonNegative().Contains(0.0));
  EXPECT_EQ(IntegerRange::Any().Describe(), "");
  EXPECT_EQ(IntegerRange::AtLeast(0).Describe(), ">= 0");
  EXPECT_EQ(IntegerRange::Between(1, 4).Describe(), "in [1, 4]");
}

}  // namespace
}  // namespace vsopt::model
