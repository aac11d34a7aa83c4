// Mechanical fields, kernels and the leap-frog step (mechanics.hpp).
#include "casmf/sph/mechanics.hpp"
#include "mechanics/materials/solid_material.hpp"
#include "mechanics/solid_setup.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "casmf/relations/suction.hpp"
#include "casmf/sph/simulation.hpp"

namespace casmf::sph {

namespace {

bool inside_polygon(const std::vector<std::array<double, 2>>& v, double x, double y) {
  bool in = false;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++)
    if ((v[i][1] > y) != (v[j][1] > y) &&
        x < (v[j][0] - v[i][0]) * (y - v[i][1]) / (v[j][1] - v[i][1]) + v[i][0])
      in = !in;
  return in;
}

// The body holding a point: the first polygon that contains it or box (the bounding boxes of
// two polygons that share an edge overlap; their interiors do not).
int body_of(const Scene& s, double x, double y) {
  for (std::size_t b = 0; b < s.bodies.size(); ++b) {
    const BodySpec& B = s.bodies[b];
    const auto& bx = B.box;
    if (!(x >= bx[0] && x <= bx[2] && y >= bx[1] && y <= bx[3])) continue;
    if (!B.polygon || inside_polygon(B.vertices, x, y)) return int(b);
  }
  return 0;
}

}  // namespace

Mechanics::~Mechanics() = default;

const SolidMaterial& Mechanics::law(int material) const {
  return *laws_[material];
}

Mechanics::Mechanics(Model& m) : m_(m), spec_(*m.scene.mechanical) {
  for (const MechMaterialSpec& mm : spec_.materials) laws_.push_back(make_solid_material(mm));
  Particles<2>& P = m.P();
  const Scene& s = m.scene;
  const double dx = s.dx;
  const std::size_t n_body = P.size();
  std::vector<int> body(n_body);
  for (std::size_t i = 0; i < n_body; ++i) body[i] = body_of(s, P.x[0][i], P.x[1][i]);
  add_solid_particles(P, F_, body, s, spec_);
  initial_solid_fields(P, F_, body, s, spec_, laws_);
  const std::size_t N = P.size();
  // wave speed: elastic P-wave modulus, or the casm-f tangent (refreshed in the run)
  const CubicSpline<2>& K = m_.kernel;
  W_dx_ = K.W(dx);
  for (std::size_t i = 0; i < N; ++i) {
    const double M = laws_[P.material[i]]->initial_modulus(F_.state[i], F_.si[i]);
    c_max_ = std::max(c_max_, std::sqrt(M / F_.rho[i]));
    rho_min_ = std::min(rho_min_, F_.rho[i]);
  }
  eta_ = spec_.eta_damping;
  damp_all_ = spec_.damped_materials.empty();
  damped_.assign(N, 1);
  if (!damp_all_)
    for (std::size_t i = 0; i < N; ++i) damped_[i] = spec_.damped_materials[P.material[i]];
  body_ = body;
  skin_ = spec_.skin_over_dx > 0.0 ? spec_.skin_over_dx * dx : 0.0;
  radius_ = K.support() + skin_;
  copy_partner_stress();
  rebuild();
}

std::size_t Mechanics::n_rows() const {
  return F_.mode.size();
}

void Mechanics::rebuild() {
  const double t0 = omp_get_wtime();
  const Particles<2>& P = m_.P();
  nbr_ = build_neighbours(P, P.size(), radius_);
  x_built_ = P.x;
  ++T_.rebuilds;
  T_.neighbours += omp_get_wtime() - t0;
}

double Mechanics::stable_dt() const {
  return spec_.cfl * m_.h / std::sqrt(c_max_ * c_max_ + Kw_ / rho_min_);
}

double Mechanics::p_star(std::size_t i) const {
  return mean_pressure(F_.state[i].sig);
}
double Mechanics::q(std::size_t i) const {
  return deviatoric_q(F_.state[i].sig);
}

double Mechanics::max_speed() const {
  double v2 = 0.0;
  for (std::size_t i = 0; i < m_.P().n_real; ++i)
    if (F_.mode[i] == MechMode::free)
      v2 = std::max(v2, F_.v[0][i] * F_.v[0][i] + F_.v[1][i] * F_.v[1][i]);
  return std::sqrt(v2);
}

double Mechanics::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < F_.mode.size(); ++i)
    if (F_.mode[i] == MechMode::free)
      e += 0.5 * F_.m[i] * (F_.v[0][i] * F_.v[0][i] + F_.v[1][i] * F_.v[1][i]);
  return e;
}

// Velocity gradient (corrected gradient, eq. 52), strain increment and spin, Jaumann rotation of
// sigma* by the spin over the step, and the constitutive update; volumes and densities follow.
void Mechanics::velocity_gradient_and_stress(double dt) {
  Particles<2>& P = m_.P();
  const std::size_t N = P.size();
  const bool refresh_c = step_ % 20 == 0;
  std::vector<Vec6> deps(N, Vec6::Zero());
  std::vector<double> spin(N, 0.0);
  const double t0 = omp_get_wtime();
  strain_increments(dt, deps, spin);
  const double t1 = omp_get_wtime();
  T_.gradient += t1 - t0;
  const double c2_max = update_stress(deps, spin, refresh_c);
  T_.constitutive += omp_get_wtime() - t1;
  if (refresh_c && c2_max > 0.0) {
    // elastic materials keep their modulus in c_max_; casm-f refreshes it (never below elastic)
    double ce = 0.0;
    for (std::size_t k = 0; k < laws_.size(); ++k)
      if (const double M = laws_[k]->constant_modulus(); M > 0.0)
        ce = std::max(ce, std::sqrt(M / spec_.materials[k].rho));
    c_max_ = std::max(ce, std::sqrt(c2_max));
  }
  // volumes and densities follow the strain
  for (std::size_t i = 0; i < N; ++i) {
    if (!integrated(F_.mode[i])) continue;
    P.V[i] *= 1.0 + deps[i][0] + deps[i][1];
    F_.rho[i] = F_.m[i] / P.V[i];
  }
  copy_partner_stress();
}

// The strain increment (Voigt, engineering shear halved: e[3] = sym grad v dt) and the spin
// omega_xy dt of every integrated particle from the corrected velocity gradient.
void Mechanics::strain_increments(double dt, std::vector<Vec6>& deps, std::vector<double>& spin) {
  const Particles<2>& P = m_.P();
  const CubicSpline<2>& K = m_.kernel;
  const std::size_t N = P.size();
  const double r2 = K.support() * K.support();
  const double max_cond = m_.scene.max_condition;
  // what the pair loop reads of a neighbour, packed per particle (one or two cache lines a
  // neighbour instead of six); the arithmetic below is unchanged, so are its bits
  struct Nb {
    double x, y, vx, vy, m, rho;
  };
  std::vector<Nb> pk(N);
#pragma omp parallel for schedule(static) if (std::int64_t(N) > parallel_threshold)
  for (std::int64_t ii = 0; ii < std::int64_t(N); ++ii) {
    const std::size_t i = std::size_t(ii);
    pk[i] = {P.x[0][i], P.x[1][i], F_.v[0][i], F_.v[1][i], F_.m[i], F_.rho[i]};
  }
#pragma omp parallel for schedule(static) if (std::int64_t(N) > parallel_threshold)
  for (std::int64_t ii = 0; ii < std::int64_t(N); ++ii) {
    const std::size_t i = std::size_t(ii);
    if (!integrated(F_.mode[i])) continue;
    const Nb pi = pk[i];
    double M[2][2] = {{0, 0}, {0, 0}}, G[2][2] = {{0, 0}, {0, 0}};
    for (std::int64_t k = nbr_.offset[i]; k < nbr_.offset[i + 1]; ++k) {
      const Nb& pj = pk[std::size_t(nbr_.index[k])];
      const double rx = P.wrap_dx(pj.x - pi.x), ry = pj.y - pi.y;
      const double d2 = rx * rx + ry * ry;
      if (d2 >= r2) continue;
      const double d = std::sqrt(d2);
      const double f = -K.dWdr(d) / d * pj.m / pj.rho;  // V_j grad_i W_ij = f r
      const double gx = f * rx, gy = f * ry;
      M[0][0] += rx * gx, M[0][1] += rx * gy, M[1][0] += ry * gx, M[1][1] += ry * gy;
      const double dvx = pj.vx - pi.vx, dvy = pj.vy - pi.vy;
      G[0][0] += dvx * gx, G[0][1] += dvx * gy, G[1][0] += dvy * gx, G[1][1] += dvy * gy;
    }
    // corrected: grad v = G M^{-1} (M symmetric), guarded by its condition number
    const double det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
    const double tr = M[0][0] + M[1][1];
    const double disc = std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
    const double l1 = 0.5 * tr + disc, l2 = 0.5 * tr - disc;
    double Gv[2][2];
    if (l2 > 0.0 && l1 / l2 <= max_cond) {
      const double Mi[2][2] = {{M[1][1] / det, -M[0][1] / det}, {-M[1][0] / det, M[0][0] / det}};
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) Gv[a][b] = G[a][0] * Mi[0][b] + G[a][1] * Mi[1][b];
    } else {
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) Gv[a][b] = G[a][b];
    }
    Vec6 e = Vec6::Zero();
    e[0] = Gv[0][0] * dt;
    e[1] = Gv[1][1] * dt;
    e[3] = 0.5 * (Gv[0][1] + Gv[1][0]) * dt;
    deps[i] = e;
    spin[i] = 0.5 * (Gv[0][1] - Gv[1][0]) * dt;  // omega_xy dt
    F_.div_v[i] = Gv[0][0] + Gv[1][1];
    F_.ev_acc[i] += e[0] + e[1];
    if (undrained_ && i < undrained_->size()) F_.pl[i] -= (*undrained_)[i] * (e[0] + e[1]);
  }
}

// The Jaumann rotation and one constitutive step per integrated particle; returns the largest
// squared wave speed of the laws that refresh theirs (with refresh_c).
double Mechanics::update_stress(const std::vector<Vec6>& deps, const std::vector<double>& spin,
                                bool refresh_c) {
  const Particles<2>& P = m_.P();
  const std::size_t N = P.size();
  const bool thermal = !F_.T_n.empty();
  std::int64_t failed = -1;
  std::string message;
  double c2_max = 0.0, e_max = max_void_ratio_, deps_max = max_strain_increment_;
  long apex = 0, small = 0;
#pragma omp parallel for schedule(static) reduction(max : c2_max, e_max, deps_max) \
    reduction(+ : apex, small) if (std::int64_t(N) > parallel_threshold)
  for (std::int64_t ii = 0; ii < std::int64_t(N); ++ii) {
    const std::size_t i = std::size_t(ii);
    if (!integrated(F_.mode[i])) continue;
    MaterialState& st = F_.state[i];
    if (spec_.jaumann && spin[i] != 0.0) {
      // sigma <- Q sigma Q^T with Q = exp(W dt), W = [[0, w], [-w, 0]]: exact for rigid spin
      const double c = std::cos(spin[i]), sn = std::sin(spin[i]);
      const double sxx = st.sig[0], syy = st.sig[1], sxy = st.sig[3];
      st.sig[0] = c * c * sxx + 2 * c * sn * sxy + sn * sn * syy;
      st.sig[1] = sn * sn * sxx - 2 * c * sn * sxy + c * c * syy;
      st.sig[3] = (c * c - sn * sn) * sxy + c * sn * (syy - sxx);
      const double syz = st.sig[4], szx = st.sig[5];  // (zx, yz) rotate as a vector
      st.sig[5] = c * szx + sn * syz;
      st.sig[4] = -sn * szx + c * syz;
    }
    SolidStepIn in;
    in.deps = deps[i];
    in.thermal = thermal;
    if (thermal) in.T_n = F_.T_n[i], in.T_np1 = F_.T_np1[i];
    in.si = F_.si[i];
    in.tangent = refresh_c;
    in.elastic_only = elastic_stage_;
    const SolidStepOut r = laws_[P.material[i]]->integrate(st, in);
    F_.status[i] = std::uint8_t(r.status);
    deps_max = std::max(deps_max, in.deps.cwiseAbs().maxCoeff());
    if (r.status == Status::failed) {
#pragma omp critical
      if (failed < 0 || ii < failed) {
        failed = ii;
        std::ostringstream o;
        o.precision(17);
        o << "particle " << i << " at (" << P.x[0][i] << ", " << P.x[1][i] << ") m: " << r.message;
        message = o.str();
      }
      continue;
    }
    if (r.fields) F_.Sr[i] = r.Sr, F_.si[i] = r.si;
    if (!std::isnan(r.modulus)) c2_max = std::max(c2_max, r.modulus / F_.rho[i]);
    apex += r.status == Status::apex;
    small += r.small_surface;
    e_max = std::max(e_max, st.e);
  }
  apex_returns_ += apex;
  small_surface_returns_ += small;
  max_void_ratio_ = e_max;
  max_strain_increment_ = deps_max;
  if (failed >= 0)
    throw std::runtime_error("casm-f integration failed (after libcasmf's sub-stepping) at step " +
                             std::to_string(step_) + ": " + message);
  return c2_max;
}

// Walls carry the stress, pore pressure and saturation (and density) of their partners; load
// particles too, with the prescribed vertical stress.
void Mechanics::copy_partner_stress() {
  const std::size_t N = F_.mode.size();
  for (std::size_t i = 0; i < N; ++i) {
    const std::int32_t p = F_.partner[i];
    if (p < 0) continue;
    F_.state[i].sig = F_.state[p].sig;
    F_.rho[i] = F_.rho[p];
    F_.pl[i] = F_.pl[p];
    F_.Sr[i] = F_.Sr[p];
    if (F_.loaded[i]) {  // total sigma_yy = sig*_yy - Sr pl = -q, no shear
      F_.state[i].sig[1] = -spec_.surcharge + F_.Sr[i] * F_.pl[i];
      F_.state[i].sig[3] = 0.0;
    }
  }
}

void Mechanics::step(double dt) {
  Particles<2>& P = m_.P();
  const std::size_t N = P.size();
  momentum();
  const double t0 = omp_get_wtime();
  const double kick = first_ ? 0.5 * dt : dt;  // v^{1/2} = v^0 + dt/2 a^0
  first_ = false;
  for (std::size_t i = 0; i < N; ++i)
    if (F_.mode[i] == MechMode::free) {
      F_.v[0][i] += kick * F_.a[0][i];
      F_.v[1][i] += kick * F_.a[1][i];
    }
  // prescribed velocities at x^n
  for (const DrivenSpec& d : spec_.driven)
    for (std::size_t i = 0; i < N; ++i) {
      if (F_.mode[i] != MechMode::driven) continue;
      const double rx = P.x[0][i] - d.origin[0], ry = P.x[1][i] - d.origin[1];
      F_.v[0][i] = d.v0[0] + d.G[0] * rx + d.G[1] * ry;
      F_.v[1][i] = d.v0[1] + d.G[2] * rx + d.G[3] * ry;
    }
  for (std::size_t i = 0; i < N; ++i) {
    if (F_.mode[i] == MechMode::no_slip) {
      F_.v[0][i] = F_.v[1][i] = 0.0;
    } else if (F_.mode[i] == MechMode::load) {
      F_.v[0][i] = F_.v[0][F_.partner[i]];
      F_.v[1][i] = F_.v[1][F_.partner[i]];
    } else if (F_.mode[i] == MechMode::free_slip) {
      const std::int32_t p = F_.partner[i];
      const auto& n = F_.normal[i];
      const double vn = F_.v[0][p] * n[0] + F_.v[1][p] * n[1];
      F_.v[0][i] = F_.v[0][p] - vn * n[0];
      F_.v[1][i] = F_.v[1][p] - vn * n[1];
    }
  }
  T_.update += omp_get_wtime() - t0;
  velocity_gradient_and_stress(dt);
  const double t1 = omp_get_wtime();
  double moved2 = 0.0;
  for (std::size_t i = 0; i < N; ++i) {
    if (F_.mode[i] == MechMode::no_slip || F_.mode[i] == MechMode::free_slip) continue;
    for (int c = 0; c < 2; ++c) {
      P.x[c][i] += dt * F_.v[c][i];
      F_.u[c][i] += dt * F_.v[c][i];
    }
    P.x[0][i] = P.wrap_x(P.x[0][i]);  // periodic x: back into the period
    const double ex = P.wrap_dx(P.x[0][i] - x_built_[0][i]), ey = P.x[1][i] - x_built_[1][i];
    moved2 = std::max(moved2, ex * ex + ey * ey);
  }
  T_.update += omp_get_wtime() - t1;
  ++step_;
  ++T_.steps;
  // two particles may approach by twice the largest displacement
  if (skin_ <= 0.0 || 2.0 * std::sqrt(moved2) > skin_) rebuild();
}

long Mechanics::gravity_loading() {
  eta_ = spec_.loading_eta;
  damp_all_ = true;
  elastic_stage_ = spec_.loading_elastic;
  double ke_max = 0.0;
  long n = 0;
  for (;; ++n) {
    if (n >= spec_.loading_max_steps) {
      eta_ = spec_.eta_damping;
      elastic_stage_ = false;
      throw std::runtime_error(m_.scene.file + ": the gravity-loading stage did not settle in " +
                               std::to_string(n) + " steps (kinetic energy " +
                               std::to_string(kinetic_energy()) + " J/m of a largest " +
                               std::to_string(ke_max) + ")");
    }
    step(stable_dt());
    const double ke = kinetic_energy();
    ke_max = std::max(ke_max, ke);
    if (n > 10 && ke_max > 0.0 && ke < spec_.loading_ke_tolerance * ke_max) break;
  }
  for (int c = 0; c < 2; ++c)
    for (std::size_t i = 0; i < F_.u[c].size(); ++i) {
      F_.u[c][i] = 0.0;
      if (F_.mode[i] == MechMode::free) F_.v[c][i] = 0.0;
    }
  first_ = true;  // the leap-frog restarts from rest
  eta_ = spec_.eta_damping;
  damp_all_ = spec_.damped_materials.empty();
  elastic_stage_ = false;
  if (spec_.loading_p0_reset) reset_p0();
  return n + 1;
}

// p0* = OCR max(p*, p0_min) on the particles whose law has the reset (casm-f, plastic), s0
// raised to the suction, R through the stress (clipped to 1 where the stress lies outside the
// new reference surface: counted, reported by the caller).
void Mechanics::reset_p0() {
  const Particles<2>& P = m_.P();
  p0_outside_ = p0_reset_ = 0;
  for (std::size_t i = 0; i < F_.mode.size(); ++i) {
    if (!integrated(F_.mode[i])) continue;
    bool outside = false;
    if (!laws_[P.material[i]]->reset_p0(F_.state[i], F_.si[i], spec_.loading_OCR,
                                        spec_.loading_p0_min, outside))
      continue;
    if (outside) ++p0_outside_;
    ++p0_reset_;
  }
  copy_partner_stress();
}

}  // namespace casmf::sph
