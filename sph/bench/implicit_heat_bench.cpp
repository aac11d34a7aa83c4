// Prototype benchmark of the backward-Euler heat step's pieces (issue 15): where a step's time
// goes (assembly, Jacobian, preconditioner set-up, solve, residuals) and what other linear
// solvers, pattern reuse, Jacobian lagging and initial guesses change, on a real scene.
// Not part of the build: compiled by hand against the built libraries (see the end of the file).
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>

#include "casmf/sph/scene_json.hpp"
#include "casmf/sph/simulation.hpp"
#include "ilu0_proto.hpp"

using namespace casmf::sph;
// thread CPU time: the machine is shared, and wall time there counts the others' work
struct Clock {
  using time_point = double;
  static double now() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
  }
};
static double since(double t) {
  return Clock::now() - t;
}

namespace {

// The step's linear part in CSR with a fixed pattern: off-diagonal (and self-mirror) pair terms
// in `off`, with the position of every pair q's entry (-1: no unknown) and of every diagonal.
using SpR = Eigen::SparseMatrix<double, Eigen::RowMajor>;
struct Pattern {
  SpR J;                          // pattern of off + diagonal
  std::vector<std::int64_t> pos;  // per pair q
  std::vector<std::int64_t> dpos;
};

Pattern build_pattern(const Particles<2>& P, const NeighbourList& L) {
  const std::size_t n = P.n_real;
  std::vector<Eigen::Triplet<double>> trip;
  for (std::size_t i = 0; i < n; ++i) {
    trip.emplace_back(i, i, 1.0);
    if (P.fixed_T[i]) continue;
    for (std::int64_t q = L.offset[i]; q < L.offset[i + 1]; ++q) {
      const std::int32_t j = L.index[q];
      std::size_t src = std::size_t(j);
      bool unk = true;
      if (src >= n) {
        if (P.kind[j] == Kind::mirror)
          src = std::size_t(P.source[j]);
        else
          unk = false;
      }
      if (unk && P.fixed_T[src]) unk = false;
      if (unk) trip.emplace_back(i, src, 1.0);
    }
  }
  Pattern p;
  p.J.resize(Eigen::Index(n), Eigen::Index(n));
  p.J.setFromTriplets(trip.begin(), trip.end());
  p.J.makeCompressed();
  // CSR: find (row r, col c) in row r
  auto find = [&](std::size_t r, std::size_t c) -> std::int64_t {
    const int* o = p.J.outerIndexPtr();
    const int* in = p.J.innerIndexPtr();
    const int* b = in + o[r];
    const int* e = in + o[r + 1];
    const int* f = std::lower_bound(b, e, int(c));
    return f - in;
  };
  p.dpos.resize(n);
  for (std::size_t i = 0; i < n; ++i) p.dpos[i] = find(i, i);
  p.pos.assign(std::size_t(L.offset[n]), -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (P.fixed_T[i]) continue;
    for (std::int64_t q = L.offset[i]; q < L.offset[i + 1]; ++q) {
      const std::int32_t j = L.index[q];
      std::size_t src = std::size_t(j);
      bool unk = true;
      if (src >= n) {
        if (P.kind[j] == Kind::mirror)
          src = std::size_t(P.source[j]);
        else
          unk = false;
      }
      if (unk && P.fixed_T[src]) unk = false;
      if (unk) p.pos[q] = find(i, src);
    }
  }
  return p;
}

struct LinearPart {
  std::vector<double> offv;  // values on the pattern (diagonal: self-mirror terms only)
  Eigen::VectorXd d0, r0;
  std::vector<std::uint8_t> held;
  double dscale = 1.0;
};

LinearPart assemble(const Pattern& pt, const Particles<2>& P, const NeighbourList& L,
                    const PairGeometry<2>& G, const HeatKernel<2>& H, double dt) {
  const std::size_t n = P.n_real;
  LinearPart lp;
  lp.offv.assign(std::size_t(pt.J.nonZeros()), 0.0);
  lp.d0.setZero(Eigen::Index(n));
  lp.r0.setZero(Eigen::Index(n));
  lp.held.assign(n, 0);
  const bool corr = H.options().first_order_correction;
  const double* T = P.T.data();
  const double* k = P.lambda.data();
  for (const HeatSource& b : H.sources()) {
    if (P.fixed_T[b.i]) continue;
    if (b.robin) {
      const double h = b.h_eff(k[b.i]);
      lp.d0[b.i] += h * b.area_over_volume;
      lp.r0[b.i] += h * b.T_env * b.area_over_volume;
    } else {
      lp.r0[b.i] += b.q * b.area_over_volume;
    }
  }
  double diag_sum = 0.0;
  long free_rows = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (P.fixed_T[i]) {
      lp.held[i] = 1;
      continue;
    }
    const double ki = k[i];
    const auto w = H.w(i);
    const double cx = (corr ? 2.0 * ki * G.S[2 * i] : 0.0) + w[0];
    const double cy = (corr ? 2.0 * ki * G.S[2 * i + 1] : 0.0) + w[1];
    double d0 = 0.0, r0 = 0.0;
    for (std::int64_t q = L.offset[i]; q < L.offset[i + 1]; ++q) {
      const std::int32_t j = L.index[q];
      const double kj = k[j];
      const double a =
          4.0 * ki * kj / (ki + kj) * G.lw[q] - (G.gw[2 * q] * cx + G.gw[2 * q + 1] * cy);
      std::size_t src = std::size_t(j);
      double sig = 1.0, kap = 0.0;
      if (std::size_t(j) >= n) {
        if (P.kind[j] == Kind::mirror) {
          src = std::size_t(P.source[j]);
          sig = P.mirror_sign[j];
          kap = P.mirror_offset[j];
        } else {
          sig = 0.0;
          kap = T[j];
        }
      }
      if (sig != 0.0 && P.fixed_T[src]) {
        kap += sig * T[src];
        sig = 0.0;
      }
      d0 += a;
      r0 += a * kap;
      if (sig != 0.0) lp.offv[std::size_t(pt.pos[q])] -= a * sig;
    }
    lp.d0[i] += d0;
    lp.r0[i] += r0;
    diag_sum += lp.d0[i] + H.C_app[i] / dt;
    ++free_rows;
  }
  lp.dscale = free_rows > 0 ? diag_sum / double(free_rows) : 1.0;
  return lp;
}

enum class Solver {
  bicgstab_diag,
  bicgstab_ilu0,
  cg_diag,
  cg_ichol,
  cg_ilu0,
  library_diag,
  library_ilu0
};

struct Variant {
  Solver solver = Solver::bicgstab_diag;
  double lin_tol = 1e-10;
  bool fuse_residual = false;  // capacities evaluated with the trial residual (no second pass)
  bool lag_precond = false;    // preconditioner / factor from the step's first iteration
  bool extrapolate = false;    // Newton starts at T^n + (T^n - T^{n-1})
  bool eisenstat = false;      // linear tolerance from the Newton correction's size
};

struct Times {
  double assemble = 0, pattern = 0, jac = 0, setup = 0, solve = 0, resid = 0, props = 0, total = 0;
  long newton = 0, linear = 0, steps = 0, cuts = 0;
};

template <class S>
bool run_iter(S& s, const SpR& J, const Eigen::VectorXd& b, Eigen::VectorXd& d, double tol,
              bool setup, Times& t) {
  auto t0 = Clock::now();
  if (setup)
    s.compute(J);
  else
    s.preconditioner_lag(J);
  t.setup += since(t0);
  t0 = Clock::now();
  s.setTolerance(tol);
  s.setMaxIterations(1000);
  d = s.solveWithGuess(b, Eigen::VectorXd::Zero(b.size()));
  t.solve += since(t0);
  t.linear += s.iterations();
  return s.info() == Eigen::Success;
}

// An iterative solver whose preconditioner can be kept while the matrix changes (lagging).
template <class Base>
struct Lagging : Base {
  void preconditioner_lag(const SpR& J) {
    this->grab(J);  // new matrix, old preconditioner
  }
};

struct Solvers {
  Lagging<Eigen::BiCGSTAB<SpR>> bd;
  Lagging<Eigen::BiCGSTAB<SpR, Ilu0Proto>> bi;
  Lagging<Eigen::ConjugateGradient<SpR, Eigen::Lower | Eigen::Upper>> cd;
  Lagging<
      Eigen::ConjugateGradient<SpR, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double>>>
      ci;
  Lagging<Eigen::ConjugateGradient<SpR, Eigen::Lower | Eigen::Upper, Ilu0Proto>> cu;
};

// d solves J d = b
bool lin_solve(Solvers& S, const Variant& v, const SpR& J, const Eigen::VectorXd& b,
               Eigen::VectorXd& d, bool first_iter, double tol, Times& t) {
  const bool setup = !v.lag_precond || first_iter;
  switch (v.solver) {
    case Solver::bicgstab_diag:
      return run_iter(S.bd, J, b, d, tol, true, t);
    case Solver::bicgstab_ilu0:
      return run_iter(S.bi, J, b, d, tol, setup, t);
    case Solver::cg_diag:
      return run_iter(S.cd, J, b, d, tol, true, t);
    case Solver::cg_ichol:
      return run_iter(S.ci, J, b, d, tol, setup, t);
    case Solver::cg_ilu0:
      return run_iter(S.cu, J, b, d, tol, setup, t);
    default:
      return false;
  }
}

// One backward-Euler step from P.T (properties at T^n), as implicit_heat_step with variants.
bool step(Model& m, Pattern& pt, Solvers& S, const Variant& v, double dt,
          const std::vector<double>& Tprev, Times& t) {
  auto& P = m.P();
  auto& H = *m.heat;
  const std::size_t n = P.n_real;
  const auto nn = Eigen::Index(n);
  const auto& mats = H.materials();
  auto t0 = Clock::now();
  const LinearPart lp = assemble(pt, P, m.nbr, m.geom, H, dt);
  t.assemble += since(t0);
  const std::vector<double> Tn(P.T.begin(), P.T.begin() + std::int64_t(n));
  Eigen::VectorXd Tk(nn), Ft(nn), Cd(nn), Ct(nn);
  for (std::size_t i = 0; i < n; ++i)
    Tk[i] = v.extrapolate && !Tprev.empty() && !P.fixed_T[i] ? 2.0 * Tn[i] - Tprev[i] : Tn[i];
  SpR off = pt.J;
  std::memcpy(off.valuePtr(), lp.offv.data(), lp.offv.size() * sizeof(double));
  auto residual = [&](const Eigen::VectorXd& Tv, Eigen::VectorXd& F, Eigen::VectorXd* C) {
    auto r0 = Clock::now();
    F = off * Tv;
    for (std::size_t i = 0; i < n; ++i) {
      if (lp.held[i]) {
        F[i] = 0.0;
        if (C) (*C)[i] = 0.0;
        continue;
      }
      const HeatMaterial& M = mats[P.material[i]];
      F[i] += M.enthalpy_change(Tn[i], Tv[i]) / dt + lp.d0[i] * Tv[i] - lp.r0[i];
      if (C) (*C)[i] = M.eval(Tv[i]).C_app;
    }
    t.resid += since(r0);
  };
  Eigen::VectorXd F(nn);
  if (v.fuse_residual && !(v.extrapolate && !Tprev.empty())) {  // at T^n: e change 0, C known
    auto r0 = Clock::now();
    F = off * Tk;
    for (std::size_t i = 0; i < n; ++i) {
      F[i] = lp.held[i] ? 0.0 : F[i] + lp.d0[i] * Tk[i] - lp.r0[i];
      Cd[i] = lp.held[i] ? 0.0 : H.C_app[i];
    }
    t.resid += since(r0);
  } else {
    residual(Tk, F, &Cd);
  }
  double fnorm = F.norm();
  double dprev = 1.0;
  for (int it = 0; it < 30; ++it) {
    t0 = Clock::now();
    SpR& J = pt.J;
    std::memcpy(J.valuePtr(), lp.offv.data(), lp.offv.size() * sizeof(double));
    for (std::size_t i = 0; i < n; ++i)
      J.valuePtr()[pt.dpos[i]] += lp.held[i] ? lp.dscale : Cd[i] / dt + lp.d0[i];
    t.jac += since(t0);
    Eigen::VectorXd d;
    double tol = v.lin_tol;
    if (v.eisenstat && it > 0) tol = std::clamp(1e-3 * dprev, 1e-10, 1e-4);
    if (!lin_solve(S, v, J, -F, d, it == 0, tol, t)) return false;
    ++t.newton;
    const double dmax = d.cwiseAbs().maxCoeff();
    dprev = dmax;
    double alpha = 1.0;
    Eigen::VectorXd Tt = Tk + d;
    residual(Tt, Ft, v.fuse_residual ? &Ct : nullptr);
    for (int cut = 0; cut < 12 && Ft.norm() > (1.0 - 1e-4 * alpha) * fnorm && dmax >= 1e-6; ++cut) {
      alpha *= 0.5;
      Tt = Tk + alpha * d;
      residual(Tt, Ft, v.fuse_residual ? &Ct : nullptr);
      ++t.cuts;
    }
    Tk = Tt;
    if (!Tk.allFinite()) return false;
    if (dmax < 1e-6) {
      for (std::size_t i = 0; i < n; ++i)
        if (!P.fixed_T[i]) P.T[i] = Tk[i];
      ++t.steps;
      return true;
    }
    if (v.fuse_residual) {
      F = Ft;
      Cd = Ct;
    } else {
      residual(Tk, F, &Cd);
    }
    fnorm = F.norm();
  }
  return false;
}

void dump(const SpR& A, const std::string& file) {
  FILE* f = std::fopen(file.c_str(), "w");
  std::fprintf(f, "%%%%MatrixMarket matrix coordinate real general\n%ld %ld %ld\n", long(A.rows()),
               long(A.cols()), long(A.nonZeros()));
  for (int c = 0; c < A.outerSize(); ++c)
    for (SpR::InnerIterator it(A, c); it; ++it)
      std::fprintf(f, "%ld %ld %.17g\n", long(it.row() + 1), long(it.col() + 1), it.value());
  std::fclose(f);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENE.json [steps] [dump.mtx]\n", argv[0]);
    return 2;
  }
  const int nsteps = argc > 2 ? std::atoi(argv[2]) : 60;
  SceneOverrides o;
  o.vtu = false;
  auto m = build_model(load_scene(argv[1], o));
  const double dt = m->scene.dt_s > 0.0 ? m->scene.dt_s : 600.0;
  auto& P = m->P();
  auto& H = *m->heat;
  if (argc > 5 && std::string(argv[4]) == "water") {  // N implicit water steps of argv[5] s
    auto& W = *m->hydro;
    const double dtw = std::atof(argv[5]);
    W.implicit_step(dtw);  // warm-up (and the pattern)
    const long it0 = W.linear.iterations;
    const auto t0 = Clock::now();
    for (int s = 0; s < nsteps; ++s) W.implicit_step(dtw);
    std::printf("water: %zu particles, dt %g s: %.3f ms per implicit step, %.1f linear its\n",
                P.n_real, dtw, 1e3 * since(t0) / nsteps,
                double(W.linear.iterations - it0) / nsteps);
    double s = 0.0;
    for (std::size_t i = 0; i < P.n_real; ++i) s += W.pl[i];
    std::printf("water: sum pl %.12e Pa\n", s);
    return 0;
  }
  const std::vector<double> T0 = P.T;
  // the explicit step's cost on this scene: properties + rate + update
  {
    std::vector<double> r;
    H.properties();
    H.rate(r);
    const auto t0 = Clock::now();
    int reps = 0;
    while (since(t0) < 1.0) {
      H.properties();
      H.rate(r);
      ++reps;
    }
    std::printf("explicit step (properties + rate): %.4f ms, %zu particles, dt %g s\n",
                1e3 * since(t0) / reps, P.n_real, dt);
  }
  std::vector<std::pair<std::string, Variant>> vs;
  auto add = [&](const std::string& n, Variant v) { vs.emplace_back(n, v); };
  add("library implicit_heat_step diag", {Solver::library_diag});
  add("library implicit_heat_step ILU0", {Solver::library_ilu0});
  add("CSR base BiCGSTAB+diag 1e-10", {});
  add("fused residual", {Solver::bicgstab_diag, 1e-10, true});
  add("fused + tol 1e-8", {Solver::bicgstab_diag, 1e-8, true});
  add("fused + tol 1e-6", {Solver::bicgstab_diag, 1e-6, true});
  add("fused + Eisenstat", {Solver::bicgstab_diag, 1e-10, true, false, false, true});
  add("fused + extrapolated guess", {Solver::bicgstab_diag, 1e-10, true, false, true});
  add("BiCGSTAB+ILU0", {Solver::bicgstab_ilu0, 1e-10, true});
  add("BiCGSTAB+ILU0 lagged", {Solver::bicgstab_ilu0, 1e-10, true, true});
  add("BiCGSTAB+ILU0 lagged tol 1e-8", {Solver::bicgstab_ilu0, 1e-8, true, true});
  add("BiCGSTAB+ILU0 lagged Eisenstat", {Solver::bicgstab_ilu0, 1e-10, true, true, false, true});
  add("CG+diag", {Solver::cg_diag, 1e-10, true});
  add("CG+IC lagged", {Solver::cg_ichol, 1e-10, true, true});
  add("CG+ILU0", {Solver::cg_ilu0, 1e-10, true});
  add("CG+ILU0 lagged", {Solver::cg_ilu0, 1e-10, true, true});
  add("CG+ILU0 lagged tol 1e-8", {Solver::cg_ilu0, 1e-8, true, true});
  std::vector<double> Tref;
  for (auto& [nm, v] : vs) {
    if (argc > 4 && nm.find(argv[4]) == std::string::npos) continue;
    P.T = T0;
    H.properties();
    auto tp = Clock::now();
    Pattern pt = build_pattern(P, m->nbr);
    Times t;
    t.pattern = since(tp);
    if (argc > 3 && argv[3][0] && Tref.empty()) {
      LinearPart lp = assemble(pt, P, m->nbr, m->geom, H, dt);
      std::memcpy(pt.J.valuePtr(), lp.offv.data(), lp.offv.size() * sizeof(double));
      for (std::size_t i = 0; i < P.n_real; ++i)
        pt.J.valuePtr()[pt.dpos[i]] += lp.held[i] ? lp.dscale : H.C_app[i] / dt + lp.d0[i];
      dump(pt.J, argv[3]);
      SpR Jt = pt.J.transpose();
      std::printf("|J - J^T|_F / |J|_F = %.3e\n", (pt.J - Jt).norm() / pt.J.norm());
    }
    Solvers S;
    std::vector<double> Tprev;
    bool ok = true;
    const auto t0 = Clock::now();
    for (int s = 0; s < nsteps && ok; ++s) {
      std::vector<double> Tn(P.T.begin(), P.T.begin() + std::int64_t(P.n_real));
      if (v.solver == Solver::library_diag || v.solver == Solver::library_ilu0) {
        static ImplicitHeatWorkspace w;
        ImplicitHeatOptions io;
        io.newton_tol_K = m->scene.newton_tol_K;
        io.linear_solver = v.solver == Solver::library_diag ? LinearSolver::bicgstab_diagonal
                                                            : LinearSolver::bicgstab_ilu0;
        ImplicitHeatCounters c;
        const auto ts = Clock::now();
        ok = implicit_heat_step(P, m->nbr, m->geom, H, dt, io, c, w);
        t.solve += since(ts);
        t.newton += c.newton_iterations;
        t.linear += c.linear.iterations;
        t.steps += ok;
      } else {
        ok = step(*m, pt, S, v, dt, Tprev, t);
      }
      Tprev = Tn;
      const auto t1 = Clock::now();
      H.properties();
      t.props += since(t1);
    }
    t.total = since(t0);
    double dT = 0.0;
    if (Tref.empty()) Tref = P.T;
    for (std::size_t i = 0; i < P.n_real; ++i) dT = std::max(dT, std::abs(P.T[i] - Tref[i]));
    const double ns = double(std::max(t.steps, 1L));
    std::printf(
        "%-34s %s steps %3ld  %7.2f ms/step  Newton %.2f  lin/Newton %6.1f  cuts %ld | per step "
        "ms: "
        "asm %.2f jac %.2f setup %.2f solve %.2f resid %.2f props %.2f | pattern %.2f ms | max|dT| "
        "%.2e K\n",
        nm.c_str(), ok ? "ok  " : "FAIL", t.steps, 1e3 * t.total / ns, t.newton / ns,
        double(t.linear) / std::max(t.newton, 1L), t.cuts, 1e3 * t.assemble / ns, 1e3 * t.jac / ns,
        1e3 * t.setup / ns, 1e3 * t.solve / ns, 1e3 * t.resid / ns, 1e3 * t.props / ns,
        1e3 * t.pattern, dT);
    std::fflush(stdout);
  }
  return 0;
}

// Build (from the worktree, after building casmf_sph):
//   c++ -O3 -DNDEBUG -std=c++20 -fopenmp -Isph/include -Isph/src -Ilibcasmf/include
//     -Ilibcasmf/json/include -isystem /usr/include/eigen3 sph/bench/implicit_heat_bench.cpp
//     build/sph/libcasmf_sph.a build/libcasmf/json/libcasmf_json.a build/libcasmf/libcasmf.a
//     (+ the SUNDIALS libraries of app's link line) -o build/implicit_heat_bench
