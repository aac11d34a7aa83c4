// The CVODE heat stage of thermal-only scenes: BDF with matrix-free GMRES (difference-quotient
// Jacobian-vector products) and a Jacobi preconditioner built from the pair conductances.
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include <stdexcept>
#include <string>

#include "time/stage.hpp"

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

// CVODE owns its steps between events: the stage advances to the macro step's end, which the
// planner (no limit applies) makes the next event.
class CvodeHeat final : public Stage {
 public:
  CvodeHeat() = default;
  CvodeHeat(const CvodeHeat&) = delete;
  CvodeHeat& operator=(const CvodeHeat&) = delete;
  ~CvodeHeat() override {
    if (mem_) CVodeFree(&mem_);
    if (LS_) SUNLinSolFree(LS_);
    if (y_) N_VDestroy(y_);
    if (sun_) SUNContext_Free(&sun_);
  }
  void start(LoopContext& lc) override {
    Model& m = lc.m;
    const auto& P = m.P();
    const std::size_t n = P.n_real;
    c_.m = &m;
    check(SUNContext_Create(nullptr, &sun_), "SUNContext_Create");
    y_ = N_VNew_Serial(sunindextype(n), sun_);
    double* yd = N_VGetArrayPointer(y_);
    for (std::size_t i = 0; i < n; ++i) yd[i] = P.T[i];
    mem_ = CVodeCreate(CV_BDF, sun_);
    LS_ = SUNLinSol_SPGMR(y_, SUN_PREC_LEFT, 30, sun_);
    check(CVodeInit(mem_, rhs, 0.0, y_), "CVodeInit");
    check(CVodeSetUserData(mem_, &c_), "CVodeSetUserData");
    check(CVodeSStolerances(mem_, m.scene.rtol, m.scene.atol_K), "CVodeSStolerances");
    check(CVodeSetLinearSolver(mem_, LS_, nullptr), "CVodeSetLinearSolver");
    check(CVodeSetPreconditioner(mem_, psetup, psolve), "CVodeSetPreconditioner");
    check(CVodeSetMaxNumSteps(mem_, 10000000), "CVodeSetMaxNumSteps");
    check(CVodeSetStopTime(mem_, lc.times.back()), "CVodeSetStopTime");
  }
  void advance(LoopContext& lc) override {
    sunrealtype tret = 0.0;
    check(CVode(mem_, lc.t_next, y_, &tret, CV_NORMAL), "CVode");
    load(c_, y_);
    long ns = 0;
    CVodeGetNumSteps(mem_, &ns);
    lc.solver_steps = ns;
  }
  // includes the difference-quotient Jacobian-vector products
  void finish(LoopContext& lc) override { lc.res.rhs_evals = c_.nf; }

 private:
  Ctx c_;
  SUNContext sun_ = nullptr;
  N_Vector y_ = nullptr;
  void* mem_ = nullptr;
  SUNLinearSolver LS_ = nullptr;
};

}  // namespace

StagePtr cvode_heat_stage() {
  return std::make_unique<CvodeHeat>();
}

}  // namespace casmf::sph
