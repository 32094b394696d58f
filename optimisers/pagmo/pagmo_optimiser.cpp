#include "optimisers/pagmo/pagmo_optimiser.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/bee_colony.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/compass_search.hpp>
#include <pagmo/algorithms/cstrs_self_adaptive.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/de1220.hpp>
#include <pagmo/algorithms/gaco.hpp>
#include <pagmo/algorithms/ihs.hpp>
#include <pagmo/algorithms/maco.hpp>
#include <pagmo/algorithms/moead.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/algorithms/nspso.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/algorithms/simulated_annealing.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/problems/unconstrain.hpp>
#include <stdexcept>

#include "optimisers/adapter_support.hpp"
#include "optimisers/options.hpp"

namespace vsopt::optimisers {
namespace {

// The harness as a pagmo user-defined problem: every fitness call is one harness evaluation
// (counted, logged, budgeted there). pagmo's fitness vector is [f, equalities, inequalities] (f:
// every objective of a multi-objective problem), an inequality feasible when <= 0: the harness's
// convention. pagmo copies problems freely, so the
// harness is held by pointer (default-constructible, as pagmo requires of a problem).
class HarnessProblem {
 public:
  HarnessProblem() = default;
  explicit HarnessProblem(Harness* harness) : harness_(harness) {}

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    const Eigen::Map<const Eigen::VectorXd> xv(x.data(), static_cast<Eigen::Index>(x.size()));
    return ToFitness(harness_->Evaluate(xv, EvaluationKind::kValue));
  }
  // A population at once (pagmo's member_bfe and our first population call it): `dvs` holds the
  // points one after another, evaluated as one Harness::EvaluateBatch (the harness's threads,
  // the objective's own batches; docs/interface.md §9). The history is the one-by-one history.
  pagmo::vector_double batch_fitness(const pagmo::vector_double& dvs) const {
    const auto n = static_cast<std::size_t>(harness_->dimension());
    std::vector<Eigen::VectorXd> xs;
    xs.reserve(n > 0 ? dvs.size() / n : 0);
    for (std::size_t k = 0; k + n <= dvs.size(); k += n) {
      xs.push_back(Eigen::Map<const Eigen::VectorXd>(dvs.data() + k, static_cast<Eigen::Index>(n)));
    }
    pagmo::vector_double out;
    for (const PointValues& v : harness_->EvaluateBatch(xs, EvaluationKind::kValue)) {
      const pagmo::vector_double f = ToFitness(v);
      out.insert(out.end(), f.begin(), f.end());
    }
    return out;
  }
  bool has_batch_fitness() const { return true; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    const Eigen::VectorXd& lo = harness_->lower();
    const Eigen::VectorXd& up = harness_->upper();
    return {{lo.data(), lo.data() + lo.size()}, {up.data(), up.data() + up.size()}};
  }
  pagmo::vector_double::size_type get_nec() const {
    return static_cast<pagmo::vector_double::size_type>(harness_->n_equality());
  }
  pagmo::vector_double::size_type get_nic() const {
    return static_cast<pagmo::vector_double::size_type>(harness_->n_inequality());
  }
  pagmo::vector_double::size_type get_nobj() const {
    const Objective& o = harness_->objective();
    return o.multi_objective() ? o.objective_names().size() : 1u;
  }
  std::string get_name() const { return harness_->objective().name(); }
  // The harness is not thread-safe (it parallelises inside EvaluateBatch itself).
  pagmo::thread_safety get_thread_safety() const { return pagmo::thread_safety::none; }

 private:
  static pagmo::vector_double ToFitness(const PointValues& v) {
    pagmo::vector_double f;
    f.reserve(static_cast<std::size_t>(1 + v.objectives.size() + v.h.size() + v.g.size()));
    if (v.objectives.size() > 0) {
      f.insert(f.end(), v.objectives.data(), v.objectives.data() + v.objectives.size());
    } else {
      f.push_back(v.f);
    }
    f.insert(f.end(), v.h.data(), v.h.data() + v.h.size());
    f.insert(f.end(), v.g.data(), v.g.data() + v.g.size());
    return f;
  }
  Harness* harness_ = nullptr;
};

// How a method is run. kGenerational: one evolve per generation (state kept with pagmo's
// `memory` where it has one), the harness in kIterationBoundary mode: the run stops at the first
// generation boundary at or past the budget, the overshoot (less than one generation) recorded.
// (cmaes, xnes, de, sade, de1220, sga and gaco run so give the same result as one evolve of as
// many generations.) kWholeRun: the method's state does not survive between evolve calls (the
// personal bests of pso and pso_gen, bee_colony's trial counters, the cooling schedule of
// simulated_annealing, ihs's parameter schedule, compass search's range; nsga2's pairing
// permutations and moead's ideal point, which restart from the population at each call), so it
// runs once, long enough for the budget, the harness in kStrict mode: stopped exactly at the
// budget. The multi-objective methods run so (the same run as one plain pagmo evolve, tested).
enum class Kind { kGenerational, kWholeRun };

struct Algorithm {
  std::string_view name;
  Kind kind;
  bool multi_objective;     // takes two or more objectives, and only those (nsga2, ...)
  bool native_constraints;  // pagmo's own constraint handling (gaco, ihs, compass_search)
  bool stochastic;
  int min_population;
  std::string_view description;
};

// clang-format off
constexpr Algorithm kAlgorithms[] = {
  {"cmaes", Kind::kGenerational, false, false, true, 5,
   "Hansen's covariance matrix adaptation evolution strategy (CMA-ES)"},
  {"xnes", Kind::kGenerational, false, false, true, 5,
   "Glasmachers et al.'s exponential natural evolution strategy (xNES)"},
  {"de", Kind::kGenerational, false, false, true, 7, "Storn and Price's differential evolution"},
  {"sade", Kind::kGenerational, false, false, true, 7,
   "self-adaptive differential evolution (jDE / iDE adaptation of F and CR)"},
  {"de1220", Kind::kGenerational, false, false, true, 7,
   "self-adaptive DE choosing among 18 mutation variants (pagmo's de1220)"},
  {"pso", Kind::kWholeRun, false, false, true, 1, "Kennedy and Eberhart's particle swarm optimisation"},
  {"pso_gen", Kind::kWholeRun, false, false, true, 1,
   "particle swarm, generational (the swarm moves as a batch)"},
  {"sga", Kind::kGenerational, false, false, true, 2,
   "simple genetic algorithm (crossover, mutation, selection)"},
  {"gaco", Kind::kGenerational, false, true, true, 1,
   "Schlueter's extended ant colony optimisation, constraints by its oracle penalty"},
  {"bee_colony", Kind::kWholeRun, false, false, true, 2,
   "Karaboga and Basturk's artificial bee colony"},
  {"simulated_annealing", Kind::kWholeRun, false, false, true, 1,
   "Corana et al.'s simulated annealing with adaptive steps, from the start point"},
  {"ihs", Kind::kWholeRun, false, true, true, 1,
   "Mahdavi et al.'s improved harmony search, constraints natively"},
  {"compass_search", Kind::kWholeRun, false, true, false, 1,
   "compass (pattern) search from the start point, constraints natively, deterministic"},
  {"nsga2", Kind::kWholeRun, true, false, true, 8,
   "Deb et al.'s non-dominated sorting genetic algorithm (NSGA-II), multi-objective"},
  {"moead", Kind::kWholeRun, true, false, true, 2,
   "Li and Zhang's evolutionary algorithm by decomposition (MOEA/D-DE), multi-objective"},
  {"nspso", Kind::kWholeRun, true, false, true, 2,
   "non-dominated sorting particle swarm (NSPSO), multi-objective"},
  {"maco", Kind::kWholeRun, true, false, true, 1,
   "hypervolume-based extended ant colony optimisation (MHACO), multi-objective"},
};
// clang-format on

const Algorithm* Find(std::string_view name) {
  for (const Algorithm& a : kAlgorithms) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

std::string KnownNames() {
  std::string s;
  for (const Algorithm& a : kAlgorithms) s += (s.empty() ? "" : ", ") + std::string(a.name);
  return s;
}

std::vector<std::string> ConstraintChoices(const Algorithm& a) {
  // kuri and cstrs_self_adaptive rank by one objective; the death penalty works with several.
  if (a.multi_objective) return {"refuse", "death_penalty"};
  std::vector<std::string> c = {a.native_constraints ? "native" : "refuse", "death_penalty",
                                "kuri"};
  if (a.kind == Kind::kGenerational) c.push_back("self_adaptive");
  return c;
}

using Table = OptionTable<PagmoOptions>;
using O = PagmoOptions;

Table MakeTable(const Algorithm& a) {
  const std::string name = "pagmo:" + std::string(a.name);
  Table t(name);
  t.Add("population", &O::population, "population size (0: the method's default)",
        Range::AtLeast(0));
  if (a.name == "compass_search") {
    t.Add("max_fevals", &O::max_fevals, "evaluations (0: the budget)", Range::AtLeast(0));
  } else if (a.name == "simulated_annealing") {
    t.Add("bin_size", &O::bin_size,
          "steps per variable between range adjustments (0: sized to the budget)",
          Range::AtLeast(0));
  } else {
    t.Add("generations", &O::generations, "generations (0: until the budget)", Range::AtLeast(0));
  }
  if (a.kind == Kind::kGenerational) {
    t.Add("ftol", &O::ftol, "stop when the population's f spread (max - min) is below",
          Range::NonNegative());
    t.Add("xtol", &O::xtol,
          "stop when every variable's spread in the population is below, units of x",
          Range::NonNegative());
  }
  t.Add("constraints", &O::constraints,
        "how constraints are handled: natively, refused, or by pagmo's unconstrain "
        "(death_penalty, kuri) or cstrs_self_adaptive",
        ConstraintChoices(a));
  const std::string_view n = a.name;
  if (n == "cmaes") {
    t.Add("cc", &O::cc, "backward time horizon of the evolution path (-1: pagmo's formula)");
    t.Add("cs", &O::cs, "makes partly up for the small variance loss (-1: pagmo's formula)");
    t.Add("c1", &O::c1, "learning rate of the rank-one update (-1: pagmo's formula)");
    t.Add("cmu", &O::cmu, "learning rate of the rank-mu update (-1: pagmo's formula)");
    t.Add("sigma0", &O::sigma0, "initial step, a fraction of the bounds' width", Range::Positive());
  }
  if (n == "xnes") {
    t.Add("eta_mu", &O::eta_mu, "learning rate of the mean (-1: pagmo's formula)");
    t.Add("eta_sigma", &O::eta_sigma, "learning rate of the step (-1: pagmo's formula)");
    t.Add("eta_b", &O::eta_b, "learning rate of the covariance (-1: pagmo's formula)");
    t.Add("sigma0", &O::sigma0, "initial step, a fraction of the bounds' width", Range::Positive());
  }
  if (n == "cmaes" || n == "xnes") {
    t.Add("force_bounds", &O::force_bounds, "never evaluate outside the bounds");
  }
  if (n == "de") {
    t.Add("F", &O::f_weight, "weight of the difference vector", Range::Closed(0.0, 2.0));
    t.Add("CR", &O::crossover, "crossover probability", Range::Closed(0.0, 1.0));
    t.Add("variant", &O::variant, "mutation variant (pagmo's numbering)", Range::Closed(1, 10));
  }
  if (n == "sade") {
    t.Add("variant", &O::variant, "mutation variant (pagmo's numbering)", Range::Closed(1, 18));
  }
  if (n == "sade" || n == "de1220") {
    t.Add("variant_adptv", &O::variant_adptv, "adaptation: 1 jDE, 2 iDE", Range::Closed(1, 2));
  }
  if (n == "pso" || n == "pso_gen") {
    t.Add("omega", &O::omega, "inertia weight (or constriction factor)", Range::Closed(0.0, 1.0));
    t.Add("eta1", &O::eta1, "social component", Range::Closed(0.0, 4.0));
    t.Add("eta2", &O::eta2, "cognitive component", Range::Closed(0.0, 4.0));
    t.Add("max_vel", &O::max_vel, "largest velocity, a fraction of the bounds' width",
          Range::Closed(0.0, 1.0));
    t.Add("variant", &O::variant, "velocity update variant (pagmo's numbering)",
          Range::Closed(1, 6));
    t.Add("neighb_type", &O::neighb_type, "1 gbest, 2 lbest, 3 Von Neumann, 4 adaptive random",
          Range::Closed(1, 4));
    t.Add("neighb_param", &O::neighb_param, "neighbourhood size", Range::AtLeast(1));
  }
  if (n == "sga") {
    t.Add("cr", &O::cr, "crossover probability", Range::Closed(0.0, 1.0));
    t.Add("eta_c", &O::eta_c, "distribution index of sbx crossover", Range::Closed(1.0, 100.0));
    t.Add("m", &O::m, "mutation probability", Range::Closed(0.0, 1.0));
    t.Add("param_m", &O::param_m, "mutation parameter", Range::Closed(0.0, 100.0));
    t.Add("param_s", &O::param_s, "selection parameter (tournament size or truncation)",
          Range::AtLeast(1));
    t.Add("crossover", &O::sga_crossover, "crossover",
          {"exponential", "binomial", "single", "sbx"});
    t.Add("mutation", &O::sga_mutation, "mutation", {"polynomial", "gaussian", "uniform"});
    t.Add("selection", &O::sga_selection, "selection", {"tournament", "truncated"});
  }
  if (n == "gaco" || n == "maco") {
    t.Add("ker", &O::ker, "solutions kept in the archive (0: the population, at most 63)",
          Range::AtLeast(0));
    t.Add("q", &O::q, "convergence speed parameter", Range::NonNegative());
    t.Add("threshold", &O::threshold, "generation from which q is 0.01", Range::AtLeast(1));
    t.Add("n_gen_mark", &O::n_gen_mark, "the standard deviations' convergence speed",
          Range::AtLeast(1));
    t.Add("focus", &O::focus, "focus on the best solution", Range::NonNegative());
  }
  if (n == "gaco") {
    t.Add("oracle", &O::oracle, "oracle parameter of the penalty (0: pagmo's adaptive choice)");
    t.Add("acc", &O::acc, "accuracy parameter of the penalty", Range::NonNegative());
  }
  if (n == "nsga2") {
    t.Add("cr", &O::nsga2_cr, "crossover probability (sbx)", Range::Closed(0.0, 0.999999));
    t.Add("eta_c", &O::nsga2_eta_c, "distribution index of the crossover",
          Range::Closed(1.0, 99.999));
    t.Add("m", &O::nsga2_m, "mutation probability per variable", Range::Closed(0.0, 1.0));
    t.Add("eta_m", &O::nsga2_eta_m, "distribution index of the polynomial mutation",
          Range::Closed(1.0, 99.999));
  }
  if (n == "moead") {
    t.Add("weight_generation", &O::weight_generation, "how the decomposition's weights are made",
          {"grid", "low_discrepancy", "random"});
    t.Add("decomposition", &O::decomposition, "the scalarisation of each subproblem",
          {"tchebycheff", "weighted", "bi"});
    t.Add("neighbours", &O::neighbours, "weight vectors in a neighbourhood (below the population)",
          Range::AtLeast(2));
    t.Add("CR", &O::moead_cr, "crossover probability of the DE operator", Range::Closed(0.0, 1.0));
    t.Add("F", &O::moead_f, "weight of the DE operator's difference", Range::Closed(0.0, 1.0));
    t.Add("eta_m", &O::moead_eta_m, "distribution index of the polynomial mutation",
          Range::NonNegative());
    t.Add("realb", &O::realb, "chance of mating within the neighbourhood", Range::Closed(0.0, 1.0));
    t.Add("limit", &O::moead_limit, "most solutions one child replaces", Range::AtLeast(1));
    t.Add("preserve_diversity", &O::preserve_diversity, "MOEA/D-DE's diversity preservation");
  }
  if (n == "nspso") {
    t.Add("omega", &O::nspso_omega, "particles' inertia weight", Range::Closed(0.0, 1.0));
    t.Add("c1", &O::c1_nspso, "magnitude of the pull to the particle's best", Range::NonNegative());
    t.Add("c2", &O::c2_nspso, "magnitude of the pull to the leader", Range::NonNegative());
    t.Add("chi", &O::chi, "velocity scaling", Range::Positive());
    t.Add("v_coeff", &O::v_coeff, "largest velocity, a fraction of the bounds' width",
          Range::Closed(0.0, 1.0));
    t.Add("leader_selection_range", &O::leader_selection_range,
          "percentage of the front the leaders are drawn from", Range::Closed(1, 100));
    t.Add("diversity_mechanism", &O::diversity_mechanism, "how leaders are chosen",
          {"crowding_distance", "niche_count", "max_min"});
  }
  if (n == "bee_colony") {
    t.Add("limit", &O::limit, "trials before a food source is abandoned", Range::AtLeast(1));
  }
  if (n == "simulated_annealing") {
    t.Add("Ts", &O::ts, "starting temperature", Range::Positive());
    t.Add("Tf", &O::tf, "final temperature", Range::Positive());
    t.Add("n_T_adj", &O::n_t_adj, "temperature adjustments", Range::AtLeast(1));
    t.Add("n_range_adj", &O::n_range_adj, "range adjustments per temperature", Range::AtLeast(1));
    t.Add("start_range", &O::start_range, "starting range, a fraction of the bounds' width",
          Range::Closed(0.0, 1.0));
  }
  if (n == "ihs") {
    t.Add("phmcr", &O::phmcr, "probability of choosing from memory", Range::Closed(0.0, 1.0));
    t.Add("ppar_min", &O::ppar_min, "smallest pitch adjustment rate", Range::Closed(0.0, 1.0));
    t.Add("ppar_max", &O::ppar_max, "largest pitch adjustment rate", Range::Closed(0.0, 1.0));
    t.Add("bw_min", &O::bw_min, "smallest distance bandwidth", Range::Positive());
    t.Add("bw_max", &O::bw_max, "largest distance bandwidth", Range::Positive());
  }
  if (n == "compass_search") {
    t.Add("start_range", &O::cs_start_range, "starting range, a fraction of the bounds' width",
          Range::Open(0.0, 1.0));
    t.Add("stop_range", &O::stop_range, "stop when the range is below", Range::Open(0.0, 1.0));
    t.Add("reduction_coeff", &O::reduction_coeff, "range reduction on no improvement",
          Range::Open(0.0, 1.0));
  }
  return t;
}

const Table& TableFor(const Algorithm& a) {
  static const std::map<std::string_view, Table> tables = [] {
    std::map<std::string_view, Table> m;
    for (const Algorithm& alg : kAlgorithms) m.emplace(alg.name, MakeTable(alg));
    return m;
  }();
  return tables.at(a.name);
}

unsigned Seed32(std::uint64_t seed, unsigned salt) {
  // splitmix64's finaliser: distinct seeds for the population and the algorithm.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (salt + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return static_cast<unsigned>(z ^ (z >> 31));
}

unsigned U(long v) {
  return static_cast<unsigned>(std::clamp<long>(v, 0, std::numeric_limits<unsigned>::max()));
}

// The pagmo algorithm for `gen` generations (or the whole-run length `length`).
pagmo::algorithm MakeAlgorithm(const Algorithm& a, const PagmoOptions& o, unsigned gen,
                               unsigned length, int population, unsigned seed) {
  const std::string_view n = a.name;
  if (n == "cmaes") {
    return pagmo::algorithm(pagmo::cmaes(gen, o.cc, o.cs, o.c1, o.cmu, o.sigma0, o.ftol, o.xtol,
                                         /*memory=*/true, o.force_bounds, seed));
  }
  if (n == "xnes") {
    // xNES' sigma0 of -1 is pagmo's default; our default 0.5 is CMA-ES's, kept for both.
    return pagmo::algorithm(pagmo::xnes(gen, o.eta_mu, o.eta_sigma, o.eta_b, o.sigma0, o.ftol,
                                        o.xtol, /*memory=*/true, o.force_bounds, seed));
  }
  if (n == "de") {
    return pagmo::algorithm(
        pagmo::de(gen, o.f_weight, o.crossover, U(o.variant), o.ftol, o.xtol, seed));
  }
  if (n == "sade") {
    return pagmo::algorithm(pagmo::sade(gen, U(o.variant), U(o.variant_adptv), o.ftol, o.xtol,
                                        /*memory=*/true, seed));
  }
  if (n == "de1220") {
    return pagmo::algorithm(pagmo::de1220(gen, pagmo::de1220_statics<void>::allowed_variants,
                                          U(o.variant_adptv), o.ftol, o.xtol, /*memory=*/true,
                                          seed));
  }
  if (n == "pso") {
    return pagmo::algorithm(pagmo::pso(gen, o.omega, o.eta1, o.eta2, o.max_vel, U(o.variant),
                                       U(o.neighb_type), U(o.neighb_param), /*memory=*/true, seed));
  }
  if (n == "pso_gen") {
    pagmo::pso_gen p(gen, o.omega, o.eta1, o.eta2, o.max_vel, U(o.variant), U(o.neighb_type),
                     U(o.neighb_param), /*memory=*/true, seed);
    p.set_bfe(pagmo::bfe(pagmo::member_bfe{}));
    return pagmo::algorithm(std::move(p));
  }
  if (n == "sga") {
    return pagmo::algorithm(pagmo::sga(gen, o.cr, o.eta_c, o.m, o.param_m, U(o.param_s),
                                       o.sga_crossover, o.sga_mutation, o.sga_selection, seed));
  }
  if (n == "gaco") {
    const unsigned ker = o.ker > 0 ? U(o.ker) : U(std::min(population, 63));
    // impstop and evalstop (stops on no improvement) off: the budget and ftol/xtol stop the run.
    pagmo::gaco g(gen, ker, o.q, o.oracle, o.acc, U(o.threshold), U(o.n_gen_mark),
                  std::numeric_limits<unsigned>::max(), std::numeric_limits<unsigned>::max(),
                  o.focus, /*memory=*/true, seed);
    g.set_bfe(pagmo::bfe(pagmo::member_bfe{}));
    return pagmo::algorithm(std::move(g));
  }
  if (n == "nsga2") {
    pagmo::nsga2 g(gen, o.nsga2_cr, o.nsga2_eta_c, o.nsga2_m, o.nsga2_eta_m, seed);
    g.set_bfe(pagmo::bfe(pagmo::member_bfe{}));
    return pagmo::algorithm(std::move(g));
  }
  if (n == "moead") {
    // pagmo's names have spaces ("low discrepancy"); ours take underscores, as option values.
    std::string weights = o.weight_generation;
    std::replace(weights.begin(), weights.end(), '_', ' ');
    return pagmo::algorithm(pagmo::moead(gen, weights, o.decomposition, U(o.neighbours), o.moead_cr,
                                         o.moead_f, o.moead_eta_m, o.realb, U(o.moead_limit),
                                         o.preserve_diversity, seed));
  }
  if (n == "nspso") {
    std::string diversity = o.diversity_mechanism;
    std::replace(diversity.begin(), diversity.end(), '_', ' ');
    pagmo::nspso p(gen, o.nspso_omega, o.c1_nspso, o.c2_nspso, o.chi, o.v_coeff,
                   U(o.leader_selection_range), diversity, /*memory=*/false, seed);
    p.set_bfe(pagmo::bfe(pagmo::member_bfe{}));
    return pagmo::algorithm(std::move(p));
  }
  if (n == "maco") {
    const unsigned ker = o.ker > 0 ? U(o.ker) : U(std::min(population, 63));
    // evalstop (a stop on no improvement) off, as gaco's: the budget stops the run.
    pagmo::maco m(gen, ker, o.q, U(o.threshold), U(o.n_gen_mark),
                  std::numeric_limits<unsigned>::max(), o.focus, /*memory=*/false, seed);
    m.set_bfe(pagmo::bfe(pagmo::member_bfe{}));
    return pagmo::algorithm(std::move(m));
  }
  if (n == "bee_colony") return pagmo::algorithm(pagmo::bee_colony(length, U(o.limit), seed));
  if (n == "simulated_annealing") {
    return pagmo::algorithm(pagmo::simulated_annealing(o.ts, o.tf, U(o.n_t_adj), U(o.n_range_adj),
                                                       length, o.start_range, seed));
  }
  if (n == "ihs") {
    return pagmo::algorithm(
        pagmo::ihs(length, o.phmcr, o.ppar_min, o.ppar_max, o.bw_min, o.bw_max, seed));
  }
  if (n == "compass_search") {
    return pagmo::algorithm(
        pagmo::compass_search(length, o.cs_start_range, o.stop_range, o.reduction_coeff));
  }
  throw std::logic_error("pagmo: no algorithm '" + std::string(n) + "'");
}

// MOEA/D's grid weights for k objectives: the points of a simplex lattice of h divisions,
// C(h + k - 1, k - 1) of them, one per individual (pagmo::decomposition_weights).
long GridWeights(int k, int h) {
  double c = 1.0;
  for (int i = 1; i < k; ++i) c = c * (h + i) / i;
  return std::lround(c);
}

// What a pagmo exception says: the text after "what: " of pagmo_throw's "\nfunction: ...\nwhere:
// ...\nwhat: <text>\n", else the first line of another exception's message.
std::string FirstLine(const std::string& what) {
  std::string s = what;
  if (const std::size_t at = s.find("\nwhat: "); at != std::string::npos) {
    s = s.substr(at + 7);
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    return s.substr(0, s.find('\n'));
  }
  const std::size_t function = s.find("\nfunction:");
  if (function != std::string::npos) s = s.substr(0, function);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  const std::size_t last = s.rfind('\n');
  return last == std::string::npos ? s : s.substr(last + 1);
}

}  // namespace

PagmoOptimiser::PagmoOptimiser(std::string_view algorithm) : algorithm_(algorithm) {
  const Algorithm* a = Find(algorithm);
  if (a == nullptr) {
    throw OptionError("unknown pagmo algorithm '" + std::string(algorithm) +
                      "' (known: " + KnownNames() + ")");
  }
  options_.constraints = a->native_constraints ? "native" : "refuse";
}

std::string PagmoOptimiser::description() const {
  return "pagmo2 " + std::string(Find(algorithm_)->description);
}

Capabilities PagmoOptimiser::capabilities() const {
  const Algorithm& a = *Find(algorithm_);
  Capabilities c;
  c.needs_gradient = false;
  c.inequality_constraints = c.equality_constraints = options_.constraints != "refuse";
  c.respects_bounds = (algorithm_ != "cmaes" && algorithm_ != "xnes") || options_.force_bounds;
  c.needs_finite_bounds = true;  // every method samples or scales steps within the box
  c.stochastic = a.stochastic;
  c.multi_objective = a.multi_objective;
  return c;
}

void PagmoOptimiser::SetOption(std::string_view key, std::string_view value) {
  TableFor(*Find(algorithm_)).Set(options_, key, value);
}

std::vector<OptionInfo> PagmoOptimiser::Options() const {
  return TableFor(*Find(algorithm_)).List(options_);
}

unsigned PagmoOptimiser::PopulationSeed(std::uint64_t seed) { return Seed32(seed, 0); }
unsigned PagmoOptimiser::AlgorithmSeed(std::uint64_t seed) { return Seed32(seed, 1); }

int PagmoOptimiser::DefaultPopulation(int dimension, int n_objectives) const {
  const Algorithm& a = *Find(algorithm_);
  if (options_.population > 0) return options_.population;
  if (algorithm_ == "cmaes" || algorithm_ == "xnes") {
    // Hansen's default lambda = 4 + floor(3 ln n), at least pagmo's minimum of 5.
    return std::max(a.min_population,
                    4 + static_cast<int>(std::floor(3.0 * std::log(std::max(dimension, 1)))));
  }
  if (a.name == "simulated_annealing" || a.name == "compass_search") return 1;  // the start
  // A front needs more points than a single optimum: 100, as Deb et al. (2002) ran NSGA-II; for
  // MOEA/D's grid weights with three or more objectives the smallest lattice of at least 100
  // (105 for three).
  if (a.name == "moead" && options_.weight_generation == "grid" && n_objectives >= 3) {
    int h = 1;
    while (GridWeights(n_objectives, h) < 100) ++h;
    return static_cast<int>(GridWeights(n_objectives, h));
  }
  if (a.multi_objective) return 100;
  return std::max(a.min_population, 20);
}

std::optional<std::string> PagmoOptimiser::DoRefusal(const Harness& harness) const {
  const Algorithm& a = *Find(algorithm_);
  const StoppingCriteria& s = harness.stopping();
  const bool has_budget = s.max_evaluations > 0;
  const bool has_length = a.kind == Kind::kGenerational
                              ? options_.generations > 0 || s.max_iterations > 0
                              : (algorithm_ == "compass_search"        ? options_.max_fevals > 0
                                 : algorithm_ == "simulated_annealing" ? options_.bin_size > 0
                                                                       : options_.generations > 0);
  if (!has_budget && !has_length) {
    return name() +
           " stops only at a budget or a length: give it a budget (stop.max_evaluations) "
           "or the option " +
           (algorithm_ == "compass_search"        ? "max_fevals"
            : algorithm_ == "simulated_annealing" ? "bin_size"
                                                  : "generations");
  }
  const int k = static_cast<int>(harness.objective().objective_names().size());
  const int population = DefaultPopulation(harness.dimension(), k);
  if (population < a.min_population) {
    return name() + " needs a population of at least " + std::to_string(a.min_population) +
           ", got " + std::to_string(population);
  }
  if (algorithm_ == "nsga2" && population % 4 != 0) {
    return name() + " needs a population that is a multiple of 4, got " +
           std::to_string(population);
  }
  if (algorithm_ == "moead" && options_.weight_generation == "grid" && k >= 3) {
    // With three or more objectives only some populations have grid weights (GridWeights).
    int h = 1;
    while (GridWeights(k, h) < population) ++h;
    if (GridWeights(k, h) != population) {
      return name() + ": weight_generation = grid has a weight for " +
             std::to_string(GridWeights(k, h - 1)) + " or " + std::to_string(GridWeights(k, h)) +
             " individuals with " + std::to_string(k) + " objectives, not " +
             std::to_string(population) +
             ": set pagmo.population=" + std::to_string(GridWeights(k, h)) +
             " or pagmo.weight_generation=low_discrepancy";
    }
  }
  if (algorithm_ == "moead" && options_.neighbours >= population) {
    return name() + ": neighbours (" + std::to_string(options_.neighbours) +
           ") must be below the population (" + std::to_string(population) + ")";
  }
  if ((algorithm_ == "gaco" || algorithm_ == "maco") && options_.ker > population) {
    return name() + ": ker (" + std::to_string(options_.ker) +
           ") must not exceed the population (" + std::to_string(population) + ")";
  }
  if (harness.n_inequality() + harness.n_equality() > 0 && options_.constraints == "native" &&
      !a.native_constraints) {
    return name() + " has no constraint handling of its own";
  }
  return std::nullopt;
}

Optimiser::Outcome PagmoOptimiser::DoMinimise(Harness& harness, std::uint64_t seed) {
  const Algorithm& a = *Find(algorithm_);
  const int n = harness.dimension();
  const int population =
      DefaultPopulation(n, static_cast<int>(harness.objective().objective_names().size()));
  const bool constrained = harness.n_inequality() + harness.n_equality() > 0;
  adapters::BudgetModeScope scope(harness, a.kind == Kind::kGenerational
                                               ? BudgetMode::kIterationBoundary
                                               : BudgetMode::kStrict);

  pagmo::problem prob{HarnessProblem(&harness)};
  if (constrained) {
    // Feasible as the harness counts it: |h| and g within its feasibility tolerance.
    prob.set_c_tol(pagmo::vector_double(prob.get_nc(), harness.options().feasibility_tolerance));
  }
  const std::string& mode = options_.constraints;
  if (constrained && (mode == "death_penalty" || mode == "kuri")) {
    prob = pagmo::problem(pagmo::unconstrain(prob, mode == "kuri" ? "kuri" : "death penalty"));
  }

  // The initial population: the start point, then uniform random points in the box, evaluated as
  // one batch. (The start point was evaluated by Minimise: a harness cache hit, not counted.)
  pagmo::population pop(prob, 0u, PopulationSeed(seed));
  std::vector<pagmo::vector_double> xs;
  xs.emplace_back(harness.initial().data(), harness.initial().data() + n);
  for (int i = 1; i < population; ++i) xs.push_back(pop.random_decision_vector());
  {
    pagmo::vector_double dvs;
    for (const auto& x : xs) dvs.insert(dvs.end(), x.begin(), x.end());
    // Through the population's own problem, so that its fevals counter sees these too.
    const pagmo::problem& pp = pop.get_problem();
    pagmo::vector_double fs;
    const std::size_t nf = pp.get_nf();
    if (pp.has_batch_fitness()) {
      fs = pp.batch_fitness(dvs);
    } else {
      for (const auto& x : xs) {
        const pagmo::vector_double f = pp.fitness(x);
        fs.insert(fs.end(), f.begin(), f.end());
      }
    }
    for (std::size_t i = 0; i < xs.size(); ++i) {
      pop.push_back(xs[i],
                    pagmo::vector_double(fs.begin() + static_cast<std::ptrdiff_t>(i * nf),
                                         fs.begin() + static_cast<std::ptrdiff_t>((i + 1) * nf)));
    }
  }
  auto record_fevals = [&] { pagmo_fevals_ = static_cast<long>(pop.get_problem().get_fevals()); };
  record_fevals();

  const StoppingCriteria& s = harness.stopping();
  const unsigned algorithm_seed = AlgorithmSeed(seed);
  try {
    if (a.kind == Kind::kWholeRun) {
      // Sized so that the method runs at least to the budget (the harness stops it exactly there).
      const long left = harness.evaluations_left();
      unsigned length = 0;
      if (algorithm_ == "compass_search") {
        length = U(options_.max_fevals > 0 ? options_.max_fevals : left);
      } else if (algorithm_ == "simulated_annealing") {
        const long per_bin = static_cast<long>(options_.n_t_adj) * options_.n_range_adj * n;
        length = U(options_.bin_size > 0 ? options_.bin_size : (left + per_bin - 1) / per_bin);
      } else {
        // Generations of ihs cost one evaluation, of pso, pso_gen and the multi-objective methods
        // `population`, of bee_colony
        // 2 * population (+ a scout); repeated points are harness cache hits, not evaluations, so
        // twice as many generations as the budget would need: the harness stops the run.
        const long per_generation = algorithm_ == "ihs"          ? 1L
                                    : algorithm_ == "bee_colony" ? 2L * population
                                                                 : population;
        length =
            U(options_.generations > 0 ? options_.generations : 2 * (left / per_generation + 1));
      }
      length = std::max(length, 1u);
      pagmo::algorithm algo =
          MakeAlgorithm(a, options_, length, length, population, algorithm_seed);
      pop = algo.evolve(pop);
      record_fevals();
      IterationRecord r;
      r.iteration = harness.iteration();
      r.evaluations = harness.n_evaluations();
      r.f = pop.get_problem().get_nobj() == 1 ? pop.champion_f()[0] : r.f;
      r.note = "whole run";
      harness.EndIteration(std::move(r));
      if (harness.ShouldStop()) return {harness.StopReason(), "stopped by the harness"};
      if (algorithm_ == "compass_search") {
        return {Termination::kConverged, "compass range below stop_range or max_fevals reached"};
      }
      return {Termination::kMaxIterations,
              "ran its " + std::to_string(length) +
                  (algorithm_ == "simulated_annealing" ? " steps per bin" : " generations")};
    }

    pagmo::algorithm algo = MakeAlgorithm(a, options_, 1, 1, population, algorithm_seed);
    if (constrained && mode == "self_adaptive") {
      algo = pagmo::algorithm(pagmo::cstrs_self_adaptive(1, algo, Seed32(seed, 2)));
    }
    long max_generations = options_.generations;
    if (s.max_iterations > 0 && (max_generations <= 0 || s.max_iterations < max_generations)) {
      max_generations = s.max_iterations;
    }
    for (long generation = 0;; ++generation) {
      if (harness.ShouldStop()) {
        return {harness.StopReason(), "after " + std::to_string(generation) + " generations"};
      }
      if (max_generations > 0 && generation >= max_generations) {
        return {Termination::kMaxIterations, std::to_string(generation) + " generations"};
      }
      pop = algo.evolve(pop);
      record_fevals();
      // The population's spread, as pagmo's DE family measures convergence.
      const auto& fs = pop.get_f();
      const auto& xv = pop.get_x();
      double f_lo = kInfinity, f_hi = -kInfinity, dx = 0.0;
      for (const auto& f : fs) {
        f_lo = std::min(f_lo, f[0]);
        f_hi = std::max(f_hi, f[0]);
      }
      for (int i = 0; i < n; ++i) {
        double lo = kInfinity, hi = -kInfinity;
        for (const auto& x : xv) {
          lo = std::min(lo, x[static_cast<std::size_t>(i)]);
          hi = std::max(hi, x[static_cast<std::size_t>(i)]);
        }
        dx = std::max(dx, hi - lo);
      }
      IterationRecord r;
      r.iteration = harness.iteration();
      r.evaluations = harness.n_evaluations();
      r.f = f_lo;
      r.step_norm = dx;
      harness.EndIteration(std::move(r));
      if (f_hi - f_lo < options_.ftol && !harness.ShouldStop()) {
        return {Termination::kFTolerance,
                "population f spread " + option_text::Format(f_hi - f_lo) + " < ftol"};
      }
      if (dx < options_.xtol && !harness.ShouldStop()) {
        return {Termination::kXTolerance,
                "population x spread " + option_text::Format(dx) + " < xtol"};
      }
    }
  } catch (const std::invalid_argument& e) {
    // pagmo's own checks of the problem or the parameters (before any generation).
    record_fevals();
    return {Termination::kFailure, name() + ": " + FirstLine(e.what())};
  }
}

std::vector<std::string> PagmoOptimiserNames() {
  std::vector<std::string> names;
  for (const Algorithm& a : kAlgorithms) names.push_back("pagmo:" + std::string(a.name));
  return names;
}

}  // namespace vsopt::optimisers
