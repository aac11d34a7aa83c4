// libcasmf on the command line: `casmf bench material` (integrations per second of the one-point
// and the batch call, at several thread counts) and the library demonstration case of `casmf
// reproduce` (implicit against explicit reference).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <omp.h>

#include "casmf/explicit_reference.hpp"
#include "casmf/integrate.hpp"
#include "casmf/io/material.hpp"
#include "casmf/io/output.hpp"
#include "cli.hpp"

namespace casmf::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct Sample {
  MaterialState s;
  StepInput in;
};

// A strain-controlled history that visits elastic, LC-plastic and LC+SI-plastic steps.
void build_samples(const CasmfModel& m, std::vector<Sample>& elastic, std::vector<Sample>& lc,
                   std::vector<Sample>& lc_big, std::vector<Sample>& lcsi) {
  const double T0 = 273.15 - 3.0;
  const double si0 = m.suction(T0);
  MaterialState s = m.initial_state(-2e5 * identity6(), 0.65e6, 1.2e6 + si0, 1.21, si0);
  Vec6 d;
  for (int k = 0; k < 4000; ++k) {
    StepInput in;
    const double a = 2e-5 * (1.0 + 0.5 * std::sin(0.01 * k));
    d << 0.3 * a, 0.3 * a, -a, 0.05 * a * std::cos(0.003 * k), 0.0, 0.0;
    in.deps = d;
    in.T_n = in.T_np1 = T0;
    const StepResult r = m.integrate(s, in);
    if (r.status == Status::plastic && !r.si_active) lc.push_back({s, in});
    // ten times larger increments, as a finite-element code takes them
    StepInput big = in;
    big.deps = 10.0 * d;
    const StepResult rb = m.integrate(s, big);
    if (rb.status == Status::plastic && !rb.si_active) lc_big.push_back({s, big});
    // the same state unloaded is elastic
    StepInput un = in;
    un.deps = -0.3 * d;
    if (m.integrate(s, un).status == Status::elastic) elastic.push_back({s, un});
    // cooling past s0 while loading activates the SI mechanism
    StepInput cool = in;
    const double Ts0 = m.params().sfcc.cc.temperature(s.s0);
    cool.T_n = T0;
    cool.T_np1 = std::min(T0, Ts0) - 0.002;  // just past s0: segregation with LC loading
    cool.deps = 5.0 * d;
    const StepResult rc = m.integrate(s, cool);
    if (rc.status == Status::plastic && rc.si_active && rc.iterations > 0)
      lcsi.push_back({s, cool});
    s = r.state;
  }
}

struct Rate {
  double per_second = 0, micro = 0, iters = 0;
  size_t n = 0;
};

// The samples of one step kind as the batch call takes them: states and inputs in two arrays.
struct SampleArrays {
  std::vector<MaterialState> n;
  std::vector<StepInput> in;
  explicit SampleArrays(const std::vector<Sample>& v) {
    for (const Sample& x : v) {
      n.push_back(x.s);
      in.push_back(x.in);
    }
  }
};

enum class Mode { one_point, batch };
constexpr std::size_t kBlock = 64;  // points per integrate_many call

// One thread's passes over its share [i0, i1) of the samples until `seconds` have gone by: one
// point or one block of kBlock points at a time. No barrier between passes, so that a thread
// of a shared machine that is descheduled for a while does not hold the other up.
void run_share(const CasmfModel& m, const SampleArrays& a, std::vector<StepResult>& out, long i0,
               long i1, double seconds, const IntegrateOptions& opt, Mode mode, long& calls,
               long& iters, double& sink) {
  const auto t0 = Clock::now();
  do {
    if (mode == Mode::one_point) {
      for (long i = i0; i < i1; ++i) {
        const StepResult res = m.integrate(a.n[i], a.in[i], opt);
        sink += res.tangent(0, 0) + res.state.sig[0];
        iters += res.iterations;
      }
    } else {
      for (long b = i0; b < i1; b += long(kBlock)) {
        const long e = std::min(i1, b + long(kBlock));
        m.integrate_many(&a.n[b], &a.in[b], &out[b], std::size_t(e - b), opt);
        for (long i = b; i < e; ++i) {
          sink += out[i].tangent(0, 0) + out[i].state.sig[0];
          iters += out[i].iterations;
        }
      }
    }
    calls += i1 - i0;
  } while (std::chrono::duration<double>(Clock::now() - t0).count() < seconds);
}

// Integrations per second of one step kind on `threads` threads, each on its share of the
// samples (whole blocks in batch mode).
[[gnu::noinline]] Rate time_set(const CasmfModel& m, const std::vector<Sample>& v, double seconds,
                                const IntegrateOptions& opt, Mode mode, int threads) {
  Rate r;
  if (v.empty()) return r;
  const SampleArrays a(v);
  std::vector<StepResult> out(v.size());
  const long count = long(v.size());
  const long blocks = (count + long(kBlock) - 1) / long(kBlock);
  long calls = 0, iters = 0;
  double sink = 0;
  const auto t0 = Clock::now();
#pragma omp parallel num_threads(threads) reduction(+ : calls, iters, sink)
  {
    const long t = omp_get_thread_num(), nt = omp_get_num_threads();
    const long i0 = std::min(count, blocks * t / nt * long(kBlock));
    const long i1 = std::min(count, blocks * (t + 1) / nt * long(kBlock));
    if (i1 > i0) run_share(m, a, out, i0, i1, seconds, opt, mode, calls, iters, sink);
  }
  const double el = std::chrono::duration<double>(Clock::now() - t0).count();
  if (sink == 12345.678) std::printf(" ");
  r.per_second = calls / el;
  r.micro = 1e6 * el / calls;
  r.iters = double(iters) / calls;
  r.n = v.size();
  return r;
}

// The LC samples with every point at its own temperature (1e-9 K apart, the same steps to the
// eye): the batch cannot share the suction terms between neighbours.
std::vector<Sample> own_temperatures(std::vector<Sample> v) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i].in.T_n += 1e-9 * double(i);
    v[i].in.T_np1 = v[i].in.T_n;
  }
  return v;
}

std::vector<int> thread_counts(const std::string& list) {
  std::vector<int> t;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    int k = 0;
    try {
      k = std::stoi(item);
    } catch (const std::exception&) {
    }
    if (k < 1) throw UsageError("--threads: expected a list of thread counts >= 1, as 1,2");
    t.push_back(k);
  }
  return t;
}

int bench_material(const std::vector<std::string>& argv) {
  const Args a = parse(argv, {"out", "material", "seconds", "only", "threads"}, {});
  const std::string only = a.option("only", "");
  const std::string mat = a.option("material", data_dir() + "/params/table1.json");
  const std::string out = a.option("out", "out/bench/material");
  const double secs = std::stod(a.option("seconds", "1.0"));
  const std::vector<int> threads = thread_counts(a.option("threads", "1,2"));
  const Material M = load_material(mat);
  const CasmfModel m(M.params);
  std::vector<Sample> el, lc, lcb, lcsi;
  build_samples(m, el, lc, lcb, lcsi);
  const std::vector<Sample> lc_own_T = own_temperatures(lc);
  make_output_dir(out);
  std::ostringstream csv;
  csv << "step_kind,mode,threads,samples,integrations_per_second,microseconds_each,"
         "mean_newton_iterations\n";
  std::printf(
      "casmf bench material (%s), tangent included unless no_tangent, tolerance 1e-10; "
      "one_point: integrate per point, batch: integrate_many over blocks of %zu\n",
      mat.c_str(), kBlock);
  std::printf("%-24s %-9s %7s %8s %16s %12s %12s\n", "step kind", "mode", "threads", "samples",
              "integrations/s", "us each", "Newton its");
  IntegrateOptions with, without;
  without.tangent = false;  // as the SPH solver calls it on most steps
  struct Row {
    const char* name;
    const std::vector<Sample>* set;
    const IntegrateOptions* opt;
  };
  for (const Row& row : {Row{"elastic", &el, &with}, Row{"lc_plastic", &lc, &with},
                         Row{"lc_plastic_10x", &lcb, &with}, Row{"lc_si_plastic", &lcsi, &with},
                         Row{"lc_plastic_no_tangent", &lc, &without},
                         Row{"lc_plastic_T_per_point", &lc_own_T, &with}}) {
    const char* name = row.name;
    if (!only.empty() && only != name) continue;
    for (int t : threads)
      for (Mode mode : {Mode::one_point, Mode::batch}) {
        const char* mn = mode == Mode::one_point ? "one_point" : "batch";
        const Rate r = time_set(m, *row.set, secs, *row.opt, mode, t);
        std::printf("%-24s %-9s %7d %8zu %16.0f %12.3f %12.2f\n", name, mn, t, r.n, r.per_second,
                    r.micro, r.iters);
        csv << name << "," << mn << "," << t << "," << r.n << "," << r.per_second << "," << r.micro
            << "," << r.iters << "\n";
      }
  }
  const std::string path = (std::filesystem::path(out) / "rates.csv").string();
  write_file_atomic(path, csv.str());
  std::printf("written %s\n", path.c_str());
  return 0;
}

const BenchRegistrar bench_reg(
    {"material", "bench material [--material FILE] [--seconds S] [--only KIND] [--threads 1,2]",
     "integrations per second of elastic, LC and LC+SI steps, one-point and batch",
     bench_material});

// Reproduce case: drained-like strain path with Table 1 at -3 degC, the implicit integrator at
// several step counts against the explicit reference at a tight tolerance.
std::vector<CaseRow> library_demo(const std::string& out_dir, bool quick) {
  const Material M = load_material(data_dir() + "/params/table1.json");
  const CasmfModel m(M.params);
  const double T = 273.15 - 1.0;  // si = 1.12 MPa, below s0 = 1.2 MPa
  const double si = m.suction(T);
  const MaterialState s0 = m.initial_state(-1e5 * identity6(), 0.65e6, 1.2e6, 1.21, si);
  Vec6 total;
  total << 0.02, 0.02, -0.06, 0, 0, 0;  // shear-dominated compression, away from the Rowe corner
  auto run_implicit = [&](int n, double& secs) {
    MaterialState s = s0;
    StepInput in;
    in.deps = total / n;
    in.T_n = in.T_np1 = T;
    const auto t0 = Clock::now();
    for (int k = 0; k < n; ++k) s = m.integrate(s, in).state;
    secs = std::chrono::duration<double>(Clock::now() - t0).count();
    return s;
  };
  StepInput all;
  all.deps = total;
  all.T_n = all.T_np1 = T;
  ExplicitOptions eo;
  eo.tolerance = quick ? 1e-8 : 1e-10;
  const auto t0 = Clock::now();
  const ExplicitResult ref = integrate_explicit(M.params, s0, all, eo);
  const double tref = std::chrono::duration<double>(Clock::now() - t0).count();
  std::vector<CaseRow> rows;
  const double qref = deviatoric_q(ref.state.sig);
  std::ostringstream csv;
  csv << "increments,seconds,rel_error_q,rel_error_p\n";
  for (int n : {10, 100, 1000}) {
    double secs = 0;
    const MaterialState s = run_implicit(n, secs);
    const double eq = std::abs(deviatoric_q(s.sig) - qref) / qref;
    const double ep = std::abs(mean_pressure(s.sig) - mean_pressure(ref.state.sig)) /
                      mean_pressure(ref.state.sig);
    csv << n << "," << secs << "," << eq << "," << ep << "\n";
    CaseRow r;
    r.name = "library: implicit " + std::to_string(n) + " steps vs explicit ref";
    r.error = std::max(eq, ep);
    r.tolerance = n == 10 ? 5e-2 : (n == 100 ? 5e-3 : 5e-4);
    r.seconds = secs;
    r.pass = ref.ok && r.error < r.tolerance;
    r.note = "Table 1, -1 degC, ref " + std::to_string(ref.substeps) + " substeps in " +
             std::to_string(tref) + " s";
    rows.push_back(r);
  }
  make_output_dir(out_dir);
  write_file_atomic((std::filesystem::path(out_dir) / "library_convergence.csv").string(),
                    csv.str());
  return rows;
}

const ReproduceRegistrar demo_reg({"library_demo", 10, library_demo});
const VerifyRegistrar demo_ver({"library_demo", 10, library_demo});

}  // namespace
}  // namespace casmf::cli
