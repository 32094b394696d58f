#pragma once
// The one error type for bad input files (vehicle, road, study, suite): it names the file, the key
// and the reason, and the command line turns it into one line on stderr and exit status 2.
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

}  // namespace vsopt
