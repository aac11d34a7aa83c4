// ParaView output: one VTK XML unstructured grid of vertex cells per output time, indexed by a
// .pvd collection.
#include <cstdio>
#include <filesystem>

#include "casmf/io/output.hpp"
#include "output/outputs.hpp"

namespace casmf::sph {

void vtu_header(std::ostream& o, std::size_t N) {
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
       "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\""
    << N << "\" NumberOfCells=\"" << N << "\">\n<PointData>\n";
}

void vtu_points_and_cells(std::ostream& o, const std::vector<double>& x,
                          const std::vector<double>& y, std::size_t N) {
  for (std::size_t i = 0; i < N; ++i) o << x[i] << " " << y[i] << " 0\n";
  o << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" "
       "format=\"ascii\">\n";
  for (std::size_t i = 0; i < N; ++i) o << i << "\n";
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < N; ++i) o << i + 1 << "\n";
  o << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < N; ++i) o << "1\n";
  o << "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}

void OutputWriter::vtu(double t) {
  if (dir_.empty() || m_.scene.vtu_interval_s < 0.0) return;
  const auto& P = m_.P();
  const auto v = field_values();
  const std::size_t N = P.size();
  std::ostringstream o;
  o.precision(10);
  vtu_header(o, N);
  for (std::size_t f = 0; f < fields_.size(); ++f) {
    o << "<DataArray type=\"Float64\" Name=\"" << fields_[f] << "\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < N; ++i) o << v[f][i] << "\n";
    o << "</DataArray>\n";
  }
  o << "<DataArray type=\"Int32\" Name=\"kind\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < N; ++i) o << int(P.kind[i]) << "\n";
  o << "</DataArray>\n<DataArray type=\"Int32\" Name=\"material\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < N; ++i) o << P.material[i] << "\n";
  o << "</DataArray>\n</PointData>\n<Points>\n<DataArray type=\"Float64\" "
       "NumberOfComponents=\"3\" format=\"ascii\">\n";
  vtu_points_and_cells(o, P.x[0], P.x[1], N);
  char name[64];
  std::snprintf(name, sizeof name, "particles/step_%05zu.vtu", vtus_.size());
  rewrite(name, o.str());
  vtus_.emplace_back(t, name);
  std::ostringstream pvd;
  pvd.precision(12);
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [time, file] : vtus_)
    pvd << "<DataSet timestep=\"" << time << "\" part=\"0\" file=\"" << file << "\"/>\n";
  pvd << "</Collection>\n</VTKFile>\n";
  rewrite("particles.pvd", pvd.str());
}

}  // namespace casmf::sph
