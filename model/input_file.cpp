#include "model/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace vsopt::model {
namespace {

// What a file of this mode is, when it is not a regular file.
std::optional<std::string> NotRegular(mode_t mode) {
  if (S_ISREG(mode)) return std::nullopt;
  if (S_ISDIR(mode)) return "is a directory, not a file";
  if (S_ISFIFO(mode)) return "is a FIFO (named pipe), not a file: vsopt reads files whole";
  if (S_ISSOCK(mode)) return "is a socket, not a file";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "is a device, not a file";
  return "is not a regular file";
}

std::string OsReason(int error) { return std::strerror(error); }

// The file opened for reading, or the reason it cannot be; -1 with `why` set on failure.
int OpenRegular(const std::filesystem::path& file, std::string& why) {
  struct stat before {};
  if (::stat(file.c_str(), &before) != 0) {
    why = errno == ENOENT ? "does not exist" : "cannot be opened: " + OsReason(errno);
    return -1;
  }
  if (auto what = NotRegular(before.st_mode)) {
    why = *what;
    return -1;
  }
  // O_NONBLOCK: if the path was swapped for a FIFO since the stat, the open still returns at
  // once (and fstat refuses it).
  const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    why = "cannot be opened: " + OsReason(errno);
    return -1;
  }
  struct stat after {};
  if (::fstat(fd, &after) != 0 || NotRegular(after.st_mode)) {
    why = NotRegular(after.st_mode).value_or("cannot be opened: " + OsReason(errno));
    ::close(fd);
    return -1;
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  return fd;
}

}  // namespace

std::string QuotedPath(const std::filesystem::path& path) {
  std::string quoted(1, '\'');
  quoted += path.string();
  quoted += '\'';
  return quoted;
}

std::optional<std::string> InputFileProblem(const std::filesystem::path& file) {
  std::string why;
  const int fd = OpenRegular(file, why);
  if (fd < 0) return why;
  ::close(fd);
  return std::nullopt;
}

void RequireInputFile(const std::filesystem::path& file, std::string_view kind) {
  if (auto why = InputFileProblem(file)) {
    throw InputError(file.string(), "(file)", "the " + std::string(kind) + " file " + *why);
  }
}

std::string ReadInputText(const std::filesystem::path& file, std::string_view kind) {
  const std::string what = "the " + std::string(kind) + " file ";
  std::string why;
  const int fd = OpenRegular(file, why);
  if (fd < 0) throw InputError(file.string(), "(file)", what + why);
  std::string text;
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      throw InputError(file.string(), "(file)", what + "cannot be read: " + OsReason(error));
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.size() > kMaxTextInputBytes) {
      ::close(fd);
      throw InputError(file.string(), "(file)",
                       what + "is larger than " + std::to_string(kMaxTextInputBytes >> 20) +
                           " MB: not a " + std::string(kind) + " file");
    }
  }
  ::close(fd);
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  // Editors' "Unicode" is UTF-16 (a byte-order mark FF FE or FE FF): say so rather than report
  // its bytes as a syntax error.
  if (text.rfind("\xFF\xFE", 0) == 0 || text.rfind("\xFE\xFF", 0) == 0) {
    throw InputError(file.string(), "(file)", what + "is UTF-16 text: save it as UTF-8");
  }
  return text;
}

}  // namespace vsopt::model
