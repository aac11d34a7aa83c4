// `casmf verify` cases of the heat carried by the computed Darcy flux (issue 16,
// docs/sph-model.md section 3.6): a 1D column between two drained faces, whose flux must equal
// k dh / L and whose temperature must follow the van Genuchten-Alves solution built from that
// flux, at grid Peclet numbers 0.5 and 5.
#include <filesystem>

#include "casmf/sph/simulation.hpp"
#include "casmf/sph/verification/darcy_reference.hpp"
#include "casmf/sph/verification/profile_reference.hpp"
#include "cli.hpp"

namespace casmf::cli {
namespace {

std::vector<CaseRow> sph_darcy(const std::string& out_dir, bool) {
  std::vector<CaseRow> rows;
  for (const char* name : {"darcy_advection_pe05", "darcy_advection_pe5"}) {
    auto m = sph::build_model(sph::load_scene(data_dir() + "/scenes/" + name + ".json"));
    sph::RunOptions ro;
    ro.progress = false;
    ro.out_dir = (std::filesystem::path(out_dir) / name).string();
    const sph::RunResult r = sph::run_with_references(*m, ro);
    const sph::DarcyColumnError q = sph::darcy_column_error(*m);
    auto add = [&](const std::string& what, double e, double tol, double secs,
                   const std::string& note) {
      rows.push_back(
          check_row(std::string("sph: ") + name + " " + what, e, tol, secs, e < tol, note));
    };
    add("q / (k dh/L)", q.max_rel, 1e-6, r.wall_s,
        "max over particles of |q - k dh/L| / (k dh/L), k dh/L = " + std::to_string(q.q_expected) +
            " m/s");
    // the 1 % at both Peclet numbers (SSP-RK3 with the dispersion correction;
    // docs/sph-model.md sections 3.6 and 3.7)
    add("T e_inf", r.errors.empty() ? NAN : r.errors.back().e_inf, 1e-2, 0.0,
        "e_inf at t = " + std::to_string(m->scene.end_s) + " s against van Genuchten-Alves");
  }
  return rows;
}

const VerifyRegistrar darcy_ver({"sph_darcy", 54, sph_darcy});

}  // namespace
}  // namespace casmf::cli
