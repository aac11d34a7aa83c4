// Checkpoint records of the mechanics (mechanics.hpp): fields, material states and the
// step-to-step internals (the neighbour list's build positions, the wave speed, the step count
// that paces the tangent refresh, the leap-frog's first-kick flag, the damping in force).
#include "casmf/sph/checkpoint.hpp"
#include "casmf/sph/mechanics.hpp"
#include "casmf/sph/simulation.hpp"

namespace casmf::sph {

namespace {
constexpr int kStateWidth = 13;  // sig (6), p0, s0, R, e, ev_p, eq_p, ev_sp

std::vector<double> pack(const std::vector<MaterialState>& st) {
  std::vector<double> v;
  v.reserve(st.size() * kStateWidth);
  for (const MaterialState& s : st) {
    for (int k = 0; k < 6; ++k) v.push_back(s.sig[k]);
    for (double x : {s.p0, s.s0, s.R, s.e, s.ev_p, s.eq_p, s.ev_sp}) v.push_back(x);
  }
  return v;
}

void unpack(const std::vector<double>& v, std::vector<MaterialState>& st) {
  for (std::size_t i = 0; i < st.size(); ++i) {
    const double* p = v.data() + i * kStateWidth;
    for (int k = 0; k < 6; ++k) st[i].sig[k] = p[k];
    st[i].p0 = p[6];
    st[i].s0 = p[7];
    st[i].R = p[8];
    st[i].e = p[9];
    st[i].ev_p = p[10];
    st[i].eq_p = p[11];
    st[i].ev_sp = p[12];
  }
}
}  // namespace

void Mechanics::save(CheckpointWriter& w) const {
  const Particles<2>& P = m_.P();
  w.add("solid.x", P.x[0]);
  w.add("solid.y", P.x[1]);
  w.add("solid.V", P.V);
  for (int c = 0; c < 2; ++c) {
    const std::string a = c ? "y" : "x";
    w.add("mech.v" + a, F_.v[c]);
    w.add("mech.a" + a, F_.a[c]);
    w.add("mech.u" + a, F_.u[c]);
    w.add("mech.x_built_" + a, x_built_[c]);
  }
  w.add("mech.m", F_.m);
  w.add("mech.rho", F_.rho);
  w.add("mech.state", pack(F_.state));
  w.add("mech.si", F_.si);
  w.add("mech.div_v", F_.div_v);
  w.add("mech.ev_acc", F_.ev_acc);
  w.add("mech.pl", F_.pl);
  w.add("mech.Sr", F_.Sr);
  w.add("mech.status", F_.status);
  w.add("mech.c_max", c_max_);
  w.add("mech.step", std::int64_t{step_});
  w.add("mech.first", std::int64_t{first_ ? 1 : 0});
  w.add("mech.eta", eta_);
  w.add("mech.apex_returns", std::int64_t{apex_returns_});
  w.add("mech.small_surface_returns", std::int64_t{small_surface_returns_});
  w.add("mech.max_void_ratio", max_void_ratio_);
  w.add("mech.max_strain_increment", max_strain_increment_);
}

void Mechanics::load(const CheckpointReader& r) {
  Particles<2>& P = m_.P();
  const std::size_t N = P.size();
  r.get("solid.x", P.x[0], N);
  r.get("solid.y", P.x[1], N);
  r.get("solid.V", P.V, N);
  std::array<std::vector<double>, 2> built;
  for (int c = 0; c < 2; ++c) {
    const std::string a = c ? "y" : "x";
    r.get("mech.v" + a, F_.v[c], N);
    r.get("mech.a" + a, F_.a[c], N);
    r.get("mech.u" + a, F_.u[c], N);
    r.get("mech.x_built_" + a, built[c], N);
  }
  r.get("mech.m", F_.m, N);
  r.get("mech.rho", F_.rho, N);
  std::vector<double> st;
  r.get("mech.state", st, N * kStateWidth);
  unpack(st, F_.state);
  r.get("mech.si", F_.si, N);
  r.get("mech.div_v", F_.div_v, N);
  r.get("mech.ev_acc", F_.ev_acc, N);
  r.get("mech.pl", F_.pl, N);
  r.get("mech.Sr", F_.Sr, N);
  r.get("mech.status", F_.status, N);
  r.get("mech.c_max", c_max_);
  std::int64_t step = 0, first = 0;
  r.get("mech.step", step);
  r.get("mech.first", first);
  step_ = long(step);
  first_ = first != 0;
  r.get("mech.eta", eta_);
  if (r.has("mech.apex_returns")) {  // absent in older checkpoints
    std::int64_t a = 0, b = 0;
    r.get("mech.apex_returns", a);
    r.get("mech.small_surface_returns", b);
    apex_returns_ = long(a);
    small_surface_returns_ = long(b);
    r.get("mech.max_void_ratio", max_void_ratio_);
    r.get("mech.max_strain_increment", max_strain_increment_);
  }
  // the neighbour list as it was built
  const auto now = P.x;
  P.x = built;
  rebuild();
  P.x = now;
}

}  // namespace casmf::sph
