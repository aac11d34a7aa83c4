// Runs registered cases (reproduce / verify) and prints one table.
#pragma once
#include <string>
#include <vector>

#include "cli.hpp"

namespace casmf::cli {
// Returns the exit code: 0 if every row passes, 1 otherwise. Writes DIR/<csv_name>.
int run_cases(const std::string& command, std::vector<Case> cases, const std::string& out_dir,
              bool quick, const std::string& csv_name, const std::vector<std::string>& argv,
              const std::string& only);
}  // namespace casmf::cli
