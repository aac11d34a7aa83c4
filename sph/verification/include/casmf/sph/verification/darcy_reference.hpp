// The computed Darcy flux of a 1D column between two drained faces against its closed form
// q = k dh / L (docs/sph-model.md section 3.6): the scene's first body, drained at x_min and
// x_max, one constant-permeability material and no elevation head (hydraulic.elevation_head
// false), so that the steady head is linear in x.
#pragma once
#include <string>

namespace casmf::sph {

struct Model;

struct DarcyColumnError {
  double q_expected = 0.0;  // k (pl(x_min) - pl(x_max)) / (gamma_w L), m/s
  double q_mean = 0.0;      // mean computed qx over the real particles, m/s
  double max_rel = 0.0;     // max over real particles of |q_i - (q_expected, 0)| / |q_expected|
};

// Throws std::invalid_argument naming what the scene lacks when it is not such a column.
DarcyColumnError darcy_column_error(const Model& m);

}  // namespace casmf::sph
