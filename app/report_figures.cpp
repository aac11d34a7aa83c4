// The figures of each report section and what their captions say (docs/reproduce-report.md).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "case_report.hpp"

namespace casmf::cli {
namespace fs = std::filesystem;

namespace {
// What a figure file shows, by its file name (fields_<name>.png by prefix).
std::string figure_what(const std::string& section, const std::string& file) {
  static const std::map<std::string, std::string> known = {
      {"p_si.png", "the path in the p*-si plane, coloured by stage"},
      {"e_lnp.png", "void ratio e against ln p*, by stage"},
      {"p_q.png",
       "the path in the p*-q plane with the reference (solid) and subloading (dotted) surfaces at "
       "the start and end of each stage"},
      {"stress_strain.png", "q and the volumetric strain against the deviatoric strain"},
      {"fit_q_ea.png",
       "q against the axial strain: synthetic data (markers; filled fitted, open predicted) "
       "against the fitted model (lines)"},
      {"fit_ev_ea.png",
       "volumetric strain against the axial strain: synthetic data (markers; filled fitted, open "
       "predicted) against the fitted model (lines)"},
      {"simple_shear.png",
       "the SPH element's centre particle (markers) against `casmf path` on the same path (lines): "
       "p*, q and the shear stress against the shear strain"},
      {"consolidation.png",
       "SPH (markers) against the closed form (lines): T, uy and pl at the probes against Tv, and "
       "the centre-line profiles at the output times"},
      {"probes.png", "the probes' time series"},
  };
  if (const auto it = known.find(file); it != known.end()) return it->second;
  if (file == "profiles.png")
    return section == "sph_heat" ? "SPH temperature profiles (markers) against the reference "
                                   "(lines) at the output times"
                                 : "centre-line temperature profiles at the output times";
  if (file.rfind("fields_", 0) == 0 && file.size() > 11)
    return "the field " + file.substr(7, file.size() - 11) +
           " on the particles at the output times (one colour scale)";
  return "";
}

// rows of run `run`: the run's name as a whole word of the row name
bool row_of_run(const std::string& row, const std::string& run) {
  for (std::size_t p = row.find(run); p != std::string::npos; p = row.find(run, p + 1)) {
    const std::size_t e = p + run.size();
    const bool start = p == 0 || row[p - 1] == ' ';
    const bool end = e == row.size() || row[e] == ' ' || row[e] == ':';
    if (start && end) return true;
  }
  return false;
}

std::string errors_text(const std::string& section, const std::string& run,
                        const std::vector<ReportRow>& rows) {
  std::string s;
  int n = 0, more = 0;
  for (const ReportRow& r : rows) {
    if (r.section != section || !row_of_run(r.row.name, run)) continue;
    if (n == 6) {
      ++more;
      continue;
    }
    std::size_t from = r.row.name.find(run) + run.size();
    while (from < r.row.name.size() && (r.row.name[from] == ' ' || r.row.name[from] == ':')) ++from;
    const std::string what = r.row.name.substr(from);
    const bool bare = what.empty() && r.status == RowStatus::info && r.row.error == 0.0;
    if (n) s.append("; ");
    s.append(what.empty() ? std::string("the run") : what);
    if (!bare) s.append(" ").append(fmt_number(r.row.error));
    if (r.status != RowStatus::info)
      s.append(" (tolerance ")
          .append(fmt_number(r.row.tolerance))
          .append(", ")
          .append(status_name(r.status))
          .append(")");
    else
      s.append(" (info)");
    ++n;
  }
  if (more) s += "; and " + std::to_string(more) + " more rows in the table";
  return n ? s : "no row of the table refers to this run";
}
}  // namespace

std::string section_title(const std::string& section) {
  static const std::map<std::string, std::string> t = {
      {"library_demo", "The library: implicit integrator against the explicit reference"},
      {"paths",
       "Stress paths: paths a and b (paper Figs. 5-6), simple shear S1-S3 (Fig. 9), the drained "
       "Table 2 test"},
      {"calibration", "Calibration on synthetic Table 2 data (paper Fig. 7)"},
      {"sph_heat", "SPH heat, advection and freezing against their references (paper Figs. 10-17)"},
      {"sph_mechanics", "SPH simple shear S1-S3 against the stress-path driver (paper Fig. 9)"},
      {"sph_coupled",
       "SPH consolidation: Terzaghi and the thermo-elastic column against closed forms (paper "
       "Figs. 18-19)"},
      {"sph_slopes", "Thawing slopes, the quick scenes (paper Figs. 20-26, qualitative)"},
  };
  const auto it = t.find(section);
  return it == t.end() ? section : it->second;
}

std::vector<Figure> section_figures(const std::string& dir, const std::string& section,
                                    const std::vector<ReportRow>& rows) {
  std::vector<Figure> out;
  const fs::path root = fs::path(dir) / section;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return out;
  std::vector<fs::path> pngs;
  for (auto it = fs::recursive_directory_iterator(root, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (it->is_regular_file() && it->path().extension() == ".png" &&
        it->path().filename().string()[0] != '.')
      pngs.push_back(it->path());
  }
  std::sort(pngs.begin(), pngs.end());
  for (const fs::path& p : pngs) {
    const std::string what = figure_what(section, p.filename().string());
    if (what.empty()) continue;  // a file the report does not know (stale or another tool's)
    const std::string run = p.parent_path().filename().string();
    Figure f;
    f.path = fs::relative(p, dir).generic_string();
    f.caption = run + ": " + what + ". Errors: " + errors_text(section, run, rows) + ".";
    out.push_back(f);
  }
  return out;
}

}  // namespace casmf::cli
