#include "optimisers/options.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <optional>

namespace vsopt::optimisers {
namespace {

enum class Scheme { kForward, kCentral };
constexpr EnumName<Scheme> kSchemeNames[] = {{Scheme::kForward, "forward"},
                                             {Scheme::kCentral, "central"}};

struct DemoOptions {
  double delta = 1.0;
  int restarts = 3;
  long seed_offset = 0;
  bool verbose = false;
  std::string mode = "fast";
  Scheme scheme = Scheme::kForward;
  double fraction = 0.5;
};

const OptionTable<DemoOptions>& Table() {
  static const auto table =
      OptionTable<DemoOptions>("demo")
          .Add("delta", &DemoOptions::delta, "m, maximum step", Range::Positive())
          .Add("restarts", &DemoOptions::restarts, "number of restarts", Range::AtLeast(0))
          .Add("seed_offset", &DemoOptions::seed_offset, "added to the seed")
          .Add("verbose", &DemoOptions::verbose, "print progress")
          .Add("mode", &DemoOptions::mode, "speed", {"fast", "slow"})
          .AddEnum("scheme", &DemoOptions::scheme, "finite differences", kSchemeNames)
          .Add("fraction", &DemoOptions::fraction, "share", Range{0.0, 1.0, false, true});
  return table;
}

std::string ErrorOf(DemoOptions& o, std::string_view key, std::string_view value) {
  try {
    Table().Set(o, key, value);
  } catch (const OptionError& e) {
    return e.what();
  }
  return "";
}

TEST(OptionTable, SetsEveryKindAndReadsBack) {
  DemoOptions o;
  Table().Set(o, "delta", "0.25");
  Table().Set(o, "restarts", "7");
  Table().Set(o, "seed_offset", "-12");
  Table().Set(o, "verbose", "true");
  Table().Set(o, "mode", "slow");
  Table().Set(o, "scheme", "central");
  EXPECT_EQ(o.delta, 0.25);
  EXPECT_EQ(o.restarts, 7);
  EXPECT_EQ(o.seed_offset, -12);
  EXPECT_TRUE(o.verbose);
  EXPECT_EQ(o.mode, "slow");
  EXPECT_EQ(o.scheme, Scheme::kCentral);
  EXPECT_EQ(Table().Get(o, "delta"), "0.25");
  EXPECT_EQ(Table().Get(o, "scheme"), "central");
  EXPECT_EQ(Table().Get(o, "verbose"), "true");
}

TEST(OptionTable, DoubleRoundTripsExactly) {
  DemoOptions o;
  o.delta = 0.1 + 0.2;  // not representable in few digits
  DemoOptions p;
  Table().Set(p, "delta", Table().Get(o, "delta"));
  EXPECT_EQ(p.delta, o.delta);
}

TEST(OptionTable, ListsDefaultsWithHelpInOrder) {
  const DemoOptions o;
  const std::vector<OptionInfo> list = Table().List(o);
  ASSERT_EQ(list.size(), 7u);
  EXPECT_EQ(list[0].key, "delta");
  EXPECT_EQ(list[0].value, "1");
  EXPECT_EQ(list[0].type, "number");
  EXPECT_EQ(list[0].help, "m, maximum step");
  EXPECT_EQ(list[0].valid, "> 0");
  EXPECT_EQ(HelpWithValid(list[0]), "m, maximum step (> 0)");
  EXPECT_EQ(list[1].type, "integer");
  EXPECT_EQ(list[1].valid, ">= 0");
  EXPECT_EQ(list[2].valid, "");
  EXPECT_EQ(HelpWithValid(list[2]), "added to the seed");
  EXPECT_EQ(list[3].type, "boolean");
  EXPECT_EQ(list[4].type, "text");
  EXPECT_EQ(list[4].valid, "fast, slow");
  EXPECT_EQ(list[5].value, "forward");
  EXPECT_EQ(list[5].valid, "forward, central");
  EXPECT_EQ(list[6].valid, "in [0, 1)");
}

TEST(OptionTable, ValidationMessagesNameOptimiserKeyAndReason) {
  DemoOptions o;
  EXPECT_EQ(ErrorOf(o, "delta", "-1"), "demo: delta: must be > 0, got -1");
  EXPECT_EQ(ErrorOf(o, "delta", "0"), "demo: delta: must be > 0, got 0");
  EXPECT_EQ(ErrorOf(o, "delta", "abc"), "demo: delta: not a number: 'abc'");
  EXPECT_EQ(ErrorOf(o, "delta", "1.5x"), "demo: delta: not a number: '1.5x'");
  EXPECT_EQ(ErrorOf(o, "delta", "nan"), "demo: delta: not a number: 'nan'");
  EXPECT_EQ(ErrorOf(o, "restarts", "2.5"), "demo: restarts: not an integer: '2.5'");
  EXPECT_EQ(ErrorOf(o, "restarts", "-1"), "demo: restarts: must be >= 0, got -1");
  EXPECT_EQ(ErrorOf(o, "restarts", "99999999999"), "demo: restarts: out of range: 99999999999");
  EXPECT_EQ(ErrorOf(o, "verbose", "maybe"), "demo: verbose: not a boolean (true/false): 'maybe'");
  EXPECT_EQ(ErrorOf(o, "mode", "medium"), "demo: mode: must be one of fast, slow, got 'medium'");
  EXPECT_EQ(ErrorOf(o, "scheme", "backward"),
            "demo: scheme: must be one of forward, central, got 'backward'");
  EXPECT_EQ(ErrorOf(o, "fraction", "1"), "demo: fraction: must be in [0, 1), got 1");
  EXPECT_EQ(ErrorOf(o, "nope", "1"),
            "demo: nope: unknown option (known: delta, restarts, seed_offset, verbose, mode, "
            "scheme, fraction)");
  // A rejected value leaves the options as they were.
  const DemoOptions defaults;
  EXPECT_EQ(o.delta, defaults.delta);
  EXPECT_EQ(o.restarts, defaults.restarts);
  EXPECT_EQ(o.mode, defaults.mode);
}

TEST(OptionTable, AcceptsWhitespaceAndPlusSign) {
  DemoOptions o;
  Table().Set(o, "delta", " +2e-3 ");
  EXPECT_EQ(o.delta, 2e-3);
  Table().Set(o, "verbose", "on");
  EXPECT_TRUE(o.verbose);
}

TEST(OptionTable, DuplicateKeyIsAProgrammingError) {
  OptionTable<DemoOptions> t("demo");
  t.Add("delta", &DemoOptions::delta, "x");
  EXPECT_THROW(t.Add("delta", &DemoOptions::fraction, "y"), std::logic_error);
}

// Every listed value reads back to the same value: List, Set of each, List again.
TEST(OptionTable, ListedValuesRoundTrip) {
  DemoOptions o;
  o.delta = 0.1 + 0.2;
  o.scheme = Scheme::kCentral;
  o.mode = "slow";
  const std::vector<OptionInfo> before = Table().List(o);
  DemoOptions p;
  for (const OptionInfo& i : before) Table().Set(p, i.key, i.value);
  const std::vector<OptionInfo> after = Table().List(p);
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t k = 0; k < before.size(); ++k) EXPECT_EQ(after[k].value, before[k].value);
  EXPECT_EQ(p.delta, o.delta);
}

// Nested structs under a key prefix, an option that may be unset, a rule between options, and the
// check of a whole struct, all worded "<owner>: <key>: <reason>".
struct Inner {
  double low = 1.0;
  double high = 2.0;
};
struct Outer {
  Inner inner;
  std::optional<double> tolerance;
  OptionTable<Outer>::Settings extra;
};

const OptionTable<Inner>& InnerTable() {
  static const auto table =
      OptionTable<Inner>("inner")
          .Add("low", &Inner::low, "lower value", Range::Positive())
          .Add("high", &Inner::high, "upper value", Range::Positive())
          .Require(
              "high", [](const Inner& i) { return i.low <= i.high; }, "needs low <= high");
  return table;
}

const OptionTable<Outer>& OuterTable() {
  static const auto table =
      OptionTable<Outer>("outer")
          .Add("tolerance", &Outer::tolerance, "tolerance (default: the shared one)",
               Range::NonNegative(), "stopping")
          .Include("sub.", &Outer::inner, InnerTable())
          .PassThrough(&Outer::extra, "text", "passed on",
                       [](std::string_view key, std::string_view value) {
                         if (!key.starts_with("x_"))
                           throw BadOptionValue("unknown option (not an x_ one)");
                         if (value.empty()) throw BadOptionValue("needs a value");
                       });
  return table;
}

std::string OuterError(Outer& o, std::string_view key, std::string_view value) {
  try {
    OuterTable().Set(o, key, value);
  } catch (const OptionError& e) {
    EXPECT_EQ(e.owner(), "outer");
    EXPECT_EQ(e.key(), key);
    return e.what();
  }
  return "";
}

TEST(OptionTable, NestedUnsetRulesAndPassThrough) {
  Outer o;
  EXPECT_EQ(OuterTable().Get(o, "tolerance"), "stopping");
  OuterTable().Set(o, "tolerance", "1e-3");
  EXPECT_EQ(o.tolerance, 1e-3);
  OuterTable().Set(o, "tolerance", "stopping");
  EXPECT_FALSE(o.tolerance.has_value());
  OuterTable().Set(o, "sub.low", "1.5");
  EXPECT_EQ(o.inner.low, 1.5);
  EXPECT_EQ(OuterError(o, "sub.low", "3"), "outer: sub.low: needs low <= high, got 3");
  EXPECT_EQ(o.inner.low, 1.5);  // unchanged
  EXPECT_EQ(OuterError(o, "sub.high", "-1"), "outer: sub.high: must be > 0, got -1");
  EXPECT_EQ(OuterError(o, "tolerance", "-1"), "outer: tolerance: must be >= 0, got -1");
  OuterTable().Set(o, "x_speed", "fast");
  OuterTable().Set(o, "x_speed", "slow");
  EXPECT_EQ(OuterError(o, "y", "1"), "outer: y: unknown option (not an x_ one)");
  const std::vector<OptionInfo> list = OuterTable().List(o);
  ASSERT_EQ(list.size(), 4u);
  EXPECT_EQ(list[0].valid, ">= 0, or stopping");
  EXPECT_EQ(list[1].key, "sub.low");
  EXPECT_EQ(list[3].key, "x_speed");
  EXPECT_EQ(list[3].value, "slow");

  EXPECT_FALSE(OuterTable().Check(o).has_value());
  o.inner.high = 0.5;
  EXPECT_EQ(OuterTable().Check(o), "outer: sub.high: needs low <= high");
  o.inner.high = -0.5;
  EXPECT_EQ(OuterTable().Check(o), "outer: sub.high: must be > 0, got -0.5");
}

TEST(Range, Describe) {
  EXPECT_EQ(Range::Positive().Describe(), "> 0");
  EXPECT_EQ(Range::Closed(0, 1).Describe(), "in [0, 1]");
  EXPECT_EQ(Range::Open(0, 1).Describe(), "in (0, 1)");
  EXPECT_EQ(Range::AtMost(5).Describe(), "<= 5");
  EXPECT_TRUE(Range::Any().Contains(1e300));
  EXPECT_FALSE(Range::Closed(0, 1).Contains(1.0000001));
  EXPECT_EQ(Range::NonNegative().AndFinite().Describe(), "finite, >= 0");
  EXPECT_EQ(Range::Finite().Describe(), "finite");
  EXPECT_FALSE(Range::NonNegative().AndFinite().Contains(std::numeric_limits<double>::infinity()));
  EXPECT_TRUE(Range::NonNegative().Contains(std::numeric_limits<double>::infinity()));
}

}  // namespace
}  // namespace vsopt::optimisers
