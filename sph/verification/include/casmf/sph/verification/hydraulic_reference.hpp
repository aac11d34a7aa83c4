// Independent reference for rigid thermal-hydraulic columns: a 1D finite-volume solution of the
// same heat (apparent capacity, harmonic faces) and pore-water equations (storage, gravity,
// phase-change source -n (1 - eta) dSr/dt on frozen cells, backward Euler in pl), with the
// column's faces at y = 0 (bottom: T and drained pl) and y = L (top: T, impermeable).
#pragma once
#include <nlohmann/json.hpp>
#include <vector>

#include "casmf/sph/hydraulic_scene.hpp"

namespace casmf::sph {

struct Scene;
struct Model;

struct ColumnProfiles {
  double t = 0.0;
  std::vector<double> T_C, Si, pl;  // at the cell centres
};

struct ColumnFV {
  double L = 0.0;
  int cells = 0;
  std::vector<ColumnProfiles> at;  // one per requested time
  double sample(const std::vector<double>& f, double y) const;
};

// Solves the scene's column (one material, bottom/top temperature and bottom drained pressure
// from its boundaries) to the given times.
ColumnFV freezing_column_fv(const Scene& s, const std::vector<double>& times);

// Errors of the model's profiles against the reference, recorded at output times.
class HydraulicComparison {
 public:
  void record(const Model& m, double t);
  nlohmann::json finish(const Model& m) const;

 private:
  std::vector<ColumnProfiles> kept_;
  std::vector<double> y_;
};

}  // namespace casmf::sph
