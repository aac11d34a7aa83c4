#include <algorithm>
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
// field: the same terms summed in the same (particle) order, so the same bits as interpolate
// field by field. The candidates come from a grid of cells of side 2h built once per output
// time (five cells across, so round-off at a cell's edge loses no particle within 2h).
class Stencil {
 public:
  explicit Stencil(const Model& m) : m_(m) {
    const auto& P = m.P();
    cell_ = 2.0 * m.h;
    if (P.size() == 0) return;
    x0_ = *std::min_element(P.x[0].begin(), P.x[0].end());
    y0_ = *std::min_element(P.x[1].begin(), P.x[1].end());
    const double x1 = *std::max_element(P.x[0].begin(), P.x[0].end());
    const double y1 = *std::max_element(P.x[1].begin(), P.x[1].end());
    nx_ = long((x1 - x0_) / cell_) + 1;
    ny_ = long((y1 - y0_) / cell_) + 1;
    start_.assign(std::size_t(nx_ * ny_) + 1, 0);
    std::vector<long> c(P.size());
    for (std::size_t i = 0; i < P.size(); ++i) ++start_[std::size_t((c[i] = cell(i)) + 1)];
    for (std::size_t k = 1; k < start_.size(); ++k) start_[k] += start_[k - 1];
    order_.resize(P.size());
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < P.size(); ++i) order_[fill[std::size_t(c[i])]++] = i;
  }
  void build(double x, double y) {
    const auto& P = m_.P();
    const double tol2 = 1e-12 * m_.scene.dx * m_.scene.dx, r2max = 4.0 * m_.h * m_.h;
    hit_ = -1;
    idx_.clear();
    w_.clear();
    cand_.clear();
    const long ix = long(std::floor((x - x0_) / cell_)), iy = long(std::floor((y - y0_) / cell_));
    for (long b = std::max(0L, iy - 2); b <= std::min(ny_ - 1, iy + 2); ++b)
      for (long a = std::max(0L, ix - 2); a <= std::min(nx_ - 1, ix + 2); ++a) {
        const std::size_t k = std::size_t(b * nx_ + a);
        cand_.insert(cand_.end(), order_.begin() + long(start_[k]),
                     order_.begin() + long(start_[k + 1]));
      }
    std::sort(cand_.begin(), cand_.end());
    for (std::size_t i : cand_) {
      const double dx = P.x[0][i] - x, dy = P.x[1][i] - y, d2 = dx * dx + dy * dy;
      if (d2 < tol2 && P.kind[i] == Kind::real) {
        hit_ = std::int64_t(i);
        return;
      }
      if (d2 >= r2max) continue;
      idx_.push_back(i);
      w_.push_back(P.V[i] * m_.kernel.W(std::sqrt(d2)));
    }
  }
  double apply(const std::vector<double>& f) const {
    if (hit_ >= 0) return f[std::size_t(hit_)];
    double num = 0.0, den = 0.0;
    for (std::size_t k = 0; k < idx_.size(); ++k) {
      num += w_[k] * f[idx_[k]];
      den += w_[k];
    }
    return den > 0 ? num / den : NAN;
  }

 private:
  long cell(std::size_t i) const {
    const auto& P = m_.P();
    const long a = std::clamp(long((P.x[0][i] - x0_) / cell_), 0L, nx_ - 1);
    const long b = std::clamp(long((P.x[1][i] - y0_) / cell_), 0L, ny_ - 1);
    return b * nx_ + a;
  }
  const Model& m_;
  double x0_ = 0.0, y0_ = 0.0, cell_ = 1.0;
  long nx_ = 0, ny_ = 0;
  std::vector<std::size_t> start_, order_, cand_, idx_;
  std::vector<double> w_;
  std::int64_t hit_ = -1;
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
  Stencil st(m_);
  for (const ProfileSpec& p : m_.scene.profiles)
    for (int k = 0; k < p.points; ++k) {
      const double f = double(k) / (p.points - 1);
      const double x = p.from[0] + f * (p.to[0] - p.from[0]);
      const double y = p.from[1] + f * (p.to[1] - p.from[1]);
      o << p.name << "," << t << "," << x << "," << y;
      st.build(x, y);
      for (const auto& fv : v) o << "," << st.apply(fv);
      o << "\n";
    }
  profiles_.end_rows();
}

void OutputWriter::probes(double t) {
  if (m_.scene.probes.empty()) return;
  const auto v = field_values();
  std::ostream& o = probes_.rows();
  Stencil st(m_);
  for (std::size_t k = 0; k < m_.scene.probes.size(); ++k) {
    const ProbeSpec& p = m_.scene.probes[k];
    o << t << "," << csv_name(p.name);
    if (!p.follow_particle) st.build(p.at[0], p.at[1]);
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
