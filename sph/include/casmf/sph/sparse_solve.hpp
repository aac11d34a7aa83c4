// Sparse linear solves of the implicit heat and pore-water steps (docs/sph-model.md, "Implicit
// steps: the linear solver").
//
// solve_sparse: one solve with a fall-back chain: BiCGSTAB with a diagonal preconditioner, then
// BiCGSTAB with an incomplete LU with threshold, then a direct SparseLU. The accepted answer's
// residual is checked, so a fall-back never hides a bad solve.
//
// PairSystem: a system whose rows come from pair lists (row i: its diagonal and one column per
// pair of i, or none), held in row-major storage with a pattern kept between steps while the
// columns stay the same, so that a step writes values only. Its solve uses the scene's
// LinearSolver: BiCGSTAB with the diagonal (the solve_sparse chain), or BiCGSTAB with ILU(0),
// the incomplete LU on the matrix's own pattern, factorised when asked (the implicit heat step
// factorises at a step's first Newton iteration and keeps the factor for the later ones), with
// solve_sparse as its fall-back.
#pragma once
#include <Eigen/SparseCore>
#include <cstdint>
#include <string>
#include <vector>

#include "casmf/sph/linear_solver.hpp"

namespace casmf::sph {

using SpMat = Eigen::SparseMatrix<double>;
using SpMatRow = Eigen::SparseMatrix<double, Eigen::RowMajor>;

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

// ILU(0) of a row-major matrix: L U with L unit lower, U upper, both on A's own pattern (no
// fill), in the form of an Eigen preconditioner. A zero or non-finite pivot sets info() to
// NumericalIssue.
class Ilu0 {
 public:
  Ilu0& compute(const SpMatRow& A);
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  Eigen::ComputationInfo info() const { return ok_ ? Eigen::Success : Eigen::NumericalIssue; }
  bool empty() const { return n_ == 0; }

 private:
  int n_ = 0;
  bool ok_ = false;
  std::vector<int> outer_, inner_, diag_;
  std::vector<double> lu_;
};

class PairSystem {
 public:
  // cols[q]: the column of pair q of row i (pairs of row i: [offset[i], offset[i+1])), or -1.
  // Rebuilds the pattern (and drops the factor) if the columns differ from the last call's;
  // then zeroes the values. Returns true if it rebuilt.
  bool prepare(std::size_t n, const std::vector<std::int64_t>& offset,
               const std::vector<std::int32_t>& cols);
  // values: pair q's entry (cols[q] >= 0), row i's diagonal
  double& pair(std::int64_t q) { return A_.valuePtr()[pos_[std::size_t(q)]]; }
  double& diagonal(std::size_t i) { return A_.valuePtr()[diag_[i]]; }
  const SpMatRow& matrix() const { return A_; }
  void save_values();     // keeps the current values (restore_values puts them back)
  void restore_values();  // e.g. the linear part before a Newton iteration adds its diagonal
  // Solves matrix() x = b as solve_sparse does (same check, same counters); with
  // bicgstab_ilu0, refactor = false keeps the last factor of this pattern.
  Eigen::VectorXd solve(LinearSolver s, const Eigen::VectorXd& b, const Eigen::VectorXd& guess,
                        double tol, bool refactor, LinearCounters& c, const std::string& what,
                        const std::string& singular_hint);

 private:
  std::size_t n_ = 0;
  std::vector<std::int64_t> offset_;
  std::vector<std::int32_t> cols_;
  SpMatRow A_;
  std::vector<std::int64_t> pos_, diag_;
  std::vector<double> saved_;
  Ilu0 ilu_;
  bool factored_ = false;
};

}  // namespace casmf::sph
