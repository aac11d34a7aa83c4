// A tiny user of the installed library: one plastic step of isotropic compression.
#include <casmf/explicit_reference.hpp>
#include <casmf/integrate.hpp>
#include <casmf/model/elasticity.hpp>
#include <casmf/model/flow.hpp>
#include <casmf/model/hardening.hpp>
#include <casmf/model/yield.hpp>
#include <casmf/relations/permeability.hpp>
#include <casmf/relations/thermal.hpp>
#include <casmf/state_array.hpp>
#include <casmf/umat_adapter.hpp>
#include <cstdio>

#if __cplusplus != 201703L
#error "the consumer is meant to be compiled as C++17"
#endif

int main() {
  casmf::CasmfParams p;
  const casmf::CasmfModel model(p);
  casmf::MaterialState s = model.initial_state(-1e5 * casmf::identity6(), 0.65e6, 1.2e6, 1.2, 0);
  casmf::StepInput in;
  in.deps = -1e-3 * casmf::identity6();
  const casmf::StepResult r = model.integrate(s, in);
  std::printf("status %s, p* = %.1f Pa\n", casmf::status_name(r.status),
              casmf::mean_pressure(r.state.sig));
  return r.status == casmf::Status::plastic ? 0 : 1;
}
