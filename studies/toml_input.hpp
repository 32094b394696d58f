#pragma once
// Reading the study and suite files: the text of a file and its TOML table, with the errors as
// vsopt::InputError naming the file (key "-" when it cannot be read, "line N" for a syntax error).
#include <toml++/toml.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

#include "model/input_error.hpp"

namespace vsopt::studies {

// `what` names the kind of file in the message ("study", "suite").
inline std::string ReadInputFile(const std::filesystem::path& file, std::string_view what) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "-", "cannot open the " + std::string(what) + " file");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

inline toml::table ParseToml(std::string_view text, const std::string& file) {
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw InputError(file, "line " + std::to_string(e.source().begin.line),
                     std::string(e.description()));
  }
}

}  // namespace vsopt::studies
