#include <cmath>
#include <filesystem>

#include "casmf/io/input_error.hpp"
#include "casmf/io/output.hpp"
#include "casmf/relations/suction.hpp"
#include "casmf/sph/mechanics.hpp"
#include "output/outputs.hpp"

namespace casmf::sph {
namespace fs = std::filesystem;

CsvAppender::~CsvAppender() {
  try {
    finish();
  } catch (...) {  // a destructor must not throw; PATH keeps its last complete copy
  }
}

void CsvAppender::open(std::string path, const std::string& header) {
  path_ = std::move(path);
  if (path_.empty()) return;
  part_.open(path_ + ".part", std::ios::binary | std::ios::trunc);
  if (!part_) throw InputError(path_ + ".part", "", "cannot write the output file");
  part_.precision(10);
  part_ << header;
}

void CsvAppender::end_rows() {
  if (path_.empty()) return;
  part_.flush();
  if (!part_) throw InputError(path_ + ".part", "", "writing the output file failed");
  const std::uintmax_t n = fs::file_size(path_ + ".part");
  if (published_ == 0 || n >= 2 * published_) publish();
}

void CsvAppender::publish() {
  if (path_.empty() || !part_.is_open()) return;
  part_.flush();
  const std::string tmp = path_ + ".tmp";
  fs::copy_file(path_ + ".part", tmp, fs::copy_options::overwrite_existing);
  fs::rename(tmp, path_);
  published_ = fs::file_size(path_);
}

void CsvAppender::finish() {
  if (path_.empty() || !part_.is_open()) return;
  part_.close();
  if (!part_) throw InputError(path_ + ".part", "", "writing the output file failed");
  fs::rename(path_ + ".part", path_);
}

namespace {
// a probe name as one CSV field (RFC 4180: quoted when it holds a comma, quote or line break)
std::string csv_name(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

// The weights of `interpolate` (core/model.cpp) at one point, found once and applied to every
// field: the same sums in the same order, so the same bits as interpolate field by field.
struct Stencil {
  std::int64_t hit = -1;  // a real particle on the point: its value
  std::vector<std::size_t> idx;
  std::vector<double> w;
  void build(const Model& m, double x, double y) {
    const auto& P = m.P();
    const double tol2 = 1e-12 * m.scene.dx * m.scene.dx, r2max = 4.0 * m.h * m.h;
    hit = -1;
    idx.clear();
    w.clear();
    for (std::size_t i = 0; i < P.size(); ++i) {
      const double dx = P.x[0][i] - x, dy = P.x[1][i] - y, d2 = dx * dx + dy * dy;
      if (d2 < tol2 && P.kind[i] == Kind::real) {
        hit = std::int64_t(i);
        return;
      }
      if (d2 >= r2max) continue;
      idx.push_back(i);
      w.push_back(P.V[i] * m.kernel.W(std::sqrt(d2)));
    }
  }
  double apply(const std::vector<double>& f) const {
    if (hit >= 0) return f[std::size_t(hit)];
    double num = 0.0, den = 0.0;
    for (std::size_t k = 0; k < idx.size(); ++k) {
      num += w[k] * f[idx[k]];
      den += w[k];
    }
    return den > 0 ? num / den : NAN;
  }
};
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
  std::string ph = "profile,time,x,y", qh = "t_s,probe";
  for (const auto& f : fields_) ph += "," + f;
  // long form, one line per probe and time (docs/sph-scenes.md, "Output files")
  for (const auto& f : fields_) qh += "," + f;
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
  auto path = [&](const char* name) {
    return dir_.empty() ? std::string() : (fs::path(dir_) / name).string();
  };
  if (!m.scene.profiles.empty()) profiles_.open(path("profiles.csv"), ph + "\n");
  if (!m.scene.probes.empty()) probes_.open(path("probes.csv"), qh + "\n");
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
  std::ostream& o = profiles_.rows();
  Stencil st;
  for (const ProfileSpec& p : m_.scene.profiles)
    for (int k = 0; k < p.points; ++k) {
      const double f = double(k) / (p.points - 1);
      const double x = p.from[0] + f * (p.to[0] - p.from[0]);
      const double y = p.from[1] + f * (p.to[1] - p.from[1]);
      o << p.name << "," << t << "," << x << "," << y;
      st.build(m_, x, y);
      for (const auto& fv : v) o << "," << st.apply(fv);
      o << "\n";
    }
  profiles_.end_rows();
}

void OutputWriter::probes(double t) {
  if (m_.scene.probes.empty()) return;
  const auto v = field_values();
  std::ostream& o = probes_.rows();
  Stencil st;
  for (std::size_t k = 0; k < m_.scene.probes.size(); ++k) {
    const ProbeSpec& p = m_.scene.probes[k];
    o << t << "," << csv_name(p.name);
    if (!p.follow_particle) st.build(m_, p.at[0], p.at[1]);
    for (const auto& fv : v)
      o << "," << (p.follow_particle ? fv[probe_particle_[k]] : st.apply(fv));
    o << "\n";
  }
  probes_.end_rows();
}

void OutputWriter::publish() {
  profiles_.publish();
  probes_.publish();
}

void OutputWriter::finish() {
  profiles_.finish();
  probes_.finish();
}

}  // namespace casmf::sph
