// Eigen runs a row-major sparse product on all OpenMP threads, one parallel region per product:
// far too fine for the implicit steps' systems (the water step of darcy_advection_pe05, 2,400
// particles, took 3.7 times as long on two threads as on one). A scope that keeps Eigen on one
// thread and gives it back its default (all threads) at the end. The kernels' own loops use
// OpenMP directly and are not affected.
#pragma once
#include <Eigen/Core>

namespace casmf::sph {

class EigenOneThread {
 public:
  EigenOneThread() { Eigen::setNbThreads(1); }
  ~EigenOneThread() { Eigen::setNbThreads(0); }
  EigenOneThread(const EigenOneThread&) = delete;
  EigenOneThread& operator=(const EigenOneThread&) = delete;
};

}  // namespace casmf::sph
