#pragma once
// What a run read, recorded with it (docs/results_schema.md, "Provenance"): the command line and,
// for each input file (study, vehicle, roads), its role, path, SHA-256 and text, so that a result
// can be traced to the exact inputs and `compare` can tell runs of different inputs apart.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace vsopt::results {

struct InputFile {
  std::string role;    // "study", "vehicle", "road"
  std::string path;    // as the run resolved it
  std::string sha256;  // of the bytes, lowercase hex (64 digits)
  std::string text;    // the bytes (input files are text)
};

// SHA-256 of the bytes as 64 lowercase hex digits (Debian's nettle, FIPS 180-4).
std::string Sha256Hex(std::string_view bytes);

// The file read whole, with its SHA-256; std::runtime_error naming it when it cannot be read.
InputFile RecordInput(std::string role, const std::filesystem::path& file);

// This process's command line (/proc/self/cmdline), arguments with spaces or quotes in single
// quotes, so that it can be pasted into a shell.
std::string CommandLine();

}  // namespace vsopt::results
