// Rigid thermal scenes with SUNDIALS CVODE: BDF with matrix-free GMRES (difference-quotient
// Jacobian-vector products) and a Jacobi preconditioner built from the pair conductances.
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include <stdexcept>
#include <string>

#include "time/integrators.hpp"

namespace casmf::sph {

namespace {

struct Ctx {
  Model* m = nullptr;
  std::vector<double> r, diag;
  long nf = 0;
};

void load(Ctx& c, N_Vector y) {
  auto& P = c.m->P();
  const double* yd = N_VGetArrayPointer(y);
  for (std::size_t i = 0; i < P.n_real; ++i)
    if (!P.fixed_T[i]) P.T[i] = yd[i];
  c.m->heat->properties();
}

int rhs(sunrealtype, N_Vector y, N_Vector ydot, void* ud) {
  Ctx& c = *static_cast<Ctx*>(ud);
  load(c, y);
  c.m->heat->rate(c.r);
  double* f = N_VGetArrayPointer(ydot);
  const auto& C = c.m->heat->C_app;
  for (std::size_t i = 0; i < c.r.size(); ++i) f[i] = c.r[i] / C[i];
  ++c.nf;
  return 0;
}

// Diagonal of the conduction Jacobian: -sum_j 4 k_i k_j/(k_i + k_j) V_j F_ij / C_app,i.
int psetup(sunrealtype, N_Vector, N_Vector, sunbooleantype, sunbooleantype* jcur, sunrealtype,
           void* ud) {
  Ctx& c = *static_cast<Ctx*>(ud);
  const auto& P = c.m->P();
  const auto& L = c.m->nbr;
  const auto& G = c.m->geom;
  const std::size_t n = P.n_real;
  c.diag.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (P.fixed_T[i]) continue;
    double d = 0.0;
    const double ki = P.lambda[i];
    for (std::int64_t q = L.offset[i]; q < L.offset[i + 1]; ++q) {
      const double kj = P.lambda[L.index[q]];
      d -= 4.0 * ki * kj / (ki + kj) * G.lw[q];
    }
    c.diag[i] = d / c.m->heat->C_app[i];
  }
  *jcur = SUNTRUE;
  return 0;
}

int psolve(sunrealtype, N_Vector, N_Vector, N_Vector rv, N_Vector zv, sunrealtype gamma,
           sunrealtype, int, void* ud) {
  Ctx& c = *static_cast<Ctx*>(ud);
  const double* r = N_VGetArrayPointer(rv);
  double* z = N_VGetArrayPointer(zv);
  for (std::size_t i = 0; i < c.diag.size(); ++i) z[i] = r[i] / (1.0 - gamma * c.diag[i]);
  return 0;
}

void check(int flag, const char* what) {
  if (flag < 0)
    throw std::runtime_error(std::string("CVODE: ") + what + " failed, flag " +
                             std::to_string(flag));
}

}  // namespace

void run_cvode(Model& m, const std::vector<double>& times, const EventFn& on_event,
               const ProgressFn& progress, RunResult& res) {
  auto& P = m.P();
  const std::size_t n = P.n_real;
  Ctx c;
  c.m = &m;
  SUNContext sun = nullptr;
  check(SUNContext_Create(nullptr, &sun), "SUNContext_Create");
  N_Vector y = N_VNew_Serial(sunindextype(n), sun);
  double* yd = N_VGetArrayPointer(y);
  for (std::size_t i = 0; i < n; ++i) yd[i] = P.T[i];
  void* mem = CVodeCreate(CV_BDF, sun);
  SUNLinearSolver LS = SUNLinSol_SPGMR(y, SUN_PREC_LEFT, 30, sun);
  try {
    check(CVodeInit(mem, rhs, 0.0, y), "CVodeInit");
    check(CVodeSetUserData(mem, &c), "CVodeSetUserData");
    check(CVodeSStolerances(mem, m.scene.rtol, m.scene.atol_K), "CVodeSStolerances");
    check(CVodeSetLinearSolver(mem, LS, nullptr), "CVodeSetLinearSolver");
    check(CVodeSetPreconditioner(mem, psetup, psolve), "CVodeSetPreconditioner");
    check(CVodeSetMaxNumSteps(mem, 10000000), "CVodeSetMaxNumSteps");
    check(CVodeSetStopTime(mem, times.back()), "CVodeSetStopTime");
    for (std::size_t k = 0; k < times.size(); ++k) {
      sunrealtype tret = 0.0;
      check(CVode(mem, times[k], y, &tret, CV_NORMAL), "CVode");
      load(c, y);
      long ns = 0;
      CVodeGetNumSteps(mem, &ns);
      res.steps = ns;
      on_event(k, times[k]);
      progress(tret, ns);
      res.sim_time = tret;
    }
    res.rhs_evals = c.nf;  // includes the difference-quotient Jacobian-vector products
  } catch (...) {
    CVodeFree(&mem);
    SUNLinSolFree(LS);
    N_VDestroy(y);
    SUNContext_Free(&sun);
    throw;
  }
  CVodeFree(&mem);
  SUNLinSolFree(LS);
  N_VDestroy(y);
  SUNContext_Free(&sun);
}

}  // namespace casmf::sph
