#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "casmf/calibration/calibrate.hpp"
#include "casmf/driver/path.hpp"
#include "casmf/io/input_error.hpp"

namespace casmf::calibration {

void parallel_for(int n, int threads, const std::function<void(int)>& fn) {
  const int t = std::max(1, std::min(threads, n));
  if (t == 1) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  pool.reserve(t);
  for (int k = 0; k < t; ++k)
    pool.emplace_back([&] {
      for (int i = next++; i < n; i = next++) fn(i);
    });
  for (auto& th : pool) th.join();
}

Model::Model(Config c) : cfg_(std::move(c)) {
  for (const auto& p : cfg_.parameters)
    ref_.push_back(std::abs(p.start) > 0.0 ? std::abs(p.start) : p.upper - p.lower);
  threads_ = cfg_.solver.threads > 0 ? cfg_.solver.threads
                                     : std::max(1u, std::thread::hardware_concurrency());
}

std::vector<double> Model::start() const {
  std::vector<double> x;
  for (const auto& p : cfg_.parameters) x.push_back(p.start);
  return x;
}

std::vector<double> Model::to_u(const std::vector<double>& x) const {
  std::vector<double> u(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    u[i] = cfg_.parameters[i].log_scale ? std::log(x[i]) : x[i] / ref_[i];
  return u;
}

std::vector<double> Model::to_x(const std::vector<double>& u) const {
  std::vector<double> x(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) {
    const FreeParameter& p = cfg_.parameters[i];
    x[i] = p.log_scale ? std::exp(u[i]) : u[i] * ref_[i];
    x[i] = std::clamp(x[i], p.lower, p.upper);  // rounding of exp(log(bound)) stays inside
  }
  return x;
}

double Model::dx_du(int i, double x) const {
  return cfg_.parameters[i].log_scale ? x : ref_[i];
}

nlohmann::json Model::material_json(const std::vector<double>& x) const {
  nlohmann::json m = cfg_.material;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const FreeParameter& p = cfg_.parameters[i];
    if (p.initial_state) {
      m["initial_state"][p.name] = x[i];
      if (p.name == "p0") m["initial_state"].erase("OCR");
      continue;
    }
    nlohmann::json* node = &m;
    std::size_t from = 0;
    while (true) {
      const auto dot = p.name.find('.', from);
      const std::string part = p.name.substr(from, dot - from);
      node = &(*node)[part];
      if (dot == std::string::npos) break;
      from = dot + 1;
    }
    *node = x[i];
  }
  return m;
}

nlohmann::json Model::path_json(const std::vector<double>& x, int k,
                                const nlohmann::json& material) const {
  (void)x;
  const Experiment& e = cfg_.experiments[k];
  nlohmann::json p = {{"name", e.name},
                      {"description", "calibration experiment '" + e.name + "' of " + cfg_.file},
                      {"material", material},
                      {"initial", e.initial},
                      {"stages", e.stages},
                      {"substep_tolerance", cfg_.solver.substep_tolerance}};
  return p;
}

namespace {
double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (xs.empty() || x > xs.back() * (1.0 + 1e-12) + 1e-15 || x < xs.front() - 1e-15)
    return std::nan("");
  const auto it = std::upper_bound(xs.begin(), xs.end(), x);
  if (it == xs.end()) return ys.back();
  const std::size_t j = static_cast<std::size_t>(it - xs.begin());
  if (j == 0) return ys.front();
  const double t = (x - xs[j - 1]) / (xs[j] - xs[j - 1]);
  return ys[j - 1] + t * (ys[j] - ys[j - 1]);
}
}  // namespace

Simulation Model::simulate(const std::vector<double>& x, int k) const {
  Simulation s;
  ++sims_;
  const auto t0 = std::chrono::steady_clock::now();
  const Experiment& e = cfg_.experiments[k];
  s.q_at.assign(e.m_ea.size(), std::nan(""));
  s.ev_at.assign(e.m_ea.size(), std::nan(""));
  try {
    if (inject_failure && inject_failure(x)) throw std::runtime_error("injected failure (test)");
    const nlohmann::json mat = material_json(x);
    const driver::PathSpec spec = driver::path_from_json(path_json(x, k, mat), cfg_.file);
    driver::RunOptions opt;
    opt.increments_override = cfg_.solver.increments;
    opt.substep_tolerance = cfg_.solver.substep_tolerance;
    const driver::PathResult r = driver::run_path(spec, opt);
    const int stage = e.shearing_stage + 1;  // rows count stages from 1
    const driver::Row* before = nullptr;
    for (const auto& row : r.rows) {
      if (row.stage < stage) before = &row;
      if (row.stage != stage) continue;
      if (s.ea.empty() && before) {
        s.ea.push_back(0.0);
        s.q.push_back(before->q());
        s.ev.push_back(0.0);
      }
      if (!s.ea.empty() && !(row.ea_stage > s.ea.back())) continue;  // keep ea increasing
      s.ea.push_back(row.ea_stage);
      s.q.push_back(row.q());
      s.ev.push_back(row.ev_stage);
    }
    if (r.failed && r.failure_stage <= stage) {
      s.message =
          "driver failure in stage " + std::to_string(r.failure_stage) + ": " + r.failure_reason;
    }
    bool finite = s.ea.size() >= 2;
    for (std::size_t i = 0; i < s.ea.size() && finite; ++i)
      finite = std::isfinite(s.q[i]) && std::isfinite(s.ev[i]);
    if (!finite && s.message.empty()) s.message = "no finite shearing curve";
    if (finite) {
      for (std::size_t i = 0; i < e.m_ea.size(); ++i) {
        s.q_at[i] = interpolate(s.ea, s.q, e.m_ea[i]);
        s.ev_at[i] = interpolate(s.ea, s.ev, e.m_ea[i]);
      }
    }
    s.ok = finite && s.message.empty();
    if (finite && s.ok)
      for (std::size_t i = 0; i < e.m_ea.size(); ++i)
        if (!std::isfinite(s.q_at[i])) {
          s.ok = false;
          s.message =
              "the model curve ends before the measured axial strain " + std::to_string(e.m_ea[i]);
          break;
        }
  } catch (const std::exception& ex) {
    s.ok = false;
    s.message = ex.what();
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

int Model::residual_count(int k) const {
  const Experiment& e = cfg_.experiments[k];
  return static_cast<int>(e.m_ea.size()) * (e.ev.present ? 2 : 1);
}

int Model::residual_count(const std::vector<int>& which) const {
  int n = 0;
  for (int k : which) n += residual_count(k);
  return n;
}

void Model::residuals(const Simulation& s, int k, double* r) const {
  const Experiment& e = cfg_.experiments[k];
  const std::size_t n = e.m_ea.size();
  double qs = 0.0, vs = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    qs = std::max(qs, std::abs(e.m_q[i]));
    vs = std::max(vs, std::abs(e.m_ev[i]));
  }
  if (!(qs > 0.0)) qs = 1.0;
  if (!(vs > 0.0)) vs = 1e-3;
  const double rn = 1.0 / std::sqrt(static_cast<double>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const double dq = (e.m_q[i] - s.q_at[i]) / qs;
    r[i] = std::isfinite(dq) ? e.weight_q * rn * dq : kFailurePenalty * rn;
    if (e.ev.present) {
      const double dv = (e.m_ev[i] - s.ev_at[i]) / vs;
      r[n + i] = std::isfinite(dv) ? e.weight_ev * rn * dv : kFailurePenalty * rn;
    }
  }
}

bool Model::residuals(const std::vector<double>& x, const std::vector<int>& which,
                      double* r) const {
  std::vector<Simulation> sims(which.size());
  parallel_for(static_cast<int>(which.size()), threads_,
               [&](int i) { sims[i] = simulate(x, which[i]); });
  bool ok = true;
  int off = 0;
  for (std::size_t i = 0; i < which.size(); ++i) {
    residuals(sims[i], which[i], r + off);
    off += residual_count(which[i]);
    ok = ok && sims[i].ok;
  }
  return ok;
}

Rmse rmse(const Model& m, const Simulation& s, int k) {
  const Experiment& e = m.config().experiments[k];
  Rmse out;
  out.ok = s.ok;
  double sq = 0.0, sv = 0.0, qs = 0.0, vs = 0.0;
  const std::size_t n = e.m_ea.size();
  for (std::size_t i = 0; i < n; ++i) {
    sq += std::pow(e.m_q[i] - s.q_at[i], 2);
    sv += std::pow(e.m_ev[i] - s.ev_at[i], 2);
    qs = std::max(qs, std::abs(e.m_q[i]));
    vs = std::max(vs, std::abs(e.m_ev[i]));
  }
  out.q = std::sqrt(sq / n);
  out.ev = e.ev.present ? std::sqrt(sv / n) : 0.0;
  out.q_rel = qs > 0 ? out.q / qs : 0.0;
  out.ev_rel = vs > 0 ? out.ev / vs : 0.0;
  return out;
}

}  // namespace casmf::calibration
