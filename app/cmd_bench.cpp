// casmf bench WHAT [...]: benchmarks registered by the rooms (material, path, sph).
#include <cstdio>

#include "cli.hpp"

namespace casmf::cli {
namespace {
int run(const std::vector<std::string>& argv) {
  if (argv.empty()) {
    std::string list;
    for (const auto& [n, c] : bench_targets()) list += " " + n;
    throw UsageError("bench needs a target:" + list);
  }
  auto it = bench_targets().find(argv[0]);
  if (it == bench_targets().end()) throw UsageError("unknown bench target '" + argv[0] + "'");
  return it->second.run(std::vector<std::string>(argv.begin() + 1, argv.end()));
}
const CommandRegistrar reg({"bench", "bench TARGET [...] (casmf bench with no target lists them)",
                            "speed against error: rates.csv or work_precision.csv, PNG figures",
                            run});
}  // namespace
}  // namespace casmf::cli
