// Bounded least squares with Ceres Solver: one parameter block (the free parameters in
// optimiser space), one cost function whose Jacobian is a finite difference of driver runs,
// the columns evaluated in parallel.
#include <ceres/ceres.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <random>

#include "casmf/calibration/calibrate.hpp"

namespace casmf::calibration {

namespace {

std::vector<int> fitted(const Model& m) {
  std::vector<int> w;
  for (std::size_t k = 0; k < m.config().experiments.size(); ++k)
    if (m.config().experiments[k].fit) w.push_back(static_cast<int>(k));
  return w;
}

struct Bounds {
  std::vector<double> lo, hi;  // optimiser space
};

Bounds bounds_u(const Model& m) {
  const int n = m.size();
  std::vector<double> lo(n), hi(n);
  for (int i = 0; i < n; ++i) {
    lo[i] = m.config().parameters[i].lower;
    hi[i] = m.config().parameters[i].upper;
  }
  return Bounds{m.to_u(lo), m.to_u(hi)};
}

// Residuals r (size m) and, when J is given, the m x n row-major Jacobian d r / d u by finite
// differences. Steps stay inside the bounds. Returns the number of residual evaluations.
long evaluate(const Model& m, const std::vector<int>& which, const Bounds& b,
              const std::vector<double>& u, double* r, double* J, const double* r_known) {
  const int n = m.size();
  const int nr = m.residual_count(which);
  const SolverOptions& o = m.config().solver;
  long evals = 0;
  if (!J) {
    m.residuals(m.to_x(u), which, r);
    return 1;
  }
  const int per = o.central ? 2 : 1;
  // tasks: the base point (unless known) and each column's one or two shifted points
  std::vector<std::vector<double>> shifted(static_cast<std::size_t>(n * per));
  std::vector<double> h(n);
  for (int i = 0; i < n; ++i) {
    h[i] = o.fd_step * std::max(1.0, std::abs(u[i]));
    for (int s = 0; s < per; ++s) {
      std::vector<double> v = u;
      double step = (s == 0 ? 1.0 : -1.0) * h[i];
      if (!o.central && v[i] + step > b.hi[i]) step = -step;  // stay inside the bounds
      if (o.central)
        v[i] = std::clamp(v[i] + step, b.lo[i], b.hi[i]);
      else
        v[i] += step;
      shifted[static_cast<std::size_t>(i * per + s)] = v;
    }
  }
  const bool need_base = !o.central && !r_known;
  const int tasks = static_cast<int>(shifted.size()) + (need_base ? 1 : 0);
  std::vector<std::vector<double>> out(tasks, std::vector<double>(nr));
  parallel_for(tasks, m.threads(), [&](int t) {
    const std::vector<double>& v = t < static_cast<int>(shifted.size()) ? shifted[t] : u;
    // one residual vector per task; its experiments run serially inside the task
    std::vector<double> tmp(nr);
    int off = 0;
    for (int k : which) {
      const Simulation s = m.simulate(m.to_x(v), k);
      m.residuals(s, k, tmp.data() + off);
      off += m.residual_count(k);
    }
    out[t] = tmp;
  });
  evals += tasks;
  if (need_base) {
    std::copy(out.back().begin(), out.back().end(), r);
  } else if (r_known) {
    std::copy(r_known, r_known + nr, r);
  } else {
    m.residuals(m.to_x(u), which, r);
    ++evals;
  }
  for (int i = 0; i < n; ++i) {
    if (o.central) {
      const auto& vp = shifted[static_cast<std::size_t>(i * 2)];
      const auto& vm = shifted[static_cast<std::size_t>(i * 2 + 1)];
      const double d = vp[i] - vm[i];
      for (int a = 0; a < nr; ++a) J[a * n + i] = (out[i * 2][a] - out[i * 2 + 1][a]) / d;
    } else {
      const double d = shifted[static_cast<std::size_t>(i)][i] - u[i];
      for (int a = 0; a < nr; ++a) J[a * n + i] = (out[i][a] - r[a]) / d;
    }
  }
  return evals;
}

class DriverCost : public ceres::CostFunction {
 public:
  DriverCost(const Model& m, std::vector<int> which, Bounds b)
      : m_(m), which_(std::move(which)), b_(std::move(b)) {
    set_num_residuals(m_.residual_count(which_));
    mutable_parameter_block_sizes()->push_back(m_.size());
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int n = m_.size();
    std::vector<double> u(parameters[0], parameters[0] + n);
    const bool want_j = jacobians && jacobians[0];
    std::lock_guard<std::mutex> lock(mu_);
    const bool cached = !cache_u_.empty() && cache_u_ == u;
    if (cached && (!want_j || !cache_j_.empty())) {  // Ceres asks twice at accepted points
      std::copy(cache_r_.begin(), cache_r_.end(), residuals);
      if (want_j) std::copy(cache_j_.begin(), cache_j_.end(), jacobians[0]);
      return true;
    }
    evaluations_ += evaluate(m_, which_, b_, u, residuals, want_j ? jacobians[0] : nullptr,
                             cached ? cache_r_.data() : nullptr);
    cache_u_ = u;
    cache_r_.assign(residuals, residuals + num_residuals());
    if (want_j)
      cache_j_.assign(jacobians[0], jacobians[0] + static_cast<std::size_t>(num_residuals()) * n);
    else
      cache_j_.clear();
    return true;
  }
  long evaluations() const { return evaluations_; }

 private:
  const Model& m_;
  std::vector<int> which_;
  Bounds b_;
  mutable std::mutex mu_;
  mutable std::vector<double> cache_u_, cache_r_, cache_j_;
  mutable long evaluations_ = 0;
};

class Progress : public ceres::IterationCallback {
 public:
  Progress(const DriverCost& c, int start, int starts, bool quiet)
      : c_(c), start_(start), starts_(starts), quiet_(quiet) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (!quiet_)
      std::fprintf(stderr, "calibrate: start %d/%d  iteration %3d  cost %.6e  evaluations %ld\n",
                   start_ + 1, starts_, s.iteration, s.cost, c_.evaluations());
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const DriverCost& c_;
  int start_, starts_;
  bool quiet_;
};

ceres::LossFunction* make_loss(const SolverOptions& o) {
  if (o.loss == "huber") return new ceres::HuberLoss(o.loss_scale);
  if (o.loss == "cauchy") return new ceres::CauchyLoss(o.loss_scale);
  if (o.loss == "soft_l1") return new ceres::SoftLOneLoss(o.loss_scale);
  return nullptr;
}

// Latin-hypercube points inside the bounds (optimiser space), seeded.
std::vector<std::vector<double>> latin_hypercube(const Bounds& b, int count,
                                                 unsigned long long seed) {
  const int n = static_cast<int>(b.lo.size());
  std::mt19937_64 rng(seed);
  auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  std::vector<std::vector<double>> pts(count, std::vector<double>(n));
  for (int i = 0; i < n; ++i) {
    std::vector<int> perm(count);
    for (int k = 0; k < count; ++k) perm[k] = k;
    for (int k = count - 1; k > 0; --k) {  // Fisher-Yates with the raw generator (portable)
      const int j = static_cast<int>(rng() % static_cast<unsigned long long>(k + 1));
      std::swap(perm[k], perm[j]);
    }
    for (int k = 0; k < count; ++k)
      pts[k][i] = b.lo[i] + (perm[k] + uniform()) / count * (b.hi[i] - b.lo[i]);
  }
  return pts;
}

}  // namespace

void uncertainty(const Model& m, const std::vector<double>& x, FitResult& f) {
  const std::vector<int> which = fitted(m);
  const Bounds b = bounds_u(m);
  const int n = m.size();
  const int nr = m.residual_count(which);
  std::vector<double> r(nr), J(static_cast<std::size_t>(nr) * n);
  f.evaluations += evaluate(m, which, b, m.to_u(x), r.data(), J.data(), nullptr);
  Eigen::MatrixXd Jx(nr, n);
  for (int a = 0; a < nr; ++a)
    for (int i = 0; i < n; ++i) Jx(a, i) = J[a * n + i] / m.dx_du(i, x[i]);  // d r / d x
  double ss = 0.0;
  for (double v : r) ss += v * v;
  f.sigma2 = nr > n ? ss / (nr - n) : 0.0;
  const Eigen::MatrixXd H = Jx.transpose() * Jx;
  const Eigen::VectorXd d = H.diagonal().cwiseSqrt();
  Eigen::MatrixXd Hs = H;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      Hs(i, j) = (d(i) > 0 && d(j) > 0) ? H(i, j) / (d(i) * d(j)) : (i == j ? 1.0 : 0.0);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Hs);
  const Eigen::VectorXd ev = es.eigenvalues();  // ascending
  const double emax = ev(n - 1);
  f.condition = ev(0) > 0 ? emax / ev(0) : INFINITY;
  // covariance sigma^2 (J^T J)^-1, through the pseudo-inverse of the unit-diagonal matrix
  Eigen::VectorXd inv(n);
  for (int i = 0; i < n; ++i) inv(i) = ev(i) > 1e-14 * emax ? 1.0 / ev(i) : 0.0;
  const Eigen::MatrixXd Hs_inv =
      es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
  Eigen::MatrixXd C(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      C(i, j) = (d(i) > 0 && d(j) > 0) ? f.sigma2 * Hs_inv(i, j) / (d(i) * d(j)) : INFINITY;
  f.se.assign(n, 0.0);
  f.correlation = Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < n; ++i) f.se[i] = std::sqrt(std::max(0.0, C(i, i)));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double den = std::sqrt(std::abs(Hs_inv(i, i) * Hs_inv(j, j)));
      f.correlation(i, j) = den > 0 ? Hs_inv(i, j) / den : (i == j ? 1.0 : 0.0);
    }
}

FitResult fit(const Model& m, bool quiet) {
  const auto t0 = std::chrono::steady_clock::now();
  const long sims0 = m.simulations();
  const std::vector<int> which = fitted(m);
  const Bounds b = bounds_u(m);
  const SolverOptions& o = m.config().solver;
  const int n = m.size();
  std::vector<std::vector<double>> starts{m.to_u(m.start())};
  if (o.multistart > 0)
    for (auto& p : latin_hypercube(b, o.multistart, o.seed)) starts.push_back(p);
  FitResult best;
  best.cost = INFINITY;
  best.starts = static_cast<int>(starts.size());
  long evaluations = 0;
  int iterations = 0;
  for (std::size_t s = 0; s < starts.size(); ++s) {
    std::vector<double> u = starts[s];
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    auto* cost = new DriverCost(m, which, b);
    problem.AddResidualBlock(cost, make_loss(o), u.data());
    for (int i = 0; i < n; ++i) {
      problem.SetParameterLowerBound(u.data(), i, b.lo[i]);
      problem.SetParameterUpperBound(u.data(), i, b.hi[i]);
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    so.max_num_iterations = o.max_iterations;
    so.function_tolerance = o.function_tolerance;
    so.parameter_tolerance = o.parameter_tolerance;
    so.gradient_tolerance = o.gradient_tolerance;
    so.num_threads = 1;  // the cost function runs its own threads
    so.logging_type = ceres::SILENT;
    Progress progress(*cost, static_cast<int>(s), static_cast<int>(starts.size()), quiet);
    so.callbacks.push_back(&progress);
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    evaluations += cost->evaluations();
    iterations += static_cast<int>(summary.iterations.size());
    const double c = summary.final_cost;
    best.start_costs.push_back(c);
    if (c < best.cost || s == 0) {
      best.cost = c;
      best.x = m.to_x(u);
      for (int i = 0; i < n; ++i)  // bounds hold exactly, also after exp(log)
        best.x[i] =
            std::clamp(best.x[i], m.config().parameters[i].lower, m.config().parameters[i].upper);
      best.x_start = m.to_x(starts[s]);
      best.best_start = static_cast<int>(s);
      best.usable = summary.IsSolutionUsable();
      best.termination = ceres::TerminationTypeToString(summary.termination_type) +
                         std::string(": ") + summary.message;
    }
  }
  best.iterations = iterations;
  best.evaluations = evaluations;
  uncertainty(m, best.x, best);
  best.simulations = m.simulations() - sims0;
  best.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return best;
}

}  // namespace casmf::calibration
