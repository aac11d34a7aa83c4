#include "cases_table.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "casmf/io/output.hpp"

namespace casmf::cli {

int run_cases(const std::string& command, std::vector<Case> cases, const std::string& out_dir,
              bool quick, const std::string& csv_name, const std::vector<std::string>& argv,
              const std::string& only) {
  std::stable_sort(cases.begin(), cases.end(),
                   [](const Case& a, const Case& b) { return a.order < b.order; });
  make_output_dir(out_dir);
  Provenance prov(command, argv);
  std::vector<CaseRow> rows;
  for (const Case& c : cases) {
    if (!only.empty() && c.name.find(only) == std::string::npos) continue;
    std::fprintf(stderr, "[%s] %s ...\n", command.c_str(), c.name.c_str());
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<CaseRow> r = c.run((std::filesystem::path(out_dir) / c.name).string(), quick);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (auto& row : r) {
      if (row.seconds == 0.0) row.seconds = dt / double(r.size());
      rows.push_back(row);
    }
  }
  std::ostringstream csv, md;
  csv << "case,error,tolerance,seconds,pass,note\n";
  md << "# casmf " << command << (quick ? " --quick" : "") << "\n\n"
     << "| case | error | tolerance | time (s) | pass | note |\n|---|---|---|---|---|---|\n";
  std::printf("%-46s %12s %12s %10s %5s  %s\n", "case", "error", "tolerance", "time (s)", "pass",
              "note");
  bool all = true;
  for (const CaseRow& r : rows) {
    all = all && r.pass;
    std::printf("%-46s %12.3e %12.3e %10.3f %5s  %s\n", r.name.c_str(), r.error, r.tolerance,
                r.seconds, r.pass ? "yes" : "NO", r.note.c_str());
    csv << r.name << "," << r.error << "," << r.tolerance << "," << r.seconds << ","
        << (r.pass ? "yes" : "no") << ",\"" << r.note << "\"\n";
    md << "| " << r.name << " | " << r.error << " | " << r.tolerance << " | " << r.seconds << " | "
       << (r.pass ? "yes" : "**no**") << " | " << r.note << " |\n";
  }
  const auto dir = std::filesystem::path(out_dir);
  write_file_atomic((dir / csv_name).string(), csv.str());
  write_file_atomic((dir / "report.md").string(), md.str());
  nlohmann::json summary = {
      {"rows", rows.size()}, {"all_pass", all}, {"provenance", prov.finish()}};
  write_file_atomic((dir / "summary.json").string(), summary.dump(2) + "\n");
  std::printf("\n%s: %zu rows, %s; table in %s\n", command.c_str(), rows.size(),
              all ? "all pass" : "SOME FAIL", (dir / csv_name).string().c_str());
  return all ? 0 : 1;
}

}  // namespace casmf::cli
