// Outputs that are never half-written, and the provenance block of every summary.json.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace casmf {

// Writes `content` to `path` through a temporary file in the same folder and a rename.
void write_file_atomic(const std::string& path, const std::string& content);
// Creates the output folder (and parents); throws InputError when it cannot.
void make_output_dir(const std::string& dir);
// SHA-256 of a file's bytes, lower-case hex ("" if unreadable).
std::string sha256_file(const std::string& path);
std::string sha256_hex(const std::string& bytes);

// Provenance: version, commit, build type, threads, seeds, input hashes, start and end time.
class Provenance {
 public:
  Provenance(std::string command, std::vector<std::string> argv);
  void add_input(const std::string& path, const std::string& copy_into_dir = "");
  void set_seed(const std::string& name, unsigned long long seed);
  void set_threads(int n) { threads_ = n; }
  nlohmann::json finish() const;  // stamps the end time

 private:
  std::string command_;
  std::vector<std::string> argv_;
  std::string start_;
  int threads_ = 1;
  nlohmann::json inputs_ = nlohmann::json::array();
  nlohmann::json seeds_ = nlohmann::json::object();
};

std::string iso_time_now();
std::string casmf_version();
std::string casmf_git_commit();

}  // namespace casmf
