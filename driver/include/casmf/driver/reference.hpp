// Reference solution of a path: SUNDIALS CVODE (BDF, dense Newton) on the model's rate form
// (casmf::rate_form). Strain-controlled components have constant rates over a stage; the
// stress-controlled ones are solved at every right-hand-side evaluation from the continuum
// tangent, which rate_form gives by linearity within a loading branch.
#pragma once
#include "casmf/driver/path.hpp"

namespace casmf::driver {

struct ReferenceOptions {
  double rtol = 1e-10;
  int points_per_stage = 3000;  // output rows per stage (t = k / points)
  long max_steps = 5000000;
};
// Rows at t = k/points of each stage. A stage where CVODE fails or the stress controls cannot be
// solved (loss of controllability) ends the path; failure_* are set.
PathResult run_path_reference(const PathSpec& spec, const ReferenceOptions& opt = {});

}  // namespace casmf::driver
