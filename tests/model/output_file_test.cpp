// Output paths checked before any work, and files written atomically (model/output_file.hpp).
#include "model/output_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace vsopt::model {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class OutputFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("vsopt_output_file_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!mounted_.empty()) ::umount(mounted_.c_str());
    fs::remove_all(dir_);
  }
  // A 64 KB tmpfs at dir_/name (with `options`), or false where mounting is not allowed.
  bool MountTmpfs(const std::string& name, const std::string& options) {
    const fs::path at = dir_ / name;
    fs::create_directories(at);
    const std::string data = "size=64k";
    const unsigned long flags = options == "ro" ? MS_RDONLY : 0;
    if (::mount("tmpfs", at.c_str(), "tmpfs", flags, data.c_str()) != 0) return false;
    mounted_ = at;
    return true;
  }
  // Names of the files in dir_/sub.
  std::vector<std::string> Files(const fs::path& sub) const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_ / sub)) names.push_back(e.path().filename());
    return names;
  }
  fs::path dir_;
  fs::path mounted_;
};

TEST_F(OutputFileTest, EachKindOfUnwritablePathIsNamed) {
  EXPECT_FALSE(OutputFileProblem(dir_ / "run.h5"));
  EXPECT_THAT(OutputFileProblem(dir_ / "nowhere" / "run.h5").value_or(""),
              HasSubstr("does not exist"));
  fs::create_directories(dir_ / "run_dir.h5");
  EXPECT_THAT(OutputFileProblem(dir_ / "run_dir.h5").value_or(""), HasSubstr("is a directory"));
  std::ofstream(dir_ / "study.toml") << "name = \"s\"\n";
  const std::vector<fs::path> inputs = {dir_ / "study.toml"};
  EXPECT_THAT(OutputFileProblem(dir_ / "." / "study.toml", inputs).value_or(""),
              HasSubstr("is also an input"));
  std::ofstream(dir_ / "file") << "x";
  EXPECT_THAT(OutputFileProblem(dir_ / "file" / "run.h5").value_or(""),
              HasSubstr("is not a folder"));
  EXPECT_THAT(OutputFolderProblem(dir_ / "file").value_or(""), HasSubstr("not a folder"));
  EXPECT_FALSE(OutputFolderProblem(dir_ / "new" / "deeper"));  // made when needed
  // The check leaves nothing behind (its probe file is removed).
  EXPECT_EQ(Files("").size(), 3u);
}

TEST_F(OutputFileTest, AReadOnlyFileSystemIsFoundBeforeAnyWork) {
  if (!MountTmpfs("ro", "ro")) GTEST_SKIP() << "mounting a tmpfs is not allowed here (needs root)";
  EXPECT_THAT(OutputFileProblem(dir_ / "ro" / "run.h5").value_or(""),
              HasSubstr("Read-only file system"));
  EXPECT_THAT(OutputFolderProblem(dir_ / "ro" / "out").value_or(""),
              HasSubstr("Read-only file system"));
}

TEST_F(OutputFileTest, AFullDiskFailsWithTheReasonAndLeavesNoTemporary) {
  if (!MountTmpfs("full", "")) GTEST_SKIP() << "mounting a tmpfs is not allowed here (needs root)";
  const std::string big(1 << 20, 'x');
  try {
    WriteFileAtomically(dir_ / "full" / "v.toml", big, "vehicle file");
    FAIL() << "1 MB written onto a 64 KB file system";
  } catch (const OutputError& e) {
    EXPECT_EQ(e.file(), (dir_ / "full" / "v.toml").string());
    EXPECT_THAT(e.reason(), HasSubstr("No space left on device"));
  }
  EXPECT_TRUE(Files("full").empty());
  // What fits is written whole, under its name only.
  WriteFileAtomically(dir_ / "full" / "small.toml", "name = \"s\"\n", "vehicle file");
  EXPECT_EQ(Files("full"), std::vector<std::string>{"small.toml"});
}

}  // namespace
}  // namespace vsopt::model
