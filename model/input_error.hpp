#pragma once
// The one error type for bad input (vehicle, road, study, suite and result files, and command-line
// arguments): it names the file (or the option), the key and the reason, and the command line
// turns it into one line on stderr and exit status 2, before any work.
#include <stdexcept>
#include <string>

namespace vsopt {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string key, std::string reason)
      : std::runtime_error(file + ": " + key + ": " + reason),
        file_(std::move(file)),
        key_(std::move(key)),
        reason_(std::move(reason)) {}

  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::string key_;
  std::string reason_;
};

// A failure while writing an output (a full disk, a folder removed under the run): names the file
// and the operating system's reason; the command line turns it into one line on stderr and exit
// status 1 (the work was done, its output was not kept).
class OutputError : public std::runtime_error {
 public:
  OutputError(std::string file, std::string reason)
      : std::runtime_error(file + ": " + reason),
        file_(std::move(file)),
        reason_(std::move(reason)) {}

  const std::string& file() const { return file_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::string reason_;
};

}  // namespace vsopt
