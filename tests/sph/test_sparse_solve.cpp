// The implicit steps' linear solver (sparse_solve.hpp): ILU(0) against closed forms (exact on a
// tridiagonal matrix, whose LU has no fill; L U = A on the pattern for a 2D Laplacian),
// BiCGSTAB with it against a direct solve on a non-symmetric convection-diffusion matrix, and
// the pair system's pattern kept while the columns stay.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SparseLU>
#include <cmath>

#include "casmf/sph/sparse_solve.hpp"

using namespace casmf::sph;

namespace {

// -1, 2 + s, -1 rows with a non-symmetric first-order term (upwind convection c).
SpMatRow tridiagonal(int n, double s, double c) {
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 2.0 + s + c);
    if (i > 0) t.emplace_back(i, i - 1, -1.0 - c);
    if (i + 1 < n) t.emplace_back(i, i + 1, -1.0);
  }
  SpMatRow A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

// 5-point Laplacian on m x m with a capacity term s and convection c in x (non-symmetric).
SpMatRow laplacian(int m, double s, double c) {
  std::vector<Eigen::Triplet<double>> t;
  auto id = [m](int i, int j) { return i * m + j; };
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      t.emplace_back(id(i, j), id(i, j), 4.0 + s + c);
      if (i > 0) t.emplace_back(id(i, j), id(i - 1, j), -1.0);
      if (i + 1 < m) t.emplace_back(id(i, j), id(i + 1, j), -1.0);
      if (j > 0) t.emplace_back(id(i, j), id(i, j - 1), -1.0 - c);
      if (j + 1 < m) t.emplace_back(id(i, j), id(i, j + 1), -1.0);
    }
  SpMatRow A(m * m, m * m);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

}  // namespace

TEST(SparseSolve, Ilu0IsTheExactLuOfATridiagonalMatrix) {
  const SpMatRow A = tridiagonal(50, 0.1, 0.7);
  Ilu0 f;
  ASSERT_EQ(f.compute(A).info(), Eigen::Success);
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(50, -1.0, 2.0);
  const Eigen::VectorXd y = f.solve(A * x);
  EXPECT_LT((y - x).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SparseSolve, Ilu0FactorsMatchTheMatrixOnItsPattern) {
  // ILU(0) is defined by (L U)_ij = a_ij on the pattern of A. M = L U is recovered as the
  // inverse of the operator solve() applies.
  const SpMatRow A = laplacian(8, 0.05, 0.3);
  Ilu0 f;
  ASSERT_EQ(f.compute(A).info(), Eigen::Success);
  const int n = int(A.rows());
  Eigen::MatrixXd Minv(n, n);
  for (int j = 0; j < n; ++j) Minv.col(j) = f.solve(Eigen::VectorXd::Unit(n, j));
  const Eigen::MatrixXd M = Minv.inverse();
  const Eigen::MatrixXd Ad = Eigen::MatrixXd(A);
  double on = 0.0, off = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double e = std::abs(M(i, j) - Ad(i, j));
      if (Ad(i, j) != 0.0)
        on = std::max(on, e);
      else
        off = std::max(off, e);
    }
  EXPECT_LT(on, 1e-10);  // exact on the pattern
  EXPECT_GT(off, 1e-3);  // and not the exact LU (the fill it drops)
}

TEST(SparseSolve, PairSystemIlu0MatchesADirectSolveInFewerIterations) {
  const SpMatRow A = laplacian(40, 0.01, 0.5);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), 1.0, -3.0);
  const Eigen::VectorXd exact = Eigen::SparseLU<SpMat>(SpMat(A)).solve(b);
  // the same matrix through a PairSystem: row i's pairs are its off-diagonal columns
  std::vector<std::int64_t> offset{0};
  std::vector<std::int32_t> cols;
  for (int i = 0; i < A.rows(); ++i) {
    for (SpMatRow::InnerIterator it(A, i); it; ++it)
      if (it.col() != i) cols.push_back(std::int32_t(it.col()));
    offset.push_back(std::int64_t(cols.size()));
  }
  PairSystem S;
  EXPECT_TRUE(S.prepare(std::size_t(A.rows()), offset, cols));
  EXPECT_FALSE(S.prepare(std::size_t(A.rows()), offset, cols));  // kept
  long iters[2];
  for (int k = 0; k < 2; ++k) {
    std::size_t q = 0;
    for (int i = 0; i < A.rows(); ++i)
      for (SpMatRow::InnerIterator it(A, i); it; ++it)
        (it.col() == i ? S.diagonal(std::size_t(i)) : S.pair(std::int64_t(q++))) = it.value();
    const LinearSolver s = k == 0 ? LinearSolver::bicgstab_diagonal : LinearSolver::bicgstab_ilu0;
    LinearCounters c;
    const Eigen::VectorXd x =
        S.solve(s, b, Eigen::VectorXd::Zero(A.rows()), 1e-12, true, c, "test", "");
    EXPECT_LT((x - exact).norm() / exact.norm(), 1e-9);
    EXPECT_EQ(c.solves, 1);
    EXPECT_EQ(c.ilu_solves + c.direct_fallbacks, 0);
    iters[k] = c.iterations;
  }
  EXPECT_LT(2 * iters[1], iters[0]) << iters[1] << " vs " << iters[0];
  cols.back() = -1;  // a pair less: a new pattern
  EXPECT_TRUE(S.prepare(std::size_t(A.rows()), offset, cols));
}

TEST(SparseSolve, ZeroPivotFallsBackToTheChain) {
  // a zero diagonal: ILU(0) cannot start, the chain (ending in SparseLU) still solves it
  SpMatRow A(2, 2);
  std::vector<Eigen::Triplet<double>> t{{0, 1, 1.0}, {1, 0, 1.0}, {0, 0, 0.0}, {1, 1, 0.0}};
  A.setFromTriplets(t.begin(), t.end());
  PairSystem S;
  S.prepare(2, {0, 1, 2}, {1, 0});
  S.pair(0) = 1.0;
  S.pair(1) = 1.0;
  LinearCounters c;
  const Eigen::VectorXd x = S.solve(LinearSolver::bicgstab_ilu0, Eigen::Vector2d(2.0, 3.0),
                                    Eigen::VectorXd::Zero(2), 1e-12, true, c, "test", "");
  EXPECT_NEAR(x[0], 3.0, 1e-12);
  EXPECT_NEAR(x[1], 2.0, 1e-12);
  EXPECT_EQ(c.solves, 1);
}
