// casmf path FILE.json [--out DIR] [--no-plots]: one element along a stress path.
#include <cstdio>

#include "casmf/driver/output.hpp"
#include "casmf/driver/path.hpp"
#include "casmf/io/input_error.hpp"
#include "cli.hpp"

namespace casmf::cli {
namespace {

int run(const std::vector<std::string>& argv) {
  const Args a = parse(argv, {"out"}, {"no-plots"});
  if (a.positional.size() != 1) throw UsageError("path needs exactly one path file");
  const std::string file = a.positional[0];
  const std::string out = a.option("out", default_out("path", file));
  // validation happens before any output is written
  const driver::PathSpec spec = driver::load_path(file);
  const driver::PathResult r = driver::run_path(spec);
  driver::write_path_outputs(spec, r, out, "path", argv_strings(argv), !a.flag("no-plots"));
  std::printf("casmf path %s: %ld increments, %ld Newton iterations, %.3f s -> %s\n", file.c_str(),
              r.rows.empty() ? 0L : r.rows.back().step, r.newton_iterations, r.seconds,
              out.c_str());
  if (r.failed) {
    std::printf(
        "  failure (loss of controllability) in stage %d at si = %.6g Pa (T = %.4f degC), "
        "%s\n  %s\n",
        r.failure_stage, r.failure_si, r.failure_T - 273.15,
        r.failure_is_error ? "not expected by the path file" : "expected (on_failure: stop)",
        r.failure_reason.c_str());
    if (r.failure_is_error) return kExitNumerical;
  }
  return kExitOk;
}

const CommandRegistrar reg({"path", "path FILE.json [--out DIR] [--no-plots]",
                            "single-element stress path: path.csv, summary.json, PNG figures",
                            run});

}  // namespace
}  // namespace casmf::cli
