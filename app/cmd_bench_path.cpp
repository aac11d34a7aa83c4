// casmf bench path FILE [--out DIR] [--quick]: work-precision of the implicit and explicit
// integrators against CVODE on the rate form; and the paths of `casmf reproduce`.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "casmf/driver/bench.hpp"
#include "casmf/driver/output.hpp"
#include "casmf/io/output.hpp"
#include "cli.hpp"

namespace casmf::cli {
namespace {

namespace fs = std::filesystem;

std::vector<driver::WorkPrecision> bench_one(const std::string& file, const std::string& out,
                                             bool quick, const std::vector<std::string>& argv) {
  const driver::PathSpec spec = driver::load_path(file);
  driver::BenchOptions bo;
  if (quick) {
    bo.increments = {10, 30, 100, 300};
    bo.explicit_tolerances = {1e-4, 1e-6};
    bo.reference.rtol = 1e-8;
    bo.reference.points_per_stage = 300;
  }
  const auto rows = driver::bench_path(spec, bo);
  make_output_dir(out);
  write_file_atomic((fs::path(out) / "work_precision.csv").string(),
                    driver::work_precision_csv(rows));
  Provenance prov("bench path", argv);
  for (const auto& f : spec.inputs) prov.add_input(f, out);
  nlohmann::json s;
  s["reference"] = {{"method", "CVODE BDF on casmf::rate_form"},
                    {"rtol", bo.reference.rtol},
                    {"points_per_stage", bo.reference.points_per_stage}};
  s["provenance"] = prov.finish();
  write_file_atomic((fs::path(out) / "summary.json").string(), s.dump(2) + "\n");
  driver::run_plot_script("plot_work_precision.py", {out});
  std::printf("%-9s %10s %9s %10s %11s %11s %11s %11s %11s\n", "method", "incr/stage", "tol",
              "time (s)", "max err q", "rms err q", "max err ev", "rms err ev", "fail si err");
  for (const auto& w : rows)
    std::printf("%-9s %10d %9.1e %10.4f %11.3e %11.3e %11.3e %11.3e %11.3e\n", w.method.c_str(),
                w.increments, w.tolerance, w.seconds, w.max_q, w.rms_q, w.max_ev, w.rms_ev,
                w.failure_si_error);
  return rows;
}

int bench(const std::vector<std::string>& argv) {
  const Args a = parse(argv, {"out"}, {"quick"});
  if (a.positional.size() != 1) throw UsageError("bench path needs one path file");
  const std::string file = a.positional[0];
  bench_one(file, a.option("out", default_out("bench", file)), a.flag("quick"), argv);
  return 0;
}

const BenchRegistrar reg({"path", "bench path FILE [--out DIR] [--quick]",
                          "implicit and explicit integrators against CVODE (work_precision.csv)",
                          bench});

// reproduce: the paper's paths, with the implicit integrator's error at 100 increments/stage
std::vector<CaseRow> reproduce_paths(const std::string& out_dir, bool quick) {
  std::vector<CaseRow> rows;
  for (const char* name : {"fig5_path_a", "fig6_path_b", "fig9_simple_shear_s1",
                           "fig9_simple_shear_s2", "fig9_simple_shear_s3", "table2_drained_m5C"}) {
    const std::string file = data_dir() + "/paths/" + name + ".json";
    const std::string dir = (fs::path(out_dir) / name).string();
    const driver::PathSpec spec = driver::load_path(file);
    const driver::PathResult r = driver::run_path(spec);
    driver::write_path_outputs(spec, r, dir, "reproduce", {file}, !quick);
    CaseRow c;
    c.name = std::string("path ") + name;
    c.seconds = r.seconds;
    c.pass = !(r.failed && r.failure_is_error);
    if (r.failed) c.note = "failure at si = " + std::to_string(r.failure_si) + " Pa";
    rows.push_back(c);
    if (std::string(name).rfind("fig9", 0) == 0) continue;
    driver::BenchOptions bo;
    bo.increments = {100};
    bo.explicit_tolerances = {};
    if (quick) {
      bo.reference.rtol = 1e-8;
      bo.reference.points_per_stage = 300;
    }
    const auto wp = driver::bench_path(spec, bo);
    CaseRow e;
    e.name = std::string("path ") + name + ": implicit 100/stage vs CVODE";
    e.error = std::max(wp[1].max_q, wp[1].max_ev);
    e.tolerance = 1e-3;
    e.seconds = wp[0].seconds + wp[1].seconds;
    e.pass = e.error < e.tolerance;
    e.note = "max of normalised max errors in q and ev";
    rows.push_back(e);
  }
  return rows;
}

const ReproduceRegistrar rep({"paths", 20, reproduce_paths});

}  // namespace
}  // namespace casmf::cli
