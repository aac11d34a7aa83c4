// Bad input: names the file, the key and what was expected. Commands exit with code 3.
#pragma once
#include <stdexcept>
#include <string>

namespace casmf {

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& key, const std::string& what)
      : std::runtime_error(file + ": " + (key.empty() ? "" : key + ": ") + what),
        file_(file),
        key_(key) {}
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_, key_;
};

// Exit codes shared by every subcommand.
enum ExitCode { kExitOk = 0, kExitNumerical = 1, kExitUsage = 2, kExitBadInput = 3 };

}  // namespace casmf
