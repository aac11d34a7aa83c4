// Writers of profiles.csv, probes.csv, particles/*.vtu + particles.pvd (internal to casmf_sph).
#pragma once
#include <cstdint>
#include <fstream>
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

// A CSV file that grows by rows (profiles.csv, probes.csv; docs/sph-scenes.md, "Output files").
// The rows go to PATH.part as they come, flushed at the end of every output time; PATH itself is
// only ever a complete file: a copy of the rows so far is written to a temporary name and
// renamed over PATH at the first output time, whenever the rows since the last copy are at
// least as many bytes as that copy (so the copies of a run add up to at most twice the final
// file, whatever the number of output times), and at publish(); finish() (or the destructor,
// when the run stops on an error) renames PATH.part over PATH.
class CsvAppender {
 public:
  CsvAppender() = default;
  ~CsvAppender();
  CsvAppender(const CsvAppender&) = delete;
  CsvAppender& operator=(const CsvAppender&) = delete;
  // path empty: the rows are formatted and dropped (a run without an output folder).
  void open(std::string path, const std::string& header);
  std::ostream& rows() { return path_.empty() ? null_ : part_; }
  void end_rows();  // the rows of one output time are complete
  void publish();   // PATH = the rows so far (temporary name, rename)
  void finish();    // PATH.part renamed to PATH; no more rows

 private:
  std::string path_;
  std::ofstream part_;
  std::ostream null_{nullptr};  // discards (badbit)
  std::uintmax_t published_ = 0;
};

class OutputWriter {
 public:
  OutputWriter(Model& m, std::string dir);
  // Field names present in this scene (T_C, and Sr, Si with a freezing curve).
  const std::vector<std::string>& fields() const { return fields_; }
  void profiles(double t);
  void probes(double t);
  void vtu(double t);
  void publish();  // profiles.csv and probes.csv complete up to now (checkpoints)
  void finish();   // the end of the run
  // The values of every field on the real and boundary particles.
  std::vector<std::vector<double>> field_values() const;

 private:
  void rewrite(const std::string& name, const std::string& content) const;
  Model& m_;
  std::string dir_;
  std::vector<std::string> fields_;
  CsvAppender profiles_, probes_;
  std::vector<std::int32_t> probe_particle_;
  std::vector<std::pair<double, std::string>> vtus_;
};

}  // namespace casmf::sph
