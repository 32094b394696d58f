#include "results/hdf5.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <system_error>
#include <type_traits>

#include "model/input_file.hpp"
#include "model/output_file.hpp"
#include "results/hdf5_api.hpp"

namespace vsopt::results::hdf5 {
namespace {

static_assert(std::is_same_v<hid_t, std::int64_t>, "HDF5 1.10+: hid_t is int64_t");
static_assert(std::is_same_v<hsize_t, unsigned long long>, "hsize_t is unsigned long long");

constexpr std::size_t kCompressMinElements = 1024;
constexpr std::size_t kChunkElements = 16384;  // 128 KiB of float64 per chunk
constexpr unsigned kDeflateLevel = 4;

// Printing off: errors are reported by our exceptions. Per thread in thread-safe builds, so it is
// called on every file open.
void SilenceHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// The innermost message of HDF5's error stack (the most specific one), then the stack is cleared.
std::string Hdf5Message() {
  std::string message;
  auto walk = [](unsigned n, const H5E_error2_t* e, void* data) -> herr_t {
    auto* out = static_cast<std::string*>(data);
    if (n == 0 && e->desc != nullptr) *out = e->desc;
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, walk, &message);
  H5Eclear2(H5E_DEFAULT);
  return message;
}

// The operating system's reason of a failed write: the one HDF5's message quotes ("..., errno =
// 28, error message = 'No space left on device', ..."), else errno's, else the message itself.
std::string OsReasonOf(const std::string& library, int error) {
  const std::string key = "error message = '";
  if (const auto at = library.find(key); at != std::string::npos) {
    const auto end = library.find('\'', at + key.size());
    if (end != std::string::npos) return library.substr(at + key.size(), end - at - key.size());
  }
  if (error != 0) return std::strerror(error);
  return library.empty() ? "unknown error" : library;
}

// Owns a temporary HDF5 id (type, space, property list, attribute) for one call.
class Temp {
 public:
  explicit Temp(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Temp(const Temp&) = delete;
  Temp& operator=(const Temp&) = delete;
  ~Temp() {
    if (id_ >= 0) close_(id_);
  }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// An attribute of an object with its type and space, each closed on scope exit; ok() is false
// (and the type and space invalid) when the object has no attribute of that name.
class AttributeHandles {
 public:
  AttributeHandles(hid_t object, const std::string& name)
      : attribute_(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose),
        type_(attribute_.ok() ? H5Aget_type(attribute_.get()) : -1, H5Tclose),
        space_(attribute_.ok() ? H5Aget_space(attribute_.get()) : -1, H5Sclose) {}
  bool ok() const { return attribute_.ok(); }
  hid_t attribute() const { return attribute_.get(); }
  hid_t type() const { return type_.get(); }
  hid_t space() const { return space_.get(); }

 private:
  Temp attribute_, type_, space_;
};

hid_t MakeStringType() {
  hid_t t = H5Tcopy(H5T_C_S1);
  if (t < 0) return t;
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

// Strings of a vlen or fixed-length string attribute or dataset. `read` reads into the buffer
// with the memory type given.
template <typename Read>
bool ReadStringValues(hid_t file_type, std::size_t n, Read read, std::vector<std::string>* out) {
  if (H5Tget_class(file_type) != H5T_STRING) return false;
  Temp mem(H5Tcopy(file_type), H5Tclose);
  if (!mem.ok()) return false;
  out->assign(n, std::string());
  if (H5Tis_variable_str(file_type) > 0) {
    std::vector<char*> pointers(n, nullptr);
    if (n > 0 && read(mem.get(), pointers.data()) < 0) return false;
    for (std::size_t i = 0; i < n; ++i) {
      if (pointers[i] != nullptr) (*out)[i] = pointers[i];
    }
    // The library allocated the strings; give them back the way it allocated them.
    hsize_t dims[1] = {n};
    Temp space(H5Screate_simple(1, dims, nullptr), H5Sclose);
    if (n > 0) H5Dvlen_reclaim(mem.get(), space.get(), H5P_DEFAULT, pointers.data());
    return true;
  }
  const std::size_t width = H5Tget_size(file_type);
  std::vector<char> buffer(n * width + 1, '\0');
  if (n > 0 && read(mem.get(), buffer.data()) < 0) return false;
  for (std::size_t i = 0; i < n; ++i) {
    std::string s(buffer.data() + i * width, width);
    s.erase(std::find(s.begin(), s.end(), '\0'), s.end());
    if (H5Tget_strpad(file_type) == H5T_STR_SPACEPAD) {
      s.erase(s.find_last_not_of(' ') + 1);
    }
    (*out)[i] = std::move(s);
  }
  return true;
}

std::size_t SpaceSize(hid_t space, std::vector<std::size_t>* shape) {
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) return 0;
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  std::size_t n = 1;
  if (shape != nullptr) shape->clear();
  for (hsize_t d : dims) {
    n *= d;
    if (shape != nullptr) shape->push_back(d);
  }
  return n;
}

// Appends rather than operator+ (GCC 12 warns falsely, -Wrestrict, on "x" + std::string).
std::string Quoted(std::string_view s) {
  std::string q(1, '\'');
  q.append(s);
  q.push_back('\'');
  return q;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Object

Object::Object(std::int64_t id, HandleKind kind, std::shared_ptr<const std::string> file,
               std::string path, bool writing)
    : id_(id), kind_(kind), file_(std::move(file)), path_(std::move(path)), writing_(writing) {}

Object::Object(Object&& other) noexcept
    : id_(other.id_),
      kind_(other.kind_),
      file_(std::move(other.file_)),
      path_(std::move(other.path_)),
      writing_(other.writing_) {
  other.id_ = -1;
}

Object& Object::operator=(Object&& other) noexcept {
  if (this != &other) {
    Close();
    id_ = other.id_;
    kind_ = other.kind_;
    file_ = std::move(other.file_);
    path_ = std::move(other.path_);
    writing_ = other.writing_;
    other.id_ = -1;
  }
  return *this;
}

Object::~Object() { Close(); }

void Object::Close() noexcept {
  // A file closed with H5F_CLOSE_STRONG has closed its objects already: their ids are invalid.
  if (id_ >= 0 && H5Iis_valid(id_) > 0) {
    if (kind_ == HandleKind::kFile) {
      H5Fclose(id_);
    } else {
      H5Oclose(id_);
    }
  }
  id_ = -1;
}

void Object::Fail(std::string_view object, std::string_view what) const {
  const int error = errno;
  std::string reason(what);
  const std::string library = Hdf5Message();
  const std::string file = file_ ? *file_ : std::string("?");
  if (writing_)
    throw OutputError(file, reason + " " + std::string(object) + ": " + OsReasonOf(library, error));
  if (!library.empty()) reason += " (HDF5: " + library + ")";
  throw Error(file, std::string(object), reason);
}

std::string Object::ChildPath(std::string_view name) const {
  std::string child = path_;
  if (child != "/") child.push_back('/');
  child.append(name);
  return child;
}

bool Object::HasAttribute(std::string_view name) const {
  const std::string n(name);
  const htri_t r = H5Aexists(id_, n.c_str());
  if (r < 0) Fail(path_ + "@" + n, "cannot check the attribute");
  return r > 0;
}

std::vector<std::string> Object::AttributeNames() const {
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->push_back(name);
    return 0;
  };
  hsize_t index = 0;
  if (H5Aiterate2(id_, H5_INDEX_NAME, H5_ITER_INC, &index, collect, &names) < 0) {
    Fail(path_, "cannot list the attributes");
  }
  return names;
}

namespace {

// Creates (replacing) an attribute of the given type and shape on `id` and writes `data`.
herr_t WriteAttribute(hid_t id, const std::string& name, hid_t type, hid_t space,
                      const void* data) {
  if (H5Aexists(id, name.c_str()) > 0 && H5Adelete(id, name.c_str()) < 0) return -1;
  Temp attribute(H5Acreate2(id, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attribute.ok()) return -1;
  if (data == nullptr) return 0;  // an empty array: nothing to write (H5Awrite refuses a null)
  return H5Awrite(attribute.get(), type, data);
}

}  // namespace

void Object::SetDouble(std::string_view name, double value) {
  const std::string n(name);
  Temp space(H5Screate(H5S_SCALAR), H5Sclose);
  if (WriteAttribute(id_, n, H5T_NATIVE_DOUBLE, space.get(), &value) < 0) {
    Fail(path_ + "@" + n, "cannot write the float64 attribute");
  }
}

void Object::SetInt(std::string_view name, std::int64_t value) {
  const std::string n(name);
  Temp space(H5Screate(H5S_SCALAR), H5Sclose);
  if (WriteAttribute(id_, n, H5T_NATIVE_INT64, space.get(), &value) < 0) {
    Fail(path_ + "@" + n, "cannot write the int64 attribute");
  }
}

void Object::SetString(std::string_view name, std::string_view value) {
  const std::string n(name);
  const std::string v(value);
  const char* pointer = v.c_str();
  Temp type(MakeStringType(), H5Tclose);
  Temp space(H5Screate(H5S_SCALAR), H5Sclose);
  if (WriteAttribute(id_, n, type.get(), space.get(), &pointer) < 0) {
    Fail(path_ + "@" + n, "cannot write the string attribute");
  }
}

void Object::SetStrings(std::string_view name, const std::vector<std::string>& values) {
  const std::string n(name);
  std::vector<const char*> pointers;
  pointers.reserve(values.size());
  for (const auto& v : values) pointers.push_back(v.c_str());
  Temp type(MakeStringType(), H5Tclose);
  hsize_t dims[1] = {values.size()};
  Temp space(H5Screate_simple(1, dims, nullptr), H5Sclose);
  if (WriteAttribute(id_, n, type.get(), space.get(),
                     pointers.empty() ? nullptr : pointers.data()) < 0) {
    Fail(path_ + "@" + n, "cannot write the string-array attribute");
  }
}

void Object::SetDoubles(std::string_view name, std::span<const double> values) {
  const std::string n(name);
  hsize_t dims[1] = {values.size()};
  Temp space(H5Screate_simple(1, dims, nullptr), H5Sclose);
  if (WriteAttribute(id_, n, H5T_NATIVE_DOUBLE, space.get(),
                     values.empty() ? nullptr : values.data()) < 0) {
    Fail(path_ + "@" + n, "cannot write the float64-array attribute");
  }
}

std::vector<double> Object::GetDoubles(std::string_view name) const {
  const std::string n(name);
  const AttributeHandles a(id_, n);
  if (!a.ok()) Fail(path_ + "@" + n, "missing attribute");
  const H5T_class_t c = H5Tget_class(a.type());
  if ((c != H5T_FLOAT && c != H5T_INTEGER) || H5Sget_simple_extent_ndims(a.space()) > 1) {
    Fail(path_ + "@" + n, "not a scalar or 1-D array of numbers");
  }
  std::vector<double> values(SpaceSize(a.space(), nullptr));
  if (!values.empty() && H5Aread(a.attribute(), H5T_NATIVE_DOUBLE, values.data()) < 0) {
    Fail(path_ + "@" + n, "cannot read as float64");
  }
  return values;
}

double Object::GetDouble(std::string_view name) const {
  const std::string n(name);
  const AttributeHandles a(id_, n);
  if (!a.ok()) Fail(path_ + "@" + n, "missing attribute");
  const H5T_class_t c = H5Tget_class(a.type());
  if ((c != H5T_FLOAT && c != H5T_INTEGER) || SpaceSize(a.space(), nullptr) != 1) {
    Fail(path_ + "@" + n, "not a scalar number");
  }
  double value = 0.0;
  if (H5Aread(a.attribute(), H5T_NATIVE_DOUBLE, &value) < 0) {
    Fail(path_ + "@" + n, "cannot read as float64");
  }
  return value;
}

std::int64_t Object::GetInt(std::string_view name) const {
  const std::string n(name);
  const AttributeHandles a(id_, n);
  if (!a.ok()) Fail(path_ + "@" + n, "missing attribute");
  if (H5Tget_class(a.type()) != H5T_INTEGER || SpaceSize(a.space(), nullptr) != 1) {
    Fail(path_ + "@" + n, "not a scalar integer");
  }
  std::int64_t value = 0;
  if (H5Aread(a.attribute(), H5T_NATIVE_INT64, &value) < 0) {
    Fail(path_ + "@" + n, "cannot read as int64");
  }
  return value;
}

std::vector<std::string> Object::GetStrings(std::string_view name) const {
  const std::string n(name);
  const AttributeHandles a(id_, n);
  if (!a.ok()) Fail(path_ + "@" + n, "missing attribute");
  const std::size_t count = SpaceSize(a.space(), nullptr);
  std::vector<std::string> values;
  const hid_t attribute = a.attribute();
  if (!ReadStringValues(
          a.type(), count,
          [attribute](hid_t mem, void* buf) { return H5Aread(attribute, mem, buf); }, &values)) {
    Fail(path_ + "@" + n, "not a string attribute");
  }
  return values;
}

std::string Object::GetString(std::string_view name) const {
  std::vector<std::string> values = GetStrings(name);
  if (values.size() != 1) {
    Fail(path_ + "@" + std::string(name), "not a scalar string");
  }
  return values.front();
}

// ---------------------------------------------------------------------------------------------
// Dataset

std::vector<std::size_t> Dataset::shape() const {
  Temp space(H5Dget_space(id_), H5Sclose);
  if (!space.ok()) Fail(path_, "cannot read the shape");
  std::vector<std::size_t> dims;
  SpaceSize(space.get(), &dims);
  return dims;
}

std::size_t Dataset::size() const {
  std::size_t n = 1;
  for (std::size_t d : shape()) n *= d;
  return n;
}

std::vector<double> Dataset::ReadDoubles() const {
  Temp type(H5Dget_type(id_), H5Tclose);
  const H5T_class_t c = H5Tget_class(type.get());
  if (c != H5T_FLOAT && c != H5T_INTEGER) Fail(path_, "not a numeric dataset");
  std::vector<double> values(size());
  if (!values.empty() &&
      H5Dread(id_, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    Fail(path_, "cannot read as float64");
  }
  return values;
}

Matrix Dataset::ReadMatrix() const {
  const std::vector<std::size_t> dims = shape();
  if (dims.size() != 2) {
    Fail(path_, "expected a 2-D dataset, found rank " + std::to_string(dims.size()));
  }
  Matrix m;
  m.rows = dims[0];
  m.cols = dims[1];
  m.data = ReadDoubles();
  return m;
}

std::vector<std::int64_t> Dataset::ReadInts() const {
  Temp type(H5Dget_type(id_), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_INTEGER) Fail(path_, "not an integer dataset");
  std::vector<std::int64_t> values(size());
  if (!values.empty() &&
      H5Dread(id_, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    Fail(path_, "cannot read as int64");
  }
  return values;
}

std::vector<std::string> Dataset::ReadStrings() const {
  Temp type(H5Dget_type(id_), H5Tclose);
  std::vector<std::string> values;
  const hid_t d = id_;
  if (!ReadStringValues(
          type.get(), size(),
          [d](hid_t mem, void* buf) { return H5Dread(d, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); },
          &values)) {
    Fail(path_, "not a string dataset");
  }
  return values;
}

// ---------------------------------------------------------------------------------------------
// Group

Group Group::CreateGroup(std::string_view name) {
  const std::string n(name);
  const hid_t g = H5Gcreate2(id_, n.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) Fail(ChildPath(n), "cannot create the group");
  return Group(g, HandleKind::kGroup, file_, ChildPath(n), writing_);
}

Group Group::OpenGroup(std::string_view name) const {
  const std::string n(name);
  if (!Has(n)) Fail(ChildPath(n), "missing group");
  const hid_t g = H5Gopen2(id_, n.c_str(), H5P_DEFAULT);
  if (g < 0) Fail(ChildPath(n), "not a group");
  return Group(g, HandleKind::kGroup, file_, ChildPath(n), writing_);
}

Dataset Group::OpenDataset(std::string_view name) const {
  const std::string n(name);
  if (!Has(n)) Fail(ChildPath(n), "missing dataset");
  const hid_t d = H5Dopen2(id_, n.c_str(), H5P_DEFAULT);
  if (d < 0) Fail(ChildPath(n), "not a dataset");
  return Dataset(d, HandleKind::kDataset, file_, ChildPath(n), writing_);
}

bool Group::Has(std::string_view name) const {
  // H5Lexists needs every intermediate link to exist: check the path one component at a time.
  std::string prefix;
  std::size_t start = 0;
  while (start <= name.size()) {
    const std::size_t slash = std::min(name.find('/', start), name.size());
    if (slash == start) return false;  // empty component
    if (!prefix.empty()) prefix.push_back('/');
    prefix.append(name.substr(start, slash - start));
    const htri_t r = H5Lexists(id_, prefix.c_str(), H5P_DEFAULT);
    if (r <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
    start = slash + 1;
  }
  return true;
}

std::vector<std::string> Group::Children() const {
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->push_back(name);
    return 0;
  };
  hsize_t index = 0;
  if (H5Literate(id_, H5_INDEX_NAME, H5_ITER_INC, &index, collect, &names) < 0) {
    Fail(path_, "cannot list the group");
  }
  return names;
}

Dataset Group::CreateDataset(std::string_view name, std::int64_t type, int rank,
                             const unsigned long long* dims, bool compress) {
  const std::string n(name);
  Temp space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
  Temp properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  std::size_t count = 1;
  for (int i = 0; i < rank; ++i) count *= dims[i];
  if (compress && count >= kCompressMinElements && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
    // Chunks of about kChunkElements, whole rows for matrices.
    hsize_t chunk[2] = {dims[0], rank == 2 ? dims[1] : 1};
    const hsize_t row = rank == 2 ? std::max<hsize_t>(dims[1], 1) : 1;
    chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(dims[0], kChunkElements / row));
    H5Pset_chunk(properties.get(), rank, chunk);
    H5Pset_shuffle(properties.get());
    H5Pset_deflate(properties.get(), kDeflateLevel);
  }
  const hid_t d =
      H5Dcreate2(id_, n.c_str(), type, space.get(), H5P_DEFAULT, properties.get(), H5P_DEFAULT);
  if (d < 0) Fail(ChildPath(n), "cannot create the dataset");
  return Dataset(d, HandleKind::kDataset, file_, ChildPath(n), writing_);
}

Dataset Group::WriteDoubles(std::string_view name, std::span<const double> values) {
  hsize_t dims[1] = {values.size()};
  Dataset d = CreateDataset(name, H5T_IEEE_F64LE, 1, dims, true);
  if (!values.empty() &&
      H5Dwrite(d.id_, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    Fail(d.path(), "cannot write the float64 dataset");
  }
  return d;
}

Dataset Group::WriteMatrix(std::string_view name, std::size_t rows, std::size_t cols,
                           std::span<const double> values) {
  if (values.size() != rows * cols) {
    Fail(ChildPath(name), "matrix of " + std::to_string(rows) + " x " + std::to_string(cols) +
                              " given " + std::to_string(values.size()) + " values");
  }
  hsize_t dims[2] = {rows, cols};
  Dataset d = CreateDataset(name, H5T_IEEE_F64LE, 2, dims, true);
  if (!values.empty() &&
      H5Dwrite(d.id_, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    Fail(d.path(), "cannot write the float64 matrix");
  }
  return d;
}

Dataset Group::WriteInts(std::string_view name, std::span<const std::int64_t> values) {
  hsize_t dims[1] = {values.size()};
  Dataset d = CreateDataset(name, H5T_STD_I64LE, 1, dims, true);
  if (!values.empty() &&
      H5Dwrite(d.id_, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    Fail(d.path(), "cannot write the int64 dataset");
  }
  return d;
}

Dataset Group::WriteStrings(std::string_view name, const std::vector<std::string>& values) {
  std::vector<const char*> pointers;
  pointers.reserve(values.size());
  for (const auto& v : values) pointers.push_back(v.c_str());
  Temp type(MakeStringType(), H5Tclose);
  hsize_t dims[1] = {values.size()};
  Dataset d = CreateDataset(name, type.get(), 1, dims, false);
  if (!values.empty() &&
      H5Dwrite(d.id_, type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, pointers.data()) < 0) {
    Fail(d.path(), "cannot write the string dataset");
  }
  return d;
}

void Group::CopyFrom(const Group& source, std::string_view name) {
  const std::string n(name);
  if (H5Ocopy(source.id_, n.c_str(), id_, n.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0) {
    Fail(ChildPath(n),
         "cannot copy from " + Quoted(source.file_name()) + " " + Quoted(source.ChildPath(n)));
  }
}

// ---------------------------------------------------------------------------------------------
// File

File::File(std::int64_t id, std::shared_ptr<const std::string> name,
           std::filesystem::path final_path, std::filesystem::path temporary_path, int temporary_fd)
    : Group(id, HandleKind::kFile, std::move(name), "/", !temporary_path.empty()),
      final_path_(std::move(final_path)),
      temporary_path_(std::move(temporary_path)),
      temporary_fd_(temporary_fd) {}

File::File(File&& other) noexcept
    : Group(std::move(other)),
      final_path_(std::move(other.final_path_)),
      temporary_path_(std::move(other.temporary_path_)),
      temporary_fd_(other.temporary_fd_),
      committed_(other.committed_) {
  other.temporary_path_.clear();
  other.temporary_fd_ = -1;
}

File& File::operator=(File&& other) noexcept {
  if (this != &other) {
    Abandon();
    Group::operator=(std::move(other));
    final_path_ = std::move(other.final_path_);
    temporary_path_ = std::move(other.temporary_path_);
    temporary_fd_ = other.temporary_fd_;
    committed_ = other.committed_;
    other.temporary_path_.clear();
    other.temporary_fd_ = -1;
  }
  return *this;
}

File::~File() { Abandon(); }

void File::Abandon() noexcept {
  Close();  // a file in memory: closing it touches no disk, so it cannot fail half-way
  if (temporary_fd_ >= 0) ::close(temporary_fd_);
  temporary_fd_ = -1;
  if (!temporary_path_.empty() && !committed_) ::unlink(temporary_path_.c_str());
  temporary_path_.clear();
}

namespace {

// The temporaries of `path`: "<path>.tmp<pid>", beside the final file (a rename stays on one file
// system), unique per process; not ending in .h5, so a folder scan for results never picks one up.
constexpr std::string_view kTemporaryMark = ".tmp";

}  // namespace

void File::RemoveTemporaries(const std::filesystem::path& path) {
  const std::filesystem::path folder =
      path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  const std::string prefix = path.filename().string() + std::string(kTemporaryMark);
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    // <pid>, or <pid>.<n> when model::CreateTemporaryBeside found <pid> taken.
    const std::string tail = name.substr(prefix.size());
    const std::size_t dot = tail.find('.');
    auto digits = [](std::string_view t) {
      return !t.empty() &&
             std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; });
    };
    const bool ours = dot == std::string::npos ? digits(tail)
                                               : digits(std::string_view(tail).substr(0, dot)) &&
                                                     digits(std::string_view(tail).substr(dot + 1));
    if (ours) std::filesystem::remove(entry.path(), error);
  }
}

File File::Create(const std::filesystem::path& path) {
  SilenceHdf5();
  auto name = std::make_shared<const std::string>(path.string());
  std::filesystem::path temporary;
  const int fd = model::CreateTemporaryBeside(path, temporary);  // OutputError with the reason
  Temp access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  // In memory, grown 1 MiB at a time, never written by HDF5 itself (no backing store).
  H5Pset_fapl_core(access.get(), std::size_t{1} << 20, 0);
  // Closing the file closes every object still open in it.
  H5Pset_fclose_degree(access.get(), H5F_CLOSE_STRONG);
  const hid_t id = H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.get());
  if (id < 0) {
    const std::string library = Hdf5Message();
    ::close(fd);
    ::unlink(temporary.c_str());
    throw OutputError(*name, "cannot create the file in memory: " + library);
  }
  return File(id, std::move(name), path, std::move(temporary), fd);
}

File File::Open(const std::filesystem::path& path) {
  SilenceHdf5();
  auto name = std::make_shared<const std::string>(path.string());
  // A FIFO, a folder or a device is refused from its type: H5Fis_hdf5 would block on a FIFO.
  if (auto why = model::InputFileProblem(path))
    throw Error(*name, "(file)", "the run file " + *why);
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    throw Error(*name, "/", "not an HDF5 file");
  }
  Temp access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  H5Pset_fclose_degree(access.get(), H5F_CLOSE_STRONG);
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, access.get());
  if (id < 0) {
    const std::string library = Hdf5Message();
    throw Error(*name, "/", "cannot open" + (library.empty() ? "" : " (HDF5: " + library + ")"));
  }
  return File(id, std::move(name), path, {}, -1);
}

void File::Commit() {
  if (temporary_path_.empty() || committed_) {
    throw std::logic_error("hdf5::File::Commit: " + file_name() + " is not open for writing");
  }
  if (H5Fflush(id_, H5F_SCOPE_GLOBAL) < 0) Fail("/", "cannot flush");
  const ssize_t size = H5Fget_file_image(id_, nullptr, 0);
  if (size < 0) Fail("/", "cannot take the image of");
  std::string image(static_cast<std::size_t>(size), '\0');
  if (H5Fget_file_image(id_, image.data(), image.size()) != size) {
    Fail("/", "cannot take the image of");
  }
  const hid_t id = id_;
  id_ = -1;
  if (H5Fclose(id) < 0) Fail("/", "cannot close");
  // The data reach the disk before the name does, so a power cut cannot leave a torn file.
  const bool written = model::WriteAllAndSync(temporary_fd_, image);
  const int write_error = errno;
  const bool closed = ::close(temporary_fd_) == 0;
  const int close_error = errno;
  temporary_fd_ = -1;
  if (!written || !closed) {
    throw OutputError(file_name(), "cannot write " + Quoted(temporary_path_.string()) + ": " +
                                       std::strerror(written ? close_error : write_error));
  }
  if (::rename(temporary_path_.c_str(), final_path_.c_str()) != 0) {
    const int error = errno;
    throw OutputError(file_name(), "cannot rename " + Quoted(temporary_path_.string()) + ": " +
                                       std::strerror(error));
  }
  committed_ = true;
  temporary_path_.clear();
}

}  // namespace vsopt::results::hdf5
