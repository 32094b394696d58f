#pragma once
// The front of a multi-objective run (docs/interface.md §11): the non-dominated feasible points
// of its history and their hypervolume (pagmo2's pagmo::hypervolume) against a reference point.
#include <limits>
#include <span>
#include <vector>

#include "optimisers/harness.hpp"

namespace vsopt::optimisers {

struct Front {
  std::vector<std::vector<double>> f;  // [point][objective], sorted by the first objective
  std::vector<std::vector<double>> x;  // [point][variable]
  std::vector<long> rows;              // the history row of each point
  // Of the points that dominate the reference point (each objective strictly below it); the
  // others add nothing.
  double hypervolume = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> reference_point;

  bool empty() const { return f.empty(); }
};

// The points of `f` that no other point dominates (no better in every objective and better in
// one), duplicates once, in lexicographic order: the indices into f.
std::vector<std::size_t> NonDominated(std::span<const std::vector<double>> f);
// The hypervolume dominated by `points` up to `reference` (minimisation), by pagmo2's exact
// algorithms; points not strictly below the reference in every objective are left out.
double Hypervolume(std::span<const std::vector<double>> points, std::span<const double> reference);

// The front of a history: its successful rows with a violation (bounds included) within
// `feasibility_tolerance`, non-dominated in HistoryRow::objectives; the hypervolume against
// `reference` (empty: the objectives of the row at x_initial, else the front's nadir).
Front FrontOf(const History& history, double feasibility_tolerance, std::vector<double> reference,
              std::span<const double> x_initial);

}  // namespace vsopt::optimisers
