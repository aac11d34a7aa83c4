// The SPH element against the stress-path driver on the same simple-shear path (paper 5.1,
// Fig. 9): the centre probe's p*, q and shear stress against `casmf path`, interpolated in the
// shear strain gamma (the driver shears zx, SPH xy).
#pragma once
#include <string>
#include <vector>

#include "casmf/driver/path.hpp"
#include "casmf/sph/mechanics.hpp"

namespace casmf::sph {

struct DriverComparison {
  // the largest differences along the path over the largest driver value of p*, q and tau
  double e_p = 0.0, e_q = 0.0, e_tau = 0.0;
  std::string csv;  // gamma,p_star_sph,p_star_driver,q_sph,q_driver,tau_sph,tau_driver
};

// sph_rows: the probe rows of the SPH run; gdot: its shear rate (1/s), so gamma = gdot t.
DriverComparison compare_with_driver(const std::vector<MechRunResult::ProbeRow>& sph_rows,
                                     const std::vector<driver::Row>& driver_rows, double gdot);

}  // namespace casmf::sph
