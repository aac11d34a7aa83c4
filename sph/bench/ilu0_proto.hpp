// Prototype: ILU(0) preconditioner on a row-major compressed matrix's own pattern (no fill),
// with the Eigen preconditioner interface (compute / solve / info).
#pragma once
#include <Eigen/SparseCore>
#include <vector>

class Ilu0Proto {
 public:
  using StorageIndex = int;
  Ilu0Proto() = default;
  template <class M>
  explicit Ilu0Proto(const M& a) {
    compute(a);
  }
  template <class M>
  Ilu0Proto& analyzePattern(const M&) {
    return *this;
  }
  template <class M>
  Ilu0Proto& factorize(const M& a) {
    return compute(a);
  }
  template <class M>
  Ilu0Proto& compute(const M& a) {
    static_assert(M::IsRowMajor, "row-major only");
    n_ = int(a.rows());
    const int* o = a.outerIndexPtr();
    const int* c = a.innerIndexPtr();
    const double* v = a.valuePtr();
    o_.assign(o, o + n_ + 1);
    c_.assign(c, c + o[n_]);
    v_.assign(v, v + o[n_]);
    d_.assign(n_, -1);
    std::vector<int> mark(n_, -1);
    ok_ = true;
    for (int i = 0; i < n_; ++i)
      for (int p = o_[i]; p < o_[i + 1]; ++p)
        if (c_[p] == i) d_[i] = p;
    for (int i = 0; i < n_; ++i) {
      for (int p = o_[i]; p < o_[i + 1]; ++p) mark[c_[p]] = p;
      for (int p = o_[i]; p < o_[i + 1] && c_[p] < i; ++p) {
        const int k = c_[p];
        const double l = v_[p] /= v_[d_[k]];
        for (int q = d_[k] + 1; q < o_[k + 1]; ++q)
          if (mark[c_[q]] >= 0) v_[mark[c_[q]]] -= l * v_[q];
      }
      for (int p = o_[i]; p < o_[i + 1]; ++p) mark[c_[p]] = -1;
      if (d_[i] < 0 || !(v_[d_[i]] != 0.0)) ok_ = false;
    }
    return *this;
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const {
    Eigen::VectorXd x = b;
    for (int i = 0; i < n_; ++i) {
      double s = x[i];
      for (int p = o_[i]; p < d_[i]; ++p) s -= v_[p] * x[c_[p]];
      x[i] = s;
    }
    for (int i = n_ - 1; i >= 0; --i) {
      double s = x[i];
      for (int p = d_[i] + 1; p < o_[i + 1]; ++p) s -= v_[p] * x[c_[p]];
      x[i] = s / v_[d_[i]];
    }
    return x;
  }
  Eigen::ComputationInfo info() const { return ok_ ? Eigen::Success : Eigen::NumericalIssue; }

 private:
  int n_ = 0;
  bool ok_ = false;
  std::vector<int> o_, c_, d_;
  std::vector<double> v_;
};
