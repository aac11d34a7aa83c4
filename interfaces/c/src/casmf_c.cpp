// The C interface (include/casmf.h, docs/c-api.md): C++ objects behind opaque handles, every
// exception caught here and turned into a code and a message.
#include "casmf.h"

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <new>
#include <string>

#include "casmf/integrate.hpp"
#include "casmf/io/input_error.hpp"
#include "casmf/io/material.hpp"
#include "flat.hpp"

struct casmf_material {
  casmf::CasmfModel model;
  casmf::flat::Extras extras;
};

struct casmf_state {
  casmf::MaterialState s;
};

namespace {

void put(char* buf, size_t len, const std::string& text) {
  if (!buf || len == 0) return;
  const size_t n = std::min(len - 1, text.size());
  std::memcpy(buf, text.data(), n);
  buf[n] = '\0';
}

// Runs f, turning exceptions into codes and messages.
template <class F>
int guarded(char* msg, size_t len, F&& f) {
  try {
    put(msg, len, "");
    return f();
  } catch (const casmf::InputError& e) {
    put(msg, len, e.what());
    return CASMF_BAD_INPUT;
  } catch (const casmf::ParameterError& e) {
    put(msg, len, e.what());
    return CASMF_BAD_INPUT;
  } catch (const std::bad_alloc&) {
    put(msg, len, "out of memory");
    return CASMF_INTERNAL;
  } catch (const std::exception& e) {
    put(msg, len, std::string("internal error: ") + e.what());
    return CASMF_INTERNAL;
  } catch (...) {
    put(msg, len, "internal error");
    return CASMF_INTERNAL;
  }
}

casmf_status status_code(casmf::Status s) {
  switch (s) {
    case casmf::Status::elastic:
      return CASMF_ELASTIC;
    case casmf::Status::plastic:
      return CASMF_PLASTIC;
    case casmf::Status::substepped:
      return CASMF_SUBSTEPPED;
    case casmf::Status::apex:
      return CASMF_APEX;
    case casmf::Status::failed:
      break;
  }
  return CASMF_FAILED;
}

void fill_result(const casmf::StepResult& r, casmf_result* out) {
  for (int i = 0; i < 6; ++i) {
    out->stress[i] = r.state.sig[i];
    out->dsig_dT[i] = r.dsig_dT[i];
    out->dsig_dsi[i] = r.dsig_dsi[i];
    for (int j = 0; j < 6; ++j) out->tangent[6 * i + j] = r.tangent(i, j);
  }
  out->si = r.si;
  out->Sr = r.Sr;
  out->pc = r.pc;
  out->status = status_code(r.status);
  out->iterations = r.iterations;
  out->substeps = r.substeps;
  out->step_factor = r.step_factor;
}

}  // namespace

extern "C" {

int casmf_material_from_file(const char* path, casmf_material** out, char* msg, size_t len) {
  if (out) *out = nullptr;
  if (!path || !out) {
    put(msg, len, "casmf_material_from_file: path and out must not be NULL");
    return CASMF_USAGE;
  }
  return guarded(msg, len, [&] {
    const casmf::Material mat = casmf::load_material(path);
    casmf::flat::Extras x;
    x.p0 = mat.initial.p0.value_or(0.0);
    x.s0 = mat.initial.s0.value_or(0.0);
    x.e0 = mat.initial.e0.value_or(0.0);
    *out = new casmf_material{casmf::CasmfModel(mat.params), x};
    return int(CASMF_OK);
  });
}

int casmf_material_from_params(const double* props, int nprops, casmf_material** out, char* msg,
                               size_t len) {
  if (out) *out = nullptr;
  if (!props || !out) {
    put(msg, len, "casmf_material_from_params: props and out must not be NULL");
    return CASMF_USAGE;
  }
  if (nprops != CASMF_NPROPS) {
    put(msg, len,
        "casmf_material_from_params: expected nprops = " + std::to_string(CASMF_NPROPS) + ", got " +
            std::to_string(nprops));
    return CASMF_USAGE;
  }
  return guarded(msg, len, [&] {
    casmf::flat::Extras x;
    const casmf::CasmfParams p = casmf::flat::params_from_flat(props, &x);
    *out = new casmf_material{casmf::CasmfModel(p), x};
    return int(CASMF_OK);
  });
}

int casmf_material_params(const casmf_material* m, double* props, int nprops) {
  if (!m || !props || nprops != CASMF_NPROPS) return CASMF_USAGE;
  casmf::flat::params_to_flat(m->model.params(), m->extras, props);
  return CASMF_OK;
}

void casmf_material_free(casmf_material* m) {
  delete m;
}

int casmf_state_new(casmf_state** out) {
  if (!out) return CASMF_USAGE;
  *out = new (std::nothrow) casmf_state{};
  return *out ? CASMF_OK : CASMF_INTERNAL;
}

int casmf_state_init(casmf_state* s, const casmf_material* m, const double sig[6], double p0,
                     double s0, double e, double si, char* msg, size_t len) {
  if (!s || !m || !sig) {
    put(msg, len, "casmf_state_init: state, material and sig must not be NULL");
    return CASMF_USAGE;
  }
  return guarded(msg, len, [&] {
    casmf::Vec6 v;
    for (int i = 0; i < 6; ++i) v[i] = sig[i];
    s->s = m->model.initial_state(v, p0, s0, e, si);
    return int(CASMF_OK);
  });
}

int casmf_state_get(const casmf_state* s, double* values, int n) {
  if (!s || !values || n != CASMF_NSTATE) return CASMF_USAGE;
  casmf::flat::state_to_flat(s->s, values);
  return CASMF_OK;
}

int casmf_state_set(casmf_state* s, const double* values, int n, char* msg, size_t len) {
  if (!s || !values || n != CASMF_NSTATE) {
    put(msg, len,
        "casmf_state_set: expected a state and " + std::to_string(CASMF_NSTATE) + " values");
    return CASMF_USAGE;
  }
  return guarded(msg, len, [&] {
    s->s = casmf::flat::state_from_flat(values);
    return int(CASMF_OK);
  });
}

int casmf_state_copy(const casmf_state* from, casmf_state* to) {
  if (!from || !to) return CASMF_USAGE;
  to->s = from->s;
  return CASMF_OK;
}

void casmf_state_free(casmf_state* s) {
  delete s;
}

casmf_options casmf_options_default(void) {
  const casmf::IntegrateOptions d;
  return casmf_options{d.tolerance, d.max_iterations, d.max_substep_level, d.tangent ? 1 : 0,
                       d.elastic_only ? 1 : 0};
}

int casmf_integrate(const casmf_material* m, const casmf_state* n, casmf_state* np1,
                    const casmf_step* step, const casmf_options* opt, casmf_result* result) {
  if (!result) return CASMF_USAGE;
  char* msg = result->message;
  const size_t len = sizeof result->message;
  if (!m || !n || !np1 || !step) {
    put(msg, len, "casmf_integrate: material, states and step must not be NULL");
    return CASMF_USAGE;
  }
  return guarded(msg, len, [&] {
    casmf::StepInput in;
    for (int i = 0; i < 6; ++i) in.deps[i] = step->deps[i];
    in.T_n = step->T_n;
    in.T_np1 = step->T_np1;
    in.prescribed_suction = step->prescribed_suction != 0;
    in.si_n = step->si_n;
    in.si_np1 = step->si_np1;
    bool finite = std::isfinite(in.T_n) && std::isfinite(in.T_np1) && in.deps.allFinite();
    if (in.prescribed_suction)
      finite = finite && std::isfinite(in.si_n) && std::isfinite(in.si_np1);
    if (!finite) throw casmf::ParameterError("step", "expected finite strains and temperatures");
    if (!(in.T_n > 0.0 && in.T_np1 > 0.0))
      throw casmf::ParameterError("step", "expected temperatures above absolute zero (K)");
    casmf::IntegrateOptions o;
    if (opt) {
      o.tolerance = opt->tolerance;
      o.max_iterations = opt->max_iterations;
      o.max_substep_level = opt->max_substep_level;
      o.tangent = opt->tangent != 0;
      o.elastic_only = opt->elastic_only != 0;
      if (!(o.tolerance > 0.0) || o.max_iterations < 1 || o.max_substep_level < 0 ||
          o.max_substep_level > 20)
        throw casmf::ParameterError("options",
                                    "expected tolerance > 0, max_iterations >= 1 and "
                                    "max_substep_level in [0, 20]");
    }
    const casmf::StepResult r = m->model.integrate(n->s, in, o);
    fill_result(r, result);
    if (r.status == casmf::Status::failed) {
      np1->s = n->s;
      put(msg, len,
          "the step could not be integrated (Newton failed after " +
              std::to_string(o.max_substep_level) +
              " levels of sub-steps): retry with a smaller step");
      return int(CASMF_NUMERICAL_FAILURE);
    }
    np1->s = r.state;
    return int(CASMF_OK);
  });
}

double casmf_suction(const casmf_material* m, double T) {
  if (!m) return std::numeric_limits<double>::quiet_NaN();
  return m->model.suction(T);
}

const char* casmf_status_name(int status) {
  static const char* names[] = {"elastic", "plastic", "substepped", "apex", "failed"};
  return status >= 0 && status <= 4 ? names[status] : "unknown";
}

const char* casmf_code_name(int code) {
  static const char* names[] = {"ok", "numerical failure", "usage", "bad input", "internal"};
  return code >= 0 && code <= 4 ? names[code] : "unknown";
}

const char* casmf_param_name(int i) {
  static const auto names = [] {
    std::array<std::string, CASMF_NPROPS> n;
    for (int k = 0; k < CASMF_NPROPS; ++k) n[k] = casmf::flat::entry_name(k + 1);
    return n;
  }();
  return i >= 1 && i <= CASMF_NPROPS ? names[i - 1].c_str() : nullptr;
}

}  // extern "C"
