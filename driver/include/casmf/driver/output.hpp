// Writing a path run: path.csv, summary.json (with provenance), copies of the inputs, figures.
#pragma once
#include <string>
#include <vector>

#include "casmf/driver/path.hpp"

namespace casmf::driver {

// Writes DIR/path.csv and DIR/summary.json atomically; copies the inputs into DIR; when `plots`,
// runs driver/scripts/plot_path.py with /usr/bin/python3 (says so once if matplotlib is missing).
// Returns the summary written.
nlohmann::json write_path_outputs(const PathSpec& spec, const PathResult& r, const std::string& dir,
                                  const std::string& command, const std::vector<std::string>& argv,
                                  bool plots);

// Runs a plotting script `script` (in driver/scripts) with arguments; false when python3 or
// matplotlib is unavailable (reported once per process on stderr).
bool run_plot_script(const std::string& script, const std::vector<std::string>& args);

}  // namespace casmf::driver
