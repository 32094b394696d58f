#include "studies/cli/checks.hpp"

#include <charconv>
#include <system_error>

#include "model/input_error.hpp"
#include "model/output_file.hpp"

namespace vsopt::cli {

void RequireOutputFile(const std::string& option, const std::filesystem::path& file,
                       const std::vector<std::filesystem::path>& inputs) {
  if (auto why = model::OutputFileProblem(file, inputs)) {
    throw InputError(file.string(), option, "cannot be written: " + *why);
  }
}

void RequireOutputFolder(const std::string& option, const std::filesystem::path& folder) {
  if (auto why = model::OutputFolderProblem(folder)) {
    throw InputError(folder.string(), option, "cannot hold the outputs: " + *why);
  }
}

CLI::Validator WholeNumberIn(long long min, long long max) {
  const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  return CLI::Validator(
      [min, max, range](std::string& text) -> std::string {
        long long value = 0;
        const char* end = text.data() + text.size();
        const auto [at, error] = std::from_chars(text.data(), end, value);
        if (error == std::errc() && at == end && value >= min && value <= max) return {};
        return "must be a whole number in " + range + ", got " + text;
      },
      "INT in " + range);
}

}  // namespace vsopt::cli
