// Input files are regular files, read whole without ever blocking (model/input_file.hpp).
#include "model/input_file.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <string>

namespace vsopt::model {
namespace {

namespace fs = std::filesystem;

class InputFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("vsopt_input_file_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

std::string ReasonOf(const fs::path& file) {
  try {
    ReadInputText(file, "vehicle");
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_EQ(e.key(), "(file)");
    return e.reason();
  }
  return "accepted";
}

// The reader must return at once: a FIFO opened for reading would wait for a writer forever.
TEST_F(InputFileTest, AFifoIsRefusedWithoutWaitingForAWriter) {
  const fs::path fifo = dir_ / "pipe.toml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto reason = std::async(std::launch::async, [&] { return ReasonOf(fifo); });
  if (reason.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
    // Unblock the reader so that the test ends, then fail.
    const int fd = ::open(fifo.c_str(), O_WRONLY);
    if (fd >= 0) ::close(fd);
    FAIL() << "ReadInputText blocked on a FIFO";
  }
  EXPECT_EQ(reason.get(),
            "the vehicle file is a FIFO (named pipe), not a file: vsopt reads files whole");
  EXPECT_TRUE(InputFileProblem(fifo).has_value());
}

TEST_F(InputFileTest, FoldersDevicesAndMissingFilesAreRefusedAsSuch) {
  EXPECT_EQ(ReasonOf(dir_), "the vehicle file is a directory, not a file");
  EXPECT_EQ(ReasonOf("/dev/null"), "the vehicle file is a device, not a file");
  EXPECT_EQ(ReasonOf(dir_ / "missing.toml"), "the vehicle file does not exist");
  fs::create_symlink(dir_ / "nowhere", dir_ / "link.toml");
  EXPECT_EQ(ReasonOf(dir_ / "link.toml"), "the vehicle file does not exist");
}

TEST_F(InputFileTest, AnUnreadableFileGivesTheOperatingSystemsReason) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads every file: no permission to deny";
  const fs::path file = dir_ / "secret.toml";
  std::ofstream(file) << "name = \"x\"\n";
  fs::permissions(file, fs::perms::none);
  EXPECT_EQ(ReasonOf(file), "the vehicle file cannot be opened: Permission denied");
}

TEST_F(InputFileTest, AUtf8ByteOrderMarkIsDroppedAndUtf16IsRefused) {
  std::ofstream(dir_ / "bom.toml", std::ios::binary) << "\xEF\xBB\xBFname = \"x\"\n";
  EXPECT_EQ(ReadInputText(dir_ / "bom.toml", "vehicle"), "name = \"x\"\n");
  std::ofstream(dir_ / "utf16.toml", std::ios::binary) << std::string("\xFF\xFEn\0a\0", 6);
  EXPECT_EQ(ReasonOf(dir_ / "utf16.toml"), "the vehicle file is UTF-16 text: save it as UTF-8");
  // Bytes are kept as they are otherwise (a NUL inside is the TOML parser's to refuse).
  std::ofstream(dir_ / "nul.toml", std::ios::binary) << std::string("a\0b", 3);
  EXPECT_EQ(ReadInputText(dir_ / "nul.toml", "vehicle"), std::string("a\0b", 3));
}

}  // namespace
}  // namespace vsopt::model
