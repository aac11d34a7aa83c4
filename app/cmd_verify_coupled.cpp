// `casmf verify` / `casmf reproduce` cases of the coupled THM solver: Terzaghi (explicit pore
// water with an artificial Kl, and TPI with incompressible water) and the thermo-elastic
// consolidation of the paper's 5.4 (TPI, incompressible; and implicit water with Kl = n M in the
// undrained split), against their closed forms (docs/consolidation-references.md).
// Full: the scenes as given (Tv up to 2, 2 and 10; the thermo-elastic one at dx = 0.1 m);
// quick: up to Tv = 0.25 (Terzaghi) and 0.5 (thermo-elastic) at dx = 0.1 m.
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "casmf/sph/mechanics.hpp"
#include "casmf/sph/simulation.hpp"
#include "casmf/sph/verification/profile_reference.hpp"
#include "casmf/sph/verification/thaw_column_check.hpp"
#include "cli.hpp"
#include "sph_figures.hpp"
#include "verify_scene.hpp"

namespace casmf::cli {
namespace {

bool m_thermo(const char* name) {
  return std::string(name).rfind("thermoelastic_consolidation", 0) == 0;
}

std::vector<CaseRow> sph_coupled(const std::string& out_dir, bool quick) {
  std::vector<CaseRow> rows;
  struct Spec {
    const char* name;
    double c_v;       // m^2/s, for the quick end time
    double Tv_quick;  // the Terzaghi columns (explicit solid steps, 70 % of the quick time at
                      // Tv 0.5) stop at 0.25; the thermo-elastic ones at 0.5
  };
  for (const Spec& sp : {Spec{"terzaghi_explicit", 2.6214, 0.25}, Spec{"terzaghi", 5.2429, 0.25},
                         Spec{"thermoelastic_consolidation", 5.2429, 0.5},
                         Spec{"thermoelastic_consolidation_implicit", 2.6212, 0.5}}) {
    sph::SceneOverrides o;
    if (quick) {
      o.dx = 0.1;
      o.end_s = sp.Tv_quick * 49.0 / sp.c_v;
    } else if (m_thermo(sp.name)) {
      o.dx = 0.1;  // the scenes' dx 0.05 to Tv = 10 takes about an hour: `casmf sph` runs it
    }
    auto m = sph::build_model(
        sph::load_scene(data_dir() + "/scenes/" + std::string(sp.name) + ".json", o));
    sph::RunOptions ro;
    ro.progress = false;
    ro.out_dir = (std::filesystem::path(out_dir) / sp.name).string();
    const sph::RunResult r = sph::run_with_references(*m, ro);
    sph_figures(*m, ro.out_dir);
    const nlohmann::json summary = nlohmann::json::parse(r.summary);
    const auto& c = summary.at("consolidation_reference");
    const std::string note = "max over Tv up to " +
                             std::to_string(c.at("errors").back().at("Tv").get<double>()) +
                             ", dx = " + std::to_string(m->scene.dx) + " m";
    auto add = [&](const std::string& what, double e, double secs, double tol = 0.02) {
      CaseRow row;
      row.name = std::string("sph: ") + sp.name + " " + what;
      row.error = e;
      row.tolerance = tol;
      row.seconds = secs;
      row.pass = e < row.tolerance;
      row.note = note;
      rows.push_back(row);
    };
    add("pl / q", c.at("max_e_pl").get<double>(), r.wall_s);
    // the implicit column's settlement scale is a third of the others' and its fixed bottom's
    // first-order offset weighs three times more: 2.5 % at dx 0.1 (docs/reproduce-report.md,
    // "The settlement of the implicit column")
    const bool implicit = std::string(sp.name) == "thermoelastic_consolidation_implicit";
    add("uy / settlement", c.at("max_e_uy").get<double>(), 0.0, implicit ? 0.03 : 0.02);
    if (c.contains("max_e_T")) add("T / dT", c.at("max_e_T").get<double>(), 0.0);
  }
  return rows;
}

// The quick thaw slopes (paper 5.5, qualitative): each run's figures and the failure monitor.
// There is no reference; a row passes when the run completes, and reports the largest surface
// displacement (m) with the failure time in its note. --quick: the first 600 s (one output).
std::vector<CaseRow> sph_slopes(const std::string& out_dir, bool quick) {
  std::vector<CaseRow> rows;
  for (const char* name : {"slope_clay_quick", "slope_sand_quick"}) {
    sph::SceneOverrides o;
    if (quick) o.end_s = 600.0;
    auto m = sph::build_model(sph::load_scene(data_dir() + "/scenes/" + name + ".json", o));
    sph::RunOptions ro;
    ro.progress = false;
    ro.out_dir = (std::filesystem::path(out_dir) / name).string();
    const sph::RunResult r = sph::run_with_references(*m, ro);
    sph_figures(*m, ro.out_dir);
    double u_max = 0.0;
    const auto& F = m->mech->fields();
    for (std::size_t i = 0; i < m->P().n_real; ++i)
      u_max = std::max(u_max, std::hypot(F.u[0][i], F.u[1][i]));
    const nlohmann::json summary = nlohmann::json::parse(r.summary);
    const auto& f = summary.at("coupled").at("failure");
    CaseRow row;
    row.name = std::string("sph: ") + name + " largest |u| (m)";
    row.error = u_max;
    row.tolerance = NAN;
    row.seconds = r.wall_s;
    row.pass = true;
    row.note = "qualitative; failure at " +
               (f.at("failure_time_s").is_null()
                    ? std::string("none")
                    : std::to_string(f.at("failure_time_s").get<double>() / 3600.0) + " h") +
               " of " + std::to_string(m->scene.end_s / 3600.0) + " h simulated";
    rows.push_back(row);
  }
  return rows;
}

// Thaw consolidation (Morgenstern and Nixon; docs/thaw-mechanism.md section 13.4): the columns
// at R = 0.3, 1 and 3 (dx 0.1, to X = 3 m; about 3 to 10 minutes each on one thread) run
// coupled, then the rows F (front within dx of alpha sqrt(t)), U (u at the front within 5 %),
// P (profile within 5 % of gamma' X), S (settlement within 5 %) at each output time and T (the
// overburden transferred at thaw within one row of particles). --quick: the 1.2 m column at dx
// 0.2, R = 1, to X = 1 m (seconds).
std::vector<CaseRow> sph_thaw_columns(const std::string& out_dir, bool quick) {
  namespace ver = sph::verification;
  std::vector<CaseRow> rows;
  const double alpha = 0.4965;  // the scenes' Neumann thaw coefficient (m/s^0.5, section 7)
  const std::vector<const char*> names =
      quick ? std::vector<const char*>{"thaw_consolidation_r1_quick"}
            : std::vector<const char*>{"thaw_consolidation_r03", "thaw_consolidation_r1",
                                       "thaw_consolidation_r3"};
  for (const char* name : names) {
    VerifySceneRun run;
    if (!run_verify_scene(name, out_dir, rows, run)) continue;
    const sph::Model* m = run.model.get();
    const ver::ThawColumnCheck c = ver::check_thaw_column(m->scene, run.out_dir, alpha);
    const double R = ver::thaw_column_closed_form(m->scene, alpha).R();
    auto add = [&](const std::string& what, double e, double tol, bool pass, double secs,
                   const std::string& note) {
      rows.push_back(check_row(
          std::string("sph: ") + name + " " + what, e, tol, secs, pass,
          "R = " + std::to_string(R) + ", dx = " + std::to_string(m->scene.dx) + " m, " + note));
    };
    double secs = run.result.wall_s;
    for (const ver::ThawSnapshotResult& s : c.snapshots) {
      const std::string at =
          "t = " + std::to_string(s.t) + " s (X = " + std::to_string(s.front_ref) + " m)";
      add("front / dx " + at, std::abs(s.front_error_dx), 1.0, s.front_ok, secs, "");
      secs = 0.0;
      add("u(X) rel. " + at, std::abs(s.u_front_error), 0.05, s.u_ok, 0.0,
          "u " + std::to_string(s.u_front) + " Pa vs " + std::to_string(s.u_front_ref));
      add("profile / gamma' X " + at, s.profile_error, 0.05, s.profile_ok, 0.0, "");
      add("settlement rel. " + at, std::abs(s.settlement_error), 0.05, s.settlement_ok, 0.0,
          std::to_string(s.settlement) + " m vs " + std::to_string(s.settlement_ref));
    }
    add("transfer (N/m)", std::abs(c.transfer - c.transfer_ref), c.transfer_tol, c.transfer_ok, 0.0,
        std::to_string(c.transfers) + " particles, " + std::to_string(c.transfer) + " vs " +
            std::to_string(c.transfer_ref));
  }
  return rows;
}

const VerifyRegistrar thaw_ver({"sph_thaw_columns", 54, sph_thaw_columns});
const VerifyRegistrar coupled_ver({"sph_coupled", 52, sph_coupled});
const ReproduceRegistrar slopes_rep({"sph_slopes", 53, sph_slopes});
const ReproduceRegistrar coupled_rep({"sph_coupled", 52, sph_coupled});

}  // namespace
}  // namespace casmf::cli
