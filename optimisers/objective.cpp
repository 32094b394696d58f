#include "optimisers/objective.hpp"

#include <stdexcept>

namespace vsopt::optimisers {

const std::vector<ConstraintInfo> Objective::kNoConstraints{};
const std::vector<std::string> Objective::kNoCriteria{};

Evaluation Objective::Evaluate(std::span<const double> x) const {
  if (x.size() != dimension()) {
    throw std::logic_error(name() + ": Evaluate got " + std::to_string(x.size()) +
                           " variables, expected " + std::to_string(dimension()));
  }
  Evaluation e = DoEvaluate(x);
  if (e.ok && (e.constraints.size() != constraints().size() ||
               (!criterion_names().empty() && e.criteria.size() != criterion_names().size()))) {
    throw std::logic_error(
        name() + ": DoEvaluate returned " + std::to_string(e.constraints.size()) +
        " constraint and " + std::to_string(e.criteria.size()) + " criterion values, expected " +
        std::to_string(constraints().size()) + " and " + std::to_string(criterion_names().size()));
  }
  return e;
}

Gradient Objective::EvaluateGradient(std::span<const double> x) const {
  if (!has_gradient()) throw std::logic_error(name() + ": has no exact gradient");
  if (x.size() != dimension()) {
    throw std::logic_error(name() + ": EvaluateGradient got " + std::to_string(x.size()) +
                           " variables, expected " + std::to_string(dimension()));
  }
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
