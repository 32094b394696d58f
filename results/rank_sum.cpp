#include "results/rank_sum.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace vsopt::results {
namespace {

// Frequencies of U = 0..m n under H0 for samples of m and n values without ties: the
// coefficients of the Gaussian binomial coefficient [m + n choose m] in q, built as
// prod_{i=1..m} (1 - q^(n+i)) / (1 - q^i), each division exact.
std::vector<double> UFrequencies(std::size_t m, std::size_t n) {
  std::vector<double> c(m * n + 1, 0.0);
  c[0] = 1.0;
  for (std::size_t i = 1; i <= m; ++i) {
    // Times (1 - q^(n+i)): degree (i - 1) n + n + i, of which the quotient below needs the
    // coefficients up to i n only.
    const std::size_t up = n + i, degree = i * n;
    for (std::size_t k = std::min(degree, c.size() - 1); k >= up; --k) c[k] -= c[k - up];
    // Divided by (1 - q^i): b[k] = a[k] + b[k - i].
    for (std::size_t k = i; k <= degree; ++k) c[k] += c[k - i];
  }
  return c;
}

}  // namespace

RankSumResult RankSumGreater(std::span<const double> a, std::span<const double> b) {
  if (a.empty() || b.empty()) throw std::invalid_argument("RankSumGreater: an empty sample");
  const std::size_t m = a.size(), n = b.size(), total = m + n;
  std::vector<std::pair<double, bool>> all;  // value, from a
  for (double v : a) all.emplace_back(v, true);
  for (double v : b) all.emplace_back(v, false);
  for (const auto& [v, from_a] : all) {
    if (std::isnan(v)) throw std::invalid_argument("RankSumGreater: a NaN value");
  }
  std::sort(all.begin(), all.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  // Mid-ranks (1-based) and the tie term sum(t^3 - t).
  double rank_sum_a = 0.0, ties = 0.0;
  bool tied = false;
  for (std::size_t i = 0; i < total;) {
    std::size_t j = i;
    while (j + 1 < total && all[j + 1].first == all[i].first) ++j;
    const double t = static_cast<double>(j - i + 1);
    const double rank = (static_cast<double>(i + 1) + static_cast<double>(j + 1)) / 2.0;
    for (std::size_t k = i; k <= j; ++k) rank_sum_a += all[k].second ? rank : 0.0;
    if (t > 1) {
      tied = true;
      ties += t * t * t - t;
    }
    i = j + 1;
  }
  RankSumResult r;
  const double md = static_cast<double>(m), nd = static_cast<double>(n);
  r.u = rank_sum_a - md * (md + 1.0) / 2.0;
  r.exact = !tied && (m <= 8 || n <= 8);
  if (r.exact) {
    const std::vector<double> c = UFrequencies(std::min(m, n), std::max(m, n));
    const double all_ways = std::accumulate(c.begin(), c.end(), 0.0);
    const auto u = static_cast<std::size_t>(std::llround(r.u));
    r.p = std::accumulate(c.begin() + static_cast<std::ptrdiff_t>(u), c.end(), 0.0) / all_ways;
    return r;
  }
  const double td = static_cast<double>(total);
  const double variance = md * nd / 12.0 * ((td + 1.0) - ties / (td * (td - 1.0)));
  if (variance <= 0.0) {  // every value equal: no evidence either way
    r.p = 1.0;
    return r;
  }
  const double z = (r.u - md * nd / 2.0 - 0.5) / std::sqrt(variance);
  r.p = 0.5 * std::erfc(z / std::sqrt(2.0));
  return r;
}

std::vector<double> HolmAdjusted(std::span<const double> p) {
  const std::size_t m = p.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return p[x] < p[y]; });
  std::vector<double> out(m);
  double running = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - i) * p[order[i]]));
    out[order[i]] = running;
  }
  return out;
}

}  // namespace vsopt::results
