// results/ opens HDF5 on first use (results/hdf5_api.hpp) instead of linking it. A process that
// links HDF5 itself, as this test does for its raw checks, must get one HDF5, not two: the table's
// functions and ids are the linked library's own.
#include <hdf5.h>

#include <gtest/gtest.h>

#define VSOPT_HDF5_API_IMPLEMENTATION  // the names below are HDF5's own, not the table's
#include "results/hdf5_api.hpp"

namespace vsopt::results::hdf5 {
namespace {

TEST(Hdf5Api, TheTableIsTheLinkedLibrary) {
  const Api& api = Library();
  EXPECT_EQ(api.H5Fopen, &::H5Fopen);
  EXPECT_EQ(api.H5Dwrite, &::H5Dwrite);
  EXPECT_EQ(api.H5get_libversion, &::H5get_libversion);
  ASSERT_NE(api.H5T_NATIVE_DOUBLE_g, nullptr);
  EXPECT_EQ(api.H5T_NATIVE_DOUBLE_g, &::H5T_NATIVE_DOUBLE_g);
  EXPECT_EQ(*api.H5T_NATIVE_DOUBLE_g, H5T_NATIVE_DOUBLE);  // the id, after H5open
  unsigned major = 0, minor = 0, release = 0;
  ASSERT_GE(api.H5get_libversion(&major, &minor, &release), 0);
  EXPECT_EQ(major, unsigned{H5_VERS_MAJOR});  // the headers vsopt was built with
  EXPECT_EQ(minor, unsigned{H5_VERS_MINOR});
}

}  // namespace
}  // namespace vsopt::results::hdf5
