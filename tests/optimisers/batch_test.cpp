// Objective::EvaluateBatch and Harness::EvaluateBatch (docs/interface.md §9): the counts, the
// budget, the order of the history, and equality with one-by-one Evaluate whatever the batch
// size and the number of threads.
#include <gtest/gtest.h>

#include <cstring>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "harness_test_objective.hpp"
#include "optimisers/harness.hpp"

namespace vsopt::optimisers {
namespace {

using testing::TestObjective;

// The test objective with its own batch: it records the size of every batch call (the harness's
// chunks), and with `wrong_count` returns one evaluation too few.
class BatchingObjective final : public TestObjective {
 public:
  explicit BatchingObjective(Config config, bool wrong_count = false)
      : TestObjective(std::move(config)), wrong_count_(wrong_count) {}
  std::vector<std::size_t> chunk_sizes() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return chunk_sizes_;
  }

 protected:
  std::vector<Evaluation> DoEvaluateBatch(std::span<const std::vector<double>> xs) const override {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      chunk_sizes_.push_back(xs.size());
    }
    std::vector<Evaluation> results;
    for (const std::vector<double>& x : xs) results.push_back(DoEvaluate(x));
    if (wrong_count_) results.pop_back();
    return results;
  }

 private:
  bool wrong_count_;
  mutable std::mutex mutex_;
  mutable std::vector<std::size_t> chunk_sizes_;
};

Eigen::VectorXd X(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double d : v) x(i++) = d;
  return x;
}

// Designs of the 3-variable test objective, all distinct.
std::vector<Eigen::VectorXd> Designs(int count) {
  std::vector<Eigen::VectorXd> xs;
  for (int k = 0; k < count; ++k) xs.push_back(X({0.1 * k - 0.4, 0.3 - 0.05 * k, 0.02 * k * k}));
  return xs;
}

HarnessOptions Options(long budget = 0, int threads = 1) {
  HarnessOptions o;
  o.stopping.max_evaluations = budget;
  o.threads = threads;
  return o;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
// Bitwise, so that NaN (the criteria of a failed evaluation) equals NaN.
bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void ExpectSameValues(const PointValues& a, const PointValues& b) {
  EXPECT_TRUE(SameBits(a.f, b.f)) << a.f << " vs " << b.f;
  EXPECT_EQ(a.ok, b.ok);
  EXPECT_EQ(a.g, b.g);
  EXPECT_EQ(a.h, b.h);
  EXPECT_EQ(a.residuals, b.residuals);
  EXPECT_TRUE(SameBits(a.violation_without_bounds, b.violation_without_bounds));
}

void ExpectSameHistory(const Harness& a, const Harness& b) {
  ASSERT_EQ(a.history().rows.size(), b.history().rows.size());
  for (std::size_t k = 0; k < a.history().rows.size(); ++k) {
    const HistoryRow& ra = a.history().rows[k];
    const HistoryRow& rb = b.history().rows[k];
    EXPECT_EQ(ra.index, rb.index);
    EXPECT_EQ(ra.x, rb.x) << "row " << k;
    EXPECT_TRUE(SameBits(ra.f, rb.f)) << "row " << k;
    EXPECT_TRUE(SameBits(ra.constraint_violation, rb.constraint_violation)) << "row " << k;
    EXPECT_TRUE(SameBits(ra.criteria, rb.criteria)) << "row " << k;
    EXPECT_EQ(ra.kind, rb.kind);
    EXPECT_EQ(ra.ok, rb.ok);
    EXPECT_EQ(ra.failure_reason, rb.failure_reason);
  }
  EXPECT_EQ(a.n_evaluations(), b.n_evaluations());
  EXPECT_EQ(a.n_cache_hits(), b.n_cache_hits());
  EXPECT_EQ(a.n_failed_evaluations(), b.n_failed_evaluations());
  EXPECT_EQ(a.has_best(), b.has_best());
  if (a.has_best() && b.has_best()) {
    EXPECT_EQ(a.best().index, b.best().index);
  }
}

TEST(ObjectiveBatch, DefaultCallsDoEvaluateOnEachDesignInOrder) {
  TestObjective obj({.n = 2, .constraints = true});
  const std::vector<std::vector<double>> xs = {{0.1, 0.2}, {-0.3, 0.4}, {0.5, -0.6}};
  const std::vector<Evaluation> batch = obj.EvaluateBatch(xs);
  EXPECT_EQ(obj.seen(), xs);
  ASSERT_EQ(batch.size(), 3u);
  for (std::size_t k = 0; k < xs.size(); ++k) {
    // F is the closed form of the objective's value, independent of the batch.
    EXPECT_EQ(batch[k].value, TestObjective::F(xs[k]));
    EXPECT_EQ(batch[k].constraints, obj.Evaluate(xs[k]).constraints);
  }
  EXPECT_TRUE(obj.EvaluateBatch({}).empty());
}

TEST(ObjectiveBatch, ChecksTheSizes) {
  TestObjective obj({.n = 2});
  const std::vector<std::vector<double>> wrong_x = {{0.1, 0.2}, {0.3}};
  EXPECT_THROW(obj.EvaluateBatch(wrong_x), std::logic_error);
  EXPECT_EQ(obj.count(), 0) << "a wrong size is refused before any evaluation";
  BatchingObjective short_batch({.n = 2}, /*wrong_count=*/true);
  const std::vector<std::vector<double>> xs = {{0.1, 0.2}, {0.3, 0.4}};
  EXPECT_THROW(short_batch.EvaluateBatch(xs), std::logic_error);
}

TEST(HarnessBatch, EachNewDesignCountsOneAndCacheHitsNone) {
  TestObjective obj({.n = 3});
  Harness h(obj, Options());
  const std::vector<Eigen::VectorXd> d = Designs(4);
  h.Evaluate(d[1]);
  // d[1] is cached, d[2] repeated within the batch: 3 new designs of 5.
  const std::vector<PointValues> values = h.EvaluateBatch({d[0], d[1], d[2], d[2], d[3]});
  ASSERT_EQ(values.size(), 5u);
  EXPECT_EQ(obj.count(), 4);
  EXPECT_EQ(h.n_evaluations(), 4);
  EXPECT_EQ(h.n_cache_hits(), 2);
  ExpectSameValues(values[2], values[3]);
  // History rows in the order of xs, the cached and the repeated design left out.
  ASSERT_EQ(h.history().rows.size(), 4u);
  const std::vector<Eigen::VectorXd> order = {d[1], d[0], d[2], d[3]};
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::vector<double> x(order[k].data(), order[k].data() + order[k].size());
    EXPECT_EQ(h.history().rows[k].x, x) << "row " << k;
    EXPECT_EQ(h.history().rows[k].index, static_cast<long>(k));
  }
  EXPECT_TRUE(h.EvaluateBatch({}).empty());
}

TEST(HarnessBatch, EqualsOneByOneEvaluateForEveryBatchSizeAndThreadCount) {
  const TestObjective::Config config = {
      .n = 3, .constraints = true, .residuals = true, .concurrent = true, .fail_above = 0.35};
  const std::vector<Eigen::VectorXd> d = Designs(9);  // d[8] fails (x_0 = 0.4)
  TestObjective reference_objective(config);
  Harness reference(reference_objective, Options());
  std::vector<PointValues> one_by_one;
  for (const Eigen::VectorXd& x : d)
    one_by_one.push_back(reference.Evaluate(x, EvaluationKind::kLineSearch));
  ASSERT_FALSE(one_by_one.back().ok);

  for (int threads : {1, 2, 3, 8}) {
    for (std::size_t batch_size : {1u, 2u, 4u, 9u}) {
      BatchingObjective obj(config);
      Harness h(obj, Options(0, threads));
      std::vector<PointValues> values;
      for (std::size_t begin = 0; begin < d.size(); begin += batch_size) {
        const std::vector<Eigen::VectorXd> part(
            d.begin() + static_cast<long>(begin),
            d.begin() + static_cast<long>(std::min(d.size(), begin + batch_size)));
        for (PointValues& v : h.EvaluateBatch(part, EvaluationKind::kLineSearch)) {
          values.push_back(std::move(v));
        }
      }
      SCOPED_TRACE("threads " + std::to_string(threads) + ", batch " + std::to_string(batch_size));
      ASSERT_EQ(values.size(), d.size());
      for (std::size_t k = 0; k < d.size(); ++k) ExpectSameValues(values[k], one_by_one[k]);
      ExpectSameHistory(h, reference);
      // Each batch is split in at most `threads` contiguous chunks, each one batch call.
      std::size_t designs = 0;
      for (std::size_t size : obj.chunk_sizes()) {
        EXPECT_LE(size, (batch_size + static_cast<std::size_t>(threads) - 1) /
                                static_cast<std::size_t>(threads) +
                            1);
        designs += size;
      }
      EXPECT_EQ(designs, d.size());
      const std::size_t batches = (d.size() + batch_size - 1) / batch_size;
      EXPECT_LE(obj.chunk_sizes().size(), batches * static_cast<std::size_t>(threads));
    }
  }
}

TEST(HarnessBatch, ASerialObjectiveSeesTheWholeBatchInOneCall) {
  BatchingObjective obj({.n = 3});
  Harness h(obj, Options(0, 4));
  h.EvaluateBatch(Designs(6));
  EXPECT_EQ(obj.chunk_sizes(), std::vector<std::size_t>{6});
}

TEST(HarnessBatch, StrictBudgetEvaluatesUpToTheBudgetRecordsThemAndThrows) {
  TestObjective obj({.n = 3});
  Harness h(obj, Options(5));
  const std::vector<Eigen::VectorXd> d = Designs(8);
  h.Evaluate(d[0]);
  h.Evaluate(d[1]);
  // 3 evaluations left; d[1] is cached and free: d[2], d[1], d[3], d[4] are served, d[5] is not.
  try {
    h.EvaluateBatch({d[2], d[1], d[3], d[4], d[5], d[6]});
    FAIL() << "no BudgetExhausted";
  } catch (const TimeLimitReached&) {
    FAIL() << "not the time limit";
  } catch (const BudgetExhausted& e) {
    EXPECT_STREQ(e.what(), "budget of 5 evaluations: 5 more needed, 3 left");
  }
  EXPECT_EQ(obj.count(), 5);
  EXPECT_EQ(h.n_evaluations(), 5);
  EXPECT_EQ(h.n_cache_hits(), 1);
  EXPECT_EQ(h.budget_overshoot(), 0);
  ASSERT_EQ(h.history().rows.size(), 5u);
  const std::vector<double> last(d[4].data(), d[4].data() + d[4].size());
  EXPECT_EQ(h.history().rows.back().x, last);
  // Nothing left: the next batch evaluates nothing, but cached designs are still free.
  EXPECT_THROW(h.EvaluateBatch({d[6]}), BudgetExhausted);
  EXPECT_EQ(h.EvaluateBatch({d[0], d[4]}).size(), 2u);
  EXPECT_EQ(obj.count(), 5);
}

TEST(HarnessBatch, IterationBoundaryModeEvaluatesTheWholeBatchAndRecordsTheOvershoot) {
  TestObjective obj({.n = 3});
  Harness h(obj, Options(3));
  h.set_budget_mode(BudgetMode::kIterationBoundary);
  EXPECT_EQ(h.EvaluateBatch(Designs(5)).size(), 5u);
  EXPECT_EQ(obj.count(), 5);
  EXPECT_EQ(h.n_evaluations(), 5);
  EXPECT_EQ(h.budget_overshoot(), 2);
  EXPECT_EQ(h.StopReason(), Termination::kMaxEvaluations);
}

TEST(HarnessBatch, AbortPolicyRecordsTheWholeBatchThenThrows) {
  TestObjective obj({.n = 3, .fail_above = 0.0});
  HarnessOptions o = Options();
  o.failure_policy = FailurePolicy::kAbort;
  Harness h(obj, o);
  // x_0 = -0.4, -0.3, ..., 0.1, 0.2: the last two fail.
  try {
    h.EvaluateBatch(Designs(7));
    FAIL() << "no EvaluationAborted";
  } catch (const EvaluationAborted& e) {
    EXPECT_STREQ(e.what(), "diverged");
  }
  EXPECT_EQ(h.n_evaluations(), 7);
  EXPECT_EQ(h.n_failed_evaluations(), 2);
  EXPECT_FALSE(h.history().rows[5].ok);
}

TEST(HarnessBatch, ExceptionFromTheObjectiveLeavesTheHarnessAsItWas) {
  TestObjective obj({.n = 3, .concurrent = true, .throw_above = 0.0});
  Harness h(obj, Options(0, 2));
  h.Evaluate(Designs(1).front());
  EXPECT_THROW(h.EvaluateBatch(Designs(7)), std::runtime_error);
  EXPECT_EQ(h.n_evaluations(), 1);
  EXPECT_EQ(h.history().rows.size(), 1u);
  EXPECT_THROW(h.EvaluateBatch({X({1.0})}), std::logic_error);
}

}  // namespace
}  // namespace vsopt::optimisers
