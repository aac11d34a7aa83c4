// The thaw-consolidation column scenes (data/scenes/thaw_consolidation_*.json) against the
// closed form of Morgenstern and Nixon: the closed form's parameters from the scene, and the
// checks of docs/thaw-mechanism.md section 13.4 on a finished run (rows F, U, P, S by
// compare_thaw_run; row T from summary.json's coupled.thaw_transfers).
#pragma once
#include <string>
#include <vector>

#include "casmf/sph/scene.hpp"
#include "casmf/sph/verification/thaw_profile_compare.hpp"

namespace casmf::sph::verification {

// From the scene's first thaw-elastic material: mv, sigma'_0, gamma' = rho |g| (no elevation
// head: the body force is buoyant), cv = k / (gamma_w (mv + n / Kl)); alpha as given (m/s^0.5).
// Throws std::invalid_argument when the scene is not a thaw column.
ThawConsolidation thaw_column_closed_form(const Scene& s, double alpha);

// The column's geometry: the top of its first body, the front at T_front_C, the scene's dx.
ThawColumnGeometry thaw_column_geometry(const Scene& s, double T_front_C);

struct ThawColumnCheck {
  std::vector<ThawSnapshotResult> snapshots;
  // row T at the last output: sum (sigma'_nn - sigma'_0) V over the transfers (N/m) against
  // gamma' X^2 / 2 times the width, passing within gamma' X dx times the width
  double transfer = 0, transfer_ref = 0, transfer_tol = 0;
  long transfers = 0;
  bool transfer_ok = false;
  bool ok() const;
};

// The checks on the run in run_dir (its profiles.csv and summary.json).
ThawColumnCheck check_thaw_column(const Scene& s, const std::string& run_dir, double alpha,
                                  const std::string& profile = "centre", double T_front_C = -0.025,
                                  const ThawTolerances& tol = {});

}  // namespace casmf::sph::verification
