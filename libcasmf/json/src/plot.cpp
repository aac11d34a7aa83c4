#include "casmf/io/plot.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace casmf {

std::string shell_quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) {
    if (c == '\'')
      o += "'\\''";
    else
      o.push_back(c);
  }
  o.push_back('\'');
  return o;
}

bool run_plot(const std::string& script_path, const std::vector<std::string>& args) {
  static int available = -1;
  const char* py = "/usr/bin/python3";
  if (available < 0) {
    const std::string probe = std::string(py) + " -c 'import matplotlib' >/dev/null 2>&1";
    available = std::filesystem::exists(py) && std::system(probe.c_str()) == 0;
    if (!available)
      std::fprintf(stderr, "casmf: matplotlib (for %s) is not available: no figures\n", py);
  }
  if (!available) return false;
  std::string cmd = py;
  cmd += ' ';
  cmd += shell_quote(script_path);
  for (const auto& a : args) {
    cmd += ' ';
    cmd += shell_quote(a);
  }
  cmd += " >/dev/null";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    const std::string name = std::filesystem::path(script_path).filename().string();
    std::fprintf(stderr, "casmf: %s exited with %d\n", name.c_str(), rc);
  }
  return rc == 0;
}

}  // namespace casmf
