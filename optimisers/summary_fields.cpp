#include "optimisers/summary_fields.hpp"

#include <stdexcept>

namespace vsopt::optimisers {

namespace {

using S = Summary;

// The scalars first, then the vectors: the order of the attributes and datasets of §6.
const SummaryField kFields[] = {
    {.name = "status", .member = &S::status},
    {.name = "message", .member = &S::message},
    {.name = "problem", .member = &S::problem, .in_json = false},
    {.name = "f_initial", .member = &S::f_initial},
    {.name = "f_best", .member = &S::f_best},
    // At the best point, bounds included.
    {.name = "max_constraint_violation", .member = &S::max_constraint_violation},
    {.name = "n_evaluations", .member = &S::n_evaluations},
    {.name = "n_iterations", .member = &S::n_iterations},
    {.name = "n_gradient_evaluations", .member = &S::n_gradient_evaluations},
    {.name = "n_failed_evaluations", .member = &S::n_failed_evaluations},
    {.name = "n_cache_hits", .member = &S::n_cache_hits},
    {.name = "budget_overshoot", .member = &S::budget_overshoot},
    {.name = "wall_time_s", .member = &S::wall_time_s},
    {.name = "evaluation_time_s", .member = &S::evaluation_time_s},
    {.name = "variable_names", .member = &S::variable_names, .json_name = "variables"},
    {.name = "lower", .member = &S::lower, .names = &S::variable_names},
    {.name = "upper", .member = &S::upper, .names = &S::variable_names},
    {.name = "x_initial", .member = &S::x_initial, .names = &S::variable_names},
    {.name = "x_best", .member = &S::x_best, .names = &S::variable_names},
    {.name = "criterion_names", .member = &S::criterion_names},
    {.name = "criteria_best", .member = &S::criteria_best, .names = &S::criterion_names},
};

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
// Spelled out for clang 14 (the fuzz build), which lacks C++20's deduction for aggregates.
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

std::string Join(const std::vector<std::string>& values) {
  std::string out;
  for (const std::string& v : values) out += (out.empty() ? "" : ", ") + v;
  return out;
}

}  // namespace

std::span<const SummaryField> SummaryFields() { return kFields; }

const SummaryField& SummaryFieldNamed(std::string_view name) {
  for (const SummaryField& f : kFields) {
    if (f.name == name) return f;
  }
  throw std::logic_error("SummaryFieldNamed: no summary field '" + std::string(name) + "'");
}

std::string FieldText(const Summary& summary, const SummaryField& field,
                      std::string (*number)(double)) {
  return std::visit(Overloaded{
                        [&](Termination S::*m) { return std::string(ToString(summary.*m)); },
                        [&](std::string S::*m) { return summary.*m; },
                        [&](double S::*m) { return number(summary.*m); },
                        [&](long S::*m) { return std::to_string(summary.*m); },
                        [&](std::vector<std::string> S::*m) { return Join(summary.*m); },
                        [&](std::vector<double> S::*m) {
                          const std::vector<double>& values = summary.*m;
                          std::string out;
                          for (std::size_t i = 0; i < values.size(); ++i) {
                            if (i > 0) out += " ";
                            if (field.names != nullptr) {
                              const std::vector<std::string>& names = summary.*field.names;
                              out += (i < names.size() ? names[i] : "?") + "=";
                            }
                            out += number(values[i]);
                          }
                          return out;
                        },
                    },
                    field.member);
}

bool LabelsAnotherField(const SummaryField& field) {
  const auto* names = std::get_if<std::vector<std::string> S::*>(&field.member);
  if (names == nullptr) return false;
  for (const SummaryField& f : kFields) {
    if (f.names == *names) return true;
  }
  return false;
}

}  // namespace vsopt::optimisers
