// casmf reproduce [--quick] [--only NAME] [--out DIR]: the paper's cases, one table.
#include "cases_table.hpp"
#include "cli.hpp"

namespace casmf::cli {
namespace {
int run(const std::vector<std::string>& argv) {
  const Args a = parse(argv, {"out", "only"}, {"quick"});
  if (!a.positional.empty()) throw UsageError("reproduce takes no positional arguments");
  return run_cases("reproduce", reproduce_cases(), a.option("out", "out/reproduce"),
                   a.flag("quick"), "reproduce.csv", argv, a.option("only", ""));
}
const CommandRegistrar reg({"reproduce", "reproduce [--quick] [--only NAME] [--out DIR]",
                            "run the paper's cases and tie them together in report.md", run});
}  // namespace
}  // namespace casmf::cli
