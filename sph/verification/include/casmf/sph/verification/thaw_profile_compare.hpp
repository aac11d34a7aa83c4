// The comparison of a thaw-consolidation column run (data/scenes/pending/thaw_consolidation_*)
// with the closed form of Morgenstern and Nixon (thaw_closed_forms.hpp), from the run's
// profiles.csv: the thaw front, the excess pore pressure at the front, the profile behind it
// and the settlement, at each output time (docs/thaw-mechanism.md, section 12). std only; bad
// input throws std::runtime_error (files) or std::invalid_argument (arguments) naming it.
#pragma once
#include <string>
#include <vector>

#include "casmf/sph/verification/thaw_closed_forms.hpp"

namespace casmf::sph::verification {

// One point of a profile: position (m), temperature (degC), pore pressure (Pa; the excess pore
// pressure when the scene has no elevation head), vertical displacement (m, up positive).
struct ProfilePoint {
  double x = 0, y = 0, T_C = 0, pl_Pa = 0, uy_m = 0;
};
struct ProfileSnapshot {
  double t = 0;  // s
  std::vector<ProfilePoint> points;
};

// The named profile of a run's profiles.csv (columns profile,time,x,y,...,T_C,...,pl_Pa,...,uy_m;
// docs/sph-scenes.md "Outputs"), one snapshot per output time in file order. `path` is the
// file or the run's output directory. Throws naming the file, the line and the column.
std::vector<ProfileSnapshot> read_profiles_csv(const std::string& path, const std::string& profile);

// The column: a vertical profile thawed from its top surface at y_surface (m); the front is where
// T first falls to T_front_C going down from the surface; dx the particle spacing (m).
struct ThawColumnGeometry {
  double y_surface = 0;
  double T_front_C = 0;
  double dx = 0.1;
};

// Tolerances of the checks (issue 14): front within front_dx spacings of alpha sqrt(t); u at the
// front within u_front of the closed form (relative); the profile behind it within profile of
// gamma' X (max |pl - u_ref| / (gamma' X)); settlement within settlement of the closed form
// (relative).
struct ThawTolerances {
  double front_dx = 1.0, u_front = 0.05, profile = 0.05, settlement = 0.05;
};

struct ThawSnapshotResult {
  double t = 0;
  double front = 0, front_ref = 0, front_error_dx = 0;     // m, m, (front - ref) / dx
  double u_front = 0, u_front_ref = 0, u_front_error = 0;  // Pa, Pa, relative
  double u_last = 0, u_last_ref = 0;  // pl of the deepest thawed point and the closed form there
  double profile_error = 0;           // max |pl - u_ref| / (gamma' X_ref) over the thawed points
  double settlement = 0, settlement_ref = 0, settlement_error = 0;  // m, m, relative
  int thawed_points = 0;
  bool front_ok = false, u_ok = false, profile_ok = false, settlement_ok = false;
  bool ok() const { return front_ok && u_ok && profile_ok && settlement_ok; }
};

// The depth (m below y_surface) where T first falls to T_front_C going down, by linear
// interpolation between the two points that bracket it; NaN when no point is below it.
double thaw_front_depth(const ProfileSnapshot& s, const ThawColumnGeometry& g);
// u at depth `front` from the least-squares line u = a + b x through the thawed points deeper
// than half a spacing and shallower than front - dx/2 (at least two; NaN otherwise).
double front_pore_pressure_fit(const ProfileSnapshot& s, const ThawColumnGeometry& g, double front);
// The closed-form settlement of the material below depth d: int_d^X mv (sigma' - sigma0) dx
// (Simpson, 200 intervals on [0, d]), the reference for a top particle at depth d.
double settlement_below(const ThawConsolidation& cf, double t, double d);

// One output time against the closed form (nan-safe: a NaN anywhere fails the checks).
ThawSnapshotResult compare_thaw_snapshot(const ProfileSnapshot& s, const ThawConsolidation& cf,
                                         const ThawColumnGeometry& g,
                                         const ThawTolerances& tol = {});
// Every snapshot with t > 0 of the run's profile.
std::vector<ThawSnapshotResult> compare_thaw_run(const std::string& run_dir,
                                                 const std::string& profile,
                                                 const ThawConsolidation& cf,
                                                 const ThawColumnGeometry& g,
                                                 const ThawTolerances& tol = {});
// The observed order of an error between two spacings, log(e1/e2) / log(dx1/dx2).
double observed_order(double e1, double dx1, double e2, double dx2);

}  // namespace casmf::sph::verification
