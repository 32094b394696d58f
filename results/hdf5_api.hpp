#pragma once
// HDF5's C API as results/ calls it (hdf5.cpp, and metadata.cpp for the version), opened on first
// use rather than linked: libhdf5 and the 30 objects it brings (curl, TLS, LDAP, Kerberos for its
// S3 driver) cost every process about 4.6 ms at start (bench/README.md), a fifth of a whole `vsopt
// simulate`, which writes no file.
//
// Include this instead of <hdf5.h> in results/: each name below resolves to a pointer of the table
// that Library() fills from the shared library (dlopen, dlsym) on its first call, so the calls read
// as HDF5's own. A function not listed here is an undefined symbol when `vsopt` links (vsopt links
// no HDF5), so a new call cannot silently bypass the table. A process that links HDF5 itself (the
// tests that check the layout with the raw API) gets the same library: dlopen returns it.
#include <hdf5.h>

namespace vsopt::results::hdf5 {

// The functions and global ids results/ uses (nm -u of hdf5.cpp's and metadata.cpp's objects).
// clang-format off
#define VSOPT_HDF5_FUNCTIONS(X) \
  X(H5Aclose) \
  X(H5Acreate2) \
  X(H5Adelete) \
  X(H5Aexists) \
  X(H5Aget_space) \
  X(H5Aget_type) \
  X(H5Aiterate2) \
  X(H5Aopen) \
  X(H5Aread) \
  X(H5Awrite) \
  X(H5Dcreate2) \
  X(H5Dget_space) \
  X(H5Dget_type) \
  X(H5Dopen2) \
  X(H5Dread) \
  X(H5Dvlen_reclaim) \
  X(H5Dwrite) \
  X(H5Eclear2) \
  X(H5Eset_auto2) \
  X(H5Ewalk2) \
  X(H5Fclose) \
  X(H5Fcreate) \
  X(H5Fflush) \
  X(H5Fget_file_image) \
  X(H5Fis_hdf5) \
  X(H5Fopen) \
  X(H5Gcreate2) \
  X(H5Gopen2) \
  X(H5Iis_valid) \
  X(H5Lexists) \
  X(H5Literate) \
  X(H5Oclose) \
  X(H5Ocopy) \
  X(H5Pclose) \
  X(H5Pcreate) \
  X(H5Pset_chunk) \
  X(H5Pset_deflate) \
  X(H5Pset_fapl_core) \
  X(H5Pset_fclose_degree) \
  X(H5Pset_shuffle) \
  X(H5Sclose) \
  X(H5Screate) \
  X(H5Screate_simple) \
  X(H5Sget_simple_extent_dims) \
  X(H5Sget_simple_extent_ndims) \
  X(H5Tclose) \
  X(H5Tcopy) \
  X(H5Tget_class) \
  X(H5Tget_size) \
  X(H5Tget_strpad) \
  X(H5Tis_variable_str) \
  X(H5Tset_cset) \
  X(H5Tset_size) \
  X(H5Zfilter_avail) \
  X(H5check_version) \
  X(H5get_libversion) \
  X(H5open)
#define VSOPT_HDF5_GLOBALS(X) \
  X(H5P_CLS_DATASET_CREATE_ID_g) \
  X(H5P_CLS_FILE_ACCESS_ID_g) \
  X(H5T_C_S1_g) \
  X(H5T_IEEE_F64LE_g) \
  X(H5T_NATIVE_DOUBLE_g) \
  X(H5T_NATIVE_INT64_g) \
  X(H5T_STD_I64LE_g)
// clang-format on

struct Api {
#define VSOPT_HDF5_FUNCTION_MEMBER(name) decltype(&::name) name = nullptr;
#define VSOPT_HDF5_GLOBAL_MEMBER(name) const hid_t* name = nullptr;
  VSOPT_HDF5_FUNCTIONS(VSOPT_HDF5_FUNCTION_MEMBER)
  VSOPT_HDF5_GLOBALS(VSOPT_HDF5_GLOBAL_MEMBER)
#undef VSOPT_HDF5_FUNCTION_MEMBER
#undef VSOPT_HDF5_GLOBAL_MEMBER
};

// The table, filled on the first call (thread-safe); std::runtime_error naming the library and
// the loader's reason when HDF5 cannot be opened or lacks a name.
const Api& Library();

}  // namespace vsopt::results::hdf5

// One line per name of the lists above (a macro cannot define macros); not in hdf5_api.cpp, which
// fills the table under the names themselves.
#ifndef VSOPT_HDF5_API_IMPLEMENTATION
#define H5Aclose (::vsopt::results::hdf5::Library().H5Aclose)
#define H5Acreate2 (::vsopt::results::hdf5::Library().H5Acreate2)
#define H5Adelete (::vsopt::results::hdf5::Library().H5Adelete)
#define H5Aexists (::vsopt::results::hdf5::Library().H5Aexists)
#define H5Aget_space (::vsopt::results::hdf5::Library().H5Aget_space)
#define H5Aget_type (::vsopt::results::hdf5::Library().H5Aget_type)
#define H5Aiterate2 (::vsopt::results::hdf5::Library().H5Aiterate2)
#define H5Aopen (::vsopt::results::hdf5::Library().H5Aopen)
#define H5Aread (::vsopt::results::hdf5::Library().H5Aread)
#define H5Awrite (::vsopt::results::hdf5::Library().H5Awrite)
#define H5Dcreate2 (::vsopt::results::hdf5::Library().H5Dcreate2)
#define H5Dget_space (::vsopt::results::hdf5::Library().H5Dget_space)
#define H5Dget_type (::vsopt::results::hdf5::Library().H5Dget_type)
#define H5Dopen2 (::vsopt::results::hdf5::Library().H5Dopen2)
#define H5Dread (::vsopt::results::hdf5::Library().H5Dread)
#define H5Dvlen_reclaim (::vsopt::results::hdf5::Library().H5Dvlen_reclaim)
#define H5Dwrite (::vsopt::results::hdf5::Library().H5Dwrite)
#define H5Eclear2 (::vsopt::results::hdf5::Library().H5Eclear2)
#define H5Eset_auto2 (::vsopt::results::hdf5::Library().H5Eset_auto2)
#define H5Ewalk2 (::vsopt::results::hdf5::Library().H5Ewalk2)
#define H5Fclose (::vsopt::results::hdf5::Library().H5Fclose)
#define H5Fcreate (::vsopt::results::hdf5::Library().H5Fcreate)
#define H5Fflush (::vsopt::results::hdf5::Library().H5Fflush)
#define H5Fget_file_image (::vsopt::results::hdf5::Library().H5Fget_file_image)
#define H5Fis_hdf5 (::vsopt::results::hdf5::Library().H5Fis_hdf5)
#define H5Fopen (::vsopt::results::hdf5::Library().H5Fopen)
#define H5Gcreate2 (::vsopt::results::hdf5::Library().H5Gcreate2)
#define H5Gopen2 (::vsopt::results::hdf5::Library().H5Gopen2)
#define H5Iis_valid (::vsopt::results::hdf5::Library().H5Iis_valid)
#define H5Lexists (::vsopt::results::hdf5::Library().H5Lexists)
#define H5Literate (::vsopt::results::hdf5::Library().H5Literate)
#define H5Oclose (::vsopt::results::hdf5::Library().H5Oclose)
#define H5Ocopy (::vsopt::results::hdf5::Library().H5Ocopy)
#define H5Pclose (::vsopt::results::hdf5::Library().H5Pclose)
#define H5Pcreate (::vsopt::results::hdf5::Library().H5Pcreate)
#define H5Pset_chunk (::vsopt::results::hdf5::Library().H5Pset_chunk)
#define H5Pset_deflate (::vsopt::results::hdf5::Library().H5Pset_deflate)
#define H5Pset_fapl_core (::vsopt::results::hdf5::Library().H5Pset_fapl_core)
#define H5Pset_fclose_degree (::vsopt::results::hdf5::Library().H5Pset_fclose_degree)
#define H5Pset_shuffle (::vsopt::results::hdf5::Library().H5Pset_shuffle)
#define H5Sclose (::vsopt::results::hdf5::Library().H5Sclose)
#define H5Screate (::vsopt::results::hdf5::Library().H5Screate)
#define H5Screate_simple (::vsopt::results::hdf5::Library().H5Screate_simple)
#define H5Sget_simple_extent_dims (::vsopt::results::hdf5::Library().H5Sget_simple_extent_dims)
#define H5Sget_simple_extent_ndims (::vsopt::results::hdf5::Library().H5Sget_simple_extent_ndims)
#define H5Tclose (::vsopt::results::hdf5::Library().H5Tclose)
#define H5Tcopy (::vsopt::results::hdf5::Library().H5Tcopy)
#define H5Tget_class (::vsopt::results::hdf5::Library().H5Tget_class)
#define H5Tget_size (::vsopt::results::hdf5::Library().H5Tget_size)
#define H5Tget_strpad (::vsopt::results::hdf5::Library().H5Tget_strpad)
#define H5Tis_variable_str (::vsopt::results::hdf5::Library().H5Tis_variable_str)
#define H5Tset_cset (::vsopt::results::hdf5::Library().H5Tset_cset)
#define H5Tset_size (::vsopt::results::hdf5::Library().H5Tset_size)
#define H5Zfilter_avail (::vsopt::results::hdf5::Library().H5Zfilter_avail)
#define H5check_version (::vsopt::results::hdf5::Library().H5check_version)
#define H5get_libversion (::vsopt::results::hdf5::Library().H5get_libversion)
#define H5open (::vsopt::results::hdf5::Library().H5open)
// The ids HDF5's macros read after H5open() (H5T_NATIVE_DOUBLE is `(H5open(),
// H5T_NATIVE_DOUBLE_g)`).
#define H5P_CLS_DATASET_CREATE_ID_g (*::vsopt::results::hdf5::Library().H5P_CLS_DATASET_CREATE_ID_g)
#define H5P_CLS_FILE_ACCESS_ID_g (*::vsopt::results::hdf5::Library().H5P_CLS_FILE_ACCESS_ID_g)
#define H5T_C_S1_g (*::vsopt::results::hdf5::Library().H5T_C_S1_g)
#define H5T_IEEE_F64LE_g (*::vsopt::results::hdf5::Library().H5T_IEEE_F64LE_g)
#define H5T_NATIVE_DOUBLE_g (*::vsopt::results::hdf5::Library().H5T_NATIVE_DOUBLE_g)
#define H5T_NATIVE_INT64_g (*::vsopt::results::hdf5::Library().H5T_NATIVE_INT64_g)
#define H5T_STD_I64LE_g (*::vsopt::results::hdf5::Library().H5T_STD_I64LE_g)
#endif  // VSOPT_HDF5_API_IMPLEMENTATION
