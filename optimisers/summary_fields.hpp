#pragma once
// The fields of a run's Summary, each once with its one name: the attribute or dataset of
// /runs/<run_id> in the result file (docs/interface.md §6), the key of `optimise --json` (§1), the
// column of `vsopt report` and the line of FullReport all come from this list, so that the names
// cannot drift. A new field of Summary is its member and one row here.
//
// Not listed: optimiser and seed (with study and case, a run's identity: results::RunRecord
// writes them), options (a group of key -> value) and the history and iterations (tables).
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "optimisers/optimiser.hpp"

namespace vsopt::optimisers {

struct SummaryField {
  using Member = std::variant<Termination Summary::*, std::string Summary::*, double Summary::*,
                              long Summary::*, std::vector<std::string> Summary::*,
                              std::vector<double> Summary::*>;
  std::string_view name;  // in the file, in the report, in FullReport; in --json unless json_name
  Member member;
  // Values one per name of this list (x_best: variable_names). A result file holds NaN for
  // each name when the values are empty (no best point).
  std::vector<std::string> Summary::*names = nullptr;
  // The --json key where docs/interface.md §1 fixes another name (variables), else "".
  std::string_view json_name = {};
  // Not in --json: `problem`, whose key §1 gives to the built-in problem's name.
  bool in_json = true;

  std::string_view json() const { return json_name.empty() ? name : json_name; }
};

// In the order the file, --json and FullReport show them.
std::span<const SummaryField> SummaryFields();
// The field called `name`; std::logic_error when there is none (a report column that drifted).
const SummaryField& SummaryFieldNamed(std::string_view name);

// The value as text: a Termination by its name, a number by `number`, a list of names joined by
// ", ", values with names as "name=value" pairs joined by " ".
std::string FieldText(const Summary& summary, const SummaryField& field,
                      std::string (*number)(double));
// Whether the field is the names of another's values (variable_names, criterion_names).
bool LabelsAnotherField(const SummaryField& field);

}  // namespace vsopt::optimisers
