#include "optimisers/front.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "optimisers/family_plugins.hpp"

namespace vsopt::optimisers {
namespace {

// a dominates b: no worse in every objective, better in one.
bool Dominates(const std::vector<double>& a, const std::vector<double>& b) {
  bool better = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] > b[i]) return false;
    better = better || a[i] < b[i];
  }
  return better;
}

}  // namespace

std::vector<std::size_t> NonDominated(std::span<const std::vector<double>> f) {
  std::vector<std::size_t> order(f.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  // Lexicographic order (ties by index, so that the first of equal points is kept): a point can be
  // dominated only by one before it, and a dominated dominator's own dominator is kept before it,
  // so comparing with the kept points is enough.
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return f[a] < f[b]; });
  std::vector<std::size_t> kept;
  for (const std::size_t i : order) {
    const bool out = std::any_of(kept.begin(), kept.end(), [&](std::size_t k) {
      return f[k] == f[i] || Dominates(f[k], f[i]);
    });
    if (!out) kept.push_back(i);
  }
  return kept;
}

double Hypervolume(std::span<const std::vector<double>> points, std::span<const double> reference) {
  std::vector<std::vector<double>> inside;
  for (const std::vector<double>& p : points) {
    if (p.size() != reference.size()) {
      throw std::logic_error("Hypervolume: a point of " + std::to_string(p.size()) +
                             " objectives for a reference of " + std::to_string(reference.size()));
    }
    bool below = true;
    for (std::size_t i = 0; i < p.size(); ++i) below = below && p[i] < reference[i];
    if (below) inside.push_back(p);
  }
  if (inside.empty()) return 0.0;
  return Plugin(Family::kPagmo).hypervolume(inside, reference);
}

Front FrontOf(const History& history, double feasibility_tolerance, std::vector<double> reference,
              std::span<const double> x_initial) {
  Front front;
  std::vector<std::vector<double>> f;
  std::vector<long> rows;
  for (const HistoryRow& r : history.rows) {
    if (reference.empty() && !r.objectives.empty() && r.ok &&
        std::equal(r.x.begin(), r.x.end(), x_initial.begin(), x_initial.end())) {
      reference = r.objectives;  // the initial design's objectives
    }
    if (!r.ok || r.objectives.empty() || r.constraint_violation > feasibility_tolerance) continue;
    f.push_back(r.objectives);
    rows.push_back(r.index);
  }
  for (const std::size_t i : NonDominated(f)) {
    front.f.push_back(f[i]);
    front.rows.push_back(rows[i]);
    front.x.push_back(history.rows[static_cast<std::size_t>(rows[i])].x);
  }
  if (reference.empty() && !front.empty()) {
    reference = front.f.front();  // the nadir: the largest value of each objective
    for (const std::vector<double>& p : front.f) {
      for (std::size_t j = 0; j < p.size(); ++j) reference[j] = std::max(reference[j], p[j]);
    }
  }
  front.reference_point = reference;
  front.hypervolume = reference.empty() ? 0.0 : Hypervolume(front.f, reference);
  return front;
}

}  // namespace vsopt::optimisers
