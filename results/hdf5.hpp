#pragma once
// A thin RAII layer over the HDF5 1.10 C API (docs/development.md: HighFive is not in Debian 12),
// with only what the vsopt schema needs: groups, 1-D and 2-D float64 datasets, int64 and string
// datasets, scalar attributes (float64, int64, string) and string-array attributes.
//
// Strings are variable-length UTF-8 everywhere, so that h5py 3 reads attributes as `str` and
// string datasets as `bytes` objects (`ds.asstr()[()]` gives `str`). Readers accept fixed-length
// strings too. Datasets of 1024 values or more are chunked and compressed (shuffle + gzip 4).
// Every failure throws Error, which names the file and the object, or, in a file being written,
// OutputError with the operating system's reason; HDF5's own error printing is silenced
// (H5Eset_auto2) and the innermost message of its stack goes into the reason.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "model/input_error.hpp"

namespace vsopt::results::hdf5 {

// file(): the HDF5 file; key(): the object path inside it ("/runs/a/history/f", "/@attr").
class Error : public InputError {
 public:
  using InputError::InputError;
};

// A 2-D float64 dataset read back, row-major.
struct Matrix {
  std::size_t rows = 0;
  std::size_t cols = 0;
  std::vector<double> data;
  double operator()(std::size_t r, std::size_t c) const { return data[r * cols + c]; }
};

// What an object handle is, to close it the right way.
enum class HandleKind { kFile, kGroup, kDataset };

// A group, a dataset or a file, with its attributes. Move-only; closes its handle.
class Object {
 public:
  Object(const Object&) = delete;
  Object& operator=(const Object&) = delete;
  Object(Object&& other) noexcept;
  Object& operator=(Object&& other) noexcept;
  virtual ~Object();

  const std::string& path() const { return path_; }  // inside the file, "/" for the root
  const std::string& file_name() const { return *file_; }

  bool HasAttribute(std::string_view name) const;
  std::vector<std::string> AttributeNames() const;  // in name order
  // Set* replaces an attribute of the same name.
  void SetDouble(std::string_view name, double value);
  void SetInt(std::string_view name, std::int64_t value);
  void SetString(std::string_view name, std::string_view value);
  void SetStrings(std::string_view name, const std::vector<std::string>& values);  // 1-D
  void SetDoubles(std::string_view name, std::span<const double> values);          // 1-D
  double GetDouble(std::string_view name) const;
  std::int64_t GetInt(std::string_view name) const;  // an integer attribute only
  std::string GetString(std::string_view name) const;
  std::vector<std::string> GetStrings(std::string_view name) const;  // scalar or 1-D
  std::vector<double> GetDoubles(std::string_view name) const;       // numbers, scalar or 1-D

 protected:
  Object(std::int64_t id, HandleKind kind, std::shared_ptr<const std::string> file,
         std::string path, bool writing);
  void Close() noexcept;
  [[noreturn]] void Fail(std::string_view object, std::string_view what) const;
  std::string ChildPath(std::string_view name) const;

  std::int64_t id_ = -1;  // hid_t
  HandleKind kind_ = HandleKind::kGroup;
  std::shared_ptr<const std::string> file_;
  std::string path_;
  // An object of a file being written (File::Create): a failure is then an OutputError (exit
  // status 1, the operating system's reason: "No space left on device"), not bad input.
  bool writing_ = false;

  friend class Group;
};

class Dataset : public Object {
 public:
  std::vector<std::size_t> shape() const;   // one entry per dimension
  std::size_t size() const;                 // number of elements
  std::vector<double> ReadDoubles() const;  // any rank, flattened row-major
  Matrix ReadMatrix() const;                // rank 2 only
  std::vector<std::int64_t> ReadInts() const;
  std::vector<std::string> ReadStrings() const;

 private:
  using Object::Object;
  friend class Group;
};

class Group : public Object {
 public:
  Group CreateGroup(std::string_view name);
  Group OpenGroup(std::string_view name) const;  // a path relative to this group
  Dataset OpenDataset(std::string_view name) const;
  bool Has(std::string_view name) const;      // a link of that name (a relative path) exists
  std::vector<std::string> Children() const;  // direct children, in name order

  Dataset WriteDoubles(std::string_view name, std::span<const double> values);
  // rows x cols values, row-major.
  Dataset WriteMatrix(std::string_view name, std::size_t rows, std::size_t cols,
                      std::span<const double> values);
  Dataset WriteInts(std::string_view name, std::span<const std::int64_t> values);
  Dataset WriteStrings(std::string_view name, const std::vector<std::string>& values);

  // Deep copy of source/name (with its attributes) into this group under the same name.
  void CopyFrom(const Group& source, std::string_view name);

  std::vector<double> ReadDoubles(std::string_view name) const {
    return OpenDataset(name).ReadDoubles();
  }
  std::vector<std::int64_t> ReadInts(std::string_view name) const {
    return OpenDataset(name).ReadInts();
  }
  std::vector<std::string> ReadStrings(std::string_view name) const {
    return OpenDataset(name).ReadStrings();
  }
  Matrix ReadMatrix(std::string_view name) const { return OpenDataset(name).ReadMatrix(); }

 protected:
  using Object::Object;
  Dataset CreateDataset(std::string_view name, std::int64_t type, int rank,
                        const unsigned long long* dims, bool compress);
};

// The file, which is also its root group "/".
class File : public Group {
 public:
  // A new file that appears under `path` only when Commit() succeeds. It is built in memory
  // (HDF5's core driver), and Commit() writes the finished image to a temporary beside `path`,
  // created here (so an unwritable folder fails now), then syncs and renames it. No write of
  // HDF5's own can fail on a full disk and leave its objects half-closed: every disk write is
  // ours, with the operating system's reason, and every error path removes the temporary (the
  // destructor too). An existing file at `path` is replaced.
  static File Create(const std::filesystem::path& path);
  static File Open(const std::filesystem::path& path);  // read-only
  // Removes the temporaries that writers of `path` killed before Commit left beside it (a suite
  // does before it runs the task again); nothing else in the folder is touched.
  static void RemoveTemporaries(const std::filesystem::path& path);

  File(File&& other) noexcept;
  File& operator=(File&& other) noexcept;
  ~File() override;

  // Closes (every object of the file), writes its image to the temporary, syncs it to disk and
  // renames it to the final path.
  void Commit();
  const std::filesystem::path& final_path() const { return final_path_; }
  const std::filesystem::path& temporary_path() const { return temporary_path_; }

 private:
  File(std::int64_t id, std::shared_ptr<const std::string> name, std::filesystem::path final_path,
       std::filesystem::path temporary_path, int temporary_fd);
  void Abandon() noexcept;

  std::filesystem::path final_path_;
  std::filesystem::path temporary_path_;  // empty for files opened read-only
  int temporary_fd_ = -1;                 // open for writing until Commit
  bool committed_ = false;
};

}  // namespace vsopt::results::hdf5
