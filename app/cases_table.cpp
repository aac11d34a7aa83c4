#include "cases_table.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <map>

#include "case_report.hpp"
#include "casmf/io/json_reader.hpp"
#include "casmf/io/output.hpp"
#include "casmf/io/plot.hpp"

#ifndef CASMF_APP_SCRIPTS_DIR
#define CASMF_APP_SCRIPTS_DIR "app/scripts"
#endif

namespace casmf::cli {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string clock_text(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char b[32];
  const long t = std::lround(s);
  std::snprintf(b, sizeof b, "%ld:%02ld", t / 60, t % 60);
  return b;
}

// Expected wall time of a case (s) for the ETA: the previous run's in this folder when it ran
// in the same mode, else estimates from the development machine.
std::map<std::string, double> expected_seconds(const fs::path& dir, const std::string& command,
                                               bool quick) {
  // one thread, the runs of 18 Dec 2026 on the shared machine scaled to their CPU time (quick
  // 110 s, full 520 s in all)
  std::map<std::string, double> e =
      quick
          ? std::map<std::string, double>{{"library_demo", 0.1}, {"paths", 1},
                                          {"calibration", 4},    {"sph_heat", 11},
                                          {"sph_mechanics", 3},  {"sph_coupled", 63},
                                          {"sph_slopes", 29}}
          : std::map<std::string, double>{
                {"library_demo", 0.3}, {"paths", 14},        {"calibration", 29}, {"sph_heat", 23},
                {"sph_mechanics", 14}, {"sph_coupled", 294}, {"sph_slopes", 144}};
  try {
    const fs::path prev = dir / "summary.json";
    if (!fs::exists(prev)) return e;
    const nlohmann::json j = read_json_file(prev.string());
    if (j.value("command", "") != command || j.value("quick", !quick) != quick) return e;
    for (const auto& s : j.at("sections")) e[s.at("name")] = s.at("seconds").get<double>();
  } catch (const std::exception&) {
  }
  return e;
}

// Runs one case; a case that throws gives one FAIL row with the message.
std::vector<CaseRow> run_one(const Case& c, const std::string& dir, bool quick) {
  try {
    return c.run(dir, quick);
  } catch (const std::exception& e) {
    CaseRow r;
    r.name = c.name + ": the case stopped";
    r.error = NAN;
    r.tolerance = NAN;
    r.pass = false;
    r.note = e.what();
    return {r};
  }
}

// Draws the figures a quick run skips and those only the report shows (app/scripts), with the
// project's one plot launcher (casmf/io/plot.hpp).
void draw_missing_figures(const std::string& dir) {
  const std::string script = std::string(CASMF_APP_SCRIPTS_DIR) + "/report_figures.py";
  if (!casmf::run_plot(script, {dir}))
    std::fprintf(stderr,
                 "note: report_figures.py did not run; the report has the runs' figures only\n");
}

void print_table(const Report& rep) {
  std::printf("%-62s %5s %11s %10s %9s  %s\n", "case", "", "error", "tolerance", "time (s)",
              "note");
  for (const ReportRow& x : rep.rows) {
    const CaseRow& r = x.row;
    std::printf("%-62s %5s %11s %10s %9s  %s\n", r.name.c_str(), status_name(x.status),
                fmt_number(r.error).c_str(),
                x.status == RowStatus::info ? "" : fmt_number(r.tolerance).c_str(),
                std::isnan(r.seconds) ? "" : fmt_number(r.seconds).c_str(), r.note.c_str());
  }
}
}  // namespace

int run_cases(const std::string& command, std::vector<Case> cases, const std::string& out_dir,
              bool quick, const std::string& csv_name, const std::vector<std::string>& argv,
              const std::string& only) {
  std::stable_sort(cases.begin(), cases.end(),
                   [](const Case& a, const Case& b) { return a.order < b.order; });
  if (!only.empty())
    cases.erase(
        std::remove_if(cases.begin(), cases.end(),
                       [&](const Case& c) { return c.name.find(only) == std::string::npos; }),
        cases.end());
  if (cases.empty()) throw UsageError(command + ": no case matches --only " + only);
  const fs::path dir(out_dir);
  const auto expect = expected_seconds(dir, command, quick);
  make_output_dir(out_dir);
  Provenance prov(command, argv);
  Report rep;
  rep.command = command;
  rep.quick = quick;
  const auto t_start = Clock::now();
  double expected_left = 0.0;
  for (const Case& c : cases) expected_left += expect.count(c.name) ? expect.at(c.name) : 30.0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    const double elapsed = std::chrono::duration<double>(Clock::now() - t_start).count();
    std::fprintf(stderr, "[%s] case %zu of %zu: %s; elapsed %s, ETA %s\n", command.c_str(), k + 1,
                 cases.size(), c.name.c_str(), clock_text(elapsed).c_str(),
                 clock_text(expected_left).c_str());
    const auto t0 = Clock::now();
    const std::vector<CaseRow> r = run_one(c, (dir / c.name).string(), quick);
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    expected_left -= expect.count(c.name) ? expect.at(c.name) : 30.0;
    expected_left = std::max(expected_left, 0.0);
    rep.sections.push_back({c.name, dt});
    std::fprintf(stderr, "[%s] case %zu of %zu: %s done in %.1f s\n", command.c_str(), k + 1,
                 cases.size(), c.name.c_str(), dt);
    for (CaseRow row : r) {
      if (!(row.seconds > 0.0)) row.seconds = NAN;  // computed from the run of the row above
      rep.rows.push_back({c.name, row, classify(row)});
    }
  }
  rep.total_seconds = std::chrono::duration<double>(Clock::now() - t_start).count();
  draw_missing_figures(out_dir);
  write_file_atomic((dir / csv_name).string(), report_csv(rep));
  write_file_atomic((dir / "report.md").string(), report_markdown(rep, out_dir));
  write_file_atomic((dir / "report.html").string(), report_html(rep, out_dir));
  const Counts n = count(rep.rows);
  nlohmann::json sections = nlohmann::json::array();
  for (const SectionTime& s : rep.sections)
    sections.push_back({{"name", s.section}, {"seconds", s.seconds}});
  nlohmann::json summary = {{"command", command},      {"quick", quick},
                            {"rows", rep.rows.size()}, {"pass", n.pass},
                            {"fail", n.fail},          {"info", n.info},
                            {"all_pass", n.fail == 0}, {"seconds", rep.total_seconds},
                            {"sections", sections},    {"provenance", prov.finish()}};
  write_file_atomic((dir / "summary.json").string(), summary.dump(2) + "\n");
  print_table(rep);
  std::printf("\n%s: %zu rows: %d pass, %d FAIL, %d info; %.1f s; %s; report in %s\n",
              command.c_str(), rep.rows.size(), n.pass, n.fail, n.info, rep.total_seconds,
              n.fail ? "SOME FAIL" : "every check passes", (dir / "report.html").string().c_str());
  return n.fail ? 1 : 0;
}

}  // namespace casmf::cli
