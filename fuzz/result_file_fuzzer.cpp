// libFuzzer target: the result-file reader (results/run_file.hpp), structure-aware. HDF5's own
// parser is not ours and is not instrumented here, so the input does not become the file's bytes:
// it is a list of edits (FuzzedDataProvider) applied through HDF5's API to a valid result file of
// three runs (a built-in problem, a road study, a multi-objective front), so every file the
// reader sees is a well-formed HDF5 file whose *content* is damaged: an object or attribute
// removed, retyped, reshaped, renamed, or one of its values changed.
//
// What must hold (fuzz/README.md): ReadRuns and ReadRunsMetadata read the file or throw
// InputError (hdf5::Error), and so does MergeRunFiles. Whatever the reader accepts, the writer
// (WriteRuns, whose checks are the schema's invariants: sizes, n_evaluations == history rows,
// unique run ids) must take back and write again; a std::logic_error or std::invalid_argument
// there means the reader let a defect through, and escapes as a crash.
#include <hdf5.h>
#include <unistd.h>

#include <fuzzer/FuzzedDataProvider.h>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "model/input_error.hpp"
#include "optimisers/problems/problems.hpp"
#include "results/metadata.hpp"
#include "results/provenance.hpp"
#include "results/run_file.hpp"

namespace {

namespace fs = std::filesystem;
using vsopt::results::RunRecord;

// The runs the edits start from: results/reference/ (the CI baseline and the trade-off study).
struct SourceRun {
  const char* file;
  const char* run_id;
};
constexpr std::array kSourceRuns = {
    SourceRun{"ci.h5", "problem:hs071__lfopc__s1"},          // 4 variables, 2 constraints
    SourceRun{"ci.h5", "damper-ditch-bump__dynamic-q__s1"},  // criteria, a road study
    SourceRun{"tradeoff.h5", "tradeoff-apc6x6-damper__pagmo:nsga2__s1"},  // 3 objectives, a front
};

// Every run carries each provenance group (budget, settings/, inputs/, known_optimum/, suite/),
// whether or not its source file had them, so that the edits reach their readers too.
void AddProvenance(RunRecord& run) {
  if (run.summary.budget < 0) run.summary.budget = 400;
  if (run.summary.settings.empty()) {
    run.summary.settings = {{"harness.fd_step", "1e-06"}, {"stop.f_tolerance", "1e-08"}};
  }
  if (run.inputs.empty()) {
    const std::string text = "name = \"fuzz\"\n";
    run.inputs.push_back({"study", "fuzz.toml", vsopt::results::Sha256Hex(text), text});
  }
  if (!run.known_optimum && run.study.starts_with("problem:")) {
    run.known_optimum =
        vsopt::optimisers::problems::MakeProblem(run.study.substr(8))->known_optimum();
  }
  if (run.suite.empty()) {
    run.suite.name = "fuzz";
    run.suite.budget = run.summary.budget;
    run.suite.seeds = {1};
    run.suite.instances = {1};
    run.suite.studies = {run.study};
    run.suite.optimisers = {run.optimiser};
    run.suite.task_study = run.study;
    run.suite.task_optimiser = run.optimiser;
    run.suite.task_seed = static_cast<std::int64_t>(run.seed);
  }
}

struct Workspace {
  fs::path folder;
  std::string base_image;  // the bytes of the valid file every input starts from
};

const Workspace& GetWorkspace() {
  static const Workspace workspace = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    Workspace w;
    w.folder = fs::temp_directory_path() / ("vsopt-fuzz-result-" + std::to_string(getpid()));
    fs::create_directories(w.folder);
    static fs::path folder_to_remove;
    folder_to_remove = w.folder;
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(folder_to_remove, ignored);
    });
    const fs::path reference = VSOPT_SOURCE_DIR "/results/reference";
    std::vector<RunRecord> runs;
    vsopt::results::FileMetadata metadata;
    for (const SourceRun& source : kSourceRuns) {
      metadata = vsopt::results::ReadRunsMetadata(reference / source.file);
      for (RunRecord& run : vsopt::results::ReadRuns(reference / source.file)) {
        if (run.run_id == source.run_id) runs.push_back(std::move(run));
      }
    }
    if (runs.size() != kSourceRuns.size()) {
      std::fprintf(stderr, "fuzz_result_file: a source run is missing from results/reference\n");
      std::abort();
    }
    for (RunRecord& run : runs) AddProvenance(run);
    const fs::path base = w.folder / "base.h5";
    vsopt::results::WriteRuns(base, metadata, runs);
    std::ifstream in(base, std::ios::binary);
    w.base_image.assign(std::istreambuf_iterator<char>(in), {});
    return w;
  }();
  return workspace;
}

// An object (group or dataset) and one of its attributes, or the object itself (attribute "").
struct Target {
  std::string object;
  std::string attribute;
  bool is_group = false;
};

herr_t CollectAttribute(hid_t, const char* name, const H5A_info_t*, void* data) {
  auto* targets = static_cast<std::vector<Target>*>(data);
  targets->push_back({targets->back().object, name, false});
  return 0;
}

void AddObject(hid_t file, const std::string& name, std::vector<Target>& targets) {
  const hid_t object = H5Oopen(file, name.c_str(), H5P_DEFAULT);
  if (object < 0) return;
  targets.push_back({name, "", H5Iget_type(object) == H5I_GROUP});
  hsize_t index = 0;
  H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_INC, &index, CollectAttribute, &targets);
  H5Oclose(object);
}

struct Collection {
  hid_t file;
  std::vector<Target>* targets;
};

herr_t CollectLink(hid_t, const char* name, const H5L_info_t*, void* data) {
  auto* c = static_cast<Collection*>(data);
  AddObject(c->file, std::string("/") + name, *c->targets);
  return 0;
}

std::vector<Target> ListTargets(hid_t file) {
  std::vector<Target> targets;
  AddObject(file, "/", targets);
  Collection collection{file, &targets};
  H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, CollectLink, &collection);
  return targets;
}

// Values chosen to break checks: non-finite, signs, limits, and arbitrary ones.
double PickDouble(FuzzedDataProvider& in) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr std::array kSpecial = {std::numeric_limits<double>::quiet_NaN(),
                                   kInf,
                                   -kInf,
                                   0.0,
                                   -0.0,
                                   -1.0,
                                   1.0,
                                   2.0,
                                   1e308,
                                   -1e308,
                                   9.223372036854775808e18,
                                   std::numeric_limits<double>::denorm_min()};
  if (in.ConsumeBool())
    return kSpecial[in.ConsumeIntegralInRange<std::size_t>(0, kSpecial.size() - 1)];
  return in.ConsumeFloatingPoint<double>();
}

std::int64_t PickInt(FuzzedDataProvider& in) {
  constexpr std::array<std::int64_t, 8> kSpecial = {0,
                                                    -1,
                                                    1,
                                                    2,
                                                    std::numeric_limits<std::int64_t>::max(),
                                                    std::numeric_limits<std::int64_t>::min(),
                                                    1LL << 31,
                                                    1LL << 53};
  if (in.ConsumeBool())
    return kSpecial[in.ConsumeIntegralInRange<std::size_t>(0, kSpecial.size() - 1)];
  return in.ConsumeIntegral<std::int64_t>();
}

// Removes a target: the link (a group or dataset) or the attribute.
void Remove(hid_t file, const Target& t) {
  if (t.attribute.empty()) {
    if (t.object != "/") H5Ldelete(file, t.object.c_str(), H5P_DEFAULT);
  } else {
    H5Adelete_by_name(file, t.object.c_str(), t.attribute.c_str(), H5P_DEFAULT);
  }
}

// Writes `data` of `type` and shape `dims` (rank 0: a scalar) under the target's name, replacing
// what was there.
void Replace(hid_t file, const Target& t, hid_t type, const std::vector<hsize_t>& dims,
             const void* data) {
  Remove(file, t);
  const hid_t space = dims.empty()
                          ? H5Screate(H5S_SCALAR)
                          : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  if (t.attribute.empty()) {
    const hid_t d =
        H5Dcreate2(file, t.object.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (d >= 0) {
      H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
      H5Dclose(d);
    }
  } else {
    const hid_t a = H5Acreate_by_name(file, t.object.c_str(), t.attribute.c_str(), type, space,
                                      H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (a >= 0) {
      H5Awrite(a, type, data);
      H5Aclose(a);
    }
  }
  H5Sclose(space);
}

std::vector<hsize_t> PickShape(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange(0, 3)) {
    case 0:
      return {};  // scalar
    case 1:
    case 2:
      return {in.ConsumeIntegralInRange<hsize_t>(0, 8)};
    default:
      return {in.ConsumeIntegralInRange<hsize_t>(0, 4), in.ConsumeIntegralInRange<hsize_t>(1, 4)};
  }
}

std::size_t Count(const std::vector<hsize_t>& dims) {
  std::size_t n = 1;
  for (hsize_t d : dims) n *= d;
  return n;
}

void ReplaceWithNew(FuzzedDataProvider& in, hid_t file, const Target& t) {
  const std::vector<hsize_t> dims = PickShape(in);
  const std::size_t n = Count(dims);
  switch (in.ConsumeIntegralInRange(0, 2)) {
    case 0: {
      std::vector<double> values(n);
      for (double& v : values) v = PickDouble(in);
      Replace(file, t, H5T_NATIVE_DOUBLE, dims, values.data());
      break;
    }
    case 1: {
      std::vector<std::int64_t> values(n);
      for (std::int64_t& v : values) v = PickInt(in);
      Replace(file, t, H5T_NATIVE_INT64, dims, values.data());
      break;
    }
    default: {
      std::vector<std::string> text(n);
      std::vector<const char*> pointers(n);
      for (std::size_t i = 0; i < n; ++i) {
        text[i] = in.ConsumeRandomLengthString(24);
        pointers[i] = text[i].c_str();
      }
      const hid_t type = H5Tcopy(H5T_C_S1);
      H5Tset_size(type, H5T_VARIABLE);
      H5Tset_cset(type, H5T_CSET_UTF8);
      Replace(file, t, type, dims, pointers.data());
      H5Tclose(type);
    }
  }
}

// Changes one value of a numeric dataset or attribute in place, keeping its type and shape
// (a history row's f, an f_best, a seed, an ok flag...).
void ChangeOneValue(FuzzedDataProvider& in, hid_t file, const Target& t) {
  const bool is_attribute = !t.attribute.empty();
  const hid_t id = is_attribute ? H5Aopen_by_name(file, t.object.c_str(), t.attribute.c_str(),
                                                  H5P_DEFAULT, H5P_DEFAULT)
                                : H5Dopen2(file, t.object.c_str(), H5P_DEFAULT);
  if (id < 0) return;
  const hid_t type = is_attribute ? H5Aget_type(id) : H5Dget_type(id);
  const hid_t space = is_attribute ? H5Aget_space(id) : H5Dget_space(id);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  const H5T_class_t kind = H5Tget_class(type);
  if (n > 0 && (kind == H5T_FLOAT || kind == H5T_INTEGER)) {
    const bool is_float = kind == H5T_FLOAT;
    const hid_t memory = is_float ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
    std::vector<std::int64_t> ints(static_cast<std::size_t>(n));
    std::vector<double> doubles(static_cast<std::size_t>(n));
    void* buffer = is_float ? static_cast<void*>(doubles.data()) : ints.data();
    const herr_t read = is_attribute ? H5Aread(id, memory, buffer)
                                     : H5Dread(id, memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer);
    if (read >= 0) {
      const auto i = in.ConsumeIntegralInRange<std::size_t>(0, static_cast<std::size_t>(n) - 1);
      if (is_float) {
        // Either a value of its own kind nudged by one ulp (what a rounding bug would give), or
        // any value.
        doubles[i] = in.ConsumeBool() ? std::nextafter(doubles[i], PickDouble(in)) : PickDouble(in);
      } else {
        ints[i] = in.ConsumeBool() ? ints[i] + (in.ConsumeBool() ? 1 : -1) : PickInt(in);
      }
      if (is_attribute) {
        H5Awrite(id, memory, buffer);
      } else {
        H5Dwrite(id, memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer);
      }
    }
  }
  H5Sclose(space);
  H5Tclose(type);
  if (is_attribute) {
    H5Aclose(id);
  } else {
    H5Dclose(id);
  }
}

void Rename(FuzzedDataProvider& in, hid_t file, const Target& t) {
  if (!t.attribute.empty() || t.object == "/") return;
  const std::string parent = t.object.substr(0, t.object.rfind('/'));
  const std::string name = in.ConsumeRandomLengthString(16);
  H5Lmove(file, t.object.c_str(), file, (parent + "/" + name).c_str(), H5P_DEFAULT, H5P_DEFAULT);
}

void Edit(FuzzedDataProvider& in, const fs::path& path) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file < 0) std::abort();  // the base file is valid: this is the harness's own bug
  const int edits = in.ConsumeIntegralInRange(1, 4);
  for (int e = 0; e < edits && in.remaining_bytes() > 0; ++e) {
    const std::vector<Target> targets = ListTargets(file);
    const Target& t = targets[in.ConsumeIntegralInRange<std::size_t>(0, targets.size() - 1)];
    switch (in.ConsumeIntegralInRange(0, 5)) {
      case 0:
        Remove(file, t);
        break;
      case 1:
        if (!t.is_group) ReplaceWithNew(in, file, t);
        break;
      case 2:
        Rename(in, file, t);
        break;
      default:
        if (!t.is_group || !t.attribute.empty()) ChangeOneValue(in, file, t);
    }
  }
  H5Fclose(file);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Workspace& w = GetWorkspace();
  const fs::path edited = w.folder / "edited.h5";
  {
    std::ofstream out(edited, std::ios::binary | std::ios::trunc);
    out.write(w.base_image.data(), static_cast<std::streamsize>(w.base_image.size()));
  }
  FuzzedDataProvider in(data, size);
  Edit(in, edited);

  try {
    const std::vector<RunRecord> runs = vsopt::results::ReadRuns(edited);
    vsopt::results::ReadRuns(edited, false);
    const vsopt::results::FileMetadata metadata = vsopt::results::ReadRunsMetadata(edited);
    // Accepted: the writer must take it (its checks are the schema's invariants).
    vsopt::results::WriteRuns(w.folder / "rewritten.h5", metadata, runs);
  } catch (const vsopt::InputError&) {
  }
  try {
    const std::array inputs = {edited};
    vsopt::results::MergeRunFiles(inputs, w.folder / "merged.h5");
  } catch (const vsopt::InputError&) {
  }
  return 0;
}
