// Speed against error of a path: implicit and explicit integrations against the CVODE reference.
#pragma once
#include <string>
#include <vector>

#include "casmf/driver/reference.hpp"

namespace casmf::driver {

struct WorkPrecision {
  std::string method;  // implicit | explicit | cvode
  int increments = 0;  // per stage
  double tolerance = 0.0;
  double seconds = 0.0;
  double max_q = 0, rms_q = 0, max_ev = 0, rms_ev = 0;  // normalised by the reference's max
  double failure_si_error = -1.0;  // relative, -1 when the reference does not fail
  bool failed = false;
  long sub_increments = 0;  // accepted sub-increments over the path (implicit, explicit)
};

// Errors of `run` against `ref` (rows at t = k/ref_points of each stage). On a failing reference
// the failing stage is compared up to 0.95 of the reference failure's stage fraction.
WorkPrecision compare(const PathResult& run, int increments, const PathResult& ref, int ref_points);

struct BenchOptions {
  std::vector<int> increments = {10, 30, 100, 300, 1000, 3000};
  std::vector<double> explicit_tolerances = {1e-4, 1e-6, 1e-8};
  int explicit_increments = 100;
  ReferenceOptions reference;
};
std::vector<WorkPrecision> bench_path(const PathSpec& spec, const BenchOptions& opt,
                                      PathResult* ref_out = nullptr);
std::string work_precision_csv(const std::vector<WorkPrecision>& rows);

}  // namespace casmf::driver
