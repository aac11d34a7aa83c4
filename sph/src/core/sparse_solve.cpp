#include "casmf/sph/sparse_solve.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/eigen_one_thread.hpp"

namespace casmf::sph {

namespace {

// The relative residual solve_sparse accepts against (see the header), or +inf if x is not
// finite.
template <class M>
double relative_residual(const M& A, const Eigen::VectorXd& x, const Eigen::VectorXd& b) {
  if (!x.allFinite()) return INFINITY;
  const double floor = A.diagonal().norm();
  return (A * x - b).norm() / std::max(b.norm(), floor);
}

double accepted_residual(double tol) {
  return std::min(1e3 * tol, 1e-6);
}

// The fall-back chain of solve_sparse on either storage order.
template <class M>
Eigen::VectorXd solve_chain(const M& A, const Eigen::VectorXd& b, const Eigen::VectorXd& guess,
                            double tol, LinearCounters& c, const std::string& what,
                            const std::string& singular_hint) {
  Eigen::VectorXd x;
  bool ok = false;
  {
    Eigen::BiCGSTAB<M> it;
    it.setTolerance(tol);
    it.setMaxIterations(300);
    it.compute(A);
    x = it.solveWithGuess(b, guess);
    ok = it.info() == Eigen::Success && x.allFinite();
    if (ok) c.iterations += it.iterations();
  }
  if (!ok) {
    Eigen::BiCGSTAB<M, Eigen::IncompleteLUT<double>> it;
    it.setTolerance(tol);
    it.setMaxIterations(400);
    it.compute(A);
    ok = it.info() == Eigen::Success;
    if (ok) {
      x = it.solveWithGuess(b, guess);
      ok = it.info() == Eigen::Success && x.allFinite();
      if (ok) c.iterations += it.iterations();
    }
    ++c.ilu_solves;
  }
  if (!ok) {
    const SpMat Ac = A;
    Eigen::SparseLU<SpMat> lu;
    lu.compute(Ac);
    if (lu.info() != Eigen::Success)
      throw std::runtime_error(what + " is singular (" + lu.lastErrorMessage() + ")" +
                               singular_hint);
    x = lu.solve(b);
    ++c.direct_fallbacks;
  }
  const double res = relative_residual(A, x, b);
  if (!(res <= accepted_residual(tol)))
    throw std::runtime_error(what + " did not converge (relative residual " + std::to_string(res) +
                             ")");
  c.residual_max = std::max(c.residual_max, res);
  ++c.solves;
  return x;
}

// An Ilu0 factorised elsewhere, as BiCGSTAB's preconditioner (compute does nothing).
class Ilu0View {
 public:
  void set(const Ilu0* f) { f_ = f; }
  template <class M>
  Ilu0View& analyzePattern(const M&) {
    return *this;
  }
  template <class M>
  Ilu0View& factorize(const M&) {
    return *this;
  }
  template <class M>
  Ilu0View& compute(const M&) {
    return *this;
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const { return f_->solve(b); }
  Eigen::ComputationInfo info() const { return f_ ? f_->info() : Eigen::InvalidInput; }

 private:
  const Ilu0* f_ = nullptr;
};

}  // namespace

const char* name(LinearSolver s) {
  return s == LinearSolver::bicgstab_ilu0 ? "bicgstab_ilu0" : "bicgstab_diagonal";
}

bool parse(const std::string& text, LinearSolver& s) {
  if (text == "bicgstab_ilu0")
    s = LinearSolver::bicgstab_ilu0;
  else if (text == "bicgstab_diagonal")
    s = LinearSolver::bicgstab_diagonal;
  else
    return false;
  return true;
}

Eigen::VectorXd solve_sparse(const SpMat& A, const Eigen::VectorXd& b, const Eigen::VectorXd& guess,
                             double tol, LinearCounters& c, const std::string& what,
                             const std::string& singular_hint) {
  return solve_chain(A, b, guess, tol, c, what, singular_hint);
}

Ilu0& Ilu0::compute(const SpMatRow& A) {
  n_ = int(A.rows());
  const int* o = A.outerIndexPtr();
  outer_.assign(o, o + n_ + 1);
  inner_.assign(A.innerIndexPtr(), A.innerIndexPtr() + o[n_]);
  lu_.assign(A.valuePtr(), A.valuePtr() + o[n_]);
  diag_.assign(std::size_t(n_), -1);
  for (int i = 0; i < n_; ++i)
    for (int p = outer_[i]; p < outer_[i + 1]; ++p)
      if (inner_[p] == i) diag_[i] = p;
  // row by row (IKJ): l_ik = a_ik / u_kk for the columns k < i, then a_ij -= l_ik u_kj on the
  // pattern of row i; mark[j] is the position of column j in row i, or -1
  std::vector<int> mark(std::size_t(n_), -1);
  ok_ = true;
  for (int i = 0; i < n_ && ok_; ++i) {
    for (int p = outer_[i]; p < outer_[i + 1]; ++p) mark[inner_[p]] = p;
    for (int p = outer_[i]; p < outer_[i + 1] && inner_[p] < i; ++p) {
      const int k = inner_[p];
      const double l = lu_[p] /= lu_[diag_[k]];
      for (int q = diag_[k] + 1; q < outer_[k + 1]; ++q)
        if (mark[inner_[q]] >= 0) lu_[mark[inner_[q]]] -= l * lu_[q];
    }
    for (int p = outer_[i]; p < outer_[i + 1]; ++p) mark[inner_[p]] = -1;
    ok_ = diag_[i] >= 0 && std::isfinite(lu_[diag_[i]]) && lu_[diag_[i]] != 0.0;
  }
  return *this;
}

Eigen::VectorXd Ilu0::solve(const Eigen::VectorXd& b) const {
  Eigen::VectorXd x = b;
  for (int i = 0; i < n_; ++i) {  // L y = b, L unit lower
    double s = x[i];
    for (int p = outer_[i]; p < diag_[i]; ++p) s -= lu_[p] * x[inner_[p]];
    x[i] = s;
  }
  for (int i = n_ - 1; i >= 0; --i) {  // U x = y
    double s = x[i];
    for (int p = diag_[i] + 1; p < outer_[i + 1]; ++p) s -= lu_[p] * x[inner_[p]];
    x[i] = s / lu_[diag_[i]];
  }
  return x;
}

bool PairSystem::prepare(std::size_t n, const std::vector<std::int64_t>& offset,
                         const std::vector<std::int32_t>& cols) {
  const bool same = n == n_ && A_.rows() == Eigen::Index(n) &&
                    std::equal(offset.begin(), offset.begin() + std::int64_t(n) + 1,
                               offset_.begin(), offset_.end()) &&
                    cols == cols_;
  if (same) {
    std::fill(A_.valuePtr(), A_.valuePtr() + A_.nonZeros(), 0.0);
    return false;
  }
  n_ = n;
  offset_.assign(offset.begin(), offset.begin() + std::int64_t(n) + 1);
  cols_ = cols;
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(cols.size() + n);
  for (std::size_t i = 0; i < n; ++i) {
    trip.emplace_back(Eigen::Index(i), Eigen::Index(i), 0.0);
    for (std::int64_t q = offset[i]; q < offset[i + 1]; ++q)
      if (cols[std::size_t(q)] >= 0) trip.emplace_back(Eigen::Index(i), cols[std::size_t(q)], 0.0);
  }
  A_.resize(Eigen::Index(n), Eigen::Index(n));
  A_.setFromTriplets(trip.begin(), trip.end());
  A_.makeCompressed();
  const int* o = A_.outerIndexPtr();
  const int* in = A_.innerIndexPtr();
  auto find = [&](std::size_t r, int col) {
    return std::int64_t(std::lower_bound(in + o[r], in + o[r + 1], col) - in);
  };
  diag_.resize(n);
  pos_.assign(cols.size(), -1);
  for (std::size_t i = 0; i < n; ++i) {
    diag_[i] = find(i, int(i));
    for (std::int64_t q = offset[i]; q < offset[i + 1]; ++q)
      if (cols[std::size_t(q)] >= 0) pos_[std::size_t(q)] = find(i, cols[std::size_t(q)]);
  }
  factored_ = false;
  return true;
}

void PairSystem::save_values() {
  saved_.assign(A_.valuePtr(), A_.valuePtr() + A_.nonZeros());
}

void PairSystem::restore_values() {
  std::copy(saved_.begin(), saved_.end(), A_.valuePtr());
}

Eigen::VectorXd PairSystem::solve(LinearSolver s, const Eigen::VectorXd& b,
                                  const Eigen::VectorXd& guess, double tol, bool refactor,
                                  LinearCounters& c, const std::string& what,
                                  const std::string& singular_hint) {
  const EigenOneThread serial;
  if (s == LinearSolver::bicgstab_ilu0) {
    if (refactor || !factored_) factored_ = ilu_.compute(A_).info() == Eigen::Success;
    if (factored_) {
      Eigen::BiCGSTAB<SpMatRow, Ilu0View> it;
      it.preconditioner().set(&ilu_);
      it.setTolerance(tol);
      it.setMaxIterations(300);
      it.compute(A_);
      const Eigen::VectorXd x = it.solveWithGuess(b, guess);
      const double res = relative_residual(A_, x, b);
      if (it.info() == Eigen::Success && res <= accepted_residual(tol)) {
        c.iterations += it.iterations();
        c.residual_max = std::max(c.residual_max, res);
        ++c.solves;
        return x;
      }
    }
    factored_ = false;  // refactor at the next solve
  }
  return solve_chain(A_, b, guess, tol, c, what, singular_hint);
}

}  // namespace casmf::sph
