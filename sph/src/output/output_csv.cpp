#include <cmath>
#include <filesystem>

#include "casmf/io/output.hpp"
#include "casmf/relations/suction.hpp"
#include "casmf/sph/mechanics.hpp"
#include "output/outputs.hpp"

namespace casmf::sph {
namespace {
// a probe name as one CSV field (RFC 4180: quoted when it holds a comma, quote or line break)
std::string csv_name(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}
}  // namespace

OutputWriter::OutputWriter(Model& m, std::string dir) : m_(m), dir_(std::move(dir)) {
  fields_ = {"T_C"};
  bool curve = false;
  for (const HeatMaterial& h : m.scene.materials) curve = curve || (h.mixture && h.has_curve);
  if (curve) {
    fields_.push_back("Sr");
    fields_.push_back("Si");
  }
  if (m.hydro) fields_.push_back("pl_Pa");
  if (m.mech) {
    for (const char* f : {"ux_m", "uy_m", "p_star_Pa", "q_Pa", "eq_p", "si_Pa"})
      fields_.push_back(f);
    if (m.hydro) fields_.push_back("pi_Pa");
  }
  profiles_.precision(10);
  probes_.precision(10);
  profiles_ << "profile,time,x,y";
  for (const auto& f : fields_) profiles_ << "," << f;
  profiles_ << "\n";
  // long form, one line per probe and time (docs/sph-scenes.md, "Output files")
  probes_ << "t_s,probe";
  for (const auto& f : fields_) probes_ << "," << f;
  probes_ << "\n";
  // particle-following probes take the nearest real particle at the start
  const auto& P = m.P();
  for (const ProbeSpec& p : m.scene.probes) {
    std::int32_t best = -1;
    double bd = INFINITY;
    if (p.follow_particle)
      for (std::size_t i = 0; i < P.n_real; ++i) {
        const double d = std::hypot(P.x[0][i] - p.at[0], P.x[1][i] - p.at[1]);
        if (d < bd) bd = d, best = std::int32_t(i);
      }
    probe_particle_.push_back(best);
  }
  if (!dir_.empty()) {
    make_output_dir(dir_);
    if (m.scene.vtu_interval_s >= 0.0)
      make_output_dir((std::filesystem::path(dir_) / "particles").string());
  }
}

std::vector<std::vector<double>> OutputWriter::field_values() const {
  const auto& P = m_.P();
  std::vector<std::vector<double>> v(fields_.size(), std::vector<double>(P.size()));
  std::size_t n_heat = 1;  // T_C [, Sr, Si] [, pl_Pa]: the fields before the mechanical ones
  while (n_heat < fields_.size() && fields_[n_heat] != "ux_m") ++n_heat;
  for (std::size_t i = 0; i < P.size(); ++i) {
    v[0][i] = P.T[i] - kZeroCelsius;
    if (fields_.size() > 1 && fields_[1] == "Sr") {
      v[1][i] = m_.heat->Sr[i];
      v[2][i] = 1.0 - m_.heat->Sr[i];
    }
    if (m_.hydro) v[n_heat - 1][i] = m_.hydro->pl[i];
  }
  if (!m_.mech) return v;
  // mechanical fields of the real particles; mirrors take their source's, dummies zero
  const MechFields& F = m_.mech->fields();
  for (std::size_t i = 0; i < P.size(); ++i) {
    const std::int64_t j = i < P.n_real                ? std::int64_t(i)
                           : P.kind[i] == Kind::mirror ? P.source[i]
                                                       : -1;
    std::size_t f = n_heat;
    auto put = [&](double x) { v[f++][i] = j >= 0 ? x : 0.0; };
    const std::size_t jj = j >= 0 ? std::size_t(j) : 0;
    put(F.u[0][jj]);
    put(F.u[1][jj]);
    put(m_.mech->p_star(jj));
    put(m_.mech->q(jj));
    put(F.state[jj].eq_p);
    put(F.si[jj]);
    if (m_.hydro) put(m_.hydro->pl[i] + F.si[jj]);  // pi = pl + si (design page section 3)
  }
  return v;
}

void OutputWriter::rewrite(const std::string& name, const std::string& content) const {
  if (dir_.empty()) return;
  write_file_atomic((std::filesystem::path(dir_) / name).string(), content);
}

void OutputWriter::profiles(double t) {
  if (m_.scene.profiles.empty()) return;
  const auto v = field_values();
  for (const ProfileSpec& p : m_.scene.profiles)
    for (int k = 0; k < p.points; ++k) {
      const double f = double(k) / (p.points - 1);
      const double x = p.from[0] + f * (p.to[0] - p.from[0]);
      const double y = p.from[1] + f * (p.to[1] - p.from[1]);
      profiles_ << p.name << "," << t << "," << x << "," << y;
      for (const auto& fv : v) profiles_ << "," << interpolate(m_, fv, x, y);
      profiles_ << "\n";
    }
  rewrite("profiles.csv", profiles_.str());
}

void OutputWriter::probes(double t) {
  if (m_.scene.probes.empty()) return;
  const auto v = field_values();
  for (std::size_t k = 0; k < m_.scene.probes.size(); ++k) {
    const ProbeSpec& p = m_.scene.probes[k];
    probes_ << t << "," << csv_name(p.name);
    for (const auto& fv : v)
      probes_ << ","
              << (p.follow_particle ? fv[probe_particle_[k]]
                                    : interpolate(m_, fv, p.at[0], p.at[1]));
    probes_ << "\n";
  }
  rewrite("probes.csv", probes_.str());
}

}  // namespace casmf::sph
