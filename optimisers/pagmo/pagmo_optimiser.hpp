#pragma once
// pagmo2 2.18 (F. Biscani and D. Izzo, "A parallel global multiobjective framework for
// optimization: pagmo", JOSS 5(53), 2338, 2020; https://github.com/esa/pagmo2) behind the common
// Optimiser interface: `pagmo:<name>` with pagmo's own algorithm names (docs/interface.md §12).
// The pagmo headers stay in pagmo_optimiser.cpp (they are heavy); notes on how the adapter runs
// pagmo (generations, budget, constraints, batches) are in README.md beside this file.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "optimisers/optimiser.hpp"

namespace vsopt::optimisers {

// Every option of every pagmo method; each method's table binds only the keys it has. Defaults
// are pagmo's, except where a comment says why.
struct PagmoOptions {
  // Common.
  int population = 0;    // 0: the method's default (PagmoOptimiser::DefaultPopulation)
  long generations = 0;  // 0: until the budget (or the shared max_iterations)
  double ftol = 1e-6;    // stop when the population's f spread is below (generational methods)
  double xtol = 1e-6;    // stop when every variable's spread in the population is below
  // "refuse", "native" (gaco, ihs, compass_search), "death_penalty", "kuri" (pagmo::unconstrain),
  // "self_adaptive" (pagmo::cstrs_self_adaptive around a population method).
  std::string constraints;
  // cmaes, xnes (-1: pagmo's formula from the dimension).
  double cc = -1.0, cs = -1.0, c1 = -1.0, cmu = -1.0, sigma0 = 0.5;
  double eta_mu = -1.0, eta_sigma = -1.0, eta_b = -1.0;
  // Not pagmo's default (false): without it CMA-ES and xNES evaluate outside the bounds.
  bool force_bounds = true;
  // de, sade, de1220, pso, pso_gen.
  double f_weight = 0.8, crossover = 0.9;
  int variant = 2, variant_adptv = 1;
  double omega = 0.7298, eta1 = 2.05, eta2 = 2.05, max_vel = 0.5;
  int neighb_type = 2, neighb_param = 4;
  // sga.
  double cr = 0.9, eta_c = 1.0, m = 0.02, param_m = 1.0;
  int param_s = 2;
  std::string sga_crossover = "exponential", sga_mutation = "polynomial",
              sga_selection = "tournament";
  // gaco (ker 0: the population size, at most 63, pagmo's default).
  int ker = 0;
  double q = 1.0, oracle = 0.0, acc = 0.01, focus = 0.0;
  int threshold = 1, n_gen_mark = 7;
  // bee_colony.
  int limit = 20;
  // simulated_annealing (bin_size 0: from the budget).
  double ts = 10.0, tf = 0.1, start_range = 1.0;
  int n_t_adj = 10, n_range_adj = 1, bin_size = 0;
  // ihs.
  double phmcr = 0.85, ppar_min = 0.35, ppar_max = 0.99, bw_min = 1e-5, bw_max = 1.0;
  // compass_search (its start_range is cs_start_range; max_fevals 0: the budget).
  double cs_start_range = 0.1, stop_range = 0.01, reduction_coeff = 0.5;
  long max_fevals = 0;
  // nsga2 (cr, eta_c, m, eta_m).
  double nsga2_cr = 0.95, nsga2_eta_c = 10.0, nsga2_m = 0.01, nsga2_eta_m = 50.0;
  // moead (weight_generation "low_discrepancy" is pagmo's "low discrepancy").
  std::string weight_generation = "grid", decomposition = "tchebycheff";
  int neighbours = 20, moead_limit = 2;
  double moead_cr = 1.0, moead_f = 0.5, moead_eta_m = 20.0, realb = 0.9;
  bool preserve_diversity = true;
  // nspso (diversity_mechanism with underscores for pagmo's spaces); maco shares gaco's ker, q,
  // threshold, n_gen_mark and focus.
  double nspso_omega = 0.6, c1_nspso = 2.0, c2_nspso = 2.0, chi = 1.0, v_coeff = 0.5;
  int leader_selection_range = 60;
  std::string diversity_mechanism = "crowding_distance";
};

class PagmoOptimiser final : public Optimiser {
 public:
  // `algorithm` without the prefix ("cmaes"); OptionError for one not adapted, listing the known.
  explicit PagmoOptimiser(std::string_view algorithm);

  std::string name() const override { return "pagmo:" + algorithm_; }
  std::string description() const override;
  Capabilities capabilities() const override;
  void SetOption(std::string_view key, std::string_view value) override;
  std::vector<OptionInfo> Options() const override;

  // pagmo's own count of fitness calls in the last run (pagmo::problem::get_fevals of the
  // population's problem), for the tests that check the harness against it; -1 before a run.
  long pagmo_fevals() const { return pagmo_fevals_; }
  // The population for a problem of `dimension` variables and `n_objectives` objectives.
  int DefaultPopulation(int dimension, int n_objectives = 1) const;
  // The seeds pagmo gets from a run's seed: the first population's sampler and the algorithm's
  // (the tests repeat a run in plain pagmo with them).
  static unsigned PopulationSeed(std::uint64_t seed);
  static unsigned AlgorithmSeed(std::uint64_t seed);

 protected:
  std::optional<std::string> DoRefusal(const Harness& harness) const override;
  Outcome DoMinimise(Harness& harness, std::uint64_t seed) override;

 private:
  std::string algorithm_;
  PagmoOptions options_;
  long pagmo_fevals_ = -1;
};

// Every pagmo:... name, prefix included, in listing order.
std::vector<std::string> PagmoOptimiserNames();

}  // namespace vsopt::optimisers
