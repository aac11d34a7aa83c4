// `casmf verify` / `casmf reproduce` cases of the coupled THM solver: Terzaghi (explicit pore
// water with an artificial Kl, and TPI with incompressible water) and the thermo-elastic
// consolidation of the paper's 5.4, against their closed forms (docs/consolidation-references.md).
// Full: the scenes as given (Tv up to 2, 2 and 10); quick: up to Tv = 0.5 at dx = 0.1 m.
#include <filesystem>

#include "casmf/sph/simulation.hpp"
#include "cli.hpp"

namespace casmf::cli {
namespace {

std::vector<CaseRow> sph_coupled(const std::string& out_dir, bool quick) {
  std::vector<CaseRow> rows;
  struct Spec {
    const char* name;
    double c_v;  // m^2/s, for the quick end time at Tv = 0.5
  };
  for (const Spec& sp : {Spec{"terzaghi_explicit", 2.6214}, Spec{"terzaghi", 5.2429},
                         Spec{"thermoelastic_consolidation", 5.2429}}) {
    sph::SceneOverrides o;
    if (quick) {
      o.dx = 0.1;
      o.end_s = 0.5 * 49.0 / sp.c_v;
    }
    auto m = sph::build_model(
        sph::load_scene(data_dir() + "/scenes/" + std::string(sp.name) + ".json", o));
    sph::RunOptions ro;
    ro.progress = false;
    ro.figures = true;
    ro.out_dir = (std::filesystem::path(out_dir) / sp.name).string();
    const sph::RunResult r = sph::run(*m, ro);
    const auto& c = r.summary.at("consolidation_reference");
    const std::string note = "max over Tv up to " +
                             std::to_string(c.at("errors").back().at("Tv").get<double>()) +
                             ", dx = " + std::to_string(m->scene.dx) + " m";
    auto add = [&](const std::string& what, double e, double secs) {
      CaseRow row;
      row.name = std::string("sph: ") + sp.name + " " + what;
      row.error = e;
      row.tolerance = 0.02;
      row.seconds = secs;
      row.pass = e < row.tolerance;
      row.note = note;
      rows.push_back(row);
    };
    add("pl / q", c.at("max_e_pl").get<double>(), r.wall_s);
    add("uy / settlement", c.at("max_e_uy").get<double>(), 0.0);
    if (c.contains("max_e_T")) add("T / dT", c.at("max_e_T").get<double>(), 0.0);
  }
  return rows;
}

const VerifyRegistrar coupled_ver({"sph_coupled", 52, sph_coupled});
const ReproduceRegistrar coupled_rep({"sph_coupled", 52, sph_coupled});

}  // namespace
}  // namespace casmf::cli
