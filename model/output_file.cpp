#include "model/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

namespace vsopt::model {
namespace fs = std::filesystem;

namespace {

std::string OsReason(int error) { return std::strerror(error); }

// The folder a file goes into ("." for a bare name).
fs::path FolderOf(const fs::path& file) {
  const fs::path parent = file.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

// Can a file be created in `folder`? The OS reason when not. Creates and removes a probe file:
// permission bits alone do not say (root, read-only mounts, full inode tables).
std::optional<std::string> ProbeWritable(const fs::path& folder) {
  fs::path probe;
  try {
    const int fd = CreateTemporaryBeside(folder / ".vsopt-write-probe", probe);
    ::close(fd);
  } catch (const OutputError& e) {
    return e.reason();
  }
  ::unlink(probe.c_str());
  return std::nullopt;
}

}  // namespace

int CreateTemporaryBeside(const fs::path& file, fs::path& temporary) {
  const std::string base = file.string() + ".tmp" + std::to_string(::getpid());
  for (int attempt = 0; attempt < 100; ++attempt) {
    temporary = attempt == 0 ? fs::path(base) : fs::path(base + "." + std::to_string(attempt));
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) return fd;
    if (errno != EEXIST) {
      throw OutputError(file.string(), "cannot create a file in " + FolderOf(file).string() + ": " +
                                           OsReason(errno));
    }
  }
  throw OutputError(file.string(), "cannot create a temporary file beside it (100 exist)");
}

bool WriteAllAndSync(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  return ::fsync(fd) == 0;
}

void WriteFileAtomically(const fs::path& file, std::string_view bytes, std::string_view kind) {
  fs::path temporary;
  const int fd = CreateTemporaryBeside(file, temporary);
  const std::string what = "cannot write the " + std::string(kind) + ": ";
  const bool written = WriteAllAndSync(fd, bytes);
  const int write_error = errno;
  const bool closed = ::close(fd) == 0;
  const int close_error = errno;
  if (!written || !closed) {
    ::unlink(temporary.c_str());
    throw OutputError(file.string(), what + OsReason(written ? close_error : write_error));
  }
  if (::rename(temporary.c_str(), file.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    throw OutputError(file.string(), what + OsReason(error));
  }
}

bool SameFile(const fs::path& a, const fs::path& b) {
  std::error_code error;
  if (fs::exists(a, error) && fs::exists(b, error)) return fs::equivalent(a, b, error);
  return fs::weakly_canonical(fs::absolute(a), error) ==
         fs::weakly_canonical(fs::absolute(b), error);
}

std::optional<std::string> OutputFileProblem(const fs::path& file,
                                             std::span<const fs::path> inputs) {
  if (file.empty()) return "empty path";
  std::error_code error;
  const fs::file_status status = fs::status(file, error);
  if (fs::is_directory(status)) return "is a directory (give a file name)";
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    return "exists and is not a regular file (a FIFO or a device is not replaced)";
  }
  const fs::path folder = FolderOf(file);
  const fs::file_status folder_status = fs::status(folder, error);
  if (!fs::exists(folder_status)) return "its folder " + folder.string() + " does not exist";
  if (!fs::is_directory(folder_status)) return folder.string() + " is not a folder";
  for (const fs::path& input : inputs) {
    if (input.empty()) continue;  // an input not given (optimise --problem has no study)
    if (SameFile(file, input)) return "is also an input (" + input.string() + ")";
  }
  if (auto why = ProbeWritable(folder)) return *why;
  return std::nullopt;
}

std::optional<std::string> OutputFolderProblem(const fs::path& folder) {
  if (folder.empty()) return "empty path";
  std::error_code error;
  fs::path existing = fs::absolute(folder, error);
  const fs::file_status status = fs::status(existing, error);
  if (fs::is_regular_file(status)) return "is a file, not a folder";
  if (fs::exists(status) && !fs::is_directory(status)) return "exists and is not a folder";
  // The nearest folder that exists: where the first missing one would be created.
  while (!fs::exists(existing, error) && existing.has_relative_path()) {
    existing = existing.parent_path();
  }
  if (!fs::is_directory(existing, error)) return existing.string() + " is not a folder";
  if (auto why = ProbeWritable(existing)) return *why;
  return std::nullopt;
}

}  // namespace vsopt::model
