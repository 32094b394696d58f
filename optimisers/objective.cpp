#include "optimisers/objective.hpp"

#include <stdexcept>

namespace vsopt::optimisers {

const std::vector<ConstraintInfo> Objective::kNoConstraints{};
const std::vector<std::string> Objective::kNoCriteria{};
const std::vector<std::string> Objective::kNoObjectives{};

void Objective::CheckSizeOfX(std::size_t size, const char* caller) const {
  if (size != dimension()) {
    throw std::logic_error(name() + ": " + caller + " got " + std::to_string(size) +
                           " variables, expected " + std::to_string(dimension()));
  }
}

void Objective::CheckSizesOf(const Evaluation& e, const char* callee) const {
  if (e.ok && e.objectives.size() != (multi_objective() ? objective_names().size() : 0)) {
    throw std::logic_error(name() + ": " + callee + " returned " +
                           std::to_string(e.objectives.size()) + " objective values, expected " +
                           std::to_string(multi_objective() ? objective_names().size() : 0));
  }
  if (e.ok && (e.constraints.size() != constraints().size() ||
               (!criterion_names().empty() && e.criteria.size() != criterion_names().size()))) {
    throw std::logic_error(
        name() + ": " + callee + " returned " + std::to_string(e.constraints.size()) +
        " constraint and " + std::to_string(e.criteria.size()) + " criterion values, expected " +
        std::to_string(constraints().size()) + " and " + std::to_string(criterion_names().size()));
  }
}

Evaluation Objective::Evaluate(std::span<const double> x) const {
  CheckSizeOfX(x.size(), "Evaluate");
  Evaluation e = DoEvaluate(x);
  CheckSizesOf(e, "DoEvaluate");
  return e;
}

std::vector<Evaluation> Objective::EvaluateBatch(std::span<const std::vector<double>> xs) const {
  for (const std::vector<double>& x : xs) CheckSizeOfX(x.size(), "EvaluateBatch");
  std::vector<Evaluation> results = DoEvaluateBatch(xs);
  if (results.size() != xs.size()) {
    throw std::logic_error(name() + ": DoEvaluateBatch returned " + std::to_string(results.size()) +
                           " evaluations for " + std::to_string(xs.size()) + " designs");
  }
  for (const Evaluation& e : results) CheckSizesOf(e, "DoEvaluateBatch");
  return results;
}

std::vector<Evaluation> Objective::DoEvaluateBatch(std::span<const std::vector<double>> xs) const {
  std::vector<Evaluation> results;
  results.reserve(xs.size());
  for (const std::vector<double>& x : xs) results.push_back(DoEvaluate(x));
  return results;
}

Gradient Objective::EvaluateGradient(std::span<const double> x) const {
  if (!has_gradient()) throw std::logic_error(name() + ": has no exact gradient");
  CheckSizeOfX(x.size(), "EvaluateGradient");
  Gradient g = DoEvaluateGradient(x);
  if (g.value.size() != dimension() || g.constraints.size() != constraints().size()) {
    throw std::logic_error(name() + ": DoEvaluateGradient returned the wrong sizes");
  }
  return g;
}

Gradient Objective::DoEvaluateGradient(std::span<const double>) const {
  throw std::logic_error(name() + ": has no exact gradient");
}

}  // namespace vsopt::optimisers
