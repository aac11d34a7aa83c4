#include "casmf/sph/verification/hydraulic_reference.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "casmf/relations/suction.hpp"
#include "casmf/sph/simulation.hpp"
#include "casmf/sph/verification/tridiagonal.hpp"

namespace casmf::sph {

double ColumnFV::sample(const std::vector<double>& f, double y) const {
  const double dy = L / cells, u = y / dy - 0.5;
  if (u <= 0.0) return f.front();
  if (u >= cells - 1) return f.back();
  const int a = int(std::floor(u));
  const double w = u - a;
  return (1.0 - w) * f[a] + w * f[a + 1];
}

namespace {

// Heat fluxes on the N + 1 faces: harmonic conductivities inside, the boundary faces at half a
// cell from the prescribed temperatures Tb (bottom) and Tt (top).
void heat_faces(const std::vector<double>& T, const std::vector<double>& lam, double Tb, double Tt,
                double dy, std::vector<double>& q) {
  const int N = int(T.size());
  for (int f = 0; f <= N; ++f) {
    if (f == 0)
      q[f] = -lam[0] * (T[0] - Tb) / (0.5 * dy);
    else if (f == N)
      q[f] = -lam[N - 1] * (Tt - T[N - 1]) / (0.5 * dy);
    else
      q[f] = -2.0 * lam[f - 1] * lam[f] / (lam[f - 1] + lam[f]) * (T[f] - T[f - 1]) / dy;
  }
}

// The explicit heat step 0.2 dy^2 min C / max lambda (lambda at the boundary and initial
// temperatures and unfrozen), capped by the reference's dt_s.
double fv_step(const HeatMaterial& M, const HydraulicSpec& hs, const std::vector<double>& C,
               std::initializer_list<double> Ts, double dy) {
  double cmin = INFINITY, lmax = 0.0;
  for (double Ci : C) cmin = std::min(cmin, Ci);
  for (double Tq : Ts) lmax = std::max(lmax, M.eval(Tq).lambda);
  lmax = std::max(lmax, M.props.conductivity(M.porosity, 0.0));
  double dt_max = 0.2 * dy * dy * cmin / lmax;
  if (hs.reference && hs.reference->dt_s > 0.0) dt_max = std::min(dt_max, hs.reference->dt_s);
  return dt_max;
}

ColumnProfiles profiles_at(double t, const std::vector<double>& T, const std::vector<double>& Sr,
                           const std::vector<double>& p) {
  ColumnProfiles cp;
  cp.t = t;
  for (std::size_t i = 0; i < T.size(); ++i) {
    cp.T_C.push_back(T[i] - kZeroCelsius);
    cp.Si.push_back(1.0 - Sr[i]);
    cp.pl.push_back(p[i]);
  }
  return cp;
}

}  // namespace

ColumnFV freezing_column_fv(const Scene& s, const std::vector<double>& times) {
  const HydraulicSpec& hs = *s.hydraulic;
  const HeatMaterial& M = s.materials[0];
  const HydraulicMaterial& HM = hs.materials[0];
  const BodySpec& b = s.bodies[0];
  ColumnFV R;
  R.L = b.box[3] - b.box[1];
  R.cells = hs.reference ? hs.reference->cells : 400;
  const int N = R.cells;
  const double dy = R.L / N, gw = hs.gamma_w(), y0 = b.box[1];
  double Tb = kZeroCelsius, Tt = kZeroCelsius, pb = 0.0;
  for (const BoundarySpec& bs : s.boundaries) {
    if (bs.side == Side::y_min) Tb = kZeroCelsius + bs.T_C;
    if (bs.side == Side::y_max) Tt = kZeroCelsius + bs.T_C;
  }
  for (const HydraulicBoundary& hb : hs.boundaries)
    for (const BoundarySpec& bs : s.boundaries)
      if (bs.name == hb.boundary && bs.side == Side::y_min) pb = hb.pl;
  std::vector<double> T(N), p(N), y(N), Sr(N), lam(N), C(N), Cap(N), kk(N);
  for (int i = 0; i < N; ++i) {
    y[i] = y0 + (i + 0.5) * dy;
    T[i] = kZeroCelsius + s.T0_C;
    p[i] = hs.water_table ? gw * (hs.water_table_y - y[i]) + hs.pl0 : hs.pl0;
  }
  const double Tf = M.curve.cc.Tf, eta = M.props.rho_i / M.props.rho_l, n = M.porosity;
  const auto law = make_permeability(HM, n);  // the solver's law of this material
  auto props = [&]() {
    for (int i = 0; i < N; ++i) {
      const HeatState st = M.eval(T[i]);
      Sr[i] = st.Sr;
      lam[i] = st.lambda;
      C[i] = st.C_eff;
      Cap[i] = st.C_app;
      const bool fr = T[i] < Tf - hs.dT_tol;
      kk[i] = law->evaluate(Sr[i], HM.void_ratio, fr).k;
    }
  };
  props();
  const double dt_max = fv_step(M, hs, C, {Tb, Tt, T[0]}, dy);
  std::vector<double> Sr_old(N), q(N + 1), a(N), bd(N), c(N), d(N);
  std::vector<std::uint8_t> fr_old(N);
  double t = 0.0;
  for (double tout : times) {
    while (t < tout - 1e-9 * tout) {
      const double dt = std::min(dt_max, tout - t);
      heat_faces(T, lam, Tb, Tt, dy, q);
      for (int i = 0; i < N; ++i) {
        fr_old[i] = T[i] < Tf - hs.dT_tol;
        Sr_old[i] = Sr[i];
        T[i] += dt * (q[i] - q[i + 1]) / dy / Cap[i];
      }
      props();
      // water: backward Euler, tridiagonal (Thomas)
      for (int i = 0; i < N; ++i) {
        const bool fr = T[i] < Tf - hs.dT_tol;
        const double src = (fr || fr_old[i]) ? -n * (1.0 - eta) * (Sr[i] - Sr_old[i]) / dt : 0.0;
        double st = hs.Kl > 0.0 ? n * Sr[i] / hs.Kl : 0.0;
        if (hs.negative_pressure_stabilisation && p[i] < 0.0) st += hs.Cs_u;
        const double cc = gw * st / dt;
        const double kw = i > 0 ? 2.0 * kk[i] * kk[i - 1] / (kk[i] + kk[i - 1]) / (dy * dy) : 0.0;
        const double ke =
            i < N - 1 ? 2.0 * kk[i] * kk[i + 1] / (kk[i] + kk[i + 1]) / (dy * dy) : 0.0;
        const double kb = i == 0 ? kk[0] / (0.5 * dy * dy) : 0.0;
        a[i] = -kw;
        c[i] = -ke;
        bd[i] = cc + kw + ke + kb;
        // gravity: div(k grad(gw y)) with the face conductivities
        d[i] = cc * p[i] + gw * src + gw * dy * (ke - kw) + kb * (pb + gw * (y0 - y[i]));
      }
      solve_tridiagonal(a, bd, c, d);
      p = d;
      t += dt;
    }
    R.at.push_back(profiles_at(tout, T, Sr, p));
  }
  return R;
}

void HydraulicComparison::record(const Model& m, double t) {
  if (!m.scene.hydraulic || !m.scene.hydraulic->reference || m.scene.profiles.empty()) return;
  const ProfileSpec& ps = m.scene.profiles[0];
  ColumnProfiles cp;
  cp.t = t;
  std::vector<double> Si(m.P().size()), Tc(m.P().size());
  for (std::size_t i = 0; i < Si.size(); ++i) {
    Si[i] = 1.0 - m.heat->Sr[i];
    Tc[i] = m.P().T[i] - kZeroCelsius;
  }
  y_.clear();
  for (int q = 0; q < ps.points; ++q) {
    const double f = double(q) / (ps.points - 1);
    const double x = ps.from[0] + f * (ps.to[0] - ps.from[0]);
    const double y = ps.from[1] + f * (ps.to[1] - ps.from[1]);
    y_.push_back(y);
    cp.T_C.push_back(interpolate(m, Tc, x, y));
    cp.Si.push_back(interpolate(m, Si, x, y));
    cp.pl.push_back(interpolate(m, m.hydro->pl, x, y));
  }
  kept_.push_back(cp);
}

nlohmann::json HydraulicComparison::finish(const Model& m) const {
  nlohmann::json out = nlohmann::json::array();
  if (kept_.empty()) return out;
  const HydraulicReferenceSpec& r = *m.scene.hydraulic->reference;
  std::vector<double> times;
  for (const ColumnProfiles& k : kept_) times.push_back(k.t);
  const ColumnFV fv = freezing_column_fv(m.scene, times);
  const double y0 = m.scene.bodies[0].box[1];
  for (std::size_t k = 0; k < kept_.size(); ++k) {
    double eT = 0.0, eS = 0.0, eP = 0.0;
    for (std::size_t q = 0; q < y_.size(); ++q) {
      const double y = y_[q] - y0;
      eT = std::max(eT, std::abs(kept_[k].T_C[q] - fv.sample(fv.at[k].T_C, y)));
      eS = std::max(eS, std::abs(kept_[k].Si[q] - fv.sample(fv.at[k].Si, y)));
      eP = std::max(eP, std::abs(kept_[k].pl[q] - fv.sample(fv.at[k].pl, y)));
    }
    out.push_back({{"time_s", kept_[k].t},
                   {"T_max_abs_K", eT},
                   {"Si_max_abs", eS},
                   {"pl_max_abs_Pa", eP},
                   {"T_e_inf", eT / r.scale_T_K},
                   {"pl_e_inf", eP / r.scale_pl_Pa}});
  }
  return out;
}

}  // namespace casmf::sph
