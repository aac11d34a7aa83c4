// One sparse linear solve with a fall-back chain, shared by the implicit heat and pore-water
// steps: BiCGSTAB with a diagonal preconditioner (cheap, and enough when the storage or capacity
// term dominates), then BiCGSTAB with an incomplete LU, then a direct SparseLU. The accepted
// answer's residual is checked, so a fall-back never hides a bad solve.
#pragma once
#include <Eigen/SparseCore>
#include <string>
#include <vector>

namespace casmf::sph {

using SpMat = Eigen::SparseMatrix<double>;

struct LinearCounters {
  long solves = 0, iterations = 0, ilu_solves = 0, direct_fallbacks = 0;
  double residual_max = 0.0;  // largest relative residual of an accepted solve
  // as five numbers for checkpoints, and back
  std::vector<double> pack() const {
    return {double(solves), double(iterations), double(ilu_solves), double(direct_fallbacks),
            residual_max};
  }
  void unpack(const std::vector<double>& v) {
    solves = long(v[0]), iterations = long(v[1]), ilu_solves = long(v[2]);
    direct_fallbacks = long(v[3]), residual_max = v[4];
  }
};

// Solves A x = b from the guess with relative tolerance tol. The residual is measured against
// max(|b|, floor) (floor: the residual of a unit error on every diagonal, for b = 0) and must
// stay below min(1e3 tol, 1e-6). Throws std::runtime_error starting with `what` if the system is
// singular or the answer fails the check.
Eigen::VectorXd solve_sparse(const SpMat& A, const Eigen::VectorXd& b, const Eigen::VectorXd& guess,
                             double tol, LinearCounters& c, const std::string& what,
                             const std::string& singular_hint);

}  // namespace casmf::sph
