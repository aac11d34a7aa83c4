// The comparison of a coupled column scene with its closed form (coupling.reference): the
// profile's pl, uy and T at the output times against Terzaghi (with storage) or the thermo-
// elastic consolidation of our equations (consolidation_reference.hpp). Internal to casmf_sph.
#pragma once
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "casmf/sph/simulation.hpp"
#include "casmf/sph/verification/consolidation_reference.hpp"

namespace casmf::sph {

class ConsolidationComparison {
 public:
  // Reads the closed form's parameters from the scene; inactive without coupling.reference.
  explicit ConsolidationComparison(const Model& m);
  bool active() const { return active_; }
  void record(const Model& m, double t);         // the profile, at an output time
  void record_probes(const Model& m, double t);  // every probe point, at a probe time
  nlohmann::json finish() const;  // errors per output time over the scales, and their maxima
  std::string csv() const;        // profile,time_s,y_m,pl_Pa,pl_ref_Pa,uy_m,uy_ref_m,T_C,T_ref_C

 private:
  double ref_pl(double y, double t) const;
  double ref_uy(double y, double t) const;  // from the state at t = 0+
  double ref_T(double y, double t) const;   // degC
  bool active_ = false, thermal_ = false;
  std::string type_, profile_;
  std::size_t profile_index_ = 0;
  double y0_ = 0.0, T0_C_ = 0.0;
  double scale_pl_ = 1.0, scale_u_ = 1.0, scale_T_ = 1.0;
  std::unique_ptr<Terzaghi> terzaghi_;
  std::unique_ptr<Thermoelastic> thermo_;
  struct Row {
    double t, y, pl, pl_ref, uy, uy_ref, T, T_ref;
  };
  struct Fields {
    std::vector<double> uy, T;  // on the heat/water particle set, for interpolation
  };
  Fields fields(const Model& m) const;  // once per record, not per point
  Row sample(const Model& m, const Fields& f, double t, double x, double y) const;
  std::vector<Row> rows_;
  std::vector<std::pair<std::string, Row>> probe_rows_;
};

}  // namespace casmf::sph
