#pragma once
// Independent checks of a file's layout with the raw HDF5 C API (not our wrapper), for the tests.
#include <hdf5.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace vsopt::results::testing {

// A fresh, empty folder per test under the GoogleTest temporary directory.
inline std::filesystem::path FreshDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                              ("vsopt_results_" + std::to_string(::getpid())) /
                              (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

class RawFile {
 public:
  explicit RawFile(const std::filesystem::path& path) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    id_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  }
  ~RawFile() {
    if (id_ >= 0) H5Fclose(id_);
  }
  bool ok() const { return id_ >= 0; }

  // The class of the object at `path` (H5O_TYPE_GROUP, H5O_TYPE_DATASET) or H5O_TYPE_UNKNOWN.
  H5O_type_t Type(const std::string& path) const {
    if (H5Oexists_by_name(id_, path.c_str(), H5P_DEFAULT) <= 0) return H5O_TYPE_UNKNOWN;
    H5O_info_t info;
    if (H5Oget_info_by_name(id_, path.c_str(), &info, H5P_DEFAULT) < 0) return H5O_TYPE_UNKNOWN;
    return info.type;
  }
  // Shape of a dataset; {-1} when it is not one.
  std::vector<long long> Shape(const std::string& path) const {
    if (Type(path) != H5O_TYPE_DATASET) return {-1};
    hid_t d = H5Dopen2(id_, path.c_str(), H5P_DEFAULT);
    hid_t s = H5Dget_space(d);
    std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(s)));
    H5Sget_simple_extent_dims(s, dims.data(), nullptr);
    H5Sclose(s);
    H5Dclose(d);
    return {dims.begin(), dims.end()};
  }
  // Type class of a dataset (H5T_FLOAT, H5T_INTEGER, H5T_STRING) or H5T_NO_CLASS.
  H5T_class_t DatasetClass(const std::string& path) const {
    if (Type(path) != H5O_TYPE_DATASET) return H5T_NO_CLASS;
    hid_t d = H5Dopen2(id_, path.c_str(), H5P_DEFAULT);
    hid_t t = H5Dget_type(d);
    H5T_class_t c = H5Tget_class(t);
    if (c == H5T_FLOAT && H5Tget_size(t) != 8) c = H5T_NO_CLASS;  // float64 only
    H5Tclose(t);
    H5Dclose(d);
    return c;
  }
  // Type class of a scalar attribute of the object at `path`, or H5T_NO_CLASS.
  H5T_class_t AttributeClass(const std::string& path, const std::string& name) const {
    if (H5Aexists_by_name(id_, path.c_str(), name.c_str(), H5P_DEFAULT) <= 0) return H5T_NO_CLASS;
    hid_t a = H5Aopen_by_name(id_, path.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    hid_t t = H5Aget_type(a);
    H5T_class_t c = H5Tget_class(t);
    H5Tclose(t);
    H5Aclose(a);
    return c;
  }
  double AttributeDouble(const std::string& path, const std::string& name) const {
    double v = -12345.0;
    hid_t a = H5Aopen_by_name(id_, path.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    H5Aread(a, H5T_NATIVE_DOUBLE, &v);
    H5Aclose(a);
    return v;
  }
  long long AttributeInt(const std::string& path, const std::string& name) const {
    long long v = -12345;
    hid_t a = H5Aopen_by_name(id_, path.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    H5Aread(a, H5T_NATIVE_LLONG, &v);
    H5Aclose(a);
    return v;
  }
  std::vector<double> Doubles(const std::string& path) const {
    std::vector<long long> shape = Shape(path);
    std::size_t n = 1;
    for (long long d : shape) n *= static_cast<std::size_t>(d);
    std::vector<double> v(n);
    hid_t d = H5Dopen2(id_, path.c_str(), H5P_DEFAULT);
    if (n > 0) H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Dclose(d);
    return v;
  }

 private:
  hid_t id_ = -1;
};

}  // namespace vsopt::results::testing
