#include "results/provenance.hpp"

#include <nettle/sha2.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "results/hdf5.hpp"
#include "results/run_file.hpp"

namespace vsopt::results {

std::string Sha256Hex(std::string_view bytes) {
  sha256_ctx context;
  sha256_init(&context);
  sha256_update(&context, bytes.size(), reinterpret_cast<const std::uint8_t*>(bytes.data()));
  std::uint8_t digest[SHA256_DIGEST_SIZE];
  sha256_digest(&context, SHA256_DIGEST_SIZE, digest);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (const std::uint8_t b : digest) {
    hex.push_back(kHex[b >> 4]);
    hex.push_back(kHex[b & 15]);
  }
  return hex;
}

InputFile RecordInput(std::string role, const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw std::runtime_error("cannot read " + file.string() + " for the run's provenance");
  InputFile input{std::move(role), file.string(), "", text.str()};
  input.sha256 = Sha256Hex(input.text);
  return input;
}

std::string CommandLine() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string line, argument;
  while (std::getline(in, argument, '\0')) {
    if (!line.empty()) line += ' ';
    if (argument.find_first_of(" \t\n'\"\\$`") == std::string::npos && !argument.empty()) {
      line += argument;
      continue;
    }
    line += '\'';
    for (const char c : argument) {
      if (c == '\'') {
        line += "'\\''";
      } else {
        line += c;
      }
    }
    line += '\'';
  }
  return line;
}

namespace {

constexpr const char* kInputColumns[] = {"role", "path", "sha256", "text"};

void WriteSuite(hdf5::Group& g, const SuiteProvenance& suite) {
  hdf5::Group s = g.CreateGroup("suite");
  s.SetString("name", suite.name);
  s.SetInt("budget", suite.budget);
  s.WriteInts("seeds", suite.seeds);
  s.WriteInts("instances", suite.instances);
  s.WriteStrings("studies", suite.studies);
  s.WriteStrings("optimisers", suite.optimisers);
  s.WriteStrings("settings", suite.settings);
  s.SetString("task_study", suite.task_study);
  s.SetString("task_optimiser", suite.task_optimiser);
  s.SetInt("task_seed", suite.task_seed);
  s.SetInt("task_instance", suite.task_instance);
  s.WriteStrings("task_settings", suite.task_settings);
}

SuiteProvenance ReadSuite(const hdf5::Group& g, const RunRecord& run) {
  const hdf5::Group s = g.OpenGroup("suite");
  SuiteProvenance suite;
  suite.name = s.GetString("name");
  if (suite.name.empty()) throw hdf5::Error(s.file_name(), s.path() + "@name", "empty");
  suite.budget = s.GetInt("budget");
  if (suite.budget < 1) throw hdf5::Error(s.file_name(), s.path() + "@budget", "not >= 1");
  suite.seeds = s.ReadInts("seeds");
  suite.instances = s.ReadInts("instances");
  suite.studies = s.ReadStrings("studies");
  suite.optimisers = s.ReadStrings("optimisers");
  suite.settings = s.ReadStrings("settings");
  suite.task_study = s.GetString("task_study");
  suite.task_optimiser = s.GetString("task_optimiser");
  suite.task_seed = s.GetInt("task_seed");
  suite.task_instance = s.GetInt("task_instance");
  suite.task_settings = s.ReadStrings("task_settings");
  bool has_file = false;
  for (const InputFile& f : run.inputs) has_file = has_file || f.role == "suite";
  if (!has_file) {
    throw hdf5::Error(s.file_name(), g.path() + "/inputs",
                      "the run is a task of suite '" + suite.name +
                          "' but its inputs hold no suite file (role suite)");
  }
  return suite;
}

}  // namespace

void WriteRunProvenance(hdf5::Group& g, const RunRecord& run) {
  const optimisers::Summary& s = run.summary;
  if (s.budget >= 0) g.SetInt("budget", s.budget);
  if (!s.settings.empty()) {
    hdf5::Group settings = g.CreateGroup("settings");
    for (const auto& [key, value] : s.settings) settings.SetString(key, value);
  }
  if (!run.command_line.empty() || !run.inputs.empty()) {
    hdf5::Group inputs = g.CreateGroup("inputs");
    inputs.SetString("command_line", run.command_line);
    std::vector<std::string> columns[4];
    for (const InputFile& f : run.inputs) {
      columns[0].push_back(f.role);
      columns[1].push_back(f.path);
      columns[2].push_back(f.sha256);
      columns[3].push_back(f.text);
    }
    for (int i = 0; i < 4; ++i) inputs.WriteStrings(kInputColumns[i], columns[i]);
  }
  if (run.known_optimum) {
    hdf5::Group known = g.CreateGroup("known_optimum");
    known.SetDouble("f", run.known_optimum->f);
    known.SetString("source", run.known_optimum->source);
    known.WriteDoubles("x", run.known_optimum->x);
  }
  if (!run.suite.empty()) WriteSuite(g, run.suite);
}

void ReadRunProvenance(const hdf5::Group& g, RunRecord& run) {
  optimisers::Summary& s = run.summary;
  const std::string& file = g.file_name();
  if (g.HasAttribute("budget")) {
    s.budget = g.GetInt("budget");
    if (s.budget < 0) {
      throw hdf5::Error(file, g.path() + "@budget", "negative (" + std::to_string(s.budget) + ")");
    }
  }
  if (g.Has("settings")) {
    const hdf5::Group settings = g.OpenGroup("settings");
    for (const std::string& key : settings.AttributeNames()) {
      if (key.rfind("harness.", 0) != 0 && key.rfind("stop.", 0) != 0) {
        throw hdf5::Error(file, settings.path() + "@" + key, "not a harness. or stop. setting");
      }
      s.settings.emplace_back(key, settings.GetString(key));
    }
  }
  if (g.Has("inputs")) {
    const hdf5::Group inputs = g.OpenGroup("inputs");
    run.command_line = inputs.GetString("command_line");
    std::vector<std::string> columns[4];
    for (int i = 0; i < 4; ++i) columns[i] = inputs.ReadStrings(kInputColumns[i]);
    for (int i = 1; i < 4; ++i) {
      if (columns[i].size() != columns[0].size()) {
        throw hdf5::Error(file, inputs.path(), "columns of different lengths");
      }
    }
    for (std::size_t i = 0; i < columns[0].size(); ++i) {
      InputFile f{columns[0][i], columns[1][i], columns[2][i], columns[3][i]};
      // The text recorded is the file whose SHA-256 is recorded: an edited text is refused.
      if (Sha256Hex(f.text) != f.sha256) {
        throw hdf5::Error(file, inputs.path() + "/sha256",
                          "entry " + std::to_string(i) + " (" + f.role + " " + f.path +
                              ") is not the SHA-256 of its text");
      }
      run.inputs.push_back(std::move(f));
    }
  }
  if (g.Has("known_optimum")) {
    const hdf5::Group known = g.OpenGroup("known_optimum");
    optimisers::KnownOptimum k;
    k.f = known.GetDouble("f");
    k.source = known.GetString("source");
    k.x = known.ReadDoubles("x");
    if (!k.x.empty() && k.x.size() != s.variable_names.size()) {
      throw hdf5::Error(file, known.path() + "/x",
                        "has " + std::to_string(k.x.size()) + " values for the " +
                            std::to_string(s.variable_names.size()) + " variable_names");
    }
    run.known_optimum = std::move(k);
  }
  if (g.Has("suite")) run.suite = ReadSuite(g, run);
}

}  // namespace vsopt::results
