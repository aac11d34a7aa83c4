// Writers of profiles.csv, probes.csv, particles/*.vtu + particles.pvd (internal to casmf_sph).
#pragma once
#include <sstream>
#include <string>
#include <vector>

#include "casmf/sph/simulation.hpp"

namespace casmf::sph {

// The opening of a VTU file of N vertex cells, up to and including <PointData>.
void vtu_header(std::ostream& o, std::size_t N);
// The Points and Cells sections (one vertex cell per particle) and the closing tags of a VTU
// file whose PointData the caller has written.
void vtu_points_and_cells(std::ostream& o, const std::vector<double>& x,
                          const std::vector<double>& y, std::size_t N);

class OutputWriter {
 public:
  OutputWriter(Model& m, std::string dir);
  // Field names present in this scene (T_C, and Sr, Si with a freezing curve).
  const std::vector<std::string>& fields() const { return fields_; }
  void profiles(double t);
  void probes(double t);
  void vtu(double t);
  // The values of every field on the real and boundary particles.
  std::vector<std::vector<double>> field_values() const;

 private:
  void rewrite(const std::string& name, const std::string& content) const;
  Model& m_;
  std::string dir_;
  std::vector<std::string> fields_;
  std::ostringstream profiles_, probes_;
  std::vector<std::int32_t> probe_particle_;
  std::vector<std::pair<double, std::string>> vtus_;
};

}  // namespace casmf::sph
