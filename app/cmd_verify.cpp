// casmf verify [--quick] [--only NAME] [--out DIR]: the verification catalogue, one table.
#include "cases_table.hpp"
#include "cli.hpp"

namespace casmf::cli {
namespace {
int run(const std::vector<std::string>& argv) {
  const Args a = parse(argv, {"out", "only"}, {"quick"});
  if (!a.positional.empty()) throw UsageError("verify takes no positional arguments");
  return run_cases("verify", verify_cases(), a.option("out", "out/verify"), a.flag("quick"),
                   "verify.csv", argv, a.option("only", ""));
}
const CommandRegistrar reg({"verify", "verify [--quick] [--only NAME] [--out DIR]",
                            "run the verification cases: error, tolerance, time, pass", run});
}  // namespace
}  // namespace casmf::cli
