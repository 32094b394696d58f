#include "results/hdf5.hpp"

#include <cmath>
#include <fstream>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/results/raw_hdf5.hpp"

namespace vsopt::results::hdf5 {
namespace {

using ::testing::ElementsAre;
using testing::FreshDir;
using ::testing::HasSubstr;
using testing::RawFile;

TEST(Hdf5Test, RoundTripsEveryKindOfValue) {
  const auto path = FreshDir() / "a.h5";
  const double inf = std::numeric_limits<double>::infinity();
  {
    File f = File::Create(path);
    Group g = f.CreateGroup("g");
    Group nested = g.CreateGroup("nested");
    g.WriteDoubles("d", std::vector<double>{1.5, -inf, 3.0});
    g.WriteMatrix("m", 2, 3, std::vector<double>{1, 2, 3, 4, 5, 6});
    g.WriteInts("i", std::vector<std::int64_t>{-7, 0, std::numeric_limits<std::int64_t>::max()});
    g.WriteStrings("s", {"", "Ünïcode ✓", "plain"}).SetStrings("names", {"a", "b"});
    g.WriteDoubles("empty", std::vector<double>{});
    g.WriteMatrix("empty_m", 0, 4, std::vector<double>{});
    g.SetStrings("none", {});
    g.SetDouble("x", 0.1);
    g.SetInt("n", -42);
    g.SetString("text", "hello");
    g.SetString("text", "replaced");  // replaces
    nested.SetDouble("nan", std::numeric_limits<double>::quiet_NaN());
    f.Commit();
  }
  {
    const File f = File::Open(path);
    const Group g = f.OpenGroup("g");
    EXPECT_THAT(f.Children(), ElementsAre("g"));
    EXPECT_THAT(g.Children(), ElementsAre("d", "empty", "empty_m", "i", "m", "nested", "s"));
    EXPECT_THAT(g.ReadDoubles("d"), ElementsAre(1.5, -inf, 3.0));
    const Matrix m = g.ReadMatrix("m");
    EXPECT_EQ(m.rows, 2u);
    EXPECT_EQ(m.cols, 3u);
    EXPECT_EQ(m(1, 0), 4.0);
    EXPECT_EQ(m(0, 2), 3.0);
    EXPECT_THAT(g.ReadInts("i"), ElementsAre(-7, 0, std::numeric_limits<std::int64_t>::max()));
    EXPECT_THAT(g.ReadStrings("s"), ElementsAre("", "Ünïcode ✓", "plain"));
    EXPECT_THAT(g.OpenDataset("s").GetStrings("names"), ElementsAre("a", "b"));
    EXPECT_TRUE(g.ReadDoubles("empty").empty());
    EXPECT_THAT(g.OpenDataset("empty_m").shape(), ElementsAre(0u, 4u));
    EXPECT_EQ(g.GetDouble("x"), 0.1);
    EXPECT_EQ(g.GetInt("n"), -42);
    EXPECT_EQ(g.GetDouble("n"), -42.0);  // integers read as float64 too
    EXPECT_EQ(g.GetString("text"), "replaced");
    EXPECT_TRUE(g.GetStrings("none").empty());
    EXPECT_THAT(g.AttributeNames(), ElementsAre("n", "none", "text", "x"));
    EXPECT_TRUE(std::isnan(g.OpenGroup("nested").GetDouble("nan")));
    EXPECT_TRUE(f.Has("g/nested"));
    EXPECT_FALSE(f.Has("g/missing/deeper"));
  }

  // The layout and types as the C API sees them (after our handle is closed: HDF5 refuses a second
  // open with another close degree).
  RawFile raw(path);
  ASSERT_TRUE(raw.ok());
  EXPECT_EQ(raw.Type("/g/nested"), H5O_TYPE_GROUP);
  EXPECT_THAT(raw.Shape("/g/m"), ElementsAre(2, 3));
  EXPECT_EQ(raw.DatasetClass("/g/d"), H5T_FLOAT);
  EXPECT_EQ(raw.DatasetClass("/g/i"), H5T_INTEGER);
  EXPECT_EQ(raw.DatasetClass("/g/s"), H5T_STRING);
  EXPECT_EQ(raw.AttributeClass("/g", "n"), H5T_INTEGER);
  EXPECT_EQ(raw.AttributeClass("/g", "text"), H5T_STRING);
}

TEST(Hdf5Test, ErrorsNameTheFileAndTheObject) {
  const auto path = FreshDir() / "b.h5";
  {
    File f = File::Create(path);
    f.CreateGroup("g").SetString("s", "text");
    f.Commit();
  }
  const File f = File::Open(path);
  try {
    f.OpenGroup("g").OpenDataset("missing");
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.key(), "/g/missing");
  }
  try {
    f.OpenGroup("g").GetInt("s");  // a string is not an integer
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.key(), "/g@s");
    EXPECT_THAT(e.what(), HasSubstr(path.string()));
  }
  EXPECT_THROW(f.GetDouble("nothing"), Error);
  EXPECT_THROW(File::Open(path.parent_path() / "absent.h5"), Error);
}

TEST(Hdf5Test, CreateIsAtomic) {
  const auto dir = FreshDir();
  const auto path = dir / "c.h5";
  {
    File f = File::Create(path);
    f.WriteDoubles("d", std::vector<double>{1.0});
    EXPECT_TRUE(std::filesystem::exists(f.temporary_path()));
    EXPECT_FALSE(std::filesystem::exists(path));  // nothing under the final name while writing
  }                                               // abandoned: no Commit
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "neither the file nor its temporary remain";

  {
    File f = File::Create(path);
    f.WriteDoubles("d", std::vector<double>{2.0});
    Group kept_open = f.CreateGroup("g");  // still open at Commit: closed with the file
    f.Commit();
  }
  EXPECT_TRUE(std::filesystem::exists(path));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
  EXPECT_THAT(File::Open(path).ReadDoubles("d"), ElementsAre(2.0));
}

// What a killed writer leaves (its temporary) is found by the naming Create uses, and nothing else
// in the folder is touched.
TEST(Hdf5Test, RemoveTemporariesRemovesOnlyThoseOfTheFile) {
  const auto dir = FreshDir();
  const auto path = dir / "c.h5";
  const std::vector<std::filesystem::path> kept = {dir / "c.h5", dir / "d.h5", dir / "d.h5.tmp7",
                                                   dir / "c.h5.tmpx", dir / "c.h5.tmp"};
  for (const auto& f : kept) std::ofstream(f) << "x";
  std::ofstream(dir / "c.h5.tmp12345") << "a temporary of another process, killed";
  File writing = File::Create(path);  // a temporary of this process
  ASSERT_TRUE(std::filesystem::exists(writing.temporary_path()));
  File::RemoveTemporaries(path);
  EXPECT_FALSE(std::filesystem::exists(writing.temporary_path()));
  EXPECT_FALSE(std::filesystem::exists(dir / "c.h5.tmp12345"));
  for (const auto& f : kept) EXPECT_TRUE(std::filesystem::exists(f)) << f;
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}),
            static_cast<std::ptrdiff_t>(kept.size()));
}

TEST(Hdf5Test, LongDatasetsAreCompressed) {
  const auto path = FreshDir() / "z.h5";
  std::vector<double> ramp(100000);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = static_cast<double>(i % 100) * 0.5;
  {
    File f = File::Create(path);
    f.WriteDoubles("ramp", ramp);
    f.Commit();
  }
  EXPECT_EQ(File::Open(path).ReadDoubles("ramp"), ramp);
  // The C API confirms a deflate filter and a storage well below the 800 kB of raw values.
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t d = H5Dopen2(file, "/ramp", H5P_DEFAULT);
  hid_t plist = H5Dget_create_plist(d);
  unsigned flags = 0;
  size_t n_values = 0;
  unsigned config = 0;
  bool deflate = false;
  for (int i = 0; i < H5Pget_nfilters(plist); ++i) {
    n_values = 0;
    deflate = deflate || H5Pget_filter2(plist, static_cast<unsigned>(i), &flags, &n_values, nullptr,
                                        0, nullptr, &config) == H5Z_FILTER_DEFLATE;
  }
  EXPECT_TRUE(deflate);
  EXPECT_LT(H5Dget_storage_size(d), 800000u / 4);
  H5Pclose(plist);
  H5Dclose(d);
  H5Fclose(file);
}

TEST(Hdf5Test, ReadsFixedLengthStringsWrittenByOthers) {
  const auto path = FreshDir() / "fixed.h5";
  {
    hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, 4);
    H5Tset_strpad(type, H5T_STR_NULLPAD);
    hsize_t dims[1] = {2};
    hid_t space = H5Screate_simple(1, dims, nullptr);
    hid_t d = H5Dcreate2(file, "s", type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const char data[8] = {'a', 'b', 0, 0, 'w', 'x', 'y', 'z'};
    H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    H5Dclose(d);
    H5Sclose(space);
    H5Tclose(type);
    H5Fclose(file);
  }
  EXPECT_THAT(File::Open(path).ReadStrings("s"), ElementsAre("ab", "wxyz"));
}

}  // namespace
}  // namespace vsopt::results::hdf5
