// The thawed layer of a slope that keeps its suction: the infinite-slope factor of safety with
// the pore pressure of a horizontal water table (hydrostatic, no flow), saturated (S_r = 1, so
// the suction enters the effective stress in full), no cohesion (docs/thaw-mechanism.md,
// section 11). Angles through their tangents; compression-positive stresses; lengths in m,
// unit weights in N/m^3. Bad input throws std::invalid_argument naming it (with its unit).
#pragma once

namespace casmf::sph::verification {

struct SuctionSlope {
  double gamma_sat = 2e4;  // saturated unit weight (N/m^3)
  double gamma_w = 9810;   // unit weight of water (N/m^3)
  double tan_phi = 0.5;    // tan phi' on planes parallel to the slope
  double tan_beta = 0.5;   // slope
  double h = 5.0;          // height of the ground surface above the water table (m), >= 0

  // On the plane parallel to the slope through the point at vertical depth z (> 0) below the
  // surface: total normal stress gamma_sat z cos^2 beta, shear gamma_sat z sin beta cos beta,
  // pore pressure -gamma_w (h - z) (a suction above the table):
  //   FS(z) = tan phi' [gamma_sat z cos^2 beta + gamma_w (h - z)] / (gamma_sat z sin beta cos
  //   beta).
  double fs(double z) const;
  // The depth below which FS < 1 (FS decreases with z), where FS(z) = 1:
  //   z_c = tan phi' gamma_w h / (gamma_sat sin beta cos beta - tan phi' (gamma_sat cos^2 beta
  //   - gamma_w)); +infinity when the denominator is <= 0 (FS > 1 at every depth).
  double critical_depth() const;
  // FS far below the table (z -> infinity): tan phi' (gamma_sat cos^2 beta - gamma_w) /
  // (gamma_sat sin beta cos beta), which is below the seepage-parallel value's numerator
  // gamma' cos^2 beta because a horizontal table puts more water on a slope-parallel plane.
  double fs_deep() const;
};

}  // namespace casmf::sph::verification
