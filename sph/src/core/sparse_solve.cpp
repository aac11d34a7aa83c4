#include "casmf/sph/sparse_solve.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseLU>
#include <algorithm>
#include <stdexcept>

namespace casmf::sph {

Eigen::VectorXd solve_sparse(const SpMat& A, const Eigen::VectorXd& b, const Eigen::VectorXd& guess,
                             double tol, LinearCounters& c, const std::string& what,
                             const std::string& singular_hint) {
  Eigen::VectorXd x;
  bool ok = false;
  {
    Eigen::BiCGSTAB<SpMat> it;
    it.setTolerance(tol);
    it.setMaxIterations(300);
    it.compute(A);
    x = it.solveWithGuess(b, guess);
    ok = it.info() == Eigen::Success && x.allFinite();
    if (ok) c.iterations += it.iterations();
  }
  if (!ok) {
    Eigen::BiCGSTAB<SpMat, Eigen::IncompleteLUT<double>> it;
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
    Eigen::SparseLU<SpMat> lu;
    lu.compute(A);
    if (lu.info() != Eigen::Success)
      throw std::runtime_error(what + " is singular (" + lu.lastErrorMessage() + ")" +
                               singular_hint);
    x = lu.solve(b);
    ++c.direct_fallbacks;
  }
  const double floor = A.diagonal().norm();
  const double res = (A * x - b).norm() / std::max(b.norm(), floor);
  if (!x.allFinite() || res > std::min(1e3 * tol, 1e-6))
    throw std::runtime_error(what + " did not converge (relative residual " + std::to_string(res) +
                             ")");
  c.residual_max = std::max(c.residual_max, res);
  ++c.solves;
  return x;
}

}  // namespace casmf::sph
