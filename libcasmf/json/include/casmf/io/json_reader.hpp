// Checked access to JSON objects: every read names the file and the key path on failure, and
// unknown keys are rejected, so that a misspelt key never silently takes a default.
#pragma once
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "casmf/io/input_error.hpp"

namespace casmf {

class JsonReader {
 public:
  JsonReader(const nlohmann::json& j, std::string file, std::string prefix = "");
  const nlohmann::json& json() const { return j_; }
  const std::string& file() const { return file_; }
  std::string key(const std::string& k) const { return prefix_.empty() ? k : prefix_ + "." + k; }

  bool has(const std::string& k) const;
  // A number; `what` says what it is and its unit, e.g. "a pressure (Pa)".
  double number(const std::string& k, const std::string& what) const;
  double number(const std::string& k, const std::string& what, double fallback) const;
  double positive(const std::string& k, const std::string& what) const;
  int integer(const std::string& k, const std::string& what) const;
  int integer(const std::string& k, const std::string& what, int fallback) const;
  bool boolean(const std::string& k) const;
  bool boolean(const std::string& k, bool fallback) const;
  std::string string(const std::string& k, const std::string& what) const;
  std::string string(const std::string& k, const std::string& what,
                     const std::string& fallback) const;
  // A string that must be one of `names`, as its index in them: a missing key, or another
  // string, fails with 'expected "a" or "b", got "c"'.
  std::size_t choice(const std::string& k, const std::vector<std::string>& names) const;
  std::size_t choice(const std::string& k, const std::vector<std::string>& names,
                     const std::string& fallback) const;
  JsonReader object(const std::string& k) const;
  // Rejects keys not in `allowed`; a temperature key without unit suffix gets a hint.
  void only(const std::set<std::string>& allowed) const;
  [[noreturn]] void fail(const std::string& k, const std::string& what) const;

 private:
  // The value at k; a missing key fails with "missing: expected <what>".
  const nlohmann::json& at(const std::string& k, const std::string& what = "") const;
  const nlohmann::json& j_;
  std::string file_, prefix_;
};

// Reads a JSON file (comments allowed); a syntax error names the file and position.
nlohmann::json read_json_file(const std::string& path);

}  // namespace casmf
