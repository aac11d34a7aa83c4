// A thaw-consolidation column run against Morgenstern and Nixon's closed form, from its
// profiles.csv; the checks and their tolerances are in docs/thaw-mechanism.md, section 12.
#include "casmf/sph/verification/thaw_profile_compare.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace casmf::sph::verification {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Splits one CSV line (RFC 4180 quotes, no embedded newlines).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  return out;
}

double to_number(const std::string& v, const std::string& file, int line, const std::string& col) {
  try {
    std::size_t used = 0;
    const double d = std::stod(v, &used);
    if (used == v.size()) return d;
  } catch (const std::exception&) {
  }
  throw std::runtime_error(file + ":" + std::to_string(line) + ": column " + col +
                           ": expected a number, got \"" + v + "\"");
}

bool finite_all(std::initializer_list<double> v) {
  return std::all_of(v.begin(), v.end(), [](double d) { return std::isfinite(d); });
}

}  // namespace

std::vector<ProfileSnapshot> read_profiles_csv(const std::string& path,
                                               const std::string& profile) {
  std::string file = path;
  if (std::filesystem::is_directory(path)) file = (std::filesystem::path(path) / "profiles.csv");
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot open (expected a run's profiles.csv)");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(file + ": empty (expected a header)");
  const std::vector<std::string> head = split_csv(line);
  auto column = [&](const std::string& name) {
    const auto it = std::find(head.begin(), head.end(), name);
    if (it == head.end())
      throw std::runtime_error(file + ": no column " + name +
                               " (a thaw column needs profile,time,x,y,T_C,pl_Pa,uy_m)");
    return static_cast<std::size_t>(it - head.begin());
  };
  const std::size_t cp = column("profile"), ct = column("time"), cx = column("x"), cy = column("y"),
                    cT = column("T_C"), cpl = column("pl_Pa"), cu = column("uy_m");
  std::vector<ProfileSnapshot> out;
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    const std::vector<std::string> f = split_csv(line);
    if (f.size() != head.size())
      throw std::runtime_error(file + ":" + std::to_string(n) + ": " + std::to_string(f.size()) +
                               " fields, the header has " + std::to_string(head.size()));
    if (f[cp] != profile) continue;
    const double t = to_number(f[ct], file, n, "time");
    if (out.empty() || out.back().t != t) out.push_back({t, {}});
    out.back().points.push_back({to_number(f[cx], file, n, "x"), to_number(f[cy], file, n, "y"),
                                 to_number(f[cT], file, n, "T_C"),
                                 to_number(f[cpl], file, n, "pl_Pa"),
                                 to_number(f[cu], file, n, "uy_m")});
  }
  if (out.empty()) throw std::runtime_error(file + ": no rows of profile \"" + profile + "\"");
  return out;
}

double thaw_front_depth(const ProfileSnapshot& s, const ThawColumnGeometry& g) {
  std::vector<ProfilePoint> p = s.points;
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.y > b.y; });
  for (std::size_t i = 1; i < p.size(); ++i) {
    const double Ta = p[i - 1].T_C, Tb = p[i].T_C;
    if (!(Ta > g.T_front_C) || Tb > g.T_front_C) continue;
    const double w = (Ta - g.T_front_C) / (Ta - Tb);
    const double y = p[i - 1].y + w * (p[i].y - p[i - 1].y);
    return g.y_surface - y;
  }
  return kNaN;
}

double front_pore_pressure_fit(const ProfileSnapshot& s, const ThawColumnGeometry& g,
                               double front) {
  double n = 0, sx = 0, su = 0, sxx = 0, sxu = 0;
  for (const ProfilePoint& q : s.points) {
    const double x = g.y_surface - q.y;
    if (x < 0.5 * g.dx || x > front - 0.5 * g.dx) continue;
    n += 1;
    sx += x;
    su += q.pl_Pa;
    sxx += x * x;
    sxu += x * q.pl_Pa;
  }
  const double det = n * sxx - sx * sx;
  if (n < 2 || !(std::abs(det) > 0)) return kNaN;
  const double b = (n * sxu - sx * su) / det, a = (su - b * sx) / n;
  return a + b * front;
}

double settlement_below(const ThawConsolidation& cf, double t, double d) {
  const double X = cf.front(t);
  const double top = std::min(std::max(d, 0.0), X);
  if (top <= 0) return cf.settlement(t);
  constexpr int kN = 200;
  const double h = top / kN;
  double sum = 0;
  for (int i = 0; i <= kN; ++i) {
    const double x = i * h, w = (i == 0 || i == kN) ? 1 : (i % 2 ? 4 : 2);
    sum += w * (cf.effective_stress(x, t) - cf.sigma0);
  }
  return cf.settlement(t) - cf.mv * sum * h / 3.0;
}

ThawSnapshotResult compare_thaw_snapshot(const ProfileSnapshot& s, const ThawConsolidation& cf,
                                         const ThawColumnGeometry& g, const ThawTolerances& tol) {
  if (!(g.dx > 0)) throw std::invalid_argument("thaw comparison: dx must be > 0 (m)");
  if (!(s.t > 0)) throw std::invalid_argument("thaw comparison: the snapshot time must be > 0 (s)");
  ThawSnapshotResult r;
  r.t = s.t;
  r.front_ref = cf.front(s.t);
  r.front = thaw_front_depth(s, g);
  r.front_error_dx = (r.front - r.front_ref) / g.dx;
  r.u_front = front_pore_pressure_fit(s, g, r.front);
  r.u_front_ref = cf.front_pore_pressure(s.t);
  r.u_front_error = (r.u_front - r.u_front_ref) / r.u_front_ref;
  const double scale = cf.gamma_buoyant * r.front_ref;
  double worst = 0, top_y = -std::numeric_limits<double>::infinity(), top_uy = kNaN;
  double last_x = -1;
  for (const ProfilePoint& q : s.points) {
    const double x = g.y_surface - q.y;
    if (q.y > top_y) {
      top_y = q.y;
      top_uy = q.uy_m;
    }
    if (!(x < r.front)) continue;  // NaN front: no thawed points
    const double ref = cf.excess_pore_pressure(std::max(x, 0.0), s.t);
    const double e = std::abs(q.pl_Pa - ref) / scale;
    worst = std::isfinite(e) ? std::max(worst, e) : kNaN;
    ++r.thawed_points;
    if (x > last_x) {
      last_x = x;
      r.u_last = q.pl_Pa;
      r.u_last_ref = ref;
    }
  }
  r.profile_error = r.thawed_points > 0 ? worst : kNaN;
  r.settlement = -top_uy;
  r.settlement_ref = settlement_below(cf, s.t, g.y_surface - top_y);
  r.settlement_error = (r.settlement - r.settlement_ref) / r.settlement_ref;
  r.front_ok = finite_all({r.front_error_dx}) && std::abs(r.front_error_dx) <= tol.front_dx;
  r.u_ok = finite_all({r.u_front_error}) && std::abs(r.u_front_error) <= tol.u_front;
  r.profile_ok = finite_all({r.profile_error}) && r.profile_error <= tol.profile;
  r.settlement_ok =
      finite_all({r.settlement_error}) && std::abs(r.settlement_error) <= tol.settlement;
  return r;
}

std::vector<ThawSnapshotResult> compare_thaw_run(const std::string& run_dir,
                                                 const std::string& profile,
                                                 const ThawConsolidation& cf,
                                                 const ThawColumnGeometry& g,
                                                 const ThawTolerances& tol) {
  std::vector<ThawSnapshotResult> out;
  for (const ProfileSnapshot& s : read_profiles_csv(run_dir, profile))
    if (s.t > 0) out.push_back(compare_thaw_snapshot(s, cf, g, tol));
  return out;
}

double observed_order(double e1, double dx1, double e2, double dx2) {
  if (!(e1 > 0 && e2 > 0 && dx1 > 0 && dx2 > 0 && dx1 != dx2))
    throw std::invalid_argument(
        "observed order: errors and spacings must be > 0, spacings distinct");
  return std::log(e1 / e2) / std::log(dx1 / dx2);
}

}  // namespace casmf::sph::verification
