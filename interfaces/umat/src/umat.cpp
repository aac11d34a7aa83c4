// CASM-F as an Abaqus-convention UMAT (docs/umat.md): Fortran calling convention (every argument
// by reference, the hidden length of CMNAME last), PROPS in the flat layout of the C interface,
// STATEV holding the internal variables, STRESS the solid-phase stress sigma*.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>

#include "casmf/integrate.hpp"
#include "casmf/umat_adapter.hpp"
#include "flat.hpp"

namespace {

using casmf::Mat6;
using casmf::Vec6;

// STATEV entries (0-based here, 1-based in docs/umat.md).
enum Statev { kP0, kS0, kR, kE, kEvp, kEqp, kEvsp, kSi, kSr, kPc, kStatus, kIters, kSub, kFactor };
constexpr int kStatevState = 7;   // the internal variables, required
constexpr int kStatevAll = 14;    // with the outputs
constexpr double kBadInput = -3;  // STATEV(11) after bad input

// The model of the last PROPS seen by this thread (Abaqus calls with the same PROPS for every
// point of a material): no validation per call, no shared mutable state between threads.
struct Cache {
  std::array<double, casmf::flat::kNProps> props{};
  bool filled = false;
  std::optional<casmf::CasmfModel> model;
  casmf::flat::Extras extras;
  std::string error;  // non-empty when these PROPS are bad
};

const Cache& cached_model(const double* props) {
  thread_local Cache c;
  if (c.filled && std::memcmp(c.props.data(), props, sizeof c.props) == 0) return c;
  std::memcpy(c.props.data(), props, sizeof c.props);
  c.filled = true;
  c.model.reset();
  c.error.clear();
  try {
    c.model.emplace(casmf::flat::params_from_flat(props, &c.extras));
  } catch (const std::exception& e) {
    c.error = e.what();
  }
  return c;
}

struct Layout {
  int ntens = 6;
  int idx[6] = {0, 1, 2, 3, 4, 5};  // Abaqus component (11 22 33 12 13 23) of each entry
};

void report(const std::string& what, const char* cmname, std::size_t len, int noel, int npt) {
  std::string name(cmname ? cmname : "", cmname ? len : 0);
  while (!name.empty() && name.back() == ' ') name.pop_back();
  std::fprintf(stderr, "casmf umat (material %s, element %d, point %d): %s\n", name.c_str(), noel,
               npt, what.c_str());
}

// Loads STRESS into a 6-vector in Abaqus order (missing components zero).
Vec6 gather(const double* a, const Layout& L) {
  Vec6 v = Vec6::Zero();
  for (int k = 0; k < L.ntens; ++k) v[L.idx[k]] = a[k];
  return v;
}

// The state at n from STRESS and STATEV, initialised from PROPS when STATEV(1) = 0.
casmf::MaterialState state_at_n(const casmf::CasmfModel& model, const casmf::flat::Extras& x,
                                const Vec6& sig, const double* statev, double si_n) {
  if (statev[kP0] != 0.0) {
    double v[casmf::flat::kNState];
    for (int i = 0; i < 6; ++i) v[i] = sig[i];
    for (int i = 0; i < kStatevState; ++i) v[6 + i] = statev[i];
    return casmf::flat::state_from_flat(v);
  }
  if (!(x.p0 > 0.0 && x.e0 > 0.0))
    throw casmf::ParameterError("STATEV(1)",
                                "is 0 (not initialised), so PROPS(32) initial.p0 (Pa) and "
                                "PROPS(34) initial.e0 (-) must be positive; or set STATEV");
  return model.initial_state(sig, x.p0, std::max(x.s0, si_n), x.e0, si_n);
}

// DDSDDE (column-major, DDSDDE(a, b) = d STRESS(a) / d STRAN(b)) and DDSDDT.
void write_tangent(const casmf::StepResult& r, const Layout& L, double* ddsdde, double* ddsddt) {
  const Mat6 D = casmf::umat::tangent_to_abaqus(r.tangent);
  const Vec6 dT = casmf::umat::stress_to_abaqus(r.dsig_dT);
  for (int a = 0; a < L.ntens; ++a) {
    ddsddt[a] = dT[L.idx[a]];
    for (int b = 0; b < L.ntens; ++b) ddsdde[b * L.ntens + a] = D(L.idx[a], L.idx[b]);
  }
}

void write_state(const casmf::StepResult& r, const Layout& L, double* stress, double* statev,
                 int nstatv) {
  const Vec6 s = casmf::umat::stress_to_abaqus(r.state.sig);
  for (int a = 0; a < L.ntens; ++a) stress[a] = s[L.idx[a]];
  const double out[kStatevAll] = {r.state.p0,
                                  r.state.s0,
                                  r.state.R,
                                  r.state.e,
                                  r.state.ev_p,
                                  r.state.eq_p,
                                  r.state.ev_sp,
                                  r.si,
                                  r.Sr,
                                  r.pc,
                                  double(int(r.status)),
                                  double(r.iterations),
                                  double(r.substeps),
                                  r.step_factor};
  for (int i = 0; i < std::min(nstatv, kStatevAll); ++i) statev[i] = out[i];
}

// What is wrong with the sizes Abaqus passes, or "".
std::string argument_error(int ndi, int nshr, int ntens, int nprops, int nstatv) {
  auto str = [](int i) { return std::to_string(i); };
  if (ndi != 3 || !((nshr == 3 && ntens == 6) || (nshr == 1 && ntens == 4)))
    return "expected NDI = 3 with NSHR = 3, NTENS = 6 (3D) or NSHR = 1, NTENS = 4 (plane strain, "
           "axisymmetric); got NDI = " +
           str(ndi) + ", NSHR = " + str(nshr) + ", NTENS = " + str(ntens);
  if (nprops != casmf::flat::kNProps)
    return "expected NPROPS = " + str(casmf::flat::kNProps) + " (docs/umat.md), got " + str(nprops);
  if (nstatv < kStatevState)
    return "expected NSTATV >= 7 (14 with the outputs, docs/umat.md), got " + str(nstatv);
  return "";
}

// A failed step: STRESS and STATEV(1-7) stay, DDSDDE is the elastic tangent at the start state
// (usable until Abaqus cuts back), STATEV(11) = 4.
void write_failure(const casmf::CasmfModel& model, const casmf::MaterialState& n,
                   const casmf::StepInput& in, double step_factor, const Layout& L, double* statev,
                   int nstatv, double* ddsdde, double* ddsddt) {
  casmf::IntegrateOptions el;
  el.elastic_only = true;
  casmf::StepInput zero = in;
  zero.deps = Vec6::Zero();
  zero.T_np1 = in.T_n;
  write_tangent(model.integrate(n, zero, el), L, ddsdde, ddsddt);
  if (nstatv > kStatus) statev[kStatus] = double(int(casmf::Status::failed));
  if (nstatv > kFactor) statev[kFactor] = step_factor;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) void umat_(
    double* stress, double* statev, double* ddsdde, double* /*sse*/, double* /*spd*/,
    double* /*scd*/, double* rpl, double* ddsddt, double* drplde, double* drpldt,
    const double* /*stran*/, const double* dstran, const double* /*time*/, const double* /*dtime*/,
    const double* temp, const double* dtemp, const double* /*predef*/, const double* /*dpred*/,
    const char* cmname, const int* ndi, const int* nshr, const int* ntens, const int* nstatv,
    const double* props, const int* nprops, const double* /*coords*/, const double* /*drot*/,
    double* pnewdt, const double* /*celent*/, const double* /*dfgrd0*/, const double* /*dfgrd1*/,
    const int* noel, const int* npt, const int* /*layer*/, const int* /*kspt*/,
    const int* /*jstep*/, const int* /*kinc*/, std::size_t cmname_len) {
  Layout L;
  L.ntens = *ntens;
  std::string bad = argument_error(*ndi, *nshr, *ntens, *nprops, *nstatv);
  const Cache* c = bad.empty() ? &cached_model(props) : nullptr;
  if (c && !c->model) bad = c->error;
  if (bad.empty()) {  // no heat from the mechanics
    *rpl = 0.0;
    *drpldt = 0.0;
    for (int a = 0; a < L.ntens; ++a) drplde[a] = 0.0;
  }
  try {
    if (!bad.empty()) throw std::runtime_error(bad);
    const casmf::CasmfModel& model = *c->model;
    const double off = c->extras.temperature_unit == 1 ? casmf::kZeroCelsius : 0.0;
    casmf::StepInput in;
    in.T_n = *temp + off;
    in.T_np1 = *temp + *dtemp + off;
    if (!(in.T_n > 0.0 && in.T_np1 > 0.0))
      throw casmf::ParameterError("TEMP", "expected TEMP and TEMP + DTEMP above absolute zero (" +
                                              std::string(off > 0 ? "degC" : "K") + ")");
    in.deps = casmf::umat::strain_from_abaqus(gather(dstran, L));
    const Vec6 sig = casmf::umat::stress_from_abaqus(gather(stress, L));
    const casmf::MaterialState n = state_at_n(model, c->extras, sig, statev, model.suction(in.T_n));
    casmf::StepResult r;
    if (in.deps.allFinite()) {
      r = model.integrate(n, in);
    } else {  // a diverging global iteration: a numerical failure, not bad input
      r.status = casmf::Status::failed;
      r.step_factor = 0.25;
    }
    if (r.status == casmf::Status::failed) {
      write_failure(model, n, in, r.step_factor, L, statev, *nstatv, ddsdde, ddsddt);
      *pnewdt = r.step_factor;
      return;
    }
    write_tangent(r, L, ddsdde, ddsddt);
    write_state(r, L, stress, statev, *nstatv);
    // PNEWDT < 1 makes Abaqus reject the increment: asked for when the library had to sub-step
    // (a step too large for one Newton solve, tangent of the last sub-step only); a converged
    // step keeps its size at least (the library's 0.7 after many iterations becomes 1).
    *pnewdt = r.status == casmf::Status::substepped ? r.step_factor : std::max(1.0, r.step_factor);
  } catch (const std::exception& e) {
    // Bad input: STRESS and STATEV unchanged, DDSDDE zero, a cut-back requested and the message
    // on stderr, once per thread until another message (Abaqus stops at its minimum increment).
    thread_local std::string last;
    if (last != e.what()) report(e.what(), cmname, cmname_len, *noel, *npt);
    last = e.what();
    for (int k = 0; k < L.ntens * L.ntens && L.ntens > 0 && L.ntens <= 6; ++k) ddsdde[k] = 0.0;
    if (*nstatv > kStatus) statev[kStatus] = kBadInput;
    *pnewdt = 0.25;
  }
}
